//! Forward dynamics through the sparse LTL factor of the mass matrix, and the simulator's
//! one-call forward dynamics (passive forces, external wrenches, loop constraints, power terms).

use nalgebra::DVector;

use crate::damping::{Dampers, assemble_damping};
use crate::kinematics::{forward_kinematics, forward_velocities};
use crate::passive::passive_forces;
use crate::ports::{ExternalWrench, PowerBalance, accumulate_external_wrenches};
use crate::rnea::rnea_from_kinematics;
use crate::{DynamicsError, Model, Workspace, constrained, ltl};

/// Unconstrained forward dynamics by CRBA and sparse LTL (Cholesky) solve:
/// `v̇ = M⁻¹ (tau − C(q, v) + Σ Jᵀ F_ext)`, written to `ws.vdot()`. Loops are ignored; locked
/// DoFs get zero acceleration. `tau` is the total generalised force.
pub fn cholesky_forward_dynamics(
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
    unconstrained_from_kinematics(model, v, tau, None, ws)
}

/// `ws.rhs = tau − C`, factor in `ws.mass`, `ws.vdot = M⁻¹ ws.rhs` (locked DoFs removed); with
/// `damping_step = Some(h)` the factor and solve are those of `M + h·B` (`B` in `ws.damping`).
/// Needs kinematics, twists and external wrenches in `ws`.
pub(crate) fn unconstrained_from_kinematics(
    model: &Model,
    v: &DVector<f64>,
    tau: &DVector<f64>,
    damping_step: Option<f64>,
    ws: &mut Workspace,
) -> Result<(), DynamicsError> {
    // Bias C(q, v) − Σ Jᵀ F_ext = RNEA with zero acceleration.
    let zero = std::mem::take(&mut ws.zero_nv);
    let mut bias = std::mem::take(&mut ws.tmp);
    rnea_from_kinematics(model, v, &zero, ws.gravity, ws, &mut bias);
    ws.zero_nv = zero;
    for k in 0..model.nv {
        ws.rhs[k] = if model.dof_locked[k] {
            0.0
        } else {
            tau[k] - bias[k]
        };
    }
    ws.tmp = bias;
    crate::crba::factorise_with_damping(model, damping_step, ws)?;
    ws.vdot.as_mut_slice().copy_from_slice(ws.rhs.as_slice());
    ltl::solve(&ws.mass, model, &mut ws.vdot);
    Ok(())
}

/// The simulator's forward dynamics: given the applied joint efforts `tau` (the joint ports'
/// inputs) and the wrenches at frame ports, adds the passive joint forces (damping and stops),
/// solves the loop-constrained dynamics with Baumgarte stabilisation (by ABA when the model has
/// no loops), writes `v̇` to `ws.vdot()`, and returns the instantaneous power terms of the
/// energy audit.
pub fn forward_dynamics(
    model: &Model,
    q: &DVector<f64>,
    v: &DVector<f64>,
    tau: &DVector<f64>,
    wrenches: &[ExternalWrench],
    ws: &mut Workspace,
) -> Result<PowerBalance, DynamicsError> {
    check_inputs(model, q, v, tau)?;
    forward_kinematics(model, q, ws);
    forward_velocities(model, v, ws);
    dynamics_from_kinematics(model, q, v, tau, wrenches, None, ws)
}

/// [`forward_dynamics`] for a workspace whose kinematics are already those of `(q, v)`: the
/// caller has run [`forward_kinematics`] with `q` and [`forward_velocities`] with `v` on `ws`
/// and changed nothing since. The simulator's component stage needs the kinematics first, so
/// this saves it a second pass.
pub fn forward_dynamics_after_kinematics(
    model: &Model,
    q: &DVector<f64>,
    v: &DVector<f64>,
    tau: &DVector<f64>,
    wrenches: &[ExternalWrench],
    ws: &mut Workspace,
) -> Result<PowerBalance, DynamicsError> {
    check_inputs(model, q, v, tau)?;
    dynamics_from_kinematics(model, q, v, tau, wrenches, None, ws)
}

/// The implicit-damping dynamics of a step `h` (MuJoCo's `implicitfast`): as
/// [`forward_dynamics_after_kinematics`], but `ws.vdot()` solves `(M + h·B) v̇ = f` (with the
/// loop constraints, their Delassus matrix through the same factor), where `B` is the damping
/// matrix of the efforts' `dampers` and of the passive joint and stop dampers ([`crate::damping_form`] reads
/// it afterwards). `v + h·v̇` is then the linearly implicit Euler update of the damping forces.
/// The power terms are those of `(q, v)`, as for the explicit dynamics.
#[allow(clippy::too_many_arguments)]
pub fn forward_dynamics_implicit_after_kinematics(
    model: &Model,
    q: &DVector<f64>,
    v: &DVector<f64>,
    tau: &DVector<f64>,
    wrenches: &[ExternalWrench],
    dampers: Dampers<'_>,
    h: f64,
    ws: &mut Workspace,
) -> Result<PowerBalance, DynamicsError> {
    check_inputs(model, q, v, tau)?;
    assemble_damping(model, q, v, dampers, ws);
    dynamics_from_kinematics(model, q, v, tau, wrenches, Some(h), ws)
}

fn dynamics_from_kinematics(
    model: &Model,
    q: &DVector<f64>,
    v: &DVector<f64>,
    tau: &DVector<f64>,
    wrenches: &[ExternalWrench],
    damping_step: Option<f64>,
    ws: &mut Workspace,
) -> Result<PowerBalance, DynamicsError> {
    check_wrenches(model, wrenches)?;
    let passive = passive_forces(model, q, v, &mut ws.passive);
    let mut total = std::mem::take(&mut ws.total_tau);
    total.as_mut_slice().copy_from_slice(ws.passive.as_slice());
    total += tau;
    let frame_ports_w = accumulate_external_wrenches(model, wrenches, ws);
    // Without loops the articulated-body algorithm is the faster route (O(n) on long chains,
    // where the LTL factor is dense); with loops the LTL factor is needed for the Delassus
    // matrix, and the implicit dynamics need it for M + h·B.
    let result = if model.nloops() == 0 && damping_step.is_none() {
        crate::aba::aba_from_kinematics(model, v, &total, ws)
    } else {
        unconstrained_from_kinematics(model, v, &total, damping_step, ws)
    };
    ws.total_tau = total;
    result?;
    let constraint_w = if model.nloops() > 0 {
        constrained::solve_constrained(model, ws)
    } else {
        0.0
    };
    let joint_ports_w = tau.dot(v);
    Ok(PowerBalance {
        joint_ports_w,
        frame_ports_w,
        damping_w: passive.damping_w,
        stop_damping_w: passive.stop_damping_w,
        constraint_w,
    })
}

/// External wrenches must act on existing bodies and be finite.
#[inline]
pub(crate) fn check_wrenches(
    model: &Model,
    wrenches: &[ExternalWrench],
) -> Result<(), DynamicsError> {
    for (index, w) in wrenches.iter().enumerate() {
        if w.port.body.0 >= model.nbodies() {
            return Err(DynamicsError::UnknownBody {
                index,
                body: w.port.body.0,
            });
        }
        let finite = w.wrench.0.iter().all(|x| x.is_finite())
            && w.port.x_bf.translation.iter().all(|x| x.is_finite())
            && w.port.x_bf.rotation.matrix().iter().all(|x| x.is_finite());
        if !finite {
            return Err(DynamicsError::NonFinite {
                what: "wrenches",
                index,
            });
        }
    }
    Ok(())
}

/// Dimension and finiteness checks of the dynamics inputs.
#[inline]
pub(crate) fn check_inputs(
    model: &Model,
    q: &DVector<f64>,
    v: &DVector<f64>,
    tau: &DVector<f64>,
) -> Result<(), DynamicsError> {
    for (what, x, n) in [
        ("q", q, model.nq),
        ("v", v, model.nv),
        ("tau", tau, model.nv),
    ] {
        if x.len() != n {
            return Err(DynamicsError::Dimension {
                what,
                expected: n,
                got: x.len(),
            });
        }
        if let Some(index) = x.iter().position(|e| !e.is_finite()) {
            return Err(DynamicsError::NonFinite { what, index });
        }
    }
    Ok(())
}
