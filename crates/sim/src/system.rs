//! The assembled system: the mechanism with its components at its ports, and the rate
//! evaluation the integrator calls, as its stages: kinematics → contacts → component forces →
//! dynamics.
//!
//! The rates are a function of `(t, q, x)` and of the discrete and terrain states, which stay
//! fixed within a step ([`Stepping`] lends them to the integrator); only the after-step stage
//! changes those.

use crate::kinematics_key::KinematicsKey;
use crate::state::{Audit, StateLayout};
use crate::timings::{Stage, StageTimer};
use nalgebra::DVector;
use roverdyn_integrators::ManifoldOde;
use roverdyn_multibody::{self as mb, DynamicsError, JointKind, Model, Workspace};
use roverdyn_system::{
    AssemblyError, Component, ComponentStage, MechanismView, PortEfforts, SignalPlan, TerrainState,
};

/// One component's share of the energy ledger over a run.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ComponentEnergy {
    /// The component's name.
    pub name: String,
    /// Energy its sources put in [J].
    pub supplied_j: f64,
    /// Energy its resistors (soil, friction, windings) dissipated [J].
    pub dissipated_j: f64,
    /// Energy it stores at the end [J].
    pub stored_j: f64,
}

/// The mechanism with its components attached at its ports, and the scratch of its rate
/// evaluations.
pub struct AssembledSystem<'m> {
    model: &'m Model,
    components: Vec<Box<dyn Component + 'm>>,
    layout: StateLayout,
    /// The signal path between the components, with its bus (scratch).
    signals: SignalPlan,
    /// Scratch of the rate evaluations; it keeps the loop solver's pivot order between calls.
    ws: Workspace,
    /// The state whose kinematics `ws` holds (component stage), if known.
    kinematics_of: KinematicsKey,
    efforts: PortEfforts,
    /// Joint rates copied out of `x`, so that `rates` does not allocate.
    v: DVector<f64>,

    /// The energy the components' linearly implicit updates removed in the last implicit
    /// evaluation ([`roverdyn_system::Component::finish_implicit`]) [J].
    implicit_defect_j: f64,
    /// The first dynamics error met inside `rates`, which cannot return one; the stepper checks it.
    error: Option<DynamicsError>,
    /// Stage timers of the rate evaluations.
    pub(crate) timer: StageTimer,
}

impl<'m> AssembledSystem<'m> {
    /// The mechanism with `components` attached (check them first with
    /// [`crate::check_assembly`]); fails if their signal path cannot be ordered
    /// ([`SignalPlan::new`]).
    pub fn new(
        model: &'m Model,
        components: Vec<Box<dyn Component + 'm>>,
    ) -> Result<Self, AssemblyError> {
        let layout = StateLayout::new(model.nv(), &components);
        let signals = SignalPlan::new(&components)?;
        Ok(Self {
            model,
            components,
            layout,
            signals,
            ws: Workspace::new(model),
            kinematics_of: KinematicsKey::new(model.nq(), model.nv()),
            efforts: PortEfforts::new(model.nv()),
            v: DVector::zeros(model.nv()),
            implicit_defect_j: 0.0,
            error: None,
            timer: StageTimer::default(),
        })
    }

    /// The model being simulated.
    pub fn model(&self) -> &'m Model {
        self.model
    }

    /// Where each part of the state lives.
    pub fn layout(&self) -> &StateLayout {
        &self.layout
    }

    /// The components, in assembly order.
    pub fn components(&self) -> &[Box<dyn Component + 'm>] {
        &self.components
    }

    /// The layout, the components and the signal path, writable (the after-step and record
    /// stages).
    pub(crate) fn parts_mut(
        &mut self,
    ) -> (
        &StateLayout,
        &mut [Box<dyn Component + 'm>],
        &mut SignalPlan,
    ) {
        (&self.layout, &mut self.components, &mut self.signals)
    }

    /// The rate-evaluation workspace, for a snapshot of its pivot order.
    pub(crate) fn workspace(&self) -> &Workspace {
        &self.ws
    }

    /// Replaces the rate-evaluation workspace (restoring a snapshot).
    pub(crate) fn set_workspace(&mut self, ws: Workspace) {
        self.ws = ws;
        self.kinematics_of.forget();
    }

    /// Hands the rate evaluations the kinematics of `(q, v)`, computed in `from` (the post-step
    /// workspace): the next evaluation at exactly that state copies nothing more and skips its
    /// kinematics stage. A bare mechanism's dynamics run their own kinematics, so it takes none.
    pub(crate) fn adopt_kinematics(
        &mut self,
        q: &DVector<f64>,
        v: &DVector<f64>,
        from: &Workspace,
    ) {
        if self.components.is_empty() {
            return;
        }
        self.ws.copy_kinematics_from(from);
        self.kinematics_of.set(q, v);
    }

    /// The initial Euclidean state for joint rates `v0`: components' initial states, zero audit.
    pub fn initial_x(&self, v0: &DVector<f64>) -> DVector<f64> {
        let mut x = DVector::zeros(self.layout.nx());
        x.rows_mut(0, self.model.nv()).copy_from(v0);
        for (k, c) in self.components.iter().enumerate() {
            c.initial_states(&mut x.as_mut_slice()[self.layout.component(k)]);
        }
        x
    }

    /// The components' initial discrete states.
    pub fn initial_discrete(&self) -> Vec<f64> {
        let mut d = vec![0.0; self.layout.n_discrete()];
        for (k, c) in self.components.iter().enumerate() {
            c.initial_discrete(&mut d[self.layout.discrete(k)]);
        }
        d
    }

    /// The initial terrain state: what the components ask for (a rut map).
    pub fn initial_terrain(&self) -> Result<TerrainState, String> {
        let mut terrain = TerrainState::default();
        for c in &self.components {
            c.prepare_terrain(&mut terrain)
                .map_err(|e| format!("component `{}`: {e}", c.name()))?;
        }
        Ok(terrain)
    }

    /// The first failure any component reported since the last call, naming the component.
    pub fn take_component_error(&mut self) -> Option<String> {
        self.components.iter_mut().find_map(|c| {
            c.take_error()
                .map(|e| format!("component `{}`: {e}", c.name()))
        })
    }

    /// Takes the first error met by `rates` since the last call.
    pub fn take_error(&mut self) -> Option<DynamicsError> {
        self.error.take()
    }

    /// The rates at `(t, q, x)` with the discrete and terrain states fixed: the stages
    /// kinematics → contacts → component forces → dynamics. With `damping_step = Some(h)` the
    /// components add their dampers and the accelerations are the implicit-damping ones of a
    /// step `h` (`(M + h·B) v̇ = f`).
    #[allow(clippy::too_many_arguments)]
    fn rates_at(
        &mut self,
        t: f64,
        q: &DVector<f64>,
        x: &DVector<f64>,
        frozen: (&[f64], &TerrainState),
        damping_step: Option<f64>,
        dq: &mut DVector<f64>,
        dx: &mut DVector<f64>,
    ) {
        let nv = self.model.nv();
        self.v.copy_from(&x.rows(0, nv));
        mb::config_rate(self.model, q, &self.v, dq);
        self.ws.set_time(self.model, t);
        let (supplied, dissipated) = if self.components.is_empty() {
            // Nothing writes a bare mechanism's efforts: they stay the zeros they were made.
            (0.0, 0.0)
        } else {
            self.efforts.clear();
            self.efforts.request_implicit_step(damping_step);
            if !self.kinematics_of.matches(q, &self.v) {
                let start = self.timer.start();
                mb::forward_kinematics(self.model, q, &mut self.ws);
                mb::forward_velocities(self.model, &self.v, &mut self.ws);
                self.kinematics_of.set(q, &self.v);
                self.timer.stop(Stage::Kinematics, start);
            }
            self.component_stage(t, q, x, frozen, dx)
        };
        let start = self.timer.start();
        self.dynamics_stage(q, supplied, dissipated, damping_step, dx);
        if let Some(s) = self.model.gravity_schedule() {
            // The dynamics ran the kinematics of q: the first moments are those of this state.
            dx[self.layout.audit(Audit::Supplied)] += schedule_power(self.model, s, t, &self.ws);
        }
        self.timer.stop(Stage::Dynamics, start);
        if let Some(h) = damping_step {
            self.finish_implicit_stage(x, frozen, h, dx);
        }
    }

    /// After the implicit dynamics: each component that takes its states linearly implicitly
    /// turns its rates into those of its implicit update for the joint accelerations just
    /// found; their energy defects are summed for the integrator.
    fn finish_implicit_stage(
        &mut self,
        x: &DVector<f64>,
        frozen: (&[f64], &TerrainState),
        h: f64,
        dx: &mut DVector<f64>,
    ) {
        self.implicit_defect_j = 0.0;
        let nv = self.model.nv();
        let (vdot, rest) = dx.as_mut_slice().split_at_mut(nv);
        for (k, c) in self.components.iter_mut().enumerate() {
            if !c.linearly_implicit() {
                continue;
            }
            let start = self.timer.start();
            let r = self.layout.component(k);
            let states =
                self.layout
                    .component_states(k, x.as_slice(), frozen, self.signals.inputs(k));
            self.implicit_defect_j += c.finish_implicit(
                states,
                &self.v,
                vdot,
                h,
                &mut rest[r.start - nv..r.end - nv],
            );
            self.timer.stop(Stage::Forces, start);
        }
    }

    /// Stages contacts and component forces: the signal path is published, then every
    /// component reads positions, flows and its inputs and writes its efforts and state rates;
    /// returns the summed supplied and dissipated power.
    fn component_stage(
        &mut self,
        t: f64,
        q: &DVector<f64>,
        x: &DVector<f64>,
        frozen: (&[f64], &TerrainState),
        dx: &mut DVector<f64>,
    ) -> (f64, f64) {
        let view = MechanismView {
            t,
            model: self.model,
            q,
            v: &self.v,
            ws: &self.ws,
        };
        let layout = &self.layout;
        self.signals.publish(&mut self.components, &view, |k| {
            layout.component_states(k, x.as_slice(), frozen, &[])
        });
        let (mut supplied, mut dissipated) = (0.0, 0.0);
        for (k, c) in self.components.iter_mut().enumerate() {
            let start = self.timer.start();
            let states = layout.component_states(k, x.as_slice(), frozen, self.signals.inputs(k));
            let p = c.evaluate(
                &view,
                states,
                &mut dx.as_mut_slice()[self.layout.component(k)],
                &mut self.efforts,
            );
            dx[self.layout.ledger_supplied(k)] = p.supplied_w;
            dx[self.layout.ledger_dissipated(k)] = p.dissipated_w;
            supplied += p.supplied_w;
            dissipated += p.dissipated_w;
            // The stage is asked for only when timing: it is a dynamic call per evaluation.
            if start.is_some() {
                let stage = match c.stage() {
                    ComponentStage::Contacts => Stage::Contacts,
                    ComponentStage::Forces => Stage::Forces,
                };
                self.timer.stop(stage, start);
            }
        }
        (supplied, dissipated)
    }

    /// Stage dynamics: the mechanism's accelerations under the efforts (implicit in the
    /// dampers for `damping_step = Some(h)`), and the audit rates.
    fn dynamics_stage(
        &mut self,
        q: &DVector<f64>,
        supplied: f64,
        dissipated: f64,
        damping_step: Option<f64>,
        dx: &mut DVector<f64>,
    ) {
        let (model, v, e) = (self.model, &self.v, &self.efforts);
        let result = match damping_step {
            None if self.components.is_empty() => {
                mb::forward_dynamics(model, q, v, &e.tau, &e.wrenches, &mut self.ws)
            }
            // The component stage already ran the kinematics of this (q, v).
            None => mb::forward_dynamics_after_kinematics(
                model,
                q,
                v,
                &e.tau,
                &e.wrenches,
                &mut self.ws,
            ),
            Some(h) => {
                if self.components.is_empty() {
                    mb::forward_kinematics(model, q, &mut self.ws);
                    mb::forward_velocities(model, v, &mut self.ws);
                }
                mb::forward_dynamics_implicit_after_kinematics(
                    model,
                    q,
                    v,
                    &e.tau,
                    &e.wrenches,
                    mb::Dampers {
                        bodies: &e.dampers,
                        joints: &e.joint_dampers,
                    },
                    h,
                    &mut self.ws,
                )
            }
        };
        match result {
            Ok(p) => {
                dx.rows_mut(0, self.model.nv()).copy_from(self.ws.vdot());
                dx[self.layout.audit(Audit::Supplied)] = supplied;
                dx[self.layout.audit(Audit::Dissipated)] =
                    dissipated + p.damping_w + p.stop_damping_w;
                dx[self.layout.audit(Audit::ConstraintWork)] = p.constraint_w;
            }
            Err(e) => {
                // Poison the step so the integrator's result is non-finite and the health check
                // stops the run; the error itself is reported through `take_error`.
                dx.fill(f64::NAN);
                self.error.get_or_insert(e);
            }
        }
    }
}

impl AssembledSystem<'_> {
    /// The components' stiff diagonals at their states, laid out as `x`; without those that
    /// take their states linearly implicitly when `implicit`.
    fn stiff_diagonal(
        &self,
        x: &DVector<f64>,
        lambda: &mut DVector<f64>,
        energy_weight: &mut DVector<f64>,
        implicit: bool,
    ) {
        lambda.fill(0.0);
        energy_weight.fill(0.0);
        for (k, c) in self.components.iter().enumerate() {
            if implicit && c.linearly_implicit() {
                continue;
            }
            let r = self.layout.component(k);
            c.stiff_diagonal(
                &x.as_slice()[r.clone()],
                &mut lambda.as_mut_slice()[r.clone()],
                &mut energy_weight.as_mut_slice()[r],
            );
        }
    }
}

/// The power the gravity schedule supplies, `∂V/∂t = −ġ(t)·Σ mᵢ cᵢ` [W]: the explicit time
/// change of the potential `V = −Σ mᵢ g(t)·cᵢ` at the kinematics in `ws`
/// ([`roverdyn_multibody::GravitySchedule`]).
pub(crate) fn schedule_power(
    model: &Model,
    schedule: &mb::GravitySchedule,
    t: f64,
    ws: &Workspace,
) -> f64 {
    -schedule
        .gravity_rate_at(model.gravity(), t)
        .dot(&mb::first_moment_w(model, ws))
}

/// The assembled system during one step: the discrete and terrain states are lent to it and
/// stay fixed while the integrator evaluates the rates.
pub struct Stepping<'s, 'm> {
    /// The system.
    pub sys: &'s mut AssembledSystem<'m>,
    /// The components' discrete states.
    pub discrete: &'s [f64],
    /// The terrain state.
    pub terrain: &'s TerrainState,
}

impl ManifoldOde for Stepping<'_, '_> {
    fn nq(&self) -> usize {
        self.sys.model.nq()
    }

    fn nt(&self) -> usize {
        self.sys.model.nv()
    }

    fn nx(&self) -> usize {
        self.sys.layout.nx()
    }

    fn rates(
        &mut self,
        t: f64,
        q: &DVector<f64>,
        x: &DVector<f64>,
        dq: &mut DVector<f64>,
        dx: &mut DVector<f64>,
    ) {
        self.sys
            .rates_at(t, q, x, (self.discrete, self.terrain), None, dq, dx);
    }

    /// The implicit-damping rates: the components' dampers and the joints' passive ones folded
    /// into the mass matrix, `(M + h·B) v̇ = f`.
    fn rates_implicit(
        &mut self,
        t: f64,
        q: &DVector<f64>,
        x: &DVector<f64>,
        h: f64,
        dq: &mut DVector<f64>,
        dx: &mut DVector<f64>,
    ) -> bool {
        self.sys
            .rates_at(t, q, x, (self.discrete, self.terrain), Some(h), dq, dx);
        true
    }

    fn damping_form(&self, a: &[f64], b: &[f64]) -> f64 {
        mb::damping_form(&self.sys.ws, a, b)
    }

    fn retract(&self, q: &DVector<f64>, dq: &DVector<f64>, out: &mut DVector<f64>) {
        mb::retract(self.sys.model, q, dq, out);
    }

    fn dexp_inv(&self, dq: &DVector<f64>, rate: &DVector<f64>, out: &mut DVector<f64>) {
        mb::dexp_inv(self.sys.model, dq, rate, out);
    }

    /// The components' stiff diagonals at their states, laid out as `x`.
    fn stiff_diagonal(
        &self,
        x: &DVector<f64>,
        lambda: &mut DVector<f64>,
        energy_weight: &mut DVector<f64>,
    ) {
        self.sys.stiff_diagonal(x, lambda, energy_weight, false);
    }

    /// The stiff diagonals of the components that do not take their states linearly
    /// implicitly themselves.
    fn implicit_stiff_diagonal(
        &self,
        x: &DVector<f64>,
        lambda: &mut DVector<f64>,
        energy_weight: &mut DVector<f64>,
    ) {
        self.sys.stiff_diagonal(x, lambda, energy_weight, true);
    }

    fn implicit_defect_j(&self) -> f64 {
        self.sys.implicit_defect_j
    }

    /// Reference magnitudes for the adaptive step control: a free joint's position components
    /// scale with their coordinate, its rotation with one radian; 1-DoF joints with their value.
    fn tangent_magnitude(&self, q: &DVector<f64>, out: &mut DVector<f64>) {
        for j in self.sys.model.joints() {
            let (iq, iv) = (j.q_offset, j.v_offset);
            match j.kind {
                JointKind::Revolute { .. } | JointKind::Prismatic { .. } => out[iv] = q[iq].abs(),
                JointKind::Free => {
                    for k in 0..3 {
                        out[iv + k] = q[iq + k].abs();
                        out[iv + 3 + k] = 1.0;
                    }
                }
                JointKind::Fixed => {}
            }
        }
    }

    fn config_rate(
        &mut self,
        _t: f64,
        q: &DVector<f64>,
        x: &DVector<f64>,
        dq: &mut DVector<f64>,
    ) -> bool {
        self.sys.v.copy_from(&x.rows(0, self.sys.model.nv()));
        mb::config_rate(self.sys.model, q, &self.sys.v, dq);
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use roverdyn_scenario::{Scenario, load};
    use std::path::Path;

    fn peer_rover() -> Scenario {
        let file =
            Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/peer/type_e_like_flat.toml");
        load(file).unwrap()
    }

    /// The rates of `sys` at `(q, x)`, with its own initial discrete and terrain states.
    fn rates(sys: &mut AssembledSystem<'_>, q: &DVector<f64>, x: &DVector<f64>) -> Vec<u64> {
        let (discrete, terrain) = (sys.initial_discrete(), sys.initial_terrain().unwrap());
        let (mut dq, mut dx) = (DVector::zeros(sys.model.nv()), DVector::zeros(x.len()));
        let mut stepping = Stepping {
            sys,
            discrete: &discrete,
            terrain: &terrain,
        };
        stepping.rates(0.0, q, x, &mut dq, &mut dx);
        dq.iter().chain(dx.iter()).map(|r| r.to_bits()).collect()
    }

    #[test]
    fn adopted_kinematics_give_the_recomputed_rates_and_are_dropped_for_another_state() {
        let s = peer_rover();
        let (q1, v1) = (&s.initial_state.q, &s.initial_state.v);
        let mut fresh = AssembledSystem::new(&s.model, s.components().unwrap()).unwrap();
        let mut adopting = AssembledSystem::new(&s.model, s.components().unwrap()).unwrap();
        let x1 = fresh.initial_x(v1);
        // Another state: every coordinate and rate moved, the chassis's quaternion left unit.
        let mut q2 = q1.clone();
        for j in s.model.joints() {
            let moved = match j.kind {
                JointKind::Free => 0..3,
                JointKind::Fixed => continue,
                _ => 0..1,
            };
            for k in moved {
                q2[j.q_offset + k] += 0.02;
            }
        }
        let x2 = x1.map(|e| e + 0.01);
        let mut post = Workspace::new(&s.model);
        mb::forward_kinematics(&s.model, q1, &mut post);
        mb::forward_velocities(&s.model, v1, &mut post);

        adopting.adopt_kinematics(q1, v1, &post);
        assert_eq!(rates(&mut adopting, q1, &x1), rates(&mut fresh, q1, &x1));
        // Kinematics of (q1, v1) handed over, rates asked at another state: a cache that
        // kept them would give the rates of (q1, v1)'s poses, which differ.
        adopting.adopt_kinematics(q1, v1, &post);
        let want = rates(&mut fresh, &q2, &x2);
        assert_ne!(want, rates(&mut fresh, q1, &x1), "the states must differ");
        assert_eq!(rates(&mut adopting, &q2, &x2), want, "q and v changed");
        // Only the rates changed: the key covers v as well as q.
        mb::forward_kinematics(&s.model, &q2, &mut post);
        mb::forward_velocities(&s.model, v1, &mut post);
        adopting.adopt_kinematics(&q2, v1, &post);
        assert_eq!(rates(&mut adopting, &q2, &x2), want, "v changed");
    }
}
