//! One case of a sweep: build the scenario with the case's overrides, run it into its folder,
//! and say how it went. Nothing that goes wrong in a case leaves it: a bad override, a model
//! that does not assemble, a divergence, an unwritable file or a panic become the case's
//! [`CaseStatus`] and message.

use roverdyn_scenario::{Override, Scenario};
use roverdyn_sim::{CsvRecorder, Recorder, RunStatus, Simulation, Summary, SummaryRecorder};
use serde::Serialize;
use std::path::Path;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

use crate::final_values::FinalValues;
use crate::grid::Case;

/// How a case ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum CaseStatus {
    /// The whole time span was simulated.
    Completed,
    /// The run stopped early (non-finite state, runaway energy); its samples were written.
    Diverged,
    /// The sweep was asked to stop while the case ran; its samples so far were written.
    Interrupted,
    /// A recorder ended the run when it found the rover stuck; its samples were written.
    Stuck,
    /// A recorder ended the run when it had the answer it watched for; its samples were
    /// written.
    Decided,
    /// The sweep was asked to stop before the case began.
    Skipped,
    /// The case could not run or its output could not be written (see the message).
    Error,
}

impl CaseStatus {
    /// The name written in the tables.
    pub fn name(self) -> &'static str {
        match self {
            Self::Completed => "completed",
            Self::Diverged => "diverged",
            Self::Interrupted => "interrupted",
            Self::Stuck => "stuck",
            Self::Decided => "decided",
            Self::Skipped => "skipped",
            Self::Error => "error",
        }
    }
}

/// The figures of a case that ran (from its [`Summary`]).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CaseFigures {
    /// Accepted steps.
    pub steps: u64,
    /// Simulated time [s].
    pub simulated_time_s: f64,
    /// Wall-clock time of the loop [s]; the only figure that depends on the machine.
    pub wall_time_s: f64,
    /// Simulated time per wall-clock time; depends on the machine.
    pub real_time_factor: f64,
    /// The energy audit's residual at the end [J].
    pub final_energy_residual_j: f64,
    /// Largest |residual| over the energy scale.
    pub max_relative_energy_residual: f64,
    /// Largest loop-closure position error [m].
    pub max_loop_violation_m: f64,
}

impl CaseFigures {
    fn of(s: &Summary) -> Self {
        Self {
            steps: s.steps,
            simulated_time_s: s.simulated_time_s,
            wall_time_s: s.wall_time_s,
            real_time_factor: s.real_time_factor,
            final_energy_residual_j: s.final_energy_residual_j,
            max_relative_energy_residual: s.max_relative_energy_residual,
            max_loop_violation_m: s.max_loop_violation_m,
        }
    }
}

/// What one case did.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CaseOutcome {
    /// Position in the sweep, from 0.
    pub index: usize,
    /// Its folder, relative to the sweep's output folder.
    pub dir: String,
    /// The varied keys and the values this case took.
    pub settings: Vec<(String, String)>,
    /// How it ended.
    pub status: CaseStatus,
    /// Why it did not complete, the scenario's warnings, or nothing.
    pub message: String,
    /// The run's figures; `None` when it did not start.
    pub figures: Option<CaseFigures>,
    /// The last sample of each requested column; `None` when the run lacks it or did not start.
    pub finals: Vec<Option<f64>>,
}

/// What every case shares: the scenario text, the overrides of every case, the columns to
/// tabulate and the stop flag.
pub(crate) struct Shared<'a> {
    pub file: &'a Path,
    pub text: &'a str,
    pub base: &'a [Override],
    pub finals: &'a [String],
    pub stop: Arc<AtomicBool>,
}

/// Runs `case` into `dir` (which the runner named `dir_name`); never fails, never panics out.
pub(crate) fn run_case(
    shared: &Shared<'_>,
    case: &Case,
    dir: &Path,
    dir_name: &str,
) -> CaseOutcome {
    let mut outcome = CaseOutcome {
        index: case.index,
        dir: dir_name.to_string(),
        settings: case
            .overrides
            .iter()
            .map(|o| (o.path.clone(), o.value.clone()))
            .collect(),
        status: CaseStatus::Skipped,
        message: String::new(),
        figures: None,
        finals: vec![None; shared.finals.len()],
    };
    if shared.stop.load(Ordering::Relaxed) {
        return outcome;
    }
    let ran = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        simulate_case(shared, case, dir)
    }));
    match ran {
        Ok(Ok(run)) => {
            outcome.status = match &run.summary.status {
                RunStatus::Completed => CaseStatus::Completed,
                RunStatus::Diverged { .. } => CaseStatus::Diverged,
                RunStatus::Interrupted { .. } => CaseStatus::Interrupted,
                RunStatus::Stuck { .. } => CaseStatus::Stuck,
                RunStatus::Decided { .. } => CaseStatus::Decided,
            };
            let mut notes = run.warnings;
            if let RunStatus::Diverged { t_s, reason } = &run.summary.status {
                notes.insert(0, format!("diverged at t = {t_s} s: {reason}"));
            }
            notes.extend(run.missing.iter().map(|c| format!("no column `{c}`")));
            outcome.message = notes.join("; ");
            outcome.figures = Some(CaseFigures::of(&run.summary));
            outcome.finals = run.finals;
        }
        Ok(Err(message)) => {
            outcome.status = CaseStatus::Error;
            outcome.message = message;
        }
        Err(panic) => {
            outcome.status = CaseStatus::Error;
            let what = panic
                .downcast_ref::<String>()
                .map(String::as_str)
                .or_else(|| panic.downcast_ref::<&str>().copied())
                .unwrap_or("no message");
            outcome.message = format!("panicked: {what}");
        }
    }
    outcome
}

/// A case that ran: its summary, its warnings, the tabulated values and the missing columns.
struct CaseRun {
    summary: Summary,
    warnings: Vec<String>,
    finals: Vec<Option<f64>>,
    missing: Vec<String>,
}

/// Builds and runs one case, writing `timeseries.csv` and `summary.json` into `dir`.
fn simulate_case(shared: &Shared<'_>, case: &Case, dir: &Path) -> Result<CaseRun, String> {
    let overrides: Vec<Override> = shared.base.iter().chain(&case.overrides).cloned().collect();
    let scenario: Scenario =
        roverdyn_scenario::parse_spec_with(shared.file, shared.text, &overrides)
            .and_then(|s| s.build())
            .map_err(|e| e.to_string())?;
    let settings = crate::settings::run_settings(&scenario.settings);
    let components = scenario.components().map_err(|e| e.to_string())?;
    roverdyn_io::ensure_writable_dir(dir).map_err(|e| e.to_string())?;
    let mut sim = Simulation::new(
        &scenario.model,
        components,
        &scenario.initial_state,
        &settings,
    )
    .map_err(|e| format!("{}: {e}", shared.file.display()))?;
    sim.stop_on(shared.stop.clone());
    let mut warnings = scenario.warnings();
    let row = sim.initial_row();
    warnings.extend(scenario.start_warnings(sim.columns(), &row));
    let mut csv = CsvRecorder::new(dir.join("timeseries.csv"));
    let mut summary_file = SummaryRecorder::new(dir.join("summary.json"));
    let mut finals = FinalValues::new(shared.finals);
    let recorders: &mut [&mut dyn Recorder] = &mut [&mut csv, &mut summary_file, &mut finals];
    let summary = sim.run(recorders, &mut |_| {}).map_err(|e| e.to_string())?;
    let missing = finals.missing().into_iter().map(String::from).collect();
    Ok(CaseRun {
        summary,
        warnings,
        finals: finals.into_values(),
        missing,
    })
}
