//! What a run reports when it ends: how it ended and its figures (`summary.json`).

use crate::system::ComponentEnergy;
use crate::timings::StageTime;
use serde::Serialize;

/// How a run ended.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "status", rename_all = "snake_case")]
pub enum RunStatus {
    /// The whole time span was simulated.
    Completed,
    /// The run stopped early; the samples up to `t_s` are kept.
    Diverged {
        /// Time of the last good state [s].
        t_s: f64,
        /// What went wrong.
        reason: String,
    },
    /// The run was asked to stop (a signal, through [`crate::Simulation::stop_on`]) and ended
    /// at the end of the step in progress; the samples up to `t_s` are kept.
    Interrupted {
        /// Time of the last state [s].
        t_s: f64,
    },
    /// A recorder found the rover stuck ([`crate::StopRequest::Stuck`]) and the run ended at the
    /// end of that step; the samples up to `t_s` are kept, and the summary's `rover.stuck` says
    /// where and why.
    Stuck {
        /// Time of the last state [s].
        t_s: f64,
    },
    /// A recorder had the answer it watched the run for ([`crate::StopRequest::Decided`]: a
    /// climb's verdict) and the run ended at the end of that step; the samples up to `t_s` are
    /// kept.
    Decided {
        /// Time of the last state [s].
        t_s: f64,
    },
}

/// The figures a run reports in `summary.json`.
#[derive(Debug, Clone, Serialize)]
pub struct Summary {
    /// How the run ended.
    #[serde(flatten)]
    pub status: RunStatus,
    /// Integration method.
    pub integrator: String,
    /// Accepted steps.
    pub steps: u64,
    /// Rejected step attempts (adaptive method only).
    pub rejected_steps: u64,
    /// Simulated time [s].
    pub simulated_time_s: f64,
    /// Wall-clock time of the loop [s].
    pub wall_time_s: f64,
    /// Simulated time per wall-clock time.
    pub real_time_factor: f64,
    /// Accepted steps per wall-clock second.
    pub steps_per_s: f64,
    /// H(t_end) − H(0) − ∫(P_in − P_diss + P_constraint) dt [J].
    pub final_energy_residual_j: f64,
    /// Largest |residual| over the samples [J].
    pub max_abs_energy_residual_j: f64,
    /// Largest |residual| / energy scale over the samples: the share that
    /// [`crate::RunSettings::max_relative_energy_residual`] bounds.
    pub max_relative_energy_residual: f64,
    /// Energy the loop-drift stabilisation did, ∫ P_constraint dt, at the end [J].
    pub constraint_work_j: f64,
    /// Energy the exponential integrator's update removed from the stiff stores (motor
    /// windings) beyond what its stages booked, at the end [J]: an audit term of its own, so
    /// the residual stays the integration error; only with `etdrk4`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub numerical_dissipation_j: Option<f64>,
    /// Largest loop-closure position error over the samples [m].
    pub max_loop_violation_m: f64,
    /// Largest loop-closure orientation error over the samples [rad].
    pub max_loop_violation_rad: f64,
    /// Where the energy came from and went: each component's supplied and dissipated energy
    /// over the run and what it stores at the end.
    pub components: Vec<ComponentEnergy>,
    /// Energy the mechanism's own joint and stop damping dissipated [J]: the total dissipation
    /// less the components' shares.
    pub mechanism_dissipated_j: f64,
    /// Wall time per stage, when [`RunSettings::stage_timings`] is on.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub stage_times: Option<Vec<StageTime>>,
}
