//! Projection of configurations and velocities back onto the loop constraints.
//!
//! Both use the mass-weighted pseudo-inverse `M⁻¹ Gᵀ (G M⁻¹ Gᵀ)⁺`, which gives the correction of
//! least kinetic-energy metric (Bayo & Ledesma 1996, *Nonlinear Dynamics* 9, 113–130).

use nalgebra::DVector;

use crate::kinematics::{forward_kinematics, forward_velocities};
use crate::loop_constraints::{ConstraintViolation, evaluate, summarise};
use crate::{DynamicsError, Model, Workspace, constrained, crba, manifold};

/// Evaluates the loop-constraint violation at `(q, v)`.
pub fn constraint_violation(
    model: &Model,
    q: &DVector<f64>,
    v: &DVector<f64>,
    ws: &mut Workspace,
) -> ConstraintViolation {
    forward_kinematics(model, q, ws);
    forward_velocities(model, v, ws);
    constraint_violation_after_kinematics(model, v, ws)
}

/// [`constraint_violation`] with the kinematics of `(q, v)` already in `ws`.
pub fn constraint_violation_after_kinematics(
    model: &Model,
    v: &DVector<f64>,
    ws: &mut Workspace,
) -> ConstraintViolation {
    evaluate(model, Some(v), ws);
    summarise(model, ws)
}

/// Gauss–Newton projection of `q` onto `e(q) = 0`: repeats `q ← q ⊕ (−M⁻¹ Gᵀ A⁺ e)` until the
/// largest error is below `tol` or `max_iter` steps were taken. Returns the final violation
/// (velocity fields are zero: only positions are evaluated).
pub fn project_positions(
    model: &Model,
    q: &mut DVector<f64>,
    tol: f64,
    max_iter: usize,
    ws: &mut Workspace,
) -> Result<ConstraintViolation, DynamicsError> {
    let mut violation = ConstraintViolation::default();
    for iter in 0..=max_iter {
        forward_kinematics(model, q, ws);
        ws.c_vel.as_mut_slice().fill(0.0);
        evaluate(model, None, ws);
        violation = summarise(model, ws);
        if violation.position_m.max(violation.rotation_rad) < tol || iter == max_iter {
            break;
        }
        crba::factorise_from_kinematics(model, ws)?;
        constrained::build_y_and_delassus(model, ws);
        ws.c_tmp.copy_from(&ws.c_pos);
        ws.c_tmp.neg_mut();
        correction(model, ws);
        let mut dq = std::mem::take(&mut ws.rhs);
        manifold::config_rate(model, q, &ws.vdot, &mut dq);
        let mut q_new = std::mem::take(&mut ws.q_tmp);
        manifold::retract(model, q, &dq, &mut q_new);
        q.copy_from(&q_new);
        ws.q_tmp = q_new;
        ws.rhs = dq;
    }
    Ok(violation)
}

/// Projects `v` onto `G v = 0` at configuration `q`: `v ← v − M⁻¹ Gᵀ A⁺ G v`.
pub fn project_velocities(
    model: &Model,
    q: &DVector<f64>,
    v: &mut DVector<f64>,
    ws: &mut Workspace,
) -> Result<(), DynamicsError> {
    forward_kinematics(model, q, ws);
    forward_velocities(model, v, ws);
    evaluate(model, Some(v), ws);
    crba::factorise_from_kinematics(model, ws)?;
    constrained::build_y_and_delassus(model, ws);
    ws.c_tmp.copy_from(&ws.c_vel);
    ws.c_tmp.neg_mut();
    correction(model, ws);
    *v += &ws.vdot;
    Ok(())
}

/// `ws.vdot = M⁻¹ Gᵀ A⁺ ws.c_tmp`, with Y and A already factorised.
fn correction(model: &Model, ws: &mut Workspace) {
    constrained::solve_multipliers(ws);
    ws.vdot.as_mut_slice().fill(0.0);
    constrained::apply_multipliers(model, ws);
}
