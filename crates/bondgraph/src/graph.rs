//! The bond-graph model: elements, bonds, signal blocks and external inputs, with typed ids,
//! built once by [`BondGraphBuilder`](crate::BondGraphBuilder) and then immutable.
//!
//! Orientation rules (Karnopp, Margolis & Rosenberg 2012, ch. 3 and 4):
//! - A bond's half-arrow points from `from` to `to`; positive `eᵀf` is power in that direction.
//! - TF, GY and switches are two-ports with power passing through: port 1 is the one bond that
//!   points into the element, port 2 the one bond that points out.
//! - Junctions take any number of bonds; a bond counts with sign +1 if it points into the junction.

use crate::block::Block;
use crate::ids::{BlockId, BondId, ElementId, InputId};
use crate::law::Law;
use crate::signal::SignalRef;
use nalgebra::DMatrix;
use std::fmt;

/// The value a source imposes, one entry per bond component.
#[derive(Debug, Clone, PartialEq)]
pub enum SourceValue {
    /// A constant (Se, Sf).
    Constant(Vec<f64>),
    /// Signals (MSe, MSf).
    Signals(Vec<SignalRef>),
}

/// The modulus of a TF (`f₂ = M f₁`, `e₁ = Mᵀ e₂`) or GY (`e₂ = G f₁`, `e₁ = Gᵀ f₂`).
pub enum Modulus {
    /// A scalar times the identity (bonds of equal dimension).
    Constant(f64),
    /// A constant matrix of shape (dim of port 2) × (dim of port 1).
    Matrix(DMatrix<f64>),
    /// A scalar read from a signal (MTF, MGY).
    Signal(SignalRef),
    /// A matrix computed from signals by a closure (e.g. a frame change `Ad(X(θ))` in a screw
    /// bond graph); shape `rows × cols` = (dim of port 2) × (dim of port 1).
    MatrixFn {
        inputs: Vec<SignalRef>,
        rows: usize,
        cols: usize,
        f: MatrixFn,
    },
}

/// A closure writing a modulus matrix from signal values.
pub type MatrixFn = Box<dyn Fn(&[f64], &mut DMatrix<f64>) + Send + Sync>;

impl fmt::Debug for Modulus {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Modulus::Constant(m) => write!(f, "Constant({m})"),
            Modulus::Matrix(m) => write!(f, "Matrix({}x{})", m.nrows(), m.ncols()),
            Modulus::Signal(s) => write!(f, "Signal({s:?})"),
            Modulus::MatrixFn { rows, cols, .. } => write!(f, "MatrixFn({rows}x{cols})"),
        }
    }
}

impl Modulus {
    /// True for a modulated (signal-driven) modulus.
    pub fn is_modulated(&self) -> bool {
        matches!(self, Modulus::Signal(_) | Modulus::MatrixFn { .. })
    }

    /// True if the modulus is a scalar (times the identity).
    pub fn is_scalar(&self) -> bool {
        matches!(self, Modulus::Constant(_) | Modulus::Signal(_))
    }
}

/// Which variable an external component imposes on a [`ElementKind::Port`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PortCausality {
    /// The outside imposes the flow (like an Sf): e.g. a multibody joint in integral causality
    /// gives its rate q̇, and the bond graph returns the effort (joint torque τ).
    FlowIn,
    /// The outside imposes the effort (like an Se): e.g. a compliant contact gives a force,
    /// and the bond graph returns the flow.
    EffortIn,
}

/// What an element is, with its parameters.
#[derive(Debug)]
pub enum ElementKind {
    /// Effort source (MSe when its value is made of signals).
    Se(SourceValue),
    /// Flow source (MSf when its value is made of signals).
    Sf(SourceValue),
    /// Capacitive storage: `e = Φ(q)`, `q̇ = f`; `initial` is q(0).
    C { law: Law, initial: Vec<f64> },
    /// Inertial storage: `f = Φ(p)`, `ṗ = e`; `initial` is p(0).
    I { law: Law, initial: Vec<f64> },
    /// Resistor: `e = Φ(f)`.
    R(Law),
    /// Transformer (MTF when modulated).
    Tf(Modulus),
    /// Gyrator (MGY when modulated).
    Gy(Modulus),
    /// 0-junction: common effort, flows sum to zero.
    Zero,
    /// 1-junction: common flow, efforts sum to zero.
    One,
    /// A switch (e.g. a contact that opens and closes), a two-port with the fixed causality of
    /// a unit transformer. Closed (`closed` signal > 0): `f₂ = f₁`, `e₁ = e₂`. Open: the side
    /// whose effort the switch computes sees Se(0) and the side whose flow it computes sees
    /// Sf(0). Its causality never changes, so one causal analysis serves both states; it is
    /// power continuous in both. This is the fixed-causality switch modelled as a modulated
    /// transformer with modulus 0 or 1 (Borutzky, *Bond Graph Methodology*, Springer 2010,
    /// ch. on switching devices).
    Switch { closed: SignalRef },
    /// A power port to an external component; its imposed variable is read from the external
    /// input vector `u`, the conjugate variable is an output.
    Port(PortCausality),
}

impl ElementKind {
    /// A constant scalar effort source.
    pub fn se(effort: f64) -> Self {
        ElementKind::Se(SourceValue::Constant(vec![effort]))
    }
    /// A constant scalar flow source.
    pub fn sf(flow: f64) -> Self {
        ElementKind::Sf(SourceValue::Constant(vec![flow]))
    }
    /// A scalar modulated effort source.
    pub fn mse(signal: SignalRef) -> Self {
        ElementKind::Se(SourceValue::Signals(vec![signal]))
    }
    /// A scalar modulated flow source.
    pub fn msf(signal: SignalRef) -> Self {
        ElementKind::Sf(SourceValue::Signals(vec![signal]))
    }
    /// A linear resistor `e = r f`.
    pub fn resistor(r: f64) -> Self {
        ElementKind::R(Law::linear(r))
    }
    /// A linear C with stiffness `k` (e = k q; an electrical capacitor has k = 1/C).
    pub fn spring(k: f64, q0: f64) -> Self {
        ElementKind::C {
            law: Law::linear(k),
            initial: vec![q0],
        }
    }
    /// A linear I with inertance `m` (f = p / m: mass, inertia, inductance).
    pub fn inertia(m: f64, p0: f64) -> Self {
        ElementKind::I {
            law: Law::linear(1.0 / m),
            initial: vec![p0],
        }
    }
    /// A transformer with scalar modulus `m`: `f₂ = m f₁`, `e₁ = m e₂`.
    pub fn tf(m: f64) -> Self {
        ElementKind::Tf(Modulus::Constant(m))
    }
    /// A gyrator with scalar modulus `r`: `e₂ = r f₁`, `e₁ = r f₂`.
    pub fn gy(r: f64) -> Self {
        ElementKind::Gy(Modulus::Constant(r))
    }

    /// The short bond-graph name of the kind: "Se", "MSe", "C", "MTF", "0", "Sw", ...
    pub fn label(&self) -> &'static str {
        match self {
            ElementKind::Se(SourceValue::Constant(_)) => "Se",
            ElementKind::Se(SourceValue::Signals(_)) => "MSe",
            ElementKind::Sf(SourceValue::Constant(_)) => "Sf",
            ElementKind::Sf(SourceValue::Signals(_)) => "MSf",
            ElementKind::C { .. } => "C",
            ElementKind::I { .. } => "I",
            ElementKind::R(_) => "R",
            ElementKind::Tf(m) if m.is_modulated() => "MTF",
            ElementKind::Tf(_) => "TF",
            ElementKind::Gy(m) if m.is_modulated() => "MGY",
            ElementKind::Gy(_) => "GY",
            ElementKind::Zero => "0",
            ElementKind::One => "1",
            ElementKind::Switch { .. } => "Sw",
            ElementKind::Port(_) => "Port",
        }
    }

    /// True for one-port elements (sources, storage, resistors, ports).
    pub fn is_one_port(&self) -> bool {
        !matches!(
            self,
            ElementKind::Tf(_)
                | ElementKind::Gy(_)
                | ElementKind::Switch { .. }
                | ElementKind::Zero
                | ElementKind::One
        )
    }

    /// True for the power-through two-ports TF, GY and the switch.
    pub fn is_two_port(&self) -> bool {
        matches!(
            self,
            ElementKind::Tf(_) | ElementKind::Gy(_) | ElementKind::Switch { .. }
        )
    }
}

/// A named element.
#[derive(Debug)]
pub struct Element {
    /// Unique name, used in every message about it.
    pub name: String,
    /// Kind and parameters.
    pub kind: ElementKind,
}

/// A bond: a power connection of dimension `dim` between two elements.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Bond {
    /// Unique name.
    pub name: String,
    /// The element the half-arrow leaves.
    pub from: ElementId,
    /// The element the half-arrow points at.
    pub to: ElementId,
    /// Number of components of its effort and flow (6 for twist/wrench bonds).
    pub dim: usize,
}

/// An immutable, validated bond graph.
#[derive(Debug)]
pub struct BondGraph {
    pub(crate) elements: Vec<Element>,
    pub(crate) bonds: Vec<Bond>,
    pub(crate) blocks: Vec<(String, Block)>,
    pub(crate) inputs: Vec<String>,
    /// Bonds of each element, in the order they were added.
    pub(crate) adjacency: Vec<Vec<BondId>>,
    /// Offset of each bond's components in the flat variable buffers.
    pub(crate) offset: Vec<usize>,
    /// Σ bond dimensions.
    pub(crate) n_vars: usize,
    /// Offset of each port's imposed variable in `u` (ports follow the named inputs).
    pub(crate) port_input: Vec<Option<usize>>,
    /// Size of `u`.
    pub(crate) n_inputs_total: usize,
}

impl BondGraph {
    /// All elements, indexed by [`ElementId`].
    pub fn elements(&self) -> &[Element] {
        &self.elements
    }
    /// All bonds, indexed by [`BondId`].
    pub fn bonds(&self) -> &[Bond] {
        &self.bonds
    }
    /// All signal blocks with their names, indexed by [`BlockId`].
    pub fn blocks(&self) -> &[(String, Block)] {
        &self.blocks
    }
    /// The named scalar external inputs, indexed by [`InputId`].
    pub fn inputs(&self) -> &[String] {
        &self.inputs
    }
    /// One element.
    pub fn element(&self, id: ElementId) -> &Element {
        &self.elements[id.0]
    }
    /// One bond.
    pub fn bond(&self, id: BondId) -> &Bond {
        &self.bonds[id.0]
    }
    /// The bonds attached to an element.
    pub fn bonds_of(&self, id: ElementId) -> &[BondId] {
        &self.adjacency[id.0]
    }
    /// Looks an element up by name.
    pub fn element_id(&self, name: &str) -> Option<ElementId> {
        self.elements
            .iter()
            .position(|e| e.name == name)
            .map(ElementId)
    }
    /// Looks a bond up by name.
    pub fn bond_id(&self, name: &str) -> Option<BondId> {
        self.bonds.iter().position(|b| b.name == name).map(BondId)
    }
    /// Looks a block up by name.
    pub fn block_id(&self, name: &str) -> Option<BlockId> {
        self.blocks.iter().position(|b| b.0 == name).map(BlockId)
    }
    /// Looks a named input up by name.
    pub fn input_id(&self, name: &str) -> Option<InputId> {
        self.inputs.iter().position(|b| b == name).map(InputId)
    }
    /// The size of the external input vector `u`: named scalar inputs first, then each port's
    /// imposed variable.
    pub fn n_inputs(&self) -> usize {
        self.n_inputs_total
    }
    /// Where a port's imposed variable sits in `u`.
    pub fn port_input_offset(&self, port: ElementId) -> Option<usize> {
        self.port_input.get(port.0).copied().flatten()
    }
    /// Where a named input sits in `u`.
    pub fn input_offset(&self, input: InputId) -> usize {
        input.0
    }
    /// +1 if the bond's half-arrow points into `element`, −1 if it leaves it.
    pub fn sign_into(&self, bond: BondId, element: ElementId) -> f64 {
        if self.bonds[bond.0].to == element {
            1.0
        } else {
            -1.0
        }
    }
    /// The element at the other end of `bond` from `element`.
    pub fn other_end(&self, bond: BondId, element: ElementId) -> ElementId {
        let b = &self.bonds[bond.0];
        if b.from == element { b.to } else { b.from }
    }
    /// A two-port's (port 1, port 2) bonds: the one pointing in, the one pointing out.
    pub fn two_port(&self, id: ElementId) -> (BondId, BondId) {
        let bonds = &self.adjacency[id.0];
        if self.bonds[bonds[0].0].to == id {
            (bonds[0], bonds[1])
        } else {
            (bonds[1], bonds[0])
        }
    }
    /// Offset of a bond's first component in the flat buffers.
    pub fn offset(&self, bond: BondId) -> usize {
        self.offset[bond.0]
    }
    /// Σ bond dimensions.
    pub fn n_vars(&self) -> usize {
        self.n_vars
    }
}
