//! Causality assignment on textbook graphs (Karnopp, Margolis & Rosenberg 2012, ch. 5):
//! integral causality everywhere, derivative causality, an algebraic loop, and conflicts,
//! each reported as such with the bonds and elements named.

use roverdyn_bondgraph::causal_report::ScapStep;
use roverdyn_bondgraph::causality;
use roverdyn_bondgraph::{BondGraphBuilder, ElementKind, PortCausality, System, SystemError};

#[test]
fn two_inertias_through_a_gear_give_derivative_causality() {
    // Se → 1_a (I₁) → TF → 1_b (I₂): the gear ties the flows, so only one inertia is
    // independent (KMR 2012, §5.2, dependent inertias).
    let mut b = BondGraphBuilder::new();
    let se = b.add("torque", ElementKind::se(1.0));
    let ja = b.add("ja", ElementKind::One);
    let i1 = b.add("J1", ElementKind::inertia(1.0, 0.0));
    let tf = b.add("gear", ElementKind::tf(0.1));
    let jb = b.add("jb", ElementKind::One);
    let i2 = b.add("J2", ElementKind::inertia(5.0, 0.0));
    b.bond(se, ja);
    b.bond(ja, i1);
    b.bond(ja, tf);
    b.bond(tf, jb);
    let b_i2 = b.bond(jb, i2);
    let g = b.build().unwrap();
    let r = causality::assign(&g);
    assert!(r.conflicts.is_empty());
    assert_eq!(r.derivative.len(), 1);
    assert_eq!(r.derivative[0].element, i2);
    assert_eq!(r.derivative[0].bond, b_i2);
    let problems = r.problems(&g).join("\n");
    assert!(
        problems.contains("derivative causality: I 'J2' on bond 'b4'"),
        "{problems}"
    );
    match System::new(g) {
        Err(SystemError::NotCausal { problems }) => {
            assert!(problems[0].contains("J2"), "{problems:?}")
        }
        other => panic!("expected NotCausal, got {other:?}"),
    }
}

#[test]
fn resistive_ladder_has_an_algebraic_loop() {
    // Se → 1_a (R1) → 0_b (R2) → 1_c (R3, C): after the source and the capacitor, R1's
    // causality is a free choice, and the ladder's resistors then depend on each other.
    let mut b = BondGraphBuilder::new();
    let se = b.add("V", ElementKind::se(10.0));
    let ja = b.add("ja", ElementKind::One);
    let r1 = b.add("R1", ElementKind::resistor(1.0));
    let zb = b.add("zb", ElementKind::Zero);
    let r2 = b.add("R2", ElementKind::resistor(2.0));
    let jc = b.add("jc", ElementKind::One);
    let r3 = b.add("R3", ElementKind::resistor(3.0));
    let c = b.add("C", ElementKind::spring(1.0, 0.0));
    b.bond(se, ja);
    b.bond(ja, r1);
    b.bond(ja, zb);
    b.bond(zb, r2);
    b.bond(zb, jc);
    b.bond(jc, r3);
    b.bond(jc, c);
    let g = b.build().unwrap();
    let r = causality::assign(&g);
    assert!(r.conflicts.is_empty() && r.derivative.is_empty());
    assert_eq!(r.arbitrary.len(), 1);
    assert_eq!(r.arbitrary[0].element, r1);
    assert_eq!(r.arbitrary[0].step, ScapStep::Resistor);
    assert_eq!(r.algebraic_loops.len(), 1);
    let lp = &r.algebraic_loops[0];
    for e in [r1, r2, r3] {
        assert!(lp.elements.contains(&e), "{lp:?}");
    }
    let msg = System::new(g).unwrap_err().to_string();
    assert!(
        msg.contains("algebraic loop") && msg.contains("R 'R1'"),
        "{msg}"
    );
}

#[test]
fn rlc_needs_no_arbitrary_choice() {
    let mut b = BondGraphBuilder::new();
    let se = b.add("V", ElementKind::se(1.0));
    let j = b.add("j", ElementKind::One);
    let r = b.add("R", ElementKind::resistor(1.0));
    let l = b.add("L", ElementKind::inertia(1.0, 0.0));
    let c = b.add("C", ElementKind::spring(1.0, 0.0));
    for e in [r, l, c] {
        b.bond(j, e);
    }
    b.bond(se, j);
    let g = b.build().unwrap();
    let rep = causality::assign(&g);
    assert!(rep.is_simulable() && rep.arbitrary.is_empty());
    // The I takes the effort (stroke at I), the C gives it (stroke away from C).
    let bonds = g.bonds_of(l);
    assert!(rep.effort_into(bonds[0], l));
    assert!(!rep.effort_into(g.bonds_of(c)[0], c));
}

#[test]
fn two_effort_sources_on_a_zero_junction_conflict() {
    let mut b = BondGraphBuilder::new();
    let s1 = b.add("battery_a", ElementKind::se(12.0));
    let s2 = b.add("battery_b", ElementKind::se(11.0));
    let z = b.add("bus", ElementKind::Zero);
    let r = b.add("load", ElementKind::resistor(1.0));
    b.bond(s1, z);
    b.bond(s2, z);
    b.bond(z, r);
    let g = b.build().unwrap();
    let rep = causality::assign(&g);
    assert_eq!(rep.conflicts.len(), 1);
    let msg = rep.problems(&g).join("\n");
    assert!(
        msg.contains("causal conflict at Se 'battery_b'")
            && msg.contains("0 'bus' already imposes"),
        "{msg}"
    );
}

#[test]
fn flow_port_against_a_flow_source_conflicts() {
    // A joint port that imposes q̇ and a flow source on the same 1-junction.
    let mut b = BondGraphBuilder::new();
    let p = b.add("joint", ElementKind::Port(PortCausality::FlowIn));
    let sf = b.add("belt", ElementKind::sf(1.0));
    let j = b.add("j", ElementKind::One);
    b.bond(p, j);
    b.bond(sf, j);
    let g = b.build().unwrap();
    let rep = causality::assign(&g);
    assert!(!rep.conflicts.is_empty());
    let msg = rep.problems(&g).join("\n");
    assert!(
        msg.contains("causal conflict at Sf 'belt'") && msg.contains("1 'j' already imposes"),
        "{msg}"
    );
}
