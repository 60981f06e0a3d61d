//! `wong-reece`: the Wong–Reece stress integration at the penetration, with grousers,
//! slip-sinkage and front bulldozing as options.

use super::{WheelParams, terra};
use crate::checks::{both_or_neither, non_negative};
use crate::error::ContactError;
use crate::interaction::InteractionModel;
use crate::section::WheelSpec;
use crate::soils::Soils;
use roverdyn_terramechanics::laws::grousers::Grousers;
use roverdyn_terramechanics::laws::slip_sinkage::SlipSinkage;
use roverdyn_terramechanics::models::wong_reece_model::WongReeceModel;
use roverdyn_terramechanics::wong_reece::DEFAULT_QUADRATURE_POINTS;
use roverdyn_terramechanics::{Soil, TerraError, WongReece, WongReeceWheel};

/// The model-specific scenario keys the wong-reece model reads.
pub(crate) const KEYS: &[&str] = &[
    "soil",
    "exit_angle_deg",
    "c1",
    "c2",
    "quadrature_points",
    "grouser_height_m",
    "grouser_shear_fraction",
    "slip_sinkage_n1",
    "slip_sinkage_n2",
    "front_bulldozing",
];

/// Options of the Wong–Reece model.
#[derive(Debug, Clone, PartialEq)]
pub struct WongReeceSpec {
    /// The soil.
    pub soil: Soil,
    /// c1 of θm = (c1 + c2 i) θ1 \[-\].
    pub c1: f64,
    /// c2 of θm = (c1 + c2 i) θ1 \[-\].
    pub c2: f64,
    /// Exit (rear) contact angle θ2 \[rad\].
    pub exit_angle_rad: f64,
    /// Gauss–Legendre points per arc segment.
    pub quadrature_points: usize,
    /// Grousers (effective shear radius r + λ h, Ding et al. 2011).
    pub grousers: Option<Grousers>,
    /// Slip-sinkage exponent N = n0 + n1 i (Ding et al. 2011, 2015).
    pub slip_sinkage: Option<SlipSinkage>,
    /// Bekker's bulldozing resistance ahead of the wheel (needs the soil's density).
    pub front_bulldozing: bool,
    /// Normal damping d ż added to the soil's normal force \[N·s/m\].
    pub normal_damping_n_s_per_m: f64,
}

impl WongReeceSpec {
    /// The basic wheel on `soil` with the soil's published c1 and c2: exit angle 0, the default
    /// quadrature, no grousers, slip-sinkage, bulldozing or damping. `None` if the soil has no
    /// published c1 or c2.
    pub fn published(soil: Soil) -> Option<Self> {
        Some(Self {
            c1: soil.c1?,
            c2: soil.c2?,
            soil,
            exit_angle_rad: 0.0,
            quadrature_points: DEFAULT_QUADRATURE_POINTS,
            grousers: None,
            slip_sinkage: None,
            front_bulldozing: false,
            normal_damping_n_s_per_m: 0.0,
        })
    }

    /// The steady-state solver of this wheel (also the stress integration the dynamic model
    /// evaluates).
    pub fn solver(&self, wheel: &WheelParams) -> Result<WongReece, TerraError> {
        let w = WongReeceWheel {
            radius_m: wheel.radius_m,
            width_m: wheel.width_m,
            exit_angle_rad: self.exit_angle_rad,
            c1: self.c1,
            c2: self.c2,
            grousers: self.grousers,
            slip_sinkage: self.slip_sinkage,
            front_bulldozing: self.front_bulldozing,
            gravity_m_per_s2: wheel.gravity_m_per_s2,
        };
        WongReece::new(w, self.quadrature_points)
    }

    pub(super) fn build(
        &self,
        context: &str,
        wheel: &WheelParams,
    ) -> Result<InteractionModel, ContactError> {
        let wr = self.solver(wheel).map_err(terra(context))?;
        let m = WongReeceModel::new(
            wr,
            self.soil.clone(),
            self.normal_damping_n_s_per_m,
            wheel.rest_speed_m_per_s,
        )
        .map_err(terra(context))?;
        Ok(InteractionModel::wong_reece(m))
    }

    /// From a scenario wheel at `path`.
    pub(crate) fn from_raw(
        raw: &WheelSpec,
        path: &str,
        soils: &Soils,
    ) -> Result<Self, ContactError> {
        let soil = raw.soil_for(path, "wong-reece", soils)?;
        let coefficient = |key: &str, given: Option<f64>, soil_value: Option<f64>| {
            given.or(soil_value).ok_or_else(|| {
                ContactError::invalid(
                    format!("{path}.{key}"),
                    format!("required: soil `{}` has no published {key}", soil.name),
                )
            })
        };
        let c1 = coefficient("c1", raw.c1, soil.c1)?;
        let c2 = coefficient("c2", raw.c2, soil.c2)?;
        let exit = raw.exit_angle_deg.unwrap_or(0.0);
        if !(exit.is_finite() && (0.0..90.0).contains(&exit)) {
            return Err(ContactError::invalid(
                format!("{path}.exit_angle_deg"),
                format!("must lie in [0, 90), got {exit}"),
            ));
        }
        let front_bulldozing = raw.front_bulldozing.unwrap_or(false);
        if front_bulldozing && soil.density_kg_per_m3.is_none() {
            return Err(ContactError::invalid(
                format!("{path}.soil"),
                format!(
                    "`{}` has no density_kg_per_m3, which front_bulldozing needs (the \
                     bulldozed soil's weight); give one in a user soil ([[contact.soils]] or an \
                     inline soil table)",
                    soil.name
                ),
            ));
        }
        Ok(Self {
            c1,
            c2,
            exit_angle_rad: roverdyn_units::rad_from_deg(exit),
            quadrature_points: raw.quadrature_points.unwrap_or(DEFAULT_QUADRATURE_POINTS),
            grousers: grousers(raw, path)?,
            slip_sinkage: slip_sinkage(raw, path)?,
            front_bulldozing,
            normal_damping_n_s_per_m: raw.normal_damping(path)?,
            soil,
        })
    }
}

/// `grouser_height_m` (≥ 0) with `grouser_shear_fraction` (in [0, 1]), or no grousers.
fn grousers(raw: &WheelSpec, path: &str) -> Result<Option<Grousers>, ContactError> {
    let Some((h, lambda)) = both_or_neither(
        path,
        ("grouser_height_m", raw.grouser_height_m),
        ("grouser_shear_fraction", raw.grouser_shear_fraction),
    )?
    else {
        return Ok(None);
    };
    let height_m = non_negative(&format!("{path}.grouser_height_m"), h)?;
    if !(lambda.is_finite() && (0.0..=1.0).contains(&lambda)) {
        return Err(ContactError::invalid(
            format!("{path}.grouser_shear_fraction"),
            format!("must lie in [0, 1], got {lambda}"),
        ));
    }
    Ok(Some(Grousers {
        height_m,
        shear_height_fraction: lambda,
    }))
}

/// `slip_sinkage_n1` with `slip_sinkage_n2` (both ≥ 0), or no slip-sinkage. n1 is fitted on
/// driving tests (Ding et al. 2011) and the skid branch apart from it (Ding et al. 2015), so
/// neither stands in for the other.
fn slip_sinkage(raw: &WheelSpec, path: &str) -> Result<Option<SlipSinkage>, ContactError> {
    let Some((n1, n2)) = both_or_neither(
        path,
        ("slip_sinkage_n1", raw.slip_sinkage_n1),
        ("slip_sinkage_n2", raw.slip_sinkage_n2),
    )?
    else {
        return Ok(None);
    };
    Ok(Some(SlipSinkage {
        n1: non_negative(&format!("{path}.slip_sinkage_n1"), n1)?,
        n2: non_negative(&format!("{path}.slip_sinkage_n2"), n2)?,
    }))
}
