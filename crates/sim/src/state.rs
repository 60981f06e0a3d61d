//! The simulation state: everything that changes during a run, in one value that can be
//! snapshotted and restored, and the [`StateLayout`] that names its slices.
//!
//! `x` is the Euclidean part the integrator advances with the configuration `q`:
//! `[v; component states; E_supplied; E_dissipated; W_constraint; (E_supplied, E_dissipated) per
//! component]`. The trailing audit states integrate the power terms alongside the motion, with
//! the same integrator and step, so the energy residual measures integration error and nothing
//! else; the per-component pairs are the ledger of where the energy came from and went.
//! `discrete` holds the components' discrete states (warm starts), changed only in the
//! after-step stage, and `terrain` the terrain's changing state (the rut map).

use nalgebra::DVector;
use roverdyn_system::{Component, ComponentStates, TerrainState};
use std::ops::Range;

/// Everything that changes during a run.
#[derive(Debug, Clone, PartialEq)]
pub struct SimState {
    /// Time [s].
    pub t: f64,
    /// Configuration, `[nq]`.
    pub q: DVector<f64>,
    /// Euclidean state, laid out by [`StateLayout`].
    pub x: DVector<f64>,
    /// The components' discrete states, laid out by [`StateLayout::discrete`].
    pub discrete: Vec<f64>,
    /// The terrain's changing state, shared by the contacts.
    pub terrain: TerrainState,
    /// Energy the exponential or implicit integrator's updates removed (from the stiff stores;
    /// by the implicit dampers) beyond what their stages booked, summed over the steps [J]
    /// (`integrators::StepInfo::numerical_dissipation_j`); 0 with the explicit methods. Not an
    /// entry of `x`, which the adaptive method's error norm runs over.
    pub numerical_dissipation_j: f64,
}

/// One of the assembly-wide audit integrals.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Audit {
    /// ∫ power put in by the components' sources [J].
    Supplied = 0,
    /// ∫ power dissipated by joint damping, stop damping and the components' resistors [J].
    Dissipated = 1,
    /// ∫ power of the loop-closure constraint forces [J]; ideal constraints do no work, so this
    /// is the energy the drift stabilisation injects or removes.
    ConstraintWork = 2,
}

/// Number of assembly-wide audit states.
pub const AUDIT_STATES: usize = 3;

/// Where each part of a [`SimState`] lives.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct StateLayout {
    nv: usize,
    /// Each component's continuous states in `x`.
    components: Vec<Range<usize>>,
    /// Each component's discrete states in `discrete`.
    discrete: Vec<Range<usize>>,
    /// First of the [`AUDIT_STATES`] in `x`.
    audit: usize,
    /// Length of `x`.
    nx: usize,
}

impl StateLayout {
    /// The layout for a mechanism with `nv` joint rates and these components.
    pub fn new(nv: usize, components: &[Box<dyn Component + '_>]) -> Self {
        let mut next = nv;
        let mut next_discrete = 0;
        let mut ranges = Vec::with_capacity(components.len());
        let mut discrete = Vec::with_capacity(components.len());
        for c in components {
            ranges.push(next..next + c.n_states());
            next += c.n_states();
            discrete.push(next_discrete..next_discrete + c.n_discrete());
            next_discrete += c.n_discrete();
        }
        let audit = next;
        Self {
            nv,
            nx: audit + AUDIT_STATES + 2 * components.len(),
            components: ranges,
            discrete,
            audit,
        }
    }

    /// Length of `x`.
    pub fn nx(&self) -> usize {
        self.nx
    }

    /// Length of the discrete states.
    pub fn n_discrete(&self) -> usize {
        self.discrete.last().map_or(0, |r| r.end)
    }

    /// The joint rates in `x`.
    pub fn velocity(&self) -> Range<usize> {
        0..self.nv
    }

    /// Component `k`'s continuous states in `x`.
    pub fn component(&self, k: usize) -> Range<usize> {
        self.components[k].clone()
    }

    /// Component `k`'s discrete states.
    pub fn discrete(&self, k: usize) -> Range<usize> {
        self.discrete[k].clone()
    }

    /// Component `k`'s share of a state, read only, with its signal `inputs`.
    pub fn component_states<'a>(
        &self,
        k: usize,
        x: &'a [f64],
        (discrete, terrain): (&'a [f64], &'a TerrainState),
        inputs: &'a [f64],
    ) -> ComponentStates<'a> {
        ComponentStates {
            continuous: &x[self.component(k)],
            discrete: &discrete[self.discrete(k)],
            terrain,
            inputs,
        }
    }

    /// Index of an assembly-wide audit integral in `x`.
    pub fn audit(&self, a: Audit) -> usize {
        self.audit + a as usize
    }

    /// Index of component `k`'s ∫ supplied power in `x` [J].
    pub fn ledger_supplied(&self, k: usize) -> usize {
        self.audit + AUDIT_STATES + 2 * k
    }

    /// Index of component `k`'s ∫ dissipated power in `x` [J].
    pub fn ledger_dissipated(&self, k: usize) -> usize {
        self.ledger_supplied(k) + 1
    }
}
