//! Obstacles: textbook curvatures, convexity of superellipsoids, one wheel touching the terrain
//! and several obstacles at once, and tracking through relative poses and adjoints (B.18–B.19).

use nalgebra::{Rotation3, Vector3};
use roverdyn_geometry::LocalGeometry;
use roverdyn_geometry::contact::{
    ContactCoords, Environment, InitialContactOptions, ProjectionOptions, WheelContacts,
};
use roverdyn_geometry::obstacle::Superellipsoid;
use roverdyn_geometry::shapes::{EnvironmentSurface, WheelSurface, single_contact_margin};
use roverdyn_geometry::terrain::Plane;
use roverdyn_geometry::wheel::Sphere;
use roverdyn_spatial::{Pose, Twist};
use std::f64::consts::FRAC_PI_2;

/// do Carmo (1976) §3-3: at the vertex (a, 0, 0) of the ellipsoid x²/a² + y²/b² + z²/c² = 1 the
/// principal curvatures are a/b² and a/c²; everywhere K_G = 1/(a²b²c² (x²/a⁴+y²/b⁴+z²/c⁴)²).
#[test]
fn ellipsoid_curvatures_are_textbook() {
    let (a, b, c) = (0.5, 0.3, 0.2);
    let e = Superellipsoid::ellipsoid([a, b, c]).unwrap();
    let g = LocalGeometry::outward(&e, 0.0, 0.0).unwrap();
    assert!((g.p - Vector3::new(a, 0.0, 0.0)).norm() < 1e-14);
    let k = g.principal_curvatures();
    assert!((k[0] - a / (b * b)).abs() < 1e-10 * k[0] || (k[0] - a / (c * c)).abs() < 1e-10);
    let mut want = [a / (b * b), a / (c * c)];
    want.sort_by(f64::total_cmp);
    assert!(
        (k[0] - want[0]).abs() < 1e-10 && (k[1] - want[1]).abs() < 1e-10,
        "{k:?} {want:?}"
    );
    for &(th, ph) in &[(0.3, 0.4), (-1.2, 2.0), (0.9, -2.8)] {
        let g = LocalGeometry::outward(&e, th, ph).unwrap();
        let p = g.p;
        let q = p.x * p.x / a.powi(4) + p.y * p.y / b.powi(4) + p.z * p.z / c.powi(4);
        let kg = 1.0 / (a * a * b * b * c * c * q * q);
        let k = g.principal_curvatures();
        assert!(
            (k[0] * k[1] - kg).abs() < 1e-9 * kg,
            "{} vs {kg}",
            k[0] * k[1]
        );
        // Outward: the normal points away from the centre.
        assert!(g.normal().dot(&p) > 0.0);
    }
}

/// The curvature bounds the single-contact check reads: for an ellipsoid, the principal
/// curvatures at its six vertices are a_i / a_j² (do Carmo 1976 §3-3, as above), the extremes
/// over the surface, so the bounds are the smallest and largest of them, by hand; every
/// sampled curvature lies inside. A superellipsoid with an exponent above 2 has flat face
/// centres (κ = 0) and no closed-form maximum: (0, ∞).
#[test]
fn curvature_bounds_are_the_vertex_curvatures_of_an_ellipsoid() {
    use roverdyn_geometry::Surface;
    let (a, b, c) = (0.5, 0.3, 0.2);
    let e = Superellipsoid::ellipsoid([a, b, c]).unwrap();
    let bounds = e.curvature_bounds().unwrap();
    // Smallest c/a² = 0.8 /m, largest a/c² = 12.5 /m.
    assert!((bounds.min - c / (a * a)).abs() < 1e-12, "{bounds:?}");
    assert!((bounds.max - a / (c * c)).abs() < 1e-12, "{bounds:?}");
    for i in 0..20 {
        for j in 0..20 {
            let th = -1.45 + 2.9 * i as f64 / 19.0;
            let ph = -3.1 + 6.2 * j as f64 / 19.0;
            let k = LocalGeometry::outward(&e, th, ph)
                .unwrap()
                .principal_curvatures();
            assert!(
                k[0] >= bounds.min - 1e-9 && k[1] <= bounds.max + 1e-9,
                "{k:?}"
            );
        }
    }
    for (p, q) in [(2, 4), (4, 4), (4, 8)] {
        let s = Superellipsoid::new([a, b, c], p, q).unwrap();
        let bounds = s.curvature_bounds().unwrap();
        assert_eq!(
            (bounds.min, bounds.max),
            (0.0, f64::INFINITY),
            "p = {p}, q = {q}"
        );
    }
}

/// An obstacle's azimuth φ is reported in [−π, π), where its parametrisation is written: a
/// foot below the rock's equator on its −z side has φ < 0.
#[test]
fn an_obstacle_reports_its_azimuth_in_the_principal_interval() {
    use roverdyn_geometry::contact::point_foot;
    let rock = EnvironmentSurface::Obstacle(Superellipsoid::sphere(0.3).unwrap());
    let c = Vector3::new(0.4, -0.2, -0.5);
    let foot = point_foot(&rock, c, Some([0.3, -2.0]), &ProjectionOptions::default()).unwrap();
    let phi = foot.uv[1];
    assert!(
        (-std::f64::consts::PI..std::f64::consts::PI).contains(&phi),
        "{phi}"
    );
    // d = (cos θ cos φ, sin θ, cos θ sin φ): φ = atan2(z, x) of the direction.
    assert!((phi - c.z.atan2(c.x)).abs() < 1e-9, "{phi}");
    assert!(
        (foot.point - c * (0.3 / c.norm())).norm() < 1e-9,
        "{foot:?}"
    );
}

/// A rounded box (exponents 8) is convex: every principal curvature ≥ 0 (up to rounding).
#[test]
fn rounded_box_is_convex_and_smooth() {
    let bx = Superellipsoid::new([0.4, 0.3, 0.2], 8, 8).unwrap();
    for i in 0..30 {
        for j in 0..30 {
            let th = -1.5 + 3.0 * i as f64 / 29.0;
            let ph = -3.1 + 6.2 * j as f64 / 29.0;
            let g = LocalGeometry::outward(&bx, th, ph).unwrap();
            let k = g.principal_curvatures();
            assert!(k[0] > -1e-9, "concave at ({th}, {ph}): {k:?}");
        }
    }
    assert!(
        Superellipsoid::new([0.4, 0.3, 0.2], 3, 3).is_err(),
        "odd exponent is not C²"
    );
    assert!(
        Superellipsoid::new([0.4, 0.3, 0.2], 4, 6).is_err(),
        "q must be a multiple of p"
    );
    assert!(Superellipsoid::new([0.4, -0.3, 0.2], 2, 2).is_err());
}

fn wheel_pose(c: Vector3<f64>) -> Pose {
    Pose::new(Rotation3::from_axis_angle(&Vector3::x_axis(), FRAC_PI_2), c)
}

fn environment() -> Environment {
    let rock = Superellipsoid::sphere(0.15).unwrap();
    let step = Superellipsoid::new([0.3, 0.3, 0.1], 8, 8).unwrap();
    let tilted = Pose::new(
        Rotation3::from_euler_angles(0.2, -0.1, 0.7),
        Vector3::new(-0.1, 1.2, 0.05),
    );
    Environment {
        surfaces: vec![
            (
                EnvironmentSurface::Plane(Plane { height_m: 0.0 }),
                Pose::identity(),
            ),
            (
                EnvironmentSurface::Obstacle(rock),
                Pose::from_translation(Vector3::new(0.409, 0.0, 0.1)),
            ),
            (EnvironmentSurface::Obstacle(step), tilted),
        ],
    }
}

/// A wheel resting on the ground while leaning on a rock: both are active, the far step is not.
#[test]
fn wheel_touches_terrain_and_an_obstacle_at_once() {
    let env = environment();
    let r = 0.3;
    let wheel = WheelSurface::Sphere(Sphere { radius_m: r });
    for (s, _) in &env.surfaces {
        assert!(single_contact_margin(s, &wheel).unwrap() > 0.0);
    }
    // Centre 1 mm below touching height; the rock 5 mm away, the step far away.
    let c = Vector3::new(0.0, 0.0, r - 0.001);
    let x = wheel_pose(c);
    let wc =
        WheelContacts::initialize(&env, &wheel, &x, &InitialContactOptions::default()).unwrap();
    let d_rock = (c - Vector3::new(0.409, 0.0, 0.1)).norm() - r - 0.15;
    assert!((wc.coords[0].distance_m + 0.001).abs() < 1e-9);
    assert!((wc.coords[1].distance_m - d_rock).abs() < 1e-9);
    assert!(d_rock > 0.0 && d_rock < 0.01 && wc.coords[2].distance_m > 0.1);
    let active = wc.active(&env, &wheel, &x, 0.01).unwrap();
    let ids: Vec<usize> = active.iter().map(|a| a.surface).collect();
    assert_eq!(ids, vec![0, 1], "{:?}", wc.coords);
    // World Gauss frames: terrain normal up; rock normal along (c_wheel − c_rock).
    let n_rock = active[1].frame_env_w.rotation * Vector3::z();
    let dir = (c - Vector3::new(0.409, 0.0, 0.1)).normalize();
    assert!((n_rock - dir).norm() < 1e-9);
}

fn add(c: &ContactCoords, k: &[f64; 6], h: f64) -> ContactCoords {
    ContactCoords {
        uv1: [c.uv1[0] + h * k[0], c.uv1[1] + h * k[1]],
        uv2: [c.uv2[0] + h * k[2], c.uv2[1] + h * k[3]],
        psi_rad: c.psi_rad + h * k[4],
        distance_m: c.distance_m + h * k[5],
    }
}

/// Constant spatial twist V_WB_W: the pose is X(t) = exp(t V) X(0), exact.
fn pose_at(t: f64, v: &Twist, x0: &Pose) -> Pose {
    roverdyn_spatial::exp(&(*v * t)) * *x0
}

/// Tracking through B.18–B.19 (obstacles at non-trivial world poses): RK4 on the contact
/// equations with the world twist mapped by Ad(X_EW), against warm-started projection.
/// RK4 h = 2 ms over 3 s: O(h⁴) ~ 1e-11; 1e-7 tolerance as in tests/contact.rs.
#[test]
fn obstacle_tracking_through_adjoints_matches_projection() {
    let env = environment();
    let wheel = WheelSurface::Sphere(Sphere { radius_m: 0.3 });
    let x0 = wheel_pose(Vector3::new(-0.3, 0.0, 0.32));
    // Rolling forward with a little yaw and vertical bounce (constant screw motion).
    let v_body = Twist::new(Vector3::new(0.1, 0.05, 0.3), Vector3::new(0.0, 0.0, 0.0));
    let v = Twist::new(
        v_body.angular(),
        Vector3::new(0.15, 0.02, -0.01) - v_body.angular().cross(&x0.translation),
    );
    let init =
        WheelContacts::initialize(&env, &wheel, &x0, &InitialContactOptions::default()).unwrap();
    let mut kin = init.clone();
    let mut proj = init;
    let h = 2e-3;
    let mut worst = 0.0_f64;
    for n in 0..1500 {
        let rate = |c: &[ContactCoords]| -> Vec<[f64; 6]> {
            let w = WheelContacts { coords: c.to_vec() };
            w.rates(&env, &wheel, &v)
                .unwrap()
                .iter()
                .map(|k| {
                    [
                        k.duv1[0],
                        k.duv1[1],
                        k.duv2[0],
                        k.duv2[1],
                        k.dpsi,
                        k.ddistance,
                    ]
                })
                .collect()
        };
        let c0 = kin.coords.clone();
        let k1 = rate(&c0);
        let c1: Vec<_> = c0
            .iter()
            .zip(&k1)
            .map(|(c, k)| add(c, k, 0.5 * h))
            .collect();
        let k2 = rate(&c1);
        let c2: Vec<_> = c0
            .iter()
            .zip(&k2)
            .map(|(c, k)| add(c, k, 0.5 * h))
            .collect();
        let k3 = rate(&c2);
        let c3: Vec<_> = c0.iter().zip(&k3).map(|(c, k)| add(c, k, h)).collect();
        let k4 = rate(&c3);
        for i in 0..c0.len() {
            let k: [f64; 6] = std::array::from_fn(|j| {
                (k1[i][j] + 2.0 * k2[i][j] + 2.0 * k3[i][j] + k4[i][j]) / 6.0
            });
            kin.coords[i] = add(&c0[i], &k, h);
        }
        let x = pose_at((n + 1) as f64 * h, &v, &x0);
        proj.project(&env, &wheel, &x, &ProjectionOptions::default())
            .unwrap();
        for (a, b) in kin.coords.iter().zip(&proj.coords) {
            worst = worst.max((a.distance_m - b.distance_m).abs());
        }
    }
    println!("obstacles via B.18-B.19: max |Δd| = {worst:.2e} m");
    assert!(worst < 1e-7, "{worst}");
}
