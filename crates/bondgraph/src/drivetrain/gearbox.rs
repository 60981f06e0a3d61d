//! A gearbox with losses and output compliance:
//!
//! ```text
//! (motor shaft 1) ─⇀ TF(1/N) ─⇀ 1_out ─⇀ 0_shaft ─⇀ (joint or load)
//!                              └⇀ R(friction)  └⇀ 1_twist ─⇀ C(k_t), R(c_t)
//! ```
//!
//! The TF with modulus 1/N gives `ω_out = ω_motor / N` and `τ_motor = τ_out / N`. The losses
//! are a smoothed Coulomb plus viscous friction at the output; [`GearboxParams::from_efficiency`]
//! sizes the Coulomb term so that at the rated output torque the efficiency is the data sheet's
//! (a constant-loss approximation of a load-dependent efficiency). The torsional compliance
//! `k_t` with damping `c_t` sits between the gearbox output (speed ω_out) and the joint (speed
//! q̇), so the shaft torque is the state-dependent `k_t Δθ + c_t (ω_out − q̇)`.

use crate::builder::BondGraphBuilder;
use crate::error::GraphError;
use crate::graph::ElementKind;
use crate::ids::{BondId, ElementId};
use crate::law::{Law, ScalarLaw};

/// Gearbox constants, SI, output side.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GearboxParams {
    /// Reduction ratio N = motor speed / output speed (> 0).
    pub ratio: f64,
    /// Coulomb friction torque at the output [N·m].
    pub coulomb_friction_n_m: f64,
    /// Viscous friction at the output [N·m·s/rad].
    pub viscous_friction_n_m_s_per_rad: f64,
    /// Speed below which the Coulomb friction is smoothed (tanh) [rad/s].
    pub friction_velocity_scale_rad_s: f64,
    /// Torsional stiffness at the output [N·m/rad].
    pub stiffness_n_m_per_rad: f64,
    /// Torsional damping at the output [N·m·s/rad].
    pub damping_n_m_s_per_rad: f64,
}

impl GearboxParams {
    /// A gearbox whose Coulomb loss gives `efficiency` at `rated_output_torque_n_m`:
    /// η = τ_out / (τ_out + τ_loss), so τ_loss = τ_out (1 − η) / η.
    pub fn from_efficiency(
        ratio: f64,
        efficiency: f64,
        rated_output_torque_n_m: f64,
        stiffness_n_m_per_rad: f64,
        damping_n_m_s_per_rad: f64,
    ) -> Self {
        GearboxParams {
            ratio,
            coulomb_friction_n_m: rated_output_torque_n_m * (1.0 - efficiency) / efficiency,
            viscous_friction_n_m_s_per_rad: 0.0,
            friction_velocity_scale_rad_s: 1e-2,
            stiffness_n_m_per_rad,
            damping_n_m_s_per_rad,
        }
    }

    /// Checks the constants.
    pub fn validate(&self) -> Result<(), String> {
        for (name, v) in [
            ("ratio", self.ratio),
            (
                "friction_velocity_scale_rad_s",
                self.friction_velocity_scale_rad_s,
            ),
            ("stiffness_n_m_per_rad", self.stiffness_n_m_per_rad),
        ] {
            if !(v > 0.0 && v.is_finite()) {
                return Err(format!("{name} must be > 0, got {v}"));
            }
        }
        for (name, v) in [
            ("coulomb_friction_n_m", self.coulomb_friction_n_m),
            (
                "viscous_friction_n_m_s_per_rad",
                self.viscous_friction_n_m_s_per_rad,
            ),
            ("damping_n_m_s_per_rad", self.damping_n_m_s_per_rad),
        ] {
            if !(v >= 0.0 && v.is_finite()) {
                return Err(format!("{name} must be >= 0, got {v}"));
            }
        }
        Ok(())
    }
}

/// Handles to a gearbox's parts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gearbox {
    /// The bond into the output 1-junction: its flow is the gearbox output speed ω_out.
    pub output_bond: BondId,
    /// The output-shaft 0-junction (common torque): connect the joint or the load with a bond
    /// out of it; that bond's flow is the joint speed.
    pub shaft: ElementId,
    /// The torsional spring (its state is the twist Δθ).
    pub spring: ElementId,
}

/// Adds a gearbox driven from the 1-junction `input` (a motor shaft); fails on invalid constants.
pub fn add_gearbox(
    b: &mut BondGraphBuilder,
    name: &str,
    input: ElementId,
    p: &GearboxParams,
) -> Result<Gearbox, GraphError> {
    p.validate().map_err(|reason| GraphError::Element {
        element: name.to_string(),
        kind: "gearbox",
        reason,
    })?;
    let n = |part: &str| format!("{name}.{part}");
    let tf = b.add(n("ratio"), ElementKind::tf(1.0 / p.ratio));
    let out = b.add(n("output_speed"), ElementKind::One);
    let friction = b.add(
        n("friction"),
        ElementKind::R(Law::Scalar(ScalarLaw::TanhFriction {
            coulomb: p.coulomb_friction_n_m,
            viscous: p.viscous_friction_n_m_s_per_rad,
            velocity_scale: p.friction_velocity_scale_rad_s,
        })),
    );
    let shaft = b.add(n("shaft_torque"), ElementKind::Zero);
    let twist = b.add(n("twist_rate"), ElementKind::One);
    let spring = b.add(
        n("stiffness"),
        ElementKind::spring(p.stiffness_n_m_per_rad, 0.0),
    );
    let damper = b.add(n("damping"), ElementKind::resistor(p.damping_n_m_s_per_rad));
    b.named_bond(n("b_in"), input, tf, 1);
    let output_bond = b.named_bond(n("b_out"), tf, out, 1);
    b.named_bond(n("b_friction"), out, friction, 1);
    b.named_bond(n("b_shaft"), out, shaft, 1);
    b.named_bond(n("b_twist"), shaft, twist, 1);
    b.named_bond(n("b_spring"), twist, spring, 1);
    b.named_bond(n("b_damping"), twist, damper, 1);
    Ok(Gearbox {
        output_bond,
        shaft,
        spring,
    })
}
