//! Elevation maps: file readers round-trip, and the bicubic spline reproduces an analytic
//! function's heights, normals and curvatures with the expected interpolation order.

use roverdyn_geometry::dem::{
    ElevationMap, HeightGrid, PngScaling, read_ascii_grid, read_geotiff, read_png16,
};
use roverdyn_geometry::terrain::FormulaTerrain;
use roverdyn_geometry::{HeightField, LocalGeometry};
use std::io::Write;
use std::path::PathBuf;
use tiff::encoder::{TiffEncoder, colortype};
use tiff::tags::Tag;

fn tmp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("roverdyn-geometry-dem-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

fn sample(f: &FormulaTerrain, nx: usize, ny: usize, x0: f64, y0: f64, h: f64) -> HeightGrid {
    let mut heights = Vec::new();
    for j in 0..ny {
        for i in 0..nx {
            heights.push(f.eval(x0 + i as f64 * h, y0 + j as f64 * h));
        }
    }
    HeightGrid {
        nx,
        ny,
        x0_m: x0,
        y0_m: y0,
        dx_m: h,
        dy_m: h,
        heights_m: heights,
    }
}

/// Deterministic interior sample points (a fixed low-discrepancy pattern).
fn probes(extent: [[f64; 2]; 2]) -> Vec<(f64, f64)> {
    (1..60)
        .map(|k| {
            let a = (k as f64 * 0.618_033_988_75).fract();
            let b = (k as f64 * 0.754_877_666_2).fract();
            (
                extent[0][0] + (0.02 + 0.96 * a) * (extent[0][1] - extent[0][0]),
                extent[1][0] + (0.02 + 0.96 * b) * (extent[1][1] - extent[1][0]),
            )
        })
        .collect()
}

/// Max errors (height [m], normal [-], principal curvature [1/m]) of the map against the
/// analytic surface over the probes.
fn errors(map: &ElevationMap, f: &FormulaTerrain) -> [f64; 3] {
    let mut e = [0.0_f64; 3];
    for (x, y) in probes(map.extent_m()) {
        let gm = LocalGeometry::outward(map, x, y).unwrap();
        let gf = LocalGeometry::outward(f, x, y).unwrap();
        let km = gm.principal_curvatures();
        let kf = gf.principal_curvatures();
        e[0] = e[0].max((gm.p.z - gf.p.z).abs());
        e[1] = e[1].max((gm.normal() - gf.normal()).norm());
        e[2] = e[2].max((km[0] - kf[0]).abs().max((km[1] - kf[1]).abs()));
    }
    e
}

/// Not-a-knot bicubic splines reproduce bicubic polynomials exactly (de Boor 1978): heights,
/// normals and curvatures must agree to rounding (1e-10, with values of order 1).
#[test]
fn spline_reproduces_bicubic_polynomials() {
    let f = FormulaTerrain::parse("(0.2 + 0.1*x - 0.05*x^2 + 0.01*x^3) * (1 + 0.3*y - 0.04*y^3)")
        .unwrap();
    let map = ElevationMap::new(&sample(&f, 9, 7, -1.0, -0.5, 0.25), "poly").unwrap();
    let e = errors(&map, &f);
    assert!(e.iter().all(|v| *v < 1e-10), "{e:?}");
}

/// For a smooth function the interpolation errors scale as O(h⁴) (height), O(h³) (normal),
/// O(h²) (curvature). Halving h must reduce them by about 16, 8 and 4; we require observed
/// orders above 3.5, 2.5 and 1.5 (asymptotic constants are not yet reached at coarse h).
#[test]
fn dem_of_a_gaussian_hill_converges_with_the_expected_order() {
    let f = FormulaTerrain::parse("0.3*exp(-((x-0.1)^2 + (y+0.2)^2)/(2*0.5^2))").unwrap();
    let coarse = ElevationMap::new(&sample(&f, 41, 41, -2.0, -2.0, 0.1), "h").unwrap();
    let fine = ElevationMap::new(&sample(&f, 81, 81, -2.0, -2.0, 0.05), "h/2").unwrap();
    let (ec, ef) = (errors(&coarse, &f), errors(&fine, &f));
    let order: Vec<f64> = ec.iter().zip(&ef).map(|(c, f)| (c / f).log2()).collect();
    println!("errors at h=0.1: {ec:?}, h=0.05: {ef:?}, observed orders {order:.2?}");
    assert!(
        order[0] > 3.5 && order[1] > 2.5 && order[2] > 1.5,
        "{order:?}"
    );
    // Absolute sizes at h = 5 cm: curvature of a 0.5 m-wide hill within 1 %.
    assert!(ef[2] < 0.01 * 0.3 / 0.25, "{ef:?}");
}

#[test]
fn outside_the_extent_is_an_error() {
    let f = FormulaTerrain::parse("0.1*x*y").unwrap();
    let map = ElevationMap::new(&sample(&f, 5, 5, 0.0, 0.0, 1.0), "m").unwrap();
    assert!(LocalGeometry::outward(&map, 4.5, 1.0).is_err());
    assert!(LocalGeometry::outward(&map, 1.0, -0.1).is_err());
    assert!(LocalGeometry::outward(&map, 3.9, 3.9).is_ok());
    let tiny = HeightGrid {
        nx: 3,
        ny: 5,
        x0_m: 0.0,
        y0_m: 0.0,
        dx_m: 1.0,
        dy_m: 1.0,
        heights_m: vec![0.0; 15],
    };
    assert!(ElevationMap::new(&tiny, "tiny").is_err());
}

fn analytic() -> FormulaTerrain {
    FormulaTerrain::parse("0.2*sin(1.3*x)*cos(0.9*y) + 0.05*x").unwrap()
}

#[test]
fn png16_round_trip() {
    let f = analytic();
    let (nx, ny, h) = (60, 40, 0.05);
    let g = sample(&f, nx, ny, 0.0, 0.0, h);
    let scale = 2e-5; // 20 µm per count; heights span < 0.9 m < 65535 counts
    let offset = -0.5;
    let path = tmp("dem.png");
    let mut bytes = Vec::new();
    for j in (0..ny).rev() {
        for i in 0..nx {
            let c = ((g.heights_m[j * nx + i] - offset) / scale).round() as u16;
            bytes.extend_from_slice(&c.to_be_bytes());
        }
    }
    {
        let file = std::fs::File::create(&path).unwrap();
        let mut enc = png::Encoder::new(std::io::BufWriter::new(file), nx as u32, ny as u32);
        enc.set_color(png::ColorType::Grayscale);
        enc.set_depth(png::BitDepth::Sixteen);
        enc.write_header()
            .unwrap()
            .write_image_data(&bytes)
            .unwrap();
    }
    let scaling = PngScaling {
        spacing_m: h,
        height_scale_m: scale,
        height_offset_m: offset,
        origin_m: [0.0, 0.0],
    };
    let r = read_png16(&path, &scaling).unwrap();
    assert_eq!((r.nx, r.ny), (nx, ny));
    // Quantisation: at most half a count.
    let worst = r
        .heights_m
        .iter()
        .zip(&g.heights_m)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    assert!(worst <= 0.5 * scale + 1e-12, "{worst}");
    let map = ElevationMap::new(&r, "png").unwrap();
    // Height within quantisation (1e-5 m) + O(h⁴) interpolation error (|f''''| h⁴ ≈ 0.6 · 6e-6).
    let e = errors(&map, &f);
    assert!(e[0] < 2.5e-5, "{e:?}");
}

fn write_geotiff(path: &PathBuf, g: &HeightGrid, rotated: bool, nodata: Option<f32>) {
    let file = std::fs::File::create(path).unwrap();
    let mut enc = TiffEncoder::new(file).unwrap();
    let mut img = enc
        .new_image::<colortype::Gray32Float>(g.nx as u32, g.ny as u32)
        .unwrap();
    // PixelIsArea (default): the tiepoint is the north-west corner of pixel (0, 0).
    let x_nw = g.x0_m - 0.5 * g.dx_m;
    let y_nw = g.y0_m + (g.ny as f64 - 0.5) * g.dy_m;
    if rotated {
        let m = [
            g.dx_m, 0.1, 0.0, x_nw, 0.1, -g.dy_m, 0.0, y_nw, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0,
        ];
        img.encoder()
            .write_tag(Tag::ModelTransformationTag, &m[..])
            .unwrap();
    } else {
        img.encoder()
            .write_tag(Tag::ModelPixelScaleTag, &[g.dx_m, g.dy_m, 0.0][..])
            .unwrap();
        img.encoder()
            .write_tag(Tag::ModelTiepointTag, &[0.0, 0.0, 0.0, x_nw, y_nw, 0.0][..])
            .unwrap();
    }
    if let Some(nd) = nodata {
        img.encoder()
            .write_tag(Tag::GdalNodata, &*format!("{nd}"))
            .unwrap();
    }
    let mut data = Vec::new();
    for j in (0..g.ny).rev() {
        for i in 0..g.nx {
            data.push(g.heights_m[j * g.nx + i] as f32);
        }
    }
    if let Some(nd) = nodata {
        data[7] = nd;
    }
    img.write_data(&data).unwrap();
}

#[test]
fn geotiff_round_trip_and_rejections() {
    let f = analytic();
    let g = sample(&f, 50, 30, 100.0, -20.0, 0.1);
    let path = tmp("dem.tif");
    write_geotiff(&path, &g, false, None);
    let r = read_geotiff(&path).unwrap();
    assert_eq!((r.nx, r.ny), (50, 30));
    assert!(
        (r.x0_m - 100.0).abs() < 1e-9 && (r.y0_m + 20.0).abs() < 1e-9,
        "{} {}",
        r.x0_m,
        r.y0_m
    );
    assert!((r.dx_m - 0.1).abs() < 1e-12 && (r.dy_m - 0.1).abs() < 1e-12);
    // f32 storage: rounding is at most 2⁻²⁴ relative to each height.
    for (a, b) in r.heights_m.iter().zip(&g.heights_m) {
        assert!((a - b).abs() <= b.abs() * 2f64.powi(-24), "{a} vs {b}");
    }
    let rot = tmp("rot.tif");
    write_geotiff(&rot, &g, true, None);
    let e = read_geotiff(&rot).unwrap_err().to_string();
    assert!(e.contains("north-up"), "{e}");
    let nd = tmp("nodata.tif");
    write_geotiff(&nd, &g, false, Some(-9999.0));
    let e = read_geotiff(&nd).unwrap_err().to_string();
    assert!(e.contains("no-data"), "{e}");
    assert!(read_geotiff(&tmp("missing.tif")).is_err());
}

#[test]
fn ascii_grid_round_trip_and_rejections() {
    let f = analytic();
    let g = sample(&f, 20, 12, 5.0, 7.0, 0.2);
    let path = tmp("dem.asc");
    {
        let mut w = std::fs::File::create(&path).unwrap();
        writeln!(
            w,
            "ncols 20\nnrows 12\nxllcorner 4.9\nyllcorner 6.9\ncellsize 0.2\nNODATA_value -9999"
        )
        .unwrap();
        for j in (0..12).rev() {
            let row: Vec<String> = (0..20)
                .map(|i| format!("{:.17e}", g.heights_m[j * 20 + i]))
                .collect();
            writeln!(w, "{}", row.join(" ")).unwrap();
        }
    }
    let r = read_ascii_grid(&path).unwrap();
    assert!((r.x0_m - 5.0).abs() < 1e-12 && (r.y0_m - 7.0).abs() < 1e-12);
    assert_eq!(r.heights_m, g.heights_m);
    let map = ElevationMap::new(&r, "asc").unwrap();
    assert!((map.height(5.0 + 0.4, 7.0 + 0.6) - g.heights_m[3 * 20 + 2]).abs() < 1e-12);
    let bad = tmp("bad.asc");
    std::fs::write(
        &bad,
        "ncols 4\nnrows 4\nxllcorner 0\nyllcorner 0\ncellsize 1\n1 2 3\n",
    )
    .unwrap();
    let e = read_ascii_grid(&bad).unwrap_err().to_string();
    assert!(e.contains("expected 16"), "{e}");
}

/// Initial contact over a DEM of a Gaussian hill agrees with the analytic hill to within the
/// O(h⁴) height interpolation error (~2e-7 m at h = 5 cm, measured above).
#[test]
fn initial_contact_over_a_dem_matches_the_analytic_terrain() {
    use nalgebra::{Rotation3, Vector3};
    use roverdyn_geometry::contact::{InitialContactOptions, initial_contact};
    use roverdyn_geometry::wheel::Sphere;
    use roverdyn_spatial::Pose;
    let f = FormulaTerrain::parse("0.3*exp(-((x-0.1)^2 + (y+0.2)^2)/(2*0.5^2))").unwrap();
    let map = ElevationMap::new(&sample(&f, 81, 81, -2.0, -2.0, 0.05), "h/2").unwrap();
    let x = Pose::new(
        Rotation3::from_axis_angle(&Vector3::x_axis(), std::f64::consts::FRAC_PI_2),
        Vector3::new(0.5, 0.1, 0.62),
    );
    let w = Sphere { radius_m: 0.3 };
    let o = InitialContactOptions::default();
    let a = initial_contact(&map, &w, &x, &o).unwrap();
    let b = initial_contact(&f, &w, &x, &o).unwrap();
    assert!(
        (a.coords.distance_m - b.coords.distance_m).abs() < 1e-6,
        "{a:?} {b:?}"
    );
}

#[test]
fn hostile_formulas_are_refused_without_overflowing_the_stack() {
    use roverdyn_geometry::terrain::{MAX_FORMULA_CHARS, MAX_FORMULA_NESTING};
    let deep_parens = format!("{}x{}", "(".repeat(100_000), ")".repeat(100_000));
    let deep_signs = format!("{}x", "-".repeat(100_000));
    let deep_powers = vec!["x"; 1000].join("^");
    let deep_calls = format!("{}x{}", "sin(".repeat(1000), ")".repeat(1000));
    let long_sum = vec!["x"; 5000].join("+");
    for f in [
        &deep_parens,
        &deep_signs,
        &deep_powers,
        &deep_calls,
        &long_sum,
    ] {
        let e = FormulaTerrain::parse(f).unwrap_err().to_string();
        assert!(
            e.contains("nested deeper") || e.contains("characters"),
            "{e}"
        );
    }
    // Right at the limits, formulas still parse and evaluate.
    let n = MAX_FORMULA_NESTING - 1;
    let nested = format!("{}x{}", "(".repeat(n), ")".repeat(n));
    assert_eq!(FormulaTerrain::parse(&nested).unwrap().eval(0.5, 0.0), 0.5);
    let terms = MAX_FORMULA_CHARS.div_ceil(2);
    let sum = vec!["x"; terms].join("+");
    assert_eq!(
        FormulaTerrain::parse(&sum).unwrap().eval(1.0, 0.0),
        terms as f64
    );
}

#[test]
fn size_claims_and_file_kinds_are_checked_before_anything_is_read() {
    use roverdyn_geometry::dem::{MAX_DEM_NODES, read_ascii_grid, read_png16};
    let dir = std::env::temp_dir().join(format!("roverdyn-dem-claims-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let header = |nx: &str, ny: &str| {
        format!("ncols {nx}\nnrows {ny}\nxllcorner 0\nyllcorner 0\ncellsize 1\n1 2 3 4\n")
    };
    // An overflowing product, a product above the limit, and one just above it: refused by
    // the claim alone (the file holds four values), so nothing of that size is allocated.
    let side = (MAX_DEM_NODES as f64).sqrt() as usize;
    for (nx, ny) in [
        ("1e300".to_string(), "1e300".to_string()),
        ("4294967296".to_string(), "4294967296".to_string()),
        (side.to_string(), (side + 1).to_string()),
    ] {
        let path = dir.join("claim.asc");
        std::fs::write(&path, header(&nx, &ny)).unwrap();
        let e = read_ascii_grid(&path).unwrap_err().to_string();
        assert!(
            e.contains("claim.asc") && e.contains("more than the"),
            "{e}"
        );
    }
    // A device that never ends, and a folder, are not DEM files.
    for path in [std::path::Path::new("/dev/zero"), dir.as_path()] {
        let e = read_ascii_grid(path).unwrap_err().to_string();
        assert!(e.contains("not a regular file"), "{e}");
        let e = read_png16(
            path,
            &roverdyn_geometry::dem::PngScaling {
                spacing_m: 1.0,
                height_scale_m: 1.0,
                height_offset_m: 0.0,
                origin_m: [0.0, 0.0],
            },
        )
        .unwrap_err();
        assert!(e.to_string().contains("not a regular file"), "{e}");
    }
    // A NaN among the values names the file and the node.
    let path = dir.join("nan.asc");
    let values: Vec<&str> = (0..16).map(|k| if k == 5 { "nan" } else { "0" }).collect();
    std::fs::write(
        &path,
        header("4", "4").replace("1 2 3 4\n", &values.join(" ")),
    )
    .unwrap();
    let e = read_ascii_grid(&path).unwrap_err().to_string();
    assert!(e.contains("nan.asc") && e.contains("not finite"), "{e}");
    std::fs::remove_dir_all(&dir).unwrap();
}
