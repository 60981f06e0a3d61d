//! `hybrid`: the seed's compliant/terramechanics wheel model (section 3.4 and Appendix C.2).
//!
//! - Normal force: Kelvin-Voigt along the contact normal, seed eq. (4).
//! - Longitudinal and lateral Kelvin-Voigt springs, seed eq. (5), each limited separately by
//!   the shear capacity `FSmax = c A + Fn tan φ`, seed eq. (6): above it the anchor slides.
//! - `A` is the contact area of a cylindrical wheel, `A = b r θ1`, with θ1 from the Bekker
//!   sinkage of the wheel under `Fn` (seed eq. C.10; `z = r (1 − cos θ1)`).

use super::contact::{ContactInput, ContactOutput, WheelState};
use super::rigid::{capped_springs_output, check_kv};
use super::tangential_spring::{Coupling, KelvinVoigt};
use crate::bekker_wheel;
use crate::error::TerraError;
use crate::soil::Soil;

/// The seed's hybrid model for one wheel.
#[derive(Debug, Clone, PartialEq)]
pub struct HybridModel {
    normal: KelvinVoigt,
    tangential: KelvinVoigt,
    soil: Soil,
}

impl HybridModel {
    /// Validates and builds the model; Bekker's sinkage (C.10) needs `n < 3`.
    pub fn new(
        normal: KelvinVoigt,
        tangential: KelvinVoigt,
        soil: Soil,
    ) -> Result<Self, TerraError> {
        check_kv("hybrid.normal", normal)?;
        check_kv("hybrid.tangential", tangential)?;
        soil.validate(&format!("soil.{}", soil.name))?;
        if soil.n >= 3.0 {
            return Err(TerraError::InvalidParameter {
                field: format!("soil.{}.n", soil.name),
                reason: format!(
                    "the hybrid model's Bekker sinkage (C.10) needs n < 3, got {}",
                    soil.n
                ),
            });
        }
        Ok(Self {
            normal,
            tangential,
            soil,
        })
    }

    /// The shear capacity `FSmax = c A + Fn tan φ` (seed eq. 6) [N] at normal force `Fn`.
    pub fn shear_capacity_n(&self, normal_force_n: f64, radius_m: f64, width_m: f64) -> f64 {
        if normal_force_n <= 0.0 || radius_m <= 0.0 || width_m <= 0.0 {
            return 0.0;
        }
        let k = self.soil.modulus(width_m);
        let z = bekker_wheel::sinkage_m(normal_force_n, width_m, 2.0 * radius_m, self.soil.n, k)
            .unwrap_or(radius_m);
        // Sinkage beyond the axle is outside the model: cap θ1 at 90°.
        let theta1 = (1.0 - (z / radius_m).min(1.0)).acos();
        let area = width_m * radius_m * theta1;
        self.soil.cohesion_pa * area + normal_force_n * self.soil.friction_angle_rad.tan()
    }

    /// Forces for the current input and state.
    pub fn evaluate(&self, input: &ContactInput, state: &WheelState) -> ContactOutput {
        let (r, b) = (input.radius_m, input.width_m);
        capped_springs_output(
            self.normal,
            self.tangential,
            input,
            state,
            Coupling::PerAxis,
            |fz| self.shear_capacity_n(fz, r, b),
        )
    }
}
