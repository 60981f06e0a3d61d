//! roverdyn-drivetrain: bond graphs joined to the multibody mechanism.
//!
//! The bond-graph core (`roverdyn_bondgraph`) knows nothing of mechanisms. This crate is the
//! adapter between the two and the scenario's `[drivetrain]` section:
//! 1. [`BondGraphComponent`] (`component`) is a bond graph as a `roverdyn_system::Component`,
//!    its flow-in ports driven by 1-DoF joints of the mechanism.
//! 2. [`DrivetrainSpec`] (`section`) reads the `[drivetrain]` section (a bond graph in the
//!    `roverdyn_bondgraph::spec` format, its joint connections and its output columns) and
//!    builds the component for a `roverdyn_multibody::Model`.
//! 3. [`DriveSpec`] and [`SteerSpec`] (`actuators`) are the one-table actuators
//!    `[[drivetrain.drive]]` and `[[drivetrain.steer]]`, expanded through the bond-graph
//!    drivetrain library (`roverdyn_bondgraph::drivetrain`).
//! 4. [`Probe`] (`probe`) names the graph values reported as columns.

mod actuators;
mod component;
mod error;
mod implicit;
mod probe;
mod section;
mod servo;

pub use actuators::{
    AngleSchedule, DriveSpec, GearboxParamsSpec, GearboxSpec, MotorParamsSpec, MotorSpec,
    SpeedSchedule, SteerSpec,
};
pub use component::BondGraphComponent;
pub use error::ComponentError;
pub use probe::Probe;
pub use section::{
    BondSpec, ConnectSpec, DrivetrainSpec, OutputSpec, build_component, load_drivetrain_file,
    parse_drivetrain,
};
pub use servo::{JointServo, ServoSchedule, ServoSpec, build_servos, servo_effort};
