//! roverdyn-scenario: scenario files (TOML) → validated [`ScenarioSpec`] → built
//! `roverdyn_multibody::Model`, initial `State` and [`SimSettings`].
//!
//! Configuration flows in three stages: the raw file ([`raw`], serde structs that reject unknown
//! keys), the validated spec ([`ScenarioSpec`]: SI units and radians, names resolved, the joint
//! graph checked), and the built [`Scenario`]. Parsing never simulates. Every error is a
//! [`ScenarioError`] naming the file, the field path and the reason.
//!
//! # File format (version 1)
//! ```toml
//! version = 1                          # required
//! name = "simple pendulum"             # optional
//! gravity_m_per_s2 = [0, 0, -9.81]     # optional, this is the default
//! # [gravity_schedule]                 # optional: g tilted in time (`gravity_schedule`)
//! # time_s = [0, 10], slope_deg = [0, 30], downhill_azimuth_deg = 0
//!
//! [simulation]
//! duration_s = 10.0
//! dt_s = 1e-3                          # fixed step, or the largest adaptive step
//! integrator = "rk4"                   # "semi-implicit-euler" | "rk4" | "dopri5" | "etdrk4" | "implicit-euler"
//! # rtol = 1e-6, atol = 1e-9           # dopri5 only
//! # max_relative_energy_residual = 0.1 # diverged when |energy residual| > this × energy scale
//!
//! [output]
//! sample_interval_s = 0.01             # default dt_s; a whole multiple of dt_s for fixed steps
//!
//! [[bodies]]
//! name = "bob"
//! mass_kg = 1.0
//! com_m = [0, 0, -1]                   # in the body frame, default the origin
//! inertia_kg_m2 = [0, 0, 0]            # about the CoM: [Ixx, Iyy, Izz] or
//!                                      # [Ixx, Iyy, Izz, Ixy, Ixz, Iyz], tensor entries (Ixy = -∫xy dm)
//!
//! [[joints]]
//! name = "hinge"
//! type = "revolute"                    # "revolute" | "prismatic" | "fixed" | "free"
//! parent = "world"                     # a body name or "world"
//! child = "bob"
//! xyz_m = [0, 0, 0]                    # joint frame in the parent frame
//! rpy_deg = [0, 0, 0]                  # R = Rz(yaw) Ry(pitch) Rx(roll), fixed axes (URDF)
//! axis = [0, 1, 0]                     # revolute/prismatic, in the joint frame
//! q0_deg = 30                          # or q0_rad; prismatic: q0_m
//! v0_rad_per_s = 0                     # prismatic: v0_m_per_s
//! damping_n_m_s_per_rad = 0            # prismatic: damping_n_s_per_m
//! locked = false
//! stop = { lower_deg = -90, upper_deg = 90, stiffness_n_m_per_rad = 1e4, damping_n_m_s_per_rad = 10 }
//! # free joints: p0_m, rpy0_deg (pose of the child in the joint frame),
//! #              omega0_rad_per_s (child frame), vel0_m_per_s (origin velocity, joint frame)
//!
//! [[loops]]
//! name = "closure"
//! type = "revolute"                    # "weld" | "ball" | "revolute"
//! body_a = "coupler"                   # frame F on body a at xyz_a_m, rpy_a_deg
//! xyz_a_m = [1, 0, 0]
//! body_b = "rocker"                    # frame G on body b at xyz_b_m, rpy_b_deg
//! xyz_b_m = [0, 0, 0.8]
//! axis = [0, 1, 0]                     # revolute: hinge axis in F (and G)
//! ```
//! Loop frames sit on bodies; to close a loop on the ground, attach a ground body to the world
//! with a fixed joint.
//!
//! Two optional sections attach components at the mechanism's ports; their keys are documented
//! where they are defined:
//! - `[contact]` (`roverdyn_contact::ContactSection`): `[contact.terrain]`, `[[contact.wheels]]`
//!   (per-wheel `model = "rigid" | "hybrid" | "wong-reece"` and `tracking = "projection" |
//!   "kinematics"`), `[[contact.obstacles]]`, `[[contact.rock_fields]]` (rocks drawn from the
//!   Golombek–Rapp law, expanded into obstacles here), `[[contact.soils]]`;
//! - `[report]` (`crate::report`): when a rover run counts as stuck;
//! - `[drivetrain]` (`roverdyn_drivetrain::DrivetrainSpec`): a bond graph whose port
//!   elements drive joints, `[[drivetrain.connect]] port = "...", joint = "..."`.
//!
//! # Templates: one wheel written once, placed six times
//! A rover repeats its parts: six wheels of one kind, six drives, six axles that differ only in
//! their position. `[templates.KIND.NAME]` writes such a part once, and an entry of the matching
//! array says `template = "NAME"` and gives only what is its own:
//! ```toml
//! [templates.wheel.rim]                # KIND: body, joint, loop, wheel ([[contact.wheels]]),
//! radius_m = 0.15                      #   obstacle ([[contact.obstacles]]),
//! width_m = 0.1                        #   drive ([[drivetrain.drive]]), steer ([[drivetrain.steer]])
//! model = "wong-reece"
//! soil = "dry-sand"
//!
//! [templates.wheel.wide_rim]
//! template = "rim"                     # a template may name a template of its kind
//! width_m = 0.2
//!
//! [[contact.wheels]]
//! template = "rim"
//! body = "wheel_fl"
//!
//! [[contact.wheels]]
//! template = "wide_rim"
//! body = "wheel_rl"
//! soil = "lete-sand"                   # the entry's own key wins
//! ```
//! - An entry's key replaces the template's whole value; tables (a schedule, a shape) are not
//!   merged key by key. The nearer template in a chain wins the same way.
//! - Expansion happens on the parsed TOML, before the raw structs: the result is exactly the
//!   long form, and every check, default and unknown-key error is the long form's.
//! - Errors name the entry that is wrong. A bad inherited value is reported at the entry's field
//!   (`contact.wheels[2].radius_m: must be > 0, got -0.15 (inherited from template `rim`,
//!   templates.wheel.rim.radius_m)`); a key or a type the parser rejects is reported where it is
//!   written, in the template. An unknown template name is an error at
//!   `contact.wheels[2].template`; templates that name each other in a cycle, unknown kinds and
//!   templates that no entry uses are errors too. [`ScenarioSpec::inherited`] records which field
//!   came from which template.

mod build;
pub mod builtin;
mod error;
pub mod gravity_schedule;
mod locomotion;
mod locomotion_actuators;
pub mod magnitude;
pub mod overrides;
pub mod raw;
pub mod report;
pub mod scene;
mod spec;
pub mod stability;
mod templates;
mod toml_error;
mod validate;

pub use build::{ASSEMBLY_TOL, Assembly, Scenario};
pub use error::ScenarioError;
pub use overrides::Override;
pub use scene::Scene;
pub use spec::{BodyEntry, BodyMesh, InitialJointState, JointEntry, ScenarioSpec, SimSettings};
pub use templates::{Inherited, Origin};
pub use validate::{FORMAT_VERSION, WORLD};

use serde::Deserialize;
use std::path::Path;

/// Reads, validates and builds the scenario in `path`.
pub fn load(path: impl AsRef<Path>) -> Result<Scenario, ScenarioError> {
    load_spec(path)?.build()
}

/// Reads and validates the scenario in `path` without building the model.
pub fn load_spec(path: impl AsRef<Path>) -> Result<ScenarioSpec, ScenarioError> {
    load_spec_with(path, &[])
}

/// [`load_spec`] with command-line overrides of keys ([`overrides`]).
pub fn load_spec_with(
    path: impl AsRef<Path>,
    overrides: &[Override],
) -> Result<ScenarioSpec, ScenarioError> {
    let path = path.as_ref();
    let text = roverdyn_io::read_input_text(path)
        .map_err(|e| ScenarioError::new(path, "", format!("cannot read the file: {e}")))?;
    parse_spec_with(path, &text, overrides)
}

/// Validates scenario text; `file` is only used in error messages.
///
/// Templates are expanded on the parsed document before it is deserialised, so the raw structs
/// and everything after them see the long form; errors about inherited values are annotated
/// with the template they came from.
pub fn parse_spec(file: impl AsRef<Path>, text: &str) -> Result<ScenarioSpec, ScenarioError> {
    parse_spec_with(file, text, &[])
}

/// [`parse_spec`] with command-line overrides of keys applied first ([`overrides`]).
pub fn parse_spec_with(
    file: impl AsRef<Path>,
    text: &str,
    overrides: &[Override],
) -> Result<ScenarioSpec, ScenarioError> {
    let file = file.as_ref();
    let toml_err = |e: &toml::de::Error| toml_error::map_toml_error(file, text, e);
    let mut doc = toml::de::DeTable::parse(text).map_err(|e| toml_err(&e))?;
    overrides::apply(file, doc.get_mut(), text.len(), overrides)?;
    let noted = |e| overrides::annotate(overrides, e);
    magnitude::check(file, text, doc.get_ref()).map_err(noted)?;
    let inherited = templates::expand(file, text, doc.get_mut()).map_err(noted)?;
    let raw = raw::RawScenario::deserialize(toml::de::Deserializer::from(doc))
        .map_err(|e| noted(inherited.annotate(toml_err(&e))))?;
    let mut spec = validate::validate(file, raw).map_err(|e| noted(inherited.annotate(e)))?;
    spec.inherited = inherited;
    Ok(spec)
}
