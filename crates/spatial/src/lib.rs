//! roverdyn-spatial: screw theory on SE(3) for the roverdyn multibody engine.
//!
//! Conventions follow `docs/notation.md`:
//! - [`Pose`] `X_AB` maps coordinates in B to coordinates in A (`p_A = X_AB * p_B`).
//! - [`Twist`] is stored `[ω; v]`, [`Wrench`] is stored `[τ; f]`.
//! - [`Wrench::power`] is the one pairing between them (effort × flow of a power bond).
//! - [`SpatialInertia`] keeps mass, first moment and rotational inertia about the frame origin,
//!   so that inertias of different bodies expressed in one frame simply add.
//!
//! Public API summary:
//! - `Pose::{identity, new, from_quaternion, from_translation, from_axis_angle, inverse, * ,
//!   transform_point, transform_vector, ad_twist, ad_twist_inv, ad_wrench, ad_wrench_inv,
//!   adjoint_matrix, coadjoint_matrix, quaternion}`.
//! - `Twist::{new, zero, angular, linear, ad, ad_star, ad_matrix}`, `Wrench::{new, zero, torque,
//!   force, power}`.
//! - `SpatialInertia::{new, point_mass, zero, mass, first_moment, com, inertia_origin,
//!   inertia_com, matrix, momentum, kinetic_energy, transform}`.
//! - `exp`/`log` on SE(3); `so3_exp`, `so3_log`, `so3_left_jacobian`, `so3_left_jacobian_inv`,
//!   `so3_dexp_inv` on SO(3); `skew`.

mod duality;
mod inertia;
mod pose;
mod se3;
mod so3;
mod twist;
mod wrench;

pub use inertia::SpatialInertia;
pub use pose::Pose;
pub use se3::{exp, log};
pub use so3::{skew, so3_dexp_inv, so3_exp, so3_left_jacobian, so3_left_jacobian_inv, so3_log};
pub use twist::Twist;
pub use wrench::Wrench;
