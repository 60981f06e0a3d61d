//! The locomotion component: from the chassis pose and the command (or the navigator's), each
//! wheel's steer angle and spin rate by the mode's law, applied by servo laws at the joints.
//! Drive joints get the saturated velocity servo of `[[servos]]`
//! (`roverdyn_drivetrain::servo_effort`); steer joints a saturated PD position servo,
//! `τ = clamp(kp (δ* − δ) − kd δ̇, ±limit)`. Both are ideal sources: the power they put in,
//! `Σ τ q̇`, is booked as supplied, and they store and dissipate nothing, so the audit holds.
//!
//! With the drivetrain as actuators (no servo gains) it drives no port: it publishes the
//! setpoints on the signal path ([`roverdyn_system::SignalPlan`]) for the joints' DC-motor
//! drives, and its power terms are zero.

use crate::ackermann::ackermann;
use crate::crab::crab;
use crate::geometry::WheelJoints;
use crate::point_turn::point_turn;
use crate::pure_pursuit::{PlanarPose, curvature, goal_point};
use crate::steer_fold::fold;
use crate::waypoints::{SequencerParams, WaypointLog, advance};
use crate::wheel_velocity::{WheelCommand, WheelGeometry};
use nalgebra::{Vector2, Vector3};
use roverdyn_bondgraph::TimeTable;
use roverdyn_drivetrain::servo_effort;
use roverdyn_multibody::BodyId;
use roverdyn_system::{
    Component, ComponentPower, ComponentStates, ComponentStatesMut, MechanismView, PortEfforts,
    PortUse,
};

/// A command: constant or against time.
#[derive(Debug, Clone)]
pub enum Signal {
    /// A constant.
    Constant(f64),
    /// Linear between the table's points, held outside.
    Schedule(TimeTable),
}

impl Signal {
    /// Its value at `t`.
    pub fn at(&self, t: f64) -> f64 {
        match self {
            Signal::Constant(x) => *x,
            Signal::Schedule(table) => table.value_at(t),
        }
    }
}

/// What drives the chassis.
#[derive(Debug, Clone)]
pub enum Command {
    /// Speed [m/s] and yaw rate [rad/s].
    Ackermann {
        /// Speed of the reference point.
        speed: Signal,
        /// Yaw rate.
        yaw_rate: Signal,
    },
    /// Yaw rate in place [rad/s].
    PointTurn {
        /// Yaw rate.
        yaw_rate: Signal,
    },
    /// Speed [m/s] along a direction [rad] from the chassis x axis.
    Crab {
        /// Speed.
        speed: Signal,
        /// Direction of travel.
        angle: Signal,
    },
    /// Pure pursuit of waypoints, through the Ackermann law.
    Navigate(Navigator),
}

/// Pure pursuit along a waypoint list (see `pure_pursuit`, `waypoints`).
#[derive(Debug, Clone)]
pub struct Navigator {
    /// The waypoints in the world [m].
    pub waypoints: Vec<Vector2<f64>>,
    /// Where the reference point starts, the first segment's start [m].
    pub start_m: Vector2<f64>,
    /// Lookahead [m].
    pub lookahead_m: f64,
    /// Speed [m/s].
    pub speed_m_per_s: f64,
    /// When a waypoint is reached or abandoned.
    pub sequencer: SequencerParams,
}

impl Navigator {
    fn log(&self) -> WaypointLog {
        WaypointLog {
            n: self.waypoints.len(),
        }
    }

    /// `(v, ω)` for the chassis at `pose` with the record `d`: stop once every waypoint is
    /// settled.
    fn command(&self, pose: &PlanarPose, d: &[f64]) -> (f64, f64) {
        let k = self.log().current(d);
        let Some(&b) = self.waypoints.get(k) else {
            return (0.0, 0.0);
        };
        let a = if k == 0 {
            self.start_m
        } else {
            self.waypoints[k - 1]
        };
        let goal = goal_point(pose.position_m, a, b, self.lookahead_m);
        let v = self.speed_m_per_s;
        (v, v * curvature(pose, goal))
    }
}

/// The servo gains.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ServoGains {
    /// Drive velocity gain [N·m·s/rad].
    pub drive_gain: f64,
    /// Drive torque limit [N·m].
    pub drive_limit: f64,
    /// Steer stiffness [N·m/rad].
    pub steer_kp: f64,
    /// Steer damping [N·m·s/rad].
    pub steer_kd: f64,
    /// Steer torque limit [N·m].
    pub steer_limit: f64,
}

/// The locomotion component (built by `build`).
#[derive(Debug, Clone)]
pub struct Locomotion {
    pub(crate) name: String,
    pub(crate) chassis: BodyId,
    /// The laws' reference point in the chassis frame [m].
    pub(crate) centre_m: Vector2<f64>,
    pub(crate) wheels: Vec<WheelGeometry>,
    pub(crate) joints: Vec<WheelJoints>,
    pub(crate) command: Command,
    /// The servo gains, or `None` when the drivetrain's motors take the setpoints.
    pub(crate) gains: Option<ServoGains>,
}

/// The body command of one instant: speed, yaw rate, crab angle.
#[derive(Debug, Clone, Copy)]
struct BodyCommand {
    v: f64,
    omega: f64,
    beta: f64,
}

/// One wheel's setpoints at one instant: its spin rate and, if steered, its steer angle.
#[derive(Debug, Clone, Copy)]
struct Setpoints {
    spin: f64,
    steer: Option<f64>,
}

/// One wheel's servo efforts at one instant.
#[derive(Debug, Clone, Copy)]
struct ServoEfforts {
    drive: f64,
    steer: f64,
}

impl Locomotion {
    /// The planar pose of the reference point.
    fn pose(&self, view: &MechanismView<'_>) -> PlanarPose {
        let x_wc = view.ws.body_pose(self.chassis);
        let p = x_wc.transform_point(&Vector3::new(self.centre_m.x, self.centre_m.y, 0.0));
        let r = x_wc.rotation.matrix();
        PlanarPose {
            position_m: p.xy(),
            yaw_rad: r[(1, 0)].atan2(r[(0, 0)]),
        }
    }

    fn body_command(&self, view: &MechanismView<'_>, discrete: &[f64]) -> BodyCommand {
        let t = view.t;
        let (v, omega, beta) = match &self.command {
            Command::Ackermann { speed, yaw_rate } => (speed.at(t), yaw_rate.at(t), 0.0),
            Command::PointTurn { yaw_rate } => (0.0, yaw_rate.at(t), 0.0),
            Command::Crab { speed, angle } => (speed.at(t), 0.0, angle.at(t)),
            Command::Navigate(nav) => {
                let (v, omega) = nav.command(&self.pose(view), discrete);
                (v, omega, 0.0)
            }
        };
        BodyCommand { v, omega, beta }
    }

    fn law(&self, wheel: &WheelGeometry, c: &BodyCommand) -> WheelCommand {
        match self.command {
            Command::Ackermann { .. } | Command::Navigate(_) => {
                ackermann(self.centre_m, wheel, c.v, c.omega)
            }
            Command::PointTurn { .. } => point_turn(self.centre_m, wheel, c.omega),
            Command::Crab { .. } => crab(wheel, c.v, c.beta),
        }
    }

    /// Wheel `k`'s joint setpoints under command `c`.
    fn setpoints(&self, k: usize, c: &BodyCommand) -> Setpoints {
        let j = &self.joints[k];
        let cmd = self.law(&self.wheels[k], c);
        match &j.steer {
            Some(s) => {
                let (angle, spin) = fold(
                    s.sign * (cmd.heading_rad - s.zero_heading_rad),
                    cmd.spin_rad_per_s,
                    s.range,
                );
                Setpoints {
                    spin,
                    steer: Some(angle),
                }
            }
            None => Setpoints {
                spin: j.drive_sign * cmd.spin_rad_per_s,
                steer: None,
            },
        }
    }

    /// Wheel `k`'s servo efforts towards `sp` under gains `g`.
    fn servo(
        &self,
        k: usize,
        sp: &Setpoints,
        g: &ServoGains,
        view: &MechanismView<'_>,
    ) -> ServoEfforts {
        let j = &self.joints[k];
        let steer = match (&j.steer, sp.steer) {
            (Some(s), Some(angle)) => {
                let error = angle - view.q[s.q_index];
                (g.steer_kp * error - g.steer_kd * view.v[s.dof])
                    .clamp(-g.steer_limit, g.steer_limit)
            }
            _ => 0.0,
        };
        ServoEfforts {
            drive: servo_effort(g.drive_gain, g.drive_limit, sp.spin, view.v[j.drive_dof]),
            steer,
        }
    }

    /// The published signals' names: each wheel's spin setpoint, then its steer setpoint.
    fn setpoint_columns(&self) -> Vec<String> {
        let mut names = Vec::new();
        for j in &self.joints {
            names.push(format!("{}.spin_setpoint_rad_per_s", j.drive));
            if let Some(s) = &j.steer {
                names.push(format!("{}.steer_setpoint_rad", s.joint));
            }
        }
        names
    }
}

impl Component for Locomotion {
    fn name(&self) -> &str {
        &self.name
    }

    fn ports(&self) -> Vec<PortUse> {
        let mut ports = Vec::new();
        if self.gains.is_none() {
            return ports;
        }
        for j in &self.joints {
            ports.push(PortUse::joint_effort(j.drive.clone()));
            if let Some(s) = &j.steer {
                ports.push(PortUse::joint_effort(s.joint.clone()));
            }
        }
        ports
    }

    fn n_discrete(&self) -> usize {
        match &self.command {
            Command::Navigate(nav) => nav.log().n_states(),
            _ => 0,
        }
    }

    fn initial_discrete(&self, out: &mut [f64]) {
        if let Command::Navigate(nav) = &self.command {
            nav.log().initial(out);
        }
    }

    fn evaluate(
        &mut self,
        view: &MechanismView<'_>,
        states: ComponentStates<'_>,
        _rates: &mut [f64],
        efforts: &mut PortEfforts,
    ) -> ComponentPower {
        let mut supplied_w = 0.0;
        let Some(g) = &self.gains else {
            return ComponentPower::default();
        };
        let c = self.body_command(view, states.discrete);
        for (k, j) in self.joints.iter().enumerate() {
            let s = self.servo(k, &self.setpoints(k, &c), g, view);
            efforts.tau[j.drive_dof] += s.drive;
            supplied_w += s.drive * view.v[j.drive_dof];
            // The implicit integrator's joint dampers: the servos' slopes −∂τ/∂q̇ (kv, kd)
            // until they saturate (the setpoints do not depend on the joint rates).
            let requested = efforts.dampers_requested();
            if requested && s.drive.abs() < g.drive_limit {
                efforts.joint_dampers[j.drive_dof] += g.drive_gain;
            }
            if let Some(st) = &j.steer {
                efforts.tau[st.dof] += s.steer;
                supplied_w += s.steer * view.v[st.dof];
                if requested && s.steer.abs() < g.steer_limit {
                    efforts.joint_dampers[st.dof] += g.steer_kd;
                }
            }
        }
        ComponentPower {
            supplied_w,
            dissipated_w: 0.0,
        }
    }

    fn signal_outputs(&self) -> Vec<String> {
        if self.gains.is_some() {
            return Vec::new();
        }
        self.setpoint_columns()
            .into_iter()
            .map(|n| format!("{}.{n}", self.name))
            .collect()
    }

    fn publish(&mut self, view: &MechanismView<'_>, states: ComponentStates<'_>, out: &mut [f64]) {
        let c = self.body_command(view, states.discrete);
        let mut slots = out.iter_mut();
        for k in 0..self.joints.len() {
            let sp = self.setpoints(k, &c);
            for value in std::iter::once(sp.spin).chain(sp.steer) {
                if let Some(slot) = slots.next() {
                    *slot = value;
                }
            }
        }
    }

    fn after_step(&mut self, view: &MechanismView<'_>, states: ComponentStatesMut<'_>) -> f64 {
        if let Command::Navigate(nav) = &self.command {
            let pose = self.pose(view);
            advance(
                &nav.log(),
                states.discrete,
                &nav.waypoints,
                pose.position_m,
                view.t,
                &nav.sequencer,
            );
        }
        0.0
    }

    fn signal_names(&self) -> Vec<String> {
        let mut names: Vec<String> = ["x_m", "y_m", "yaw_rad", "v_m_per_s", "yaw_rate_rad_per_s"]
            .map(String::from)
            .into();
        let servos = self.gains.is_some();
        for j in &self.joints {
            names.push(format!("{}.spin_setpoint_rad_per_s", j.drive));
            if servos {
                names.push(format!("{}.drive_effort_n_m", j.drive));
            }
            if let Some(s) = &j.steer {
                names.push(format!("{}.steer_setpoint_rad", s.joint));
                if servos {
                    names.push(format!("{}.steer_effort_n_m", s.joint));
                }
            }
        }
        if let Command::Navigate(nav) = &self.command {
            names.push("nav.waypoint".into());
            names.push("nav.distance_m".into());
            for k in 0..nav.waypoints.len() {
                names.push(format!("nav.wp{k}.outcome"));
                names.push(format!("nav.wp{k}.time_s"));
            }
        }
        names
    }

    fn signals(&self, view: &MechanismView<'_>, states: ComponentStates<'_>, out: &mut Vec<f64>) {
        let pose = self.pose(view);
        let c = self.body_command(view, states.discrete);
        out.extend([
            pose.position_m.x,
            pose.position_m.y,
            pose.yaw_rad,
            c.v,
            c.omega,
        ]);
        for k in 0..self.joints.len() {
            let sp = self.setpoints(k, &c);
            let efforts = self.gains.as_ref().map(|g| self.servo(k, &sp, g, view));
            out.push(sp.spin);
            out.extend(efforts.map(|e| e.drive));
            if let Some(angle) = sp.steer {
                out.push(angle);
                out.extend(efforts.map(|e| e.steer));
            }
        }
        if let Command::Navigate(nav) = &self.command {
            let log = nav.log();
            let d = states.discrete;
            let k = log.current(d);
            let dist = nav
                .waypoints
                .get(k)
                .map_or(0.0, |w| (w - pose.position_m).norm());
            out.extend([k as f64, dist]);
            for k in 0..nav.waypoints.len() {
                let (outcome, t) = log.outcome(d, k);
                out.extend([outcome.code(), t]);
            }
        }
    }
}
