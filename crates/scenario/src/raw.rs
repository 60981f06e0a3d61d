//! The scenario file exactly as written: serde structs that mirror the TOML, with the unit in
//! every key name and unknown keys rejected. Nothing here is checked beyond its type; see
//! [`crate::validate`] for the checks and the conversion to SI and radians.

use serde::Deserialize;

/// The whole file.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawScenario {
    /// Format version; must be 1. Optional here only so that its absence gets a clear message.
    pub version: Option<i64>,
    /// Short name of the scenario.
    pub name: Option<String>,
    /// Free-text description.
    pub description: Option<String>,
    /// Gravity in the world frame [m/s²]; default `[0, 0, -9.81]`.
    pub gravity_m_per_s2: Option<Vec<f64>>,
    /// Gravity tilted in time (`crate::gravity_schedule`); default constant gravity.
    pub gravity_schedule: Option<crate::gravity_schedule::RawGravitySchedule>,
    /// Simulation settings.
    pub simulation: Option<RawSimulation>,
    /// Output settings.
    pub output: Option<RawOutput>,
    /// Rigid bodies.
    #[serde(default)]
    pub bodies: Vec<RawBody>,
    /// Joints of the spanning tree.
    #[serde(default)]
    pub joints: Vec<RawJoint>,
    /// Loop closures.
    #[serde(default)]
    pub loops: Vec<RawLoop>,
    /// A bond-graph drivetrain driving joints through 1-D ports (`roverdyn_drivetrain`'s section
    /// format: elements, blocks, bonds, `connect` port→joint, outputs).
    pub drivetrain: Option<roverdyn_drivetrain::DrivetrainSpec>,
    /// Plain joint velocity servos (`roverdyn_drivetrain::ServoSpec`).
    #[serde(default)]
    pub servos: Vec<roverdyn_drivetrain::ServoSpec>,
    /// Locomotion modes and navigation (`roverdyn_locomotion::LocomotionSpec`).
    pub locomotion: Option<roverdyn_locomotion::LocomotionSpec>,
    /// Wheel–terrain and wheel–obstacle contacts (`roverdyn_contact`'s section format:
    /// `terrain`, `wheels`, `obstacles`, `soils`).
    #[serde(default)]
    pub contact: roverdyn_contact::ContactSection,
    /// How a rover run's report judges it (`crate::report`).
    pub report: Option<crate::report::RawReport>,
}

/// `[simulation]`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawSimulation {
    /// Simulated time [s].
    pub duration_s: f64,
    /// Fixed step, or the largest step of the adaptive integrator [s].
    pub dt_s: f64,
    /// `"semi-implicit-euler"`, `"rk4"`, `"dopri5"`, `"etdrk4"` or `"implicit-euler"`.
    pub integrator: String,
    /// Relative tolerance (dopri5).
    pub rtol: Option<f64>,
    /// Absolute tolerance (dopri5).
    pub atol: Option<f64>,
    /// The run is declared diverged when |energy residual| exceeds this share of its energy
    /// scale; default [`crate::SimSettings::DEFAULT_MAX_RELATIVE_ENERGY_RESIDUAL`].
    pub max_relative_energy_residual: Option<f64>,
}

/// `[output]`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawOutput {
    /// Interval between output samples [s]; default `dt_s`.
    pub sample_interval_s: Option<f64>,
}

/// `[[bodies]]`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawBody {
    /// Unique name; `"world"` is reserved.
    pub name: String,
    /// Mass [kg].
    pub mass_kg: f64,
    /// Centre of mass in the body frame [m]; default the origin.
    pub com_m: Option<Vec<f64>>,
    /// Rotational inertia about the centre of mass, in body-frame axes [kg·m²]:
    /// `[Ixx, Iyy, Izz]` or `[Ixx, Iyy, Izz, Ixy, Ixz, Iyz]` (tensor entries).
    pub inertia_kg_m2: Vec<f64>,
    /// A mesh the viewer draws the body with (no physics reads it).
    pub mesh: Option<RawMesh>,
}

/// `mesh = { path = "chassis.stl", scale = 0.001, xyz_m = [..], rpy_deg = [..] }` of a body.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawMesh {
    /// An STL (binary or ASCII) or Wavefront OBJ file, relative to the scenario file.
    pub path: String,
    /// Factor from the file's length unit to metres (0.001 for millimetres); default 1.
    pub scale: Option<f64>,
    /// The mesh frame's origin in the body frame [m].
    pub xyz_m: Option<Vec<f64>>,
    /// The mesh frame's orientation in the body frame: roll, pitch, yaw [deg].
    pub rpy_deg: Option<Vec<f64>>,
}

/// `[[joints]]`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawJoint {
    /// Unique name.
    pub name: String,
    /// `"revolute"`, `"prismatic"`, `"fixed"` or `"free"`.
    #[serde(rename = "type")]
    pub kind: String,
    /// Parent body name, or `"world"`.
    pub parent: String,
    /// Child body name.
    pub child: String,
    /// Joint frame origin in the parent frame [m].
    pub xyz_m: Option<Vec<f64>>,
    /// Joint frame orientation in the parent frame: roll, pitch, yaw about the fixed x, y, z
    /// axes [deg].
    pub rpy_deg: Option<Vec<f64>>,
    /// Axis in the joint frame (revolute, prismatic); normalised on load.
    pub axis: Option<Vec<f64>>,
    /// Initial angle [rad] (revolute).
    pub q0_rad: Option<f64>,
    /// Initial angle [deg] (revolute).
    pub q0_deg: Option<f64>,
    /// Initial position [m] (prismatic).
    pub q0_m: Option<f64>,
    /// Initial rate [rad/s] (revolute).
    pub v0_rad_per_s: Option<f64>,
    /// Initial rate [m/s] (prismatic).
    pub v0_m_per_s: Option<f64>,
    /// Viscous damping [N·m·s/rad] (revolute).
    pub damping_n_m_s_per_rad: Option<f64>,
    /// Viscous damping [N·s/m] (prismatic).
    pub damping_n_s_per_m: Option<f64>,
    /// Compliant stop (revolute, prismatic).
    pub stop: Option<RawStop>,
    /// Hold the coordinate at its initial value.
    pub locked: Option<bool>,
    /// Initial position of the child origin in the joint frame [m] (free).
    pub p0_m: Option<Vec<f64>>,
    /// Initial orientation of the child in the joint frame, roll-pitch-yaw [deg] (free).
    pub rpy0_deg: Option<Vec<f64>>,
    /// Initial angular velocity in the child frame [rad/s] (free).
    pub omega0_rad_per_s: Option<Vec<f64>>,
    /// Initial velocity of the child origin, in the joint frame [m/s] (free).
    pub vel0_m_per_s: Option<Vec<f64>>,
}

/// `[joints.stop]`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawStop {
    /// Lower limit [rad] (revolute).
    pub lower_rad: Option<f64>,
    /// Upper limit [rad] (revolute).
    pub upper_rad: Option<f64>,
    /// Lower limit [deg] (revolute).
    pub lower_deg: Option<f64>,
    /// Upper limit [deg] (revolute).
    pub upper_deg: Option<f64>,
    /// Lower limit [m] (prismatic).
    pub lower_m: Option<f64>,
    /// Upper limit [m] (prismatic).
    pub upper_m: Option<f64>,
    /// Penalty stiffness [N·m/rad] (revolute).
    pub stiffness_n_m_per_rad: Option<f64>,
    /// Penalty stiffness [N/m] (prismatic).
    pub stiffness_n_per_m: Option<f64>,
    /// Penalty damping [N·m·s/rad] (revolute).
    pub damping_n_m_s_per_rad: Option<f64>,
    /// Penalty damping [N·s/m] (prismatic).
    pub damping_n_s_per_m: Option<f64>,
}

/// `[[loops]]`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawLoop {
    /// Unique name.
    pub name: String,
    /// `"weld"`, `"ball"` or `"revolute"`.
    #[serde(rename = "type")]
    pub kind: String,
    /// Body carrying frame F.
    pub body_a: String,
    /// Frame F origin in body a's frame [m].
    pub xyz_a_m: Option<Vec<f64>>,
    /// Frame F orientation in body a's frame, roll-pitch-yaw [deg].
    pub rpy_a_deg: Option<Vec<f64>>,
    /// Body carrying frame G.
    pub body_b: String,
    /// Frame G origin in body b's frame [m].
    pub xyz_b_m: Option<Vec<f64>>,
    /// Frame G orientation in body b's frame, roll-pitch-yaw [deg].
    pub rpy_b_deg: Option<Vec<f64>>,
    /// Hinge axis in frames F and G (revolute).
    pub axis: Option<Vec<f64>>,
}
