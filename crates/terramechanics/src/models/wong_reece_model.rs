//! `wong-reece`: the Wong-Reece stress integration evaluated at the contact's penetration.
//!
//! The penetration is taken as the sinkage (no root find inside the dynamics: the multibody
//! motion settles the vertical balance), the slip and slip angle come from the wheel's spin and
//! the axle velocity, and the soil memory in the state gives multi-pass behaviour.

use super::contact::{ContactInput, ContactOutput, VelocityChange, WheelState};
use crate::error::{TerraError, non_negative, positive};
use crate::slip::slip_ratio;
use crate::soil::Soil;
use crate::wong_reece::{MAX_SLIP_ANGLE_RAD, Operating, WongReece};

/// The forward-difference step of [`WongReeceModel::force_slope`], relative to the wheel's
/// speed: far above the forces' round-off (a few 1e-16 of them, so the slope is known to
/// ~1e-9 of the force per speed) and far below the speed over which the slip or the rest
/// blend change.
const SLOPE_STEP: f64 = 1e-6;

/// The Wong-Reece wheel model for the dynamic simulation.
#[derive(Debug, Clone, PartialEq)]
pub struct WongReeceModel {
    model: WongReece,
    soil: Soil,
    normal_damping_n_s_per_m: f64,
    rest_speed_m_per_s: f64,
}

impl WongReeceModel {
    /// Builds the model. `normal_damping_n_s_per_m` adds `d ż` to the normal force (the soil laws
    /// have no rate term; a little damping keeps a dropped wheel from bouncing on the plastic
    /// curve); below `rest_speed_m_per_s` of both `V` and `rω` the rolling forces fade out (see
    /// [`rest_blend`]).
    pub fn new(
        model: WongReece,
        soil: Soil,
        normal_damping_n_s_per_m: f64,
        rest_speed_m_per_s: f64,
    ) -> Result<Self, TerraError> {
        non_negative(
            "wong_reece.normal_damping_n_s_per_m",
            normal_damping_n_s_per_m,
        )?;
        positive("wong_reece.rest_speed_m_per_s", rest_speed_m_per_s)?;
        model.check(&soil, Operating::default())?;
        Ok(Self {
            model,
            soil,
            normal_damping_n_s_per_m,
            rest_speed_m_per_s,
        })
    }

    /// The normal damper `d` of `Fz = F_soil + d ż` [N·s/m]: the normal force's slope in the
    /// penetration rate while it pushes (the soil laws themselves have no rate term).
    pub fn normal_damping_n_s_per_m(&self) -> f64 {
        self.normal_damping_n_s_per_m
    }

    /// Forces for the current input and state. The returned `axle_moment_nm` is the part of the
    /// soil's moment about the axle not already produced by `force_n` acting at the contact
    /// point, so that `force_n` at the contact point plus `axle_moment_nm` is the full wrench.
    pub fn evaluate(&self, input: &ContactInput, state: &WheelState) -> ContactOutput {
        let r = self.model.wheel().radius_m;
        let z = input.penetration_m.min(r);
        if z <= 0.0 {
            return ContactOutput::default();
        }
        let v = input.forward_speed_m_per_s;
        let u = input.spin_rate_rad_per_s * r;
        // Wong-Reece is a law of steady rolling: its shear comes from the displacement the rim
        // accumulates as it rolls, which a wheel at rest has not. Below the rest speed the slip,
        // the slip angle and the tangential forces fade to zero with the wheel's speed, so a
        // wheel at rest is carried by the normal stresses alone and the forces stay continuous
        // through a reversal (a jump there would make the integrator chatter).
        let rolling = rest_blend(v.abs().max(u.abs()) / self.rest_speed_m_per_s);
        let vy = input.slip_velocity_m_per_s[1];
        let slip_angle = if vy == 0.0 {
            0.0
        } else {
            rolling
                * vy.atan2(v.abs())
                    .clamp(-MAX_SLIP_ANGLE_RAD, MAX_SLIP_ANGLE_RAD)
        };
        let branch = |dir: f64, slip: f64| {
            // Reverse driving is the mirror image of forward driving: flip x, solve, flip back.
            let op = Operating {
                slip: rolling * slip,
                slip_angle_rad: slip_angle,
            };
            let f = self
                .model
                .forces_at_sinkage(&self.soil, op, &state.memory, z);
            Branch {
                fx: rolling * dir * f.drawbar_pull_n,
                fy: rolling * f.lateral_n,
                vertical: f.vertical_n,
                torque: rolling * dir * f.torque_nm,
                slip: dir * rolling * slip,
            }
        };
        let f = if v * u < 0.0 {
            // A wheel spinning against its travel is outside Wong-Reece's slip range [−1, 1]:
            // seen along the rim it slips fully (i = 1), seen along its travel it slides locked
            // (i = −1). The two limits meet the law's own values at the quadrant's edges (V → 0
            // is spinning in place, rω → 0 a locked slide), so blending them by the speed ratio
            // keeps the forces continuous across the whole plane of (V, rω); no published law
            // covers the inside of this quadrant, and continuity is what the integrator needs.
            let rim_share = rest_blend(u.abs() / (u.abs() + v.abs()));
            let (spin, slide) = (branch(u.signum(), 1.0), branch(v.signum(), -1.0));
            spin.mix(&slide, rim_share)
        } else if u.abs() >= v.abs() {
            branch(
                u.signum(),
                slip_ratio(u.signum() * v, u.abs(), f64::MIN_POSITIVE),
            )
        } else {
            branch(
                v.signum(),
                slip_ratio(v.abs(), v.signum() * u, f64::MIN_POSITIVE),
            )
        };
        let (fx, fy) = (f.fx, f.fy);
        let fz =
            (f.vertical + self.normal_damping_n_s_per_m * input.penetration_rate_m_per_s).max(0.0);
        // Total soil moment about the axle (spin axis) is −T; the contact-point force already
        // contributes −r Fx, so the remainder is −T + r Fx.
        let moment = -f.torque + r * fx;
        // The power of this wrench on the wheel's material point at the contact (for a sphere
        // wheel its x velocity is V − rω; for other shapes the contact point may sit nearer the
        // axle, and the wrench acts where it is).
        let slip_x = input.slip_velocity_m_per_s[0];
        let power_in = fx * slip_x
            + fy * vy
            + fz * (-input.penetration_rate_m_per_s)
            + moment * input.spin_rate_rad_per_s;
        ContactOutput {
            force_n: [fx, fy, fz],
            axle_moment_nm: moment,
            dissipated_power_w: -power_in,
            stored_energy_j: 0.0,
            sinkage_m: z,
            slip: f.slip,
        }
    }

    /// The slope `∂(fx, fy, fz, M)/∂s` of the force (contact frame) and the axle moment along
    /// the velocity change `change` per unit of `s` [N and N·m per unit], at `input` where the
    /// model gave `at`. The law is a quadrature with clamps and branch switches, smooth only
    /// piecewise, so the slope is a forward difference of [`Self::evaluate`] itself, one
    /// evaluation per direction. It steps away from rest (in the sense of the wheel's own
    /// velocity along `change`), so that it never straddles `v_y = 0`, where a soil with a
    /// density switches side bulldozing on (`crate::wong_reece`) and the force jumps.
    pub fn force_slope(
        &self,
        input: &ContactInput,
        state: &WheelState,
        at: &ContactOutput,
        change: &VelocityChange,
    ) -> [f64; 4] {
        let r = self.model.wheel().radius_m;
        let (v, u) = (input.forward_speed_m_per_s, input.spin_rate_rad_per_s * r);
        let [sx, sy] = input.slip_velocity_m_per_s;
        let along = change.forward_m_per_s * v
            + change.slip_m_per_s[0] * sx
            + change.slip_m_per_s[1] * sy
            + change.spin_rad_per_s * r * u;
        let per_unit = change.forward_m_per_s.abs()
            + change.slip_m_per_s[0].abs()
            + change.slip_m_per_s[1].abs()
            + change.spin_rad_per_s.abs() * r;
        if per_unit == 0.0 {
            return [0.0; 4];
        }
        let speed = v
            .abs()
            .max(u.abs())
            .max(sy.abs())
            .max(self.rest_speed_m_per_s);
        let away_from_rest = if along < 0.0 { -1.0 } else { 1.0 };
        let step = away_from_rest * SLOPE_STEP * speed / per_unit;
        let moved = self.evaluate(&input.moved(change, step), state);
        let d = |a: f64, b: f64| (b - a) / step;
        [
            d(at.force_n[0], moved.force_n[0]),
            d(at.force_n[1], moved.force_n[1]),
            d(at.force_n[2], moved.force_n[2]),
            d(at.axle_moment_nm, moved.axle_moment_nm),
        ]
    }
}

/// One evaluation of the law in the wheel's frame: forces, vertical load, driving torque and
/// the signed slip.
struct Branch {
    fx: f64,
    fy: f64,
    vertical: f64,
    torque: f64,
    slip: f64,
}

impl Branch {
    /// `w` of `self` and `1 − w` of `other`.
    fn mix(&self, other: &Branch, w: f64) -> Branch {
        let m = |a: f64, b: f64| w * a + (1.0 - w) * b;
        Branch {
            fx: m(self.fx, other.fx),
            fy: m(self.fy, other.fy),
            vertical: m(self.vertical, other.vertical),
            torque: m(self.torque, other.torque),
            slip: m(self.slip, other.slip),
        }
    }
}

/// The share of the rolling forces at speed ratio `x = max(|V|, |rω|) / rest speed`: the C¹
/// smoothstep `3x² − 2x³` on [0, 1], and 1 above, so forces at working speeds are unchanged.
pub fn rest_blend(x: f64) -> f64 {
    if x >= 1.0 {
        1.0
    } else {
        x * x * (3.0 - 2.0 * x)
    }
}
