//! roverdyn-statics: the quasi-static tip-over prediction of a rover with passive pivots.
//!
//! # The question
//! A mechanism stands on a plane on wheel contact points ([`StandingRover`]). As the slope θ
//! rises at heading ψ (the downhill direction's azimuth in the rover's frame, counter-clockwise
//! from its forward axis; the same convention as `roverdyn stability` and the gravity schedule),
//! at which θ does it lose its support, and in which order do the wheels lift off?
//!
//! # The model
//! - Quasi-static: the configuration q is the one given until a stop re-seats the rover (see
//!   below); tilting gravity by θ is the same experiment as tilting the ground.
//! - Without springs, every contact force is parallel to gravity, `N_i u` with `u = −g/|g|` and `N_i ≥ 0`. This
//!   is the limit of every contact working at the same friction utilisation (wheels locked,
//!   friction high, as in the seed's §4.1), and it is what makes a passive bogie's resultant
//!   pass through its pivot axis: a bogie acts on the chassis at its pivot axis projected along
//!   g onto the ground, the classic effective-support-point construction. The rover tips over
//!   an edge of the polygon of those points, as a rigid vehicle tips over an edge of its
//!   support polygon (Papadopoulos & Rey 1996, "A new measure of tipover stability margin for
//!   mobile manipulators", Proc. IEEE ICRA, 3111–3116). Writing it by virtual work for any
//!   mechanism, so that the pivots need no special case, is ours.
//! - The equations ([`equations`]): for every virtual motion δq compatible with the loop
//!   closures and the held joints (the null space of the loop-constraint Jacobian in the
//!   unlocked DoFs, the free joint's six included), `Σ_i N_i u·δp_i + Σ_b m_b g·δc_b = 0`. The
//!   free joint's motions along which gravity does no work (translations across g, rotation
//!   about g) give trivial rows. A statically determinate rover (Type-E: 1 + 2 + 3 pivot rows
//!   = 6 equations for 6 wheels) has unique loads; an indeterminate one gets the least-norm
//!   loads ([`loads`] explains why that is the equal-stiffness compliant answer for a rigid
//!   chassis).
//! - On contact springs ([`Support::on_springs`], [`ContactSprings`]) the rover is the
//!   simulated experiment's, and both [`loads`] and [`tipover`] follow its equilibrium on them
//!   (see below).
//! - As θ grows, a load reaches zero and that wheel lifts (with every wheel whose load would
//!   reach zero within 0.1° more). If the wheels still down cannot hold the rover, it moves
//!   along the motion gravity drives until a passive joint meets its stop, which then holds it
//!   at its limit; the rover is re-seated on its wheels in that shape (contact points moving
//!   round the rims) and the sweep goes on (`stance`). A passive joint with no wheel down
//!   beyond it, or with no stop, is held where it is. The slope at which no stop catches the
//!   rover before its chassis has turned [`TIP_ROTATION_RAD`] is the tip-over angle
//!   ([`tipover`]), edges found to 1e-9 rad by bisection.
//!
//! # On the experiment's own springs, along the path
//! [`tipover_along_path`] (`path`) drops the rule that the rover stands in the shape it was
//! given: it follows the rover's equilibrium on its contact springs as the slope rises, with the
//! tangential springs' stretch carried from shape to shape and slid at Coulomb's circle, and the
//! pivots on the model's penalty stops. A mode that a lifted wheel frees is then resisted by the
//! preload the other springs already hold, which a small-displacement balance started unloaded
//! in each shape (session 8's, removed) lacked: Type-E at ψ = 15° gave 54.4° that way, 47.3°
//! here, 47.2° simulated. It is what `roverdyn stability` sets beside the simulation.
//!
//! # API
//! [`loads`] at one gravity, [`tipover`] at one heading, [`tipover_along_path`] at one heading
//! on springs; [`Support::sphere_on_plane`] places a sphere wheel's contact point (its centre
//! minus r n).

mod equations;
mod error;
mod loads;
mod margin;
mod motions;
mod path;
mod rover;
mod stance;
mod tipover;

pub use error::StaticsError;
pub use loads::loads;
pub use path::tipover_along_path;
pub use rover::{ContactSprings, StandingRover, Support};
pub use stance::TIP_ROTATION_RAD;
pub use tipover::{Liftoff, TipoverPrediction, tipover};
