//! A bond graph as a component of the assembled system: a drivetrain (motors, gearboxes,
//! controllers) joined to the multibody mechanism at 1-D joint ports (seed Fig. 2 and Fig. 7:
//! the drivetrain bond graphs around the port-Hamiltonian chassis).
//!
//! Each [`ElementKind::Port`] of the graph is mapped to a 1-DoF joint by name. The mechanism has
//! integral causality and gives the flow (the joint rate q̇), so a joint port must be a
//! [`PortCausality::FlowIn`] port: the simulator imposes q̇ on it and the graph returns the
//! effort, the joint torque or force τ (KMR 2012, §5.2: a flow source seen from the graph).
//!
//! Signals: the graph's named scalar inputs are the component's signal inputs
//! ([`roverdyn_system::SignalPlan`]), each named after the signal that feeds it (an actuator
//! whose setpoint comes from `[locomotion]`); the assembly refuses one nobody publishes.
//!
//! States: the graph's energy variables and block states are the component's states; the
//! graph's two energy accumulators are *not* carried, because the simulator integrates the
//! supplied and dissipated power of every component itself (one audit, no double counting).
//!
//! Energy contract of [`roverdyn_system::Component`]: with P_port = Σ τ·q̇ over the joint ports,
//! the graph's power continuity gives dH/dt = P_sources − P_dissipated − P_port, so the component
//! reports `supplied_w` = the power of its Se/Sf/MSe/MSf sources only, `dissipated_w` = its
//! resistors', and `stored_energy` = the graph's H(x).

use crate::error::ComponentError;
use crate::implicit::Linearization;
use crate::probe::Probe;
use roverdyn_bondgraph::{BondId, ElementId, ElementKind, EvalError, PortCausality, StiffState};
use roverdyn_bondgraph::{System, Workspace};
use roverdyn_multibody::Model;
use roverdyn_system::{
    Component, ComponentPower, ComponentStates, Gives, MechanismView, PortEfforts, PortUse,
};
use std::cell::RefCell;

/// One joint port: a graph port and the joint it drives.
#[derive(Debug, Clone)]
pub(crate) struct JointLink {
    port_name: String,
    joint: String,
    pub(crate) port: ElementId,
    pub(crate) bond: BondId,
    /// Index of the port's imposed flow in the graph's input vector.
    pub(crate) input: usize,
    /// +1 if the bond points into the port: the bond's flow is then q̇, otherwise −q̇, so that
    /// the power into the port, τ·q̇ with τ the bond's effort, is the power into the mechanism.
    pub(crate) sign: f64,
    /// The joint's rate index in `v` and `tau`.
    pub(crate) dof: usize,
}

/// Buffers for one evaluation of the graph: the full state (with the accumulators, held at 0),
/// inputs, rates and the bond variables.
#[derive(Debug, Clone)]
pub(crate) struct Scratch {
    pub(crate) ws: Workspace,
    pub(crate) x: Vec<f64>,
    pub(crate) u: Vec<f64>,
    pub(crate) dx: Vec<f64>,
}

/// A bond graph joined to the mechanism's joints; see the module documentation.
#[derive(Debug)]
pub struct BondGraphComponent {
    name: String,
    system: System,
    links: Vec<JointLink>,
    outputs: Vec<(String, Probe)>,
    /// Number of carried states: the graph's states without its two energy accumulators.
    n_states: usize,
    /// The stores with a stiff self-term (motor windings, rotors against gearbox friction),
    /// found once.
    stiff: Vec<StiffState>,
    /// The linearisation for the implicit integrator's evaluations ([`crate::implicit`]).
    implicit: Linearization,
    scratch: RefCell<Scratch>,
    error: Option<EvalError>,
}

impl BondGraphComponent {
    /// Joins `system` to `model`: `connections` maps each port element of the graph, by name,
    /// to a 1-DoF joint, by name. Errors name the connection (`connect[i].port`, …) and say why:
    /// an unknown port or joint, an element that is not a port, a port connected twice or left
    /// unconnected, a joint connected twice, a dimension mismatch, an effort-in port (a causal
    /// conflict with the mechanism, which gives the joint's flow). The graph's named inputs are
    /// read from the signal path; the assembly checks that something publishes them.
    pub fn new(
        name: impl Into<String>,
        system: System,
        model: &Model,
        connections: &[(&str, &str)],
    ) -> Result<Self, ComponentError> {
        Self::with_paths(name.into(), system, model, connections, "connect")
    }

    /// [`BondGraphComponent::new`] with error paths under `prefix` (`drivetrain.connect`).
    pub(crate) fn with_paths(
        name: String,
        system: System,
        model: &Model,
        connections: &[(&str, &str)],
        prefix: &str,
    ) -> Result<Self, ComponentError> {
        let graph = system.graph();
        let mut links: Vec<JointLink> = Vec::with_capacity(connections.len());
        for (i, &(port_name, joint)) in connections.iter().enumerate() {
            let path = format!("{prefix}[{i}]");
            links.push(link(&system, model, &links, &path, port_name, joint)?);
        }
        for (e, el) in graph.elements().iter().enumerate() {
            if matches!(el.kind, ElementKind::Port(_)) && !links.iter().any(|l| l.port.0 == e) {
                return Err(ComponentError::new(
                    prefix,
                    format!(
                        "port '{}' is left unconnected; map it to a joint (every port of a \
                         component's bond graph must be connected)",
                        el.name
                    ),
                ));
            }
        }
        let n_states = system.energy_accumulator_offset();
        let stiff = system.stiff_states();
        let implicit = Linearization::new(&system, &links, n_states);
        let scratch = Scratch {
            ws: system.workspace(),
            x: vec![0.0; system.nx()],
            u: vec![0.0; system.nu()],
            dx: vec![0.0; system.nx()],
        };
        Ok(Self {
            name,
            system,
            links,
            outputs: Vec::new(),
            n_states,
            stiff,
            implicit,
            scratch: RefCell::new(scratch),
            error: None,
        })
    }

    /// Adds an output signal, reported as the column `<component>.<name>`. Fails if the name is
    /// empty or taken, or if the probe names a bond, element or block this graph does not have.
    pub fn with_output(
        mut self,
        name: impl Into<String>,
        probe: Probe,
    ) -> Result<Self, ComponentError> {
        let name = name.into();
        if name.is_empty() || self.signal_names().contains(&name) {
            return Err(ComponentError::new(
                format!("output '{name}'"),
                "the name is empty or names another column of this component",
            ));
        }
        let g = self.system.graph();
        let bond_ok = |b: BondId, k: usize| b.0 < g.bonds().len() && k < g.bond(b).dim;
        let valid = match probe {
            Probe::Effort(b, k) | Probe::Flow(b, k) => bond_ok(b, k),
            Probe::Power(b) => bond_ok(b, 0),
            Probe::State(e, k) => {
                e.0 < g.elements().len()
                    && match &g.element(e).kind {
                        ElementKind::C { initial, .. } | ElementKind::I { initial, .. } => {
                            k < initial.len()
                        }
                        _ => false,
                    }
            }
            Probe::Block(b) => b.0 < g.blocks().len(),
        };
        if !valid {
            return Err(ComponentError::new(
                format!("output '{name}'"),
                format!("{probe:?} is not a bond variable, C/I state or block of this bond graph"),
            ));
        }
        self.outputs.push((name, probe));
        Ok(self)
    }

    /// The wrapped state equations.
    pub fn system(&self) -> &System {
        &self.system
    }

    /// The joints driven, as (port, joint) names in connection order.
    pub fn connections(&self) -> Vec<(&str, &str)> {
        self.links
            .iter()
            .map(|l| (l.port_name.as_str(), l.joint.as_str()))
            .collect()
    }

    /// The first evaluation error since the last call. An evaluation that fails writes NaN
    /// rates, so the simulator's health check stops the run; this says why.
    pub fn take_error(&mut self) -> Option<EvalError> {
        self.error.take()
    }

    /// Where a graph state sits among the component's states (the graph's own offsets: the
    /// carried states are the graph's states without the two trailing energy accumulators).
    pub fn state_offset(&self, element: ElementId) -> Option<usize> {
        self.system.state_offset(element)
    }

    /// Evaluates the graph at the view's time and joint rates, the carried states and the
    /// signal inputs (the graph's named inputs, first in `u`), leaving the bond variables in
    /// `s.ws`.
    fn run(
        system: &System,
        links: &[JointLink],
        s: &mut Scratch,
        view: &MechanismView<'_>,
        states: ComponentStates<'_>,
    ) -> Result<ComponentPower, EvalError> {
        let n = states.continuous.len();
        s.x[..n].copy_from_slice(states.continuous);
        s.u[..states.inputs.len()].copy_from_slice(states.inputs);
        for l in links {
            s.u[l.input] = l.sign * view.v[l.dof];
        }
        system.rates(view.t, &s.x, &s.u, &mut s.ws, &mut s.dx)?;
        let ports_w: f64 = links.iter().map(|l| system.power_into(&s.ws, l.port)).sum();
        // The graph counts its ports as suppliers (−P_port each); the assembly wants only the
        // sources' power, the ports' being the exchange with the mechanism.
        Ok(ComponentPower {
            supplied_w: s.ws.power_supplied + ports_w,
            dissipated_w: s.ws.power_dissipated,
        })
    }

    fn probe(&self, s: &Scratch, states: &[f64], p: Probe) -> f64 {
        let sys = &self.system;
        match p {
            Probe::Effort(b, k) => sys.effort(&s.ws, b)[k],
            Probe::Flow(b, k) => sys.flow(&s.ws, b)[k],
            Probe::Power(b) => sys.power(&s.ws, b),
            Probe::State(e, k) => sys.state_offset(e).map_or(0.0, |o| states[o + k]),
            Probe::Block(b) => sys.block_output(&s.ws, b),
        }
    }
}

/// Resolves and checks one (port, joint) connection.
fn link(
    system: &System,
    model: &Model,
    earlier: &[JointLink],
    path: &str,
    port_name: &str,
    joint: &str,
) -> Result<JointLink, ComponentError> {
    let graph = system.graph();
    let ports: Vec<&str> = graph
        .elements()
        .iter()
        .filter(|e| matches!(e.kind, ElementKind::Port(_)))
        .map(|e| e.name.as_str())
        .collect();
    let port = graph.element_id(port_name).ok_or_else(|| {
        ComponentError::new(
            format!("{path}.port"),
            format!(
                "no element '{port_name}' in the bond graph (its ports: {})",
                roverdyn_io::names::list(&ports)
            ),
        )
    })?;
    let causality = match graph.element(port).kind {
        ElementKind::Port(c) => c,
        ref other => {
            return Err(ComponentError::new(
                format!("{path}.port"),
                format!(
                    "element '{port_name}' is a {}, not a port (its ports: {})",
                    other.label(),
                    roverdyn_io::names::list(&ports)
                ),
            ));
        }
    };
    if let Some((j, l)) = earlier.iter().enumerate().find(|(_, l)| l.port == port) {
        return Err(ComponentError::new(
            format!("{path}.port"),
            format!(
                "port '{port_name}' is already connected to joint '{}' (entry {j}); a port \
                 connects to one joint",
                l.joint
            ),
        ));
    }
    let joints: Vec<&str> = model.joints().iter().map(|j| j.name.as_str()).collect();
    let id = model.joint_by_name(joint).ok_or_else(|| {
        ComponentError::new(
            format!("{path}.joint"),
            format!(
                "no joint '{joint}' in the mechanism (its joints: {})",
                roverdyn_io::names::list(&joints)
            ),
        )
    })?;
    if let Some((j, l)) = earlier.iter().enumerate().find(|(_, l)| l.joint == joint) {
        return Err(ComponentError::new(
            format!("{path}.joint"),
            format!(
                "joint '{joint}' is already driven by port '{}' (entry {j}); both ports would take \
                 its flow and add their efforts unseen by either graph; join the two drives \
                 inside the bond graph with a 1-junction and one port",
                l.port_name
            ),
        ));
    }
    let bond = graph.bonds_of(port)[0];
    let dim = graph.bond(bond).dim;
    let j = model.joint(id);
    if j.nv() != 1 || dim != 1 {
        return Err(ComponentError::new(
            path,
            format!(
                "dimension mismatch: port '{port_name}' has a {dim}-D bond and joint '{joint}' has \
                 {} DoF; a joint port is a 1-D bond on a revolute or prismatic joint",
                j.nv()
            ),
        ));
    }
    // The mechanism gives the flow; the graph must give the effort into the port.
    let why = if causality != PortCausality::FlowIn {
        "the port is effort_in, so the bond graph would give the joint's rate"
    } else if !system.report().effort_into(bond, port) {
        "the causal analysis has the bond graph take the effort from the port"
    } else {
        ""
    };
    if !why.is_empty() {
        return Err(ComponentError::new(
            path,
            format!(
                "causal conflict between port '{port_name}' and joint '{joint}': {why}, but the \
                 mechanism gives the joint's rate and takes its torque (integral causality); \
                 make the port causality = \"flow_in\" so that the graph gives the torque"
            ),
        ));
    }
    Ok(JointLink {
        port_name: port_name.to_string(),
        joint: joint.to_string(),
        port,
        bond,
        input: graph.port_input_offset(port).unwrap_or(0),
        sign: graph.sign_into(bond, port),
        dof: j.v_offset,
    })
}

impl Component for BondGraphComponent {
    fn name(&self) -> &str {
        &self.name
    }

    fn ports(&self) -> Vec<PortUse> {
        self.links
            .iter()
            .map(|l| PortUse {
                dim: self.system.graph().bond(l.bond).dim,
                gives: Gives::Effort,
                ..PortUse::joint_effort(l.joint.clone())
            })
            .collect()
    }

    fn n_states(&self) -> usize {
        self.n_states
    }

    fn initial_states(&self, out: &mut [f64]) {
        out.copy_from_slice(&self.system.initial_state()[..self.n_states]);
    }

    fn take_error(&mut self) -> Option<String> {
        self.error.take().map(|e| e.to_string())
    }

    fn linearly_implicit(&self) -> bool {
        true
    }

    fn finish_implicit(
        &mut self,
        _states: ComponentStates<'_>,
        v: &nalgebra::DVector<f64>,
        vdot: &[f64],
        _h: f64,
        rates: &mut [f64],
    ) -> f64 {
        self.implicit
            .finish(&self.system, &self.links, v, vdot, rates)
    }

    fn stiff_diagonal(&self, continuous: &[f64], lambda: &mut [f64], energy_weight: &mut [f64]) {
        for s in &self.stiff {
            lambda[s.offset] = s.lambda_per_s(continuous[s.offset]);
            energy_weight[s.offset] = s.energy_weight;
        }
    }

    fn evaluate(
        &mut self,
        view: &MechanismView<'_>,
        states: ComponentStates<'_>,
        rates: &mut [f64],
        efforts: &mut PortEfforts,
    ) -> ComponentPower {
        let s = self.scratch.get_mut();
        let result = Self::run(&self.system, &self.links, s, view, states).and_then(|power| {
            rates.copy_from_slice(&s.dx[..self.n_states]);
            let Some(h) = efforts.implicit_step_s() else {
                for l in &self.links {
                    efforts.tau[l.dof] += self.system.effort(&s.ws, l.bond)[0];
                }
                return Ok(power);
            };
            self.implicit
                .prepare(&self.system, &self.links, s, view.t, view.v, h)?;
            for (j, l) in self.links.iter().enumerate() {
                let (dtau, damper) = self.implicit.port_terms(j);
                efforts.tau[l.dof] += self.implicit.effort(j) + dtau;
                efforts.joint_dampers[l.dof] += damper;
            }
            Ok(power)
        });
        match result {
            Ok(power) => power,
            Err(e) => {
                // Poison the step: the simulator's health check stops the run on the
                // non-finite state, and `take_error` says why.
                rates.fill(f64::NAN);
                self.error.get_or_insert(e);
                ComponentPower {
                    supplied_w: f64::NAN,
                    dissipated_w: f64::NAN,
                }
            }
        }
    }

    fn signal_inputs(&self) -> Vec<String> {
        self.system.graph().inputs().to_vec()
    }

    fn stored_energy(&self, _view: &MechanismView<'_>, states: ComponentStates<'_>) -> f64 {
        // H(x) reads only the storage elements' states, which come first in x.
        self.system.stored_energy(states.continuous)
    }

    fn signal_names(&self) -> Vec<String> {
        let mut names = Vec::new();
        for l in &self.links {
            for q in ["effort", "flow", "power_w"] {
                names.push(format!("{}.{q}", l.port_name));
            }
        }
        names.extend(["supplied_w".to_string(), "dissipated_w".to_string()]);
        names.extend(self.outputs.iter().map(|(n, _)| n.clone()));
        names
    }

    fn signals(&self, view: &MechanismView<'_>, states: ComponentStates<'_>, out: &mut Vec<f64>) {
        let mut s = self.scratch.borrow_mut();
        let n = 3 * self.links.len() + 2 + self.outputs.len();
        let Ok(power) = Self::run(&self.system, &self.links, &mut s, view, states) else {
            out.extend(std::iter::repeat_n(f64::NAN, n));
            return;
        };
        for l in &self.links {
            let tau = self.system.effort(&s.ws, l.bond)[0];
            let qd = view.v[l.dof];
            out.extend([tau, qd, tau * qd]);
        }
        out.extend([power.supplied_w, power.dissipated_w]);
        for (_, p) in &self.outputs {
            out.push(self.probe(&s, states.continuous, *p));
        }
    }
}
