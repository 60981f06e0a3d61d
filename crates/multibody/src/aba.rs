//! Articulated-body algorithm for unconstrained forward dynamics, in world coordinates.
//!
//! Featherstone (2008), *Rigid Body Dynamics Algorithms*, Table 7.1. In world coordinates the
//! articulated inertias of children add to the parent without a transform. Locked joints are
//! rigid: their articulated inertia passes to the parent unprojected and their acceleration is 0.

use nalgebra::{DVector, Matrix6, Vector3, Vector6};
use roverdyn_spatial::{Twist, Wrench};

use crate::kinematics::{forward_kinematics, forward_velocities, joint_twist};
use crate::ports::{ExternalWrench, accumulate_external_wrenches};
use crate::spd_inverse6::spd_inverse6;
use crate::{DynamicsError, Model, Workspace};

/// Forward dynamics by ABA: `v̇ = M⁻¹ (tau − C(q, v) + Σ Jᵀ F_ext)`, written to `ws.vdot()`.
/// `tau` is the total generalised force (passive forces are not added here).
pub fn aba(
    model: &Model,
    q: &DVector<f64>,
    v: &DVector<f64>,
    tau: &DVector<f64>,
    wrenches: &[ExternalWrench],
    ws: &mut Workspace,
) -> Result<(), DynamicsError> {
    forward_kinematics(model, q, ws);
    forward_velocities(model, v, ws);
    accumulate_external_wrenches(model, wrenches, ws);
    aba_from_kinematics(model, v, tau, ws)
}

/// The three ABA passes, after kinematics, twists and external wrenches are in `ws`.
pub(crate) fn aba_from_kinematics(
    model: &Model,
    v: &DVector<f64>,
    tau: &DVector<f64>,
    ws: &mut Workspace,
) -> Result<(), DynamicsError> {
    articulated_inertias(model, v, ws);
    backward_pass(model, tau, ws)?;
    forward_pass(model, ws);
    Ok(())
}

/// Initialises articulated inertias with rigid-body ones, bias forces and bias accelerations.
fn articulated_inertias(model: &Model, v: &DVector<f64>, ws: &mut Workspace) {
    for i in 0..model.nbodies() {
        let vi = ws.v_w[i];
        let inertia = ws.inertia_w[i];
        ws.articulated[i] = inertia.matrix();
        ws.f_w[i] = vi.ad_star(&inertia.momentum(&vi)) - ws.f_ext[i];
        ws.aba_c[i] = vi.ad(&joint_twist(model, ws, i, v));
    }
}

/// Leaves-to-root pass: project articulated inertias and bias forces through each joint into
/// its parent. A root joint has no parent to receive its projection, so only its joint-space
/// terms, which the forward pass needs, are formed.
fn backward_pass(
    model: &Model,
    tau: &DVector<f64>,
    ws: &mut Workspace,
) -> Result<(), DynamicsError> {
    for i in (0..model.nbodies()).rev() {
        let joint = &model.joints[i];
        let parent = joint.parent.map(|p| p.0);
        let pivot_ok = if joint.nv() == 0 || joint.locked {
            if let Some(p) = parent {
                // Rigid joint: p^a = p^A + I^A c.
                let ia = ws.articulated[i];
                let pa_child = ws.f_w[i].0 + ia * ws.aba_c[i].0;
                ws.articulated[p] += ia;
                ws.f_w[p].0 += pa_child;
            }
            true
        } else if joint.nv() == 1 {
            project_one(i, joint.v_offset, parent, tau, ws)
        } else {
            project_many(i, joint.v_offset, joint.nv(), parent, tau, ws)
        };
        if !pivot_ok {
            return Err(singular(model, i));
        }
    }
    Ok(())
}

fn singular(model: &Model, i: usize) -> DynamicsError {
    DynamicsError::SingularMassMatrix {
        joint: model.joints[i].name.clone(),
    }
}

/// Same relative pivot threshold as the LTL factorisation (ltl.rs): a joint-space inertia below
/// 1e-12 of the articulated inertia's scale means the joint moves no mass.
const PIVOT_REL_TOL: f64 = 1e-12;

/// One-DoF projection: `U = I^A s`, `D = sᵀ U`, `u = τ − sᵀ p^A` for the forward pass, and into
/// the parent, if any, `I^a = I^A − U Uᵀ / D`, `p^a = p^A + I^a c + U u / D`. False if `D` is
/// not a usable pivot.
fn project_one(
    i: usize,
    o: usize,
    parent: Option<usize>,
    tau: &DVector<f64>,
    ws: &mut Workspace,
) -> bool {
    let ia = ws.articulated[i];
    let s = ws.s[o].0;
    let u_vec = ia * s;
    let d = s.dot(&u_vec);
    if d.is_nan() || d <= PIVOT_REL_TOL * ia.diagonal().amax() {
        return false;
    }
    let u = tau[o] - ws.f_w[i].0.dot(&s);
    if let Some(p) = parent {
        let ia_child = ia - u_vec * (u_vec.transpose() / d);
        let pa_child = ws.f_w[i].0 + ia_child * ws.aba_c[i].0 + u_vec * (u / d);
        ws.articulated[p] += ia_child;
        ws.f_w[p].0 += pa_child;
    }
    ws.aba_u[o] = Wrench(u_vec);
    ws.aba_small[o] = u / d;
    ws.aba_dinv[i][(0, 0)] = 1.0 / d;
    true
}

/// Multi-DoF projection (free joints) with `S` as a 6×n block, `D⁻¹` by Cholesky
/// ([`spd_inverse6`]); into the parent only if there is one. False if a pivot of `D` is not
/// usable.
fn project_many(
    i: usize,
    o: usize,
    n: usize,
    parent: Option<usize>,
    tau: &DVector<f64>,
    ws: &mut Workspace,
) -> bool {
    let ia = ws.articulated[i];
    let mut s = Matrix6::zeros();
    for k in 0..n {
        s.set_column(k, &ws.s[o + k].0);
    }
    let u_mat = ia * s;
    let mut d = s.transpose() * u_mat;
    let mut u = Vector6::zeros();
    for k in 0..n {
        u[k] = tau[o + k] - ws.f_w[i].0.dot(&ws.s[o + k].0);
    }
    // Pad the unused block with the identity so that one 6×6 factorisation serves every n.
    for k in n..6 {
        d[(k, k)] = 1.0;
    }
    let scale = ia.diagonal().amax();
    let Some((d_inv, l_diag)) = spd_inverse6(&d) else {
        return false;
    };
    if (0..n).any(|k| {
        let pivot = l_diag[k].powi(2);
        pivot.is_nan() || pivot <= PIVOT_REL_TOL * scale
    }) {
        return false;
    }
    if let Some(p) = parent {
        let u_dinv = u_mat * d_inv;
        let ia_child = ia - u_dinv * u_mat.transpose();
        let pa_child = ws.f_w[i].0 + ia_child * ws.aba_c[i].0 + u_dinv * u;
        ws.articulated[p] += ia_child;
        ws.f_w[p].0 += pa_child;
    }
    let dinv_u = d_inv * u;
    for k in 0..n {
        ws.aba_u[o + k] = Wrench(u_mat.column(k).into_owned());
        ws.aba_small[o + k] = dinv_u[k];
    }
    ws.aba_dinv[i] = d_inv;
    true
}

/// Root-to-leaves pass: accelerations `q̈ = D⁻¹ (u − Uᵀ a)`, `a = a_λ + c + S q̈`.
fn forward_pass(model: &Model, ws: &mut Workspace) {
    let a_base = Twist::new(Vector3::zeros(), -ws.gravity);
    for i in 0..model.nbodies() {
        let joint = &model.joints[i];
        let (o, n) = (joint.v_offset, joint.nv());
        let mut a = joint.parent.map_or(a_base, |p| ws.a_w[p.0]) + ws.aba_c[i];
        if n == 1 && !joint.locked {
            // The 6×6 product below with one nonzero entry: D⁻¹₀₀ (U·a), plus the five zero
            // products it adds (+0.0 keeps the sign of a zero as that sum does).
            let corr = ws.aba_dinv[i][(0, 0)] * ws.aba_u[o].0.dot(&a.0) + 0.0;
            let qdd = ws.aba_small[o] - corr;
            ws.vdot[o] = qdd;
            a += ws.s[o] * qdd;
        } else if n > 0 && !joint.locked {
            let d_inv = ws.aba_dinv[i];
            let mut ua = Vector6::zeros();
            for k in 0..n {
                ua[k] = ws.aba_u[o + k].0.dot(&a.0);
            }
            let corr = d_inv * ua;
            for k in 0..n {
                let qdd = ws.aba_small[o + k] - corr[k];
                ws.vdot[o + k] = qdd;
                a += ws.s[o + k] * qdd;
            }
        } else {
            for k in 0..n {
                ws.vdot[o + k] = 0.0;
            }
        }
        ws.a_w[i] = a;
    }
}
