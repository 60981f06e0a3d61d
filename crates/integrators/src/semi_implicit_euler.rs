//! Semi-implicit (symplectic) Euler on `manifold × ℝⁿ`.
//!
//! ```text
//! x₊ = x + h · ẋ(t, q, x)
//! q₊ = q ⊕ h · q̇(t, q, x₊)
//! ```
//!
//! For a separable mechanical system (`x` = rates, `q̇` depending on `x` only) this is the
//! symplectic Euler method (Hairer, Lubich & Wanner 2006, Geometric Numerical Integration,
//! Thm. VI.3.3): first order, but with energy error bounded for all time instead of drifting.

use crate::dims::{Dims, all_finite};
use crate::error::IntegrateError;
use crate::ode::ManifoldOde;
use crate::step_info::StepInfo;
use nalgebra::DVector;

/// The semi-implicit Euler method with its preallocated buffers.
#[derive(Clone, Debug)]
pub struct SemiImplicitEuler {
    dims: Dims,
    dq: DVector<f64>,
    dx: DVector<f64>,
    q_new: DVector<f64>,
    x_new: DVector<f64>,
}

impl SemiImplicitEuler {
    /// Allocates buffers for a system of the given sizes.
    pub fn new(dims: Dims) -> Self {
        Self {
            dims,
            dq: DVector::zeros(dims.nt),
            dx: DVector::zeros(dims.nx),
            q_new: DVector::zeros(dims.nq),
            x_new: DVector::zeros(dims.nx),
        }
    }

    /// Advances `(q, x)` from `t` by exactly `dt`. On error `q` and `x` are unchanged.
    pub fn step<S: ManifoldOde + ?Sized>(
        &mut self,
        sys: &mut S,
        t: f64,
        q: &mut DVector<f64>,
        x: &mut DVector<f64>,
        dt: f64,
    ) -> Result<StepInfo, IntegrateError> {
        self.dims.check_call(sys, t, q, x, dt)?;
        sys.rates(t, q, x, &mut self.dq, &mut self.dx);
        self.x_new.copy_from(x);
        self.x_new.axpy(dt, &self.dx, 1.0);
        let mut evaluations = 1;
        // The configuration moves with the updated rates; that ordering is what makes it symplectic.
        if !sys.config_rate(t, q, &self.x_new, &mut self.dq) {
            sys.rates(t, q, &self.x_new, &mut self.dq, &mut self.dx);
        }
        evaluations += 1;
        self.dq.scale_mut(dt);
        sys.retract(q, &self.dq, &mut self.q_new);
        if !all_finite(&self.q_new, &self.x_new) {
            return Err(IntegrateError::NonFinite { t, dt });
        }
        q.copy_from(&self.q_new);
        x.copy_from(&self.x_new);
        Ok(StepInfo::fixed(dt, evaluations))
    }
}
