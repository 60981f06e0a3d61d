//! Contact between two smooth surfaces: surface 1 (terrain or obstacle, frame 1) and surface 2
//! (wheel, frame 2), placed by the relative pose `X_12`.
//!
//! The contact coordinates are the seed's six numbers (§3.3, Fig. 4 right): the parameters
//! (u₁, v₁) of the candidate point on surface 1, (u₂, v₂) on surface 2, the relative angle ψ
//! between the two Gauss frames and the signed distance d along the normal of surface 1
//! (negative when the bodies overlap). At a solution the outward normals are opposite
//! (`z₂ = −z₁`), so for separated bodies the two z axes point towards each other, and
//! `x₂ = cos ψ x₁ − sin ψ y₁`, `y₂ = −sin ψ x₁ − cos ψ y₁` (Montana 1988).
//!
//! - [`initial_contact`]: the global closest pair, seed eq. (3)/B.17 (Nelder–Mead multi-start,
//!   then Newton).
//! - [`project`]: closest-point projection by Newton, warm-started (tracking method b).
//! - [`sphere_contact`]: the same pair for a sphere wheel, by projecting its centre (closed
//!   form on planes; on a horizontal plane the whole record too, `sphere_on_plane`; elsewhere the
//!   sphere's half of the record, `sphere_on_surface`).
//! - [`point_foot`]: the foot of the perpendicular from a point (a sphere's centre), shared by
//!   sphere wheels and the contact spheres of other bodies (on a terrain by Newton on its
//!   height jet alone, `height_field_foot`).
//! - [`contact_rate`]: Montana's contact equations generalised to separated surfaces
//!   (Visser, Stramigioli & Heemskerk 2002), tracking method a.
//! - [`WheelContacts`]: one wheel against a terrain and any number of obstacles (seed B.3).

mod closest_point;
mod height_field_foot;
mod initial_contact;
mod kinematics;
mod pair;
mod point_foot;
mod sphere_contact;
mod sphere_on_plane;
mod sphere_on_surface;
mod wheel_contacts;

pub use closest_point::{ProjectionOptions, project, project_settled};
pub use height_field_foot::FootJet;
pub use initial_contact::{InitialContactOptions, initial_contact};
pub use kinematics::{ContactRate, contact_rate, pose_from_coords};
pub use pair::{ContactCoords, ContactSolution, relative_curvature_min};
pub use point_foot::{Foot, cold_start, foot_in_closed_form, point_foot};
pub use sphere_contact::{SphereContact, sphere_contact, sphere_contact_with};
pub use wheel_contacts::{ActiveContact, Environment, TrackingMethod, WheelContacts};
