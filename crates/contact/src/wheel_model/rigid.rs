//! `rigid`: Coulomb friction on undeformable ground with Kelvin–Voigt springs.

use super::terra;
use crate::checks::{non_negative, required};
use crate::error::ContactError;
use crate::interaction::InteractionModel;
use crate::section::WheelSpec;
use roverdyn_terramechanics::models::tangential_spring::KelvinVoigt;

/// The model-specific scenario keys the rigid model reads.
pub(crate) const KEYS: &[&str] = &["friction_coefficient"];

/// Options of the rigid model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RigidSpec {
    /// Normal spring and damper.
    pub normal: KelvinVoigt,
    /// Tangential springs and dampers.
    pub tangential: KelvinVoigt,
    /// Coulomb friction coefficient μ \[-\].
    pub friction_coefficient: f64,
}

impl RigidSpec {
    /// From a scenario wheel at `path`.
    pub(crate) fn from_raw(raw: &WheelSpec, path: &str) -> Result<Self, ContactError> {
        let (normal, tangential) = raw.springs(path, "by the rigid model")?;
        let key = format!("{path}.friction_coefficient");
        let mu = required(&key, raw.friction_coefficient, "by the rigid model")?;
        Ok(Self {
            normal,
            tangential,
            friction_coefficient: non_negative(&key, mu)?,
        })
    }

    pub(super) fn build(&self, context: &str) -> Result<InteractionModel, ContactError> {
        InteractionModel::rigid(self.normal, self.tangential, self.friction_coefficient)
            .map_err(terra(context))
    }
}
