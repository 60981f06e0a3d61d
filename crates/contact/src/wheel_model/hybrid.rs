//! `hybrid`: the seed's compliant/terramechanics model (§3.4): Kelvin–Voigt springs capped by
//! the soil's shear capacity c A + Fn tan φ.

use super::terra;
use crate::error::ContactError;
use crate::interaction::InteractionModel;
use crate::section::WheelSpec;
use crate::soils::Soils;
use roverdyn_terramechanics::Soil;
use roverdyn_terramechanics::models::tangential_spring::KelvinVoigt;

/// The model-specific scenario keys the hybrid model reads.
pub(crate) const KEYS: &[&str] = &["soil"];

/// Options of the hybrid model.
#[derive(Debug, Clone, PartialEq)]
pub struct HybridSpec {
    /// Normal spring and damper.
    pub normal: KelvinVoigt,
    /// Longitudinal and lateral springs and dampers.
    pub tangential: KelvinVoigt,
    /// The soil: its Bekker sinkage gives the contact area A, its c and φ the capacity.
    pub soil: Soil,
}

impl HybridSpec {
    /// From a scenario wheel at `path`.
    pub(crate) fn from_raw(
        raw: &WheelSpec,
        path: &str,
        soils: &Soils,
    ) -> Result<Self, ContactError> {
        let (normal, tangential) = raw.springs(path, "by the hybrid model")?;
        Ok(Self {
            normal,
            tangential,
            soil: raw.soil_for(path, "hybrid", soils)?,
        })
    }

    pub(super) fn build(&self, context: &str) -> Result<InteractionModel, ContactError> {
        InteractionModel::hybrid(self.normal, self.tangential, self.soil.clone())
            .map_err(terra(context))
    }
}
