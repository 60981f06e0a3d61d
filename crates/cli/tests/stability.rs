//! `roverdyn stability`: the seed's §4.1 experiment on Type-E, the JSON's shape with several
//! centre-of-mass heights (checked against the closed form on the rigid box vehicle), and bad
//! arguments.

mod common;

use common::{column, read_csv, repo, roverdyn, stderr, temp_dir};
use serde_json::Value;

fn json_of(out: &std::process::Output) -> Value {
    assert!(out.status.success(), "{}", stderr(out));
    serde_json::from_slice(&out.stdout).expect("one JSON object on stdout")
}

/// The first time a load column reaches zero [s].
fn first_zero(t: &[f64], load: &[f64]) -> Option<f64> {
    t.iter()
        .zip(load)
        .find(|(_, l)| **l <= 0.0)
        .map(|(t, _)| *t)
}

#[test]
fn type_e_downslope_loses_its_rear_wheels_first_then_the_middle_ones() {
    let dir = temp_dir("stability-type-e");
    let out = roverdyn(&[
        "stability",
        "builtin:type-e",
        "--headings",
        "0",
        "--json",
        "--out",
        dir.to_str().unwrap(),
    ]);
    let json = json_of(&out);
    assert_eq!(json["headings_deg"], serde_json::json!([0.0]));
    assert!(json["tipover_deg"][0].as_f64().is_some(), "{json}");
    assert_eq!(
        json["first_liftoff"][0],
        serde_json::json!(["wheel_rl", "wheel_rr"])
    );
    // The quasi-static prediction (roverdyn-statics) beside it. Heading downslope the first
    // loss of support is the tip-over (the chassis pitches about the side pivots, 20° from its
    // stops), which is the case the prediction's rule after a lift-off describes. Tolerance:
    // the search's 0.1° bracket, plus the 1 mm static deflection of the wheels' springs that
    // the statics' undeformed geometry does not have (about 0.1° over the 0.3 m lever between
    // the CoM's and the pivots' heights), rounded up to 0.3°.
    let sim = json["tipover_deg"][0].as_f64().unwrap();
    let analytic = json["analytic_tipover_deg"][0]
        .as_f64()
        .expect("a prediction");
    assert!(
        (sim - analytic).abs() < 0.3,
        "{sim}° simulated, {analytic}° predicted"
    );
    assert_eq!(json["analytic_first_liftoff"][0], json["first_liftoff"][0]);
    for f in [
        "stability.csv",
        "stability.json",
        "polar.png",
        "polar.svg",
        "history.csv",
        "history_attitude.png",
        "history_loads.svg",
    ] {
        assert!(dir.join(f).is_file(), "no {f}");
    }
    // Seed Fig. 8, at a constant slope just past θ_tip: the rear wheels lose contact, then the
    // middle ones; the front wheels keep theirs until the rover is going over them.
    let (header, rows) = read_csv(&dir.join("history.csv"));
    let t = column(&header, &rows, "t_s");
    let lift = |w: &str| {
        first_zero(
            &t,
            &column(&header, &rows, &format!("{w}.terrain.normal_force_n")),
        )
    };
    let rear = lift("wheel_rl").expect("the rear wheel lifts");
    assert_eq!(lift("wheel_rr"), Some(rear), "the rear pair lifts together");
    let middle = lift("wheel_ml").expect("the middle wheel lifts");
    assert!(
        middle > rear + 0.5,
        "rear at {rear} s, middle at {middle} s"
    );
    if let Some(front) = lift("wheel_fl") {
        assert!(front > middle, "front at {front} s, middle at {middle} s");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn several_heights_give_one_array_each_and_follow_atan_a_over_h() {
    let dir = temp_dir("stability-heights");
    let scenario = repo().join("crates/stability/tests/data/box_vehicle.toml");
    let out = roverdyn(&[
        "stability",
        scenario.to_str().unwrap(),
        "--headings",
        "0",
        "--com-height-m",
        "0.4,0.6",
        "--margin-deg",
        "45",
        "--json",
        "--out",
        dir.to_str().unwrap(),
    ]);
    let json = json_of(&out);
    let tips = json["tipover_deg"].as_array().unwrap();
    assert_eq!(tips.len(), 2, "{json}");
    // Half-length a = 0.5 m; tolerance as in crates/stability/tests/rigid_vehicles.rs.
    for (k, (row, h)) in tips.iter().zip([0.4, 0.6]).enumerate() {
        let sim = row[0].as_f64().unwrap();
        let want = (0.5_f64 / h).atan().to_degrees();
        assert!((sim - want).abs() < 0.3, "h = {h}: {sim} against {want}");
        // The statics follows the same rover on the same springs: the closed form less the
        // tilt its springs give it at the tip, where the downhill pair carries the whole
        // weight and sinks 2 mm (1 mm under a quarter, `variant::STATIC_DEFLECTION_M`) and the
        // uphill pair is unloaded, over the 2a = 1 m wheelbase: atan(2 mm / 1 m) = 0.115°.
        // Tolerance 0.05°: the prediction's 0.01° step, and its contact points rolling round
        // the spheres' 0.1 m rims as the box tilts by that 0.115° (0.2 mm over the 0.5 m
        // lever: 0.02°).
        let analytic = json["analytic_tipover_deg"][k][0].as_f64().unwrap();
        let tilted = want - (2e-3_f64 / 1.0).atan().to_degrees();
        assert!(
            (analytic - tilted).abs() < 0.05,
            "h = {h}: {analytic} predicted against {tilted}"
        );
    }
    let below = json["margin"]["below"].as_array().unwrap();
    assert_eq!(below.len(), 1, "only h = 0.6 m misses 45°: {json}");
    assert_eq!(below[0]["com_height_m"], 0.6);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn bad_arguments_and_scenarios_that_are_not_rovers_are_refused() {
    let dir = temp_dir("stability-bad");
    let d = dir.to_str().unwrap();
    let bad_heading = roverdyn(&[
        "stability",
        "builtin:type-e",
        "--headings",
        "0:x:15",
        "--out",
        d,
    ]);
    assert_eq!(bad_heading.status.code(), Some(2));
    assert!(stderr(&bad_heading).contains("--headings `0:x:15`: `x` is not a finite number"));
    let pendulum = repo().join("examples/simple_pendulum.toml");
    let no_free = roverdyn(&["stability", pendulum.to_str().unwrap(), "--out", d]);
    assert_eq!(no_free.status.code(), Some(2));
    let e = stderr(&no_free);
    assert!(
        e.contains("simple_pendulum.toml") && e.contains("joints") && e.contains("free joint"),
        "{e}"
    );
    let block = repo().join("examples/block_on_tilting_ground.toml");
    let no_wheels = roverdyn(&["stability", block.to_str().unwrap(), "--out", d]);
    assert_eq!(no_wheels.status.code(), Some(2));
    assert!(
        stderr(&no_wheels).contains("contact.wheels"),
        "{}",
        stderr(&no_wheels)
    );
    let bad_height = roverdyn(&[
        "stability",
        "builtin:type-e",
        "--com-height-m",
        "0.5,-1",
        "--out",
        d,
    ]);
    assert_eq!(bad_height.status.code(), Some(2));
    assert!(stderr(&bad_height).contains("--com-height-m"));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_diverging_heading_is_recorded_and_the_study_still_finishes() {
    let dir = temp_dir("stability-diverged");
    // At 2 ms the semi-implicit Euler step cannot follow the wheels' critically damped springs
    // (see `Procedure::standard`): every run diverges within a second. (The default,
    // `implicit-euler`, takes their damping implicitly and does not diverge there.)
    let out = roverdyn(&[
        "stability",
        "builtin:type-e",
        "--headings",
        "0,90",
        "--integrator",
        "semi-implicit-euler",
        "--dt-s",
        "2e-3",
        "--json",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(1), "{}", stderr(&out));
    let json: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(json["status"], serde_json::json!(["failed", "failed"]));
    assert_eq!(json["tipover_deg"], serde_json::json!([null, null]));
    let message = json["results"][1]["message"].as_str().unwrap();
    assert!(message.contains("diverged"), "{message}");
    assert!(dir.join("stability.csv").is_file() && dir.join("polar.svg").is_file());
    std::fs::remove_dir_all(&dir).unwrap();
}
