//! The computation order of a causal bond graph.
//!
//! Causality makes every bond variable the output of exactly one element: the effort of a bond
//! is computed at the end without the stroke, its flow at the stroke end. Each such
//! computation is an [`Op`] with the variables and signals it reads as dependencies. Sorting
//! this graph topologically (Tarjan's strongly-connected components, which also emits the
//! components dependencies-first) gives the evaluation order; a component with more than one
//! node, or a node that reads itself, is an algebraic loop (Karnopp, Margolis & Rosenberg
//! 2012, §5.3; Borutzky 2010, §5.4 on algebraic loops).

use crate::causal_report::{AlgebraicLoop, CausalReport};
use crate::graph::{BondGraph, ElementKind, Modulus, SourceValue};
use crate::ids::{BondId, ElementId};
use crate::signal::SignalRef;

/// How a two-port maps its input variable `x` to its output `y`, with modulus `M`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum TwoPortMode {
    /// `y = M x`.
    Forward,
    /// `y = Mᵀ x`.
    Transpose,
    /// `y = M⁻ᵀ x`.
    InverseTranspose,
    /// `y = M⁻¹ x`.
    Inverse,
}

/// One computation. Offsets index the flat variable buffer (efforts first, then flows).
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Op {
    /// An Se's (or MSe's) effort.
    SourceEffort { elem: usize, dst: usize },
    /// An Sf's (or MSf's) flow.
    SourceFlow { elem: usize, dst: usize },
    /// A port's imposed variable, copied from `u`.
    PortInput {
        dst: usize,
        input: usize,
        len: usize,
    },
    /// A C in integral causality: `e = Φ(q)`.
    CEffort { elem: usize, dst: usize },
    /// An I in integral causality: `f = s Φ(p)` (s = orientation sign).
    IFlow { elem: usize, dst: usize, sign: f64 },
    /// An R in resistance causality: `e = Φ(s f)`.
    REffort {
        elem: usize,
        dst: usize,
        src: usize,
        sign: f64,
    },
    /// An R in conductance causality: `f = s Φ⁻¹(e)`.
    RFlow {
        elem: usize,
        dst: usize,
        src: usize,
        sign: f64,
    },
    /// A junction's common variable: `dst = src`.
    Copy { dst: usize, src: usize, len: usize },
    /// A junction's balance: `dst = Σ weight · src`.
    Sum {
        dst: usize,
        len: usize,
        terms: Vec<(usize, f64)>,
    },
    /// A TF, GY or switch output.
    TwoPort {
        elem: usize,
        dst: usize,
        src: usize,
        mode: TwoPortMode,
    },
    /// A signal block's output.
    Block { block: usize },
}

/// Who computes a node.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Producer {
    Element(usize),
    Block(usize),
}

/// A computation with its dependencies (node indices). `op` is `None` for a storage element
/// in derivative causality, which explicit state equations cannot evaluate.
#[derive(Debug, Clone)]
pub(crate) struct Equation {
    pub op: Option<Op>,
    pub deps: Vec<usize>,
    pub producer: Producer,
}

/// The node of a bond's effort, flow, or a block output.
fn effort_node(b: BondId) -> usize {
    2 * b.0
}
fn flow_node(b: BondId) -> usize {
    2 * b.0 + 1
}
fn block_node(g: &BondGraph, k: usize) -> usize {
    2 * g.bonds().len() + k
}

fn signal_deps(g: &BondGraph, s: &SignalRef, deps: &mut Vec<usize>) {
    match *s {
        SignalRef::Effort { bond, .. } => deps.push(effort_node(bond)),
        SignalRef::Flow { bond, .. } => deps.push(flow_node(bond)),
        SignalRef::Block(k) => deps.push(block_node(g, k.0)),
        _ => {}
    }
}

/// Builds every node's equation from the causality. Nodes no element produces (which a
/// conflict-free causality never leaves) stay `None`.
pub(crate) fn equations(g: &BondGraph, c: &CausalReport) -> Vec<Option<Equation>> {
    let mut eqs = Equations {
        g,
        c,
        eqs: vec![None; 2 * g.bonds().len() + g.blocks().len()],
    };
    for i in 0..g.elements().len() {
        eqs.element(i);
    }
    for k in 0..g.blocks().len() {
        eqs.block(k);
    }
    eqs.eqs
}

/// A bond variable: its effort or its flow.
#[derive(Clone, Copy)]
enum Var {
    Effort,
    Flow,
}

impl Var {
    fn node(self, b: BondId) -> usize {
        match self {
            Var::Effort => effort_node(b),
            Var::Flow => flow_node(b),
        }
    }
}

/// The equations of a graph while they are built, one slot per node.
struct Equations<'a> {
    g: &'a BondGraph,
    c: &'a CausalReport,
    eqs: Vec<Option<Equation>>,
}

impl Equations<'_> {
    /// Where a bond variable sits in the flat buffer: efforts first, then flows.
    fn off(&self, var: Var, b: BondId) -> usize {
        match var {
            Var::Effort => self.g.offset(b),
            Var::Flow => self.g.n_vars() + self.g.offset(b),
        }
    }

    fn put(&mut self, elem: usize, node: usize, op: Option<Op>, deps: Vec<usize>) {
        self.eqs[node] = Some(Equation {
            op,
            deps,
            producer: Producer::Element(elem),
        });
    }

    /// The equations an element produces, by its kind.
    fn element(&mut self, i: usize) {
        let g = self.g;
        let id = ElementId(i);
        match &g.element(id).kind {
            ElementKind::Se(v) => self.source(i, v, Var::Effort),
            ElementKind::Sf(v) => self.source(i, v, Var::Flow),
            ElementKind::Port(_) => self.port(i),
            ElementKind::C { .. } => self.capacitor(i),
            ElementKind::I { .. } => self.inertia(i),
            ElementKind::R(_) => self.resistor(i),
            ElementKind::Zero => self.junction(i, Var::Effort),
            ElementKind::One => self.junction(i, Var::Flow),
            ElementKind::Tf(_) | ElementKind::Gy(_) | ElementKind::Switch { .. } => {
                self.two_port(i)
            }
        }
    }

    /// A source gives its variable, reading its signals if it is modulated.
    fn source(&mut self, i: usize, value: &SourceValue, var: Var) {
        let g = self.g;
        let b = g.bonds_of(ElementId(i))[0];
        let mut deps = Vec::new();
        if let SourceValue::Signals(sigs) = value {
            sigs.iter().for_each(|s| signal_deps(g, s, &mut deps));
        }
        let dst = self.off(var, b);
        let op = match var {
            Var::Effort => Op::SourceEffort { elem: i, dst },
            Var::Flow => Op::SourceFlow { elem: i, dst },
        };
        self.put(i, var.node(b), Some(op), deps);
    }

    /// A port copies its imposed variable from `u`: the flow if the stroke is at the port,
    /// the effort otherwise.
    fn port(&mut self, i: usize) {
        let g = self.g;
        let id = ElementId(i);
        let b = g.bonds_of(id)[0];
        let input = g.port_input_offset(id).unwrap_or(0);
        let len = g.bond(b).dim;
        let var = if self.c.effort_into(b, id) {
            Var::Flow
        } else {
            Var::Effort
        };
        let dst = self.off(var, b);
        self.put(
            i,
            var.node(b),
            Some(Op::PortInput { dst, input, len }),
            vec![],
        );
    }

    /// A C in integral causality gives its effort `e = Φ(q)`; in derivative causality it
    /// would need its flow from the effort, which explicit equations cannot give.
    fn capacitor(&mut self, i: usize) {
        let id = ElementId(i);
        let b = self.g.bonds_of(id)[0];
        if self.c.effort_into(b, id) {
            self.put(i, flow_node(b), None, vec![effort_node(b)]);
        } else {
            let dst = self.off(Var::Effort, b);
            self.put(
                i,
                effort_node(b),
                Some(Op::CEffort { elem: i, dst }),
                vec![],
            );
        }
    }

    /// An I in integral causality gives its flow `f = Φ(p)`; in derivative causality it would
    /// need its effort from the flow.
    fn inertia(&mut self, i: usize) {
        let id = ElementId(i);
        let b = self.g.bonds_of(id)[0];
        if self.c.effort_into(b, id) {
            let sign = self.g.sign_into(b, id);
            let dst = self.off(Var::Flow, b);
            self.put(
                i,
                flow_node(b),
                Some(Op::IFlow { elem: i, dst, sign }),
                vec![],
            );
        } else {
            self.put(i, effort_node(b), None, vec![flow_node(b)]);
        }
    }

    /// An R in conductance causality (effort in) gives its flow, otherwise its effort.
    fn resistor(&mut self, i: usize) {
        let id = ElementId(i);
        let b = self.g.bonds_of(id)[0];
        let sign = self.g.sign_into(b, id);
        let (e, f) = (self.off(Var::Effort, b), self.off(Var::Flow, b));
        if self.c.effort_into(b, id) {
            let op = Op::RFlow {
                elem: i,
                dst: f,
                src: e,
                sign,
            };
            self.put(i, flow_node(b), Some(op), vec![effort_node(b)]);
        } else {
            let op = Op::REffort {
                elem: i,
                dst: e,
                src: f,
                sign,
            };
            self.put(i, effort_node(b), Some(op), vec![flow_node(b)]);
        }
    }

    /// A junction with `common` the variable its bonds share (the effort at a 0, the flow at a
    /// 1): the strong bond brings it in and every other bond copies it; the strong bond's
    /// other variable balances the rest.
    fn junction(&mut self, i: usize, common: Var) {
        let (g, c) = (self.g, self.c);
        let id = ElementId(i);
        let bonds = g.bonds_of(id);
        let zero = matches!(common, Var::Effort);
        let strong = bonds
            .iter()
            .copied()
            .find(|b| c.effort_into(*b, id) == zero);
        let Some(s) = strong else { return };
        let balance = if zero { Var::Flow } else { Var::Effort };
        let len = g.bond(s).dim;
        let s_s = g.sign_into(s, id);
        let mut terms = Vec::new();
        let mut deps = Vec::new();
        for &b in bonds.iter().filter(|b| **b != s) {
            let copy = Op::Copy {
                dst: self.off(common, b),
                src: self.off(common, s),
                len,
            };
            self.put(i, common.node(b), Some(copy), vec![common.node(s)]);
            // Σ s_i x_i = 0  ⇒  x_s = −s_s Σ_{i≠s} s_i x_i  (s_s = ±1).
            terms.push((self.off(balance, b), -s_s * g.sign_into(b, id)));
            deps.push(balance.node(b));
        }
        let dst = self.off(balance, s);
        self.put(i, balance.node(s), Some(Op::Sum { dst, len, terms }), deps);
    }

    /// A TF, GY or switch gives one variable at each port, from the other port's conjugate
    /// variable and the signals of its modulus.
    fn two_port(&mut self, i: usize) {
        let g = self.g;
        let id = ElementId(i);
        let kind = &g.element(id).kind;
        let (b1, b2) = g.two_port(id);
        let mod_deps = modulus_deps(g, kind);
        let gy = matches!(kind, ElementKind::Gy(_));
        // "Forward" causality: the element receives the flow of port 1.
        let forward = !self.c.effort_into(b1, id);
        for (out, port, from, mode) in two_port_outputs(gy, forward, b1, b2) {
            let op = Op::TwoPort {
                elem: i,
                dst: self.off(out, port),
                src: self.off(from, other(port, b1, b2)),
                mode,
            };
            let mut deps = vec![from.node(other(port, b1, b2))];
            deps.extend_from_slice(&mod_deps);
            self.put(i, out.node(port), Some(op), deps);
        }
    }

    /// A block's output, from the signals it reads.
    fn block(&mut self, k: usize) {
        let g = self.g;
        let mut deps = Vec::new();
        g.blocks()[k]
            .1
            .inputs()
            .iter()
            .for_each(|s| signal_deps(g, s, &mut deps));
        self.eqs[block_node(g, k)] = Some(Equation {
            op: Some(Op::Block { block: k }),
            deps,
            producer: Producer::Block(k),
        });
    }
}

/// The bond at the other port of a two-port.
fn other(port: BondId, b1: BondId, b2: BondId) -> BondId {
    if port == b1 { b2 } else { b1 }
}

/// The nodes a two-port's modulus (or a switch's state) reads.
fn modulus_deps(g: &BondGraph, kind: &ElementKind) -> Vec<usize> {
    let mut deps = Vec::new();
    match kind {
        ElementKind::Tf(m) | ElementKind::Gy(m) => match m {
            Modulus::Signal(s) => signal_deps(g, s, &mut deps),
            Modulus::MatrixFn { inputs, .. } => {
                inputs.iter().for_each(|s| signal_deps(g, s, &mut deps))
            }
            _ => {}
        },
        ElementKind::Switch { closed } => signal_deps(g, closed, &mut deps),
        _ => {}
    }
    deps
}

/// A two-port's two outputs as (output variable, its port, the input variable read at the
/// other port, mode), port 1 first.
fn two_port_outputs(
    gy: bool,
    forward: bool,
    b1: BondId,
    b2: BondId,
) -> [(Var, BondId, Var, TwoPortMode); 2] {
    use TwoPortMode::*;
    use Var::{Effort, Flow};
    match (gy, forward) {
        // TF: f₂ = M f₁, e₁ = Mᵀ e₂.
        (false, true) => [(Effort, b1, Effort, Transpose), (Flow, b2, Flow, Forward)],
        // TF inverse: e₂ = M⁻ᵀ e₁, f₁ = M⁻¹ f₂.
        (false, false) => [
            (Flow, b1, Flow, Inverse),
            (Effort, b2, Effort, InverseTranspose),
        ],
        // GY: e₂ = G f₁, e₁ = Gᵀ f₂.
        (true, true) => [(Effort, b1, Flow, Transpose), (Effort, b2, Flow, Forward)],
        // GY inverse: f₂ = G⁻ᵀ e₁, f₁ = G⁻¹ e₂.
        (true, false) => [
            (Flow, b1, Effort, Inverse),
            (Flow, b2, Effort, InverseTranspose),
        ],
    }
}

/// Tarjan's algorithm over the dependency graph. Returns the nodes in evaluation order
/// (dependencies first) and the strongly-connected components that are algebraic loops.
pub(crate) fn sort(eqs: &[Option<Equation>]) -> (Vec<usize>, Vec<Vec<usize>>) {
    struct T<'a> {
        eqs: &'a [Option<Equation>],
        index: Vec<Option<usize>>,
        low: Vec<usize>,
        on_stack: Vec<bool>,
        stack: Vec<usize>,
        next: usize,
        order: Vec<usize>,
        loops: Vec<Vec<usize>>,
    }
    fn visit(t: &mut T, v: usize) {
        t.index[v] = Some(t.next);
        t.low[v] = t.next;
        t.next += 1;
        t.stack.push(v);
        t.on_stack[v] = true;
        let deps = t.eqs[v]
            .as_ref()
            .map(|e| e.deps.clone())
            .unwrap_or_default();
        for w in deps {
            match t.index[w] {
                None => {
                    visit(t, w);
                    t.low[v] = t.low[v].min(t.low[w]);
                }
                Some(iw) if t.on_stack[w] => t.low[v] = t.low[v].min(iw),
                _ => {}
            }
        }
        if Some(t.low[v]) == t.index[v] {
            let mut comp = Vec::new();
            while let Some(w) = t.stack.pop() {
                t.on_stack[w] = false;
                comp.push(w);
                if w == v {
                    break;
                }
            }
            let self_loop = t.eqs[v].as_ref().is_some_and(|e| e.deps.contains(&v));
            if comp.len() > 1 || self_loop {
                comp.sort_unstable();
                t.loops.push(comp.clone());
            }
            t.order.extend(comp);
        }
    }
    let n = eqs.len();
    let mut t = T {
        eqs,
        index: vec![None; n],
        low: vec![0; n],
        on_stack: vec![false; n],
        stack: Vec::new(),
        next: 0,
        order: Vec::with_capacity(n),
        loops: Vec::new(),
    };
    for (v, eq) in eqs.iter().enumerate() {
        if t.index[v].is_none() && eq.is_some() {
            visit(&mut t, v);
        }
    }
    (t.order, t.loops)
}

/// The algebraic loops of a causal graph, naming bonds and elements.
pub(crate) fn algebraic_loops(g: &BondGraph, c: &CausalReport) -> Vec<AlgebraicLoop> {
    let eqs = equations(g, c);
    let (_, loops) = sort(&eqs);
    let nb = g.bonds().len();
    loops
        .into_iter()
        .map(|comp| {
            let mut bonds: Vec<BondId> = comp
                .iter()
                .filter(|v| **v < 2 * nb)
                .map(|v| BondId(v / 2))
                .collect();
            bonds.dedup();
            let mut elements: Vec<ElementId> = comp
                .iter()
                .filter_map(|v| match eqs[*v].as_ref().map(|e| e.producer) {
                    Some(Producer::Element(i)) => Some(ElementId(i)),
                    _ => None,
                })
                .collect();
            elements.sort_unstable();
            elements.dedup();
            let blocks = comp
                .iter()
                .filter_map(|v| match eqs[*v].as_ref().map(|e| e.producer) {
                    Some(Producer::Block(k)) => Some(crate::ids::BlockId(k)),
                    _ => None,
                })
                .collect();
            AlgebraicLoop {
                bonds,
                elements,
                blocks,
            }
        })
        .collect()
}
