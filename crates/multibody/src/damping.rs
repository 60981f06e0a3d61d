//! The damping matrix `B = −∂Q/∂v` of the generalised forces, for the implicit-damping
//! integrator (MuJoCo's `implicitfast`: Coriolis derivatives dropped).
//!
//! A damper on body b with `D = −∂F_W/∂V_WB_W` (world, at the world origin) adds `Jᵀ D J`,
//! where the body's Jacobian J has the columns `S_k` of the DoFs on b's root path. That block is
//! non-zero only on (path)², which lies inside the mass matrix's branch-induced sparsity
//! (Featherstone 2008, *Rigid Body Dynamics Algorithms*, §6.5), so `M + h·B` keeps the pattern
//! of the sparse LTL factor. Passive joint dampers and the dampers of engaged stops add to the
//! diagonal.

use nalgebra::{DVector, Matrix3, Matrix6, Vector3};

use crate::model::NO_DOF;
use crate::passive::stop_damping_slope;
use crate::{BodyId, Model, Workspace};

/// A linear damper acting on a body: its wrench changes with the body's twist as
/// `δF_W = −D δV_WB_W`, both in world coordinates at the world origin.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BodyDamper {
    /// The body it acts on.
    pub body: BodyId,
    /// `D = −∂F_W/∂V_WB_W` [6 × 6, (N·m, N) per (rad/s, m/s)], symmetric positive semi-definite.
    pub d_w: Matrix6<f64>,
}

impl BodyDamper {
    /// A damper on the velocity of the body's material point at `p_w` (world): the force there
    /// changes as `δf = −d_w δv_P` (`d_w` in world axes [N·s/m]). With `v_P = v − p × ω`, i.e.
    /// `v_P = P V` for `P = [−[p]ₓ, I]`, and the wrench at the origin `[p × f; f] = Pᵀ f`, the
    /// damper is `D = Pᵀ d_w P`.
    pub fn at_point(body: BodyId, p_w: &Vector3<f64>, d_w: &Matrix3<f64>) -> Self {
        let px = p_w.cross_matrix();
        let mut p = nalgebra::Matrix3x6::zeros();
        p.fixed_view_mut::<3, 3>(0, 0).copy_from(&(-px));
        p.fixed_view_mut::<3, 3>(0, 3)
            .copy_from(&Matrix3::identity());
        Self {
            body,
            d_w: p.transpose() * d_w * p,
        }
    }
}

/// The dampers the efforts bring beside the model's own passive ones.
#[derive(Clone, Copy, Debug)]
pub struct Dampers<'a> {
    /// Dampers on bodies (the frame ports' wrenches).
    pub bodies: &'a [BodyDamper],
    /// `−∂τ_k/∂v_k` of the joint ports' efforts, `[nv]` [N·m·s/rad or N·s/m].
    pub joints: &'a DVector<f64>,
}

/// Writes `B = Σ Jᵀ D J` of the body dampers plus the joint ports' dampers and the passive
/// joint and stop dampers at `(q, v)` into `ws.damping` (`[nv × nv]`, zero outside the
/// ancestor pattern). Needs forward kinematics.
pub(crate) fn assemble_damping(
    model: &Model,
    q: &DVector<f64>,
    v: &DVector<f64>,
    dampers: Dampers<'_>,
    ws: &mut Workspace,
) {
    let b = &mut ws.damping;
    b.as_mut_slice().fill(0.0);
    for (k, &d) in dampers.joints.iter().enumerate() {
        b[(k, k)] = d;
    }
    for joint in model.joints.iter().filter(|j| j.nv() == 1) {
        let (k, qk) = (joint.v_offset, q[joint.q_offset]);
        let stop = joint
            .stop
            .as_ref()
            .map_or(0.0, |s| stop_damping_slope(s, qk, v[k]));
        b[(k, k)] += joint.damping + stop;
    }
    for d in dampers.bodies {
        let k0 = model.body_last_dof[d.body.0];
        if k0 == NO_DOF {
            continue;
        }
        let path = std::iter::once(k0).chain(model.ancestors(k0).iter().copied());
        for k in path {
            let dk = d.d_w * ws.s[k].0;
            b[(k, k)] += ws.s[k].0.dot(&dk);
            for &j in model.ancestors(k) {
                let bjk = ws.s[j].0.dot(&dk);
                b[(j, k)] += bjk;
                b[(k, j)] += bjk;
            }
        }
    }
}

/// `aᵀ B b` for the damping matrix of the last implicit forward dynamics in `ws`.
pub fn damping_form(ws: &Workspace, a: &[f64], b: &[f64]) -> f64 {
    let m = &ws.damping;
    (0..m.ncols())
        .map(|k| {
            let col = m.column(k);
            b[k] * col.iter().zip(a).map(|(x, y)| x * y).sum::<f64>()
        })
        .sum()
}
