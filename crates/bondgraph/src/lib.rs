//! roverdyn-bondgraph: port-based models as bond graphs.
//!
//! A bond carries an effort `e` and a flow `f` (vectors of size n; n = 6 for the twist/wrench
//! bonds of screw bond graphs, with the twist `[ω; v]` as flow and the wrench `[τ; f]` as effort,
//! see `docs/notation.md`). Their product `eᵀf` is the power along the bond's half-arrow.
//!
//! The pipeline is a list of stages:
//! 1. [`BondGraphBuilder`] collects elements, bonds and signal blocks and validates them into an
//!    immutable [`BondGraph`] (arity, orientation, port dimensions, parameters, signal references).
//! 2. [`causality::assign`] runs the sequential causality assignment procedure (SCAP) of
//!    Karnopp, Margolis & Rosenberg, *System Dynamics: Modeling and Simulation of Mechatronic
//!    Systems* (5th ed., Wiley 2012, §5.2), and [`order`] sorts the resulting computations,
//!    finding algebraic loops exactly. Both feed a [`CausalReport`].
//! 3. [`System`] turns a causal graph into explicit state equations ẋ = f(x, u, t), with the
//!    energy variables (q on C, p on I) as states, evaluated numerically into a [`Workspace`]
//!    that holds every bond's effort, flow and power and the energy flows.
//! 4. [`spec`] reads the TOML bond-graph format; [`dot`] draws the graph in Graphviz DOT.
//! 5. [`drivetrain`] builds DC motors, gearboxes and actuators from these elements.
//!
//! The core does not know the multibody mechanism: the `roverdyn-drivetrain` crate joins a
//! [`System`] to the mechanism's joints and reads the scenario's `[drivetrain]` section.
//!
//! Sign conventions: a one-port element's "own" flow is the flow into it (the bond's flow if the
//! half-arrow points at it, minus that otherwise). Power supplied by sources and ports is the
//! power leaving them into the graph; dissipated power is reported as a positive number.

pub mod block;
pub mod builder;
pub mod causal_report;
pub mod causality;
pub mod controller;
pub mod dot;
pub mod drivetrain;
pub mod error;
pub mod graph;
mod graph_validate;
pub mod ids;
pub mod law;
pub mod ode;
pub mod order;
pub mod parts;
pub mod signal;
pub mod spec;
pub mod stiff;
pub mod supply_limit;
pub mod system;
pub mod time_table;

pub use block::Block;
pub use builder::BondGraphBuilder;
pub use causal_report::CausalReport;
pub use error::{EvalError, GraphError, SystemError};
pub use graph::{Bond, BondGraph, Element, ElementKind, Modulus, PortCausality, SourceValue};
pub use ids::{BlockId, BondId, ElementId, InputId};
pub use law::{CustomLaw, Law, ScalarLaw};
pub use ode::BondGraphOde;
pub use parts::Parts;
pub use signal::SignalRef;
pub use stiff::StiffState;
pub use system::{System, Workspace};
pub use time_table::TimeTable;
