//! Explicit state equations ẋ = f(x, u, t) of a causal bond graph.
//!
//! State vector layout (`x`, length [`System::nx`]):
//! 1. the energy variables of the storage elements in element order: q of each C, p of each
//!    I, each of its bond's dimension;
//! 2. the states of the signal blocks (controller integrators, filters) in block order;
//! 3. two energy accumulators: E_supplied = ∫ P_supplied dt and E_dissipated = ∫ P_dissipated dt.
//!    They start at 0 and make the energy audit `H(x) − H(x₀) − (E_supplied − E_dissipated)`
//!    a measure of the integration error alone.
//!
//! External inputs (`u`, length [`BondGraph::n_inputs`]): the named scalar inputs, then each
//! port's imposed variable ([`BondGraph::port_input_offset`]).
//!
//! Each evaluation runs the sorted computations ([`crate::order`]), so afterwards the
//! [`Workspace`] holds every bond's effort and flow, and the supplied, dissipated and stored
//! power. The junction structure is power continuous, so P_stored = P_supplied − P_dissipated
//! holds at every evaluation up to rounding.

use crate::causal_report::CausalReport;
use crate::causality;
use crate::error::{EvalError, SystemError};
use crate::graph::{BondGraph, ElementKind, Modulus, SourceValue};
use crate::ids::{BlockId, BondId, ElementId};
use crate::law::{mat_t_vec, mat_vec};
use crate::order::{self, Op, TwoPortMode};
use crate::signal::SignalRef;
use nalgebra::DMatrix;

/// A C or I with its state slot.
#[derive(Debug, Clone)]
struct Storage {
    elem: usize,
    bond: BondId,
    off: usize,
    dim: usize,
    sign: f64,
    is_c: bool,
}

/// A one-port whose power is accounted for: (element, bond, sign of the bond into it).
type Accounted = (usize, BondId, f64);

/// A bond graph with its causality and computation order: the immutable model.
#[derive(Debug)]
pub struct System {
    graph: BondGraph,
    report: CausalReport,
    ops: Vec<Op>,
    storage: Vec<Storage>,
    resistors: Vec<Accounted>,
    suppliers: Vec<Accounted>,
    state_offset: Vec<Option<usize>>,
    block_offset: Vec<usize>,
    energy_acc: usize,
    nx: usize,
    /// Inverse of a constant matrix modulus, for two-ports in inverse causality.
    inverse_modulus: Vec<Option<DMatrix<f64>>>,
    /// Index into `Workspace::mats` of each closure-modulated two-port.
    matrix_slot: Vec<Option<usize>>,
}

/// Scratch buffers and the results of the last evaluation.
#[derive(Debug, Clone)]
pub struct Workspace {
    /// Efforts of all bonds, then flows, each at its bond's offset.
    vars: Vec<f64>,
    blocks: Vec<f64>,
    tmp_in: Vec<f64>,
    tmp_out: Vec<f64>,
    sig_in: Vec<f64>,
    mats: Vec<DMatrix<f64>>,
    /// Power delivered into the graph by sources and ports [W].
    pub power_supplied: f64,
    /// Power dissipated by resistors [W], positive when dissipating.
    pub power_dissipated: f64,
    /// Power into the storage elements, dH/dt [W].
    pub power_stored: f64,
}

/// The terms of the energy balance between two states.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EnergyAudit {
    /// H(x) − H(x₀) [J].
    pub stored_change: f64,
    /// ∫ P_supplied dt [J].
    pub supplied: f64,
    /// ∫ P_dissipated dt [J].
    pub dissipated: f64,
    /// stored_change − (supplied − dissipated) [J]: zero up to integration error.
    pub residual: f64,
}

impl System {
    /// Runs causal analysis and builds the state equations. Fails, naming bonds and elements,
    /// on causal conflicts, derivative causality or algebraic loops, and on causalities that
    /// need a law or modulus inverse that does not exist.
    pub fn new(graph: BondGraph) -> Result<System, SystemError> {
        let report = causality::assign(&graph);
        if !report.is_simulable() {
            return Err(SystemError::NotCausal {
                problems: report.problems(&graph),
            });
        }
        let eqs = order::equations(&graph, &report);
        let (sorted, _) = order::sort(&eqs);
        let ops: Vec<Op> = sorted
            .iter()
            .filter_map(|v| eqs[*v].as_ref().and_then(|e| e.op.clone()))
            .collect();
        let mut inverse_modulus = vec![None; graph.elements().len()];
        let mut matrix_slot = vec![None; graph.elements().len()];
        let mut n_mats = 0;
        for op in &ops {
            check_op(&graph, op, &mut inverse_modulus)?;
        }
        for (i, e) in graph.elements().iter().enumerate() {
            if let ElementKind::Tf(Modulus::MatrixFn { .. })
            | ElementKind::Gy(Modulus::MatrixFn { .. }) = e.kind
            {
                matrix_slot[i] = Some(n_mats);
                n_mats += 1;
            }
        }
        let mut storage = Vec::new();
        let mut resistors = Vec::new();
        let mut suppliers = Vec::new();
        let mut state_offset = vec![None; graph.elements().len()];
        let mut nx = 0;
        for (i, e) in graph.elements().iter().enumerate() {
            let id = ElementId(i);
            let Some(&bond) = graph.bonds_of(id).first() else {
                continue;
            };
            let sign = graph.sign_into(bond, id);
            let dim = graph.bond(bond).dim;
            match e.kind {
                ElementKind::C { .. } | ElementKind::I { .. } => {
                    state_offset[i] = Some(nx);
                    storage.push(Storage {
                        elem: i,
                        bond,
                        off: nx,
                        dim,
                        sign,
                        is_c: matches!(e.kind, ElementKind::C { .. }),
                    });
                    nx += dim;
                }
                ElementKind::R(_) => resistors.push((i, bond, sign)),
                ElementKind::Se(_) | ElementKind::Sf(_) | ElementKind::Port(_) => {
                    suppliers.push((i, bond, sign))
                }
                _ => {}
            }
        }
        let mut block_offset = Vec::with_capacity(graph.blocks().len());
        for (_, b) in graph.blocks() {
            block_offset.push(nx);
            nx += b.n_states();
        }
        let energy_acc = nx;
        nx += 2;
        Ok(System {
            graph,
            report,
            ops,
            storage,
            resistors,
            suppliers,
            state_offset,
            block_offset,
            energy_acc,
            nx,
            inverse_modulus,
            matrix_slot,
        })
    }

    /// The bond graph.
    pub fn graph(&self) -> &BondGraph {
        &self.graph
    }
    /// The causal analysis.
    pub fn report(&self) -> &CausalReport {
        &self.report
    }
    /// The length of the state vector.
    pub fn nx(&self) -> usize {
        self.nx
    }
    /// The length of the input vector.
    pub fn nu(&self) -> usize {
        self.graph.n_inputs()
    }
    /// Where a C's or I's energy state sits in `x`.
    pub fn state_offset(&self, element: ElementId) -> Option<usize> {
        self.state_offset.get(element.0).copied().flatten()
    }
    /// Where a block's states start in `x`.
    pub fn block_state_offset(&self, block: BlockId) -> usize {
        self.block_offset[block.0]
    }
    /// Index of E_supplied in `x`; E_dissipated follows it.
    pub fn energy_accumulator_offset(&self) -> usize {
        self.energy_acc
    }

    /// A workspace sized for this system.
    pub fn workspace(&self) -> Workspace {
        let max_dim = self.graph.bonds().iter().map(|b| b.dim).max().unwrap_or(1);
        let mats = self
            .graph
            .elements()
            .iter()
            .filter_map(|e| match &e.kind {
                ElementKind::Tf(Modulus::MatrixFn { rows, cols, .. })
                | ElementKind::Gy(Modulus::MatrixFn { rows, cols, .. }) => {
                    Some(DMatrix::zeros(*rows, *cols))
                }
                _ => None,
            })
            .collect();
        let max_inputs = self
            .graph
            .elements()
            .iter()
            .filter_map(|e| match &e.kind {
                ElementKind::Tf(Modulus::MatrixFn { inputs, .. })
                | ElementKind::Gy(Modulus::MatrixFn { inputs, .. }) => Some(inputs.len()),
                _ => None,
            })
            .max()
            .unwrap_or(0);
        Workspace {
            vars: vec![0.0; 2 * self.graph.n_vars()],
            blocks: vec![0.0; self.graph.blocks().len()],
            tmp_in: vec![0.0; max_dim],
            tmp_out: vec![0.0; max_dim],
            sig_in: vec![0.0; max_inputs],
            mats,
            power_supplied: 0.0,
            power_dissipated: 0.0,
            power_stored: 0.0,
        }
    }

    /// The initial state: the elements' initial q and p, the blocks' initial states, and zero
    /// accumulated energies.
    pub fn initial_state(&self) -> Vec<f64> {
        let mut x = vec![0.0; self.nx];
        for s in &self.storage {
            if let ElementKind::C { initial, .. } | ElementKind::I { initial, .. } =
                &self.graph.elements()[s.elem].kind
            {
                x[s.off..s.off + s.dim].copy_from_slice(initial);
            }
        }
        for (k, (_, b)) in self.graph.blocks().iter().enumerate() {
            let off = self.block_offset[k];
            b.initial_states(&mut x[off..off + b.n_states()]);
        }
        x
    }

    /// Total stored energy H(x) = Σ E_C(q) + Σ E_I(p) [J].
    pub fn stored_energy(&self, x: &[f64]) -> f64 {
        self.storage
            .iter()
            .map(|s| match &self.graph.elements()[s.elem].kind {
                ElementKind::C { law, .. } | ElementKind::I { law, .. } => {
                    law.energy(&x[s.off..s.off + s.dim]).unwrap_or(0.0)
                }
                _ => 0.0,
            })
            .sum()
    }

    /// The energy balance between an initial state `x0` and a later state `x` of the same run.
    pub fn energy_audit(&self, x0: &[f64], x: &[f64]) -> EnergyAudit {
        let a = self.energy_acc;
        let stored_change = self.stored_energy(x) - self.stored_energy(x0);
        let supplied = x[a] - x0[a];
        let dissipated = x[a + 1] - x0[a + 1];
        EnergyAudit {
            stored_change,
            supplied,
            dissipated,
            residual: stored_change - (supplied - dissipated),
        }
    }

    /// A bond's effort after the last evaluation.
    pub fn effort<'a>(&self, ws: &'a Workspace, bond: BondId) -> &'a [f64] {
        let o = self.graph.offset(bond);
        &ws.vars[o..o + self.graph.bond(bond).dim]
    }
    /// A bond's flow after the last evaluation.
    pub fn flow<'a>(&self, ws: &'a Workspace, bond: BondId) -> &'a [f64] {
        let o = self.graph.n_vars() + self.graph.offset(bond);
        &ws.vars[o..o + self.graph.bond(bond).dim]
    }
    /// A bond's power eᵀf along its half-arrow [W].
    pub fn power(&self, ws: &Workspace, bond: BondId) -> f64 {
        dot(self.effort(ws, bond), self.flow(ws, bond))
    }
    /// The power flowing into a one-port element (into a port: the power the external
    /// component delivers is minus this) [W].
    pub fn power_into(&self, ws: &Workspace, element: ElementId) -> f64 {
        let b = self.graph.bonds_of(element)[0];
        self.graph.sign_into(b, element) * self.power(ws, b)
    }
    /// The output of a signal block after the last evaluation.
    pub fn block_output(&self, ws: &Workspace, block: BlockId) -> f64 {
        ws.blocks[block.0]
    }

    /// For each junction and two-port, the net power into it (Σ over its bonds, signed by
    /// orientation). Power continuity makes each zero up to rounding.
    pub fn power_residuals(&self, ws: &Workspace) -> Vec<(ElementId, f64)> {
        let g = &self.graph;
        g.elements()
            .iter()
            .enumerate()
            .filter(|(_, e)| !e.kind.is_one_port())
            .map(|(i, _)| {
                let id = ElementId(i);
                let p = g
                    .bonds_of(id)
                    .iter()
                    .map(|b| g.sign_into(*b, id) * self.power(ws, *b))
                    .sum();
                (id, p)
            })
            .collect()
    }

    /// Evaluates the state equations: fills `dx` with ẋ and `ws` with every bond variable and
    /// the power flows. Returns an error instead of non-finite values.
    pub fn rates(
        &self,
        t: f64,
        x: &[f64],
        u: &[f64],
        ws: &mut Workspace,
        dx: &mut [f64],
    ) -> Result<(), EvalError> {
        for (what, found, expected) in [
            ("state vector x", x.len(), self.nx),
            ("input vector u", u.len(), self.nu()),
            ("rate vector dx", dx.len(), self.nx),
        ] {
            if found != expected {
                return Err(EvalError::Length {
                    what,
                    found,
                    expected,
                });
            }
        }
        for op in &self.ops {
            self.run(op, t, x, u, ws);
        }
        self.state_rates(t, x, u, ws, dx);
        self.health(t, ws, dx)
    }

    fn signal(&self, s: SignalRef, t: f64, x: &[f64], u: &[f64], ws: &Workspace) -> f64 {
        let g = &self.graph;
        match s {
            SignalRef::Time => t,
            SignalRef::Constant(v) => v,
            SignalRef::Input(i) => u[i.0],
            SignalRef::Effort { bond, component } => ws.vars[g.offset(bond) + component],
            SignalRef::Flow { bond, component } => ws.vars[g.n_vars() + g.offset(bond) + component],
            SignalRef::State { element, component } => {
                x[self.state_offset[element.0].unwrap_or(0) + component]
            }
            SignalRef::Block(k) => ws.blocks[k.0],
        }
    }

    /// Executes one computation.
    fn run(&self, op: &Op, t: f64, x: &[f64], u: &[f64], ws: &mut Workspace) {
        let els = self.graph.elements();
        match op {
            Op::SourceEffort { elem, dst } | Op::SourceFlow { elem, dst } => {
                if let ElementKind::Se(v) | ElementKind::Sf(v) = &els[*elem].kind {
                    match v {
                        SourceValue::Constant(c) => {
                            ws.vars[*dst..*dst + c.len()].copy_from_slice(c)
                        }
                        SourceValue::Signals(sigs) => {
                            for (k, s) in sigs.iter().enumerate() {
                                let val = self.signal(*s, t, x, u, ws);
                                ws.vars[dst + k] = val;
                            }
                        }
                    }
                }
            }
            Op::PortInput { dst, input, len } => {
                ws.vars[*dst..dst + len].copy_from_slice(&u[*input..input + len]);
            }
            Op::CEffort { elem, dst } => {
                if let ElementKind::C { law, initial } = &els[*elem].kind {
                    let off = self.state_offset[*elem].unwrap_or(0);
                    let n = initial.len();
                    law.eval(&x[off..off + n], &mut ws.vars[*dst..dst + n]);
                }
            }
            Op::IFlow { elem, dst, sign } => {
                if let ElementKind::I { law, initial } = &els[*elem].kind {
                    let off = self.state_offset[*elem].unwrap_or(0);
                    let n = initial.len();
                    law.eval(&x[off..off + n], &mut ws.vars[*dst..dst + n]);
                    ws.vars[*dst..dst + n].iter_mut().for_each(|v| *v *= sign);
                }
            }
            Op::REffort {
                elem,
                dst,
                src,
                sign,
            } => {
                if let ElementKind::R(law) = &els[*elem].kind {
                    let n = self
                        .graph
                        .bond(self.graph.bonds_of(ElementId(*elem))[0])
                        .dim;
                    for k in 0..n {
                        ws.tmp_in[k] = sign * ws.vars[src + k];
                    }
                    law.eval(&ws.tmp_in[..n], &mut ws.vars[*dst..dst + n]);
                }
            }
            Op::RFlow {
                elem,
                dst,
                src,
                sign,
            } => {
                if let ElementKind::R(law) = &els[*elem].kind {
                    let n = self
                        .graph
                        .bond(self.graph.bonds_of(ElementId(*elem))[0])
                        .dim;
                    ws.tmp_in[..n].copy_from_slice(&ws.vars[*src..src + n]);
                    law.eval_inverse(&ws.tmp_in[..n], &mut ws.tmp_out[..n]);
                    for k in 0..n {
                        ws.vars[dst + k] = sign * ws.tmp_out[k];
                    }
                }
            }
            Op::Copy { dst, src, len } => {
                for k in 0..*len {
                    ws.vars[dst + k] = ws.vars[src + k];
                }
            }
            Op::Sum { dst, len, terms } => {
                for k in 0..*len {
                    ws.vars[dst + k] = terms.iter().map(|(s, w)| w * ws.vars[s + k]).sum();
                }
            }
            Op::TwoPort {
                elem,
                dst,
                src,
                mode,
            } => self.two_port(*elem, *dst, *src, *mode, t, x, u, ws),
            Op::Block { block } => {
                let (_, b) = &self.graph.blocks()[*block];
                let off = self.block_offset[*block];
                let z = &x[off..off + b.n_states()];
                let out = {
                    let ws_ref: &Workspace = ws;
                    let sig = |s: SignalRef| self.signal(s, t, x, u, ws_ref);
                    b.output(t, z, &sig)
                };
                ws.blocks[*block] = out;
            }
        }
    }

    /// A TF, GY or switch output `y = M x` (or transpose/inverse as the causality demands).
    #[allow(clippy::too_many_arguments)]
    fn two_port(
        &self,
        elem: usize,
        dst: usize,
        src: usize,
        mode: TwoPortMode,
        t: f64,
        x: &[f64],
        u: &[f64],
        ws: &mut Workspace,
    ) {
        let g = &self.graph;
        let id = ElementId(elem);
        let (b1, b2) = g.two_port(id);
        let (n1, n2) = (g.bond(b1).dim, g.bond(b2).dim);
        let inverse = matches!(mode, TwoPortMode::Inverse | TwoPortMode::InverseTranspose);
        // Input and output lengths of y = M x (M is n2 × n1).
        let (n_in, n_out) = match mode {
            TwoPortMode::Forward | TwoPortMode::InverseTranspose => (n1, n2),
            TwoPortMode::Transpose | TwoPortMode::Inverse => (n2, n1),
        };
        let scalar = match &g.element(id).kind {
            ElementKind::Switch { closed } => Some(if self.signal(*closed, t, x, u, ws) > 0.0 {
                1.0
            } else {
                0.0
            }),
            ElementKind::Tf(Modulus::Constant(m)) | ElementKind::Gy(Modulus::Constant(m)) => {
                Some(if inverse { 1.0 / m } else { *m })
            }
            ElementKind::Tf(Modulus::Signal(s)) | ElementKind::Gy(Modulus::Signal(s)) => {
                let m = self.signal(*s, t, x, u, ws);
                Some(if inverse { 1.0 / m } else { m })
            }
            _ => None,
        };
        if let Some(m) = scalar {
            for k in 0..n_out {
                ws.vars[dst + k] = m * ws.vars[src + k];
            }
            return;
        }
        ws.tmp_in[..n_in].copy_from_slice(&ws.vars[src..src + n_in]);
        let matrix: &DMatrix<f64> = match &g.element(id).kind {
            ElementKind::Tf(Modulus::Matrix(m)) | ElementKind::Gy(Modulus::Matrix(m)) => {
                if inverse {
                    match &self.inverse_modulus[elem] {
                        Some(mi) => mi,
                        None => return,
                    }
                } else {
                    m
                }
            }
            ElementKind::Tf(Modulus::MatrixFn { inputs, f, .. })
            | ElementKind::Gy(Modulus::MatrixFn { inputs, f, .. }) => {
                for (k, s) in inputs.iter().enumerate() {
                    ws.sig_in[k] = self.signal(*s, t, x, u, ws);
                }
                let slot = self.matrix_slot[elem].unwrap_or(0);
                f(&ws.sig_in[..inputs.len()], &mut ws.mats[slot]);
                &ws.mats[slot]
            }
            _ => return,
        };
        match mode {
            TwoPortMode::Forward | TwoPortMode::Inverse => {
                mat_vec(matrix, &ws.tmp_in[..n_in], &mut ws.tmp_out[..n_out])
            }
            TwoPortMode::Transpose | TwoPortMode::InverseTranspose => {
                mat_t_vec(matrix, &ws.tmp_in[..n_in], &mut ws.tmp_out[..n_out])
            }
        }
        ws.vars[dst..dst + n_out].copy_from_slice(&ws.tmp_out[..n_out]);
    }

    /// ẋ of the storage elements, the blocks and the energy accumulators, and the power flows.
    fn state_rates(&self, t: f64, x: &[f64], u: &[f64], ws: &mut Workspace, dx: &mut [f64]) {
        let mut stored = 0.0;
        for s in &self.storage {
            let e = self.effort(ws, s.bond);
            let f = self.flow(ws, s.bond);
            for k in 0..s.dim {
                // C: q̇ = f into C; I: ṗ = e (KMR 2012, §4.1).
                dx[s.off + k] = if s.is_c { s.sign * f[k] } else { e[k] };
                stored += s.sign * e[k] * f[k];
            }
        }
        for (k, (_, b)) in self.graph.blocks().iter().enumerate() {
            let off = self.block_offset[k];
            let n = b.n_states();
            let ws_ref: &Workspace = ws;
            let sig = |s: SignalRef| self.signal(s, t, x, u, ws_ref);
            b.state_rates(&x[off..off + n], &sig, &mut dx[off..off + n]);
        }
        let supplied: f64 = self
            .suppliers
            .iter()
            .map(|(_, b, s)| -s * self.power(ws, *b))
            .sum();
        let dissipated: f64 = self
            .resistors
            .iter()
            .map(|(_, b, s)| s * self.power(ws, *b))
            .sum();
        dx[self.energy_acc] = supplied;
        dx[self.energy_acc + 1] = dissipated;
        ws.power_supplied = supplied;
        ws.power_dissipated = dissipated;
        ws.power_stored = stored;
    }

    /// Health check at the stage boundary: no non-finite value leaves an evaluation.
    fn health(&self, t: f64, ws: &Workspace, dx: &[f64]) -> Result<(), EvalError> {
        let n = self.graph.n_vars();
        if let Some(i) = ws.vars.iter().position(|v| !v.is_finite()) {
            let (variable, off) = if i < n {
                ("effort", i)
            } else {
                ("flow", i - n)
            };
            let bond = self
                .graph
                .bonds()
                .iter()
                .enumerate()
                .rev()
                .find(|(k, _)| self.graph.offset(BondId(*k)) <= off)
                .map(|(_, b)| b.name.clone())
                .unwrap_or_default();
            return Err(EvalError::NonFinite { bond, variable, t });
        }
        if let Some(index) = dx.iter().position(|v| !v.is_finite()) {
            return Err(EvalError::NonFiniteRate { index, t });
        }
        Ok(())
    }
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// Rejects causalities the element's law or modulus cannot serve; precomputes inverses.
fn check_op(
    g: &BondGraph,
    op: &Op,
    inverse_modulus: &mut [Option<DMatrix<f64>>],
) -> Result<(), SystemError> {
    let fail = |elem: usize, reason: &str| {
        let e = &g.elements()[elem];
        Err(SystemError::Unsupported {
            element: e.name.clone(),
            kind: e.kind.label(),
            reason: reason.to_string(),
        })
    };
    match op {
        Op::RFlow { elem, .. } => {
            if let ElementKind::R(law) = &g.elements()[*elem].kind
                && !law.has_inverse()
            {
                return fail(
                    *elem,
                    "its causality is conductance (effort in, flow out) but its law has no inverse",
                );
            }
        }
        Op::TwoPort {
            elem,
            mode: TwoPortMode::Inverse | TwoPortMode::InverseTranspose,
            ..
        } => match &g.elements()[*elem].kind {
            ElementKind::Tf(Modulus::Constant(m)) | ElementKind::Gy(Modulus::Constant(m))
                if *m == 0.0 =>
            {
                return fail(
                    *elem,
                    "modulus 0 cannot be inverted, which its causality needs",
                );
            }
            ElementKind::Tf(Modulus::Matrix(m)) | ElementKind::Gy(Modulus::Matrix(m)) => {
                match m.clone().try_inverse() {
                    Some(mi) if m.is_square() => inverse_modulus[*elem] = Some(mi),
                    _ => {
                        return fail(
                            *elem,
                            "its causality needs the inverse of its matrix modulus, which is not square and invertible",
                        );
                    }
                }
            }
            ElementKind::Tf(Modulus::MatrixFn { .. })
            | ElementKind::Gy(Modulus::MatrixFn { .. }) => {
                return fail(
                    *elem,
                    "a closure-modulated matrix must be used in forward causality (flow in at port 1 for a TF)",
                );
            }
            _ => {}
        },
        _ => {}
    }
    Ok(())
}
