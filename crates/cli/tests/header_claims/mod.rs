//! The result numbers example headers state, checked on the determinism runs (which already
//! simulate every example, so these checks cost no simulation). Each function reads one run
//! folder; an example whose claims another test checks on its own run is not listed here.
//! Unless a comment says otherwise, a number is checked to the digits the header writes it
//! with (half a unit of its last digit).

use crate::common::{column, read_csv};
use std::path::Path;

mod traverse;

/// Checks the header claims of example `name` run into `run`, if this module lists it.
pub fn check(name: &str, run: &Path) {
    match name {
        "traverse_dem" => return traverse::traverse_dem(run),
        "traverse_rock_field" => return traverse::traverse_rock_field(run),
        "rover_navigation" => return rover_navigation(run),
        _ => {}
    }
    let (header, rows) = read_csv(&run.join("timeseries.csv"));
    let col = |n: &str| column(&header, &rows, n);
    match name {
        "block_on_tilting_ground" => block_on_tilting_ground(&col),
        "double_pendulum" => double_pendulum(&col),
        "free_body_intermediate_axis" => free_body_intermediate_axis(&col),
        "parallelogram_suspension" => parallelogram_suspension(&col),
        "simple_pendulum" => simple_pendulum(&col),
        _ => {}
    }
}

/// "the last at t = 52.3 s": `roverdyn run` prints the navigation report, every waypoint
/// reached in order (the locomotion crate's tests check the physics of it).
fn rover_navigation(run: &Path) {
    let stdout = std::fs::read_to_string(run.join("stdout.txt")).unwrap();
    let lines: Vec<&str> = stdout
        .lines()
        .filter(|l| l.starts_with("locomotion: waypoint"))
        .collect();
    assert_eq!(lines.len(), 4, "{stdout}");
    for (k, line) in lines.iter().enumerate() {
        assert!(
            line.starts_with(&format!("locomotion: waypoint {k} reached at t = ")),
            "{line}"
        );
    }
    let last_s: f64 = lines[3]
        .trim_start_matches("locomotion: waypoint 3 reached at t = ")
        .trim_end_matches(" s")
        .parse()
        .unwrap_or_else(|e| panic!("{}: {e}", lines[3]));
    assert!((last_s - 52.3).abs() < 0.05, "{}", lines[3]);
}

/// H = T + V at every sample.
fn hamiltonian(col: &dyn Fn(&str) -> Vec<f64>) -> Vec<f64> {
    let (t, v) = (col("energy.kinetic"), col("energy.potential"));
    t.iter().zip(&v).map(|(a, b)| a + b).collect()
}

fn max_abs_deviation(values: &[f64], reference: f64) -> f64 {
    values
        .iter()
        .map(|v| (v - reference).abs())
        .fold(0.0, f64::max)
}

/// "Sticks until 26.57° at t = 3.78 s (stick extension 0.26 mm); slid 1 cm from there at
/// 27.64° (t = 4.32 s); 0.696 m by the end (6 s, 31°), a rigid block 0.6955 m."
///
/// Reference: the block slides once the slope θ = 20° + ω (t − 0.5 s), ω = 2°/s, passes
/// θ_b = atan μ; from there θ − θ_b = ω τ and a = g (sin θ − μ cos θ) = g √(1 + μ²) sin ωτ, so
/// x(τ) = g √(1 + μ²) (ωτ − sin ωτ) / ω² (≈ g √(1 + μ²) ω τ³ / 6, the header's estimate).
fn block_on_tilting_ground(col: &dyn Fn(&str) -> Vec<f64>) {
    let (t, x, y) = (col("t"), col("float.px"), col("float.py"));
    let (g, mu, omega) = (9.81_f64, 0.5_f64, 2f64.to_radians());
    let theta_b_deg = mu.atan().to_degrees();
    let t_b = 0.5 + (theta_b_deg - 20.0) / 2.0;
    let slope_deg = |time: f64| 20.0 + 2.0 * (time - 0.5);
    assert!((theta_b_deg - 26.57).abs() < 5e-3 && (t_b - 3.78).abs() < 5e-3);
    // Up to t_b it has not left the start by more than the stick extension.
    let from = |k: usize, base: usize| (x[k] - x[base]).hypot(y[k] - y[base]);
    let stuck: Vec<usize> = (0..t.len()).filter(|&k| t[k] <= t_b).collect();
    let stick_m = stuck.iter().map(|&k| from(k, 0)).fold(0.0, f64::max);
    assert!(
        (stick_m - 0.26e-3).abs() < 5e-6,
        "stick extension {stick_m} m"
    );
    // Slid distance from the last sample before the break-away (t_b − 2.5 ms: x(τ) ∝ τ³ moves
    // ~1e-7 m in that time).
    let base = *stuck.last().expect("samples before the break-away");
    let slid: Vec<f64> = (0..t.len()).map(|k| from(k, base)).collect();
    // The 1 cm crossing, linearly interpolated between the 10 ms samples (error
    // ~(10 ms)² x''/(8 x') ≈ 5e-5 s there).
    let k = (base..t.len())
        .find(|&k| slid[k] >= 0.01)
        .expect("slides 1 cm");
    let t_1cm = t[k - 1] + (0.01 - slid[k - 1]) / (slid[k] - slid[k - 1]) * (t[k] - t[k - 1]);
    assert!((t_1cm - 4.32).abs() < 5e-3, "1 cm at t = {t_1cm} s");
    let theta_1cm = slope_deg(t_1cm);
    assert!((theta_1cm - 27.64).abs() < 5e-3, "1 cm at {theta_1cm}°");
    // At the end: the model departs from a rigid block only by its contact springs, whose
    // stretch is the 0.26 mm stick extension, so 1 mm bounds the difference.
    let end = t.len() - 1;
    let tau = t[end] - t_b;
    let rigid_m = g * (1.0 + mu * mu).sqrt() * (omega * tau - (omega * tau).sin()) / omega.powi(2);
    assert!((slope_deg(t[end]) - 31.0).abs() < 1e-9);
    assert!((rigid_m - 0.6955).abs() < 5e-5, "rigid block {rigid_m} m");
    assert!((slid[end] - 0.696).abs() < 5e-4, "slid {} m", slid[end]);
    assert!((slid[end] - rigid_m).abs() < 1e-3, "slid {} m", slid[end]);
}

/// "H = −18.305709 J is conserved for all time."
fn double_pendulum(col: &dyn Fn(&str) -> Vec<f64>) {
    let dev = max_abs_deviation(&hamiltonian(col), -18.305_709);
    assert!(dev < 5e-7, "H drifts {dev} J from −18.305709 J");
}

/// "ω_y ∝ sn τ reverses sign every 10.9776 s; H = 4.0002 J conserved."
fn free_body_intermediate_axis(col: &dyn Fn(&str) -> Vec<f64>) {
    let (t, w) = (col("t"), col("float.wy"));
    // Reversals, linearly interpolated between the 10 ms samples: ω_y passes zero at its
    // steepest, where sn is straight to (10 ms)²·|ω̈/ω̇|/8 ≈ 1e-5 s.
    let reversals: Vec<f64> = (1..t.len())
        .filter(|&k| (w[k - 1] > 0.0) != (w[k] > 0.0))
        .map(|k| t[k - 1] + (t[k] - t[k - 1]) * w[k - 1] / (w[k - 1] - w[k]))
        .collect();
    // 40 s / 10.9776 s: "about 3.6 times", that is four reversals after the first quarter.
    assert_eq!(reversals.len(), 4, "{reversals:?}");
    for pair in reversals.windows(2) {
        let half_period = pair[1] - pair[0];
        assert!((half_period - 10.9776).abs() < 5e-5, "{reversals:?}");
    }
    // dopri5 at rtol 1e-10 over ~4000 steps: at most 4e-7 relative, hence 1e-6 J.
    let dev = max_abs_deviation(&hamiltonian(col), 4.0002);
    assert!(dev < 1e-6, "H drifts {dev} J from 4.0002 J");
}

/// "Settles at θ = 0.0514344 rad, the upright 25.706 mm lower, within ~1 s; the upright's
/// orientation is constant."
fn parallelogram_suspension(col: &dyn Fn(&str) -> Vec<f64>) {
    let (t, arm, knuckle) = (col("t"), col("lower_pivot.q"), col("lower_knuckle.q"));
    let theta_eq = 0.051_434_4;
    // The swing decays as e^(−c t / 2I) = e^(−4.84 t/s): by 3 s it is 5e-7 of the 0.05 rad start,
    // 3e-8 rad, inside the header's last digit; by 1 s it is 0.8 %, "settled" read as within 1 %.
    let end = *arm.last().unwrap();
    assert!((end - theta_eq).abs() < 5e-8, "θ(3 s) = {end}");
    let drop_mm = 500.0 * end.sin();
    assert!(
        (drop_mm - 25.706).abs() < 5e-4,
        "upright {drop_mm} mm lower"
    );
    for k in (0..t.len()).filter(|&k| t[k] >= 1.0) {
        assert!((arm[k] - theta_eq).abs() < 0.01 * theta_eq, "t = {}", t[k]);
    }
    // The loop holds the knuckle at minus the arm angle to round-off (the run's loop drift is
    // ~1e-16 m).
    let twist = arm
        .iter()
        .zip(&knuckle)
        .map(|(a, b)| (a + b).abs())
        .fold(0.0, f64::max);
    assert!(twist < 1e-12, "the upright turned by {twist} rad");
}

/// "The angle swings between ±60° and H = −4.905 J is conserved."
fn simple_pendulum(col: &dyn Fn(&str) -> Vec<f64>) {
    let q = col("hinge.q");
    let amplitude = 60f64.to_radians();
    // 10 ms samples catch a turning point within 5 ms: ½ |θ̈| (5 ms)² = ½ g sin 60° · 2.5e-5 ≈ 1e-4.
    let (lo, hi) = q
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &v| {
            (l.min(v), h.max(v))
        });
    assert!(hi <= amplitude + 1e-12 && amplitude - hi < 1e-4, "max {hi}");
    assert!(
        lo >= -amplitude - 1e-12 && lo + amplitude < 1e-4,
        "min {lo}"
    );
    // RK4 at 1 ms on ω ≈ 3 rad/s: relative error ~(ω h)⁴ per period, ~1e-10 J over the run.
    let dev = max_abs_deviation(&hamiltonian(col), -4.905);
    assert!(dev < 1e-9, "H drifts {dev} J from −4.905 J");
}
