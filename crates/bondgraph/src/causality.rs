//! Sequential causality assignment procedure (SCAP), Karnopp, Margolis & Rosenberg,
//! *System Dynamics: Modeling and Simulation of Mechatronic Systems* (5th ed. 2012), §5.2:
//!
//! 1. Each source (and each external port) gets its required causality, propagated through
//!    junctions, transformers and gyrators as far as it goes.
//! 2. Each storage element still free gets integral causality (C: effort out; I: flow out),
//!    propagated. A storage element forced the other way is in derivative causality.
//! 3. Each resistor still free gets an arbitrary causality (resistance form, `e = Φ(f)`),
//!    propagated; the choice is recorded (it signals a possible algebraic loop).
//! 4. Any bond still free (between junctions or two-ports) gets an arbitrary causality, recorded.
//!
//! The causal stroke of a bond sits at the end whose element *receives* the effort (and
//! computes the flow). The junction rules: at a 0-junction exactly one bond brings the effort
//! in (stroke at the junction); at a 1-junction exactly one bond brings the flow in (stroke at
//! the far end); a TF or switch passes the stroke through (one stroke at it, one away); a GY
//! turns it (both at it or both away). Violations are causal conflicts. Algebraic loops are
//! found exactly afterwards, as cycles of the computation graph ([`crate::order`]).

use crate::causal_report::{
    ArbitraryChoice, CausalConflict, CausalReport, DerivativeCausality, ScapStep,
};
use crate::graph::{BondGraph, ElementKind, PortCausality};
use crate::ids::{BondId, ElementId};
use std::collections::VecDeque;

/// Runs SCAP on a graph and searches the result for algebraic loops.
pub fn assign(g: &BondGraph) -> CausalReport {
    let mut s = Scap::new(g);
    // Step 1: sources and ports.
    for (i, e) in g.elements().iter().enumerate() {
        let id = ElementId(i);
        let b = match g.bonds_of(id).first() {
            Some(b) => *b,
            None => continue,
        };
        let at = match e.kind {
            ElementKind::Se(_) | ElementKind::Port(PortCausality::EffortIn) => g.other_end(b, id),
            ElementKind::Sf(_) | ElementKind::Port(PortCausality::FlowIn) => id,
            _ => continue,
        };
        if !s.set(b, at) {
            let other = g.element(g.other_end(b, id));
            s.conflict(
                id,
                vec![b],
                format!(
                    "its required causality is opposite to the one {} '{}' already imposes \
                     on their bond (both try to set the same variable)",
                    other.kind.label(),
                    other.name
                ),
            );
        }
        s.propagate();
    }
    // Step 2: storage in integral causality where still possible.
    for (i, e) in g.elements().iter().enumerate() {
        let id = ElementId(i);
        let b = g.bonds_of(id)[0];
        let at = match e.kind {
            ElementKind::C { .. } => g.other_end(b, id),
            ElementKind::I { .. } => id,
            _ => continue,
        };
        if s.stroke[b.0].is_none() {
            s.set(b, at);
            s.propagate();
        }
    }
    // Step 3: resistors, arbitrarily in resistance causality (flow in, effort out).
    for (i, e) in g.elements().iter().enumerate() {
        let id = ElementId(i);
        if let ElementKind::R(_) = e.kind {
            let b = g.bonds_of(id)[0];
            if s.stroke[b.0].is_none() {
                s.set(b, g.other_end(b, id));
                s.arbitrary.push(ArbitraryChoice {
                    bond: b,
                    element: id,
                    step: ScapStep::Resistor,
                });
                s.propagate();
            }
        }
    }
    // Step 4: whatever is left.
    for (i, b) in g.bonds().iter().enumerate() {
        if s.stroke[i].is_none() {
            s.set(BondId(i), b.to);
            s.arbitrary.push(ArbitraryChoice {
                bond: BondId(i),
                element: b.to,
                step: ScapStep::Remaining,
            });
            s.propagate();
        }
    }
    // Final pass: every junction and two-port rule must hold.
    for i in 0..g.elements().len() {
        s.check(ElementId(i));
    }
    let stroke_at: Vec<ElementId> = s
        .stroke
        .iter()
        .zip(g.bonds())
        .map(|(st, b)| st.unwrap_or(b.to))
        .collect();
    let derivative = derivative_elements(g, &stroke_at);
    let mut report = CausalReport {
        stroke_at,
        arbitrary: s.arbitrary,
        derivative,
        conflicts: s.conflicts,
        algebraic_loops: Vec::new(),
    };
    if report.conflicts.is_empty() {
        report.algebraic_loops = crate::order::algebraic_loops(g, &report);
    }
    report
}

fn derivative_elements(g: &BondGraph, stroke_at: &[ElementId]) -> Vec<DerivativeCausality> {
    let mut out = Vec::new();
    for (i, e) in g.elements().iter().enumerate() {
        let id = ElementId(i);
        let b = match g.bonds_of(id).first() {
            Some(b) => *b,
            None => continue,
        };
        let derivative = match e.kind {
            ElementKind::C { .. } => stroke_at[b.0] == id,
            ElementKind::I { .. } => stroke_at[b.0] != id,
            _ => false,
        };
        if derivative {
            out.push(DerivativeCausality {
                element: id,
                bond: b,
            });
        }
    }
    out
}

/// The state of the procedure: strokes so far, a work queue of elements whose rule may now
/// propagate, and what has been recorded.
struct Scap<'a> {
    g: &'a BondGraph,
    stroke: Vec<Option<ElementId>>,
    queue: VecDeque<ElementId>,
    arbitrary: Vec<ArbitraryChoice>,
    conflicts: Vec<CausalConflict>,
    in_conflict: Vec<bool>,
}

impl<'a> Scap<'a> {
    fn new(g: &'a BondGraph) -> Self {
        Scap {
            g,
            stroke: vec![None; g.bonds().len()],
            queue: VecDeque::new(),
            arbitrary: Vec::new(),
            conflicts: Vec::new(),
            in_conflict: vec![false; g.elements().len()],
        }
    }

    /// Puts the stroke of `b` at `at`; false if it was already at the other end.
    fn set(&mut self, b: BondId, at: ElementId) -> bool {
        match self.stroke[b.0] {
            Some(x) => x == at,
            None => {
                self.stroke[b.0] = Some(at);
                let bond = self.g.bond(b);
                self.queue.push_back(bond.from);
                self.queue.push_back(bond.to);
                true
            }
        }
    }

    fn conflict(&mut self, element: ElementId, bonds: Vec<BondId>, reason: String) {
        if !self.in_conflict[element.0] {
            self.in_conflict[element.0] = true;
            self.conflicts.push(CausalConflict {
                element,
                bonds,
                reason,
            });
        }
    }

    fn propagate(&mut self) {
        while let Some(e) = self.queue.pop_front() {
            self.apply_rule(e, false);
        }
    }

    fn check(&mut self, e: ElementId) {
        self.apply_rule(e, true);
    }

    /// Applies the causal rule of a junction or two-port: forces what it determines, records a
    /// conflict if it is violated. With `final_check`, an incomplete junction is a conflict too.
    fn apply_rule(&mut self, e: ElementId, final_check: bool) {
        let g = self.g;
        let bonds = g.bonds_of(e).to_vec();
        match g.element(e).kind {
            ElementKind::Zero => self.junction(e, &bonds, true, final_check),
            ElementKind::One => self.junction(e, &bonds, false, final_check),
            ElementKind::Tf(_) | ElementKind::Switch { .. } => self.two_port(e, false),
            ElementKind::Gy(_) => self.two_port(e, true),
            _ => {}
        }
    }

    /// A 0-junction needs exactly one bond with its stroke at the junction (`zero`), a
    /// 1-junction exactly one bond with its stroke away from it.
    fn junction(&mut self, e: ElementId, bonds: &[BondId], zero: bool, final_check: bool) {
        let is_strong = |s: &Scap, b: &BondId| match s.stroke[b.0] {
            Some(at) => (at == e) == zero,
            None => false,
        };
        let strong: Vec<BondId> = bonds
            .iter()
            .filter(|b| is_strong(self, b))
            .copied()
            .collect();
        let free: Vec<BondId> = bonds
            .iter()
            .filter(|b| self.stroke[b.0].is_none())
            .copied()
            .collect();
        let what = if zero { "effort" } else { "flow" };
        if strong.len() > 1 {
            self.conflict(
                e,
                strong,
                format!("its {what} is imposed by more than one bond"),
            );
        } else if strong.len() == 1 {
            for b in free {
                // Weak bonds: 0-junction gives the effort out, 1-junction gives the flow out.
                let at = if zero { self.g.other_end(b, e) } else { e };
                self.set(b, at);
            }
        } else if free.len() == 1 {
            let b = free[0];
            let at = if zero { e } else { self.g.other_end(b, e) };
            self.set(b, at);
        } else if free.is_empty() || final_check {
            self.conflict(e, bonds.to_vec(), format!("no bond imposes its {what}"));
        }
    }

    /// TF and switch: exactly one stroke at the element. GY (`turn`): both or neither.
    fn two_port(&mut self, e: ElementId, turn: bool) {
        let (b1, b2) = self.g.two_port(e);
        let at_e = |s: &Scap, b: BondId| s.stroke[b.0].map(|x| x == e);
        let want = |first_at_e: bool| if turn { first_at_e } else { !first_at_e };
        match (at_e(self, b1), at_e(self, b2)) {
            (Some(a), None) => {
                let at = if want(a) { e } else { self.g.other_end(b2, e) };
                self.set(b2, at);
            }
            (None, Some(c)) => {
                let at = if want(c) { e } else { self.g.other_end(b1, e) };
                self.set(b1, at);
            }
            (Some(a), Some(c)) if c != want(a) => {
                let reason = if turn {
                    "a gyrator needs both strokes at it or both away from it"
                } else {
                    "a transformer passes causality through: one stroke at it, one away"
                };
                self.conflict(e, vec![b1, b2], reason.into());
            }
            _ => {}
        }
    }
}
