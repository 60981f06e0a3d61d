//! roverdyn-multibody: rigid multibody dynamics in joint coordinates, with loop closures and a
//! port-Hamiltonian energy view.
//!
//! # Layout
//! An immutable [`Model`] (built and validated by [`ModelBuilder`]), a [`State`] `(t, q, v)`, and a
//! [`Workspace`] of scratch buffers. Algorithms are free functions, one per file, of the form
//! `algo(&Model, q, v, ..., &mut Workspace)`; they run the kinematics stages they need, and they
//! do not allocate. All spatial quantities inside are in the world frame at the world origin
//! (Pinocchio style), so composite and articulated inertias add without transforms.
//!
//! Topology: body `i` is moved by joint `i`; parents have smaller indices than children
//! ([`ModelBuilder::build`] sorts; map builder ids with [`Model::body_from_builder`] and
//! [`Model::joint_from_builder`], or look up by name). DoFs form a tree too (`dof_parent`),
//! which gives the mass matrix its branch-induced sparsity.
//!
//! # Conventions (docs/notation.md)
//! Twists `[ω; v]`, wrenches `[τ; f]`. A free joint has `q = [p; w x y z]` and `v = [ω_B; v_B]`
//! (the child's twist relative to the joint frame, in the child frame). Tangent coordinates for
//! integrators have length nv: free joints use `[ṗ = R v_B; ω_B]` (see [`config_rate`]).
//!
//! # Locks, damping and stops
//! A locked joint's DoFs are removed from the dynamics: their rows and columns of the mass
//! matrix become the identity with zero right-hand side (so `v̇ = 0`, exactly, with the sparsity
//! kept), their loop-Jacobian columns are zero, and [`config_rate`] gives them zero rate. The
//! state must carry zero velocity on locked DoFs ([`State::zero_locked_velocities`]).
//! Damping is viscous, `−c q̇`; stops are one-sided Kelvin–Voigt penalties (see [`stop_force`]).
//! [`forward_dynamics`] adds both to the applied efforts.
//!
//! # Loop closures
//! A spanning tree plus [`LoopSpec`]s (weld 6 rows, ball 3, revolute 5), solved through the
//! sparse LTL factor of M with Baumgarte stabilisation ([`Baumgarte`], default ω = 20 rad/s,
//! ζ = 1). Redundant rows (a planar four-bar closed by a revolute loop) are detected by pivoted
//! Cholesky and dropped. [`constraint_violation`] reports drift; [`project_positions`] and
//! [`project_velocities`] remove it.
//!
//! # Energy and ports
//! [`hamiltonian`] gives `H = T + V` (gravity and stop springs), [`generalised_momentum`] `p = M v`.
//! Joint ports ([`joint_port`]) pair effort with rate; frame ports ([`FramePort`]) pair a wrench
//! ([`ExternalWrench`], an input of every dynamics function) with the frame's twist
//! ([`frame_twist`]). [`forward_dynamics`] returns the [`PowerBalance`]:
//! `dH/dt = joint_ports_w + frame_ports_w + constraint_w − damping_w − stop_damping_w`.
//!
//! # API summary
//! - Build: `ModelBuilder::{new, set_gravity, set_gravity_schedule, set_baumgarte, add_body, add_joint, add_loop, build}`.
//! - Kinematics: [`forward_kinematics`], [`forward_velocities`], [`frame_jacobian`],
//!   [`point_jacobian`], [`add_frame_generalised_force`], [`frame_twist`].
//! - Dynamics: [`rnea`], [`mass_matrix`], [`aba`], [`cholesky_forward_dynamics`],
//!   [`forward_dynamics`] (passive forces + loops + power terms; the simulator's call),
//!   [`passive_forces`].
//! - Loops: [`constraint_violation`], [`loop_wrench`], [`project_positions`],
//!   [`project_velocities`].
//! - Manifold: [`config_rate`], [`retract`], [`dexp_inv`].
//! - Energy: [`hamiltonian`], [`generalised_momentum`], [`stops_potential_energy`].

mod aba;
mod builder;
mod constrained;
mod crba;
mod damping;
mod energy;
mod error;
mod forward_dynamics;
mod gravity_schedule;
mod ids;
mod jacobian;
mod joint;
mod joint_frame;
mod kinematics;
mod loop_constraints;
mod loops;
mod ltl;
mod manifold;
mod model;
mod passive;
mod pivoted_cholesky;
mod ports;
mod projection;
mod rnea;
mod spd_inverse6;
mod state;
mod workspace;

pub use aba::aba;
pub use builder::ModelBuilder;
pub use crba::mass_matrix;
pub use damping::{BodyDamper, Dampers, damping_form};
pub use energy::{
    Energy, first_moment_w, generalised_momentum, hamiltonian, hamiltonian_after_kinematics,
};
pub use error::{BuildError, DynamicsError};
pub use forward_dynamics::{
    cholesky_forward_dynamics, forward_dynamics, forward_dynamics_after_kinematics,
    forward_dynamics_implicit_after_kinematics,
};
pub use gravity_schedule::GravitySchedule;
pub use ids::{BodyId, JointId, LoopId};
pub use jacobian::{add_frame_generalised_force, frame_jacobian, point_jacobian};
pub use joint::{JointKind, JointSpec, JointStop};
pub use kinematics::{forward_kinematics, forward_velocities};
pub use loop_constraints::{ConstraintViolation, loop_wrench};
pub use loops::{LoopKind, LoopSpec};
pub use manifold::{config_rate, dexp_inv, retract};
pub use model::{Baumgarte, Joint, Model};
pub use passive::{
    PassivePower, passive_forces, stop_damping_slope, stop_energy, stop_force,
    stops_potential_energy,
};
pub use ports::{
    Expressed, ExternalWrench, FramePort, JointPortReading, PowerBalance, frame_port_power,
    frame_twist, joint_port,
};
pub use projection::{
    constraint_violation, constraint_violation_after_kinematics, project_positions,
    project_velocities,
};
pub use rnea::rnea;
pub use state::State;
pub use workspace::Workspace;
