//! A validated soil in SI units, and its raw file form.

use crate::error::{TerraError, in_range, non_negative, positive};
use crate::laws::{bekker_pressure, reece_pressure};
use roverdyn_units::{deg_from_rad, rad_from_deg};
use serde::Deserialize;

/// The pressure-sinkage law of a soil and its moduli.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PressureSinkage {
    /// Bekker, seed eq. (C.2): `p = (kc/b + kφ) zⁿ`.
    Bekker {
        /// Cohesive modulus kc [N/m^(n+1)].
        kc_n_per_m_n_plus_1: f64,
        /// Frictional modulus kφ [N/m^(n+2)].
        kphi_n_per_m_n_plus_2: f64,
    },
    /// Reece, seed eq. (C.3): `p = (k1 + b k2)(z/b)ⁿ`.
    Reece {
        /// k1 = c k'c [Pa].
        k1_pa: f64,
        /// k2 = γs k'φ [Pa/m].
        k2_pa_per_m: f64,
    },
}

/// A soil: pressure-sinkage, shear and (optionally) unloading parameters, SI units, radians.
#[derive(Debug, Clone, PartialEq)]
pub struct Soil {
    /// Name used to look it up.
    pub name: String,
    /// Sinkage exponent n [-].
    pub n: f64,
    /// Pressure-sinkage law and moduli.
    pub pressure: PressureSinkage,
    /// Cohesion c [Pa].
    pub cohesion_pa: f64,
    /// Angle of internal friction φ [rad], in [0, π/2).
    pub friction_angle_rad: f64,
    /// Shear deformation modulus K [m] (Janosi-Hanamoto, C.6).
    pub shear_modulus_m: f64,
    /// Lateral shear deformation modulus Ky [m]; `None` uses K (Ishigami et al. 2007).
    pub lateral_shear_modulus_m: Option<f64>,
    /// Bulk density [kg/m³], needed by the bulldozing laws.
    pub density_kg_per_m3: Option<f64>,
    /// Wong-Reece coefficient c1 of θm = (c1 + c2 i) θ1, if published for this soil.
    pub c1: Option<f64>,
    /// Wong-Reece coefficient c2 of θm = (c1 + c2 i) θ1, if published for this soil.
    pub c2: Option<f64>,
    /// Slope ku of the unloading-reloading line [Pa/m] (C.4); `None` means no published value.
    pub ku_pa_per_m: Option<f64>,
    /// Where the numbers come from.
    pub citation: String,
}

impl Soil {
    /// The modulus `k(b)` such that the plate pressure is `p = k zⁿ` for a plate of width `b`.
    pub fn modulus(&self, width_m: f64) -> f64 {
        match self.pressure {
            PressureSinkage::Bekker {
                kc_n_per_m_n_plus_1,
                kphi_n_per_m_n_plus_2,
            } => bekker_pressure::modulus(kc_n_per_m_n_plus_1, kphi_n_per_m_n_plus_2, width_m),
            PressureSinkage::Reece { k1_pa, k2_pa_per_m } => {
                reece_pressure::modulus(k1_pa, k2_pa_per_m, self.n, width_m)
            }
        }
    }

    /// Checks every field's physical range; `path` prefixes the field names in errors.
    pub fn validate(&self, path: &str) -> Result<(), TerraError> {
        let f = |name: &str| format!("{path}.{name}");
        positive(&f("n"), self.n)?;
        match self.pressure {
            PressureSinkage::Bekker {
                kc_n_per_m_n_plus_1,
                kphi_n_per_m_n_plus_2,
            } => {
                let kc = finite(&f("kc_n_per_m_n_plus_1"), kc_n_per_m_n_plus_1)?;
                let kphi = finite(&f("kphi_n_per_m_n_plus_2"), kphi_n_per_m_n_plus_2)?;
                if kphi <= 0.0 && kc <= 0.0 {
                    return Err(TerraError::InvalidParameter {
                        field: f("kphi_n_per_m_n_plus_2"),
                        reason: format!(
                            "kc and kphi cannot both be <= 0 (kc = {kc}, kphi = {kphi})"
                        ),
                    });
                }
            }
            PressureSinkage::Reece { k1_pa, k2_pa_per_m } => {
                non_negative(&f("k1_pa"), k1_pa)?;
                non_negative(&f("k2_pa_per_m"), k2_pa_per_m)?;
                if k1_pa == 0.0 && k2_pa_per_m == 0.0 {
                    return Err(TerraError::InvalidParameter {
                        field: f("k2_pa_per_m"),
                        reason: "k1 and k2 cannot both be 0".into(),
                    });
                }
            }
        }
        non_negative(&f("cohesion_pa"), self.cohesion_pa)?;
        let phi = self.friction_angle_rad;
        if !(phi.is_finite() && (0.0..std::f64::consts::FRAC_PI_2).contains(&phi)) {
            return Err(TerraError::InvalidParameter {
                field: f("friction_angle_deg"),
                reason: format!("must lie in [0, 90) deg, got {} deg", deg_from_rad(phi)),
            });
        }
        positive(&f("shear_modulus_m"), self.shear_modulus_m)?;
        if let Some(k) = self.lateral_shear_modulus_m {
            positive(&f("lateral_shear_modulus_m"), k)?;
        }
        if let Some(rho) = self.density_kg_per_m3 {
            positive(&f("density_kg_per_m3"), rho)?;
        }
        if let Some(c1) = self.c1 {
            in_range(&f("c1"), c1, 0.0, 1.0)?;
        }
        if let Some(c2) = self.c2 {
            in_range(&f("c2"), c2, -1.0, 1.0)?;
        }
        if let Some(ku) = self.ku_pa_per_m {
            positive(&f("ku_pa_per_m"), ku)?;
        }
        Ok(())
    }
}

fn finite(field: &str, v: f64) -> Result<f64, TerraError> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(TerraError::InvalidParameter {
            field: field.into(),
            reason: format!("must be finite, got {v}"),
        })
    }
}

/// One soil row as written in a TOML file: units in the keys, degrees for angles.
///
/// Give either the Bekker pair (`kc_n_per_m_n_plus_1`, `kphi_n_per_m_n_plus_2`) or the Reece
/// pair (`k1_pa`, `k2_pa_per_m`), never both. Unknown keys are errors.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SoilSpec {
    /// Lookup name (lower case, dashes).
    pub name: String,
    /// Free text.
    #[serde(default)]
    pub description: Option<String>,
    /// Sinkage exponent n [-].
    pub n: f64,
    /// Bekker kc [N/m^(n+1)].
    #[serde(default)]
    pub kc_n_per_m_n_plus_1: Option<f64>,
    /// Bekker kφ [N/m^(n+2)].
    #[serde(default)]
    pub kphi_n_per_m_n_plus_2: Option<f64>,
    /// Reece k1 [Pa].
    #[serde(default)]
    pub k1_pa: Option<f64>,
    /// Reece k2 [Pa/m].
    #[serde(default)]
    pub k2_pa_per_m: Option<f64>,
    /// Cohesion [Pa].
    pub cohesion_pa: f64,
    /// Friction angle [deg].
    pub friction_angle_deg: f64,
    /// Shear deformation modulus K [m].
    pub shear_modulus_m: f64,
    /// Lateral shear deformation modulus Ky [m].
    #[serde(default)]
    pub lateral_shear_modulus_m: Option<f64>,
    /// Bulk density [kg/m³].
    #[serde(default)]
    pub density_kg_per_m3: Option<f64>,
    /// Wong-Reece c1.
    #[serde(default)]
    pub c1: Option<f64>,
    /// Wong-Reece c2.
    #[serde(default)]
    pub c2: Option<f64>,
    /// Unloading-reloading slope [Pa/m].
    #[serde(default)]
    pub ku_pa_per_m: Option<f64>,
    /// Source of every number in the row.
    pub citation: String,
}

impl SoilSpec {
    /// Validates the row and converts it to SI/radians; `path` names it in errors.
    pub fn to_soil(&self, path: &str) -> Result<Soil, TerraError> {
        let pressure = match (
            self.kc_n_per_m_n_plus_1,
            self.kphi_n_per_m_n_plus_2,
            self.k1_pa,
            self.k2_pa_per_m,
        ) {
            (Some(kc), Some(kphi), None, None) => PressureSinkage::Bekker {
                kc_n_per_m_n_plus_1: kc,
                kphi_n_per_m_n_plus_2: kphi,
            },
            (None, None, Some(k1), Some(k2)) => PressureSinkage::Reece {
                k1_pa: k1,
                k2_pa_per_m: k2,
            },
            _ => {
                return Err(TerraError::InvalidParameter {
                    field: format!("{path}.pressure-sinkage"),
                    reason: "give exactly one pair: (kc_n_per_m_n_plus_1, kphi_n_per_m_n_plus_2) \
                             for Bekker or (k1_pa, k2_pa_per_m) for Reece"
                        .into(),
                });
            }
        };
        if self.citation.trim().is_empty() {
            return Err(TerraError::InvalidParameter {
                field: format!("{path}.citation"),
                reason: "every soil row needs a citation".into(),
            });
        }
        let soil = Soil {
            name: self.name.clone(),
            n: self.n,
            pressure,
            cohesion_pa: self.cohesion_pa,
            friction_angle_rad: rad_from_deg(self.friction_angle_deg),
            shear_modulus_m: self.shear_modulus_m,
            lateral_shear_modulus_m: self.lateral_shear_modulus_m,
            density_kg_per_m3: self.density_kg_per_m3,
            c1: self.c1,
            c2: self.c2,
            ku_pa_per_m: self.ku_pa_per_m,
            citation: self.citation.clone(),
        };
        soil.validate(path)?;
        Ok(soil)
    }
}
