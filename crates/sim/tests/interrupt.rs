//! A stop request ends a run at the end of the step in progress, as `Interrupted`, with the
//! samples so far finished like those of any other run; a recorder's stop request
//! ([`Recorder::stop_request`]) ends it the same way, as `Stuck` or `Decided`.

use nalgebra::Vector3;
use roverdyn_integrators::{IntegratorKind, IntegratorSettings};
use roverdyn_multibody::{Model, State};
use roverdyn_sim::{
    OutputError, Recorder, RunInfo, RunSettings, RunStatus, SampleRow, SeriesRecorder, Simulation,
    StopRequest, Summary,
};
use roverdyn_test_support::{free_body, free_state};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

/// A box tumbling in free fall, to run for 1000 s at 1 ms steps with a sample per step.
fn tumbling_box() -> (Model, State, RunSettings) {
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
    (model, initial, settings)
}

#[test]
fn a_raised_stop_flag_ends_the_run_after_the_current_step_as_interrupted() {
    let (model, initial, settings) = tumbling_box();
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

/// Makes `request` once it has recorded a sample at or after `from_s`.
struct StopAfter {
    from_s: f64,
    request: StopRequest,
    seen: bool,
}

impl Recorder for StopAfter {
    fn begin(&mut self, _: &RunInfo<'_>) -> Result<(), OutputError> {
        Ok(())
    }

    fn record(&mut self, sample: &SampleRow<'_>) -> Result<(), OutputError> {
        self.seen |= sample.t >= self.from_s;
        Ok(())
    }

    fn finish(&mut self, _: &Summary) -> Result<(), OutputError> {
        Ok(())
    }

    fn stop_request(&self) -> Option<StopRequest> {
        self.seen.then_some(self.request)
    }
}

/// Runs the tumbling box with a [`StopAfter`]; the summary and the number of samples kept.
fn stopped_after(from_s: f64, request: StopRequest) -> (Summary, usize) {
    let (model, initial, settings) = tumbling_box();
    let mut sim = Simulation::new(&model, Vec::new(), &initial, &settings).unwrap();
    let mut stop = StopAfter {
        from_s,
        request,
        seen: false,
    };
    let mut series = SeriesRecorder::default();
    let summary = sim.run(&mut [&mut series, &mut stop], &mut |_| {}).unwrap();
    (summary, series.into_series().rows.len())
}

#[test]
fn a_recorders_stop_request_ends_the_run_after_the_step_it_recorded_as_stuck() {
    let (summary, samples) = stopped_after(0.0395, StopRequest::Stuck);
    // The 40th step's sample (t = 0.040 s) is the first at or after 0.0395 s: the run ends
    // there, not 10⁶ steps later, and every recorder has that sample.
    assert_eq!(summary.steps, 40);
    match summary.status {
        RunStatus::Stuck { t_s } => assert!((t_s - 0.040).abs() < 1e-12, "{t_s}"),
        other => panic!("expected a stuck run, got {other:?}"),
    }
    assert_eq!(samples, 41);
}

#[test]
fn a_recorder_that_has_decided_ends_the_run_after_the_step_it_recorded() {
    let (summary, samples) = stopped_after(0.0195, StopRequest::Decided);
    // The 20th step's sample (t = 0.020 s) is the first at or after 0.0195 s.
    assert_eq!(summary.steps, 20);
    match summary.status {
        RunStatus::Decided { t_s } => assert!((t_s - 0.020).abs() < 1e-12, "{t_s}"),
        other => panic!("expected a decided run, got {other:?}"),
    }
    assert_eq!(samples, 21);
}
