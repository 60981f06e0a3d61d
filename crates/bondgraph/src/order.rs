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
use crate::graph::{BondGraph, ElementKind};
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

type NodeOf = fn(BondId) -> usize;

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
    let nb = g.bonds().len();
    let n = g.n_vars();
    let mut eqs: Vec<Option<Equation>> = vec![None; 2 * nb + g.blocks().len()];
    let e_off = |b: BondId| g.offset(b);
    let f_off = |b: BondId| n + g.offset(b);
    for (i, el) in g.elements().iter().enumerate() {
        let id = ElementId(i);
        let bonds = g.bonds_of(id);
        let mut put = |node: usize, op: Option<Op>, deps: Vec<usize>| {
            eqs[node] = Some(Equation {
                op,
                deps,
                producer: Producer::Element(i),
            });
        };
        match &el.kind {
            ElementKind::Se(v) | ElementKind::Sf(v) => {
                let b = bonds[0];
                let mut deps = Vec::new();
                if let crate::graph::SourceValue::Signals(sigs) = v {
                    sigs.iter().for_each(|s| signal_deps(g, s, &mut deps));
                }
                if matches!(el.kind, ElementKind::Se(_)) {
                    put(
                        effort_node(b),
                        Some(Op::SourceEffort {
                            elem: i,
                            dst: e_off(b),
                        }),
                        deps,
                    );
                } else {
                    put(
                        flow_node(b),
                        Some(Op::SourceFlow {
                            elem: i,
                            dst: f_off(b),
                        }),
                        deps,
                    );
                }
            }
            ElementKind::Port(_) => {
                let b = bonds[0];
                let input = g.port_input_offset(id).unwrap_or(0);
                let len = g.bond(b).dim;
                if c.effort_into(b, id) {
                    put(
                        flow_node(b),
                        Some(Op::PortInput {
                            dst: f_off(b),
                            input,
                            len,
                        }),
                        vec![],
                    );
                } else {
                    put(
                        effort_node(b),
                        Some(Op::PortInput {
                            dst: e_off(b),
                            input,
                            len,
                        }),
                        vec![],
                    );
                }
            }
            ElementKind::C { .. } => {
                let b = bonds[0];
                if c.effort_into(b, id) {
                    put(flow_node(b), None, vec![effort_node(b)]);
                } else {
                    put(
                        effort_node(b),
                        Some(Op::CEffort {
                            elem: i,
                            dst: e_off(b),
                        }),
                        vec![],
                    );
                }
            }
            ElementKind::I { .. } => {
                let b = bonds[0];
                if c.effort_into(b, id) {
                    let sign = g.sign_into(b, id);
                    put(
                        flow_node(b),
                        Some(Op::IFlow {
                            elem: i,
                            dst: f_off(b),
                            sign,
                        }),
                        vec![],
                    );
                } else {
                    put(effort_node(b), None, vec![flow_node(b)]);
                }
            }
            ElementKind::R(_) => {
                let b = bonds[0];
                let sign = g.sign_into(b, id);
                if c.effort_into(b, id) {
                    let op = Op::RFlow {
                        elem: i,
                        dst: f_off(b),
                        src: e_off(b),
                        sign,
                    };
                    put(flow_node(b), Some(op), vec![effort_node(b)]);
                } else {
                    let op = Op::REffort {
                        elem: i,
                        dst: e_off(b),
                        src: f_off(b),
                        sign,
                    };
                    put(effort_node(b), Some(op), vec![flow_node(b)]);
                }
            }
            ElementKind::Zero | ElementKind::One => {
                let zero = matches!(el.kind, ElementKind::Zero);
                // The strong bond brings the common variable in.
                let strong = bonds
                    .iter()
                    .copied()
                    .find(|b| c.effort_into(*b, id) == zero);
                let Some(s) = strong else { continue };
                let len = g.bond(s).dim;
                let (common, balance): (NodeOf, NodeOf) = if zero {
                    (effort_node, flow_node)
                } else {
                    (flow_node, effort_node)
                };
                let (c_off, b_off): (&dyn Fn(BondId) -> usize, &dyn Fn(BondId) -> usize) = if zero {
                    (&e_off, &f_off)
                } else {
                    (&f_off, &e_off)
                };
                let s_s = g.sign_into(s, id);
                let mut terms = Vec::new();
                let mut deps = Vec::new();
                for &b in bonds.iter().filter(|b| **b != s) {
                    put(
                        common(b),
                        Some(Op::Copy {
                            dst: c_off(b),
                            src: c_off(s),
                            len,
                        }),
                        vec![common(s)],
                    );
                    // Σ s_i x_i = 0  ⇒  x_s = −s_s Σ_{i≠s} s_i x_i  (s_s = ±1).
                    terms.push((b_off(b), -s_s * g.sign_into(b, id)));
                    deps.push(balance(b));
                }
                put(
                    balance(s),
                    Some(Op::Sum {
                        dst: b_off(s),
                        len,
                        terms,
                    }),
                    deps,
                );
            }
            ElementKind::Tf(_) | ElementKind::Gy(_) | ElementKind::Switch { .. } => {
                let (b1, b2) = g.two_port(id);
                let mut mod_deps = Vec::new();
                match &el.kind {
                    ElementKind::Tf(m) | ElementKind::Gy(m) => match m {
                        crate::graph::Modulus::Signal(s) => signal_deps(g, s, &mut mod_deps),
                        crate::graph::Modulus::MatrixFn { inputs, .. } => {
                            inputs.iter().for_each(|s| signal_deps(g, s, &mut mod_deps))
                        }
                        _ => {}
                    },
                    ElementKind::Switch { closed } => signal_deps(g, closed, &mut mod_deps),
                    _ => {}
                }
                let with = |mut d: Vec<usize>| {
                    d.extend_from_slice(&mod_deps);
                    d
                };
                let gy = matches!(el.kind, ElementKind::Gy(_));
                // "Forward" causality: the element receives the flow of port 1.
                let forward = !c.effort_into(b1, id);
                use TwoPortMode::*;
                let (out1, out2) = match (gy, forward) {
                    // TF: f₂ = M f₁, e₁ = Mᵀ e₂.
                    (false, true) => (
                        (
                            effort_node(b1),
                            e_off(b1),
                            e_off(b2),
                            effort_node(b2),
                            Transpose,
                        ),
                        (flow_node(b2), f_off(b2), f_off(b1), flow_node(b1), Forward),
                    ),
                    // TF inverse: e₂ = M⁻ᵀ e₁, f₁ = M⁻¹ f₂.
                    (false, false) => (
                        (flow_node(b1), f_off(b1), f_off(b2), flow_node(b2), Inverse),
                        (
                            effort_node(b2),
                            e_off(b2),
                            e_off(b1),
                            effort_node(b1),
                            InverseTranspose,
                        ),
                    ),
                    // GY: e₂ = G f₁, e₁ = Gᵀ f₂.
                    (true, true) => (
                        (
                            effort_node(b1),
                            e_off(b1),
                            f_off(b2),
                            flow_node(b2),
                            Transpose,
                        ),
                        (
                            effort_node(b2),
                            e_off(b2),
                            f_off(b1),
                            flow_node(b1),
                            Forward,
                        ),
                    ),
                    // GY inverse: f₂ = G⁻ᵀ e₁, f₁ = G⁻¹ e₂.
                    (true, false) => (
                        (
                            flow_node(b1),
                            f_off(b1),
                            e_off(b2),
                            effort_node(b2),
                            Inverse,
                        ),
                        (
                            flow_node(b2),
                            f_off(b2),
                            e_off(b1),
                            effort_node(b1),
                            InverseTranspose,
                        ),
                    ),
                };
                for (node, dst, src, dep, mode) in [out1, out2] {
                    let op = Op::TwoPort {
                        elem: i,
                        dst,
                        src,
                        mode,
                    };
                    put(node, Some(op), with(vec![dep]));
                }
            }
        }
    }
    for (k, (_, block)) in g.blocks().iter().enumerate() {
        let mut deps = Vec::new();
        block
            .inputs()
            .iter()
            .for_each(|s| signal_deps(g, s, &mut deps));
        eqs[block_node(g, k)] = Some(Equation {
            op: Some(Op::Block { block: k }),
            deps,
            producer: Producer::Block(k),
        });
    }
    eqs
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
