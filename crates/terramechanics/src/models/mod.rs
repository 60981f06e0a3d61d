//! Wheel-soil models used inside the dynamic simulation, selectable per wheel.
//!
//! Each model maps a [`ContactInput`] (the contact frame's penetration, slip velocities and
//! wheel spin) to a [`ContactOutput`] (force in the contact frame, moment about the axle,
//! dissipated power), reading a per-wheel [`WheelState`] that the caller advances between
//! steps (the spring extensions are the contact component's states), so that an integrator can
//! evaluate a model several times per step.

pub mod contact;
pub mod hybrid;
pub mod rigid;
pub mod tangential_spring;
pub mod wong_reece_model;

pub use contact::{ContactInput, ContactOutput, VelocityChange, WheelState};

/// The per-wheel model, built from the contact crate's `WheelModelSpec`.
#[derive(Debug, Clone, PartialEq)]
pub enum WheelModel {
    /// Coulomb friction and Kelvin-Voigt normal force on rigid ground.
    Rigid(rigid::RigidModel),
    /// The seed's hybrid compliant/terramechanics model (section 3.4, eqs. 4-6).
    Hybrid(hybrid::HybridModel),
    /// The Wong-Reece stress integration at the penetration depth.
    WongReece(wong_reece_model::WongReeceModel),
}

impl WheelModel {
    /// Forces for the current input and state (pure: the state is not changed).
    pub fn evaluate(&self, input: &ContactInput, state: &WheelState) -> ContactOutput {
        match self {
            WheelModel::Rigid(m) => m.evaluate(input, state),
            WheelModel::Hybrid(m) => m.evaluate(input, state),
            WheelModel::WongReece(m) => m.evaluate(input, state),
        }
    }
}
