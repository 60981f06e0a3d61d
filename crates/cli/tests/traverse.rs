//! `roverdyn traverse`: its outputs (path.csv, traverse.json, the figure) and stuck detection,
//! on examples/traverse_rock_field.toml's rover without its rocks and shortened for a debug
//! build (4 s).
//!
//! Stuck: the rover is commanded up a slope of its LETE sand steeper than it can climb.
//! `roverdyn wheel-test --soil lete-sand --radius-m 0.1425 --width-m 0.12 --load-n 490
//! --gradeability` (a wheel's share of the rover's 300 kg) gives 13.0°: the largest drawbar pull
//! is 110 N at slip 0.97, 23 % of the normal load. On 20° the weight's component along the slope
//! is sin 20° = 34 % of the weight, so the wheels spin (slip → 1) and the rover slides back.
//! Tilting gravity by 20° is the same experiment as tilting the ground (as
//! examples/block_on_tilting_ground.toml does) and keeps the wheels' start on the plane. The
//! same rover on flat LETE sand drives on at slip 0.13 (the example's own slip).
//!
//! The traverse examples' header claims are checked on the determinism test's runs of them
//! (`header_claims/traverse.rs`), which simulate them anyway.

mod common;

use common::{read_csv, repo, roverdyn, stderr, temp_dir};
use std::path::Path;

/// `roverdyn traverse` of the rock-field example without rocks for 4 s, into `out`, with
/// `extra` overrides; returns the output.
fn traverse(out: &Path, extra: &[&str]) -> std::process::Output {
    let example = repo().join("examples/traverse_rock_field.toml");
    let (example, out) = (example.display().to_string(), out.display().to_string());
    let mut args = vec![
        "traverse",
        example.as_str(),
        "--out",
        out.as_str(),
        "--json",
        "--set",
        "simulation.duration_s=4.0",
        "--set",
        "contact.rock_fields=[]",
        // The example's 5 s window is longer than this run; 1 s of spinning is already
        // unmistakable (a rolling wheel on this sand runs at 0.13).
        "--set",
        "report.stuck_slip_time_s=1.0",
    ];
    args.extend_from_slice(extra);
    roverdyn(&args)
}

fn record(o: &std::process::Output) -> serde_json::Value {
    serde_json::from_slice(&o.stdout)
        .unwrap_or_else(|e| panic!("--json prints traverse.json: {e}; stderr: {}", stderr(o)))
}

#[test]
fn a_rover_driven_up_a_slope_it_cannot_climb_is_stuck_and_on_flat_ground_it_is_not() {
    let dir = temp_dir("traverse-stuck");
    // g = 9.81 m/s² tilted by 20° towards −x: (−g sin 20°, 0, −g cos 20°). Given 60 s, the
    // run must end when it is found stuck, at the end of that step.
    let slope = traverse(
        &dir.join("slope"),
        &[
            "--set",
            "gravity_m_per_s2=[-3.3552,0.0,-9.2184]",
            "--set",
            "simulation.duration_s=60.0",
        ],
    );
    assert_eq!(slope.status.code(), Some(4), "{}", stderr(&slope));
    let r = record(&slope);
    assert_eq!(r["outcome"], "stuck");
    assert_eq!(r["status"], "stuck");
    let stuck = &r["stuck"];
    assert_eq!(stuck["reason"], "slip", "{stuck}");
    // Stuck as soon as the 1 s window is full, from the first sample on the sand.
    let t = stuck["t_s"].as_f64().unwrap();
    assert!((1.0..=2.0).contains(&t), "{stuck}");
    assert_eq!(stuck["position_m"].as_array().unwrap().len(), 3);
    // Every wheel spins: the slope takes more pull than any of them has (see the header).
    let spinning = stuck["wheels"].as_array().unwrap();
    assert_eq!(spinning.len(), 6, "{stuck}");
    let summary = common::summary(&dir.join("slope"));
    assert_eq!(summary["rover"]["stuck"], *stuck);
    assert_eq!(summary["status"], "stuck");
    // The run ended at the step of the verdict: its last sample is the one that found it
    // stuck, nearly a minute before the end time, and the outputs are complete up to it.
    assert_eq!(summary["t_s"], stuck["t_s"], "{summary}");
    assert_eq!(summary["simulated_time_s"].as_f64(), Some(t), "{summary}");
    let (_, path) = read_csv(&dir.join("slope/path.csv"));
    assert_eq!(path.last().unwrap()[0], t);
    let (_, series) = read_csv(&dir.join("slope/timeseries.csv"));
    assert_eq!(series.len(), path.len());
    assert_eq!(r["duration_s"].as_f64(), Some(t));

    let flat = traverse(&dir.join("flat"), &[]);
    assert!(flat.status.success(), "{}", stderr(&flat));
    let r = record(&flat);
    assert_eq!(r["stuck"], serde_json::Value::Null);
    assert_eq!(r["outcome"], "not_reached");
    assert_eq!(r["status"], "completed");
    // Not stuck, so it runs to its end time (the sample clock's sum of 0.1 s intervals).
    let end = r["duration_s"].as_f64().unwrap();
    assert!((end - 4.0).abs() < 1e-9, "{end}");
    let slip = r["mean_slip"].as_f64().unwrap();
    assert!(slip > 0.0 && slip < 0.3, "{slip}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn traverse_writes_its_path_record_and_figure() {
    let dir = temp_dir("traverse-outputs");
    let out = dir.join("run");
    let o = traverse(&out, &[]);
    assert!(o.status.success(), "{}", stderr(&o));
    let r = record(&o);
    // The stable keys.
    for key in [
        "scenario",
        "status",
        "outcome",
        "stuck",
        "duration_s",
        "distance_m",
        "displacement_m",
        "mean_slip",
        "supplied_energy_j",
        "energy_per_metre_j_per_m",
        "waypoints",
        "wheels",
        "motors",
    ] {
        assert!(r.get(key).is_some(), "traverse.json lacks `{key}`: {r}");
    }
    let on_disk: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("traverse.json")).unwrap()).unwrap();
    assert_eq!(on_disk, r);
    assert_eq!(r["waypoints"].as_array().unwrap().len(), 2);
    assert_eq!(r["waypoints"][0]["outcome"], "pending");
    let wheels = r["wheels"].as_array().unwrap();
    assert_eq!(wheels.len(), 6);
    // The loads carry the weight: 300 kg on six wheels, 490 N each on average, within the
    // pitch and load transfer of the drive (the peak is the settling's, above the mean).
    let total: f64 = wheels
        .iter()
        .map(|w| w["mean_load_n"].as_f64().unwrap())
        .sum();
    let weight = 300.0 * 9.81;
    assert!(
        (total - weight).abs() < 0.02 * weight,
        "{total} vs {weight}"
    );
    for w in wheels {
        assert!(
            w["peak_load_n"].as_f64() >= w["mean_load_n"].as_f64(),
            "{w}"
        );
        assert!(w["mean_sinkage_m"].as_f64().unwrap() > 0.0, "{w}");
    }
    // The six drive servos' energies, integrated from effort × rate by trapezoids, add up to
    // the energy the run's audit books as supplied (the drives and the four steer servos,
    // which hold their angles on a straight path and do next to no work), within the
    // trapezoid rule's error on 0.1 s samples of a smooth power.
    let motors = r["motors"].as_array().unwrap();
    assert_eq!(motors.len(), 6);
    let drives: f64 = motors.iter().map(|m| m["energy_j"].as_f64().unwrap()).sum();
    let supplied = r["supplied_energy_j"].as_f64().unwrap();
    assert!(
        (drives - supplied).abs() < 0.01 * supplied,
        "drives {drives} J vs supplied {supplied} J"
    );
    // path.csv: one row per sample, the chassis's x growing as it drives, the slip per row.
    let (header, rows) = read_csv(&out.join("path.csv"));
    assert_eq!(header, ["t_s", "x_m", "y_m", "z_m", "mean_slip"]);
    let (_, series) = read_csv(&out.join("timeseries.csv"));
    assert_eq!(rows.len(), series.len());
    assert!(rows.last().unwrap()[1] > 0.5, "{:?}", rows.last());
    for f in ["traverse_path.png", "traverse_path.svg"] {
        let bytes = std::fs::read(out.join("figures").join(f)).unwrap();
        assert!(bytes.len() > 1000, "{f}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}
