//! Power ports: 1-DoF joint ports and 6-DoF frame ports, and external wrenches applied there.
//!
//! A port pairs an effort with a flow; the power into the mechanism is their product
//! (`τ q̇` for a joint, `wrench.power(twist)` for a frame). See `docs/notation.md`.

use nalgebra::DVector;
use roverdyn_spatial::{Pose, Twist, Wrench};

use crate::kinematics::{forward_kinematics, forward_velocities};
use crate::{BodyId, JointId, Model, Workspace};

/// Which frame a twist, wrench or Jacobian of a body-fixed frame F is expressed in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Expressed {
    /// In F itself, about F's origin (`V_WF_F`, `F_F`).
    Local,
    /// In world axes, about F's origin (angular velocity and origin velocity in W; moment about
    /// F's origin and force in W). The natural choice for contact forces.
    LocalWorldAligned,
    /// In the world frame, about the world origin (spatial twist `V_WF_W`).
    World,
}

/// A body-fixed frame F where a 6-DoF port sits: `X_BF` on body `body`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FramePort {
    /// The body carrying the frame.
    pub body: BodyId,
    /// `X_BF`: the frame in the body frame.
    pub x_bf: Pose,
}

impl FramePort {
    /// The pose `X_WF` from the body poses in `ws` (needs forward kinematics).
    pub fn pose(&self, ws: &Workspace) -> Pose {
        ws.x_wb[self.body.0] * self.x_bf
    }
}

/// A wrench applied to the mechanism at a frame port.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ExternalWrench {
    /// Where it acts.
    pub port: FramePort,
    /// The wrench `[τ; f]` [N·m, N].
    pub wrench: Wrench,
    /// The frame `wrench` is expressed in.
    pub expressed: Expressed,
}

/// A spatial twist or wrench re-expressed from `expressed` (for frame pose `x_wf`) to the world.
pub(crate) fn wrench_to_world(x_wf: &Pose, f: &Wrench, expressed: Expressed) -> Wrench {
    match expressed {
        Expressed::Local => x_wf.ad_wrench(f),
        Expressed::LocalWorldAligned => Pose::from_translation(x_wf.translation).ad_wrench(f),
        Expressed::World => *f,
    }
}

/// A world spatial twist re-expressed in `expressed` for frame pose `x_wf`.
pub(crate) fn twist_from_world(x_wf: &Pose, v: &Twist, expressed: Expressed) -> Twist {
    match expressed {
        Expressed::Local => x_wf.ad_twist_inv(v),
        Expressed::LocalWorldAligned => Pose::from_translation(x_wf.translation).ad_twist_inv(v),
        Expressed::World => *v,
    }
}

/// Sums the external wrenches per body, in the world at the world origin (needs kinematics),
/// and returns the power they bring in at the twists in `ws` (needs velocities too):
/// [`frame_port_power`]'s number, from the same world wrenches, without forming them again.
#[inline]
pub(crate) fn accumulate_external_wrenches(
    model: &Model,
    wrenches: &[ExternalWrench],
    ws: &mut Workspace,
) -> f64 {
    ws.f_ext.iter_mut().for_each(|f| *f = Wrench::zero());
    // From −0, as the iterator sum in `frame_port_power` starts.
    let mut power = -0.0;
    for w in wrenches.iter().filter(|w| w.port.body.0 < model.nbodies()) {
        let x_wf = w.port.pose(ws);
        let b = w.port.body.0;
        let f_w = wrench_to_world(&x_wf, &w.wrench, w.expressed);
        ws.f_ext[b] += f_w;
        power += f_w.power(&ws.v_w[b]);
    }
    power
}

/// The twist of a frame port at `(q, v)`, expressed as asked.
pub fn frame_twist(
    model: &Model,
    q: &DVector<f64>,
    v: &DVector<f64>,
    port: &FramePort,
    expressed: Expressed,
    ws: &mut Workspace,
) -> Twist {
    forward_kinematics(model, q, ws);
    forward_velocities(model, v, ws);
    let x_wf = port.pose(ws);
    twist_from_world(&x_wf, &ws.v_w[port.body.0], expressed)
}

/// Effort, flow and power of a 1-DoF joint port.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointPortReading {
    /// Joint torque or force [N·m or N].
    pub effort: f64,
    /// Joint rate q̇ [rad/s or m/s].
    pub flow: f64,
    /// Power into the mechanism `effort · flow` [W].
    pub power_w: f64,
}

/// The port reading of DoF `k` of `joint` for generalised forces `tau`; `None` if out of range.
pub fn joint_port(
    model: &Model,
    joint: JointId,
    k: usize,
    v: &DVector<f64>,
    tau: &DVector<f64>,
) -> Option<JointPortReading> {
    let j = model.joints.get(joint.0)?;
    if k >= j.nv() {
        return None;
    }
    let d = j.v_offset + k;
    Some(JointPortReading {
        effort: tau[d],
        flow: v[d],
        power_w: tau[d] * v[d],
    })
}

/// The instantaneous power terms of the energy audit, all in watts.
/// `dH/dt = joint_ports_w + frame_ports_w + constraint_w − damping_w − stop_damping_w`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PowerBalance {
    /// Power in through the joint ports, `τᵀ q̇` of the applied (actuation) forces.
    pub joint_ports_w: f64,
    /// Power in through the frame ports, `Σ F·V` of the external wrenches.
    pub frame_ports_w: f64,
    /// Power dissipated by viscous joint damping (≥ 0).
    pub damping_w: f64,
    /// Power dissipated by the dampers of compliant stops (≥ 0).
    pub stop_damping_w: f64,
    /// Power of the loop-constraint forces, `λᵀ G v`. Zero for an exactly satisfied constraint;
    /// non-zero only while Baumgarte stabilisation corrects velocity drift.
    pub constraint_w: f64,
}

impl PowerBalance {
    /// Net power into the stored energy H: inputs minus dissipation.
    pub fn net_w(&self) -> f64 {
        self.joint_ports_w + self.frame_ports_w + self.constraint_w
            - self.damping_w
            - self.stop_damping_w
    }
}

/// Power into the mechanism through the frame ports `wrenches` [W], with kinematics and twists
/// of the current state already in `ws`.
#[inline]
pub fn frame_port_power(wrenches: &[ExternalWrench], ws: &Workspace) -> f64 {
    wrenches
        .iter()
        .filter(|w| w.port.body.0 < ws.x_wb.len())
        .map(|w| {
            let x_wf = w.port.pose(ws);
            wrench_to_world(&x_wf, &w.wrench, w.expressed).power(&ws.v_w[w.port.body.0])
        })
        .sum()
}
