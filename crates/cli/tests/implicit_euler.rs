//! The implicit-damping integrator (`integrator = "implicit-euler"`) end to end through the
//! binary, against the explicit methods at their converged steps (a second algorithm):
//! - the MuJoCo peer's rover (`examples/peer/type_e_like_flat.toml`) settling onto flat ground
//!   and starting to drive, at 5 ms, where semi-implicit Euler diverges at 2 ms;
//! - the built-in Type-E rover parked on LETE sand (Wong–Reece wheels, DC drives), at 1 ms,
//!   where semi-implicit Euler diverges.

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
