//! The one registry of wheel–soil models: [`WheelModelSpec`] names a model with its options,
//! and [`WheelModelSpec::build`] turns it into the [`InteractionModel`] a [`WheelContact`]
//! evaluates. The scenario's `[[contact.wheels]]`, the CLI's `wheel-test` flags and the dynamic
//! testbed all fill this spec, so a model's options, defaults and checks live in one place.
//!
//! Adding a model is one file here (its options, the scenario keys it reads, `build`) plus one
//! variant of [`WheelModelSpec`] and of [`WheelModelKind`]; the law it builds lives in
//! `roverdyn_terramechanics::models`.
//!
//! [`WheelContact`]: crate::WheelContact

pub mod hybrid;
pub mod rigid;
pub mod wong_reece;

use crate::error::ContactError;
use crate::interaction::InteractionModel;
pub use hybrid::HybridSpec;
pub use rigid::RigidSpec;
pub use wong_reece::WongReeceSpec;

/// A wheel–soil model and its options, validated.
#[derive(Debug, Clone, PartialEq)]
pub enum WheelModelSpec {
    /// Coulomb friction on rigid ground with Kelvin–Voigt springs (`rigid`).
    Rigid(RigidSpec),
    /// The seed's hybrid compliant/terramechanics model (`hybrid`).
    Hybrid(HybridSpec),
    /// The Wong–Reece stress integration (`wong-reece`).
    WongReece(WongReeceSpec),
}

/// The models by name, in the order error messages list them.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum WheelModelKind {
    /// `rigid`.
    Rigid,
    /// `hybrid`.
    Hybrid,
    /// `wong-reece`.
    WongReece,
}

/// What a model reads of the wheel it is built for. It is the one source of the rim's radius
/// and width: the contact component that evaluates the model is given the same values.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WheelParams {
    /// Rim radius \[m\].
    pub radius_m: f64,
    /// Rim width \[m\].
    pub width_m: f64,
    /// Below this axle and rim speed the slip is taken as 0 \[m/s\].
    pub rest_speed_m_per_s: f64,
    /// Magnitude of gravity, for the weight of bulldozed soil \[m/s²\].
    pub gravity_m_per_s2: f64,
}

impl WheelModelKind {
    /// Every model, in registry order.
    pub const ALL: [WheelModelKind; 3] = [Self::Rigid, Self::Hybrid, Self::WongReece];

    /// The name a scenario file and the CLI use.
    pub fn name(self) -> &'static str {
        match self {
            Self::Rigid => "rigid",
            Self::Hybrid => "hybrid",
            Self::WongReece => "wong-reece",
        }
    }

    /// The model called `name`, or an error at `path` listing the known names.
    pub fn from_name(path: &str, name: &str) -> Result<Self, ContactError> {
        Self::ALL
            .into_iter()
            .find(|k| k.name() == name)
            .ok_or_else(|| {
                let known: Vec<&str> = Self::ALL.iter().map(|k| k.name()).collect();
                ContactError::invalid(
                    path,
                    format!("unknown model `{name}`; known models: {}", known.join(", ")),
                )
            })
    }

    /// The model-specific scenario keys this model reads; the others are rejected as unused.
    pub(crate) fn keys(self) -> &'static [&'static str] {
        match self {
            Self::Rigid => rigid::KEYS,
            Self::Hybrid => hybrid::KEYS,
            Self::WongReece => wong_reece::KEYS,
        }
    }
}

impl WheelModelSpec {
    /// Which model this is.
    pub fn kind(&self) -> WheelModelKind {
        match self {
            Self::Rigid(_) => WheelModelKind::Rigid,
            Self::Hybrid(_) => WheelModelKind::Hybrid,
            Self::WongReece(_) => WheelModelKind::WongReece,
        }
    }

    /// Builds the model for `wheel`; a rejected parameter is reported under `context`.
    pub fn build(
        &self,
        context: &str,
        wheel: &WheelParams,
    ) -> Result<InteractionModel, ContactError> {
        match self {
            Self::Rigid(s) => s.build(context),
            Self::Hybrid(s) => s.build(context),
            Self::WongReece(s) => s.build(context, wheel),
        }
    }
}

/// A terramechanics error of the model built under `context`.
fn terra(context: &str) -> impl Fn(roverdyn_terramechanics::TerraError) -> ContactError + '_ {
    move |source| ContactError::Terra {
        context: context.to_string(),
        source,
    }
}
