//! The simulation state is the whole state: a run snapshotted part-way, restored into a fresh
//! simulation and continued gives the same samples, bit for bit, as the uninterrupted run; and a
//! run can move to another thread.

use roverdyn_scenario::{Scenario, parse_spec};
use roverdyn_sim::{RunSettings, SeriesRecorder, Simulation, TimeSeries};
use std::path::Path;

fn example(name: &str, edit: impl Fn(String) -> String) -> Scenario {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../examples")
        .join(name);
    let text = edit(std::fs::read_to_string(&path).unwrap());
    parse_spec(&path, &text).and_then(|s| s.build()).unwrap()
}

fn settings(s: &Scenario, duration_s: f64) -> RunSettings {
    let st = &s.settings;
    RunSettings::new(duration_s, st.dt_s, st.integrator_settings())
        .sampled_every(st.sample_interval_s)
}

/// A fresh simulation of `s` (new components) over `duration_s`.
fn simulation(s: &Scenario, duration_s: f64) -> Simulation<'_> {
    Simulation::new(
        &s.model,
        s.components().unwrap(),
        &s.initial_state,
        &settings(s, duration_s),
    )
    .unwrap()
}

/// The whole run in one go.
fn uninterrupted(s: &Scenario, duration_s: f64) -> TimeSeries {
    let mut sim = simulation(s, duration_s);
    let mut series = SeriesRecorder::default();
    sim.run(&mut [&mut series], &mut |_| {}).unwrap();
    series.into_series()
}

/// The run to `t_mid`, snapshotted; a fresh simulation (new components) restores the snapshot
/// and runs to the end. Returns its samples after the restore.
fn resumed(s: &Scenario, duration_s: f64, t_mid: f64) -> TimeSeries {
    let mut first = simulation(s, duration_s);
    let mut ignore = SeriesRecorder::default();
    first
        .run_until(t_mid, &mut [&mut ignore], &mut |_| {})
        .unwrap();
    let snapshot = first.snapshot();
    drop(first);
    let mut second = simulation(s, duration_s);
    second.restore(&snapshot);
    let mut series = SeriesRecorder::default();
    second.run(&mut [&mut series], &mut |_| {}).unwrap();
    series.into_series()
}

/// Every row of `tail` equals, bit for bit, the row of `whole` at the same time.
fn assert_tail_identical(whole: &TimeSeries, tail: &TimeSeries) {
    assert_eq!(whole.columns, tail.columns);
    assert!(
        tail.rows.len() > 10,
        "only {} rows after the restore",
        tail.rows.len()
    );
    let offset = whole.rows.len() - tail.rows.len();
    for (k, row) in tail.rows.iter().enumerate() {
        let want = &whole.rows[offset + k];
        for (c, (a, b)) in want.iter().zip(row).enumerate() {
            assert_eq!(
                a.to_bits(),
                b.to_bits(),
                "{} at t = {}: {a} uninterrupted, {b} resumed",
                whole.columns[c],
                row[0]
            );
        }
    }
}

#[test]
fn a_rover_on_sand_with_ruts_resumes_bit_identically_from_a_snapshot() {
    // Wong–Reece wheels with warm starts and a shared rut map, four DC drives with their
    // currents and controller integrals, the audit ledger: every kind of state there is. The
    // drives spin up ten times as fast as in the example, so that the rear wheels (0.6 m
    // behind) reach the front wheels' ruts (at t ≈ 2.2 s) in the resumed part of the run.
    let s = example("rover_on_sand.toml", |t| {
        t.replace(
            "rad_per_s = [0.0, 0.0, 2.0]",
            "rad_per_s = [0.0, 0.0, 20.0]",
        ) + "\n[contact.terrain_memory]\ncell_m = 0.02\n"
    });
    let whole = uninterrupted(&s, 2.3);
    let tail = resumed(&s, 2.3, 1.5);
    let rut = whole
        .column("wheel_rl_contact.terrain.rut_depth_m")
        .unwrap();
    let after = whole.rows.len() - tail.rows.len();
    assert!(
        rut[..after].iter().all(|&z| z == 0.0) && rut[after..].iter().any(|&z| z > 0.0),
        "the rear wheel must meet the front rut only after the restore"
    );
    assert_tail_identical(&whole, &tail);
}

/// The run to `t_mid`, snapshotted, run on to the end, then restored in the same simulation
/// and run to the end again: its components then hold what their after-step stage located at
/// the end, a state the restored run never has. Returns the samples of the second run.
fn rewound(s: &Scenario, duration_s: f64, t_mid: f64) -> TimeSeries {
    let mut sim = simulation(s, duration_s);
    let mut ignore = SeriesRecorder::default();
    sim.run_until(t_mid, &mut [&mut ignore], &mut |_| {})
        .unwrap();
    let snapshot = sim.snapshot();
    sim.run_until(f64::INFINITY, &mut [&mut ignore], &mut |_| {})
        .unwrap();
    sim.restore(&snapshot);
    let mut series = SeriesRecorder::default();
    sim.run(&mut [&mut series], &mut |_| {}).unwrap();
    // The simulation began its recorders in its first run, so this one was never told the
    // columns; its rows are the simulation's columns.
    let mut tail = series.into_series();
    tail.columns = sim.columns().to_vec();
    tail
}

#[test]
fn a_rover_rewound_in_its_own_simulation_adopts_no_stale_contact_geometry() {
    // The peer's six sphere wheels under semi-implicit Euler, whose every step's evaluation
    // adopts the after-step's contact geometry: on its flat ground (closed form, keyed by
    // the wheel poses and twists) and on a corrugation (Newton, keyed by the warm start too).
    let sampled = |t: String| t.replace("sample_interval_s = 0.1", "sample_interval_s = 0.01");
    let corrugated = |t: String| {
        sampled(t).replace(
            "kind = \"plane\"\nheight_m = 0.0\n",
            "kind = \"sinusoid\"\namplitude_m = 0.02\nwavelength_m = 0.7\nazimuth_deg = 20.0\n",
        )
    };
    for s in [
        example("peer/type_e_like_flat.toml", sampled),
        example("peer/type_e_like_flat.toml", corrugated),
    ] {
        let whole = uninterrupted(&s, 0.5);
        assert_tail_identical(&whole, &rewound(&s, 0.5, 0.2));
    }
}

#[test]
fn an_adaptive_run_resumes_bit_identically_from_a_snapshot() {
    // Dormand–Prince carries its step proposal and first stage between steps.
    let s = example("double_pendulum.toml", |t| t);
    let whole = uninterrupted(&s, 2.0);
    let tail = resumed(&s, 2.0, 0.77);
    assert_tail_identical(&whole, &tail);
}

#[test]
fn a_run_moves_to_another_thread() {
    fn assert_send<T: Send>(_: &T) {}
    let s = example("rover_on_sand.toml", |t| t);
    let here = uninterrupted(&s, 0.05);
    let mut sim = Simulation::new(
        &s.model,
        s.components().unwrap(),
        &s.initial_state,
        &settings(&s, 0.05),
    )
    .unwrap();
    assert_send(&sim);
    let there = std::thread::scope(|scope| {
        scope
            .spawn(move || {
                let mut series = SeriesRecorder::default();
                sim.run(&mut [&mut series], &mut |_| {}).unwrap();
                series.into_series()
            })
            .join()
            .unwrap()
    });
    assert_eq!(here, there);
}
