//! Forward kinematics: body poses, world motion subspaces and world inertias, then twists.

use nalgebra::DVector;
use roverdyn_spatial::Twist;

use crate::{Model, Workspace};

/// Computes `X_WB` for every body, each DoF's motion-subspace column in the world
/// (`S_W = Ad(X_WB) S_B`, at the world origin), and each body's inertia in the world.
/// Stage: positions. `q` must have length `model.nq()`.
pub fn forward_kinematics(model: &Model, q: &DVector<f64>, ws: &mut Workspace) {
    for (i, (joint, frame)) in model.joints.iter().zip(&model.joint_frames).enumerate() {
        let x_pc = frame.x_pc(&joint.kind, q.rows(joint.q_offset, joint.nq()));
        let x_wb = match joint.parent {
            Some(p) => ws.x_wb[p.0] * x_pc,
            None => x_pc,
        };
        for k in 0..joint.nv() {
            ws.s[joint.v_offset + k] = x_wb.ad_twist(&joint.kind.motion_subspace(k));
        }
        ws.inertia_w[i] = model.inertias[i].transform(&x_wb);
        ws.x_wb[i] = x_wb;
    }
}

/// Computes every body's spatial twist `V_WB_W = V_parent + Σ S_k v_k`.
/// Stage: velocities; needs [`forward_kinematics`] first.
#[inline]
pub fn forward_velocities(model: &Model, v: &DVector<f64>, ws: &mut Workspace) {
    for (i, joint) in model.joints.iter().enumerate() {
        let mut twist = joint.parent.map_or(Twist::zero(), |p| ws.v_w[p.0]);
        for k in 0..joint.nv() {
            let d = joint.v_offset + k;
            twist += ws.s[d] * v[d];
        }
        ws.v_w[i] = twist;
    }
}

/// The joint rate part `S_i q̇_i` of body `i`'s twist, in the world.
#[inline]
pub(crate) fn joint_twist(model: &Model, ws: &Workspace, i: usize, v: &DVector<f64>) -> Twist {
    let joint = &model.joints[i];
    let mut t = Twist::zero();
    for k in 0..joint.nv() {
        let d = joint.v_offset + k;
        t += ws.s[d] * v[d];
    }
    t
}
