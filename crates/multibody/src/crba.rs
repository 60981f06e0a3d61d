//! Composite-rigid-body algorithm for the joint-space mass matrix.
//!
//! Featherstone (2008), *Rigid Body Dynamics Algorithms*, Table 6.2, in world coordinates:
//! composite inertias simply add (`I^c_λ += I^c_i`), and `M_jk = S_jᵀ I^c_i S_k` for every DoF `k`
//! of body `i` and every ancestor-or-own DoF `j`.

use nalgebra::{DMatrix, DVector};

use crate::kinematics::forward_kinematics;
use crate::{DynamicsError, Model, Workspace, ltl};

/// Computes the mass matrix `M(q)` into `out` (`nv × nv`, symmetric positive definite for a
/// well-posed model). Entries between DoFs that are not ancestor-related are zero.
pub fn mass_matrix(model: &Model, q: &DVector<f64>, ws: &mut Workspace, out: &mut DMatrix<f64>) {
    forward_kinematics(model, q, ws);
    // nalgebra's element-wise `fill` is slow on dynamic matrices; a slice fill is a memset.
    out.as_mut_slice().fill(0.0);
    mass_matrix_from_kinematics(model, ws, out);
}

/// CRBA after forward kinematics. Writes only the entries of ancestor-related DoF pairs (all
/// others are zero and are never written by any algorithm, so they stay zero).
pub(crate) fn mass_matrix_from_kinematics(
    model: &Model,
    ws: &mut Workspace,
    out: &mut DMatrix<f64>,
) {
    ws.composite.copy_from_slice(&ws.inertia_w);
    for i in (0..model.joints.len()).rev() {
        if let Some(p) = model.joints[i].parent {
            let c = ws.composite[i];
            ws.composite[p.0] += c;
        }
    }
    for k in 0..model.nv {
        let f = ws.composite[model.dof_body[k]].momentum(&ws.s[k]);
        out[(k, k)] = f.power(&ws.s[k]);
        for &j in model.ancestors(k) {
            let mjk = f.power(&ws.s[j]);
            out[(j, k)] = mjk;
            out[(k, j)] = mjk;
        }
    }
}

/// Mass matrix with locked DoFs removed (their rows and columns replaced by the identity, so
/// they get zero acceleration) and its sparse LTL factor, left in `ws.mass`.
/// Needs forward kinematics in `ws`.
pub(crate) fn factorise_from_kinematics(
    model: &Model,
    ws: &mut Workspace,
) -> Result<(), DynamicsError> {
    factorise_with_damping(model, None, ws)
}

/// [`factorise_from_kinematics`] of `M + h·B` for `damping_step = Some(h)`, with the damping
/// matrix `B` in `ws.damping` (the implicit-damping dynamics); of `M` alone for `None`.
pub(crate) fn factorise_with_damping(
    model: &Model,
    damping_step: Option<f64>,
    ws: &mut Workspace,
) -> Result<(), DynamicsError> {
    let mut m = std::mem::take(&mut ws.mass);
    mass_matrix_from_kinematics(model, ws, &mut m);
    if let Some(h) = damping_step {
        // B lies inside M's pattern (damping.rs), so the sum keeps the factor's sparsity.
        m.zip_apply(&ws.damping, |mjk, bjk| *mjk += h * bjk);
    }
    remove_locked(model, &mut m);
    let result = ltl::factorise(&mut m, model);
    ws.mass = m;
    result.map_err(|k| DynamicsError::SingularMassMatrix {
        joint: model.joints[model.dof_body[k]].name.clone(),
    })
}

/// Replaces locked DoFs' rows and columns by those of the identity. This keeps the branch-induced
/// sparsity, and the solve then yields `v̇ = 0` on locked DoFs when their right-hand side is 0.
fn remove_locked(model: &Model, m: &mut DMatrix<f64>) {
    for k in (0..model.nv).filter(|&k| model.dof_locked[k]) {
        m.row_mut(k).fill(0.0);
        m.column_mut(k).fill(0.0);
        m[(k, k)] = 1.0;
    }
}
