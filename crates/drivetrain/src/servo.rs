//! `[[servos]]`: a plain joint velocity servo, for studies that do not need a motor's electrical
//! side (the DC-motor drives of `[[drivetrain.drive]]` are the full model).
//!
//! ```toml
//! [[servos]]
//! joint = "spin_fl"                  # a revolute or prismatic joint
//! name = "servo_fl"                  # default "<joint>_servo"; columns "<name>.effort", ...
//! gain_n_m_s_per_rad = 50.0          # kv: τ = kv (ω* − ω) (N·s/m on a prismatic joint)
//! torque_limit_n_m = 60.0            # optional: |τ| ≤ limit (N on a prismatic joint)
//! speed_rad_per_s = 0.351            # or speed_schedule = { time_s = [..], rad_per_s = [..] }
//! ```
//!
//! The law is a velocity actuator with saturation, `τ = clamp(kv (ω*(t) − ω), −τ_max, τ_max)`,
//! the same as a MuJoCo `<velocity>` actuator with `forcerange`. It is continuous in the state
//! (the clamp has a kink, not a jump). It is an ideal source: the power it delivers, `τ ω`, is
//! booked as supplied, and it stores and dissipates nothing.

use crate::error::ComponentError;
use roverdyn_bondgraph::TimeTable;
use roverdyn_multibody::Model;
use roverdyn_system::{
    Component, ComponentPower, ComponentStates, MechanismView, PortEfforts, PortUse,
};
use serde::Deserialize;

/// A speed setpoint against time.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ServoSchedule {
    /// Times [s], strictly increasing.
    pub time_s: Vec<f64>,
    /// Setpoints at those times [rad/s or m/s]; linear in between, held outside.
    pub rad_per_s: Vec<f64>,
}

/// `[[servos]]`: one servo as written.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ServoSpec {
    /// Component name and column prefix; default `<joint>_servo`.
    #[serde(default)]
    pub name: Option<String>,
    /// The driven joint (1 DoF).
    pub joint: String,
    /// Velocity gain kv [N·m·s/rad, or N·s/m on a prismatic joint], > 0.
    pub gain_n_m_s_per_rad: f64,
    /// Largest |effort| [N·m, or N]; default unlimited.
    #[serde(default)]
    pub torque_limit_n_m: Option<f64>,
    /// Constant setpoint [rad/s, or m/s] (or `speed_schedule`).
    #[serde(default)]
    pub speed_rad_per_s: Option<f64>,
    /// Setpoint against time (or `speed_rad_per_s`).
    #[serde(default)]
    pub speed_schedule: Option<ServoSchedule>,
}

/// The setpoint: constant or a time table.
#[derive(Debug, Clone)]
enum Setpoint {
    Constant(f64),
    Schedule(TimeTable),
}

impl Setpoint {
    fn at(&self, t: f64) -> f64 {
        match self {
            Setpoint::Constant(w) => *w,
            Setpoint::Schedule(table) => table.value_at(t),
        }
    }
}

/// A velocity servo at a joint port, as a component.
#[derive(Debug, Clone)]
pub struct JointServo {
    name: String,
    joint: String,
    dof: usize,
    gain: f64,
    limit: f64,
    setpoint: Setpoint,
}

/// The effort of a saturated velocity servo: `clamp(kv (ω* − ω), −limit, limit)`.
pub fn servo_effort(gain: f64, limit: f64, setpoint: f64, rate: f64) -> f64 {
    (gain * (setpoint - rate)).clamp(-limit, limit)
}

impl JointServo {
    /// The servo of `spec` (at `path`, e.g. `servos[2]`) on `model`, checked.
    pub fn build(spec: &ServoSpec, model: &Model, path: &str) -> Result<Self, ComponentError> {
        let err =
            |field: &str, reason: String| ComponentError::new(format!("{path}.{field}"), reason);
        let id = model
            .joint_by_name(&spec.joint)
            .ok_or_else(|| err("joint", format!("no joint named `{}`", spec.joint)))?;
        let joint = model.joint(id);
        if joint.nv() != 1 {
            return Err(err(
                "joint",
                format!(
                    "a servo drives a 1-DoF joint, `{}` has {} DoF",
                    spec.joint,
                    joint.nv()
                ),
            ));
        }
        let name = spec
            .name
            .clone()
            .unwrap_or_else(|| format!("{}_servo", spec.joint));
        // The name prefixes the servo's columns (`roverdyn_io::names`).
        roverdyn_io::names::check_name(&name, roverdyn_io::names::Dots::Forbidden)
            .map_err(|reason| err("name", reason))?;
        let g = spec.gain_n_m_s_per_rad;
        if !(g.is_finite() && g > 0.0) {
            return Err(err("gain_n_m_s_per_rad", format!("must be > 0, got {g}")));
        }
        let limit = match spec.torque_limit_n_m {
            Some(l) if !(l.is_finite() && l > 0.0) => {
                return Err(err("torque_limit_n_m", format!("must be > 0, got {l}")));
            }
            Some(l) => l,
            None => f64::INFINITY,
        };
        let setpoint = match (&spec.speed_rad_per_s, &spec.speed_schedule) {
            (Some(w), None) if w.is_finite() => Setpoint::Constant(*w),
            (Some(w), None) => {
                return Err(err("speed_rad_per_s", format!("must be finite, got {w}")));
            }
            (None, Some(s)) => Setpoint::Schedule(
                TimeTable::new(s.time_s.clone(), s.rad_per_s.clone())
                    .map_err(|reason| err("speed_schedule", reason))?,
            ),
            (Some(_), Some(_)) => {
                return Err(err(
                    "speed_schedule",
                    "give either speed_rad_per_s or speed_schedule, not both".into(),
                ));
            }
            (None, None) => {
                return Err(err(
                    "speed_rad_per_s",
                    "required (or speed_schedule)".into(),
                ));
            }
        };
        Ok(Self {
            name,
            joint: spec.joint.clone(),
            dof: joint.v_offset,
            gain: g,
            limit,
            setpoint,
        })
    }

    fn effort(&self, view: &MechanismView<'_>) -> f64 {
        servo_effort(
            self.gain,
            self.limit,
            self.setpoint.at(view.t),
            view.v[self.dof],
        )
    }
}

impl Component for JointServo {
    fn name(&self) -> &str {
        &self.name
    }

    fn ports(&self) -> Vec<PortUse> {
        vec![PortUse::joint_effort(self.joint.clone())]
    }

    fn evaluate(
        &mut self,
        view: &MechanismView<'_>,
        _states: ComponentStates<'_>,
        _rates: &mut [f64],
        efforts: &mut PortEfforts,
    ) -> ComponentPower {
        let tau = self.effort(view);
        efforts.tau[self.dof] += tau;
        // τ = kv (ω* − ω) has the slope −kv in ω until it saturates.
        if efforts.dampers_requested() && tau.abs() < self.limit {
            efforts.joint_dampers[self.dof] += self.gain;
        }
        ComponentPower {
            supplied_w: tau * view.v[self.dof],
            dissipated_w: 0.0,
        }
    }

    fn signal_names(&self) -> Vec<String> {
        vec!["effort".into(), "setpoint".into()]
    }

    fn signals(&self, view: &MechanismView<'_>, _states: ComponentStates<'_>, out: &mut Vec<f64>) {
        out.extend([self.effort(view), self.setpoint.at(view.t)]);
    }
}

/// The servos of a scenario's `[[servos]]`, checked against `model`.
pub fn build_servos(specs: &[ServoSpec], model: &Model) -> Result<Vec<JointServo>, ComponentError> {
    specs
        .iter()
        .enumerate()
        .map(|(k, s)| JointServo::build(s, model, &format!("servos[{k}]")))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_effort_is_proportional_until_it_saturates() {
        assert_eq!(servo_effort(50.0, 60.0, 1.0, 0.5), 25.0);
        assert_eq!(servo_effort(50.0, 60.0, 1.0, -1.0), 60.0);
        assert_eq!(servo_effort(50.0, 60.0, -1.0, 1.0), -60.0);
        assert_eq!(servo_effort(50.0, f64::INFINITY, 0.0, 3.0), -150.0);
    }
}
