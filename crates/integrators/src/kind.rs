//! The integrator a scenario selects by name.

use serde::{Deserialize, Serialize};
use std::fmt;
use std::str::FromStr;

/// Which time integrator advances the state.
///
/// Serialised as `"semi-implicit-euler"`, `"rk4"`, `"dopri5"`, `"etdrk4"` or `"implicit-euler"`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum IntegratorKind {
    /// Semi-implicit (symplectic) Euler, first order, fixed step: `x` first, then `q` with the
    /// new `x`.
    #[serde(rename = "semi-implicit-euler")]
    SemiImplicitEuler,
    /// Classic fourth-order Runge–Kutta in Munthe-Kaas (RKMK) form, fixed step.
    #[serde(rename = "rk4")]
    Rk4,
    /// Dormand–Prince 5(4) in RKMK form, adaptive step with `rtol`/`atol`.
    #[serde(rename = "dopri5")]
    Dopri5,
    /// Cox–Matthews exponential RK4, fixed step: the system's stiff diagonal linear part
    /// (motor windings) exactly, everything else as RK4 (RKMK form).
    #[serde(rename = "etdrk4")]
    Etdrk4,
    /// Semi-implicit Euler with the damping forces implicit (MuJoCo's `implicitfast`): the
    /// rates solve `(M + h·B) v̇ = f` with the system's damping matrix `B`, and the stiff
    /// diagonal states take a linearly implicit step; first order, fixed step.
    #[serde(rename = "implicit-euler")]
    ImplicitEuler,
}

impl IntegratorKind {
    /// Every kind, in the order the documentation lists them.
    pub const ALL: [IntegratorKind; 5] = [
        IntegratorKind::SemiImplicitEuler,
        IntegratorKind::Rk4,
        IntegratorKind::Dopri5,
        IntegratorKind::Etdrk4,
        IntegratorKind::ImplicitEuler,
    ];

    /// The name used in scenario files and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            IntegratorKind::SemiImplicitEuler => "semi-implicit-euler",
            IntegratorKind::Rk4 => "rk4",
            IntegratorKind::Dopri5 => "dopri5",
            IntegratorKind::Etdrk4 => "etdrk4",
            IntegratorKind::ImplicitEuler => "implicit-euler",
        }
    }

    /// True for methods that choose their own step size from `rtol`/`atol`.
    pub fn is_adaptive(self) -> bool {
        matches!(self, IntegratorKind::Dopri5)
    }

    /// True for methods whose update removes energy that their stages did not book, reported
    /// as [`crate::StepInfo::numerical_dissipation_j`] (the exponential and implicit methods).
    pub fn books_numerical_dissipation(self) -> bool {
        matches!(self, IntegratorKind::Etdrk4 | IntegratorKind::ImplicitEuler)
    }

    /// The classical order of convergence of the method's propagated solution.
    pub fn order(self) -> u32 {
        match self {
            IntegratorKind::SemiImplicitEuler | IntegratorKind::ImplicitEuler => 1,
            IntegratorKind::Rk4 | IntegratorKind::Etdrk4 => 4,
            IntegratorKind::Dopri5 => 5,
        }
    }
}

impl fmt::Display for IntegratorKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// The error of parsing an unknown integrator name.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error(
    "unknown integrator {given:?}, expected one of \"semi-implicit-euler\", \"rk4\", \"dopri5\", \"etdrk4\", \"implicit-euler\""
)]
pub struct UnknownIntegrator {
    /// The name that was given.
    pub given: String,
}

impl FromStr for IntegratorKind {
    type Err = UnknownIntegrator;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        IntegratorKind::ALL
            .into_iter()
            .find(|k| k.name() == s)
            .ok_or_else(|| UnknownIntegrator {
                given: s.to_owned(),
            })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Deserialize)]
    struct Wrapper {
        integrator: IntegratorKind,
    }

    #[test]
    fn names_round_trip_through_serde_and_from_str() {
        for kind in IntegratorKind::ALL {
            let w: Wrapper = toml::from_str(&format!("integrator = \"{kind}\"")).unwrap();
            assert_eq!(w.integrator, kind);
            assert_eq!(kind.name().parse::<IntegratorKind>().unwrap(), kind);
        }
    }

    #[test]
    fn unknown_names_are_rejected() {
        assert!(toml::from_str::<Wrapper>("integrator = \"rk45\"").is_err());
        assert!("Euler".parse::<IntegratorKind>().is_err());
    }
}
