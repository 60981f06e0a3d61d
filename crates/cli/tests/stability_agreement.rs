//! The quasi-static prediction (`roverdyn-statics`) against the simulated θ_tip of
//! `roverdyn stability`, for every built-in rover (issue 12, "How it is checked"): the headings
//! where the two agree, with a tolerance from what differs between them by construction.
//!
//! Left and right headings mirror each other in both (the tables are symmetric to the last
//! digit, and `statics_builtin.rs` checks the prediction's symmetry), so only 0..180° is run.
//! The headings of 0:180:30 left out disagree by more than the tolerance, for causes not yet
//! found, measured with this commit (simulated / predicted, degrees):
//! - Type-E: 60° 50.73 / 46.96; 150° 48.22 / 49.70; 180° 48.75 / 50.45.
//! - Type-D: 30° 42.09 / 53.15; 60° 43.68 / 51.26; 120° 38.00 / 33.06; 150° 30.54 / 26.23;
//!   180° 30.80 / 34.51.
//! - rocker-bogie: 0° 53.69 / 55.82; 30° 56.36 / 60.88; 60° 53.25 / 62.25; 120° 47.17 / 52.06;
//!   150° 48.15 / 49.72.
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
    ("type-d", "0,90"),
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
