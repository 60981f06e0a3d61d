//! What one integrator step reports: the step taken, its cost and its error estimate.

/// What one call to [`Integrator::step`](crate::Integrator::step) did.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepInfo {
    /// The step actually taken [s]. Fixed-step methods take exactly the requested step.
    pub dt: f64,
    /// Attempts rejected by the error control before this step was accepted.
    pub rejected: u32,
    /// Calls to [`ManifoldOde::rates`](crate::ManifoldOde::rates) (including the starting-step estimate).
    pub evaluations: u32,
    /// The scaled error estimate of the accepted step (`≤ 1`), for adaptive methods.
    pub error_norm: Option<f64>,
    /// The step the method would take next if not limited [s]. Equals `dt` for fixed-step methods.
    pub next_dt: f64,
    /// Energy the step's exponential or implicit update removed beyond what its stages booked
    /// [J] ([`crate::IntegratorKind::Etdrk4`], [`crate::IntegratorKind::ImplicitEuler`]); 0 for
    /// the explicit methods.
    pub numerical_dissipation_j: f64,
}

impl StepInfo {
    /// The report of a fixed step.
    pub(crate) fn fixed(dt: f64, evaluations: u32) -> Self {
        Self {
            dt,
            rejected: 0,
            evaluations,
            error_norm: None,
            next_dt: dt,
            numerical_dissipation_j: 0.0,
        }
    }
}
