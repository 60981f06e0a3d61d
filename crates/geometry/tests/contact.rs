//! Initial contact (seed eq. 3 / B.17) against closed-form and independent solutions, and the
//! two tracking methods against each other along long random smooth trajectories.

use nalgebra::{Rotation3, Vector3};
use num_dual::{Dual64, DualNum};
use roverdyn_geometry::contact::{
    ContactCoords, InitialContactOptions, ProjectionOptions, contact_rate, initial_contact, project,
};
use roverdyn_geometry::obstacle::Superellipsoid;
use roverdyn_geometry::terrain::{GaussianHill, GaussianHills, InclinedPlane, Plane, Sinusoid};
use roverdyn_geometry::wheel::{RoundedWheel, Sphere, Spheroid};
use roverdyn_geometry::{HeightField, LocalGeometry, Surface};
use roverdyn_spatial::{Pose, Twist};
use std::f64::consts::FRAC_PI_2;

/// Wheel pose with the surface's z (axle) along world −y, centre at `c`.
fn wheel_pose(c: Vector3<f64>) -> Pose {
    Pose::new(Rotation3::from_axis_angle(&Vector3::x_axis(), FRAC_PI_2), c)
}

fn opts() -> InitialContactOptions {
    InitialContactOptions::default()
}

// Newton converges quadratically to a step of < 1e-12 m; 1e-9 m is the brief's requirement and
// leaves three orders of margin for the conditioning of D·n.
const TOL_M: f64 = 1e-9;

#[test]
fn sphere_over_plane() {
    let r = 0.3;
    let plane = Plane { height_m: 0.1 };
    let c = Vector3::new(1.2, -0.7, 0.55);
    let sol = initial_contact(&plane, &Sphere { radius_m: r }, &wheel_pose(c), &opts()).unwrap();
    assert!(
        (sol.coords.distance_m - (0.55 - 0.1 - r)).abs() < TOL_M,
        "{sol:?}"
    );
    assert!((sol.coords.uv1[0] - 1.2).abs() < TOL_M && (sol.coords.uv1[1] + 0.7).abs() < TOL_M);
    // Gauss frames: z axes opposite (pointing towards each other), wheel point at the bottom.
    let z1 = sol.frame1.rotation * Vector3::z();
    let z2 = sol.frame2.rotation * Vector3::z();
    assert!((z1 - Vector3::z()).norm() < 1e-12 && (z1 + z2).norm() < 1e-12);
    assert!((sol.frame2.translation - (c - Vector3::z() * r)).norm() < TOL_M);
}

#[test]
fn sphere_penetrating_plane_gives_negative_distance() {
    let sol = initial_contact(
        &Plane { height_m: 0.0 },
        &Sphere { radius_m: 0.25 },
        &wheel_pose(Vector3::new(0.0, 0.0, 0.24)),
        &opts(),
    )
    .unwrap();
    assert!((sol.coords.distance_m + 0.01).abs() < TOL_M, "{sol:?}");
}

#[test]
fn sphere_over_inclined_plane() {
    let (slope, az, r) = (0.5_f64, 0.8_f64, 0.2);
    let ip = InclinedPlane {
        slope_rad: slope,
        downhill_azimuth_rad: az,
        height_m: 0.05,
    };
    let c = Vector3::new(0.4, 0.3, 0.6);
    let sol = initial_contact(&ip, &Sphere { radius_m: r }, &wheel_pose(c), &opts()).unwrap();
    // Plane n·x = n·p0 with n = (sin s cos a, sin s sin a, cos s), p0 = (0, 0, 0.05).
    let n = Vector3::new(slope.sin() * az.cos(), slope.sin() * az.sin(), slope.cos());
    let dist_centre = n.dot(&(c - Vector3::new(0.0, 0.0, 0.05)));
    assert!(
        (sol.coords.distance_m - (dist_centre - r)).abs() < TOL_M,
        "{sol:?}"
    );
    let foot = c - n * dist_centre;
    assert!((sol.frame1.translation - foot).norm() < TOL_M);
}

/// Independent reference: by symmetry (centre on the hill's x axis) the terrain point is
/// (x, 0, h(x)); solve f'(x) = (x − cx) + (h − cz) h' = 0 by bisection to machine precision
/// with hand-written derivatives, then d = |c − q| − r.
#[test]
fn sphere_over_gaussian_hill_matches_independent_1d_solve() {
    let (hh, s, r) = (0.4, 0.6, 0.25);
    let hill = GaussianHills {
        base_m: 0.0,
        hills: vec![GaussianHill {
            centre_m: [0.0, 0.0],
            height_m: hh,
            sigma_m: s,
        }],
    };
    let c = Vector3::new(0.7, 0.0, 0.65);
    let h = |x: f64| hh * (-x * x / (2.0 * s * s)).exp();
    let dh = |x: f64| -x / (s * s) * h(x);
    let g = |x: f64| (x - c.x) + (h(x) - c.z) * dh(x);
    let (mut a, mut b) = (0.0, c.x);
    assert!(g(a) * g(b) < 0.0);
    for _ in 0..200 {
        let m = 0.5 * (a + b);
        if g(a) * g(m) <= 0.0 { b = m } else { a = m }
    }
    let x = 0.5 * (a + b);
    let d_ref = ((x - c.x).powi(2) + (h(x) - c.z).powi(2)).sqrt() - r;
    let sol = initial_contact(&hill, &Sphere { radius_m: r }, &wheel_pose(c), &opts()).unwrap();
    assert!(
        (sol.coords.distance_m - d_ref).abs() < TOL_M,
        "{} vs {d_ref}",
        sol.coords.distance_m
    );
    assert!((sol.coords.uv1[0] - x).abs() < 1e-8 && sol.coords.uv1[1].abs() < 1e-8);
}

#[test]
fn non_spherical_wheels_over_plane() {
    let c = Vector3::new(0.0, 0.0, 0.5);
    let plane = Plane { height_m: 0.0 };
    let sph = Spheroid {
        radius_m: 0.2,
        half_width_m: 0.08,
    };
    let sol = initial_contact(&plane, &sph, &wheel_pose(c), &opts()).unwrap();
    assert!((sol.coords.distance_m - 0.3).abs() < TOL_M);
    let rw = RoundedWheel::new(0.2, 0.15, 0.02, 0.3).unwrap();
    let sol = initial_contact(&plane, &rw, &wheel_pose(c), &opts()).unwrap();
    assert!((sol.coords.distance_m - 0.3).abs() < TOL_M);
    // Tilted (cambered) rounded wheel: check against a brute-force minimum of the height of
    // the wheel surface over a fine grid (reference accurate to ~1e-6 m).
    let tilt = Pose::new(
        Rotation3::from_axis_angle(&Vector3::x_axis(), FRAC_PI_2 + 0.6),
        c,
    );
    let sol = initial_contact(&plane, &rw, &tilt, &opts()).unwrap();
    let mut zmin = f64::INFINITY;
    for i in 0..600 {
        for j in 0..600 {
            let th = -1.55 + 3.1 * i as f64 / 599.0;
            let ph = -std::f64::consts::PI + std::f64::consts::TAU * j as f64 / 599.0;
            let p = rw.point(th, ph);
            zmin = zmin.min(tilt.transform_point(&Vector3::new(p[0], p[1], p[2])).z);
        }
    }
    assert!(sol.coords.distance_m <= zmin + 1e-12 && sol.coords.distance_m > zmin - 1e-4);
}

#[test]
fn sphere_wheel_against_spherical_rock() {
    let rock = Superellipsoid::sphere(0.3).unwrap();
    let c = Vector3::new(0.35, 0.1, 0.4);
    let sol = initial_contact(&rock, &Sphere { radius_m: 0.2 }, &wheel_pose(c), &opts()).unwrap();
    assert!(
        (sol.coords.distance_m - (c.norm() - 0.5)).abs() < TOL_M,
        "{sol:?}"
    );
}

/// A smooth pose trajectory of the wheel, generic so that Dual64 gives its exact derivative:
/// centre (x, y, z) and Euler angles (yaw a, camber b, roll c), R = Rz(a) Rx(b) Ry(c) R0.
fn trajectory<D: DualNum<Primitive = f64> + Copy, H: HeightField>(
    t: D,
    terrain: &H,
    r: f64,
    seed: f64,
) -> [D; 6] {
    let x = t * 0.4 + (t * (0.9 + 0.1 * seed)).sin() * 0.1;
    let y = (t * (0.6 + 0.05 * seed)).sin() * 0.3;
    // Height follows the terrain under the centre, with lift-off and slight overlap.
    let z = terrain.height(x, y) + r + (t * (2.1 + 0.3 * seed)).sin() * 0.03 + 0.01;
    let a = (t * 0.5).sin() * 0.4;
    let b = (t * (0.7 + 0.1 * seed)).sin() * 0.15;
    let c = t * (0.4 / r) + (t * 1.3).sin() * 0.2;
    [x, y, z, a, b, c]
}

fn pose_and_twist<H: HeightField>(t: f64, terrain: &H, r: f64, seed: f64) -> (Pose, Twist) {
    let q = trajectory(Dual64::new(t, 1.0), terrain, r, seed);
    let re: Vec<f64> = q.iter().map(|d| d.re).collect();
    let dq: Vec<f64> = q.iter().map(|d| d.eps).collect();
    let rz = Rotation3::from_axis_angle(&Vector3::z_axis(), re[3]);
    let rx = Rotation3::from_axis_angle(&Vector3::x_axis(), re[4]);
    let ry = Rotation3::from_axis_angle(&Vector3::y_axis(), re[5]);
    let r0 = Rotation3::from_axis_angle(&Vector3::x_axis(), FRAC_PI_2);
    let p = Vector3::new(re[0], re[1], re[2]);
    // Spatial angular velocity of Rz(a) Rx(b) Ry(c) R0: ȧ e_z + ḃ Rz e_x + ċ Rz Rx e_y.
    let w = Vector3::z() * dq[3] + rz * Vector3::x() * dq[4] + (rz * rx) * Vector3::y() * dq[5];
    let pdot = Vector3::new(dq[0], dq[1], dq[2]);
    (
        Pose::new(rz * rx * ry * r0, p),
        Twist::new(w, pdot - w.cross(&p)),
    )
}

fn add(c: &ContactCoords, k: &[f64; 6], h: f64) -> ContactCoords {
    ContactCoords {
        uv1: [c.uv1[0] + h * k[0], c.uv1[1] + h * k[1]],
        uv2: [c.uv2[0] + h * k[2], c.uv2[1] + h * k[3]],
        psi_rad: c.psi_rad + h * k[4],
        distance_m: c.distance_m + h * k[5],
    }
}

/// Integrates the contact equations with a fixed-step RK4 and compares with warm-started
/// projection at every step; returns the largest discrepancy in (p₁ [m], p₂ [m], ψ [rad],
/// d [m]) and the distance range visited.
fn compare_tracking<H: HeightField, W: Surface>(
    terrain: &H,
    wheel: &W,
    r: f64,
    seed: f64,
    t_end: f64,
    h: f64,
) -> ([f64; 4], [f64; 2]) {
    let rate = |t: f64, c: &ContactCoords| -> [f64; 6] {
        let (_, v) = pose_and_twist(t, terrain, r, seed);
        let k = contact_rate(terrain, wheel, c, &v).unwrap();
        [
            k.duv1[0],
            k.duv1[1],
            k.duv2[0],
            k.duv2[1],
            k.dpsi,
            k.ddistance,
        ]
    };
    let (x0, _) = pose_and_twist(0.0, terrain, r, seed);
    let init = initial_contact(terrain, wheel, &x0, &InitialContactOptions::default()).unwrap();
    let mut ck = init.coords;
    let mut cp = init.coords;
    let popts = ProjectionOptions::default();
    let mut worst = [0.0_f64; 4];
    let mut drange = [f64::INFINITY, -f64::INFINITY];
    let steps = (t_end / h).round() as usize;
    for n in 0..steps {
        let t = n as f64 * h;
        let k1 = rate(t, &ck);
        let k2 = rate(t + 0.5 * h, &add(&ck, &k1, 0.5 * h));
        let k3 = rate(t + 0.5 * h, &add(&ck, &k2, 0.5 * h));
        let k4 = rate(t + h, &add(&ck, &k3, h));
        let k: [f64; 6] =
            std::array::from_fn(|i| (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]) / 6.0);
        ck = add(&ck, &k, h);
        let (x, _) = pose_and_twist(t + h, terrain, r, seed);
        cp = project(terrain, wheel, &x, cp.uv1, cp.uv2, &popts)
            .unwrap()
            .coords;
        let pt = |s: &dyn Fn(f64, f64) -> Vector3<f64>, uv: [f64; 2]| s(uv[0], uv[1]);
        let p1 = |u: f64, v: f64| LocalGeometry::outward(terrain, u, v).unwrap().p;
        let p2 = |u: f64, v: f64| LocalGeometry::outward(wheel, u, v).unwrap().p;
        let e1 = (pt(&p1, ck.uv1) - pt(&p1, cp.uv1)).norm();
        let e2 = (pt(&p2, ck.uv2) - pt(&p2, cp.uv2)).norm();
        let dpsi = (ck.psi_rad - cp.psi_rad + std::f64::consts::PI)
            .rem_euclid(std::f64::consts::TAU)
            - std::f64::consts::PI;
        let ed = (ck.distance_m - cp.distance_m).abs();
        for (w, e) in worst.iter_mut().zip([e1, e2, dpsi.abs(), ed]) {
            *w = w.max(e);
        }
        drange = [drange[0].min(cp.distance_m), drange[1].max(cp.distance_m)];
    }
    (worst, drange)
}

/// RK4 with h = 2 ms over 12 s: global error O(h⁴) ≈ (2e-3)⁴ · C ~ 1e-11 · C for rates of
/// order 1; we require 1e-7 (m, rad), which leaves margin for C ~ 1e3 from the curvature terms
/// and still fails for any sign or factor error in the contact equations (those give O(1e-2)).
#[test]
fn kinematics_and_projection_agree_on_gaussian_hills_with_sphere() {
    let hills = GaussianHills {
        base_m: 0.0,
        hills: vec![
            GaussianHill {
                centre_m: [1.5, 0.2],
                height_m: 0.25,
                sigma_m: 0.7,
            },
            GaussianHill {
                centre_m: [3.0, -0.4],
                height_m: -0.15,
                sigma_m: 0.9,
            },
        ],
    };
    let (worst, dr) = compare_tracking(&hills, &Sphere { radius_m: 0.3 }, 0.3, 0.0, 12.0, 2e-3);
    println!(
        "sphere/hills: max |Δp1| {:.2e} m, |Δp2| {:.2e} m, |Δψ| {:.2e} rad, |Δd| {:.2e} m; d in [{:.3}, {:.3}]",
        worst[0], worst[1], worst[2], worst[3], dr[0], dr[1]
    );
    assert!(
        dr[0] < 0.0 && dr[1] > 0.02,
        "trajectory must both overlap and lift off"
    );
    assert!(worst.iter().all(|w| *w < 1e-7), "{worst:?}");
}

#[test]
fn kinematics_and_projection_agree_on_sinusoid_with_rounded_wheel() {
    let s = Sinusoid {
        amplitude_m: 0.05,
        wavelength_m: 1.5,
        azimuth_rad: 0.3,
        phase_rad: 0.0,
    };
    let rw = RoundedWheel::new(0.2, 0.15, 0.02, 0.25).unwrap();
    let (worst, dr) = compare_tracking(&s, &rw, 0.2, 1.0, 12.0, 2e-3);
    println!(
        "rounded/sinusoid: max |Δp1| {:.2e} m, |Δp2| {:.2e} m, |Δψ| {:.2e} rad, |Δd| {:.2e} m; d in [{:.3}, {:.3}]",
        worst[0], worst[1], worst[2], worst[3], dr[0], dr[1]
    );
    assert!(worst.iter().all(|w| *w < 1e-7), "{worst:?}");
}

#[test]
fn relative_curvature_failure_is_reported() {
    // A wheel in a pit tighter than itself: terrain curvature −1/0.1 m, wheel 1/0.3 m.
    let pit = GaussianHills {
        base_m: 0.0,
        hills: vec![GaussianHill {
            centre_m: [0.0, 0.0],
            height_m: -0.5,
            sigma_m: 0.05,
        }],
    };
    let sphere = Sphere { radius_m: 0.3 };
    let margin = roverdyn_geometry::shapes::single_contact_margin(&pit, &sphere).unwrap();
    assert!(margin < 0.0, "static check must flag the pair");
    let x = wheel_pose(Vector3::new(0.0, 0.0, 0.1));
    // Projection onto the pit bottom: the sphere's bottom over the pit bottom is a saddle.
    let res = project(
        &pit,
        &sphere,
        &x,
        [0.0, 0.0],
        [0.0, -FRAC_PI_2],
        &ProjectionOptions::default(),
    );
    assert!(
        matches!(
            res,
            Err(roverdyn_geometry::GeometryError::RelativeCurvature { .. })
        ),
        "{res:?}"
    );
}

/// Multi-start: a sphere placed at pseudo-random positions above several hills must find the
/// global closest pair. Reference: d = min over terrain points q of |c − q| − r (exact for a
/// sphere), from a 401 × 401 grid scan followed by a local 2-D Newton-free pattern refinement;
/// the grid reference is accurate to ~1e-7 m here, hence the 1e-6 tolerance.
#[test]
fn multi_start_finds_the_global_closest_pair_over_hills() {
    let hills = GaussianHills {
        base_m: 0.0,
        hills: vec![
            GaussianHill {
                centre_m: [0.0, 0.0],
                height_m: 0.3,
                sigma_m: 0.4,
            },
            GaussianHill {
                centre_m: [0.9, 0.3],
                height_m: 0.25,
                sigma_m: 0.35,
            },
            GaussianHill {
                centre_m: [0.2, -0.8],
                height_m: 0.35,
                sigma_m: 0.45,
            },
        ],
    };
    let r = 0.3;
    let mut seed = 12345_u64;
    let mut rnd = || {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (seed >> 11) as f64 / (1u64 << 53) as f64
    };
    for _ in 0..5 {
        let c = Vector3::new(-0.3 + 1.2 * rnd(), -0.9 + 1.2 * rnd(), 0.65 + 0.2 * rnd());
        let dist = |x: f64, y: f64| (c - Vector3::new(x, y, hills.height(x, y))).norm();
        let (mut bx, mut by, mut bd) = (0.0, 0.0, f64::INFINITY);
        for i in 0..401 {
            for j in 0..401 {
                let (x, y) = (
                    c.x - 1.0 + 2.0 * i as f64 / 400.0,
                    c.y - 1.0 + 2.0 * j as f64 / 400.0,
                );
                let d = dist(x, y);
                if d < bd {
                    (bx, by, bd) = (x, y, d);
                }
            }
        }
        let mut step = 0.005;
        while step > 1e-10 {
            let mut moved = false;
            for (dx, dy) in [(step, 0.0), (-step, 0.0), (0.0, step), (0.0, -step)] {
                let d = dist(bx + dx, by + dy);
                if d < bd {
                    (bx, by, bd, moved) = (bx + dx, by + dy, d, true);
                }
            }
            if !moved {
                step *= 0.5;
            }
        }
        let sol =
            initial_contact(&hills, &Sphere { radius_m: r }, &wheel_pose(c), &opts()).unwrap();
        assert!(
            (sol.coords.distance_m - (bd - r)).abs() < 1e-6,
            "c = {c:?}: {} vs {}",
            sol.coords.distance_m,
            bd - r
        );
    }
}

/// The contact coordinates of a pair determine the pair's relative pose (seed §3.3:
/// X_12 = X_1C1 · X_C1C2 · X_2C2⁻¹), so the coordinates found for a pose must give that pose
/// back, rotation and translation, on curved surfaces and with the wheel turned about every
/// axis (ψ ≠ 0).
#[test]
fn contact_coordinates_give_back_the_pose_they_came_from() {
    use roverdyn_geometry::contact::pose_from_coords;
    let hills = GaussianHills {
        base_m: 0.05,
        hills: vec![GaussianHill {
            centre_m: [0.3, -0.2],
            height_m: 0.2,
            sigma_m: 0.5,
        }],
    };
    let wheel = RoundedWheel::new(0.25, 0.1, 0.03, 0.3).unwrap();
    for (k, t) in [0.0, 1.7, 3.1, 5.6].into_iter().enumerate() {
        let (x_12, _) = pose_and_twist(t, &hills, 0.25, k as f64);
        let sol = initial_contact(&hills, &wheel, &x_12, &opts()).unwrap();
        let back = pose_from_coords(&hills, &wheel, &sol.coords).unwrap();
        // The matrices' difference, not the angle of R_backᵀR: acos near 1 turns round-off of
        // 1e-16 into 1e-8 rad.
        let dr = (back.rotation.matrix() - x_12.rotation.matrix()).norm();
        let dp = (back.translation - x_12.translation).norm();
        assert!(
            dr < 1e-9 && dp < TOL_M,
            "t = {t}: {dr} rad, {dp} m, {sol:?}"
        );
    }
}
