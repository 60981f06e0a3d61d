//! roverdyn-sim: the simulation loop, the energy audit, health checks and the recorders.
//!
//! A [`Simulation`] runs a built [`roverdyn_multibody::Model`] with [`Component`]s attached at
//! its power ports (motors, contacts, controllers), from an initial state. Everything that
//! changes lives in one [`SimState`] (named by its [`StateLayout`]), which can be snapshotted and
//! restored. Each step is a list of named stages ([`run`]); every sample goes to the
//! [`Recorder`]s (the CSV time series, body poses and scene, the summary). A run stops early,
//! keeping its samples, when the state becomes non-finite or the energy runs away.
//! [`simulate_assembly`] is the whole run with the samples kept in memory.

pub mod columns;
mod kinematics_key;
pub mod output;
pub mod recorder;
pub mod rover_report;
mod run;
pub mod state;
pub mod stuck;
mod summary;
mod system;
pub mod timings;

pub use output::{CsvFile, OutputError, TimeSeries, write_csv, write_json};
pub use recorder::{
    CsvRecorder, PoseRecorder, Recorder, RunInfo, SampleRow, SeriesRecorder, StopRequest,
    SummaryRecorder,
};
pub use rover_report::{RoverReport, WheelPeak};
pub use roverdyn_system::{
    AssemblyError, Component, ComponentPower, Gives, MechanismView, PortEfforts, PortRef, PortUse,
    check_assembly,
};
pub use run::{
    RunOutcome, RunSettings, SetupError, Simulation, Snapshot, simulate, simulate_assembly,
};
pub use state::{AUDIT_STATES, Audit, SimState, StateLayout};
pub use stuck::{Stuck, StuckCriteria};
pub use summary::{RunStatus, Summary};
pub use system::{AssembledSystem, ComponentEnergy, Stepping};
pub use timings::{Stage, StageTime, StageTimer};
