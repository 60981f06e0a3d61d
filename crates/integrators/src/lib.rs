//! roverdyn-integrators: time integrators for ODEs whose state is a configuration on a manifold
//! (joint angles, positions, unit quaternions) plus a Euclidean part (rates, auxiliary states).
//!
//! The simulator implements [`ManifoldOde`] and drives an [`Integrator`] one step at a time, so it
//! can sample output, check health and stop on divergence between steps:
//!
//! - [`IntegratorKind::SemiImplicitEuler`]: symplectic Euler, order 1, bounded energy error.
//! - [`IntegratorKind::Rk4`]: classic Runge–Kutta, order 4, in Runge–Kutta–Munthe-Kaas form.
//! - [`IntegratorKind::Dopri5`]: Dormand–Prince 5(4), adaptive, RKMK form.
//! - [`IntegratorKind::Etdrk4`]: Cox–Matthews exponential RK4: the stiff diagonal linear part
//!   the system declares ([`ManifoldOde::stiff_diagonal`]) exactly, the rest as RK4, with the
//!   energy its update removes reported as numerical dissipation.
//! - [`IntegratorKind::ImplicitEuler`]: semi-implicit Euler with the damping forces implicit
//!   (`(M + h·B) v̇ = f`, [`ManifoldOde::rates_implicit`]) and the stiff diagonal linearly
//!   implicit, order 1, with the energy its implicit terms remove reported as numerical
//!   dissipation.
//!
//! Every method combines tangent increments and moves with [`ManifoldOde::retract`]; the RK
//! methods correct stage slopes with [`ManifoldOde::dexp_inv`], so orientations stay on SO(3) and
//! the methods keep their order there. All work buffers are allocated when the integrator is
//! built; a step does not allocate.

mod dims;
mod dopri5;
mod error;
mod etdrk4;
mod implicit_euler;
mod integrator;
mod kind;
mod ode;
mod phi;
mod rk4;
mod rkmk;
mod semi_implicit_euler;
mod settings;
mod step_control;
mod step_info;

pub use dims::Dims;
pub use error::IntegrateError;
pub use integrator::{AdvanceInfo, Integrator};
pub use kind::{IntegratorKind, UnknownIntegrator};
pub use ode::ManifoldOde;
pub use settings::IntegratorSettings;
pub use step_info::StepInfo;
