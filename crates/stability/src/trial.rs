//! One run of the stability variant under a slope profile: built with the profile's gravity
//! schedule for heading ψ, watched by [`TipWatch`], which ends it as soon as the rover has
//! tipped (or, with a history kept, [`crate::watch::HISTORY_FOLLOW_S`] later).

use crate::variant::Rover;
use crate::watch::{HistoryRow, TipWatch};
use roverdyn_integrators::IntegratorKind;
use roverdyn_multibody::GravitySchedule;
use roverdyn_sim::{RunStatus, Simulation};

/// How the runs are stepped and how the slope rises.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Procedure {
    /// Fixed step [s].
    pub dt_s: f64,
    /// The integrator (fixed step).
    pub integrator: IntegratorKind,
    /// Interval between the watcher's samples [s], a whole multiple of `dt_s`.
    pub sample_interval_s: f64,
    /// Time on level ground before the slope rises [s].
    pub settle_s: f64,
    /// The bracketing ramp's rate [rad/s].
    pub ramp_rate_rad_per_s: f64,
    /// A settled run's smooth rise to `approach_rad` below its slope [s].
    pub rise_s: f64,
    /// The last part of a settled run's rise, taken slowly [rad].
    pub approach_rad: f64,
    /// The time of that last part [s].
    pub approach_s: f64,
    /// A settled run's hold at its slope [s].
    pub hold_s: f64,
}

impl Procedure {
    /// The defaults (`roverdyn stability`'s). `implicit-euler` at 1.5 ms: the stiff part of
    /// the runs is the wheels' critically damped contact springs (d/m ≈ 900 /s on a bogie's
    /// share), whose damping it takes implicitly, so it converges at steps where semi-implicit
    /// Euler does not (at 1 ms that was 1.2° off at ψ = 120°, at 2 ms it diverges). On Type-E
    /// in all 24 headings it gives θ_tip within 0.06° of semi-implicit Euler at 0.5 ms, and at
    /// 0.75 ms within 0.09° (where the two brackets differ they touch: one run stood at the
    /// slope the other tipped on; `examples/stability_sweep.sh`); at 2 ms it is 0.5° off at
    /// ψ = 135°. At 1.25 ms it took 0.57 of the CPU time of semi-implicit Euler at 0.5 ms (two
    /// headings, paired runs). Samples every 4.5 ms (three steps) resolve a lift-off on the
    /// 10°/s ramp to 0.05°.
    pub fn standard() -> Self {
        Self {
            dt_s: 1.5e-3,
            integrator: IntegratorKind::ImplicitEuler,
            sample_interval_s: 4.5e-3,
            settle_s: 0.2,
            ramp_rate_rad_per_s: roverdyn_units::rad_from_deg(10.0),
            rise_s: 1.0,
            approach_rad: roverdyn_units::rad_from_deg(3.0),
            approach_s: 2.0,
            hold_s: 3.0,
        }
    }
}

/// Slope against time, piecewise linear between knots `(t [s], θ [rad])`, held after the last.
#[derive(Clone, Debug, PartialEq)]
pub struct Profile {
    knots: Vec<(f64, f64)>,
    /// How long to run [s].
    pub duration_s: f64,
}

/// Segments of a settled run's half-cosine rise: 16 keep the piecewise-linear slope within
/// 0.5 % of the smooth curve, so the rise stays a gentle one.
const RISE_SEGMENTS: usize = 16;

impl Profile {
    /// Level for `settle_s`, then a linear ramp at `rate` up to 90°, run until 90°.
    pub fn ramp(p: &Procedure) -> Self {
        let top = std::f64::consts::FRAC_PI_2;
        let end = p.settle_s + top / p.ramp_rate_rad_per_s;
        Self {
            knots: vec![(0.0, 0.0), (p.settle_s, 0.0), (end, top)],
            duration_s: end,
        }
    }

    /// Level for `settle_s`, a half-cosine rise to `approach_rad` below `slope_rad` over
    /// `rise_s`, another over the last `approach_rad` in `approach_s`, then held for `hold_s`.
    /// With `slow_from_rad` below the approach, the slow part starts there instead, at the
    /// approach's mean rate: where the rover's shape snaps on the way up (a rocker running to
    /// its stop), a fast rise through the snap can carry it over (Type-D at ψ = 135° tipped
    /// at 36.9° after a 1 s rise, at 45.5° after a 30 s one).
    /// Half-cosines have no jump in the slope's rate at either end, so the suspension is not
    /// kicked; the slow approach matters because the rover's rocking stiffness vanishes as the
    /// slope nears θ_tip, so its lag behind a fast rise grows without bound there (on the box
    /// vehicle at ψ = 30°, a 1 s rise tips 0.35° early, a slow approach as this one 0.05°).
    pub fn settled(p: &Procedure, slope_rad: f64, slow_from_rad: Option<f64>) -> Self {
        let approach_from = (slope_rad - p.approach_rad).max(0.0);
        let slow_from = slow_from_rad.map_or(approach_from, |s| s.clamp(0.0, approach_from));
        let slow_s = p.approach_s * (slope_rad - slow_from) / p.approach_rad;
        let mut knots = vec![(0.0, 0.0)];
        let mut t = p.settle_s;
        for (from, to, span) in [(0.0, slow_from, p.rise_s), (slow_from, slope_rad, slow_s)] {
            if to > from {
                half_cosine(&mut knots, t, span, from, to);
                t += span;
            }
        }
        Self {
            knots,
            duration_s: t + p.hold_s,
        }
    }

    /// The slope at `t` [rad].
    pub fn at(&self, t: f64) -> f64 {
        let k = self.knots.partition_point(|&(tk, _)| tk <= t);
        match (k.checked_sub(1).map(|i| self.knots[i]), self.knots.get(k)) {
            (Some((t0, a)), Some(&(t1, b))) => a + (b - a) * (t - t0) / (t1 - t0),
            (Some((_, a)), None) => a,
            (None, _) => self.knots[0].1,
        }
    }

    /// The gravity schedule of this profile for the downhill azimuth `heading_rad`.
    fn schedule(&self, heading_rad: f64) -> GravitySchedule {
        let knots: Vec<(f64, f64, f64)> = self
            .knots
            .iter()
            .map(|&(t, th)| (t, th, heading_rad))
            .collect();
        // Times increase strictly and the angles are finite by construction.
        GravitySchedule::new(&knots).unwrap_or_else(|e| panic!("slope profile: {e}"))
    }
}

/// Appends the knots of a half-cosine from `from` to `to` over `[t0, t0 + span]`.
fn half_cosine(knots: &mut Vec<(f64, f64)>, t0: f64, span: f64, from: f64, to: f64) {
    for k in 0..=RISE_SEGMENTS {
        let s = k as f64 / RISE_SEGMENTS as f64;
        let shape = 0.5 * (1.0 - (std::f64::consts::PI * s).cos());
        let point = (t0 + s * span, from + (to - from) * shape);
        // The first knot of a second segment repeats the last of the first.
        if knots.last().is_none_or(|last| point.0 > last.0) {
            knots.push(point);
        }
    }
}

/// How a run ended.
#[derive(Clone, Debug, PartialEq)]
pub enum Verdict {
    /// The rover stood to the end.
    Stood,
    /// The chassis turned past the threshold at `t_s`, at slope `slope_rad`.
    Tipped {
        /// Detection time [s].
        t_s: f64,
        /// The slope then [rad].
        slope_rad: f64,
    },
    /// The run could not be built or diverged.
    Failed(String),
}

/// A run's verdict, each wheel's first lift-off `(t [s], slope [rad])`, and its samples if kept.
#[derive(Clone, Debug)]
pub struct Trial {
    /// How it ended.
    pub verdict: Verdict,
    /// Per wheel, when its load first reached zero.
    pub liftoff: Vec<Option<(f64, f64)>>,
    /// The samples, if asked for.
    pub history: Option<Vec<HistoryRow>>,
}

/// Runs `rover` under `profile` towards the downhill azimuth `heading_rad`.
pub fn run(
    rover: &Rover,
    procedure: &Procedure,
    profile: &Profile,
    heading_rad: f64,
    keep_history: bool,
) -> Trial {
    let failed = |m: String| Trial {
        verdict: Verdict::Failed(m),
        liftoff: vec![None; rover.wheels.len()],
        history: None,
    };
    let mut spec = rover.spec.clone();
    spec.gravity_schedule = Some(profile.schedule(heading_rad));
    spec.settings.duration_s = profile.duration_s;
    spec.settings.dt_s = procedure.dt_s;
    spec.settings.integrator = procedure.integrator;
    spec.settings.sample_interval_s = procedure.sample_interval_s;
    let scenario = match spec.build() {
        Ok(s) => s,
        Err(e) => return failed(e.to_string()),
    };
    let root_name = &scenario.spec.bodies[rover.root].name;
    let Some(root) = scenario.model.body_by_name(root_name) else {
        return failed(format!("no body `{root_name}` in the built model"));
    };
    let components = match scenario.components() {
        Ok(c) => c,
        Err(e) => return failed(e.to_string()),
    };
    let settings = roverdyn_sweep::run_settings(&scenario.settings);
    let mut sim = match Simulation::new(
        &scenario.model,
        components,
        &scenario.initial_state,
        &settings,
    ) {
        Ok(s) => s,
        Err(e) => return failed(e.to_string()),
    };
    if let Some(missing) = rover
        .wheels
        .iter()
        .map(|w| crate::watch::load_column(w))
        .find(|c| !sim.columns().contains(c))
    {
        return failed(format!("no column `{missing}`"));
    }
    let slope_at = |t: f64| profile.at(t);
    let radii_m: Vec<f64> = rover
        .spec
        .contact
        .wheels
        .iter()
        .map(|w| w.radius_m)
        .collect();
    let mut watch = TipWatch::new(root, &rover.wheels, &radii_m, &slope_at, keep_history);
    let verdict = watch_run(&mut sim, &mut watch, profile);
    Trial {
        verdict,
        liftoff: watch.liftoff,
        history: watch.history,
    }
}

/// Runs `sim` to its end or until `watch` ends it, and reads the verdict.
fn watch_run(sim: &mut Simulation<'_>, watch: &mut TipWatch<'_>, profile: &Profile) -> Verdict {
    let summary = match sim.run(&mut [&mut *watch], &mut |_| {}) {
        Ok(s) => s,
        Err(e) => return Verdict::Failed(e.to_string()),
    };
    // A tip seen before the run diverged or ended still stands: the run went past it.
    if let Some(t_s) = watch.tipped_at_s {
        return Verdict::Tipped {
            t_s,
            slope_rad: profile.at(t_s),
        };
    }
    match summary.status {
        RunStatus::Completed => Verdict::Stood,
        RunStatus::Diverged { t_s, reason } => {
            Verdict::Failed(format!("diverged at t = {t_s} s: {reason}"))
        }
        RunStatus::Interrupted { t_s } => Verdict::Failed(format!("interrupted at t = {t_s} s")),
        RunStatus::Stuck { t_s } => Verdict::Failed(format!("ended as stuck at t = {t_s} s")),
        RunStatus::Decided { t_s } => {
            Verdict::Failed(format!("ended by a recorder at t = {t_s} s"))
        }
    }
}
