//! Components: the subsystems joined to the mechanism through its power ports (seed Fig. 2 and
//! Fig. 7: motors, gearboxes, contacts and controllers around the port-Hamiltonian chassis).
//!
//! The mechanism has integral causality: it takes efforts (joint torques, wrenches at frame
//! ports) and gives flows (joint rates, frame twists). A component therefore reads flows and
//! positions from a [`MechanismView`] and writes efforts into [`PortEfforts`]. It may carry its
//! own continuous states (currents, spring anchors, controller integrals), which the integrator
//! advances with the mechanism, and it reports its stored energy and the power its sources
//! supply and its resistors dissipate, so the whole assembly can be audited.

use crate::terrain_state::TerrainState;
use nalgebra::DVector;
use roverdyn_multibody::{BodyDamper, ExternalWrench, FramePort, Model, Workspace};
use roverdyn_spatial::Twist;

/// What a component may read of the mechanism during one evaluation. Forward kinematics and
/// velocities have been run on `ws`.
pub struct MechanismView<'a> {
    /// Time [s].
    pub t: f64,
    /// The mechanism.
    pub model: &'a Model,
    /// Configuration.
    pub q: &'a DVector<f64>,
    /// Generalised velocity.
    pub v: &'a DVector<f64>,
    /// Kinematics of `(q, v)`.
    pub ws: &'a Workspace,
}

impl MechanismView<'_> {
    /// `V_WF_F`: the twist of a frame port, expressed in the port frame.
    pub fn frame_twist_local(&self, port: &FramePort) -> Twist {
        port.pose(self.ws)
            .ad_twist_inv(self.ws.body_twist(port.body))
    }
}

/// The efforts components apply at the mechanism's ports; they accumulate.
#[derive(Debug, Clone)]
pub struct PortEfforts {
    /// Generalised forces at the joint ports [N·m or N], length nv.
    pub tau: DVector<f64>,
    /// Wrenches at frame ports.
    pub wrenches: Vec<ExternalWrench>,
    /// The dampers beside the wrenches, `D = −∂F_W/∂V_WB_W` of a port's wrench with respect
    /// to its body's twist (world, at the world origin), for the implicit-damping integrator.
    /// Components add them only when [`PortEfforts::dampers_requested`]; a component that adds
    /// none has its forces taken explicitly.
    pub dampers: Vec<BodyDamper>,
    /// The joint ports' dampers beside `tau`, `−∂τ_k/∂v_k` [N·m·s/rad or N·s/m], length nv;
    /// added to as `dampers` are.
    pub joint_dampers: DVector<f64>,
    /// Whether this evaluation is an implicit one that reads `dampers`.
    dampers_requested: bool,
    /// The step `h` of that implicit evaluation, if the caller gave it.
    implicit_step_s: Option<f64>,
}

impl PortEfforts {
    /// No efforts, for a mechanism with `nv` joint rates.
    pub fn new(nv: usize) -> Self {
        Self {
            tau: DVector::zeros(nv),
            wrenches: Vec::new(),
            dampers: Vec::new(),
            joint_dampers: DVector::zeros(nv),
            dampers_requested: false,
            implicit_step_s: None,
        }
    }

    /// Forgets all efforts, keeping the allocations (and whether dampers are requested).
    pub fn clear(&mut self) {
        self.tau.fill(0.0);
        self.wrenches.clear();
        self.dampers.clear();
        self.joint_dampers.fill(0.0);
    }

    /// Asks the components of the next evaluations to add their dampers, or not.
    pub fn request_dampers(&mut self, on: bool) {
        self.dampers_requested = on;
        self.implicit_step_s = None;
    }

    /// Asks for the dampers of an implicit evaluation of step `h` (`Some`), or for none.
    /// A component that takes its own states linearly implicitly
    /// ([`Component::linearly_implicit`]) needs `h`.
    pub fn request_implicit_step(&mut self, h: Option<f64>) {
        self.dampers_requested = h.is_some();
        self.implicit_step_s = h;
    }

    /// The step of the implicit evaluation, if this is one that gave it.
    pub fn implicit_step_s(&self) -> Option<f64> {
        self.implicit_step_s
    }

    /// Whether the evaluation wants the components' dampers beside their efforts.
    pub fn dampers_requested(&self) -> bool {
        self.dampers_requested
    }
}

/// A component's share of the simulation state, as a stage hands it over (read only).
#[derive(Debug, Clone, Copy)]
pub struct ComponentStates<'a> {
    /// Its continuous states, integrated with the mechanism, length [`Component::n_states`].
    pub continuous: &'a [f64],
    /// Its discrete states, changed only in `after_step` (warm starts), length
    /// [`Component::n_discrete`].
    pub discrete: &'a [f64],
    /// The terrain's changing state, shared by all components.
    pub terrain: &'a TerrainState,
    /// The values of its [`Component::signal_inputs`], in that order, published by their
    /// producers from this same state ([`crate::SignalPlan`]); empty if it reads none.
    pub inputs: &'a [f64],
}

/// A component's share of the simulation state, writable, for `after_step`.
#[derive(Debug)]
pub struct ComponentStatesMut<'a> {
    /// Its continuous states.
    pub continuous: &'a mut [f64],
    /// Its discrete states.
    pub discrete: &'a mut [f64],
    /// The terrain's changing state, shared by all components (writes must commute between
    /// components, so the order of their `after_step` calls does not matter).
    pub terrain: &'a mut TerrainState,
    /// The values of its signal inputs at this state, as in [`ComponentStates::inputs`].
    pub inputs: &'a [f64],
}

impl ComponentStatesMut<'_> {
    /// The same states, read only.
    pub fn as_ref(&self) -> ComponentStates<'_> {
        ComponentStates {
            continuous: self.continuous,
            discrete: self.discrete,
            terrain: self.terrain,
            inputs: self.inputs,
        }
    }
}

/// The stage of the step a component's evaluation belongs to, for the stage timers.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ComponentStage {
    /// Contact detection and contact forces (wheels against terrain and obstacles).
    Contacts,
    /// Every other effort: drivetrains, controllers, servos.
    Forces,
}

/// What a component reports at a sample time, from one evaluation.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct ComponentSample {
    /// Its power terms at this instant.
    pub power: ComponentPower,
    /// Energy it stores at this instant [J].
    pub stored_j: f64,
}

/// Power a component exchanges with the outside of the assembly at one instant [W].
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct ComponentPower {
    /// Power its sources put in (a battery, an imposed motion) [W].
    pub supplied_w: f64,
    /// Power its resistors dissipate (winding resistance, friction, soil) [W], ≥ 0.
    pub dissipated_w: f64,
}

/// A mechanism port a component connects to.
#[derive(Debug, Clone, PartialEq)]
pub enum PortRef {
    /// A 1-D port on a 1-DoF joint, by joint name: (torque or force, joint rate).
    Joint(String),
    /// A 6-D port at a frame on a body, by body name: (wrench, twist).
    Frame(String),
}

/// Which power variable a component's side of a bond computes (its causality).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Gives {
    /// The component computes the effort from the flow (impedance causality).
    Effort,
    /// The component computes the flow (admittance causality, a flow source).
    Flow,
}

/// One connection of a component, for the assembly checks.
#[derive(Debug, Clone, PartialEq)]
pub struct PortUse {
    /// The mechanism port.
    pub port: PortRef,
    /// The component's causality at that port.
    pub gives: Gives,
    /// The port's dimension on the component's side (1 or 6).
    pub dim: usize,
}

impl PortUse {
    /// A 1-D effort output at joint `name`.
    pub fn joint_effort(name: impl Into<String>) -> Self {
        Self {
            port: PortRef::Joint(name.into()),
            gives: Gives::Effort,
            dim: 1,
        }
    }

    /// A 6-D wrench output at a frame on body `name`.
    pub fn frame_wrench(name: impl Into<String>) -> Self {
        Self {
            port: PortRef::Frame(name.into()),
            gives: Gives::Effort,
            dim: 6,
        }
    }
}

/// A subsystem attached to the mechanism's ports.
///
/// A component is part of the model: what changes during a run (its continuous states, its
/// discrete states, the terrain state) is handed to it by the stages, so an evaluation is a pure
/// function of the state and a run can be snapshotted and resumed. It may keep scratch buffers
/// and a pending error message, nothing that changes results.
///
/// Energy contract: with `H_c` = [`Component::stored_energy`] and `P_port` the power the
/// component delivers into the mechanism through its efforts,
/// `dH_c/dt = supplied_w − dissipated_w − P_port`. The assembly's audit relies on it.
pub trait Component: Send {
    /// A name for messages and output columns.
    fn name(&self) -> &str;

    /// The ports this component drives.
    fn ports(&self) -> Vec<PortUse>;

    /// The stage its evaluation is timed in.
    fn stage(&self) -> ComponentStage {
        ComponentStage::Forces
    }

    /// Number of continuous states it carries.
    fn n_states(&self) -> usize {
        0
    }

    /// Writes its initial states into `out` (length `n_states`).
    fn initial_states(&self, out: &mut [f64]) {
        let _ = out;
    }

    /// Writes the stiff diagonal of its state equations at its states `continuous`: for a
    /// state that is a linear store (`Hᵢ = wᵢ xᵢ²/2`) with a stiff self-term, `λᵢ = ∂ẋᵢ/∂xᵢ`
    /// into `lambda` and `wᵢ` into `energy_weight` (both of length `n_states`, zero on entry;
    /// leave the others at 0). The exponential integrator takes `λᵢ xᵢ` exactly over a step;
    /// a motor winding's `−R/L` is the example. The default declares none.
    fn stiff_diagonal(&self, continuous: &[f64], lambda: &mut [f64], energy_weight: &mut [f64]) {
        let _ = (continuous, lambda, energy_weight);
    }

    /// Whether, in an implicit evaluation of step `h` ([`PortEfforts::implicit_step_s`]), it
    /// takes its own states linearly implicitly together with its ports' joint rates: its
    /// [`Component::evaluate`] then adds the joint dampers and efforts of that step, and
    /// [`Component::finish_implicit`] gives its states' rates once the joint accelerations are
    /// known. The integrator then leaves its [`Component::stiff_diagonal`] alone. The default
    /// is no.
    fn linearly_implicit(&self) -> bool {
        false
    }

    /// After the dynamics of an implicit evaluation of step `h` in which it took its states
    /// linearly implicitly: rewrites `rates` (length `n_states`, holding what `evaluate` wrote)
    /// with the rates of its linearly implicit update for the joint rates `v` and
    /// accelerations `vdot`, and returns the energy the implicit terms removed from the
    /// assembly over the step beyond what the stages booked [J], for the audit's numerical
    /// dissipation. The default (a component that is not linearly implicit) changes nothing.
    fn finish_implicit(
        &mut self,
        states: ComponentStates<'_>,
        v: &DVector<f64>,
        vdot: &[f64],
        h: f64,
        rates: &mut [f64],
    ) -> f64 {
        let _ = (states, v, vdot, h, rates);
        0.0
    }

    /// Number of discrete states it carries: values changed only in `after_step` that later
    /// evaluations read (a contact's warm start).
    fn n_discrete(&self) -> usize {
        0
    }

    /// Writes its initial discrete states into `out` (length `n_discrete`).
    fn initial_discrete(&self, out: &mut [f64]) {
        let _ = out;
    }

    /// Adds what it needs to the initial terrain state (a rut map and its user id in it).
    fn prepare_terrain(&self, terrain: &mut TerrainState) -> Result<(), String> {
        let _ = terrain;
        Ok(())
    }

    /// Adds its efforts to `efforts`, writes its continuous state rates to `rates`, and returns
    /// its power terms. `rates` has length `n_states`.
    fn evaluate(
        &mut self,
        view: &MechanismView<'_>,
        states: ComponentStates<'_>,
        rates: &mut [f64],
        efforts: &mut PortEfforts,
    ) -> ComponentPower;

    /// Energy it stores at this instant [J] (springs, inductors, rotor inertias).
    fn stored_energy(&self, view: &MechanismView<'_>, states: ComponentStates<'_>) -> f64 {
        let _ = (view, states);
        0.0
    }

    /// Called after every accepted step, for discrete updates (contact switching, warm starts,
    /// soil memory). Returns the energy the update removed from the component's stored energy,
    /// which the audit books as dissipated [J].
    fn after_step(&mut self, view: &MechanismView<'_>, states: ComponentStatesMut<'_>) -> f64 {
        let _ = (view, states);
        0.0
    }

    /// The first evaluation failure since the last call, if any. A component whose evaluation
    /// fails writes non-finite rates (the simulator's health check then stops the run) and says
    /// here why, so the run's message names the root cause.
    fn take_error(&mut self) -> Option<String> {
        None
    }

    /// Extra output signals, as (column suffix, value) pairs; columns are `<name>.<suffix>`.
    fn signal_names(&self) -> Vec<String> {
        Vec::new()
    }

    /// Values of [`Component::signal_names`] at this instant.
    fn signals(&self, view: &MechanismView<'_>, states: ComponentStates<'_>, out: &mut Vec<f64>) {
        let _ = (view, states, out);
    }

    /// The signals it publishes on the signal path ([`crate::SignalPlan`]), by full name
    /// `<name>.<suffix>`, each also one of its columns ([`Component::signal_names`]).
    fn signal_outputs(&self) -> Vec<String> {
        Vec::new()
    }

    /// Writes the values of [`Component::signal_outputs`] at this state into `out` (same
    /// length and order). It must be a pure function of `view` and `states` (with its own
    /// `states.inputs`): the path holds no state, so a rate evaluation stays a function of the
    /// state. Called before any component's [`Component::evaluate`] of the same state, and only
    /// when some component reads one of them.
    fn publish(&mut self, view: &MechanismView<'_>, states: ComponentStates<'_>, out: &mut [f64]) {
        let _ = (view, states, out);
    }

    /// The signals it reads, by their producers' names for them; their values come in
    /// [`ComponentStates::inputs`], in this order.
    fn signal_inputs(&self) -> Vec<String> {
        Vec::new()
    }

    /// Everything the record stage needs at a sample time: the efforts (added to `efforts`),
    /// the power terms, the stored energy and the signals (appended to `signals`). The default
    /// calls [`Component::evaluate`], [`Component::stored_energy`] and [`Component::signals`];
    /// a component whose evaluation is costly gives all of them from one evaluation. `rates` is
    /// scratch of length `n_states`.
    fn sample(
        &mut self,
        view: &MechanismView<'_>,
        states: ComponentStates<'_>,
        rates: &mut [f64],
        efforts: &mut PortEfforts,
        signals: &mut Vec<f64>,
    ) -> ComponentSample {
        let power = self.evaluate(view, states, rates, efforts);
        self.signals(view, states, signals);
        ComponentSample {
            power,
            stored_j: self.stored_energy(view, states),
        }
    }
}

/// An assembly connection that does not fit the mechanism.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("component `{component}`: {reason}")]
pub struct AssemblyError {
    /// The component whose port is wrong.
    pub component: String,
    /// What is wrong.
    pub reason: String,
}

/// Checks every component's ports against the mechanism (seed §2: the bonds' dimension, domain
/// and causality must agree):
/// - a joint port must name a 1-DoF joint (revolute or prismatic) and carry a 1-D bond;
/// - a frame port must name a body and carry a 6-D (wrench, twist) bond;
/// - the mechanism has integral causality and gives the flow at every port, so a component that
///   also gives the flow is a causal conflict. Efforts from several components at one joint are
///   fine: they meet at a 1-junction and add.
///
/// The signal path is checked too ([`crate::SignalPlan::new`]): every input has one producer and
/// the producers can be ordered before their consumers.
pub fn check_assembly(
    model: &Model,
    components: &[Box<dyn Component + '_>],
) -> Result<(), AssemblyError> {
    crate::SignalPlan::new(components)?;
    for c in components {
        let fail = |reason: String| AssemblyError {
            component: c.name().to_string(),
            reason,
        };
        for u in c.ports() {
            let (what, expected_dim) = match &u.port {
                PortRef::Joint(joint) => {
                    let id = model
                        .joint_by_name(joint)
                        .ok_or_else(|| fail(format!("joint port `{joint}`: no such joint")))?;
                    let j = model.joint(id);
                    if j.nv() != 1 {
                        return Err(fail(format!(
                            "joint port `{joint}`: a 1-D port needs a 1-DoF joint, this one has {} DoF",
                            j.nv()
                        )));
                    }
                    (format!("joint port `{joint}`"), 1)
                }
                PortRef::Frame(body) => {
                    model
                        .body_by_name(body)
                        .ok_or_else(|| fail(format!("frame port on `{body}`: no such body")))?;
                    (format!("frame port on `{body}`"), 6)
                }
            };
            if u.dim != expected_dim {
                return Err(fail(format!(
                    "{what}: dimension mismatch, the port is {expected_dim}-D and the component's bond is {}-D",
                    u.dim
                )));
            }
            if u.gives == Gives::Flow {
                return Err(fail(format!(
                    "{what}: causal conflict, the mechanism already gives the flow here (its inertias are in integral causality); \
                     make the component give the effort, e.g. through a compliance, or lock the joint"
                )));
            }
        }
    }
    Ok(())
}
