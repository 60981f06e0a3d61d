//! The plain input and output of a wheel model, in the contact frame C.
//!
//! C has its origin at the contact point, z along the contact normal out of the ground, x along
//! the wheel heading projected on the tangent plane, y = z × x (to the wheel's left).

use crate::soil_memory::SoilMemory;

/// What a wheel model reads, all in the contact frame.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ContactInput {
    /// Penetration depth of the rim into the ground along −z [m] (≤ 0: no contact).
    pub penetration_m: f64,
    /// Its rate [m/s] (> 0 while sinking).
    pub penetration_rate_m_per_s: f64,
    /// Velocity of the wheel's material point at the contact relative to the ground, x and y
    /// [m/s] (for a wheel of radius r: `[V − rω, V_y]`).
    pub slip_velocity_m_per_s: [f64; 2],
    /// Spin rate ω about the axle [rad/s], positive rolling towards +x.
    pub spin_rate_rad_per_s: f64,
    /// Forward speed V of the axle along x [m/s].
    pub forward_speed_m_per_s: f64,
    /// Rim radius [m].
    pub radius_m: f64,
    /// Rim width [m].
    pub width_m: f64,
}

/// A change of the velocities a [`ContactInput`] carries, per unit of some velocity
/// coordinate: the direction of a force slope (see
/// [`WongReeceModel::force_slope`](super::wong_reece_model::WongReeceModel::force_slope)).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct VelocityChange {
    /// Of the contact point's slip velocity, x and y [m/s per unit].
    pub slip_m_per_s: [f64; 2],
    /// Of the spin rate [rad/s per unit].
    pub spin_rad_per_s: f64,
    /// Of the axle's forward speed [m/s per unit].
    pub forward_m_per_s: f64,
}

impl VelocityChange {
    /// The wheel's point at the contact moving along x at a fixed spin: the axle moves with it.
    pub fn point_x() -> Self {
        Self {
            slip_m_per_s: [1.0, 0.0],
            forward_m_per_s: 1.0,
            ..Self::default()
        }
    }

    /// The wheel's point at the contact moving along y (the model reads no other lateral speed).
    pub fn point_y() -> Self {
        Self {
            slip_m_per_s: [0.0, 1.0],
            ..Self::default()
        }
    }

    /// The spin at a fixed velocity of the point at the contact: the axle's forward speed moves
    /// by `lever_m` per rad/s (the distance from the contact point up to the axle, for a wheel
    /// upright on its contact normal).
    pub fn spin(lever_m: f64) -> Self {
        Self {
            spin_rad_per_s: 1.0,
            forward_m_per_s: lever_m,
            ..Self::default()
        }
    }
}

impl ContactInput {
    /// The input with its velocities moved by `step` along `change` (the penetration, its
    /// rate and the wheel's size unchanged).
    pub fn moved(&self, change: &VelocityChange, step: f64) -> ContactInput {
        let s = self.slip_velocity_m_per_s;
        ContactInput {
            slip_velocity_m_per_s: [
                s[0] + step * change.slip_m_per_s[0],
                s[1] + step * change.slip_m_per_s[1],
            ],
            spin_rate_rad_per_s: self.spin_rate_rad_per_s + step * change.spin_rad_per_s,
            forward_speed_m_per_s: self.forward_speed_m_per_s + step * change.forward_m_per_s,
            ..*self
        }
    }
}

/// What a wheel model returns.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ContactOutput {
    /// Force of the ground on the wheel, contact frame [N].
    pub force_n: [f64; 3],
    /// Moment of the ground on the wheel about the axle, positive along the spin axis [N·m]
    /// (rolling resistance / soil shear torque; it opposes a driving torque).
    pub axle_moment_nm: f64,
    /// Power dissipated in the ground, ≥ 0 for a passive contact [W].
    pub dissipated_power_w: f64,
    /// Elastic energy stored in the contact springs [J] (for the energy audit).
    pub stored_energy_j: f64,
    /// Sinkage used by the model [m].
    pub sinkage_m: f64,
    /// Slip ratio used by the model [-].
    pub slip: f64,
}

/// The mutable per-wheel state: tangential spring extensions and soil memory.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct WheelState {
    /// Extension of the longitudinal and lateral contact springs [m] (spring anchors).
    pub spring_extension_m: [f64; 2],
    /// What the soil under the wheel remembers (multi-pass).
    pub memory: SoilMemory,
}
