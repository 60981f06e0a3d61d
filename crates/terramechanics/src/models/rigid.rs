//! `rigid`: Coulomb friction with Kelvin-Voigt springs on undeformable ground.

use super::contact::{ContactInput, ContactOutput, WheelState};
use super::tangential_spring::{self as spring, Coupling, KelvinVoigt};
use crate::error::{TerraError, non_negative, positive};

/// Coulomb friction (isotropic, capacity μ Fn) on stuck-slip tangential springs, and a
/// Kelvin-Voigt normal force (seed eq. 4).
#[derive(Debug, Clone, PartialEq)]
pub struct RigidModel {
    normal: KelvinVoigt,
    tangential: KelvinVoigt,
    friction_coefficient: f64,
}

impl RigidModel {
    /// Validates and builds the model.
    pub fn new(
        normal: KelvinVoigt,
        tangential: KelvinVoigt,
        friction_coefficient: f64,
    ) -> Result<Self, TerraError> {
        check_kv("rigid.normal", normal)?;
        check_kv("rigid.tangential", tangential)?;
        non_negative("rigid.friction_coefficient", friction_coefficient)?;
        Ok(Self {
            normal,
            tangential,
            friction_coefficient,
        })
    }

    /// Forces for the current input and state.
    pub fn evaluate(&self, input: &ContactInput, state: &WheelState) -> ContactOutput {
        let mu = self.friction_coefficient;
        capped_springs_output(
            self.normal,
            self.tangential,
            input,
            state,
            Coupling::Isotropic,
            |fz| mu * fz,
        )
    }
}

/// Kelvin-Voigt normal force (seed eq. 4) and tangential springs (eq. 5) whose force is capped at
/// `cap(Fn)`: the contact law shared by `rigid` (cap μ Fn) and `hybrid` (cap c A + Fn tan φ).
pub(crate) fn capped_springs_output(
    normal: KelvinVoigt,
    tangential: KelvinVoigt,
    input: &ContactInput,
    state: &WheelState,
    coupling: Coupling,
    cap: impl Fn(f64) -> f64,
) -> ContactOutput {
    let z = input.penetration_m;
    if z <= 0.0 {
        return ContactOutput::default();
    }
    let (fz, p_n) = spring::normal(normal, z, input.penetration_rate_m_per_s);
    let y = state.spring_extension_m;
    let v = input.slip_velocity_m_per_s;
    let (ft, sat) = spring::tangential(tangential, y, v, cap(fz), coupling);
    ContactOutput {
        force_n: [ft[0], ft[1], fz],
        axle_moment_nm: 0.0,
        dissipated_power_w: p_n + spring::tangential_dissipation(tangential, y, v, ft, sat),
        stored_energy_j: stored(normal, tangential, z, y),
        sinkage_m: 0.0,
        slip: 0.0,
    }
}

/// Checks a Kelvin-Voigt element: positive stiffness, non-negative damping.
pub(crate) fn check_kv(path: &str, kv: KelvinVoigt) -> Result<(), TerraError> {
    positive(&format!("{path}.stiffness_n_per_m"), kv.stiffness_n_per_m)?;
    non_negative(&format!("{path}.damping_n_s_per_m"), kv.damping_n_s_per_m)?;
    Ok(())
}

/// Elastic energy of the normal and tangential springs [J].
pub(crate) fn stored(normal: KelvinVoigt, tangential: KelvinVoigt, z: f64, y: [f64; 2]) -> f64 {
    0.5 * normal.stiffness_n_per_m * z.max(0.0).powi(2)
        + 0.5 * tangential.stiffness_n_per_m * (y[0] * y[0] + y[1] * y[1])
}
