//! Signals: the information side of a model. Signals modulate sources (MSe, MSf),
//! transformers and gyrators (MTF, MGY) and switches; they carry no power.
//!
//! A signal is read from time, an external input, a bond's effort or flow, an energy state, or
//! the output of a signal block ([`crate::block`]).

use crate::ids::{BlockId, BondId, ElementId, InputId};

/// Where a scalar signal comes from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SignalRef {
    /// Simulation time t [s].
    Time,
    /// A constant.
    Constant(f64),
    /// An external scalar input.
    Input(InputId),
    /// Component `component` of a bond's effort.
    Effort { bond: BondId, component: usize },
    /// Component `component` of a bond's flow.
    Flow { bond: BondId, component: usize },
    /// Component `component` of a C's or I's energy state (q or p).
    State {
        element: ElementId,
        component: usize,
    },
    /// The output of a signal block.
    Block(BlockId),
}

impl SignalRef {
    /// The effort of a 1-D bond.
    pub fn effort(bond: BondId) -> SignalRef {
        SignalRef::Effort { bond, component: 0 }
    }

    /// The flow of a 1-D bond.
    pub fn flow(bond: BondId) -> SignalRef {
        SignalRef::Flow { bond, component: 0 }
    }
}
