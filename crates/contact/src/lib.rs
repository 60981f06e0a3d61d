//! roverdyn-contact: wheel-terrain and wheel-obstacle contact dynamics as components at the
//! wheels' power ports (seed §3.3-3.4, Fig. 5, Appendix B.3).
//!
//! The crate joins three layers: the contact geometry (`roverdyn-geometry`: surfaces, Gauss
//! frames, closest-point tracking), the wheel-soil laws (`roverdyn-terramechanics`: `rigid`,
//! `hybrid`, `wong-reece`) and the port-based system (`roverdyn-system`). In the seed's screw
//! bond graph (Fig. 5) a 0-junction forms the relative twist of wheel and terrain, an MTF
//! expresses it in the contact (Gauss) frame, a switch connects the interaction model only
//! while in contact, and equal and opposite wrenches reach the wheel and terrain ports.
//!
//! - [`contact_frame`]: the 0-junction and the MTF (contact frame, relative twist, slip).
//! - [`environment`]: the section's terrain and obstacles, built once and shared by its wheels.
//! - [`interaction`]: the switched interaction model with its spring states and energy.
//! - [`contact_damper`]: a contact's slopes in the velocities its force and axle moment work
//!   on, clamped positive semi-definite, as the wheel body's damper (implicit integrator).
//! - [`wheel_contact`]: [`WheelContact`], the component (terrain + any number of obstacles;
//!   wrenches add at the wheel port).
//! - [`body_contact`]: [`BodyContact`], any other body's contact spheres against the same
//!   terrain and obstacles ([`body_spec`]: `[[contact.bodies]]`).
//! - [`rock_field`]: `[[contact.rock_fields]]`, rocks drawn from the Golombek–Rapp size law
//!   and expanded into ordinary obstacles.
//! - [`tracked_coords`]: the contact coordinates as states (kinematics tracking).
//! - [`wheel_model`]: the one registry of wheel–soil models ([`WheelModelSpec`] and its
//!   `build`), filled by the scenario section, the CLI's `wheel-test` and the dynamic testbed.
//! - [`section`]: the scenario section `[contact]` as written (raw serde types);
//! - [`spec`]: its validation and the build into components.

pub mod body_contact;
pub mod body_spec;
mod checks;
pub mod contact_damper;
pub mod contact_frame;
pub mod environment;
mod error;
pub mod interaction;
mod located_key;
pub mod rock_field;
mod sampling;
pub mod section;
mod soils;
pub mod spec;
pub mod tracked_coords;
pub mod wheel_contact;
pub mod wheel_model;

pub use body_contact::{BodyContact, ContactSphere};
pub use environment::Environment;
pub use error::ContactError;
pub use interaction::InteractionModel;

pub use roverdyn_geometry::contact::TrackingMethod;
pub use section::ContactSection;
pub use spec::{build_components, build_components_at, build_wheel_contacts};
pub use wheel_contact::{BROADPHASE_MARGIN_M, PairReading, WheelContact};
pub use wheel_model::{WheelModelKind, WheelModelSpec, WheelParams};
