//! Semi-implicit Euler with the damping forces taken implicitly (MuJoCo's `implicitfast`:
//! Todorov, Erez & Tassa 2012; MuJoCo documentation, "Numerical integration").
//!
//! ```text
//! (M + h·B) v̇ = f(t, q, x)                 B = −∂f/∂v, Coriolis derivatives dropped
//! v₊ = v + h·v̇
//! xᵢ₊ = xᵢ + h·ẋᵢ / (1 − h·λᵢ)              auxiliary states with a stiff diagonal λᵢ
//! q₊ = q ⊕ h·q̇(t, q, x₊)
//! ```
//!
//! The first line is one Newton iteration of backward Euler on `v` for forces linear in `v`
//! (Hairer & Wanner 1996, *Solving ODEs II*, §IV.7, linearly implicit Euler): a damper `c` on a
//! mass `m` gives `v₊ = v / (1 + h c/m)`, stable and monotone for every `h`, where explicit
//! Euler needs `h c/m < 2`. The stiff component states ([`ManifoldOde::stiff_diagonal`]: motor
//! windings) take the same linearly implicit step on their diagonal. The configuration then
//! moves with the new rates, as in [`crate::semi_implicit_euler`], so the method is that one
//! when `B = 0` and `λ = 0`, and it is first order.
//!
//! **Energy book-keeping.** The audit integrates the dampers' power at `v` (explicit Euler on
//! the audit states). The implicit update adds to the forces the term `−h·B v̇`, whose work no
//! stage booked; along the step, at the mean rate `v̄ = (v + v₊)/2`, it removes
//! `h²·v̄ᵀ B v̇`. A stiff store `Hᵢ = wᵢ xᵢ²/2` gains `wᵢ(xᵢ₊² − xᵢ²)/2` where the stage booked
//! `h·wᵢ xᵢ ẋᵢ`, and the difference is booked as for [`crate::etdrk4`]. Their sum is the step's
//! numerical dissipation ([`StepInfo::numerical_dissipation_j`]); it is `O(h²)` per step, so
//! it vanishes as `h → 0`.
//!
//! **Components taken linearly implicitly.** A system may give, inside its implicit rates, the
//! rates of a linearly implicit step of some of its auxiliary states coupled to the joint rates
//! (a drivetrain's windings, rotors, shaft springs and controllers:
//! [`ManifoldOde::implicit_stiff_diagonal`] then leaves them out of the diagonal above, and
//! [`ManifoldOde::implicit_defect_j`] books what that update removed).

use crate::dims::{Dims, all_finite};
use crate::error::IntegrateError;
use crate::ode::ManifoldOde;
use crate::step_info::StepInfo;
use nalgebra::DVector;

/// The implicit-damping Euler method with its preallocated buffers.
#[derive(Clone, Debug)]
pub struct ImplicitEuler {
    dims: Dims,
    dq: DVector<f64>,
    dx: DVector<f64>,
    q_new: DVector<f64>,
    x_new: DVector<f64>,
    /// The stiff diagonal read at the step's start, and its stores' energy weights.
    lambda: DVector<f64>,
    weight: DVector<f64>,
    /// `v̄ = (v + v₊)/2`, length `nt`.
    v_mean: DVector<f64>,
}

impl ImplicitEuler {
    /// Allocates buffers for a system of the given sizes.
    pub fn new(dims: Dims) -> Self {
        Self {
            dims,
            dq: DVector::zeros(dims.nt),
            dx: DVector::zeros(dims.nx),
            q_new: DVector::zeros(dims.nq),
            x_new: DVector::zeros(dims.nx),
            lambda: DVector::zeros(dims.nx),
            weight: DVector::zeros(dims.nx),
            v_mean: DVector::zeros(dims.nt),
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
        sys.implicit_stiff_diagonal(x, &mut self.lambda, &mut self.weight);
        let implicit = sys.rates_implicit(t, q, x, dt, &mut self.dq, &mut self.dx);
        if !implicit {
            sys.rates(t, q, x, &mut self.dq, &mut self.dx);
        }
        let stores = self.update_rates(dt, x);
        let damping = if implicit {
            self.damping_defect(sys, dt, x) + sys.implicit_defect_j()
        } else {
            0.0
        };
        // The configuration moves with the updated rates, as in semi-implicit Euler.
        if !sys.config_rate(t, q, &self.x_new, &mut self.dq) {
            sys.rates(t, q, &self.x_new, &mut self.dq, &mut self.dx);
        }
        self.dq.scale_mut(dt);
        sys.retract(q, &self.dq, &mut self.q_new);
        if !all_finite(&self.q_new, &self.x_new) {
            return Err(IntegrateError::NonFinite { t, dt });
        }
        q.copy_from(&self.q_new);
        x.copy_from(&self.x_new);
        Ok(StepInfo {
            numerical_dissipation_j: damping + stores,
            ..StepInfo::fixed(dt, 2)
        })
    }

    /// `x₊ = x + h ẋ`, linearly implicit on the stiff diagonal, into `x_new`; returns the stiff
    /// stores' energy defect `Σ h wᵢ xᵢ ẋᵢ − wᵢ(xᵢ₊² − xᵢ²)/2`.
    fn update_rates(&mut self, h: f64, x: &DVector<f64>) -> f64 {
        let mut defect = 0.0;
        let rates = self
            .dx
            .iter()
            .zip(self.lambda.iter())
            .zip(self.weight.iter());
        for ((out, &xi), ((&rate, &l), &w)) in self.x_new.iter_mut().zip(x.iter()).zip(rates) {
            if l == 0.0 {
                *out = xi + h * rate;
            } else {
                let next = xi + h * rate / (1.0 - h * l);
                defect += h * w * xi * rate - 0.5 * w * (next * next - xi * xi);
                *out = next;
            }
        }
        defect
    }

    /// The energy the implicit damping term `−h B v̇` removed along the step, `h² v̄ᵀ B v̇`.
    fn damping_defect<S: ManifoldOde + ?Sized>(
        &mut self,
        sys: &S,
        h: f64,
        x: &DVector<f64>,
    ) -> f64 {
        let nt = self.dims.nt;
        for ((m, &v), &v_new) in self.v_mean.iter_mut().zip(x.iter()).zip(self.x_new.iter()) {
            *m = 0.5 * (v + v_new);
        }
        let vdot = &self.dx.as_slice()[..nt];
        h * h * sys.damping_form(self.v_mean.as_slice(), vdot)
    }
}
