//! A PI velocity servo at a 1-DoF joint port, the imposed motions of a single-wheel test rig.

use roverdyn_system::{Component, ComponentPower, MechanismView, PortEfforts, PortUse};

/// Holds joint `joint`'s rate at `target` with `τ = kp e + ki ∫e`, `e = target − q̇`.
///
/// It is an ideal source: the power it delivers, `τ q̇`, is booked as supplied, and it stores
/// nothing (the integral is a controller state, not an energy store).
#[derive(Debug, Clone)]
pub(crate) struct VelocityServo {
    pub name: String,
    pub joint: String,
    pub dof: usize,
    pub target: f64,
    pub kp: f64,
    pub ki: f64,
}

impl VelocityServo {
    fn effort(&self, rate: f64, integral: f64) -> f64 {
        self.kp * (self.target - rate) + self.ki * integral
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
        states: &[f64],
        rates: &mut [f64],
        efforts: &mut PortEfforts,
    ) -> ComponentPower {
        let rate = view.v[self.dof];
        let tau = self.effort(rate, states[0]);
        rates[0] = self.target - rate;
        efforts.tau[self.dof] += tau;
        ComponentPower {
            supplied_w: tau * rate,
            dissipated_w: 0.0,
        }
    }

    fn signal_names(&self) -> Vec<String> {
        vec!["effort".into()]
    }

    fn signals(&self, view: &MechanismView<'_>, states: &[f64], out: &mut Vec<f64>) {
        out.push(self.effort(view.v[self.dof], states[0]));
    }
}
