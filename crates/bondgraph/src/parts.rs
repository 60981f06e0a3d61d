//! The independent parts of a bond graph: sets of elements and blocks that no bond and no
//! signal joins to the rest. A rover's drivetrain section holds one actuator per wheel and
//! steering joint in one graph; each actuator is a part, whose states' rates and whose ports'
//! efforts depend on its own states and port flows only, so the Jacobian of the state
//! equations is block-diagonal over the parts. A finite-difference Jacobian can then perturb
//! the k-th state of every part at once (Curtis, Powell & Reid 1974, *J. Inst. Maths Applics*
//! 13, "On the estimation of sparse Jacobian matrices": columns with disjoint rows share an
//! evaluation), which the linearly implicit drivetrain step (`roverdyn-drivetrain`) does.
//!
//! The partition is structural: a bond joins its two elements, a signal joins its reader (a
//! modulated source or two-port, a switch, a block) to what it reads (a bond's element, a
//! store, a block). Time, constants and the graph's external inputs join nothing.

use crate::graph::{ElementKind, Modulus, SourceValue};
use crate::ids::ElementId;
use crate::signal::SignalRef;
use crate::system::System;

/// The parts of a graph: for each carried state and each port element, its part.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Parts {
    /// Number of parts that hold a state or a port.
    pub count: usize,
    /// The part of each state `x[k]`, `k` below the energy accumulators.
    pub of_state: Vec<usize>,
    /// The part of each element (`usize::MAX` for an element in a part with no state or port).
    pub of_element: Vec<usize>,
}

/// Union-find with path halving.
fn root(parent: &mut [usize], mut a: usize) -> usize {
    while parent[a] != a {
        parent[a] = parent[parent[a]];
        a = parent[a];
    }
    a
}

fn join(parent: &mut [usize], a: usize, b: usize) {
    let (ra, rb) = (root(parent, a), root(parent, b));
    if ra != rb {
        parent[ra.max(rb)] = ra.min(rb);
    }
}

/// The signals an element reads.
fn element_signals(kind: &ElementKind) -> Vec<SignalRef> {
    match kind {
        ElementKind::Se(SourceValue::Signals(s)) | ElementKind::Sf(SourceValue::Signals(s)) => {
            s.clone()
        }
        ElementKind::Tf(Modulus::Signal(s)) | ElementKind::Gy(Modulus::Signal(s)) => vec![*s],
        ElementKind::Tf(Modulus::MatrixFn { inputs, .. })
        | ElementKind::Gy(Modulus::MatrixFn { inputs, .. }) => inputs.clone(),
        ElementKind::Switch { closed } => vec![*closed],
        _ => Vec::new(),
    }
}

impl System {
    /// The graph's independent parts (see the module documentation).
    pub fn parts(&self) -> Parts {
        let g = self.graph();
        let (ne, nb) = (g.elements().len(), g.blocks().len());
        // Nodes: the elements, then the blocks.
        let mut parent: Vec<usize> = (0..ne + nb).collect();
        for bond in g.bonds() {
            join(&mut parent, bond.from.0, bond.to.0);
        }
        let node_of = |s: SignalRef| match s {
            SignalRef::Effort { bond, .. } | SignalRef::Flow { bond, .. } => {
                Some(g.bond(bond).from.0)
            }
            SignalRef::State { element, .. } => Some(element.0),
            SignalRef::Block(k) => Some(ne + k.0),
            SignalRef::Time | SignalRef::Constant(_) | SignalRef::Input(_) => None,
        };
        for (e, el) in g.elements().iter().enumerate() {
            for s in element_signals(&el.kind) {
                if let Some(n) = node_of(s) {
                    join(&mut parent, e, n);
                }
            }
        }
        for (k, (_, b)) in g.blocks().iter().enumerate() {
            for s in b.all_inputs() {
                if let Some(n) = node_of(s) {
                    join(&mut parent, ne + k, n);
                }
            }
        }
        // Number the parts that carry a state or a port, in state order, then port order.
        let n_states = self.energy_accumulator_offset();
        let mut state_node = vec![0; n_states];
        for e in 0..ne {
            if let Some(off) = self.state_offset(ElementId(e)) {
                let dim = g.bond(g.bonds_of(ElementId(e))[0]).dim;
                state_node[off..off + dim].fill(e);
            }
        }
        for (k, (_, b)) in g.blocks().iter().enumerate() {
            let off = self.block_state_offset(crate::ids::BlockId(k));
            state_node[off..off + b.n_states()].fill(ne + k);
        }
        let mut number = vec![usize::MAX; ne + nb];
        let mut count = 0;
        let mut number_of = |node: usize, parent: &mut [usize]| {
            let r = root(parent, node);
            if number[r] == usize::MAX {
                number[r] = count;
                count += 1;
            }
            number[r]
        };
        let of_state: Vec<usize> = state_node
            .iter()
            .map(|&n| number_of(n, &mut parent))
            .collect();
        for (e, el) in g.elements().iter().enumerate() {
            if matches!(el.kind, ElementKind::Port(_)) {
                number_of(e, &mut parent);
            }
        }
        let of_element = (0..ne).map(|e| number[root(&mut parent, e)]).collect();
        Parts {
            count,
            of_state,
            of_element,
        }
    }
}

#[cfg(test)]
mod tests {
    use crate::drivetrain::actuator::{Load, add_drive_actuator};
    use crate::drivetrain::datasheet::{maxon_re40_148867, wheel_gearhead_156};
    use crate::{BondGraphBuilder, SignalRef, System};

    #[test]
    fn two_drive_actuators_are_two_parts_and_each_holds_its_own_states_and_port() {
        let mut b = BondGraphBuilder::new();
        let (m, g) = (maxon_re40_148867(), wheel_gearhead_156());
        let sp = SignalRef::Constant(2.0);
        let a = add_drive_actuator(&mut b, "a", &m, &g, sp, 2.0, 200.0, Load::JointPort).unwrap();
        let c = add_drive_actuator(&mut b, "c", &m, &g, sp, 2.0, 200.0, Load::JointPort).unwrap();
        let sys = System::new(b.build().unwrap()).unwrap();
        let parts = sys.parts();
        assert_eq!(parts.count, 2);
        // Flux linkage, rotor momentum, shaft twist and the PI integral of each actuator.
        for (act, part) in [(&a, 0), (&c, 1)] {
            let states: Vec<usize> = (0..parts.of_state.len())
                .filter(|&k| parts.of_state[k] == part)
                .collect();
            assert_eq!(states.len(), 4, "part {part}: {states:?}");
            let flux = sys.state_offset(act.motor.inductance).unwrap();
            assert!(states.contains(&flux));
            assert_eq!(parts.of_element[act.port.unwrap().0], part);
        }
    }
}
