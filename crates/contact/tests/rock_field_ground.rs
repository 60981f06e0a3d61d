//! A rock field without `ground_height_m` stands on the terrain: each rock's top is
//! `height_fraction · D` above the terrain's height under its centre, on analytic terrains and
//! on an elevation map alike; a rock past a DEM's extent is refused at the field's region.

use roverdyn_contact::ContactSection;
use roverdyn_geometry::spec::ObstacleShapeSpec;
use std::path::{Path, PathBuf};

/// A section of `terrain` and one rock field at f = 0.4, with `ground` added to the field.
fn field_section(terrain: &str, ground: &str) -> String {
    format!(
        r#"
        {terrain}

        [[rock_fields]]
        region_m = [[1.0, 1.0], [4.0, 4.0]]
        rock_abundance = 0.15
        diameter_min_m = 0.1
        diameter_max_m = 0.4
        seed = 11
        friction_coefficient = 0.6
        height_fraction = 0.4
        {ground}
        "#
    )
}

/// `(x, y, ground)` under every rock the section's fields drew: a sphere of radius D/2 whose
/// centre stands at ground + (f − ½) D, so the ground is back as `z − (0.4 − 0.5) · 2r`.
fn grounds(section: &str, base_dir: &Path) -> Vec<(f64, f64, f64)> {
    let parsed: ContactSection = toml::from_str(section).unwrap();
    let expanded = parsed.with_rock_fields_expanded(base_dir).unwrap();
    assert!(!expanded.obstacles.is_empty(), "the field drew no rocks");
    expanded
        .obstacles
        .iter()
        .map(|o| {
            let ObstacleShapeSpec::Sphere { radius_m } = o.shape else {
                panic!("a rock is a sphere")
            };
            let [x, y, z] = o.position_m;
            (x, y, z + 0.1 * 2.0 * radius_m)
        })
        .collect()
}

#[test]
fn rocks_stand_on_gaussian_hills_under_their_centres() {
    let terrain = r#"
        [terrain]
        kind = "gaussian_hills"
        base_m = 0.3
        hills = [{ centre_m = [2.5, 2.0], height_m = 0.5, sigma_m = 1.2 }]"#;
    let section = field_section(terrain, "");
    let found = grounds(&section, Path::new("."));
    for (x, y, ground) in found {
        // h = base + H exp(−r² / 2σ²), by hand.
        let r2 = (x - 2.5).powi(2) + (y - 2.0).powi(2);
        let h = 0.3 + 0.5 * (-r2 / (2.0 * 1.2 * 1.2)).exp();
        assert!((ground - h).abs() < 1e-12, "({x}, {y}): {ground} vs {h}");
    }
}

#[test]
fn a_written_ground_height_overrides_the_terrain() {
    let terrain = r#"
        [terrain]
        kind = "gaussian_hills"
        hills = [{ centre_m = [2.5, 2.0], height_m = 0.5, sigma_m = 1.2 }]"#;
    let section = field_section(terrain, "ground_height_m = -0.25");
    for (_, _, ground) in grounds(&section, Path::new(".")) {
        assert!((ground + 0.25).abs() < 1e-12);
    }
}

/// A 6 × 6 ASCII grid of h = 0.1 x + 0.05 y + 0.02 x y on the nodes x, y = 0..5 m.
fn bilinear_dem(tag: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("roverdyn-rocks-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut text = String::from("ncols 6\nnrows 6\nxllcenter 0\nyllcenter 0\ncellsize 1\n");
    for j in (0..6).rev() {
        let row: Vec<String> = (0..6)
            .map(|i| {
                let (x, y) = (i as f64, j as f64);
                format!("{}", 0.1 * x + 0.05 * y + 0.02 * x * y)
            })
            .collect();
        text += &(row.join(" ") + "\n");
    }
    std::fs::write(dir.join("tilted.asc"), text).unwrap();
    dir
}

const DEM_TERRAIN: &str = r#"
        [terrain]
        kind = "dem"
        format = "ascii_grid"
        path = "tilted.asc""#;

#[test]
fn rocks_stand_on_an_elevation_map_between_its_nodes() {
    let dir = bilinear_dem("inside");
    let section = field_section(DEM_TERRAIN, "");
    let found = grounds(&section, &dir);
    let between_nodes = found
        .iter()
        .filter(|(x, y, _)| x.fract() != 0.0 && y.fract() != 0.0)
        .count();
    assert!(between_nodes > 0);
    for (x, y, ground) in found {
        // The not-a-knot bicubic spline reproduces a bicubic polynomial, so between the nodes
        // it is the sampled function itself, to round-off (de Boor 1978, ch. XVII).
        let h = 0.1 * x + 0.05 * y + 0.02 * x * y;
        assert!((ground - h).abs() < 1e-12, "({x}, {y}): {ground} vs {h}");
    }
}

#[test]
fn a_field_reaching_past_the_elevation_map_is_refused_at_its_region() {
    let dir = bilinear_dem("outside");
    let section = field_section(DEM_TERRAIN, "").replace("[4.0, 4.0]", "[9.0, 9.0]");
    let parsed: ContactSection = toml::from_str(&section).unwrap();
    let err = parsed
        .with_rock_fields_expanded(&dir)
        .unwrap_err()
        .to_string();
    assert!(err.contains("rock_fields[0].region_m"), "{err}");
    assert!(err.contains("no terrain under it"), "{err}");
    // The same field with its ground written stands where it is told, DEM or not.
    let written = section.replace(
        "height_fraction = 0.4",
        "height_fraction = 0.4\nground_height_m = 0.0",
    );
    let parsed: ContactSection = toml::from_str(&written).unwrap();
    assert!(parsed.with_rock_fields_expanded(&dir).is_ok());
}

#[test]
fn a_missing_elevation_map_is_named_at_the_terrain() {
    let section = field_section(DEM_TERRAIN, "");
    let parsed: ContactSection = toml::from_str(&section).unwrap();
    let err = parsed
        .with_rock_fields_expanded(Path::new("/nonexistent-roverdyn-dir"))
        .unwrap_err()
        .to_string();
    assert!(err.starts_with("terrain"), "{err}");
    assert!(err.contains("tilted.asc"), "{err}");
}
