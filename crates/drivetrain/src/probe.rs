//! The values of a bond graph that a drivetrain reports as output columns.

use roverdyn_bondgraph::{BlockId, BondGraph, BondId, ElementId, ElementKind};

/// A value of the bond graph reported as an output signal.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Probe {
    /// Component `k` of a bond's effort.
    Effort(BondId, usize),
    /// Component `k` of a bond's flow.
    Flow(BondId, usize),
    /// A bond's power eᵀf along its half-arrow [W].
    Power(BondId),
    /// Component `k` of a C's or I's energy variable (q or p).
    State(ElementId, usize),
    /// A signal block's output.
    Block(BlockId),
}

impl Probe {
    /// Parses `"effort:BOND"`, `"flow:BOND"` (`[k]` for a component of a vector bond),
    /// `"power:BOND"`, `"state:ELEMENT"` (`[k]` likewise) or `"block:NAME"`.
    pub fn parse(text: &str, graph: &BondGraph) -> Result<Probe, String> {
        let (kind, rest) = text.split_once(':').ok_or_else(|| {
            format!("'{text}' is not 'kind:name' (effort, flow, power, state, block)")
        })?;
        let (name, k) = match rest.split_once('[') {
            Some((n, c)) => {
                let k = c
                    .strip_suffix(']')
                    .and_then(|c| c.parse::<usize>().ok())
                    .ok_or_else(|| format!("'{text}': bad component index"))?;
                (n, k)
            }
            None => (rest, 0),
        };
        let bond = || {
            let b = graph
                .bond_id(name)
                .ok_or_else(|| format!("'{text}' names no bond '{name}'"))?;
            let dim = graph.bond(b).dim;
            if k >= dim {
                return Err(format!("'{text}': component {k} of a {dim}-D bond"));
            }
            Ok(b)
        };
        match kind {
            "effort" => Ok(Probe::Effort(bond()?, k)),
            "flow" => Ok(Probe::Flow(bond()?, k)),
            "power" => Ok(Probe::Power(bond()?)),
            "state" => {
                let e = graph
                    .element_id(name)
                    .ok_or_else(|| format!("'{text}' names no element '{name}'"))?;
                let dim = match &graph.element(e).kind {
                    ElementKind::C { initial, .. } | ElementKind::I { initial, .. } => {
                        initial.len()
                    }
                    other => {
                        return Err(format!(
                            "'{text}': element '{name}' is a {}, only C and I have states",
                            other.label()
                        ));
                    }
                };
                if k >= dim {
                    return Err(format!("'{text}': component {k} of a {dim}-D state"));
                }
                Ok(Probe::State(e, k))
            }
            "block" => graph
                .block_id(name)
                .map(Probe::Block)
                .ok_or_else(|| format!("'{text}' names no block '{name}'")),
            _ => Err(format!(
                "'{text}': unknown kind '{kind}' (expected effort, flow, power, state, block)"
            )),
        }
    }
}
