//! How one climb run ends, decided sample by sample by a [`Recorder`] that watches the wheels
//! and the chassis and stops the run as soon as the verdict is in.
//!
//! - `climbed`: the rearmost wheel's rim has passed the obstacle's far side by
//!   [`Limits::clear_margin_m`] (one wheel radius), within the time limit.
//! - `tipped`: the chassis' roll or pitch beyond [`Limits::tilt_limit_rad`].
//! - `stuck`: the wheels' mean centre has gained less than [`Limits::progress_m`] over
//!   [`Limits::stuck_window_s`] once the drive is at speed, or the time limit ran out first.
//! - `high_centred`: stuck while the `[[contact.bodies]]` carry more than
//!   [`Limits::belly_share`] of the weight (the wheels spin, the belly holds the rover).
//! - `diverged`: the run stopped on non-finite state or runaway energy (or did not build).

use crate::layout::RoverLayout;
use roverdyn_multibody::BodyId;
use roverdyn_sim::{OutputError, Recorder, RunInfo, SampleRow, StopRequest, Summary};
use serde::Serialize;
use std::collections::VecDeque;

/// The verdict of one run.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Outcome {
    /// Every wheel passed the obstacle.
    Climbed,
    /// No forward progress.
    Stuck,
    /// The chassis rolled or pitched past the limit.
    Tipped,
    /// Stuck with the chassis belly on the obstacle.
    HighCentred,
    /// The run failed numerically or could not run.
    Diverged,
}

impl Outcome {
    /// The name in the outputs.
    pub fn name(self) -> &'static str {
        match self {
            Self::Climbed => "climbed",
            Self::Stuck => "stuck",
            Self::Tipped => "tipped",
            Self::HighCentred => "high_centred",
            Self::Diverged => "diverged",
        }
    }

    /// Its colour in the success map (RGB): green climbed, red stuck, and so on.
    pub fn colour(self) -> [u8; 3] {
        match self {
            Self::Climbed => [0, 150, 60],
            Self::Stuck => [210, 30, 30],
            Self::HighCentred => [230, 140, 0],
            Self::Tipped => [120, 40, 170],
            Self::Diverged => [110, 110, 110],
        }
    }

    /// Every outcome, in the order of the figure's legend.
    pub const ALL: [Outcome; 5] = [
        Self::Climbed,
        Self::Stuck,
        Self::HighCentred,
        Self::Tipped,
        Self::Diverged,
    ];
}

/// The thresholds of the verdict.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Limits {
    /// The rearmost wheel's centre must pass `clear_x_m + radius + clear_margin_m` [m].
    pub clear_x_m: f64,
    /// One wheel radius: the rim is clear of the obstacle by that much [m].
    pub clear_margin_m: f64,
    /// The time limit [s].
    pub time_limit_s: f64,
    /// Roll or pitch beyond this is tipped [rad].
    pub tilt_limit_rad: f64,
    /// Progress needed over a window [m].
    pub progress_m: f64,
    /// The stuck window [s].
    pub stuck_window_s: f64,
    /// When the stuck check starts: the drive has reached its speed [s].
    pub watch_from_s: f64,
    /// The share of the weight the body contacts carry on a high-centred rover.
    pub belly_share: f64,
}

/// What the monitor concluded, and when and why.
#[derive(Clone, Debug, PartialEq)]
pub struct Verdict {
    /// The outcome.
    pub outcome: Outcome,
    /// Simulated time of the decision [s].
    pub time_s: f64,
    /// Why, in words.
    pub reason: String,
}

/// Watches a climb run; asks it to stop ([`StopRequest::Decided`]) once it has a verdict.
pub struct ClimbMonitor {
    limits: Limits,
    wheels: Vec<(BodyId, [f64; 3], f64)>,
    chassis: Option<BodyId>,
    weight_n: f64,
    body_contacts: Vec<String>,
    belly_columns: Vec<usize>,
    /// (t, mean wheel x) over the last stuck window.
    history: VecDeque<(f64, f64)>,
    verdict: Option<Verdict>,
}

impl ClimbMonitor {
    /// A monitor for a run of the rover of `layout` against `limits`.
    pub fn new(layout: &RoverLayout, limits: Limits) -> Self {
        Self {
            limits,
            wheels: layout
                .wheels
                .iter()
                .map(|w| (w.body, w.centre_b, w.radius_m))
                .collect(),
            chassis: layout.chassis,
            weight_n: layout.weight_n,
            body_contacts: layout.body_contacts.clone(),
            belly_columns: Vec::new(),
            history: VecDeque::new(),
            verdict: None,
        }
    }

    /// The verdict, or `None` if the run ended without one.
    pub fn verdict(&self) -> Option<&Verdict> {
        self.verdict.as_ref()
    }

    fn decide(&mut self, outcome: Outcome, time_s: f64, reason: String) {
        self.verdict = Some(Verdict {
            outcome,
            time_s,
            reason,
        });
    }

    /// The normal load on the body contacts [N].
    fn belly_load_n(&self, values: &[f64]) -> f64 {
        self.belly_columns.iter().map(|&c| values[c]).sum()
    }

    fn check(&mut self, sample: &SampleRow<'_>) {
        let t = sample.t;
        let l = self.limits;
        let centres: Vec<(f64, f64)> = self
            .wheels
            .iter()
            .map(|(b, c, r)| (sample.ws.body_pose(*b).transform_point(&(*c).into()).x, *r))
            .collect();
        let rear_clear = centres
            .iter()
            .map(|(x, r)| x - r - l.clear_x_m)
            .fold(f64::INFINITY, f64::min);
        if rear_clear >= l.clear_margin_m {
            return self.decide(
                Outcome::Climbed,
                t,
                format!("the rearmost wheel is {rear_clear:.3} m past the obstacle"),
            );
        }
        if let Some(chassis) = self.chassis {
            let (roll, pitch, _) = sample.ws.body_pose(chassis).rotation.euler_angles();
            if roll.abs().max(pitch.abs()) > l.tilt_limit_rad {
                return self.decide(
                    Outcome::Tipped,
                    t,
                    format!(
                        "chassis roll {:.1}°, pitch {:.1}° (limit {:.0}°)",
                        roll.to_degrees(),
                        pitch.to_degrees(),
                        l.tilt_limit_rad.to_degrees()
                    ),
                );
            }
        }
        let mean_x = centres.iter().map(|(x, _)| x).sum::<f64>() / centres.len() as f64;
        if t >= l.watch_from_s {
            self.history.push_back((t, mean_x));
            // Keep the newest sample at least a window old at the front.
            while self
                .history
                .get(1)
                .is_some_and(|(t1, _)| t - t1 >= l.stuck_window_s)
            {
                self.history.pop_front();
            }
            let (t0, x0) = self.history[0];
            if t - t0 >= l.stuck_window_s && mean_x - x0 < l.progress_m {
                return self.stuck(t, mean_x - x0, sample.values);
            }
        }
        if t >= l.time_limit_s {
            self.decide(
                Outcome::Stuck,
                t,
                format!(
                    "not past the obstacle after the time limit of {:.1} s (rearmost rim {:.3} m \
                     short)",
                    l.time_limit_s,
                    l.clear_margin_m - rear_clear
                ),
            );
        }
    }

    fn stuck(&mut self, t: f64, gained_m: f64, values: &[f64]) {
        let l = self.limits;
        let belly = self.belly_load_n(values);
        if belly > l.belly_share * self.weight_n {
            self.decide(
                Outcome::HighCentred,
                t,
                format!(
                    "the body contacts carry {belly:.0} N ({:.0} % of the weight) and the rover \
                     gained {gained_m:.3} m in {:.1} s",
                    100.0 * belly / self.weight_n,
                    l.stuck_window_s
                ),
            );
        } else {
            self.decide(
                Outcome::Stuck,
                t,
                format!(
                    "gained {gained_m:.4} m in {:.1} s (needs {:.4} m)",
                    l.stuck_window_s, l.progress_m
                ),
            );
        }
    }
}

impl Recorder for ClimbMonitor {
    fn begin(&mut self, info: &RunInfo<'_>) -> Result<(), OutputError> {
        self.belly_columns = info
            .columns
            .iter()
            .enumerate()
            .filter(|(_, c)| {
                let parts: Vec<&str> = c.split('.').collect();
                matches!(parts[..], [name, _, "normal_force_n"] if self.body_contacts.iter().any(|b| b == name))
            })
            .map(|(i, _)| i)
            .collect();
        self.history.clear();
        self.verdict = None;
        Ok(())
    }

    fn record(&mut self, sample: &SampleRow<'_>) -> Result<(), OutputError> {
        if self.verdict.is_none() {
            self.check(sample);
        }
        Ok(())
    }

    fn finish(&mut self, _: &Summary) -> Result<(), OutputError> {
        Ok(())
    }

    fn stop_request(&self) -> Option<StopRequest> {
        self.verdict.is_some().then_some(StopRequest::Decided)
    }
}
