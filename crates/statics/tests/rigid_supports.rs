//! A rigid vehicle on locked wheels tips over an edge of its support polygon: θ_tip(ψ) =
//! atan(d(ψ) / h), d the distance from the centre of mass's foot to the polygon's edge along
//! the downhill direction (Papadopoulos & Rey 1996). Checked for a rectangle (closed form) and
//! a triangle (ray against edges), with the loads on level ground against the lever rule.

mod common;

use common::{G, centre_of_mass, rigid_vehicle, total_mass};
use nalgebra::Vector3;
use roverdyn_statics::{ContactSprings, StaticsError, loads, tipover};

/// The bisection locates edges to 1e-9 rad and the zero thresholds are 1e-9 of the weight, so
/// a closed form is met to far better than this; 1e-6 rad would still fail on any real error
/// in a lever arm (1 mm at these sizes is ~1e-3 rad).
const ANGLE_TOL_RAD: f64 = 1e-6;

const HEADINGS_DEG: std::ops::RangeInclusive<i32> = 0..=24;

fn heading_rad(k: i32) -> f64 {
    (15.0 * k as f64).to_radians()
}

#[test]
fn a_box_tips_at_atan_of_the_distance_to_its_edge_over_the_com_height_in_every_heading() {
    let (a, b) = (0.6, 0.45);
    let rig = rigid_vehicle(
        120.0,
        Vector3::new(0.0, 0.0, 0.7),
        &[
            ("fl", [a, b]),
            ("fr", [a, -b]),
            ("rl", [-a, b]),
            ("rr", [-a, -b]),
        ],
        3.0,
        0.15,
    );
    let h = centre_of_mass(&rig).z;
    for k in HEADINGS_DEG {
        let psi = heading_rad(k);
        let d = (a / psi.cos().abs()).min(b / psi.sin().abs());
        let expected = (d / h).atan();
        let got = tipover(&rig.rover(), psi).unwrap();
        assert!(
            (got.tipover_rad - expected).abs() < ANGLE_TOL_RAD,
            "heading {}°: {} rad, expected {expected} rad",
            15 * k,
            got.tipover_rad
        );
    }
}

#[test]
fn a_box_heading_downslope_lifts_its_rear_pair_at_the_tip() {
    let rig = rigid_vehicle(
        120.0,
        Vector3::new(0.0, 0.0, 0.7),
        &[
            ("fl", [0.6, 0.45]),
            ("fr", [0.6, -0.45]),
            ("rl", [-0.6, 0.45]),
            ("rr", [-0.6, -0.45]),
        ],
        3.0,
        0.15,
    );
    let got = tipover(&rig.rover(), 0.0).unwrap();
    assert_eq!(got.liftoffs[0].names, ["rl", "rr"]);
    assert!((got.liftoffs[0].slope_rad - got.tipover_rad).abs() < ANGLE_TOL_RAD);
}

/// The distance from `c` along the unit direction `u` to the first edge of the polygon
/// `vertices` it crosses (ray against each segment).
fn distance_to_edge(c: [f64; 2], u: [f64; 2], vertices: &[[f64; 2]]) -> f64 {
    let mut best = f64::INFINITY;
    for (k, p) in vertices.iter().enumerate() {
        let q = vertices[(k + 1) % vertices.len()];
        let e = [q[0] - p[0], q[1] - p[1]];
        // c + t u = p + s e, solved by Cramer's rule.
        let det = u[0] * (-e[1]) - u[1] * (-e[0]);
        if det.abs() < 1e-12 {
            continue;
        }
        let r = [p[0] - c[0], p[1] - c[1]];
        let t = (r[0] * (-e[1]) - r[1] * (-e[0])) / det;
        let s = (u[0] * r[1] - u[1] * r[0]) / det;
        if t > 0.0 && (-1e-12..=1.0 + 1e-12).contains(&s) {
            best = best.min(t);
        }
    }
    best
}

#[test]
fn a_three_point_support_tips_over_its_nearest_edge_along_the_downhill_direction() {
    let vertices = [[0.8, 0.1], [-0.4, 0.6], [-0.5, -0.5]];
    let rig = rigid_vehicle(
        80.0,
        Vector3::new(0.05, 0.02, 0.6),
        &[("a", vertices[0]), ("b", vertices[1]), ("c", vertices[2])],
        0.5,
        0.12,
    );
    let com = centre_of_mass(&rig);
    for k in HEADINGS_DEG {
        let psi = heading_rad(k);
        let d = distance_to_edge([com.x, com.y], [psi.cos(), psi.sin()], &vertices);
        let expected = (d / com.z).atan();
        let got = tipover(&rig.rover(), psi).unwrap();
        assert!(
            (got.tipover_rad - expected).abs() < ANGLE_TOL_RAD,
            "heading {}°: {} rad, expected {expected} rad",
            15 * k,
            got.tipover_rad
        );
    }
}

#[test]
fn level_loads_sum_to_the_weight_and_follow_the_lever_rule() {
    let a = 0.6;
    let rig = rigid_vehicle(
        120.0,
        Vector3::new(0.1, 0.0, 0.7),
        &[
            ("fl", [a, 0.45]),
            ("fr", [a, -0.45]),
            ("rl", [-a, 0.45]),
            ("rr", [-a, -0.45]),
        ],
        3.0,
        0.15,
    );
    let weight = total_mass(&rig) * G;
    let x_c = centre_of_mass(&rig).x;
    let n = loads(&rig.rover(), Vector3::new(0.0, 0.0, -G)).unwrap();
    // Σ N = W; pitch about the rear axle: 2 N_front 2a = W (a + x_c); left and right equal.
    let front = weight * (a + x_c) / (4.0 * a);
    let rear = weight * (a - x_c) / (4.0 * a);
    // Linear algebra on numbers of order 1e3: 1e-9 of the weight is round-off with margin.
    let tol = 1e-9 * weight;
    assert!((n.iter().sum::<f64>() - weight).abs() < tol);
    for (got, want) in n.iter().zip([front, front, rear, rear]) {
        assert!(
            (got - want).abs() < tol,
            "{n:?}: expected {front} front, {rear} rear"
        );
    }
}

#[test]
fn a_centre_of_mass_outside_the_wheels_cannot_stand_and_the_error_names_a_wheel() {
    let rig = rigid_vehicle(
        120.0,
        Vector3::new(1.0, 0.0, 0.7),
        &[
            ("fl", [0.6, 0.45]),
            ("fr", [0.6, -0.45]),
            ("rl", [-0.6, 0.45]),
            ("rr", [-0.6, -0.45]),
        ],
        3.0,
        0.15,
    );
    let err = tipover(&rig.rover(), 0.0).unwrap_err();
    let StaticsError::CannotStand { reason } = &err else {
        panic!("expected CannotStand, got {err:?}");
    };
    assert!(
        reason.contains("`rl`") && reason.contains("pull"),
        "{reason}"
    );
}

#[test]
fn bad_supports_are_refused_by_name() {
    let rig = rigid_vehicle(
        10.0,
        Vector3::new(0.0, 0.0, 0.3),
        &[("a", [0.5, 0.5]), ("b", [0.5, -0.5]), ("c", [-0.5, 0.0])],
        1.0,
        0.1,
    );
    let mut rover = rig.rover();
    rover.supports.clear();
    assert_eq!(tipover(&rover, 0.0).unwrap_err(), StaticsError::NoSupports);
    let mut rover = rig.rover();
    rover.supports[1].body = roverdyn_multibody::BodyId(99);
    let err = loads(&rover, Vector3::new(0.0, 0.0, -G)).unwrap_err();
    assert!(err.to_string().contains("support `b`"), "{err}");
    let mut rover = rig.rover();
    rover.supports[0].point_w.x = f64::NAN;
    assert!(
        tipover(&rover, 0.0)
            .unwrap_err()
            .to_string()
            .contains("support `a`")
    );
}

#[test]
fn a_wheel_free_to_roll_cannot_hold_the_rover_on_a_slope() {
    let rig = rigid_vehicle(
        10.0,
        Vector3::new(0.0, 0.0, 0.3),
        &[("a", [0.5, 0.5]), ("b", [0.5, -0.5]), ("c", [-0.5, 0.0])],
        1.0,
        0.1,
    );
    let mut rover = rig.rover();
    rover.locked.pop();
    // Level ground: a rolling wheel's contact moves across gravity, so the loads still stand.
    assert!(loads(&rover, Vector3::new(0.0, 0.0, -G)).is_ok());
    // Any slope along the wheel's travel: loads along gravity cannot stop it rolling.
    let got = tipover(&rover, 0.0).unwrap();
    assert!(got.tipover_rad < 1e-6, "{got:?}");
}

#[test]
fn supports_with_and_without_springs_are_refused() {
    let mut rig = rigid_vehicle(
        10.0,
        Vector3::new(0.0, 0.0, 0.3),
        &[("a", [0.5, 0.5]), ("b", [0.5, -0.5]), ("c", [-0.5, 0.0])],
        1.0,
        0.1,
    );
    rig.supports[0] = rig.supports[0].clone().on_springs(ContactSprings {
        normal_n_per_m: 1e5,
        tangential_n_per_m: 1e5,
        friction_coefficient: 1.0,
    });
    assert_eq!(
        tipover(&rig.rover(), 0.0).unwrap_err(),
        StaticsError::MixedSupports {
            on_springs: 1,
            supports: 3
        }
    );
}
