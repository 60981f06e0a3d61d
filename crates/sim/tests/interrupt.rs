//! A stop request ends a run at the end of the step in progress, as `Interrupted`, with the
//! samples so far finished like those of any other run.

use nalgebra::Vector3;
use roverdyn_integrators::{IntegratorKind, IntegratorSettings};
use roverdyn_sim::{RunSettings, RunStatus, SeriesRecorder, Simulation};
use roverdyn_test_support::{free_body, free_state};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

#[test]
fn a_raised_stop_flag_ends_the_run_after_the_current_step_as_interrupted() {
    let model = free_body("box", 2.0, [0.1, 0.2, 0.3], Vector3::new(0.0, 0.0, -9.81));
    let initial = free_state(&model, [0.0; 3], [0.1, 2.0, 0.1], [1.0, 0.0, 0.0]);
    let settings = RunSettings::new(
        1e3,
        1e-3,
        IntegratorSettings {
            kind: IntegratorKind::Rk4,
            ..IntegratorSettings::default()
        },
    );
    let mut sim = Simulation::new(&model, Vec::new(), &initial, &settings).unwrap();
    let flag = Arc::new(AtomicBool::new(false));
    sim.stop_on(flag.clone());
    let mut series = SeriesRecorder::default();
    // The flag goes up from the progress callback, i.e. in the middle of the 25th step's
    // record stage: the run must end right after that step, not run on for 10⁶ steps.
    let mut samples = 0;
    let summary = sim
        .run(&mut [&mut series], &mut |_| {
            samples += 1;
            if samples == 25 {
                flag.store(true, Ordering::Relaxed);
            }
        })
        .unwrap();
    assert_eq!(summary.steps, 25);
    match summary.status {
        RunStatus::Interrupted { t_s } => assert!((t_s - 0.025).abs() < 1e-12, "{t_s}"),
        other => panic!("expected an interrupted run, got {other:?}"),
    }
    // The initial sample and one per step, all finite.
    let series = series.into_series();
    assert_eq!(series.rows.len(), 26);
    assert!(series.rows.iter().flatten().all(|x| x.is_finite()));
}
