//! The simulation loop. A [`Simulation`] owns the assembled system, the integrator and the
//! [`SimState`]; each step is a list of named stages:
//!
//! 1. **integrate**: the integrator's step, whose rate evaluations run kinematics → contacts →
//!    component forces → dynamics ([`crate::system`]);
//! 2. **health check**: a failed evaluation or a non-finite state ends the run as diverged;
//! 3. **after-step**: the kinematics of the accepted state, once, then every component's
//!    discrete update (warm starts, spring release, terrain memory) booked in the ledger;
//! 4. **record** (at sample times): energies, loop drift and every component's signals from one
//!    evaluation each, on the after-step kinematics, handed to the [`Recorder`]s; then the
//!    energy-runaway check.

use nalgebra::DVector;
use roverdyn_integrators::{IntegrateError, Integrator, IntegratorSettings};
use roverdyn_multibody::{self as mb, Model, State, Workspace};
use roverdyn_system::{Component, ComponentStatesMut, MechanismView, PortEfforts};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use crate::columns::{DuplicateColumn, push_joint_values, unique_columns};
use crate::output::OutputError;
use crate::recorder::{Recorder, RunInfo, SampleRow, SeriesRecorder, StopRequest};
use crate::state::{Audit, SimState};
use crate::summary::{RunStatus, Summary};
use crate::system::{AssembledSystem, ComponentEnergy, Stepping};
use crate::timings::{Stage, StageTime, StageTimer};
use crate::{TimeSeries, check_assembly};

/// How to run: time span, step, method, sampling and the divergence guard.
#[derive(Debug, Clone)]
pub struct RunSettings {
    /// Simulated time span [s].
    pub duration_s: f64,
    /// Fixed step, or the largest step of the adaptive method [s].
    pub dt_s: f64,
    /// Method and tolerances.
    pub integrator: IntegratorSettings,
    /// Interval between output rows [s]; the run lands exactly on each sample time.
    pub sample_interval_s: f64,
    /// The run is declared diverged when |audit residual| exceeds this share of the run's
    /// energy scale (see `energy_scale`); the summary reports the largest share seen. A
    /// healthy run's residual is integration error, a tiny fraction of the scale.
    pub max_relative_energy_residual: f64,
    /// Measure the wall time of each stage ([`Summary::stage_times`]).
    pub stage_timings: bool,
}

impl RunSettings {
    /// The default divergence threshold, 10 % of the energy scale. The examples stay below
    /// 5e-8 of it (the largest, the wong-reece rover on sand, at 4.1e-8), a stable but coarse
    /// step a few per cent, while the blow-ups seen in practice (an RK4 pendulum at dt = 1 s,
    /// a ball thrown by a 1e12 N/m contact) reach 0.35 and 1.5 at their first samples.
    pub const DEFAULT_MAX_RELATIVE_ENERGY_RESIDUAL: f64 = 0.1;

    /// `duration_s` with steps of `dt_s` by `integrator`, a sample every step, the default
    /// runaway threshold and no stage timers.
    pub fn new(duration_s: f64, dt_s: f64, integrator: IntegratorSettings) -> Self {
        Self {
            duration_s,
            dt_s,
            integrator,
            sample_interval_s: dt_s,
            max_relative_energy_residual: Self::DEFAULT_MAX_RELATIVE_ENERGY_RESIDUAL,
            stage_timings: false,
        }
    }

    /// The same settings with a sample every `sample_interval_s`.
    pub fn sampled_every(mut self, sample_interval_s: f64) -> Self {
        self.sample_interval_s = sample_interval_s;
        self
    }
}

/// A run's results: the samples and the summary.
#[derive(Debug, Clone)]
pub struct RunOutcome {
    /// Sampled signals, `t` first.
    pub series: TimeSeries,
    /// Figures for `summary.json`.
    pub summary: Summary,
}

/// A run that could not start.
#[derive(Debug, thiserror::Error)]
pub enum SetupError {
    /// The integrator settings are invalid.
    #[error("integrator: {0}")]
    Integrator(#[from] IntegrateError),
    /// A component does not fit the mechanism's ports.
    #[error("assembly: {0}")]
    Assembly(#[from] roverdyn_system::AssemblyError),
    /// The initial state does not fit the model.
    #[error("initial state: {0}")]
    InitialState(String),
    /// A setting is out of range.
    #[error("{field}: {reason}")]
    Setting {
        /// The setting's name.
        field: &'static str,
        /// Why it is rejected.
        reason: String,
    },
    /// Two output columns would share a name.
    #[error("{0}")]
    DuplicateColumn(#[from] DuplicateColumn),
    /// A recorder could not write its output (never the in-memory series).
    #[error("output: {0}")]
    Output(#[from] OutputError),
}

/// Energies and drift at one instant.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Sample {
    kinetic: f64,
    potential: f64,
    gravity: f64,
    loop_m: f64,
    loop_rad: f64,
}

/// Running figures of a run: counters, the sampling schedule and the extremes over samples.
#[derive(Clone, Debug, PartialEq)]
struct Progress {
    steps: u64,
    rejected: u64,
    next_sample: f64,
    /// The first sample (H₀ and the energy scale refer to it), once recorded.
    first: Option<Sample>,
    gravity_exchange: f64,
    last_residual: f64,
    max_residual: f64,
    /// The largest |residual| / energy scale over the samples.
    max_relative_residual: f64,
    max_loop_m: f64,
    max_loop_rad: f64,
    status: Option<RunStatus>,
}

/// Everything needed to resume a run bit for bit: the state, the integrator's memory (the
/// adaptive method's step proposal and reused stage), the loop solver's pivot order and the
/// run's counters.
#[derive(Clone, Debug)]
pub struct Snapshot {
    /// The simulation state.
    pub state: SimState,
    integrator: Integrator,
    workspace: Workspace,
    progress: Progress,
}

/// Scratch of the after-step and record stages: the kinematics of the accepted state, computed
/// once per step, and the buffers a sample is assembled in.
struct PostStep {
    ws: Workspace,
    v: DVector<f64>,
    efforts: PortEfforts,
    rates: Vec<f64>,
    signals: Vec<f64>,
    audit_values: Vec<f64>,
    stored: Vec<f64>,
    row: Vec<f64>,
}

/// A run in progress: the assembled system, its integrator and its state.
pub struct Simulation<'m> {
    sys: AssembledSystem<'m>,
    integrator: Integrator,
    settings: RunSettings,
    state: SimState,
    progress: Progress,
    post: PostStep,
    columns: Vec<String>,
    t_end: f64,
    tiny: f64,
    timer: StageTimer,
    wall: Duration,
    /// Whether this simulation has begun its recorders (on its first `run` or `run_until`).
    recorders_begun: bool,
    /// Whether the recorders were handed a sample, or are this `run_until` call's and not yet
    /// asked, since they were last asked for a stop ([`Recorder::stop_request`]).
    sampled_since_asked: bool,
    stop: Option<Arc<AtomicBool>>,
}

fn validate(settings: &RunSettings, model: &Model, initial: &State) -> Result<(), SetupError> {
    let positive = |field, x: f64| {
        if x.is_finite() && x > 0.0 {
            Ok(())
        } else {
            Err(SetupError::Setting {
                field,
                reason: format!("must be > 0, got {x}"),
            })
        }
    };
    positive("duration_s", settings.duration_s)?;
    positive("dt_s", settings.dt_s)?;
    positive("sample_interval_s", settings.sample_interval_s)?;
    positive(
        "max_relative_energy_residual",
        settings.max_relative_energy_residual,
    )?;
    if initial.q.len() != model.nq() || initial.v.len() != model.nv() {
        return Err(SetupError::InitialState(format!(
            "q has {} and v has {} entries, the model needs {} and {}",
            initial.q.len(),
            initial.v.len(),
            model.nq(),
            model.nv()
        )));
    }
    if initial
        .q
        .iter()
        .chain(initial.v.iter())
        .any(|x| !x.is_finite())
    {
        return Err(SetupError::InitialState(
            "contains a non-finite value".into(),
        ));
    }
    Ok(())
}

/// The energy a healthy run may legitimately move around: |T₀| + |V₀|, the largest exchange
/// with gravity so far, and all energy supplied, dissipated or done by the drift stabilisation.
/// Kinetic and spring energy are left out on purpose: a numerical blow-up inflates exactly those,
/// and must not raise its own threshold. The floor keeps a run that starts at rest at the
/// potential's zero from being flagged for round-off.
fn energy_scale(first: &Sample, gravity_exchange: f64, audit: &[f64]) -> f64 {
    const FLOOR_J: f64 = 1e-9;
    first.kinetic.abs()
        + first.potential.abs()
        + gravity_exchange
        + audit.iter().map(|e| e.abs()).sum::<f64>()
        + FLOOR_J
}

/// The column of the exponential integrator's numerical dissipation, last in the row.
const NUMERICAL_DISSIPATION_COLUMN: &str = "energy.numerical_dissipation";

/// Appends [`NUMERICAL_DISSIPATION_COLUMN`], unless a component's column already has its name.
fn push_numerical_dissipation_column(columns: &mut Vec<String>) -> Result<(), DuplicateColumn> {
    if columns.iter().any(|c| c == NUMERICAL_DISSIPATION_COLUMN) {
        return Err(DuplicateColumn {
            column: NUMERICAL_DISSIPATION_COLUMN.to_string(),
            first: "a component's signals".to_string(),
            second: "the run's own columns (integrator etdrk4)".to_string(),
        });
    }
    columns.push(NUMERICAL_DISSIPATION_COLUMN.to_string());
    Ok(())
}

impl<'m> Simulation<'m> {
    /// A run of `model` with `components` attached at its ports, from `initial`.
    pub fn new(
        model: &'m Model,
        components: Vec<Box<dyn Component + 'm>>,
        initial: &State,
        settings: &RunSettings,
    ) -> Result<Self, SetupError> {
        validate(settings, model, initial)?;
        check_assembly(model, &components)?;
        let mut sys = AssembledSystem::new(model, components)?;
        sys.timer = StageTimer::new(settings.stage_timings);
        let terrain = sys
            .initial_terrain()
            .map_err(|reason| SetupError::Setting {
                field: "terrain",
                reason,
            })?;
        let state = SimState {
            t: initial.t,
            q: initial.q.clone(),
            x: sys.initial_x(&initial.v),
            discrete: sys.initial_discrete(),
            terrain,
            numerical_dissipation_j: 0.0,
        };
        let integrator = Integrator::for_system(
            &settings.integrator,
            &Stepping {
                sys: &mut sys,
                discrete: &[],
                terrain: &state.terrain,
            },
        )?;
        let mut columns = unique_columns(model, sys.components())?;
        if settings.integrator.kind.books_numerical_dissipation() {
            push_numerical_dissipation_column(&mut columns)?;
        }
        let t_end = initial.t + settings.duration_s;
        let post = PostStep {
            ws: Workspace::new(model),
            v: DVector::zeros(model.nv()),
            efforts: PortEfforts::new(model.nv()),
            rates: Vec::new(),
            signals: Vec::new(),
            audit_values: Vec::new(),
            stored: Vec::new(),
            row: Vec::with_capacity(columns.len()),
        };
        Ok(Self {
            integrator,
            state,
            progress: Progress {
                steps: 0,
                rejected: 0,
                next_sample: initial.t + settings.sample_interval_s,
                first: None,
                gravity_exchange: 0.0,
                last_residual: 0.0,
                max_residual: 0.0,
                max_relative_residual: 0.0,
                max_loop_m: 0.0,
                max_loop_rad: 0.0,
                status: None,
            },
            post,
            columns,
            t_end,
            tiny: 64.0 * f64::EPSILON * t_end.abs().max(settings.dt_s),
            timer: StageTimer::new(settings.stage_timings),
            wall: Duration::ZERO,
            recorders_begun: false,
            sampled_since_asked: false,
            stop: None,
            settings: settings.clone(),
            sys,
        })
    }

    /// The output columns, `t` first.
    pub fn columns(&self) -> &[String] {
        &self.columns
    }

    /// The row the first sample will record, in [`Simulation::columns`] order, measured on the
    /// initial state for checks before the run (a wheel that starts deep in the ground). It
    /// reads the state only; the run is the same with or without it.
    pub fn initial_row(&mut self) -> Vec<f64> {
        self.post_kinematics();
        let s = self.measure();
        self.fill_row(&s, 0.0);
        self.post.row.clone()
    }

    /// The current state.
    pub fn state(&self) -> &SimState {
        &self.state
    }

    /// The assembled system.
    pub fn system(&self) -> &AssembledSystem<'m> {
        &self.sys
    }

    /// Ends the run as [`RunStatus::Interrupted`] at the end of the first step after `flag`
    /// becomes true (a signal handler sets it), so the samples so far are finished as usual.
    pub fn stop_on(&mut self, flag: Arc<AtomicBool>) {
        self.stop = Some(flag);
    }

    /// Whether the run has ended (completed, diverged, interrupted or stuck).
    pub fn finished(&self) -> bool {
        self.progress.status.is_some()
    }

    /// Everything needed to resume the run from here, bit for bit.
    pub fn snapshot(&self) -> Snapshot {
        Snapshot {
            state: self.state.clone(),
            integrator: self.integrator.clone(),
            workspace: self.sys.workspace().clone(),
            progress: self.progress.clone(),
        }
    }

    /// Resumes from `snapshot` (taken from a run of the same model, components and settings).
    pub fn restore(&mut self, snapshot: &Snapshot) {
        self.state = snapshot.state.clone();
        self.integrator = snapshot.integrator.clone();
        self.sys.set_workspace(snapshot.workspace.clone());
        self.progress = snapshot.progress.clone();
    }

    /// Runs to the end, handing every sample to `recorders`, and returns the summary. A
    /// divergence is not an error: it ends the run early with [`RunStatus::Diverged`], keeping
    /// the samples so far. `progress` is called with the simulated time after every sample.
    pub fn run(
        &mut self,
        recorders: &mut [&mut dyn Recorder],
        progress: &mut dyn FnMut(f64),
    ) -> Result<Summary, OutputError> {
        self.run_until(f64::INFINITY, recorders, progress)?;
        let summary = self.summary();
        for r in recorders.iter_mut() {
            r.finish(&summary)?;
        }
        Ok(summary)
    }

    /// Runs until the end or until the time reaches `t_stop` (at a step boundary at or after
    /// it), handing samples to `recorders`; a later call goes on from there. The recorders of
    /// this simulation's first call are begun then (a run resumed from a snapshot begins them
    /// too, and records from the snapshot on); none are finished (see [`Simulation::run`]).
    pub fn run_until(
        &mut self,
        t_stop: f64,
        recorders: &mut [&mut dyn Recorder],
        progress: &mut dyn FnMut(f64),
    ) -> Result<(), OutputError> {
        let start = Instant::now();
        let result = self.loop_until(t_stop, recorders, progress);
        self.wall += start.elapsed();
        result
    }

    fn loop_until(
        &mut self,
        t_stop: f64,
        recorders: &mut [&mut dyn Recorder],
        progress: &mut dyn FnMut(f64),
    ) -> Result<(), OutputError> {
        if !self.recorders_begun {
            let info = RunInfo {
                model: self.sys.model(),
                columns: &self.columns,
            };
            for r in recorders.iter_mut() {
                r.begin(&info)?;
            }
            self.recorders_begun = true;
        }
        // This call's recorders may differ from the last call's: ask them after its first step.
        self.sampled_since_asked = true;
        if self.progress.first.is_none() {
            self.post_kinematics();
            let first = self.record(recorders)?;
            self.progress.first = Some(first);
        }
        while self.progress.status.is_none() && self.state.t < t_stop {
            if self.t_end - self.state.t <= self.tiny {
                self.progress.status = Some(RunStatus::Completed);
                break;
            }
            self.step(recorders, progress)?;
            if self.progress.status.is_none() && self.stop_requested() {
                self.progress.status = Some(RunStatus::Interrupted { t_s: self.state.t });
            }
            // A recorder's request is a function of what it has been handed, so it is asked
            // again only after a step that handed it a sample (or after the first).
            if self.progress.status.is_none()
                && std::mem::take(&mut self.sampled_since_asked)
                && let Some(request) = recorders.iter().find_map(|r| r.stop_request())
            {
                let t_s = self.state.t;
                self.progress.status = Some(match request {
                    StopRequest::Stuck => RunStatus::Stuck { t_s },
                    StopRequest::Decided => RunStatus::Decided { t_s },
                });
            }
        }
        Ok(())
    }

    fn stop_requested(&self) -> bool {
        self.stop
            .as_ref()
            .is_some_and(|f| f.load(Ordering::Relaxed))
    }

    /// One step through all stages.
    fn step(
        &mut self,
        recorders: &mut [&mut dyn Recorder],
        progress: &mut dyn FnMut(f64),
    ) -> Result<(), OutputError> {
        let t = self.state.t;
        let target = self.progress.next_sample.min(self.t_end);
        let h = self.settings.dt_s.min(target - t);
        let start = self.timer.start();
        let evaluations_before = start.map(|_| self.sys.timer.evaluation_total());
        let step = self.integrator.step(
            &mut Stepping {
                sys: &mut self.sys,
                discrete: &self.state.discrete,
                terrain: &self.state.terrain,
            },
            t,
            &mut self.state.q,
            &mut self.state.x,
            h,
        );
        if let (Some(start), Some(before)) = (start, evaluations_before) {
            // The integrator's own share: the step less the rate evaluations inside it.
            let inside = self.sys.timer.evaluation_total() - before;
            self.timer
                .add(Stage::Integrate, start.elapsed().saturating_sub(inside));
        }
        if let Some(status) = self.health_check(step) {
            self.progress.status = Some(status);
            return Ok(());
        }
        // A bare mechanism has no discrete updates: its kinematics are needed only to record.
        let has_components = !self.sys.components().is_empty();
        if has_components {
            self.post_kinematics();
            let start = self.timer.start();
            self.after_step();
            self.timer.stop(Stage::AfterStep, start);
        }
        let t = self.state.t;
        if t >= self.progress.next_sample - self.tiny || self.t_end - t <= self.tiny {
            if !has_components {
                self.post_kinematics();
            }
            let s = self.record(recorders)?;
            self.runaway_check(&s);
            self.progress.next_sample += self.settings.sample_interval_s;
            progress(t);
        }
        Ok(())
    }

    /// Stage health check: the step's result, the components' errors and a finite state. On
    /// success advances the time and the counters.
    fn health_check(
        &mut self,
        step: Result<roverdyn_integrators::StepInfo, IntegrateError>,
    ) -> Option<RunStatus> {
        let t = self.state.t;
        let target = self.progress.next_sample.min(self.t_end);
        let dyn_error = self.sys.take_error();
        // A component failure is the root cause of whatever follows from its poisoned rates; an
        // adaptive step may also have recovered from it, so it only matters if the step failed.
        let component_error = self.sys.take_component_error();
        let info = match (step, dyn_error) {
            (_, Some(e)) => {
                let reason = component_error.unwrap_or_else(|| format!("dynamics failed: {e}"));
                return Some(RunStatus::Diverged { t_s: t, reason });
            }
            (Err(e), None) => {
                let reason = component_error.unwrap_or_else(|| format!("integrator failed: {e}"));
                return Some(RunStatus::Diverged { t_s: t, reason });
            }
            (Ok(info), None) => info,
        };
        self.state.t = if (target - (t + info.dt)).abs() <= self.tiny {
            target
        } else {
            t + info.dt
        };
        self.progress.steps += 1;
        self.progress.rejected += u64::from(info.rejected);
        self.state.numerical_dissipation_j += info.numerical_dissipation_j;
        let (q, x) = (&self.state.q, &self.state.x);
        if let Some(i) = q.iter().chain(x.iter()).position(|e| !e.is_finite()) {
            let reason =
                component_error.unwrap_or_else(|| format!("state component {i} became non-finite"));
            return Some(RunStatus::Diverged {
                t_s: self.state.t,
                reason,
            });
        }
        None
    }

    /// The kinematics of the current state into the post-step workspace, once per step: the
    /// after-step and record stages read them, and the next step's first rate evaluation, at
    /// this same state, adopts them.
    fn post_kinematics(&mut self) {
        let start = self.timer.start();
        let model = self.sys.model();
        self.post.v.copy_from(&self.state.x.rows(0, model.nv()));
        self.post.ws.set_time(model, self.state.t);
        mb::forward_kinematics(model, &self.state.q, &mut self.post.ws);
        mb::forward_velocities(model, &self.post.v, &mut self.post.ws);
        self.sys
            .adopt_kinematics(&self.state.q, &self.post.v, &self.post.ws);
        self.timer.stop(Stage::Kinematics, start);
    }

    /// Stage after-step: every component's discrete update; the energy an update releases is
    /// booked as dissipated, in the assembly's audit and in the component's ledger.
    fn after_step(&mut self) {
        let model = self.sys.model();
        let SimState {
            t,
            q,
            x,
            discrete,
            terrain,
            ..
        } = &mut self.state;
        let view = MechanismView {
            t: *t,
            model,
            q,
            v: &self.post.v,
            ws: &self.post.ws,
        };
        let mut released = 0.0;
        let (layout, components, signals) = self.sys.parts_mut();
        signals.publish(components, &view, |k| {
            layout.component_states(k, x.as_slice(), (discrete, terrain), &[])
        });
        for (k, c) in components.iter_mut().enumerate() {
            let states = ComponentStatesMut {
                continuous: &mut x.as_mut_slice()[layout.component(k)],
                discrete: &mut discrete[layout.discrete(k)],
                terrain,
                inputs: signals.inputs(k),
            };
            let e = c.after_step(&view, states);
            x[layout.ledger_dissipated(k)] += e;
            released += e;
        }
        x[layout.audit(Audit::Dissipated)] += released;
    }

    /// Stage record: measures the current state on the post-step kinematics, hands the row to
    /// the recorders and updates the running extremes. Returns the sample.
    fn record(&mut self, recorders: &mut [&mut dyn Recorder]) -> Result<Sample, OutputError> {
        let start = self.timer.start();
        let s = self.measure();
        let first = self.progress.first.unwrap_or(s);
        let residual = self.residual(&s, &first);
        self.fill_row(&s, residual);
        let row = SampleRow {
            t: self.state.t,
            values: &self.post.row,
            ws: &self.post.ws,
        };
        for r in recorders.iter_mut() {
            r.record(&row)?;
        }
        self.sampled_since_asked = true;
        let p = &mut self.progress;
        p.last_residual = residual;
        p.max_residual = p.max_residual.max(residual.abs());
        p.max_loop_m = p.max_loop_m.max(s.loop_m);
        p.max_loop_rad = p.max_loop_rad.max(s.loop_rad);
        self.timer.stop(Stage::Record, start);
        Ok(s)
    }

    /// Energies and drift of the current state, with every component sampled once: its
    /// signals and audit values go to the post-step buffers.
    fn measure(&mut self) -> Sample {
        let model = self.sys.model();
        let post = &mut self.post;
        let energy = mb::hamiltonian_after_kinematics(model, &self.state.q, &post.ws);
        let drift = mb::constraint_violation_after_kinematics(model, &post.v, &mut post.ws);
        post.signals.clear();
        post.audit_values.clear();
        post.stored.clear();
        let view = MechanismView {
            t: self.state.t,
            model,
            q: &self.state.q,
            v: &post.v,
            ws: &post.ws,
        };
        let x = &self.state.x;
        let frozen = (self.state.discrete.as_slice(), &self.state.terrain);
        let (layout, components, signals) = self.sys.parts_mut();
        signals.publish(components, &view, |k| {
            layout.component_states(k, x.as_slice(), frozen, &[])
        });
        for (k, c) in components.iter_mut().enumerate() {
            let states = layout.component_states(k, x.as_slice(), frozen, signals.inputs(k));
            post.rates.clear();
            post.rates.resize(c.n_states(), 0.0);
            post.efforts.clear();
            let sample = c.sample(
                &view,
                states,
                &mut post.rates,
                &mut post.efforts,
                &mut post.signals,
            );
            let port_w = post.efforts.tau.dot(&post.v)
                + mb::frame_port_power(&post.efforts.wrenches, &post.ws);
            post.audit_values.extend([
                port_w,
                sample.power.supplied_w,
                sample.power.dissipated_w,
                sample.stored_j,
                x[layout.ledger_supplied(k)],
                x[layout.ledger_dissipated(k)],
            ]);
            post.stored.push(sample.stored_j);
        }
        // The potential includes the energy stored in the components (springs, inductors), so
        // H = T + V is the assembly's Hamiltonian.
        let stored: f64 = post.stored.iter().sum();
        Sample {
            kinetic: energy.kinetic_j,
            potential: energy.potential_j() + stored,
            gravity: energy.gravity_j,
            loop_m: drift.position_m,
            loop_rad: drift.rotation_rad,
        }
    }

    /// The output row of the current state, in [`Simulation::columns`] order.
    fn fill_row(&mut self, s: &Sample, residual: f64) {
        let model = self.sys.model();
        let layout = self.sys.layout();
        let x = &self.state.x;
        let post = &mut self.post;
        let row = &mut post.row;
        row.clear();
        row.push(self.state.t);
        push_joint_values(model, &self.state.q, &post.v, row);
        row.extend([
            s.kinetic,
            s.potential,
            residual,
            x[layout.audit(Audit::Supplied)],
            x[layout.audit(Audit::Dissipated)],
            x[layout.audit(Audit::ConstraintWork)],
            s.loop_m,
        ]);
        row.extend_from_slice(&post.signals);
        row.extend_from_slice(&post.audit_values);
        if self.settings.integrator.kind.books_numerical_dissipation() {
            row.push(self.state.numerical_dissipation_j);
        }
    }

    /// H − H₀ − ∫(P_in − P_diss + P_constraint) dt + E_numerical at sample `s` [J]: the
    /// numerical dissipation of an exponential or implicit step is its own audit term, not
    /// residual.
    fn residual(&self, s: &Sample, first: &Sample) -> f64 {
        let layout = self.sys.layout();
        let x = &self.state.x;
        let h0 = first.kinetic + first.potential;
        (s.kinetic + s.potential - h0)
            - (x[layout.audit(Audit::Supplied)] - x[layout.audit(Audit::Dissipated)]
                + x[layout.audit(Audit::ConstraintWork)]
                - self.state.numerical_dissipation_j)
    }

    /// Ends the run as diverged if the audit residual exceeds its bound.
    fn runaway_check(&mut self, s: &Sample) {
        let Some(first) = self.progress.first else {
            return;
        };
        let p = &mut self.progress;
        p.gravity_exchange = p.gravity_exchange.max((s.gravity - first.gravity).abs());
        let audit_start = self.sys.layout().audit(Audit::Supplied);
        let scale = energy_scale(
            &first,
            p.gravity_exchange,
            &self.state.x.as_slice()[audit_start..],
        );
        let residual = p.last_residual;
        let relative = residual.abs() / scale;
        // NaN propagates through `max` as the other operand, so a NaN share is kept explicitly.
        p.max_relative_residual = if relative.is_nan() {
            relative
        } else {
            p.max_relative_residual.max(relative)
        };
        let limit = self.settings.max_relative_energy_residual;
        // A NaN residual is a runaway too, hence not `relative > limit`.
        if relative.is_nan() || relative > limit {
            p.status = Some(RunStatus::Diverged {
                t_s: self.state.t,
                reason: format!(
                    "energy runaway: audit residual {residual:.3e} J is {relative:.3e} of the run's energy scale {scale:.3e} J, above max_relative_energy_residual = {limit}"
                ),
            });
        }
    }

    /// Each component's supplied and dissipated energy so far and its stored energy now.
    fn component_energies(&mut self) -> Vec<ComponentEnergy> {
        self.post_kinematics();
        let model = self.sys.model();
        let view = MechanismView {
            t: self.state.t,
            model,
            q: &self.state.q,
            v: &self.post.v,
            ws: &self.post.ws,
        };
        let x = &self.state.x;
        let frozen = (self.state.discrete.as_slice(), &self.state.terrain);
        let (layout, components, signals) = self.sys.parts_mut();
        signals.publish(components, &view, |k| {
            layout.component_states(k, x.as_slice(), frozen, &[])
        });
        components
            .iter()
            .enumerate()
            .map(|(k, c)| {
                let states = layout.component_states(k, x.as_slice(), frozen, signals.inputs(k));
                ComponentEnergy {
                    name: c.name().to_string(),
                    supplied_j: x[layout.ledger_supplied(k)],
                    dissipated_j: x[layout.ledger_dissipated(k)],
                    stored_j: c.stored_energy(&view, states),
                }
            })
            .collect()
    }

    /// The run's summary so far.
    pub fn summary(&mut self) -> Summary {
        let wall = self.wall.as_secs_f64();
        let simulated = self.state.t - (self.t_end - self.settings.duration_s);
        let components = self.component_energies();
        let layout = self.sys.layout();
        let x = &self.state.x;
        let mechanism_dissipated_j = x[layout.audit(Audit::Dissipated)]
            - components.iter().map(|c| c.dissipated_j).sum::<f64>();
        let rate = |n: f64| if wall > 0.0 { n / wall } else { f64::INFINITY };
        let p = &self.progress;
        Summary {
            status: p.status.clone().unwrap_or(RunStatus::Completed),
            integrator: format!("{:?}", self.settings.integrator.kind),
            steps: p.steps,
            rejected_steps: p.rejected,
            simulated_time_s: simulated,
            wall_time_s: wall,
            real_time_factor: rate(simulated),
            steps_per_s: rate(p.steps as f64),
            final_energy_residual_j: p.last_residual,
            max_abs_energy_residual_j: p.max_residual,
            max_relative_energy_residual: p.max_relative_residual,
            constraint_work_j: x[layout.audit(Audit::ConstraintWork)],
            numerical_dissipation_j: (self.settings.integrator.kind.books_numerical_dissipation())
                .then_some(self.state.numerical_dissipation_j),
            max_loop_violation_m: p.max_loop_m,
            max_loop_violation_rad: p.max_loop_rad,
            components,
            mechanism_dissipated_j,
            stage_times: self.settings.stage_timings.then(|| self.stage_times()),
        }
    }

    /// Wall time per stage so far: the rate-evaluation stages measured inside the integrator's
    /// steps, the integrator's own share, and the loop's stages.
    fn stage_times(&self) -> Vec<StageTime> {
        let mut all = self.timer.clone();
        for s in [
            Stage::Kinematics,
            Stage::Contacts,
            Stage::Forces,
            Stage::Dynamics,
        ] {
            all.add(s, self.sys.timer.total(s));
        }
        all.report()
    }
}

/// Simulates the bare `model` from `initial`; see [`simulate_assembly`].
pub fn simulate(
    model: &Model,
    initial: &State,
    settings: &RunSettings,
    progress: &mut dyn FnMut(f64),
) -> Result<RunOutcome, SetupError> {
    simulate_assembly(model, Vec::new(), initial, settings, progress)
}

/// Simulates `model` with `components` attached at its ports, from `initial`, and returns the
/// samples (in memory) and summary. A divergence is not an error: it ends the run early with
/// [`RunStatus::Diverged`], keeping the samples so far. `progress` is called with the simulated
/// time after every sample.
pub fn simulate_assembly<'m>(
    model: &'m Model,
    components: Vec<Box<dyn Component + 'm>>,
    initial: &State,
    settings: &RunSettings,
    progress: &mut dyn FnMut(f64),
) -> Result<RunOutcome, SetupError> {
    let mut sim = Simulation::new(model, components, initial, settings)?;
    let mut series = SeriesRecorder::default();
    let summary = sim.run(&mut [&mut series], progress)?;
    Ok(RunOutcome {
        series: series.into_series(),
        summary,
    })
}
