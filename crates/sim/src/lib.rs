//! roverdyn-sim: the simulation loop, the energy audit, health checks and atomic outputs.
//!
//! [`simulate_assembly`] runs a built [`roverdyn_multibody::Model`] with [`Component`]s attached
//! at its power ports (motors, contacts, controllers), from an initial state, sampling the joint
//! coordinates, the energies and the audit residual, and stops early (keeping the samples) when
//! the state becomes non-finite or the energy runs away. [`output`] writes the results
//! atomically.

pub mod columns;
pub mod output;
mod run;
mod system;

pub use output::{OutputError, TimeSeries, write_csv, write_json};
pub use roverdyn_system::{
    AssemblyError, Component, ComponentPower, Gives, MechanismView, PortEfforts, PortRef, PortUse,
    check_assembly,
};
pub use run::{
    RunOutcome, RunSettings, RunStatus, SetupError, Summary, simulate, simulate_assembly,
};
pub use system::{AUDIT_STATES, AssembledSystem, Audit, ComponentEnergy};
