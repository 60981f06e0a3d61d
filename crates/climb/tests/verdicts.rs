//! Every verdict of a climb run from a scene built to produce it, and the rover-level search
//! answer against the statics of a two-axle rover, on the four-wheel box rover of
//! `tests/data/box_rover.toml` (rigid wheels, wheelbase and track 0.6 m, wheel radius 0.15 m,
//! belly 0.05 m above the ground, 52 kg).

mod common;

use roverdyn_climb::{HeightRun, ObstacleKind, Outcome, Track, search};

const RADIUS_M: f64 = 0.15;
const WHEELBASE_M: f64 = 0.6;
/// The belly's underside above the ground [m] (spheres of 0.03 m at 0.08 m).
const CLEARANCE_M: f64 = 0.05;
/// The obstacle's friction in these tests (the wheels' on the ground is the file's 0.6).
const MU_OBSTACLE: f64 = 0.8;

fn rover(obstacle: ObstacleKind, track: Track, sets: &[&str]) -> roverdyn_climb::ClimbSetup {
    common::setup("box_rover.toml", obstacle, track, MU_OBSTACLE, sets)
}

fn show(r: &HeightRun) -> String {
    format!(
        "{:.4} m: {} at {:.2} s: {}",
        r.height_m,
        r.outcome.name(),
        r.time_s,
        r.reason
    )
}

#[test]
fn a_rock_under_the_belly_high_centres_the_rover_and_the_same_rock_elsewhere_does_not() {
    // A 7 cm rock on the centreline passes between the wheels (0.14 m wide, 0.5 m between
    // the wheels' inner faces) but stands 2 cm above the belly. The belly's front sphere meets
    // it where the rock's normal is asin(0.08 / 0.10) = 53° from the horizontal, 37° from the
    // vertical: under the drive's push the belly slides up it (tan 37° = 0.75 < 1 / μ) and
    // lifts the chassis, so the wheels lose load and with it traction, while the belly's
    // friction on the rock (μ 0.8 on about half the weight) is more than the wheels left on
    // the ground can pull (μ 0.6 on the other half): the rover hangs on its belly.
    let h = 0.07;
    assert!(h > CLEARANCE_M);
    let centre = rover(ObstacleKind::Rock, Track::Centre, &[]).run(h);
    assert_eq!(centre.outcome, Outcome::HighCentred, "{}", show(&centre));
    // The same rock under the left wheels is climbed: so the wheels can climb it, ...
    let left = rover(ObstacleKind::Rock, Track::Left, &[]).run(h);
    assert_eq!(left.outcome, Outcome::Climbed, "{}", show(&left));
    // ... and on the centreline without the belly's contact it passes under the chassis: the
    // belly is what held the rover.
    let no_belly = rover(ObstacleKind::Rock, Track::Centre, &["contact.bodies=[]"]).run(h);
    assert_eq!(no_belly.outcome, Outcome::Climbed, "{}", show(&no_belly));
}

#[test]
fn a_step_higher_than_the_belly_high_centres_the_rover_on_its_edge() {
    // A step across the path (wider than the track) 8 cm high: below the rear axle's limit
    // without the belly (8.6 cm, the search test below), above the belly's 5 cm. With the
    // front wheels on the plateau the belly's underside at the edge lies
    // CLEARANCE + H x / L above the ground (x: the edge's distance ahead of the rear axle),
    // below the plateau once x < L (1 − CLEARANCE / H) = 0.225 m: the belly lands on the
    // edge before the rear wheels reach it, and carries the weight they lose.
    let h = 0.08;
    let run = rover(ObstacleKind::Step, Track::Centre, &[]).run(h);
    assert_eq!(run.outcome, Outcome::HighCentred, "{}", show(&run));
}

#[test]
fn a_step_tips_a_rover_whose_centre_of_mass_is_over_its_rear_axle() {
    // The chassis' CoM moved to (−0.35, 0, 0.5) m: the rover's CoM (40 kg of 52 there, the
    // wheels at the axles) lies d = 0.3 − 0.35 · 40/52 = 0.031 m ahead of the rear axle and
    // h = 0.35 · 40/52 = 0.269 m above the axle line. It tips back (its CoM passes behind the
    // rear wheels' contact) once pitched by atan(d / h) = 6.52°. With the front wheels on a
    // plateau of height H it is pitched by asin(H / L): a 10 cm step pitches it 9.6°, a 3 cm
    // one 2.9°.
    let com = "bodies[0].com_m=[-0.35, 0, 0.5]";
    let (d, h): (f64, f64) = (0.3 - 0.35 * 40.0 / 52.0, 0.35 * 40.0 / 52.0);
    let tip_rad = (d / h).atan();
    assert!((tip_rad.to_degrees() - 6.52).abs() < 0.01);
    // When the rear rims reach the step, at the latest: the front rims reach it after the
    // approach (0.1 m plus the ramp's 1.3 s at 0.15 m/s, less the 0.075 m the ramp covers),
    // the rear ones a wheelbase later, each at the drive speed (slip only delays them).
    let v = 0.15;
    let front_arrival_s = 1.3 + (0.1 + 1.3 * v - 0.075) / v;
    let rear_arrival_s = front_arrival_s + WHEELBASE_M / v;
    let tall = 0.10;
    assert!((tall / WHEELBASE_M).asin() > tip_rad);
    let run = rover(ObstacleKind::Step, Track::Centre, &[com]).run(tall);
    assert_eq!(run.outcome, Outcome::Tipped, "{}", show(&run));
    assert!(
        run.time_s > front_arrival_s && run.time_s < rear_arrival_s,
        "tipped by the front wheels' climb, between {front_arrival_s:.2} s and \
         {rear_arrival_s:.2} s: {}",
        show(&run)
    );
    // The low step's pitch stays under the tip angle: the front wheels' climb does not tip it.
    let low = 0.03;
    assert!((low / WHEELBASE_M).asin() < tip_rad);
    let run = rover(ObstacleKind::Step, Track::Centre, &[com]).run(low);
    assert!(
        run.outcome != Outcome::Tipped || run.time_s > rear_arrival_s,
        "{}",
        show(&run)
    );
    // The rover as built, CoM on the axle line midway (tip angle 90°), is not tipped by the
    // tall step.
    let run = rover(ObstacleKind::Step, Track::Centre, &["contact.bodies=[]"]).run(tall);
    assert_ne!(run.outcome, Outcome::Tipped, "{}", show(&run));
}

#[test]
fn a_diverged_run_is_a_recorded_outcome_and_the_search_finishes() {
    // An energy-audit bound no run can meet (1e-12 of the energy scale: the residual of any
    // contact impact is above it) stops every run as diverged; the search records each and
    // returns, with no bracket.
    let setup = rover(
        ObstacleKind::Rock,
        Track::Left,
        &["simulation.max_relative_energy_residual=1e-12"],
    );
    let found = search(&setup, &[0.02, 0.04], 0.01, 2).expect("the search finishes");
    assert_eq!(found.runs.len(), 2);
    for run in &found.runs {
        assert_eq!(run.outcome, Outcome::Diverged, "{}", show(run));
        assert!(run.reason.contains("energy runaway"), "{}", show(run));
    }
    assert_eq!((found.max_climbable_m, found.min_failed_m), (None, None));
}

#[test]
fn the_rover_climbs_the_height_the_search_reports_and_fails_just_above_it() {
    // Without the belly's contact, so that only the wheels meet the step.
    let setup = rover(ObstacleKind::Step, Track::Centre, &["contact.bodies=[]"]);
    // Four heights 15 mm apart across the limit, then one round of two: the bracket ends at
    // 5 mm, a thirtieth of the wheel radius, finer than the contact springs and the edge's
    // rounding move the contact's angle by (1 mm and 5 mm of a 15 cm wheel).
    let tolerance = 0.005;
    let found = search(&setup, &[0.06, 0.075, 0.09, 0.105], tolerance, 2).unwrap();
    let summary: Vec<String> = found.runs.iter().map(show).collect();
    let (lo, hi) = (found.max_climbable_m.unwrap(), found.min_failed_m.unwrap());
    assert!(
        hi - lo <= tolerance + 1e-12,
        "bracket [{lo}, {hi}]: {summary:#?}"
    );
    assert!(found.failures_below_m.is_empty(), "{summary:#?}");
    let at = |h: f64| found.runs.iter().find(|r| r.height_m == h).unwrap();
    assert_eq!(at(lo).outcome, Outcome::Climbed, "{summary:#?}");
    // Just above, the rear wheels spin at the edge: stuck, not tipped or diverged.
    assert_eq!(at(hi).outcome, Outcome::Stuck, "{summary:#?}");
    // Every height below the answer climbs, every one above fails.
    for r in &found.runs {
        assert_eq!(
            r.outcome == Outcome::Climbed,
            r.height_m <= lo,
            "{summary:#?}"
        );
    }
    // The quasi-static limit of the rear axle (8.7 cm at 62.8°) is not above the first
    // failure: a rover at the drive speed meets the edge with momentum, and its drives go on
    // pushing while it slows, so it lifts at least what the statics allow. (It climbs 9.5 cm
    // here at 0.15 m/s; at 0.06 m/s the bracket is 8.0–8.4 cm, where the rover grinds up the
    // edge slower than the stuck window's 3 mm/s and is judged stuck.)
    // The step's half length: (wheelbase + 6 r + 0.5) / 2 (`variant::step_obstacle`).
    let half_length = 0.5 * (WHEELBASE_M + 6.0 * RADIUS_M + 0.5);
    let (statics, alpha) = two_axle_rear_limit(WHEELBASE_M, RADIUS_M, MU_OBSTACLE, half_length);
    assert!(
        (statics - 0.0870).abs() < 5e-4 && (alpha.to_degrees() - 62.8).abs() < 0.05,
        "{statics} m at {}°",
        alpha.to_degrees()
    );
    assert!(statics < hi, "statics {statics:.4} m, bracket [{lo}, {hi}]");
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
/// the rear contact lies ([`common::edge_depth_m`]); horizontal balance needs the pull
/// f_z tan(α − φ_e) ≤ μ_e (W − f_z). The limit is the α where they are equal, and the wheel's
/// centre, r above the ground, puts the step at H = r (1 − cos α) + δ.
///
/// The same statics with the front wheels at the edge, pushed by the rear ones on the
/// ground, gives a higher limit on this rover (the front axle is the lighter one while it
/// climbs), so the rear axle decides.
fn two_axle_rear_limit(
    wheelbase_m: f64,
    radius_m: f64,
    mu_edge: f64,
    half_length_m: f64,
) -> (f64, f64) {
    let (l, r) = (wheelbase_m, radius_m);
    let height = |alpha: f64| {
        let mut h = r * (1.0 - alpha.cos());
        for _ in 0..50 {
            h = r * (1.0 - alpha.cos()) + common::edge_depth_m(h, half_length_m, alpha);
        }
        h
    };
    // The pull the front can give less the pull the rear needs, per unit weight.
    let margin = |alpha: f64| {
        let h = height(alpha);
        let cos_theta = (1.0 - (h / l).powi(2)).sqrt();
        let t = (alpha - mu_edge.atan()).tan();
        let delta = common::edge_depth_m(h, half_length_m, alpha);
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
