//! The climb search against the analytic limit of a single rigid driven wheel at a step, and
//! a rock outside the wheel's track, on the wheel rig of `tests/data/wheel_rig.toml`.

mod common;

use roverdyn_climb::{ObstacleKind, Outcome, Track, search};

/// The wheel rig with `sets` overrides (`KEY=VALUE`).
fn rig(obstacle: ObstacleKind, track: Track, mu: f64, sets: &[&str]) -> roverdyn_climb::ClimbSetup {
    common::setup("wheel_rig.toml", obstacle, track, mu, sets)
}

/// The step height at which the wheel, resting on the ground against the step's rounded
/// edge, touches it where the edge normal is `alpha` from the vertical.
///
/// Derivation (the limit the test checks). A driven wheel of radius r and weight W with no
/// push from behind meets the step's edge. Say both contacts slip (the drive has more torque
/// than friction takes): the ground gives N_f up and μ N_f forward; the edge gives N_e along
/// its normal n, at α from the vertical and pointing back, and μ N_e along the tangent,
/// forward and up. Horizontal balance: μ N_f = N_e (sin α − μ cos α). The ground can only
/// push (N_f ≥ 0): if tan α > μ there is a balance with both contacts loaded and the wheel
/// spins in place (stuck); if tan α < μ the ground must pull, so the wheel lifts off it and
/// hangs on the edge, whose friction cone then holds the weight's line and it climbs. At a
/// sharp edge the normal runs from the edge to the centre, cos α = (r − H)/r, so
/// H_max = r (1 − cos α*) = r (1 − 1/√(1 + μ²)) with tan α* = μ.
///
/// The step is a rounded box, so its normal reaches α* a little below the top
/// ([`common::edge_depth_m`]), and the wheel centre, r along the normal from there, is at r
/// above the ground: H = r (1 − cos α*) + depth(H). The depth grows with H through the half
/// height (H + bury)/2: a fixed point, contracting (its derivative is a few per cent).
fn rounded_edge_limit(r: f64, mu: f64, half_length: f64) -> f64 {
    let alpha = mu.atan();
    let mut h = r * (1.0 - alpha.cos());
    for _ in 0..50 {
        h = r * (1.0 - alpha.cos()) + common::edge_depth_m(h, half_length, alpha);
    }
    h
}

#[test]
fn the_search_brackets_the_single_wheel_step_limit() {
    let mu = 0.5;
    let setup = rig(ObstacleKind::Step, Track::Centre, mu, &[]);
    let r = 0.2;
    // The rig's step half length: (wheelbase 0 + 6 r + 0.5) / 2 (`variant::step_obstacle`).
    let half_length = 0.5 * (6.0 * r + 0.5);
    let sharp = r * (1.0 - 1.0 / (1.0 + mu * mu).sqrt());
    let expected = rounded_edge_limit(r, mu, half_length);
    assert!((sharp - 0.021115).abs() < 1e-6, "sharp-edge limit {sharp}");
    // Four heights around the limit, then one round of two more: the bracket ends at 1.7 mm.
    let tolerance = 0.002;
    let found = search(&setup, &[0.015, 0.020, 0.025, 0.030], tolerance, 2).unwrap();
    let (lo, hi) = (found.max_climbable_m.unwrap(), found.min_failed_m.unwrap());
    for r in &found.runs {
        eprintln!(
            "{:.4} m: {} at {:.2} s: {}",
            r.height_m,
            r.outcome.name(),
            r.time_s,
            r.reason
        );
    }
    assert!(hi - lo <= tolerance + 1e-12, "bracket [{lo}, {hi}]");
    assert!(
        found.failures_below_m.is_empty(),
        "monotonic: {:?}",
        found.failures_below_m
    );
    // Slack: the contact springs' deflection under the weight (0.25 mm at each contact), and
    // the carriage's momentum, which carries the wheel past the static limit by a height that
    // grows like the drive speed (4 mm at 0.1 m/s, under 1 mm at the rig's 0.02 m/s); 1.5 mm
    // covers both. Beyond it the search would have missed the limit.
    let slack = 1.5e-3;
    assert!(
        lo - slack <= expected && expected <= hi + slack,
        "the limit {expected:.4} m (sharp edge {sharp:.4} m) lies outside [{lo:.4}, {hi:.4}]"
    );
    // Every failure is the wheel spinning at the edge, never a numerical one.
    for run in found.runs.iter().filter(|r| r.outcome != Outcome::Climbed) {
        assert_eq!(
            run.outcome,
            Outcome::Stuck,
            "{} m: {}",
            run.height_m,
            run.reason
        );
    }
}

#[test]
fn a_rock_far_outside_the_track_never_stops_the_wheel() {
    // A rock 1 m to the side of a 0.1 m wide wheel: at any height up to 0.3 m (larger than
    // the wheel's radius and ten times the step limit) it is never touched. The wheel drives
    // at 0.1 m/s here (the slow drive matters only at an edge), so the runs stay short.
    let setup = rig(
        ObstacleKind::Rock,
        Track::Offset(1.0),
        0.5,
        &["servos[0].speed_rad_per_s=0.5"],
    );
    let found = search(&setup, &[0.05, 0.3], 0.01, 2).unwrap();
    for run in &found.runs {
        assert_eq!(
            run.outcome,
            Outcome::Climbed,
            "{} m: {}",
            run.height_m,
            run.reason
        );
    }
    assert_eq!(found.min_failed_m, None);
}
