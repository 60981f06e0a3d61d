//! A permanent-magnet DC motor as a bond graph (Karnopp, Margolis & Rosenberg 2012, §3.4):
//!
//! ```text
//! supply ─⇀ 1_el ─⇀ GY(k) ─⇀ 1_rot ─⇀ (shaft, to the gearbox)
//!           ├⇀ R(R_a)          ├⇀ I(J)
//!           └⇀ I(L_a)          └⇀ R(b)
//! ```
//!
//! The armature loop is a 1-junction (one current), the gyrator is the energy conversion
//! `V_emf = k ω`, `τ = k i`, and the rotor is a 1-junction (one speed). States: the flux
//! linkage `L i` and the rotor momentum `J ω`.

use crate::block::Block;
use crate::builder::BondGraphBuilder;
use crate::error::GraphError;
use crate::graph::{ElementKind, PortCausality};
use crate::ids::{BlockId, BondId, ElementId};
use crate::signal::SignalRef;
use crate::supply_limit::SupplyLimit;

/// Motor constants, SI.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DcMotorParams {
    /// Armature (terminal) resistance [Ω].
    pub resistance_ohm: f64,
    /// Armature (terminal) inductance [H].
    pub inductance_h: f64,
    /// Torque constant = back-EMF constant [N·m/A = V·s/rad].
    pub torque_constant_n_m_per_a: f64,
    /// Rotor inertia [kg·m²].
    pub rotor_inertia_kg_m2: f64,
    /// Viscous friction of the rotor [N·m·s/rad].
    pub viscous_friction_n_m_s_per_rad: f64,
    /// Supply voltage limit [V].
    pub voltage_max_v: f64,
    /// Current limit [A].
    pub current_max_a: f64,
}

impl DcMotorParams {
    /// Checks that every constant is positive (friction: non-negative) and finite.
    pub fn validate(&self) -> Result<(), String> {
        for (name, v) in [
            ("resistance_ohm", self.resistance_ohm),
            ("inductance_h", self.inductance_h),
            ("torque_constant_n_m_per_a", self.torque_constant_n_m_per_a),
            ("rotor_inertia_kg_m2", self.rotor_inertia_kg_m2),
            ("voltage_max_v", self.voltage_max_v),
            ("current_max_a", self.current_max_a),
        ] {
            if !(v > 0.0 && v.is_finite()) {
                return Err(format!("{name} must be > 0, got {v}"));
            }
        }
        let b = self.viscous_friction_n_m_s_per_rad;
        if !(b >= 0.0 && b.is_finite()) {
            return Err(format!(
                "viscous_friction_n_m_s_per_rad must be >= 0, got {b}"
            ));
        }
        Ok(())
    }
}

/// How the motor is powered.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Supply {
    /// An ideal voltage source following a signal, without limits (MSe).
    Ideal(SignalRef),
    /// A voltage command limited by the supply voltage and the current limit (MSe driven by a
    /// [`SupplyLimit`] block).
    Limited(SignalRef),
    /// An electrical power port: the outside (a battery, a power bus) imposes the voltage and
    /// receives the current.
    Port,
}

/// Handles to a motor's parts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DcMotor {
    /// The supply element (MSe or port).
    pub supply: ElementId,
    /// The supply bond: effort = terminal voltage, flow = current.
    pub supply_bond: BondId,
    /// The armature inductance (its state is L·i).
    pub inductance: ElementId,
    /// The inductance bond (flow = current).
    pub current_bond: BondId,
    /// The rotor inertia (its state is J·ω).
    pub rotor: ElementId,
    /// The rotor bond (flow = shaft speed ω).
    pub rotor_bond: BondId,
    /// The rotor 1-junction: connect the gearbox here with a bond out of it.
    pub shaft: ElementId,
    /// The supply-limit block, for [`Supply::Limited`].
    pub limiter: Option<BlockId>,
}

/// Adds a DC motor named `name` (element names are `name.part`); fails on invalid constants.
pub fn add_dc_motor(
    b: &mut BondGraphBuilder,
    name: &str,
    p: &DcMotorParams,
    supply: Supply,
) -> Result<DcMotor, GraphError> {
    p.validate().map_err(|reason| GraphError::Element {
        element: name.to_string(),
        kind: "DC motor",
        reason,
    })?;
    let n = |part: &str| format!("{name}.{part}");
    let supply_el = match supply {
        Supply::Port => b.add(n("supply"), ElementKind::Port(PortCausality::EffortIn)),
        // A placeholder until the limiter block exists; replaced below.
        _ => b.add(n("supply"), ElementKind::se(0.0)),
    };
    let j_el = b.add(n("armature"), ElementKind::One);
    let r_a = b.add(n("Ra"), ElementKind::resistor(p.resistance_ohm));
    let l_a = b.add(n("La"), ElementKind::inertia(p.inductance_h, 0.0));
    let gy = b.add(n("emf"), ElementKind::gy(p.torque_constant_n_m_per_a));
    let shaft = b.add(n("rotor_speed"), ElementKind::One);
    let rotor = b.add(n("J"), ElementKind::inertia(p.rotor_inertia_kg_m2, 0.0));
    let friction = b.add(
        n("b"),
        ElementKind::resistor(p.viscous_friction_n_m_s_per_rad),
    );
    let supply_bond = b.named_bond(n("b_supply"), supply_el, j_el, 1);
    b.named_bond(n("b_Ra"), j_el, r_a, 1);
    let current_bond = b.named_bond(n("b_La"), j_el, l_a, 1);
    b.named_bond(n("b_emf_el"), j_el, gy, 1);
    b.named_bond(n("b_emf_mech"), gy, shaft, 1);
    let rotor_bond = b.named_bond(n("b_J"), shaft, rotor, 1);
    b.named_bond(n("b_friction"), shaft, friction, 1);
    let limiter = match supply {
        Supply::Ideal(s) => {
            b.set_kind(supply_el, ElementKind::mse(s));
            None
        }
        Supply::Limited(command) => {
            let k = b.block(
                n("supply_limit"),
                Block::SupplyLimit(SupplyLimit {
                    command,
                    motor_speed: SignalRef::flow(rotor_bond),
                    torque_constant_n_m_per_a: p.torque_constant_n_m_per_a,
                    resistance_ohm: p.resistance_ohm,
                    voltage_max_v: p.voltage_max_v,
                    current_max_a: p.current_max_a,
                }),
            );
            b.set_kind(supply_el, ElementKind::mse(SignalRef::Block(k)));
            Some(k)
        }
        Supply::Port => None,
    };
    Ok(DcMotor {
        supply: supply_el,
        supply_bond,
        inductance: l_a,
        current_bond,
        rotor,
        rotor_bond,
        shaft,
        limiter,
    })
}
