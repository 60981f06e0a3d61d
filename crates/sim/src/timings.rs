//! Stage timers: wall time spent in each named stage of the step, for `roverdyn run --timings`.
//!
//! Off by default: reading the clock costs tens of nanoseconds, which a one-joint model's whole
//! step would notice. When on, the integrator's own work (stage combinations, retractions) is
//! the step's time less the rate-evaluation stages inside it.

use serde::Serialize;
use std::time::{Duration, Instant};

/// The stages of a step, in order.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stage {
    /// Forward kinematics and velocities of the mechanism.
    Kinematics = 0,
    /// Contact detection and contact forces.
    Contacts,
    /// The other components' efforts (drivetrains, controllers).
    Forces,
    /// Forward dynamics: accelerations under the efforts, with the loop closures.
    Dynamics,
    /// The integrator's own work between rate evaluations.
    Integrate,
    /// Discrete updates after an accepted step (warm starts, terrain memory, ledger).
    AfterStep,
    /// Measuring and writing a sample (energies, signals, recorders).
    Record,
}

impl Stage {
    /// Every stage, in step order.
    pub const ALL: [Stage; 7] = [
        Stage::Kinematics,
        Stage::Contacts,
        Stage::Forces,
        Stage::Dynamics,
        Stage::Integrate,
        Stage::AfterStep,
        Stage::Record,
    ];

    /// The stage's name in reports.
    pub fn name(self) -> &'static str {
        match self {
            Stage::Kinematics => "kinematics",
            Stage::Contacts => "contacts",
            Stage::Forces => "component forces",
            Stage::Dynamics => "dynamics",
            Stage::Integrate => "integrate",
            Stage::AfterStep => "after-step",
            Stage::Record => "record",
        }
    }
}

/// Accumulated wall time per stage.
#[derive(Clone, Debug, Default)]
pub struct StageTimer {
    enabled: bool,
    total: [Duration; 7],
}

impl StageTimer {
    /// A timer that measures only if `enabled`.
    pub fn new(enabled: bool) -> Self {
        Self {
            enabled,
            ..Self::default()
        }
    }

    /// The current instant, if measuring.
    pub fn start(&self) -> Option<Instant> {
        self.enabled.then(Instant::now)
    }

    /// Books the time since `start` to `stage` and returns it.
    pub fn stop(&mut self, stage: Stage, start: Option<Instant>) -> Duration {
        match start {
            Some(s) => {
                let d = s.elapsed();
                self.total[stage as usize] += d;
                d
            }
            None => Duration::ZERO,
        }
    }

    /// Books `d` to `stage` directly.
    pub fn add(&mut self, stage: Stage, d: Duration) {
        self.total[stage as usize] += d;
    }

    /// The time booked to `stage` so far.
    pub fn total(&self, stage: Stage) -> Duration {
        self.total[stage as usize]
    }

    /// Sum over the rate-evaluation stages (kinematics to dynamics).
    pub fn evaluation_total(&self) -> Duration {
        [
            Stage::Kinematics,
            Stage::Contacts,
            Stage::Forces,
            Stage::Dynamics,
        ]
        .iter()
        .map(|&s| self.total(s))
        .sum()
    }

    /// Whether the timer measures.
    pub fn enabled(&self) -> bool {
        self.enabled
    }

    /// The report: seconds per stage, in step order.
    pub fn report(&self) -> Vec<StageTime> {
        Stage::ALL
            .iter()
            .map(|&s| StageTime {
                stage: s.name(),
                seconds: self.total(s).as_secs_f64(),
            })
            .collect()
    }
}

/// One row of the stage report.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct StageTime {
    /// The stage's name.
    pub stage: &'static str,
    /// Wall time spent in it [s].
    pub seconds: f64,
}
