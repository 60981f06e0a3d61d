//! One climb run: the variant at one height, built, simulated single-threaded until the
//! monitor has its verdict, and never failing (a build error or a panic is `diverged`).

use crate::layout::RoverLayout;
use crate::outcome::{ClimbMonitor, Limits, Outcome, Verdict};
use crate::variant::{ObstacleKind, Placement, Track, approach_m, climb_spec, place};
use roverdyn_scenario::ScenarioSpec;
use roverdyn_sim::{Recorder, RunStatus, Simulation};
use serde::Serialize;

/// What every run of a search shares.
#[derive(Clone, Debug)]
pub struct ClimbSetup {
    /// The rover's scenario, validated.
    pub base: ScenarioSpec,
    /// The rover at its start.
    pub layout: RoverLayout,
    /// Step or rock.
    pub obstacle: ObstacleKind,
    /// Where the rock lies (a step spans every track).
    pub track: Track,
    /// Coulomb friction between the wheels and the obstacle.
    pub friction_coefficient: f64,
}

/// The default friction between a wheel and the obstacle: the built-in rovers' rocks' 0.8.
pub const DEFAULT_FRICTION: f64 = 0.8;
/// The time limit's factor on the time the trip takes at the drive speed: up to 50 % mean
/// slip (or the same loss while climbing) still counts as a climb.
pub const TIME_FACTOR: f64 = 2.0;
/// Roll or pitch past 45° is tipped: a chassis at 45° has its centre of mass outside any
/// support a rover of track ≈ twice its CoM height has (Type-E: 1.2 m, 0.55 m), and no climb
/// of a step up to a wheelbase high needs it.
pub const TILT_LIMIT_DEG: f64 = 45.0;
/// The stuck window [s]: long enough for a wheel that slips while it lifts over an edge to
/// go on (the drive covers several wheel radii in it).
pub const STUCK_WINDOW_S: f64 = 3.0;
/// Progress needed in the window, as a share of the drive's distance in it: 5 %, i.e. a mean
/// slip above 95 % for the whole window is stuck...
pub const PROGRESS_SHARE: f64 = 0.05;
/// ...unless the rover still gains a tenth of a wheel radius in the window: a wheel grinding
/// its way up an edge at high slip is making progress, and the time limit judges it.
pub const PROGRESS_RADIUS_SHARE: f64 = 0.1;
/// The body contacts carry more than a tenth of the weight on a high-centred rover.
pub const BELLY_SHARE: f64 = 0.1;

/// The result of one run.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct HeightRun {
    /// The obstacle height [m].
    pub height_m: f64,
    /// The verdict.
    pub outcome: Outcome,
    /// When it was reached [s].
    pub time_s: f64,
    /// Why.
    pub reason: String,
}

impl ClimbSetup {
    /// Where the obstacle of `height_m` goes.
    pub fn placement(&self, height_m: f64) -> Placement {
        place(
            &self.layout,
            self.obstacle,
            self.track,
            height_m,
            self.friction_coefficient,
        )
    }

    /// The thresholds of a run at `height_m`: the time limit is the drive's ramp plus
    /// [`TIME_FACTOR`] times the trip of the rearmost wheel at the drive speed.
    pub fn limits(&self, placement: &Placement) -> Limits {
        let l = &self.layout;
        let r = l.wheel_radius_m();
        let v = l.drive_speed_m_per_s;
        let trip = placement.clear_x_m + 2.0 * r - l.rear_x_m();
        Limits {
            clear_x_m: placement.clear_x_m,
            clear_margin_m: r,
            time_limit_s: l.drive_reached_s + TIME_FACTOR * trip / v,
            tilt_limit_rad: TILT_LIMIT_DEG.to_radians(),
            progress_m: (PROGRESS_SHARE * v * STUCK_WINDOW_S).min(PROGRESS_RADIUS_SHARE * r),
            stuck_window_s: STUCK_WINDOW_S,
            watch_from_s: l.drive_reached_s,
            belly_share: BELLY_SHARE,
        }
    }

    /// The distance from the front rims to the obstacle [m].
    pub fn approach_m(&self) -> f64 {
        approach_m(&self.layout)
    }

    /// Runs the climb at `height_m`.
    pub fn run(&self, height_m: f64) -> HeightRun {
        let ran =
            std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| self.simulate(height_m)));
        let verdict = match ran {
            Ok(Ok(v)) => v,
            Ok(Err(message)) => Verdict {
                outcome: Outcome::Diverged,
                time_s: 0.0,
                reason: message,
            },
            Err(panic) => Verdict {
                outcome: Outcome::Diverged,
                time_s: 0.0,
                reason: format!(
                    "panicked: {}",
                    panic
                        .downcast_ref::<String>()
                        .map(String::as_str)
                        .or_else(|| panic.downcast_ref::<&str>().copied())
                        .unwrap_or("no message")
                ),
            },
        };
        HeightRun {
            height_m,
            outcome: verdict.outcome,
            time_s: verdict.time_s,
            reason: verdict.reason,
        }
    }

    fn simulate(&self, height_m: f64) -> Result<Verdict, String> {
        let placement = self.placement(height_m);
        let limits = self.limits(&placement);
        // A little past the limit, so that the last sample reaches it.
        let duration = limits.time_limit_s + 2.0 * self.base.settings.sample_interval_s;
        let spec = climb_spec(&self.base, &self.layout, &placement, duration);
        let scenario = spec.build().map_err(|e| e.to_string())?;
        let settings = roverdyn_sweep::run_settings(&scenario.settings);
        let components = scenario.components().map_err(|e| e.to_string())?;
        let mut sim = Simulation::new(
            &scenario.model,
            components,
            &scenario.initial_state,
            &settings,
        )
        .map_err(|e| e.to_string())?;
        let mut monitor = ClimbMonitor::new(&self.layout, limits);
        let recorders: &mut [&mut dyn Recorder] = &mut [&mut monitor];
        let summary = sim.run(recorders, &mut |_| {}).map_err(|e| e.to_string())?;
        if let RunStatus::Diverged { t_s, reason } = &summary.status {
            return Ok(Verdict {
                outcome: Outcome::Diverged,
                time_s: *t_s,
                reason: reason.clone(),
            });
        }
        Ok(monitor.verdict().cloned().unwrap_or(Verdict {
            outcome: Outcome::Stuck,
            time_s: summary.simulated_time_s,
            reason: "the run ended before the rover passed the obstacle".into(),
        }))
    }
}
