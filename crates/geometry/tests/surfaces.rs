//! Surface geometry checks: the seed's sphere closed forms (B.12–B.14), textbook principal
//! curvatures of planes, cylinders and ellipsoids, and AD against finite differences.

use approx::assert_relative_eq;
use roverdyn_geometry::terrain::{
    FormulaTerrain, GaussianHill, GaussianHills, InclinedPlane, Plane, Sinusoid,
};
use roverdyn_geometry::wheel::{RoundedWheel, Sphere, Spheroid};
use roverdyn_geometry::{
    CurvatureBounds, Domain, GeometryError, HeightField, LocalGeometry, Orientation, Scalar,
    Surface,
};

#[test]
fn sphere_matches_seed_b9_to_b14() {
    let r = 0.25;
    let s = Sphere { radius_m: r };
    for &(th, ph) in &[(0.3, 1.1), (-0.7, -2.5), (1.2, 0.1), (0.0, 3.0)] {
        let g = LocalGeometry::seed(&s, th, ph).unwrap();
        let (st, ct, sp, cp) = (f64::sin(th), f64::cos(th), f64::sin(ph), f64::cos(ph));
        // B.9–B.11
        let x = [-st * cp, -st * sp, ct];
        let y = [-sp, cp, 0.0];
        let z = [-ct * cp, -ct * sp, -st];
        for k in 0..3 {
            assert_relative_eq!(g.frame[(k, 0)], x[k], epsilon = 1e-14);
            assert_relative_eq!(g.frame[(k, 1)], y[k], epsilon = 1e-14);
            assert_relative_eq!(g.frame[(k, 2)], z[k], epsilon = 1e-14);
        }
        // B.12: M = diag(r, r cos θ)
        assert_relative_eq!(g.metric[(0, 0)], r, epsilon = 1e-14);
        assert_relative_eq!(g.metric[(0, 1)], 0.0, epsilon = 1e-14);
        assert_relative_eq!(g.metric[(1, 1)], r * ct, epsilon = 1e-14);
        // B.13: K = −I/r
        assert_relative_eq!(g.curvature[(0, 0)], -1.0 / r, epsilon = 1e-12);
        assert_relative_eq!(g.curvature[(1, 1)], -1.0 / r, epsilon = 1e-12);
        assert_relative_eq!(g.curvature[(0, 1)], 0.0, epsilon = 1e-12);
        assert_relative_eq!(g.curvature[(1, 0)], 0.0, epsilon = 1e-12);
        // B.14: T = [0, −tan θ / r]
        assert_relative_eq!(g.torsion[0], 0.0, epsilon = 1e-12);
        assert_relative_eq!(g.torsion[1], -th.tan() / r, epsilon = 1e-12);
        // Outward frame (Montana's convention): convex ⇒ K = +I/r.
        let o = LocalGeometry::outward(&s, th, ph).unwrap();
        assert_relative_eq!(o.principal_curvatures()[0], 1.0 / r, epsilon = 1e-12);
        assert_relative_eq!(o.normal().dot(&o.p), r, epsilon = 1e-14);
    }
}

#[test]
fn sphere_pole_is_an_error_not_garbage() {
    let s = Sphere { radius_m: 1.0 };
    assert!(LocalGeometry::seed(&s, std::f64::consts::FRAC_PI_2, 0.0).is_err());
    assert!(LocalGeometry::seed(&s, 2.0, 0.0).is_err());
    assert!(LocalGeometry::seed(&s, f64::NAN, 0.0).is_err());
    // φ is periodic: φ and φ + 2π give the same point.
    let a = LocalGeometry::seed(&s, 0.2, 0.5).unwrap();
    let b = LocalGeometry::seed(&s, 0.2, 0.5 + 6.0 * std::f64::consts::PI).unwrap();
    assert_relative_eq!((a.p - b.p).norm(), 0.0, epsilon = 1e-12);
}

#[test]
fn planes_have_zero_curvature_and_the_right_normal() {
    let p = Plane { height_m: 0.3 };
    let g = LocalGeometry::outward(&p, 1.0, -2.0).unwrap();
    assert_eq!(g.principal_curvatures(), [0.0, 0.0]);
    assert_relative_eq!(g.normal().z, 1.0);
    let slope = 0.4_f64;
    let az = 2.2_f64;
    let ip = InclinedPlane {
        slope_rad: slope,
        downhill_azimuth_rad: az,
        height_m: 0.0,
    };
    let g = LocalGeometry::outward(&ip, 0.7, 0.1).unwrap();
    let n = g.normal();
    // Normal tilts by the slope towards the downhill direction.
    assert_relative_eq!(n.z, slope.cos(), epsilon = 1e-14);
    assert_relative_eq!(n.x, slope.sin() * az.cos(), epsilon = 1e-14);
    assert_relative_eq!(n.y, slope.sin() * az.sin(), epsilon = 1e-14);
    let k = g.principal_curvatures();
    assert!(k[0].abs() < 1e-14 && k[1].abs() < 1e-14);
    // Non-orthogonal parametrisation: frame is still orthonormal and [g_u g_v] = [x y] M.
    let f = g.frame;
    assert_relative_eq!(
        (f.transpose() * f - nalgebra::Matrix3::identity()).norm(),
        0.0,
        epsilon = 1e-14
    );
    let xy = f.fixed_columns::<2>(0) * g.metric;
    assert_relative_eq!((xy.column(1) - g.tangent[1]).norm(), 0.0, epsilon = 1e-14);
}

/// Upper half of a cylinder of radius R about the y axis, as a formula terrain:
/// principal curvatures 1/R (across) and 0 (along the axis), textbook.
#[test]
fn cylinder_formula_terrain_has_textbook_curvatures() {
    let r = 2.0;
    let t = FormulaTerrain::parse("sqrt(2^2 - x^2) - 1").unwrap();
    for &x in &[0.0, 0.5, -1.3, 1.9] {
        let g = LocalGeometry::outward(&t, x, 0.4).unwrap();
        let k = g.principal_curvatures();
        assert_relative_eq!(k[0], 0.0, epsilon = 1e-12);
        assert_relative_eq!(k[1], 1.0 / r, epsilon = 1e-12);
        // Torsion-free symmetric K: the shape operator in an orthonormal basis.
        assert_relative_eq!(g.curvature[(0, 1)], g.curvature[(1, 0)], epsilon = 1e-12);
    }
    assert!(
        LocalGeometry::outward(&t, 2.5, 0.0).is_err(),
        "outside sqrt domain must be an error"
    );
}

/// Ellipsoid semi-axes (a, b, c): at the vertex (0, 0, c) the principal curvatures are c/a² and
/// c/b²; the Gaussian curvature everywhere is 1/(a²b²c² (x²/a⁴+y²/b⁴+z²/c⁴)²) (do Carmo 1976).
#[test]
fn spheroid_principal_curvatures_match_textbook() {
    let (a, c) = (0.3, 0.1);
    let s = Spheroid {
        radius_m: a,
        half_width_m: c,
    };
    for &(th, ph) in &[(0.0, 0.3), (0.5, 1.0), (-1.0, -2.0), (1.3, 0.0)] {
        let g = LocalGeometry::outward(&s, th, ph).unwrap();
        let k = g.principal_curvatures();
        let p = g.p;
        let q = p.x * p.x / a.powi(4) + p.y * p.y / a.powi(4) + p.z * p.z / c.powi(4);
        let kg = 1.0 / (a * a * a * a * c * c * q * q);
        assert_relative_eq!(k[0] * k[1], kg, max_relative = 1e-11);
        assert!(k[0] > 0.0);
    }
    // Equator: 1/a along the parallel and a/c² along the meridian.
    let g = LocalGeometry::outward(&s, 0.0, 0.7).unwrap();
    let k = g.principal_curvatures();
    assert_relative_eq!(k[0], 1.0 / a, max_relative = 1e-12);
    assert_relative_eq!(k[1], a / (c * c), max_relative = 1e-12);
}

/// Height-field curvature against the closed form: for z = h(x) (1-D), κ = −h''/(1+h'²)^{3/2}
/// (outward up normal, hill top convex ⇒ positive).
#[test]
fn sinusoid_curvature_matches_closed_form() {
    let s = Sinusoid {
        amplitude_m: 0.05,
        wavelength_m: 1.3,
        azimuth_rad: 0.0,
        phase_rad: 0.2,
    };
    let k = 2.0 * std::f64::consts::PI / 1.3;
    for &x in &[0.0, 0.3, 0.77, -1.1] {
        let g = LocalGeometry::outward(&s, x, 5.0).unwrap();
        let h1 = 0.05 * k * (k * x + 0.2).cos();
        let h2 = -0.05 * k * k * (k * x + 0.2).sin();
        let kappa = -h2 / (1.0 + h1 * h1).powf(1.5);
        assert_relative_eq!(g.curvature[(0, 0)], kappa, epsilon = 1e-12);
        assert_relative_eq!(g.curvature[(1, 1)], 0.0, epsilon = 1e-12);
    }
}

/// Central differences of the point, normal and frame against the AD values.
/// Error O(h²) with h = 1e-5: |g'''| h² ~ 1e-10 relative, so 1e-7 leaves margin for roundoff
/// (ε/h ~ 1e-11 · scale).
fn check_ad_vs_fd<S: Surface>(s: &S, u: f64, v: f64) {
    let g = LocalGeometry::outward(s, u, v).unwrap();
    let h = 1e-5;
    let at = |du: f64, dv: f64| {
        let uv = if g.swapped {
            [u + dv, v + du]
        } else {
            [u + du, v + dv]
        };
        LocalGeometry::outward(s, uv[0], uv[1]).unwrap()
    };
    for k in 0..2 {
        let (du, dv) = if k == 0 { (h, 0.0) } else { (0.0, h) };
        let gp = at(du, dv);
        let gm = at(-du, -dv);
        let dp = (gp.p - gm.p) / (2.0 * h);
        let dz = (gp.normal() - gm.normal()) / (2.0 * h);
        let dx = (gp.x_axis() - gm.x_axis()) / (2.0 * h);
        let dy = (gp.y_axis() - gm.y_axis()) / (2.0 * h);
        let scale = 1.0 + g.tangent[k].norm();
        assert!(
            (dp - g.tangent[k]).norm() < 1e-7 * scale,
            "{}: tangent",
            s.name()
        );
        assert!(
            (dz - g.dz[k]).norm() < 1e-6 * scale,
            "{}: dz {dz} vs {}",
            s.name(),
            g.dz[k]
        );
        assert!((dx - g.dx[k]).norm() < 1e-6 * scale, "{}: dx", s.name());
        assert!((dy - g.dy[k]).norm() < 1e-6 * scale, "{}: dy", s.name());
    }
}

#[test]
fn ad_agrees_with_finite_differences() {
    check_ad_vs_fd(&Sphere { radius_m: 0.3 }, 0.4, 1.0);
    check_ad_vs_fd(
        &Spheroid {
            radius_m: 0.3,
            half_width_m: 0.12,
        },
        -0.4,
        2.0,
    );
    check_ad_vs_fd(
        &RoundedWheel::new(0.15, 0.12, 0.02, 0.2).unwrap(),
        0.6,
        -1.0,
    );
    check_ad_vs_fd(
        &Sinusoid {
            amplitude_m: 0.1,
            wavelength_m: 2.0,
            azimuth_rad: 0.5,
            phase_rad: 0.0,
        },
        0.3,
        0.2,
    );
    let hills = GaussianHills {
        base_m: 0.0,
        hills: vec![
            GaussianHill {
                centre_m: [0.0, 0.0],
                height_m: 0.3,
                sigma_m: 0.8,
            },
            GaussianHill {
                centre_m: [1.0, -0.5],
                height_m: -0.2,
                sigma_m: 0.5,
            },
        ],
    };
    check_ad_vs_fd(&hills, 0.4, 0.3);
    check_ad_vs_fd(
        &FormulaTerrain::parse("0.1*sin(x)*cos(2*y) + 0.02*x^2").unwrap(),
        0.3,
        -0.7,
    );
}

#[test]
fn rounded_wheel_profile_meets_its_specification() {
    let (r, w, rs, rc) = (0.15, 0.12, 0.02, 0.2);
    let wheel = RoundedWheel::new(r, w, rs, rc).unwrap();
    let eq = LocalGeometry::outward(&wheel, 0.0, 0.3).unwrap();
    assert_relative_eq!(eq.p.xy().norm(), r, epsilon = 1e-14);
    let k = eq.principal_curvatures();
    // Across the tread: 1/R_c; around the wheel: 1/R.
    assert_relative_eq!(k[0], 1.0 / rc, max_relative = 1e-10);
    assert_relative_eq!(k[1], 1.0 / r, max_relative = 1e-10);
    // Near the pole the axial extent tends to W/2.
    let pole = wheel.point(std::f64::consts::FRAC_PI_2 - 1e-7, 0.0);
    assert_relative_eq!(pole[2], w / 2.0, epsilon = 1e-9);
    // Shoulder: the meridian radius of curvature at 45° is r_s plus the (tiny) bump tails.
    assert!((wheel.rho(std::f64::consts::FRAC_PI_4) - rs).abs() < 0.1 * rs);
    assert!(
        wheel.curvature_bounds().unwrap().min > 0.0,
        "strictly convex"
    );
    // An unattainable crown radius is rejected with the field name.
    let e = RoundedWheel::new(0.15, 0.12, 0.02, 1e-3).unwrap_err();
    assert!(e.to_string().contains("crown_radius_m"), "{e}");
}

#[test]
fn formula_parser_precedence_and_errors() {
    let f = |s: &str| FormulaTerrain::parse(s).unwrap().eval(2.0, 3.0);
    assert_eq!(f("-x^2"), -4.0);
    assert_eq!(f("2^3^2"), 512.0);
    assert_eq!(f("x*y - y/x + 1"), 6.0 - 1.5 + 1.0);
    assert_eq!(f("2^-1"), 0.5);
    assert!((f("sin(pi/2) + ln(e) + sqrt(x*8) + exp(0)") - 7.0).abs() < 1e-15);
    assert_eq!(f("1.5e-1*x"), 0.3);
    // Variable exponents go through exp(y ln x): exact up to rounding.
    assert!((f("x^y") - 8.0).abs() < 1e-14);
    let pos = |s: &str| match FormulaTerrain::parse(s).unwrap_err() {
        roverdyn_geometry::GeometryError::Formula { position, .. } => position,
        e => panic!("{e}"),
    };
    assert_eq!(pos("x + * y"), 4);
    assert_eq!(pos("sin(x"), 5);
    assert_eq!(pos("foo(x)"), 0);
    assert_eq!(pos("x y"), 2);
    assert_eq!(pos("2 + abs(x)"), 4);
}

#[test]
fn rounded_wheel_curvatures_match_its_profile_everywhere() {
    // The module's closed forms: 1/ρ(θ) along the meridian and cos θ / r(θ) along the parallel,
    // with r(θ) the distance from the axle; checked on the tread, the shoulder and the side
    // wall, where the jets carry the series' second derivatives.
    let wheel = RoundedWheel::new(0.15, 0.12, 0.02, 0.2).unwrap();
    for theta in [0.1, 0.5, 0.8, 1.1, 1.4] {
        let g = LocalGeometry::outward(&wheel, theta, 0.7).unwrap();
        let r = g.p.xy().norm();
        let mut k = g.principal_curvatures();
        k.sort_by(f64::total_cmp);
        let mut expected = [1.0 / wheel.rho(theta), theta.cos() / r];
        expected.sort_by(f64::total_cmp);
        for (a, b) in k.iter().zip(expected) {
            assert_relative_eq!(*a, b, max_relative = 1e-9);
        }
    }
}

/// A corrugation is a generalised cylinder: along its ridges it is straight, across them its
/// curvature is the profile's, κ = −h''(s)/(1 + h'(s)²)^{3/2} (do Carmo 1976, §1-5), whatever
/// the azimuth. At azimuth 0.5 rad both slopes h_x, h_y are non-zero, so the height-field
/// parametrisation is not orthogonal (g_u·g_v = h_x h_y) and the metric's off-diagonal term
/// enters K; the principal curvatures must still be (0, κ). Tolerance: rounding of terms of
/// size A k² ≈ 1.2 /m (1e-12).
#[test]
fn a_rotated_corrugation_keeps_the_curvatures_of_its_profile() {
    let (amp, wavelength, az) = (0.05, 1.3, 0.5_f64);
    let s = Sinusoid {
        amplitude_m: amp,
        wavelength_m: wavelength,
        azimuth_rad: az,
        phase_rad: 0.2,
    };
    let k = 2.0 * std::f64::consts::PI / wavelength;
    for &(x, y) in &[(0.3, -0.2), (0.77, -0.3), (-1.1, 0.9)] {
        let arc = x * az.cos() + y * az.sin();
        let h1 = amp * k * (k * arc + 0.2).cos();
        let h2 = -amp * k * k * (k * arc + 0.2).sin();
        let kappa = -h2 / (1.0 + h1 * h1).powf(1.5);
        let g = LocalGeometry::outward(&s, x, y).unwrap();
        assert!(
            g.tangent[0].dot(&g.tangent[1]).abs() > 1e-4,
            "orthogonal at ({x}, {y})"
        );
        let got = g.principal_curvatures();
        let want = if kappa < 0.0 {
            [kappa, 0.0]
        } else {
            [0.0, kappa]
        };
        for (a, b) in got.iter().zip(want) {
            assert_relative_eq!(*a, b, epsilon = 1e-12);
        }
        assert_relative_eq!(g.curvature[(0, 1)], g.curvature[(1, 0)], epsilon = 1e-12);
    }
}

/// A height field whose value is not finite (an overflowed formula, a corrupt DEM value).
struct InfiniteHeight;

impl HeightField for InfiniteHeight {
    fn name(&self) -> &'static str {
        "infinite"
    }
    fn height<D: Scalar>(&self, x: D, _y: D) -> D {
        x * 0.0 + f64::INFINITY
    }
    fn curvature_bounds(&self) -> Option<CurvatureBounds> {
        None
    }
}

#[test]
fn a_non_finite_point_is_an_error_not_a_frame() {
    // Its tangents (1, 0, 0) and (0, 1, 0) and its zero curvature are finite, so only the
    // point's own check can refuse it.
    match LocalGeometry::outward(&InfiniteHeight, 0.3, -0.2) {
        Err(GeometryError::NonFinite { what }) => assert_eq!(what, "infinite"),
        other => panic!("{other:?}"),
    }
}

/// `g(u, v) = (L u + L v, ε v, 0)` with L = 1e6 m: tangents of length 1e6 m whose angle is
/// ε/L = 1e-15 rad.
struct NearlyParallel;

impl Surface for NearlyParallel {
    fn name(&self) -> &'static str {
        "nearly_parallel"
    }
    fn point<D: Scalar>(&self, u: D, v: D) -> [D; 3] {
        [(u + v) * 1e6, v * 1e-9, u * 0.0]
    }
    fn domain(&self) -> Domain {
        Domain::UNBOUNDED
    }
    fn orientation(&self) -> Orientation {
        Orientation::Outward
    }
    fn curvature_bounds(&self) -> Option<CurvatureBounds> {
        None
    }
}

#[test]
fn nearly_parallel_tangents_are_judged_relative_to_their_length() {
    // Tangents longer than a metre are judged by their angle (|w| ≤ 1e-12 |g_v|): 1e-15 rad
    // is below the frame's resolution, so this is degenerate, not a frame built from the
    // 1e-9 m residue of a cancellation.
    match LocalGeometry::outward(&NearlyParallel, 0.0, 0.0) {
        Err(GeometryError::Degenerate { reason, .. }) => {
            assert_eq!(reason, "tangents are parallel")
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn a_sphere_near_its_pole_is_degenerate_where_it_is() {
    // B.8 at cos θ = 1e-13: |g_φ| = r cos θ = 1e-13 m on the unit sphere, and B.14's torsion
    // tan θ / r ≈ 1e13 /m. The parallel's tangent has no significant digits left, so the
    // geometry is refused at its parameters with the reason: in the seed's order (θ, φ) g_φ
    // is the second tangent, in the outward order (φ, θ) the first.
    let s = Sphere { radius_m: 1.0 };
    let theta = (1e-13_f64).acos();
    let reason = |g: Result<LocalGeometry, GeometryError>| match g {
        Err(GeometryError::Degenerate { u, reason, .. }) => {
            assert_eq!(u, theta);
            reason
        }
        other => panic!("{other:?}"),
    };
    assert_eq!(
        reason(LocalGeometry::seed(&s, theta, 0.4)),
        "tangents are parallel"
    );
    assert_eq!(
        reason(LocalGeometry::outward(&s, theta, 0.4)),
        "first tangent vanishes"
    );
}
