//! The path-following prediction (`tipover_along_path`) against closed forms: a rigid box on
//! stiff contact springs tips over an edge of its support polygon at atan(d/h), less the tilt
//! its springs' own deflection gives it; on slippery wheels it slides at atan μ.

mod common;

use common::{G, centre_of_mass, rigid_vehicle, total_mass, with_springs};
use nalgebra::Vector3;
use roverdyn_statics::{ContactSprings, loads, tipover, tipover_along_path};

const HEADINGS_DEG: std::ops::RangeInclusive<i32> = 0..=24;

fn heading_rad(k: i32) -> f64 {
    (15.0 * k as f64).to_radians()
}

fn springs(friction_coefficient: f64) -> ContactSprings {
    ContactSprings {
        normal_n_per_m: 3.2e5,
        tangential_n_per_m: 3.2e5,
        friction_coefficient,
    }
}

fn box_on_springs(a: f64, b: f64, mu: f64) -> common::Rig {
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
    with_springs(rig, springs(mu))
}

/// At the tip the whole weight W stands on the downhill edge's two wheels (one, at a corner
/// heading): each sinks at most W cos θ / k, the uphill ones not at all, and the polygon's
/// shortest span (2b = 0.9 m) is what that sinkage tilts the box by most. The tip comes earlier
/// by at most atan(W / (k · 2b)), and the locating step adds 0.01°.
#[test]
fn a_box_on_springs_tips_at_atan_of_d_over_h_less_its_springs_tilt() {
    let (a, b) = (0.6, 0.45);
    let rig = box_on_springs(a, b, 4.0);
    let h = centre_of_mass(&rig).z;
    let weight = total_mass(&rig) * G;
    let tilt = (weight / (3.2e5 * 2.0 * b)).atan();
    for k in HEADINGS_DEG {
        let psi = heading_rad(k);
        let d = (a / psi.cos().abs()).min(b / psi.sin().abs());
        let expected = (d / h).atan();
        let got = tipover_along_path(&rig.rover(), psi).unwrap().tipover_rad;
        assert!(
            got <= expected + 0.01f64.to_radians() && got >= expected - tilt - 0.01f64.to_radians(),
            "heading {}°: {got} rad, expected {expected} rad less at most {tilt} rad",
            15 * k,
        );
    }
}

/// μ = 0.3 < b/h: the box slides before it can tip, at μ W cos θ = W sin θ, in every heading.
/// The springs slide once they carry μ N, so the slope is located to the search's 0.01°.
#[test]
fn a_box_on_slippery_wheels_slides_at_atan_mu() {
    let mu = 0.3;
    let rig = box_on_springs(0.6, 0.45, mu);
    for k in HEADINGS_DEG {
        let got = tipover_along_path(&rig.rover(), heading_rad(k))
            .unwrap()
            .tipover_rad;
        assert!(
            (got - f64::atan(mu)).abs() < 0.011f64.to_radians(),
            "heading {}°: {got} rad, expected atan μ = {} rad",
            15 * k,
            f64::atan(mu)
        );
    }
}

/// A rover on springs is asked of `tipover` and `loads` as of the path: the same prediction, and
/// on level ground loads that carry the weight (the springs' equilibrium, to the descent's 1e-7
/// of the weight per motion) and follow the box's symmetry.
#[test]
fn tipover_and_loads_on_springs_are_the_paths() {
    let rig = box_on_springs(0.6, 0.45, 4.0);
    for psi in [0.0, 0.7] {
        assert_eq!(
            tipover(&rig.rover(), psi).unwrap(),
            tipover_along_path(&rig.rover(), psi).unwrap()
        );
    }
    let weight = total_mass(&rig) * G;
    let n = loads(&rig.rover(), Vector3::new(0.0, 0.0, -G)).unwrap();
    assert!(
        (n.iter().sum::<f64>() - weight).abs() < 1e-6 * weight,
        "{n:?}"
    );
    for load in &n {
        assert!((load - weight / 4.0).abs() < 1e-6 * weight, "{n:?}");
    }
}
