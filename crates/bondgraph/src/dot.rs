//! Graphviz DOT drawing of a bond graph with its causality.
//!
//! Conventions (Graphviz arrow grammar, graphviz.org/doc/info/arrows.html):
//! - Each element is a plain-text node `KIND: name`; junctions are drawn as `0` or `1` with
//!   their name in a tooltip. Signal blocks are boxes, joined by dashed arrows to the elements
//!   and blocks they drive.
//! - A bond is an edge from `from` to `to`. Its half-arrow is `lvee` (the left half of an open
//!   arrowhead) at `to`: the direction of positive power.
//! - The causal stroke is a `tee` at the end where the effort enters: at the head it is drawn
//!   as `arrowhead=teelvee` (the stroke against the node, the half-arrow behind it); at the
//!   tail as `arrowtail=tee`.
//! - The edge label is the bond name, with `[n]` for vector bonds.
//! - Storage in derivative causality and elements in a causal conflict are drawn in red;
//!   bonds in an algebraic loop are dashed and orange.

use crate::causal_report::CausalReport;
use crate::graph::{BondGraph, ElementKind, Modulus, SourceValue};
use crate::ids::BondId;
use crate::signal::SignalRef;
use std::fmt::Write;

fn quote(s: &str) -> String {
    s.replace('\\', "\\\\").replace('"', "\\\"")
}

/// The DOT text of a graph; `report` supplies strokes and highlights.
pub fn to_dot(g: &BondGraph, report: &CausalReport) -> String {
    let mut out = String::new();
    let _ = writeln!(out, "digraph bondgraph {{");
    let _ = writeln!(out, "  rankdir=LR;");
    let _ = writeln!(out, "  node [shape=plaintext, fontname=\"Helvetica\"];");
    let _ = writeln!(out, "  edge [fontname=\"Helvetica\", fontsize=10];");
    let red: Vec<usize> = report
        .derivative
        .iter()
        .map(|d| d.element.0)
        .chain(report.conflicts.iter().map(|c| c.element.0))
        .collect();
    let looped: Vec<BondId> = report
        .algebraic_loops
        .iter()
        .flat_map(|l| l.bonds.iter().copied())
        .collect();
    for (i, e) in g.elements().iter().enumerate() {
        let label = match e.kind {
            ElementKind::Zero | ElementKind::One => e.kind.label().to_string(),
            _ => format!("{}: {}", e.kind.label(), e.name),
        };
        let colour = if red.contains(&i) {
            ", fontcolor=red"
        } else {
            ""
        };
        let _ = writeln!(
            out,
            "  e{i} [label=\"{}\", tooltip=\"{}\"{colour}];",
            quote(&label),
            quote(&e.name)
        );
    }
    for (k, (name, _)) in g.blocks().iter().enumerate() {
        let _ = writeln!(
            out,
            "  k{k} [label=\"{}\", shape=box, style=rounded];",
            quote(name)
        );
    }
    for (i, b) in g.bonds().iter().enumerate() {
        let stroke_at_head = report.stroke_at.get(i).is_some_and(|s| *s == b.to);
        let (head, tail) = if stroke_at_head {
            ("teelvee", "none")
        } else {
            ("lvee", "tee")
        };
        let label = if b.dim > 1 {
            format!("{} [{}]", b.name, b.dim)
        } else {
            b.name.clone()
        };
        let style = if looped.contains(&BondId(i)) {
            ", style=dashed, color=orange"
        } else {
            ""
        };
        let _ = writeln!(
            out,
            "  e{} -> e{} [dir=both, arrowhead={head}, arrowtail={tail}, label=\"{}\"{style}];",
            b.from.0,
            b.to.0,
            quote(&label)
        );
    }
    // Signal edges from blocks to what they drive.
    let mut signal_edge = |s: &SignalRef, target: String| {
        if let SignalRef::Block(k) = s {
            let _ = writeln!(
                out,
                "  k{} -> {target} [style=dashed, arrowhead=normal];",
                k.0
            );
        }
    };
    for (i, e) in g.elements().iter().enumerate() {
        let t = format!("e{i}");
        match &e.kind {
            ElementKind::Se(SourceValue::Signals(s)) | ElementKind::Sf(SourceValue::Signals(s)) => {
                s.iter().for_each(|s| signal_edge(s, t.clone()))
            }
            ElementKind::Tf(Modulus::Signal(s)) | ElementKind::Gy(Modulus::Signal(s)) => {
                signal_edge(s, t)
            }
            ElementKind::Tf(Modulus::MatrixFn { inputs, .. })
            | ElementKind::Gy(Modulus::MatrixFn { inputs, .. }) => {
                inputs.iter().for_each(|s| signal_edge(s, t.clone()))
            }
            ElementKind::Switch { closed } => signal_edge(closed, t),
            _ => {}
        }
    }
    for (k, (_, b)) in g.blocks().iter().enumerate() {
        for s in b.all_inputs() {
            signal_edge(&s, format!("k{k}"));
        }
    }
    let _ = writeln!(out, "}}");
    out
}
