//! A PI velocity servo at a 1-DoF joint port, the imposed motions of a single-wheel test rig.

use roverdyn_system::{
    Component, ComponentPower, ComponentStates, MechanismView, PortEfforts, PortUse,
};

/// Holds joint `joint`'s rate at `target` (at `−target` from `reverse_at_s` on) with
/// `τ = kp e + ki ∫e`, `e = target − q̇`.
///
/// It is an ideal source: the power it delivers, `τ q̇`, is booked as supplied, and it stores
/// nothing (the integral is a controller state, not an energy store).
#[derive(Debug, Clone)]
pub struct VelocityServo {
    /// Component name (output column `<name>.effort`).
    pub name: String,
    /// The 1-DoF joint it drives.
    pub joint: String,
    /// The joint's index in the velocity vector.
    pub dof: usize,
    /// Rate to hold [m/s or rad/s].
    pub target: f64,
    /// From this time on the target is reversed [s]; `f64::INFINITY` never.
    pub reverse_at_s: f64,
    /// Proportional gain [N·s/m or N·m·s/rad].
    pub kp: f64,
    /// Integral gain [N/m or N·m/rad].
    pub ki: f64,
}

impl VelocityServo {
    fn target_at(&self, t_s: f64) -> f64 {
        if t_s < self.reverse_at_s {
            self.target
        } else {
            -self.target
        }
    }

    fn effort(&self, t_s: f64, rate: f64, integral: f64) -> f64 {
        self.kp * (self.target_at(t_s) - rate) + self.ki * integral
    }
}

impl Component for VelocityServo {
    fn name(&self) -> &str {
        &self.name
    }

    fn ports(&self) -> Vec<PortUse> {
        vec![PortUse::joint_effort(self.joint.clone())]
    }

    fn n_states(&self) -> usize {
        1
    }

    fn evaluate(
        &mut self,
        view: &MechanismView<'_>,
        states: ComponentStates<'_>,
        rates: &mut [f64],
        efforts: &mut PortEfforts,
    ) -> ComponentPower {
        let rate = view.v[self.dof];
        let tau = self.effort(view.t, rate, states.continuous[0]);
        rates[0] = self.target_at(view.t) - rate;
        efforts.tau[self.dof] += tau;
        ComponentPower {
            supplied_w: tau * rate,
            dissipated_w: 0.0,
        }
    }

    fn signal_names(&self) -> Vec<String> {
        vec!["effort".into()]
    }

    fn signals(&self, view: &MechanismView<'_>, states: ComponentStates<'_>, out: &mut Vec<f64>) {
        out.push(self.effort(view.t, view.v[self.dof], states.continuous[0]));
    }
}
