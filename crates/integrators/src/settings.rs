//! The settings an integrator is built from: the method and its tolerances.

use crate::error::IntegrateError;
use crate::kind::IntegratorKind;

/// The settings an integrator is built from.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IntegratorSettings {
    /// Which method.
    pub kind: IntegratorKind,
    /// Relative tolerance of the adaptive method (ignored by fixed-step methods).
    pub rtol: f64,
    /// Absolute tolerance of the adaptive method (ignored by fixed-step methods).
    pub atol: f64,
    /// Smallest step the adaptive method may take before it reports
    /// [`IntegrateError::StepSizeTooSmall`] [s].
    pub min_step_s: f64,
    /// First step of the adaptive method [s]; `None` chooses it from the tolerances and the
    /// rates (Hairer, Nørsett & Wanner 1993, p. 169).
    pub initial_step_s: Option<f64>,
}

impl IntegratorSettings {
    /// Settings for `kind` with the default tolerances.
    pub fn new(kind: IntegratorKind) -> Self {
        Self {
            kind,
            ..Self::default()
        }
    }

    /// Checks that the tolerances and the minimum step are usable.
    pub fn validate(&self) -> Result<(), IntegrateError> {
        let positive = |field, value: f64| {
            if value > 0.0 && value.is_finite() {
                Ok(())
            } else {
                Err(IntegrateError::InvalidSettings {
                    field,
                    reason: "must be positive and finite",
                    value,
                })
            }
        };
        positive("rtol", self.rtol)?;
        positive("atol", self.atol)?;
        positive("min_step_s", self.min_step_s)?;
        match self.initial_step_s {
            Some(h) => positive("initial_step_s", h),
            None => Ok(()),
        }
    }
}

impl Default for IntegratorSettings {
    /// RK4 with `rtol = 1e-6`, `atol = 1e-9`, a minimum step of `1e-12 s` and an automatic
    /// first step.
    fn default() -> Self {
        Self {
            kind: IntegratorKind::Rk4,
            rtol: 1e-6,
            atol: 1e-9,
            min_step_s: 1e-12,
            initial_step_s: None,
        }
    }
}
