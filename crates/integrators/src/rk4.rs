//! The classic fourth-order Runge–Kutta method in Munthe-Kaas form.
//!
//! Tableau: Kutta (1901); Hairer, Nørsett & Wanner (1993), Table II.1.2, left. On a Lie group the
//! stages are combined with [`crate::ode::ManifoldOde::retract`] and corrected with `dexp⁻¹`
//! (see [`crate::rkmk`]), which keeps the method fourth order.

use crate::dims::{Dims, all_finite};
use crate::error::IntegrateError;
use crate::ode::ManifoldOde;
use crate::rkmk::RkmkStages;
use crate::step_info::StepInfo;
use nalgebra::DVector;

/// Nodes `cᵢ`.
const C: [f64; 4] = [0.0, 0.5, 0.5, 1.0];
/// Below-diagonal rows `aᵢⱼ`, `j < i`.
const A: [&[f64]; 4] = [&[], &[0.5], &[0.0, 0.5], &[0.0, 0.0, 1.0]];
/// Weights `bᵢ`.
const B: [f64; 4] = [1.0 / 6.0, 1.0 / 3.0, 1.0 / 3.0, 1.0 / 6.0];

/// RK4 (RKMK form) with its preallocated stages.
#[derive(Clone, Debug)]
pub struct Rk4 {
    dims: Dims,
    stages: RkmkStages,
    q_new: DVector<f64>,
}

impl Rk4 {
    /// Allocates buffers for a system of the given sizes.
    pub fn new(dims: Dims) -> Self {
        Self {
            dims,
            stages: RkmkStages::new(4, dims.nq, dims.nt, dims.nx),
            q_new: DVector::zeros(dims.nq),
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
        let s = &mut self.stages;
        s.eval_first(sys, t, q, x);
        for i in 1..4 {
            s.eval_stage(sys, t + C[i] * dt, dt, i, A[i], q, x);
        }
        s.increment(dt, &B, x);
        sys.retract(q, &s.u, &mut self.q_new);
        if !all_finite(&self.q_new, &s.x_stage) {
            return Err(IntegrateError::NonFinite { t, dt });
        }
        q.copy_from(&self.q_new);
        x.copy_from(&s.x_stage);
        Ok(StepInfo::fixed(dt, 4))
    }
}
