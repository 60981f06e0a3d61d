//! Published Mohr-Coulomb shear strength of a soil whose pressure-sinkage moduli are not published.
//!
//! Martian regolith is known from lander and rover experiments only through its cohesion and
//! friction angle (Viking sample trenches, Sojourner and MER wheel trenching): no bevameter has
//! flown, so no Bekker or Reece moduli exist for in-situ Mars soil. Such a record cannot drive a
//! wheel model (the sinkage needs the moduli), so it is kept apart from [`crate::Soil`]: it gives
//! the published ranges of c and φ and the Mohr-Coulomb strength they bound (seed eq. C.1).

use crate::error::{TerraError, non_negative};
use crate::laws::mohr_coulomb;
use roverdyn_units::rad_from_deg;
use serde::Deserialize;

/// A published shear-strength record, SI units and radians; ranges are inclusive.
#[derive(Debug, Clone, PartialEq)]
pub struct ShearStrength {
    /// Name used to look it up.
    pub name: String,
    /// Published cohesion range `(min, max)` [Pa]; `None` where the source gives no number
    /// (e.g. "cohesions are small").
    pub cohesion_range_pa: Option<(f64, f64)>,
    /// Smallest published friction angle [rad].
    pub friction_angle_min_rad: f64,
    /// Largest published friction angle [rad].
    pub friction_angle_max_rad: f64,
    /// Where the numbers come from, and which fields were not published.
    pub citation: String,
}

impl ShearStrength {
    /// The range `(τmin, τmax)` [Pa] of the Mohr-Coulomb strength `c + σ tan φ` (C.1) over the
    /// published ranges of c and φ, at normal stress `σ` [Pa]; `None` if no cohesion is published.
    pub fn strength_range_pa(&self, normal_stress_pa: f64) -> Option<(f64, f64)> {
        let (c_min, c_max) = self.cohesion_range_pa?;
        Some((
            mohr_coulomb::shear_strength_pa(c_min, normal_stress_pa, self.friction_angle_min_rad),
            mohr_coulomb::shear_strength_pa(c_max, normal_stress_pa, self.friction_angle_max_rad),
        ))
    }
}

/// One `[[shear_strength]]` row as written in a TOML file: units in the keys, degrees for angles.
///
/// A single published value is written with equal minimum and maximum; the cohesion pair is
/// left out when the source gives no number. Unknown keys are errors.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ShearStrengthSpec {
    /// Lookup name (lower case, dashes).
    pub name: String,
    /// Free text.
    #[serde(default)]
    pub description: Option<String>,
    /// Smallest published cohesion [Pa].
    #[serde(default)]
    pub cohesion_min_pa: Option<f64>,
    /// Largest published cohesion [Pa].
    #[serde(default)]
    pub cohesion_max_pa: Option<f64>,
    /// Smallest published friction angle [deg].
    pub friction_angle_min_deg: f64,
    /// Largest published friction angle [deg].
    pub friction_angle_max_deg: f64,
    /// Source of every number in the row.
    pub citation: String,
}

impl ShearStrengthSpec {
    /// Validates the row and converts it to SI/radians; `path` names it in errors.
    pub fn to_shear_strength(&self, path: &str) -> Result<ShearStrength, TerraError> {
        let f = |name: &str| format!("{path}.{name}");
        let cohesion_range_pa = match (self.cohesion_min_pa, self.cohesion_max_pa) {
            (None, None) => None,
            (Some(lo), Some(hi)) => {
                let c_min = non_negative(&f("cohesion_min_pa"), lo)?;
                let c_max = non_negative(&f("cohesion_max_pa"), hi)?;
                if c_max < c_min {
                    return Err(TerraError::InvalidParameter {
                        field: f("cohesion_max_pa"),
                        reason: format!("must be >= cohesion_min_pa ({c_min}), got {c_max}"),
                    });
                }
                Some((c_min, c_max))
            }
            _ => {
                return Err(TerraError::InvalidParameter {
                    field: f("cohesion_min_pa"),
                    reason: "give both cohesion_min_pa and cohesion_max_pa, or neither".into(),
                });
            }
        };
        let phi_min = angle(&f("friction_angle_min_deg"), self.friction_angle_min_deg)?;
        let phi_max = angle(&f("friction_angle_max_deg"), self.friction_angle_max_deg)?;
        if phi_max < phi_min {
            return Err(TerraError::InvalidParameter {
                field: f("friction_angle_max_deg"),
                reason: format!(
                    "must be >= friction_angle_min_deg ({}), got {}",
                    self.friction_angle_min_deg, self.friction_angle_max_deg
                ),
            });
        }
        if self.citation.trim().is_empty() {
            return Err(TerraError::InvalidParameter {
                field: f("citation"),
                reason: "every shear-strength row needs a citation".into(),
            });
        }
        Ok(ShearStrength {
            name: self.name.clone(),
            cohesion_range_pa,
            friction_angle_min_rad: phi_min,
            friction_angle_max_rad: phi_max,
            citation: self.citation.clone(),
        })
    }
}

/// A friction angle in [0, 90) degrees, returned in radians.
fn angle(field: &str, deg: f64) -> Result<f64, TerraError> {
    if deg.is_finite() && (0.0..90.0).contains(&deg) {
        Ok(rad_from_deg(deg))
    } else {
        Err(TerraError::InvalidParameter {
            field: field.into(),
            reason: format!("must lie in [0, 90) deg, got {deg} deg"),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spec(c: (f64, f64), phi: (f64, f64)) -> ShearStrengthSpec {
        ShearStrengthSpec {
            name: "x".into(),
            description: None,
            cohesion_min_pa: Some(c.0),
            cohesion_max_pa: Some(c.1),
            friction_angle_min_deg: phi.0,
            friction_angle_max_deg: phi.1,
            citation: "test".into(),
        }
    }

    #[test]
    fn range_at_45_deg_is_cohesion_plus_normal_stress() {
        // φ = 45° gives tan φ = 1: τ = c + σ, so [0, 2] kPa with σ = 1 kPa gives [1, 3] kPa.
        let s = spec((0.0, 2000.0), (45.0, 45.0))
            .to_shear_strength("t")
            .unwrap();
        let (lo, hi) = s.strength_range_pa(1000.0).unwrap();
        assert!(
            (lo - 1000.0).abs() < 1e-9 && (hi - 3000.0).abs() < 1e-9,
            "{lo} {hi}"
        );
    }

    #[test]
    fn inverted_or_impossible_ranges_name_the_field() {
        let e = spec((10.0, 5.0), (30.0, 35.0))
            .to_shear_strength("t")
            .unwrap_err();
        assert!(e.to_string().contains("t.cohesion_max_pa"), "{e}");
        let e = spec((0.0, 5.0), (35.0, 30.0))
            .to_shear_strength("t")
            .unwrap_err();
        assert!(e.to_string().contains("t.friction_angle_max_deg"), "{e}");
        let e = spec((0.0, 5.0), (30.0, 90.0))
            .to_shear_strength("t")
            .unwrap_err();
        assert!(e.to_string().contains("t.friction_angle_max_deg"), "{e}");
        let e = spec((-1.0, 5.0), (30.0, 35.0))
            .to_shear_strength("t")
            .unwrap_err();
        assert!(e.to_string().contains("t.cohesion_min_pa"), "{e}");
        let mut half = spec((0.0, 5.0), (30.0, 35.0));
        half.cohesion_max_pa = None;
        let e = half.to_shear_strength("t").unwrap_err();
        assert!(e.to_string().contains("t.cohesion_min_pa"), "{e}");
    }

    #[test]
    fn no_published_cohesion_gives_no_strength_range() {
        let mut s = spec((0.0, 0.0), (26.0, 28.0));
        s.cohesion_min_pa = None;
        s.cohesion_max_pa = None;
        let s = s.to_shear_strength("t").unwrap();
        assert_eq!(s.cohesion_range_pa, None);
        assert_eq!(s.strength_range_pa(1000.0), None);
    }
}
