//! The implicit-damping integrator (`integrator = "implicit-euler"`) end to end through the
//! binary, against the explicit methods at their converged steps (a second algorithm):
//! - the MuJoCo peer's rover (`examples/peer/type_e_like_flat.toml`) settling onto flat ground
//!   and starting to drive, at 5 ms, where semi-implicit Euler diverges at 2 ms;
//! - the built-in Type-E rover parked on LETE sand (Wong–Reece wheels, DC drives), at 1 ms,
//!   where semi-implicit Euler diverges;
//! - the same rover driving off, at 1 ms, with its Wong–Reece rolling forces' slopes given to
//!   the integrator (`contact::contact_damper`), against RK4 at the default 0.4 ms;
//! - the peer's rover with Wong–Reece wheels on LETE sand at 5 ms, against RK4 at 0.2 ms;
//! - `examples/rover_on_sand.toml` (DC drives, stepped linearly implicitly with their joints) at
//!   10 ms, where semi-implicit Euler diverges at 5 ms, against the file's RK4 at 0.2 ms.

use std::path::{Path, PathBuf};

mod common;
use common::{read_csv, roverdyn, summary};

fn out_dir(tag: &str) -> PathBuf {
    std::env::temp_dir().join(format!("roverdyn-implicit-{tag}-{}", std::process::id()))
}

fn peer() -> String {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../examples/peer/type_e_like_flat.toml")
        .to_string_lossy()
        .into_owned()
}

/// A run of `scenario` with `integrator` at `dt_s` and the overrides; the output folder and
/// whether it completed.
fn run_with(
    scenario: &str,
    tag: &str,
    integrator: &str,
    dt_s: f64,
    extra: &[&str],
) -> (PathBuf, bool) {
    let dir = out_dir(tag);
    let integ = format!("simulation.integrator=\"{integrator}\"");
    let dt = format!("simulation.dt_s={dt_s}");
    let mut args = vec!["run", scenario, "--set", &integ, "--set", &dt];
    for e in extra {
        args.extend(["--set", e]);
    }
    args.extend(["--out", dir.to_str().unwrap(), "--quiet"]);
    let ok = roverdyn(&args).status.success();
    (dir, ok)
}

/// Per wheel, the mean and the peak over the run of its terrain normal force [N].
fn wheel_loads(dir: &Path, column: &str) -> Vec<(f64, f64)> {
    let (h, rows) = read_csv(&dir.join("timeseries.csv"));
    ["fl", "ml", "fr", "mr", "rl", "rr"]
        .iter()
        .map(|w| {
            let name = column.replace("{w}", w);
            let k = h.iter().position(|c| *c == name).unwrap();
            let mean = rows.iter().map(|r| r[k]).sum::<f64>() / rows.len() as f64;
            let peak = rows.iter().map(|r| r[k]).fold(f64::MIN, f64::max);
            (mean, peak)
        })
        .collect()
}

fn last(dir: &Path, column: &str) -> f64 {
    let (h, rows) = read_csv(&dir.join("timeseries.csv"));
    let k = h.iter().position(|c| c == column).unwrap();
    rows.last().unwrap()[k]
}

/// The largest relative difference of the means, and of the peaks, between two runs.
fn load_gaps(a: &[(f64, f64)], b: &[(f64, f64)]) -> (f64, f64) {
    a.iter().zip(b).fold((0.0, 0.0), |(m, p), (x, y)| {
        (
            f64::max(m, (y.0 / x.0 - 1.0).abs()),
            f64::max(p, (y.1 / x.1 - 1.0).abs()),
        )
    })
}

#[test]
fn the_peer_rover_at_five_milliseconds_keeps_the_wheel_loads_of_the_converged_explicit_run() {
    let file = peer();
    // 3 s: the drop onto the springs and its settling (first second), and the drive's start.
    let short = ["simulation.duration_s=3.0"];
    let column = "wheel_{w}_contact.terrain.normal_force_n";
    // Semi-implicit Euler at 0.25 ms has converged: 0.1 ms moves no mean load by more than
    // 0.003 % and no peak by more than 0.1 % (measured when this test was written).
    let (reference, ok) = run_with(&file, "peer-ref", "semi-implicit-euler", 2.5e-4, &short);
    assert!(ok);
    let loads_ref = wheel_loads(&reference, column);
    // The contact dampers' mode, h dn / m_wheel = 2e-3 × 3000 / 6 = 1: explicit, it diverges.
    let (_, ok) = run_with(&file, "peer-sie-2ms", "semi-implicit-euler", 2e-3, &short);
    assert!(!ok, "semi-implicit Euler at 2 ms should diverge");
    let mut previous = (f64::INFINITY, f64::INFINITY);
    for dt in [5e-3, 2.5e-3, 1e-3] {
        let (dir, ok) = run_with(&file, &format!("peer-{dt}"), "implicit-euler", dt, &short);
        assert!(ok, "implicit Euler at {dt} s should complete");
        let (mean_gap, peak_gap) = load_gaps(&loads_ref, &wheel_loads(&dir, column));
        let s = summary(&dir);
        let residual = s["final_energy_residual_j"].as_f64().unwrap();
        let numerical = s["numerical_dissipation_j"].as_f64().unwrap();
        println!(
            "dt {dt}: mean loads within {mean_gap:.2e}, peaks within {peak_gap:.2e}, \
             residual {residual:.3e} J, numerical dissipation {numerical:.3e} J"
        );
        // Issue 10's criterion: the same wheel loads within 1 % (the mean over the run).
        assert!(mean_gap < 0.01, "dt {dt}: mean loads off by {mean_gap}");
        // The peaks are single samples on the settling transient, which a first-order method
        // resolves to O(h): they are off by more than the means, and the gap and the audit's
        // residual shrink with the step, so both are integration error, not instability.
        assert!(peak_gap > mean_gap);
        assert!(
            peak_gap < previous.0 && residual.abs() < previous.1,
            "dt {dt}"
        );
        previous = (peak_gap, residual.abs());
        // The drive's speed: rolling without slip at r ω = 0.05 m/s once settled.
        let vx = last(&dir, "float.vx");
        assert!((vx - 0.1425 * 0.351).abs() < 1e-6, "dt {dt}: {vx} m/s");
        std::fs::remove_dir_all(&dir).unwrap();
    }
    std::fs::remove_dir_all(&reference).unwrap();
}

#[test]
fn a_parked_wong_reece_rover_at_one_millisecond_stays_where_the_converged_run_stays() {
    // Type-E with its locomotion command at zero: the drives hold the wheels while the rover
    // settles into the sand, 5 s.
    let parked = ["simulation.duration_s=5.0", "locomotion.speed_m_per_s=0.0"];
    let column = "wheel_{w}.terrain.normal_force_n";
    // Semi-implicit Euler at 0.25 ms is inside the windings' bound (h R/L = 0.91 < 2).
    let (reference, ok) = run_with(
        "builtin:type-e",
        "park-ref",
        "semi-implicit-euler",
        2.5e-4,
        &parked,
    );
    assert!(ok);
    // At 1 ms it is not (h R/L = 3.6): the windings' explicit update diverges.
    let (_, ok) = run_with(
        "builtin:type-e",
        "park-sie",
        "semi-implicit-euler",
        1e-3,
        &parked,
    );
    assert!(!ok, "semi-implicit Euler at 1 ms should diverge");
    let (dir, ok) = run_with(
        "builtin:type-e",
        "park-imp",
        "implicit-euler",
        1e-3,
        &parked,
    );
    assert!(ok, "implicit Euler at 1 ms should complete");
    let (mean_gap, _) = load_gaps(&wheel_loads(&reference, column), &wheel_loads(&dir, column));
    let drift = last(&dir, "float.px") - last(&reference, "float.px");
    let residual = summary(&dir)["final_energy_residual_j"].as_f64().unwrap();
    println!(
        "parked at 1 ms: mean loads within {mean_gap:.2e}, position {drift:.2e} m, residual {residual:.3e} J"
    );
    assert!(mean_gap < 0.01, "mean loads off by {mean_gap}");
    // Stays put: within 1 mm (0.7 % of the wheel radius) of where the converged run settles.
    assert!(drift.abs() < 1e-3, "{drift} m");
    for d in [dir, reference] {
        std::fs::remove_dir_all(d).unwrap();
    }
}

#[test]
fn a_driving_wong_reece_rover_at_one_millisecond_keeps_the_distance_and_loads_of_rk4() {
    // Type-E's settling and drive-off (0.5 s still, the ramp to 0.285 m/s over 1 s): 3 s.
    let short = ["simulation.duration_s=3.0"];
    let column = "wheel_{w}.terrain.normal_force_n";
    // RK4 at the scenario's 0.4 ms has converged (type_e.toml's header: halving it moves the
    // distance by < 1e-4 and the peaks by < 0.6 %).
    let (reference, ok) = run_with("builtin:type-e", "drive-ref", "rk4", 4e-4, &short);
    assert!(ok);
    let (dir, ok) = run_with(
        "builtin:type-e",
        "drive-imp",
        "implicit-euler",
        1e-3,
        &short,
    );
    assert!(ok, "implicit Euler at 1 ms should complete");
    let (mean_gap, peak_gap) =
        load_gaps(&wheel_loads(&reference, column), &wheel_loads(&dir, column));
    let distance = |d: &Path| summary(d)["rover"]["distance_m"].as_f64().unwrap();
    let (d_ref, d_imp) = (distance(&reference), distance(&dir));
    let residual = summary(&dir)["final_energy_residual_j"].as_f64().unwrap();
    println!(
        "driving at 1 ms: distance {d_imp:.4} m vs {d_ref:.4} m, mean loads within \
         {mean_gap:.2e}, peaks within {peak_gap:.2e}, residual {residual:.3e} J"
    );
    // Measured when this was written: distance +0.05 %, means 0.25 %, peaks 1.0 %, residual
    // 0.15 J; with the drivetrain stepped linearly implicitly too (crates/drivetrain/src/
    // implicit.rs): distance −0.02 %, means 0.25 %, peaks 0.97 %, residual 0.16 J. With the rolling forces explicit (only the normal damper implicit) the same run
    // was 2.9 % short, its peaks 29 % high and its residual 18 J: the bounds sit between.
    assert!((d_imp / d_ref - 1.0).abs() < 0.005, "{d_imp} vs {d_ref} m");
    assert!(mean_gap < 0.01, "mean loads off by {mean_gap}");
    assert!(peak_gap < 0.05, "peak loads off by {peak_gap}");
    assert!(residual.abs() < 1.0, "residual {residual} J");
    for d in [dir, reference] {
        std::fs::remove_dir_all(d).unwrap();
    }
}

#[test]
fn the_peer_rover_on_wong_reece_wheels_at_five_milliseconds_keeps_the_loads_of_rk4() {
    // The peer's rover with its rigid wheels made Wong–Reece wheels on LETE sand (Type-E's
    // soil; the template's normal damper 3000 N·s/m stays): settling and the drive's start.
    let text = std::fs::read_to_string(peer()).unwrap().replacen(
        "model = \"rigid\"\nfriction_coefficient = 0.8\n",
        "model = \"wong-reece\"\nsoil = \"lete-sand\"\n",
        1,
    );
    assert!(text.contains("lete-sand"));
    let dir = out_dir("peer-wr-scenario");
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("peer_wong_reece.toml");
    std::fs::write(&file, text).unwrap();
    let file = file.to_string_lossy().into_owned();
    let short = ["simulation.duration_s=3.0"];
    let column = "wheel_{w}_contact.terrain.normal_force_n";
    // RK4 at 0.2 ms: its 10 s run's energy residual is 4e-7 J (measured when this was written).
    let (reference, ok) = run_with(&file, "peer-wr-ref", "rk4", 2e-4, &short);
    assert!(ok);
    let (imp, ok) = run_with(&file, "peer-wr-imp", "implicit-euler", 5e-3, &short);
    assert!(ok, "implicit Euler at 5 ms should complete");
    let (mean_gap, peak_gap) =
        load_gaps(&wheel_loads(&reference, column), &wheel_loads(&imp, column));
    let residual = summary(&imp)["final_energy_residual_j"].as_f64().unwrap();
    println!(
        "peer on Wong–Reece wheels at 5 ms: mean loads within {mean_gap:.2e}, peaks within \
         {peak_gap:.2e}, residual {residual:.3e} J"
    );
    // Issue 10's criterion, the wheel loads within 1 % (measured over these 3 s: means
    // 0.13 %, peaks 3.8 %; over 10 s 0.04 % and 3.8 %). With the rolling forces explicit the run diverged at 0.9 s (and at 1 ms
    // at 6 s): the audit's runaway check fails it.
    assert!(mean_gap < 0.01, "mean loads off by {mean_gap}");
    assert!(peak_gap < 0.1, "peak loads off by {peak_gap}");
    for d in [imp, reference, dir] {
        std::fs::remove_dir_all(d).unwrap();
    }
}

/// `roverdyn traverse` of `scenario` with `integrator` at `dt_s`: its `traverse.json` and its
/// summary, or `None` if the run did not complete.
fn traverse_with(
    scenario: &str,
    tag: &str,
    integrator: &str,
    dt_s: f64,
) -> Option<(serde_json::Value, serde_json::Value)> {
    let dir = out_dir(tag);
    let integ = format!("simulation.integrator=\"{integrator}\"");
    let dt = format!("simulation.dt_s={dt_s}");
    let out = roverdyn(&[
        "traverse",
        scenario,
        "--set",
        &integ,
        "--set",
        &dt,
        "--out",
        dir.to_str().unwrap(),
    ]);
    let result = out.status.success().then(|| {
        let t = std::fs::read_to_string(dir.join("traverse.json")).unwrap();
        (serde_json::from_str(&t).unwrap(), summary(&dir))
    });
    std::fs::remove_dir_all(dir).unwrap();
    result
}

#[test]
fn the_dc_driven_rover_on_sand_at_ten_milliseconds_keeps_the_traverse_of_rk4() {
    // examples/rover_on_sand.toml: four Wong–Reece wheels on RE 40 + 156:1 drives, whose
    // drivetrains implicit Euler steps linearly implicitly with their joints
    // (crates/drivetrain/src/implicit.rs). Reference: the file's own RK4 at 0.2 ms.
    let file = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../examples/rover_on_sand.toml")
        .to_string_lossy()
        .into_owned();
    // The gearhead's shaft spring on the wheel bounds explicit steps at 1.7 ms.
    assert!(traverse_with(&file, "sand-sie", "semi-implicit-euler", 5e-3).is_none());
    let (reference, _) = traverse_with(&file, "sand-ref", "rk4", 2e-4).unwrap();
    let (t, s) = traverse_with(&file, "sand-imp", "implicit-euler", 1e-2).unwrap();
    let gap = |a: &serde_json::Value, b: &serde_json::Value| {
        (a.as_f64().unwrap() / b.as_f64().unwrap() - 1.0).abs()
    };
    let mut gaps = vec![
        ("distance", gap(&t["distance_m"], &reference["distance_m"])),
        ("mean slip", gap(&t["mean_slip"], &reference["mean_slip"])),
        (
            "energy",
            gap(&t["supplied_energy_j"], &reference["supplied_energy_j"]),
        ),
    ];
    let wheels = t["wheels"].as_array().unwrap();
    for (w, r) in wheels.iter().zip(reference["wheels"].as_array().unwrap()) {
        gaps.push((
            "mean sinkage",
            gap(&w["mean_sinkage_m"], &r["mean_sinkage_m"]),
        ));
        gaps.push(("mean load", gap(&w["mean_load_n"], &r["mean_load_n"])));
    }
    println!("rover on sand at 10 ms against RK4 at 0.2 ms: {gaps:?}");
    // Issue 10's 1 % (measured when this was written: at most 0.35 %, the mean loads; the peak
    // loads of the settling drop and the drive's start are 13 % off and are not asserted).
    for (what, g) in gaps {
        assert!(g < 0.01, "{what} off by {g}");
    }
    let supplied = reference["supplied_energy_j"].as_f64().unwrap();
    let residual = s["final_energy_residual_j"].as_f64().unwrap();
    let dissipated = s["numerical_dissipation_j"].as_f64().unwrap();
    // The implicit step's losses are booked (1.3 J measured), the residual stays below 1 % of
    // the energy supplied (1.2 J of 305 J measured).
    assert!(dissipated > 0.0, "numerical dissipation {dissipated} J");
    assert!(residual.abs() < 0.01 * supplied, "residual {residual} J");
}
