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
