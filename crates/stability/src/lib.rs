//! roverdyn-stability: the seed's static-stability study (Poulakis 2007, §4.1) in every
//! heading.
//!
//! - [`Rover::from_spec`] makes the stability variant of any rover scenario at the spec level
//!   ([`variant`]): a plane at the terrain's base height, no obstacles, `rigid` wheels with
//!   friction [`variant::FRICTION_COEFFICIENT`] and critically damped normal springs, every
//!   drive and steer joint locked, no drivetrain, locomotion or servos; `[[contact.bodies]]`
//!   stay. [`Rover::with_com_height`] moves the centre of mass (conventions file).
//! - Slope and heading are gravity tilted by the `[gravity_schedule]` (θ towards the downhill
//!   azimuth ψ, in the rover's frame at yaw 0).
//! - [`find_tipover`] brackets θ_tip with a ramp and bisects settled runs to
//!   [`search::RESOLUTION_DEG`] ([`search`]); a run has tipped when the chassis has turned
//!   [`watch::TIP_ROTATION_RAD`] from its start, or every wheel's contact point has moved
//!   [`watch::SLIDE_RADII`] of its radius (slid or fell along the plane) ([`watch`]).
//! - [`run_study`] runs every heading at every height on a rayon pool ([`sweep`]);
//!   [`output`] writes the tables, [`plots`] the figures.

pub mod analytic;
mod com_height;
mod error;
pub mod headings;
pub mod output;
pub mod plots;
pub mod search;
pub mod sweep;
pub mod trial;
pub mod variant;
pub mod watch;

pub use com_height::Start;
pub use error::StabilityError;
pub use search::{HeadingResult, Status, find_tipover};
pub use sweep::{Study, run_study};
pub use trial::{Procedure, Profile, Trial, Verdict};
pub use variant::Rover;

/// A settled run at `slope_deg` towards `heading_deg` with its samples kept: the seed's Fig. 8
/// experiment.
pub fn history_run(
    rover: &Rover,
    procedure: &Procedure,
    heading_deg: f64,
    slope_deg: f64,
) -> Trial {
    let profile = Profile::settled(procedure, roverdyn_units::rad_from_deg(slope_deg), None);
    trial::run(
        rover,
        procedure,
        &profile,
        roverdyn_units::rad_from_deg(heading_deg),
        true,
    )
}
