//! One stepping interface over all methods, chosen at run time by [`IntegratorKind`].

use crate::dims::Dims;
use crate::dopri5::Dopri5;
use crate::error::IntegrateError;
use crate::etdrk4::Etdrk4;
use crate::implicit_euler::ImplicitEuler;
use crate::kind::IntegratorKind;
use crate::ode::ManifoldOde;
use crate::rk4::Rk4;
use crate::semi_implicit_euler::SemiImplicitEuler;
use crate::settings::IntegratorSettings;
use crate::step_info::StepInfo;
use nalgebra::DVector;

/// A time integrator for a [`ManifoldOde`], with all its work buffers allocated up front.
#[derive(Clone, Debug)]
pub struct Integrator {
    kind: IntegratorKind,
    method: Method,
}

#[derive(Clone, Debug)]
enum Method {
    SemiImplicitEuler(SemiImplicitEuler),
    Rk4(Box<Rk4>),
    Dopri5(Box<Dopri5>),
    Etdrk4(Box<Etdrk4>),
    ImplicitEuler(ImplicitEuler),
}

impl Integrator {
    /// Builds the integrator `settings.kind` for systems of sizes `dims`.
    pub fn new(settings: &IntegratorSettings, dims: Dims) -> Result<Self, IntegrateError> {
        settings.validate()?;
        let method = match settings.kind {
            IntegratorKind::SemiImplicitEuler => {
                Method::SemiImplicitEuler(SemiImplicitEuler::new(dims))
            }
            IntegratorKind::Rk4 => Method::Rk4(Box::new(Rk4::new(dims))),
            IntegratorKind::Dopri5 => Method::Dopri5(Box::new(Dopri5::new(dims, settings))),
            IntegratorKind::Etdrk4 => Method::Etdrk4(Box::new(Etdrk4::new(dims))),
            IntegratorKind::ImplicitEuler => Method::ImplicitEuler(ImplicitEuler::new(dims)),
        };
        Ok(Self {
            kind: settings.kind,
            method,
        })
    }

    /// Builds the integrator sized for `sys`.
    pub fn for_system<S: ManifoldOde + ?Sized>(
        settings: &IntegratorSettings,
        sys: &S,
    ) -> Result<Self, IntegrateError> {
        Self::new(settings, Dims::of(sys))
    }

    /// The method this integrator runs.
    pub fn kind(&self) -> IntegratorKind {
        self.kind
    }

    /// Advances `(q, x)` from time `t` by one step and reports the step taken.
    ///
    /// Fixed-step methods take exactly `dt`. The adaptive method takes one accepted step of at most
    /// `dt`, choosing its own size from the tolerances; advance `t` by [`StepInfo::dt`]. On error
    /// `q` and `x` are left as they were, so the caller keeps the last good state. No allocation.
    pub fn step<S: ManifoldOde + ?Sized>(
        &mut self,
        sys: &mut S,
        t: f64,
        q: &mut DVector<f64>,
        x: &mut DVector<f64>,
        dt: f64,
    ) -> Result<StepInfo, IntegrateError> {
        match &mut self.method {
            Method::SemiImplicitEuler(m) => m.step(sys, t, q, x, dt),
            Method::Rk4(m) => m.step(sys, t, q, x, dt),
            Method::Dopri5(m) => m.step(sys, t, q, x, dt),
            Method::Etdrk4(m) => m.step(sys, t, q, x, dt),
            Method::ImplicitEuler(m) => m.step(sys, t, q, x, dt),
        }
    }

    /// Steps from `*t` until exactly `t_end`, with steps of at most `dt` (fixed-step methods use
    /// `dt` and shorten the last step to land on `t_end`). Updates `*t` as it goes, so after an
    /// error `(*t, q, x)` is the last good state. Returns the number of steps and rejections.
    pub fn advance_to<S: ManifoldOde + ?Sized>(
        &mut self,
        sys: &mut S,
        t: &mut f64,
        q: &mut DVector<f64>,
        x: &mut DVector<f64>,
        t_end: f64,
        dt: f64,
    ) -> Result<AdvanceInfo, IntegrateError> {
        let mut info = AdvanceInfo::default();
        // A remainder below this is round-off in the sum of steps, not a step to take.
        let tiny = 64.0 * f64::EPSILON * t_end.abs().max(dt);
        while t_end - *t > tiny {
            let h = dt.min(t_end - *t);
            let s = self.step(sys, *t, q, x, h)?;
            *t = if s.dt == t_end - *t { t_end } else { *t + s.dt };
            info.steps += 1;
            info.rejected += u64::from(s.rejected);
            info.evaluations += u64::from(s.evaluations);
        }
        Ok(info)
    }

    /// The step the adaptive method will try next, once it has taken a step [s]; `None` for
    /// fixed-step methods.
    pub fn proposed_step(&self) -> Option<f64> {
        match &self.method {
            Method::Dopri5(m) => m.proposed_step(),
            _ => None,
        }
    }

    /// Forgets any state carried between steps (the adaptive method's step proposal and reused
    /// first stage). Call it after a discontinuous change of the system.
    pub fn reset(&mut self) {
        if let Method::Dopri5(m) = &mut self.method {
            m.reset();
        }
    }
}

/// Totals of [`Integrator::advance_to`].
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct AdvanceInfo {
    /// Accepted steps.
    pub steps: u64,
    /// Rejected attempts.
    pub rejected: u64,
    /// Rate evaluations.
    pub evaluations: u64,
}
