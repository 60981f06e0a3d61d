//! What causal analysis finds: the causal stroke of every bond, the arbitrary choices SCAP made,
//! and the problems that stop a graph from giving explicit state equations (conflicts,
//! derivative causality, algebraic loops).

use crate::graph::{BondGraph, ElementKind};
use crate::ids::{BlockId, BondId, ElementId};

/// The SCAP step in which an arbitrary choice was made.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ScapStep {
    /// Step 3: a resistor's causality.
    Resistor,
    /// Step 4: a bond between junctions or two-ports.
    Remaining,
}

/// A causality choice the procedure had to make arbitrarily.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ArbitraryChoice {
    /// The bond whose stroke was chosen.
    pub bond: BondId,
    /// The element the choice was made for.
    pub element: ElementId,
    /// The step.
    pub step: ScapStep,
}

/// A storage element left in derivative causality.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct DerivativeCausality {
    /// The C or I.
    pub element: ElementId,
    /// Its bond.
    pub bond: BondId,
}

/// A causal conflict: an element whose causal rule cannot be met.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct CausalConflict {
    /// The element whose rule is violated.
    pub element: ElementId,
    /// The bonds involved.
    pub bonds: Vec<BondId>,
    /// What is wrong.
    pub reason: String,
}

/// An algebraic loop: computations that depend on each other with no state in between.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct AlgebraicLoop {
    /// The bonds whose variables are in the loop.
    pub bonds: Vec<BondId>,
    /// The elements whose equations are in the loop.
    pub elements: Vec<ElementId>,
    /// The signal blocks in the loop.
    pub blocks: Vec<BlockId>,
}

/// The result of causal analysis.
#[derive(Debug, Clone, PartialEq)]
pub struct CausalReport {
    /// For each bond, the element at the stroke end (it receives the effort).
    pub stroke_at: Vec<ElementId>,
    /// Arbitrary choices made in steps 3 and 4.
    pub arbitrary: Vec<ArbitraryChoice>,
    /// Storage elements in derivative causality.
    pub derivative: Vec<DerivativeCausality>,
    /// Causal conflicts.
    pub conflicts: Vec<CausalConflict>,
    /// Algebraic loops (searched only when there is no conflict).
    pub algebraic_loops: Vec<AlgebraicLoop>,
}

impl CausalReport {
    /// True if `element` receives the effort of `bond` (the stroke is at its end).
    pub fn effort_into(&self, bond: BondId, element: ElementId) -> bool {
        self.stroke_at[bond.0] == element
    }

    /// True if the graph yields explicit state equations: no conflict, no derivative
    /// causality, no algebraic loop.
    pub fn is_simulable(&self) -> bool {
        self.conflicts.is_empty() && self.derivative.is_empty() && self.algebraic_loops.is_empty()
    }

    /// One sentence per problem, naming bonds and elements.
    pub fn problems(&self, g: &BondGraph) -> Vec<String> {
        let en = |e: ElementId| {
            let el = g.element(e);
            format!("{} '{}'", el.kind.label(), el.name)
        };
        let bn = |b: &BondId| format!("'{}'", g.bond(*b).name);
        let mut out = Vec::new();
        for c in &self.conflicts {
            let bonds: Vec<String> = c.bonds.iter().map(bn).collect();
            out.push(format!(
                "causal conflict at {}: {} (bonds {})",
                en(c.element),
                c.reason,
                bonds.join(", ")
            ));
        }
        for d in &self.derivative {
            out.push(format!(
                "derivative causality: {} on bond {} has its {} imposed by the rest of the graph \
                 (it depends on other storage; add a compliance or merge the storage elements)",
                en(d.element),
                bn(&d.bond),
                if matches!(g.element(d.element).kind, ElementKind::C { .. }) {
                    "effort"
                } else {
                    "flow"
                }
            ));
        }
        for l in &self.algebraic_loops {
            let bonds: Vec<String> = l.bonds.iter().map(bn).collect();
            let mut elements: Vec<String> = l.elements.iter().map(|e| en(*e)).collect();
            elements.extend(
                l.blocks
                    .iter()
                    .map(|k| format!("block '{}'", g.blocks()[k.0].0)),
            );
            out.push(format!(
                "algebraic loop through bonds {} and elements {} (not solved; add a storage \
                 element or merge the resistors)",
                bonds.join(", "),
                elements.join(", ")
            ));
        }
        out
    }
}
