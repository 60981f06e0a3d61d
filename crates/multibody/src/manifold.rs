//! The configuration manifold: tangent rates, retraction and the RKMK correction.
//!
//! The tangent space has dimension nv, laid out like `v`. For a free joint the tangent is
//! `[δp (3, in the joint frame); δθ (3, body frame)]` and a configuration moves by
//! `p ← p + δp`, `R ← R exp(δθ)` (right, body-frame retraction). Revolute and prismatic
//! coordinates are Euclidean. Locked DoFs have zero configuration rate.

use nalgebra::{DVector, Quaternion, UnitQuaternion, Vector3};
use roverdyn_spatial::{so3_dexp_inv, so3_exp};

use crate::{JointKind, Model};

fn quaternion_at(q: &DVector<f64>, o: usize) -> UnitQuaternion<f64> {
    UnitQuaternion::from_quaternion(Quaternion::new(q[o + 3], q[o + 4], q[o + 5], q[o + 6]))
}

/// The configuration rate in tangent coordinates: `q̇` for 1-DoF joints, `(R v_B, ω_B)` for a
/// free joint with twist `v = [ω_B; v_B]`, zero for locked DoFs. `out` has length nv.
#[inline]
pub fn config_rate(model: &Model, q: &DVector<f64>, v: &DVector<f64>, out: &mut DVector<f64>) {
    for joint in &model.joints {
        let (qo, vo) = (joint.q_offset, joint.v_offset);
        if joint.locked {
            out.rows_mut(vo, joint.nv()).fill(0.0);
            continue;
        }
        match joint.kind {
            JointKind::Revolute { .. } | JointKind::Prismatic { .. } => out[vo] = v[vo],
            JointKind::Fixed => {}
            JointKind::Free => {
                let w = Vector3::new(v[vo], v[vo + 1], v[vo + 2]);
                let lin = Vector3::new(v[vo + 3], v[vo + 4], v[vo + 5]);
                let p_dot = quaternion_at(q, qo) * lin;
                out.fixed_rows_mut::<3>(vo).copy_from(&p_dot);
                out.fixed_rows_mut::<3>(vo + 3).copy_from(&w);
            }
        }
    }
}

/// The retraction `out = q ⊕ dq`: `q + dq` for 1-DoF joints; `p + δp` and `R exp(δθ)` with the
/// quaternion renormalised for free joints. `out` has length nq and may not alias `q`.
#[inline]
pub fn retract(model: &Model, q: &DVector<f64>, dq: &DVector<f64>, out: &mut DVector<f64>) {
    for joint in &model.joints {
        let (qo, vo) = (joint.q_offset, joint.v_offset);
        match joint.kind {
            JointKind::Revolute { .. } | JointKind::Prismatic { .. } => out[qo] = q[qo] + dq[vo],
            JointKind::Fixed => {}
            JointKind::Free => {
                for k in 0..3 {
                    out[qo + k] = q[qo + k] + dq[vo + k];
                }
                let dtheta = Vector3::new(dq[vo + 3], dq[vo + 4], dq[vo + 5]);
                let r = quaternion_at(q, qo) * so3_exp(&dtheta);
                let r = UnitQuaternion::new_normalize(r.into_inner());
                out[qo + 3] = r.w;
                out[qo + 4] = r.i;
                out[qo + 5] = r.j;
                out[qo + 6] = r.k;
            }
        }
    }
}

/// The RKMK correction `out = dexp⁻¹(dq) rate`: for a free joint's rotation part
/// `J_r⁻¹(δθ) ω` (see `roverdyn_spatial::so3_dexp_inv`), the identity everywhere else.
#[inline]
pub fn dexp_inv(model: &Model, dq: &DVector<f64>, rate: &DVector<f64>, out: &mut DVector<f64>) {
    out.copy_from(rate);
    for joint in model.joints.iter().filter(|j| j.kind == JointKind::Free) {
        let o = joint.v_offset + 3;
        let theta = Vector3::new(dq[o], dq[o + 1], dq[o + 2]);
        let w = Vector3::new(rate[o], rate[o + 1], rate[o + 2]);
        out.fixed_rows_mut::<3>(o)
            .copy_from(&so3_dexp_inv(&theta, &w));
    }
}
