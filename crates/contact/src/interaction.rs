//! The interaction model of one wheel-surface pair: the right half of seed Fig. 5, switched in
//! only while the surfaces overlap.
//!
//! It wraps a terramechanics [`WheelModel`] and owns the energy bookkeeping the model's pure
//! `evaluate` leaves to its caller:
//! - the tangential spring extensions of `rigid` and `hybrid` (seed eq. 5) are continuous states:
//!   `ẏ = v_slip` on a sticking axis and `ẏ = 0` on a sliding one (its anchor moves with the
//!   wheel), the same rule the models' dissipation formula assumes;
//! - the stored energy is `½ kn z₊² + ½ ks |y|²`, also while separated (the springs are released
//!   in `after_step`, which books what they held as dissipated);
//! - after an accepted step the extensions are clamped to the capacity of that instant
//!   ([`tangential_spring::slide_anchor`](roverdyn_terramechanics::models::tangential_spring::slide_anchor)),
//!   and the released energy is returned.

use roverdyn_terramechanics::models::hybrid::HybridModel;
use roverdyn_terramechanics::models::rigid::RigidModel;
use roverdyn_terramechanics::models::tangential_spring::{self as spring, Coupling, KelvinVoigt};
use roverdyn_terramechanics::models::wong_reece_model::WongReeceModel;
use roverdyn_terramechanics::models::{
    ContactInput, ContactOutput, VelocityChange, WheelModel, WheelState,
};
use roverdyn_terramechanics::{Soil, TerraError};

use crate::contact_damper::psd_part;
use nalgebra::{Matrix4, Vector4};

/// How the shear capacity of the tangential springs follows from the normal force.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Capacity {
    /// Coulomb: μ Fn.
    Coulomb { friction_coefficient: f64 },
    /// The seed's soil shear capacity `c A + Fn tan φ` (eq. 6), from the hybrid model.
    SoilShear,
}

/// The Kelvin-Voigt springs of the `rigid` and `hybrid` models.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Springs {
    normal: KelvinVoigt,
    tangential: KelvinVoigt,
    coupling: Coupling,
    capacity: Capacity,
}

/// One pair's interaction model.
#[derive(Debug, Clone, PartialEq)]
pub struct InteractionModel {
    model: WheelModel,
    springs: Option<Springs>,
}

/// What one evaluation gives.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct InteractionOutput {
    /// The model's output (force in C, axle moment, sinkage).
    pub output: ContactOutput,
    /// Rates of the spring extensions [m/s].
    pub extension_rate_m_per_s: [f64; 2],
    /// Energy stored in the springs \[J\].
    pub stored_energy_j: f64,
    /// Its rate along the current motion \[W\].
    pub stored_power_w: f64,
    /// `−∂f_C/∂v_C`, the slope of the force in C along each of C's axes with respect to the
    /// velocity of the wheel's point at C (x, y tangential, z normal) [N·s/m]: the Kelvin-Voigt
    /// dampers while they act (a sticking tangential spring, an unclamped normal force), 0
    /// otherwise. The implicit-damping integrator folds it into the mass matrix.
    pub damping_c_n_s_per_m: [f64; 3],
}

impl InteractionModel {
    /// Coulomb friction μ on rigid ground with Kelvin-Voigt springs (`rigid`).
    pub fn rigid(
        normal: KelvinVoigt,
        tangential: KelvinVoigt,
        friction_coefficient: f64,
    ) -> Result<Self, TerraError> {
        Ok(Self {
            model: WheelModel::Rigid(RigidModel::new(normal, tangential, friction_coefficient)?),
            springs: Some(Springs {
                normal,
                tangential,
                coupling: Coupling::Isotropic,
                capacity: Capacity::Coulomb {
                    friction_coefficient,
                },
            }),
        })
    }

    /// The seed's hybrid compliant/terramechanics model on `soil` (`hybrid`, §3.4).
    pub fn hybrid(
        normal: KelvinVoigt,
        tangential: KelvinVoigt,
        soil: Soil,
    ) -> Result<Self, TerraError> {
        Ok(Self {
            model: WheelModel::Hybrid(HybridModel::new(normal, tangential, soil)?),
            springs: Some(Springs {
                normal,
                tangential,
                coupling: Coupling::PerAxis,
                capacity: Capacity::SoilShear,
            }),
        })
    }

    /// The Wong-Reece stress integration at the penetration (`wong-reece`).
    pub fn wong_reece(model: WongReeceModel) -> Self {
        Self {
            model: WheelModel::WongReece(model),
            springs: None,
        }
    }

    /// Whether the model carries two spring-extension states.
    pub fn has_springs(&self) -> bool {
        self.springs.is_some()
    }

    /// Whether the model reloads on earlier passes' ruts (seed C.4): only wong-reece does.
    pub fn reads_terrain_memory(&self) -> bool {
        matches!(self.model, WheelModel::WongReece(_))
    }

    /// The law's name, for messages.
    pub fn law_name(&self) -> &'static str {
        match self.model {
            WheelModel::Rigid(_) => "rigid",
            WheelModel::Hybrid(_) => "hybrid",
            WheelModel::WongReece(_) => "wong-reece",
        }
    }

    /// The diagonal slopes of a law without springs: wong-reece's normal damper while the
    /// normal force pushes (its rolling forces' slopes come from [`Self::damper`]).
    fn law_damping(&self, output: &ContactOutput) -> [f64; 3] {
        match &self.model {
            WheelModel::WongReece(m) if output.force_n[2] > 0.0 => {
                [0.0, 0.0, m.normal_damping_n_s_per_m()]
            }
            _ => [0.0; 3],
        }
    }

    /// The pair's damper `K = −∂y/∂w` (see [`crate::contact_damper`]) at `input`, where the
    /// evaluation with soil `state` gave `out`: the output `y = (f_x, f_y, f_z, M)` in the
    /// velocities it is conjugate to, `w = (v_x, v_y, v_z, ω)`, positive semi-definite. The
    /// springs' Kelvin-Voigt dampers act on the point's velocity alone: `diag(d, 0)`.
    /// Wong-Reece's rolling forces depend on the axle's speed `V` and the rim's `rω`
    /// separately, through the slip and the rest blend: a change of `v_x` at a fixed spin moves
    /// `V` as much, and a change of `ω` at a fixed point velocity moves `V` by `lever_m`
    /// ([`crate::contact_damper::spin_lever_m`]). Three more evaluations of the law: ask only
    /// for the implicit integrator.
    pub fn damper(
        &self,
        input: &ContactInput,
        state: &WheelState,
        out: &InteractionOutput,
        lever_m: f64,
    ) -> Matrix4<f64> {
        let d = out.damping_c_n_s_per_m;
        let diagonal = Matrix4::from_diagonal(&Vector4::new(d[0], d[1], d[2], 0.0));
        let WheelModel::WongReece(m) = &self.model else {
            return diagonal;
        };
        let directions = [
            VelocityChange::point_x(),
            VelocityChange::point_y(),
            VelocityChange::spin(lever_m),
        ];
        let mut k = diagonal;
        for (col, change) in [0, 1, 3].into_iter().zip(&directions) {
            let slope = m.force_slope(input, state, &out.output, change);
            k.set_column(col, &(-Vector4::from(slope)));
        }
        // The normal damper's own column (v_z moves only the rate term): k[(2, 2)] = d_n.
        psd_part(&k)
    }

    fn capacity_n(&self, s: &Springs, normal_force_n: f64, input: &ContactInput) -> f64 {
        match (s.capacity, &self.model) {
            (
                Capacity::Coulomb {
                    friction_coefficient,
                },
                _,
            ) => friction_coefficient * normal_force_n,
            (Capacity::SoilShear, WheelModel::Hybrid(m)) => {
                m.shear_capacity_n(normal_force_n, input.radius_m, input.width_m)
            }
            (Capacity::SoilShear, _) => 0.0,
        }
    }

    fn stored(s: &Springs, z: f64, y: [f64; 2]) -> f64 {
        0.5 * s.normal.stiffness_n_per_m * z.max(0.0).powi(2)
            + 0.5 * s.tangential.stiffness_n_per_m * (y[0] * y[0] + y[1] * y[1])
    }

    /// Forces and state rates at `input` with spring extensions `y` and soil `state`.
    pub fn evaluate(
        &self,
        input: &ContactInput,
        y: [f64; 2],
        state: &WheelState,
    ) -> InteractionOutput {
        let z = input.penetration_m;
        let st = WheelState {
            spring_extension_m: y,
            ..*state
        };
        let output = if z > 0.0 {
            self.model.evaluate(input, &st)
        } else {
            ContactOutput::default()
        };
        let Some(s) = self.springs else {
            return InteractionOutput {
                output,
                damping_c_n_s_per_m: self.law_damping(&output),
                ..Default::default()
            };
        };
        let mut rate = [0.0; 2];
        let mut damping = [0.0; 3];
        if z > 0.0 {
            let cap = self.capacity_n(&s, output.force_n[2], input);
            let v = input.slip_velocity_m_per_s;
            let (_, sat) = spring::tangential(s.tangential, y, v, cap, s.coupling);
            for a in 0..2 {
                rate[a] = if sat[a] { 0.0 } else { v[a] };
                // A saturated axis sits on the capacity, which does not follow its velocity.
                damping[a] = if sat[a] {
                    0.0
                } else {
                    s.tangential.damping_n_s_per_m
                };
            }
            // ż = −v_z: Fn = kn z + dn ż has the slope −dn in v_z while it pushes.
            if output.force_n[2] > 0.0 {
                damping[2] = s.normal.damping_n_s_per_m;
            }
        }
        let zr = if z > 0.0 {
            s.normal.stiffness_n_per_m * z * input.penetration_rate_m_per_s
        } else {
            0.0
        };
        InteractionOutput {
            output,
            extension_rate_m_per_s: rate,
            stored_energy_j: Self::stored(&s, z, y),
            stored_power_w: zr + s.tangential.stiffness_n_per_m * (y[0] * rate[0] + y[1] * rate[1]),
            damping_c_n_s_per_m: damping,
        }
    }

    /// Energy stored at `input` with extensions `y` \[J\].
    pub fn stored_energy(&self, input: &ContactInput, y: [f64; 2]) -> f64 {
        self.springs
            .map_or(0.0, |s| Self::stored(&s, input.penetration_m, y))
    }

    /// The discrete update after an accepted step: releases the springs when separated, and
    /// otherwise slides the anchors so that the spring force alone respects the capacity.
    /// Returns the elastic energy released \[J\], ≥ 0.
    pub fn after_step(&self, input: &ContactInput, y: &mut [f64; 2]) -> f64 {
        let Some(s) = self.springs else {
            return 0.0;
        };
        let before = Self::stored(&s, 0.0, *y);
        if input.penetration_m <= 0.0 {
            *y = [0.0; 2];
        } else {
            let (fz, _) = spring::normal(
                s.normal,
                input.penetration_m,
                input.penetration_rate_m_per_s,
            );
            let cap = self.capacity_n(&s, fz, input);
            // The extension itself is integrated as a state; only the anchor slides here.
            spring::slide_anchor(s.tangential, y, cap, s.coupling);
        }
        before - Self::stored(&s, 0.0, *y)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const KV: KelvinVoigt = KelvinVoigt {
        stiffness_n_per_m: 4.9e5,
        damping_n_s_per_m: 3000.0,
    };

    /// The rigid model's forces at the contact point's velocity `v` in C (`ż = −v_z`).
    fn force(m: &InteractionModel, y: [f64; 2], v: [f64; 3]) -> InteractionOutput {
        let input = ContactInput {
            penetration_m: 1e-3,
            penetration_rate_m_per_s: -v[2],
            slip_velocity_m_per_s: [v[0], v[1]],
            radius_m: 0.1425,
            width_m: 0.12,
            ..Default::default()
        };
        m.evaluate(&input, y, &WheelState::default())
    }

    #[test]
    fn the_damping_slopes_are_the_forces_derivatives_in_the_point_velocity() {
        let m = InteractionModel::rigid(KV, KV, 0.8).unwrap();
        // Sticking (|F_t| = ks |y| ≈ 49 N ≪ μ Fn ≈ 390 N) and pushing: every axis damps.
        let (y, v) = ([1e-4, -5e-5], [1e-3, 2e-3, -1e-3]);
        let at = force(&m, y, v);
        // The forces are linear in v here, so a forward difference is exact up to rounding:
        // 1e-6 m/s moves them by ~3e-3 N, known to ~1e-13 N, so 1e-6 relative is ample.
        let dv = 1e-6;
        for a in 0..3 {
            let mut w = v;
            w[a] += dv;
            let slope = -(force(&m, y, w).output.force_n[a] - at.output.force_n[a]) / dv;
            let d = at.damping_c_n_s_per_m[a];
            assert!((slope - d).abs() < 1e-6 * d, "axis {a}: {slope} vs {d}");
        }
        // Sliding on the friction circle (ks |y| ≫ μ Fn), the tangential force sits on the
        // capacity: no tangential slope is declared, as the anchor slides.
        let sliding = force(&m, [0.01, 0.0], v);
        assert_eq!(sliding.damping_c_n_s_per_m[..2], [0.0, 0.0]);
        assert_eq!(sliding.damping_c_n_s_per_m[2], KV.damping_n_s_per_m);
    }
}
