//! What the climb tests share: a test scenario of `tests/data` as a climb setup, and where a
//! wheel meets the step's rounded edge.

use roverdyn_climb::variant::{BURY_M, STEP_EXPONENT};
use roverdyn_climb::{ClimbSetup, ObstacleKind, RoverLayout, Track};
use std::path::Path;

/// The climb of `tests/data/{file}` with `sets` overrides (`KEY=VALUE`) at `obstacle` in
/// `track`, the obstacle's friction `mu`.
pub fn setup(
    file: &str,
    obstacle: ObstacleKind,
    track: Track,
    mu: f64,
    sets: &[&str],
) -> ClimbSetup {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(file);
    let text = std::fs::read_to_string(&path).unwrap();
    let overrides: Vec<_> = sets
        .iter()
        .map(|s| roverdyn_scenario::Override::parse(s).unwrap())
        .collect();
    let scenario = roverdyn_scenario::parse_spec_with(&path, &text, &overrides)
        .and_then(|s| s.build())
        .expect("the test scenario builds");
    let layout = RoverLayout::of(&scenario).expect("it has wheels and a drive");
    ClimbSetup {
        base: scenario.spec.clone(),
        layout,
        obstacle,
        track,
        friction_coefficient: mu,
    }
}

/// How far below the top of a step of height `height_m` and half length `half_length_m` its
/// rounded edge's normal is `alpha_rad` from the vertical [m].
///
/// The step is a rounded box (`|x/a|^p + |z/c|^p = 1` in the wheel's plane, p = 40, half
/// length a, half height c = (H + bury)/2, top at H). On the profile, x = a s, z = c u with
/// s^p + u^p = 1, the normal is ∝ (s^{p−1}/a, u^{p−1}/c), so tan α = (c/a)(s/u)^{p−1},
/// s/u = (a tan α / c)^{1/(p−1)} and u = (1 + (s/u)^p)^{−1/p}: the point lies c (1 − u) below
/// the top.
pub fn edge_depth_m(height_m: f64, half_length_m: f64, alpha_rad: f64) -> f64 {
    let p = f64::from(STEP_EXPONENT);
    let c = 0.5 * (height_m + BURY_M);
    let ratio = (half_length_m * alpha_rad.tan() / c).powf(1.0 / (p - 1.0));
    let u = (1.0 + ratio.powf(p)).powf(-1.0 / p);
    c * (1.0 - u)
}

/// The quasi-static step limit of a rigid two-axle rover whose every wheel is driven and has
/// the torque to slip, with the CoM on the axle line midway between the axles: the height at
/// which the rear wheels, at the foot of the step and pulled by the front wheels on the
/// plateau, can no longer lift onto its edge. Returns `(H [m], α [rad])`.
///
/// Statics in the rover's plane of symmetry (each axle's two wheels as one), wheelbase L,
/// wheel radius r, weight W, the obstacle's friction μ_e (edge and plateau), φ_e = atan μ_e.
/// The rear wheels touch only the edge, where its normal is α from the vertical; slipping, the
/// edge gives them N along the normal and μ_e N along the tangent, so its force has
/// horizontal to vertical parts −tan(α − φ_e) : 1 (backwards once α > φ_e). The front wheels
/// on the plateau give the pull, at most μ_e times their load. The rover is pitched by θ,
/// sin θ = H / L. Moments about the front wheels' contact give the rear's vertical load
/// f_z (L cos θ − r sin α + δ tan(α − φ_e)) = W (L/2) cos θ, with δ how far below the plateau
/// the rear contact lies ([`edge_depth_m`]); horizontal balance needs the pull
/// f_z tan(α − φ_e) ≤ μ_e (W − f_z). The limit is the α where they are equal, and the wheel's
/// centre, r above the ground, puts the step at H = r (1 − cos α) + δ.
///
/// The same statics with the front wheels at the edge, pushed by the rear ones on the
/// ground, gives a higher limit on this rover (the front axle is the lighter one while it
/// climbs), so the rear axle decides.
pub fn two_axle_rear_limit(
    wheelbase_m: f64,
    radius_m: f64,
    mu_edge: f64,
    half_length_m: f64,
) -> (f64, f64) {
    let (l, r) = (wheelbase_m, radius_m);
    let height = |alpha: f64| {
        let mut h = r * (1.0 - alpha.cos());
        for _ in 0..50 {
            h = r * (1.0 - alpha.cos()) + edge_depth_m(h, half_length_m, alpha);
        }
        h
    };
    // The pull the front can give less the pull the rear needs, per unit weight.
    let margin = |alpha: f64| {
        let h = height(alpha);
        let cos_theta = (1.0 - (h / l).powi(2)).sqrt();
        let t = (alpha - mu_edge.atan()).tan();
        let delta = edge_depth_m(h, half_length_m, alpha);
        let fz = 0.5 * l * cos_theta / (l * cos_theta - r * alpha.sin() + delta * t);
        mu_edge * (1.0 - fz) - fz * t
    };
    // Bisection between a climbable α (the edge's friction cone alone holds the wheel) and a
    // vertical face.
    let (mut lo, mut hi) = (mu_edge.atan(), 0.5 * std::f64::consts::PI - 1e-6);
    assert!(
        margin(lo) > 0.0 && margin(hi) < 0.0,
        "no limit below a vertical face"
    );
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if margin(mid) > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    (height(lo), lo)
}
