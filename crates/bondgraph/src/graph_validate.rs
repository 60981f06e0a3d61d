//! Validation of a bond graph as it is built: names, bond ends, arity, orientation of the
//! two-ports, port dimensions, parameters and signal references.

use crate::block::Block;
use crate::error::GraphError;
use crate::graph::{Bond, BondGraph, Element, ElementKind, Modulus, SourceValue};
use crate::ids::BondId;
use crate::signal::SignalRef;

type RawBond = (Option<String>, usize, usize, usize);

/// Builds the graph or returns the first problem found.
pub(crate) fn build(
    elements: Vec<Element>,
    raw_bonds: Vec<RawBond>,
    blocks: Vec<(String, Block)>,
    inputs: Vec<String>,
) -> Result<BondGraph, GraphError> {
    for e in &elements {
        roverdyn_io::names::check_name(&e.name, roverdyn_io::names::Dots::Allowed).map_err(
            |reason| GraphError::Element {
                element: roverdyn_io::names::printable(&e.name),
                kind: e.kind.label(),
                reason,
            },
        )?;
    }
    unique("element", elements.iter().map(|e| e.name.as_str()))?;
    unique("block", blocks.iter().map(|b| b.0.as_str()))?;
    unique("input", inputs.iter().map(|s| s.as_str()))?;
    let bonds = check_bonds(&elements, raw_bonds)?;
    unique("bond", bonds.iter().map(|b| b.name.as_str()))?;

    let mut adjacency = vec![Vec::new(); elements.len()];
    for (i, b) in bonds.iter().enumerate() {
        adjacency[b.from.0].push(BondId(i));
        adjacency[b.to.0].push(BondId(i));
    }
    let mut offset = Vec::with_capacity(bonds.len());
    let mut n_vars = 0;
    for b in &bonds {
        offset.push(n_vars);
        n_vars += b.dim;
    }
    let mut port_input = vec![None; elements.len()];
    let mut n_inputs_total = inputs.len();
    for (i, e) in elements.iter().enumerate() {
        if let (ElementKind::Port(_), Some(b)) = (&e.kind, adjacency[i].first()) {
            port_input[i] = Some(n_inputs_total);
            n_inputs_total += bonds[b.0].dim;
        }
    }
    let g = BondGraph {
        elements,
        bonds,
        blocks,
        inputs,
        adjacency,
        offset,
        n_vars,
        port_input,
        n_inputs_total,
    };
    for i in 0..g.elements.len() {
        check_element(&g, i)?;
    }
    for (name, block) in &g.blocks {
        let fail = |reason: String| GraphError::Block {
            block: name.clone(),
            reason,
        };
        block.validate().map_err(fail)?;
        for s in block.all_inputs() {
            check_signal(&g, &s).map_err(fail)?;
        }
    }
    Ok(g)
}

fn unique<'a>(what: &'static str, names: impl Iterator<Item = &'a str>) -> Result<(), GraphError> {
    let mut seen = std::collections::BTreeSet::new();
    for n in names {
        if !seen.insert(n) {
            return Err(GraphError::Duplicate {
                what,
                name: n.to_string(),
            });
        }
    }
    Ok(())
}

fn check_bonds(elements: &[Element], raw: Vec<RawBond>) -> Result<Vec<Bond>, GraphError> {
    let n = elements.len();
    raw.into_iter()
        .enumerate()
        .map(|(i, (name, from, to, dim))| {
            let name = name.unwrap_or_else(|| format!("b{i}"));
            let fail = |reason: String| GraphError::Bond {
                bond: name.clone(),
                reason,
            };
            if from >= n {
                return Err(fail(format!(
                    "its 'from' end refers to no element (index {from})"
                )));
            }
            if to >= n {
                return Err(fail(format!(
                    "its 'to' end refers to no element (index {to})"
                )));
            }
            if from == to {
                return Err(fail(format!(
                    "connects element '{}' to itself",
                    elements[from].name
                )));
            }
            if dim == 0 {
                return Err(fail("dimension must be >= 1".into()));
            }
            Ok(Bond {
                name,
                from: crate::ids::ElementId(from),
                to: crate::ids::ElementId(to),
                dim,
            })
        })
        .collect()
}

fn check_element(g: &BondGraph, i: usize) -> Result<(), GraphError> {
    let e = &g.elements[i];
    let kind = e.kind.label();
    let fail = |reason: String| GraphError::Element {
        element: e.name.clone(),
        kind,
        reason,
    };
    let bonds = &g.adjacency[i];
    let dims: Vec<usize> = bonds.iter().map(|b| g.bonds[b.0].dim).collect();
    if e.kind.is_one_port() && bonds.len() != 1 {
        return Err(fail(format!(
            "a one-port needs exactly one bond, has {}",
            bonds.len()
        )));
    }
    if e.kind.is_two_port() {
        let n_in = bonds.iter().filter(|b| g.bonds[b.0].to.0 == i).count();
        if bonds.len() != 2 || n_in != 1 {
            return Err(fail(format!(
                "a two-port needs one bond in (port 1) and one bond out (port 2), has {} in and {} out",
                n_in,
                bonds.len() - n_in
            )));
        }
    }
    let dim_mismatch = |what: &str, found: usize, expected: usize| {
        fail(format!(
            "port dimension mismatch: {what} has dimension {found}, the bond has {expected}"
        ))
    };
    match &e.kind {
        ElementKind::Zero | ElementKind::One => {
            if bonds.is_empty() {
                return Err(fail("a junction needs at least one bond".into()));
            }
            if let Some(k) = dims.iter().position(|d| *d != dims[0]) {
                return Err(fail(format!(
                    "port dimension mismatch: bond '{}' has dimension {}, bond '{}' has {}",
                    g.bonds[bonds[k].0].name, dims[k], g.bonds[bonds[0].0].name, dims[0]
                )));
            }
        }
        ElementKind::Se(v) | ElementKind::Sf(v) => match v {
            SourceValue::Constant(c) => {
                if c.len() != dims[0] {
                    return Err(dim_mismatch("the source value", c.len(), dims[0]));
                }
                if c.iter().any(|x| !x.is_finite()) {
                    return Err(fail("source value must be finite".into()));
                }
            }
            SourceValue::Signals(s) => {
                if s.len() != dims[0] {
                    return Err(dim_mismatch("the signal list", s.len(), dims[0]));
                }
                for sig in s {
                    check_signal(g, sig).map_err(fail)?;
                }
            }
        },
        ElementKind::C { law, initial } | ElementKind::I { law, initial } => {
            if initial.len() != dims[0] {
                return Err(dim_mismatch("the initial state", initial.len(), dims[0]));
            }
            if initial.iter().any(|x| !x.is_finite()) {
                return Err(fail("initial state must be finite".into()));
            }
            law.validate(dims[0], true).map_err(fail)?;
        }
        ElementKind::R(law) => law.validate(dims[0], false).map_err(fail)?,
        ElementKind::Tf(m) | ElementKind::Gy(m) => {
            let (p1, p2) = g.two_port(crate::ids::ElementId(i));
            let (n1, n2) = (g.bonds[p1.0].dim, g.bonds[p2.0].dim);
            check_modulus(g, m, n1, n2).map_err(fail)?;
        }
        ElementKind::Switch { closed } => {
            if dims[0] != dims[1] {
                return Err(fail(format!(
                    "port dimension mismatch: ports have dimensions {} and {}",
                    dims[0], dims[1]
                )));
            }
            check_signal(g, closed).map_err(fail)?;
        }
        ElementKind::Port(_) => {}
    }
    Ok(())
}

fn check_modulus(g: &BondGraph, m: &Modulus, n1: usize, n2: usize) -> Result<(), String> {
    let square = || {
        if n1 == n2 {
            Ok(())
        } else {
            Err(format!(
                "port dimension mismatch: a scalar modulus needs equal port dimensions, got {n1} and {n2}"
            ))
        }
    };
    match m {
        Modulus::Constant(v) => {
            square()?;
            if !v.is_finite() {
                return Err(format!("modulus must be finite, got {v}"));
            }
            Ok(())
        }
        Modulus::Signal(s) => {
            square()?;
            check_signal(g, s)
        }
        Modulus::Matrix(mat) => {
            if mat.nrows() != n2 || mat.ncols() != n1 {
                return Err(format!(
                    "port dimension mismatch: the matrix is {}x{}, ports need {n2}x{n1} (port 2 x port 1)",
                    mat.nrows(),
                    mat.ncols()
                ));
            }
            if mat.iter().any(|v| !v.is_finite()) {
                return Err("matrix entries must be finite".into());
            }
            Ok(())
        }
        Modulus::MatrixFn {
            inputs, rows, cols, ..
        } => {
            if *rows != n2 || *cols != n1 {
                return Err(format!(
                    "port dimension mismatch: the matrix is {rows}x{cols}, ports need {n2}x{n1} (port 2 x port 1)"
                ));
            }
            inputs.iter().try_for_each(|s| check_signal(g, s))
        }
    }
}

/// Checks that a signal refers to something that exists.
pub(crate) fn check_signal(g: &BondGraph, s: &SignalRef) -> Result<(), String> {
    match *s {
        SignalRef::Time => Ok(()),
        SignalRef::Constant(v) => {
            if v.is_finite() {
                Ok(())
            } else {
                Err(format!("signal constant must be finite, got {v}"))
            }
        }
        SignalRef::Input(id) => {
            if id.0 < g.inputs.len() {
                Ok(())
            } else {
                Err(format!("signal refers to no input (index {})", id.0))
            }
        }
        SignalRef::Effort { bond, component } | SignalRef::Flow { bond, component } => {
            match g.bonds.get(bond.0) {
                None => Err(format!("signal refers to no bond (index {})", bond.0)),
                Some(b) if component >= b.dim => Err(format!(
                    "signal reads component {component} of bond '{}' of dimension {}",
                    b.name, b.dim
                )),
                Some(_) => Ok(()),
            }
        }
        SignalRef::State { element, component } => match g.elements.get(element.0) {
            None => Err(format!("signal refers to no element (index {})", element.0)),
            Some(e) => match &e.kind {
                ElementKind::C { initial, .. } | ElementKind::I { initial, .. } => {
                    if component < initial.len() {
                        Ok(())
                    } else {
                        Err(format!(
                            "signal reads state component {component} of '{}' of dimension {}",
                            e.name,
                            initial.len()
                        ))
                    }
                }
                _ => Err(format!(
                    "signal reads the state of '{}', which is not a C or I",
                    e.name
                )),
            },
        },
        SignalRef::Block(b) => {
            if b.0 < g.blocks.len() {
                Ok(())
            } else {
                Err(format!("signal refers to no block (index {})", b.0))
            }
        }
    }
}
