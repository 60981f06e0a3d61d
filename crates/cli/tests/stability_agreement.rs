//! The quasi-static prediction (`roverdyn-statics`) against the simulated θ_tip of
//! `roverdyn stability`, for every built-in rover (issue 12, "How it is checked"): the headings
//! where the two agree, with a tolerance from what differs between them by construction.
//!
//! Left and right headings mirror each other in both (the tables are symmetric to the last
//! digit, and `statics_builtin.rs` checks the prediction's symmetry), so only 0..180° is run.
//! The headings of 0:180:30 left out disagree by more than the tolerance, measured with this
//! commit (simulated / predicted, degrees):
//! - Type-E: 60° 50.75 / 46.96; 150° 48.25 / 49.70; 180° 48.67 / 50.45.
//! - Type-D: 120° 37.97 / 33.06; 150° 31.38 / 26.23; 180° 30.78 / 34.51.
//! - rocker-bogie: 0° 54.08 / 55.82; 30° 56.46 / 60.88; 60° 53.39 / 62.25; 120° 47.15 / 52.06;
//!   150° 48.13 / 49.72.
//!
//! One cause is seen (Type-D at 120°): after the front wheel lifts (26.4° in both), the
//! simulated rocker turns to about 10° and is held there by its wheels' stretched tangential
//! springs until 35°, then snaps to its stop as the other front wheel lifts, and stands on four
//! wheels to 38°. The prediction's springs carry no preload: each balance starts them unloaded
//! at the shape it stands in, so the mode the lifted wheel freed is resisted only by springs
//! fighting one another, their forces leave Coulomb's cone, and the wheels that slide let the
//! rover go until every wheel has slid a radius (33.1°). Tangential anchors carried from shape
//! to shape (the simulation's own spring model) are what it lacks.
//!
//! They are not in this test, and its tolerance is not widened to take them in.

mod common;

use common::{roverdyn, stderr, temp_dir};
use serde_json::Value;

/// |simulated − predicted| allowed [deg], the sum of what differs by construction:
/// - the search's final bracket is 0.1° wide and θ_tip its middle: 0.05°;
/// - the simulation's wheels sink into their springs, the prediction's geometry does not: the
///   static deflection is 1 mm at an equal share of the weight (`variant::STATIC_DEFLECTION_M`),
///   the downhill wheels carry up to three shares at the tip and the uphill ones none, and
///   3 mm across Type-D's 0.6 m track (the narrowest) tilts the rover by 0.29°;
/// - the simulation's stops are penalty springs, the prediction's rigid: Type-D's, the softest
///   (2e3 N m/rad), held by a rocker or bogie that carries one wheel's tip load (up to about
///   160 N) at its 0.16 m half-length, give 0.013 rad, and the chassis turns by at most that:
///   0.6°.
///
/// 0.05 + 0.29 + 0.6 ≈ 0.94, rounded up to 1°.
const TOLERANCE_DEG: f64 = 1.0;

/// The headings checked per rover.
const CASES: [(&str, &str); 3] = [
    ("type-e", "0,30,90,120"),
    ("type-d", "0,30,60,90"),
    ("rocker-bogie", "90,180"),
];

#[test]
fn the_prediction_with_passive_pivots_agrees_with_the_simulation_where_it_should() {
    let mut report = Vec::new();
    for (rover, headings) in CASES {
        let dir = temp_dir(&format!("agreement-{rover}"));
        let out = roverdyn(&[
            "stability",
            &format!("builtin:{rover}"),
            "--headings",
            headings,
            "--json",
            "--out",
            dir.to_str().unwrap(),
        ]);
        std::fs::remove_dir_all(&dir).unwrap();
        assert!(out.status.success(), "{rover}: {}", stderr(&out));
        let json: Value = serde_json::from_slice(&out.stdout).expect("one JSON object");
        let sim = json["tipover_deg"].as_array().unwrap();
        let analytic = json["analytic_tipover_deg"].as_array().unwrap();
        for (k, h) in json["headings_deg"].as_array().unwrap().iter().enumerate() {
            let (s, a) = (sim[k].as_f64().unwrap(), analytic[k].as_f64().unwrap());
            if (s - a).abs() > TOLERANCE_DEG {
                report.push(format!(
                    "{rover} at {h}°: {s:.2}° simulated, {a:.2}° predicted"
                ));
            }
        }
    }
    assert!(report.is_empty(), "{}", report.join("\n"));
}
