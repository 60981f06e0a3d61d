//! The virtual-work equations of a standing rover at one set of held joints.
//!
//! For every admissible virtual motion `δq = B z` (see [`crate::motions`]), the work of the
//! loads and of gravity vanishes:
//!
//! `Σ_i N_i u·δp_i + Σ_b m_b g·δc_b = 0`, with `u = −g/|g|`,
//!
//! so `A N = b` with `A[:, i] = Bᵀ J_iᵀ u` and `b = −Bᵀ J_mᵀ g`, where `J_i` is the point
//! Jacobian of support i and `J_m = Σ_b m_b J_{c_b}` the Jacobian of the first moment of mass.
//! The configuration does not change with the slope (the rover stands where it stands; only
//! gravity turns), so the Jacobians are evaluated once and the equations at any gravity are two
//! small products: `Bᵀ J_iᵀ` and `Bᵀ J_mᵀ` are kept.

use nalgebra::{DMatrix, DVector, Vector3};
use roverdyn_multibody::{BodyId, Model, Workspace, forward_kinematics, point_jacobian};

use crate::Support;
use crate::motions::{admissible_motions, unlocked_dofs};

/// The equations' gravity-independent factors, `[nmotions × 3]` each, and the motions.
#[derive(Clone, Debug)]
pub(crate) struct Equations {
    /// The unlocked DoFs, ascending.
    dofs: Vec<usize>,
    /// `B`: the admissible motions in the rates of `dofs`, `[ndofs × nmotions]`.
    basis: DMatrix<f64>,
    /// `Bᵀ J_iᵀ` per support: column i of A is this times `u`.
    support_rows: Vec<DMatrix<f64>>,
    /// `Bᵀ J_mᵀ`: `b = −` this times `g`.
    weight_rows: DMatrix<f64>,
}

impl Equations {
    /// The equations at configuration `q` with the joints of `locked` (`[njoints]`) held.
    pub(crate) fn new(
        model: &Model,
        q: &DVector<f64>,
        supports: &[Support],
        locked: &[bool],
    ) -> Self {
        let mut ws = Workspace::new(model);
        let dofs = unlocked_dofs(model, locked);
        let basis = admissible_motions(model, q, &dofs, &mut ws);
        let basis_t = basis.transpose();
        let mut jac = DMatrix::zeros(3, model.nv());
        let support_rows = supports
            .iter()
            .map(|s| {
                forward_kinematics(model, q, &mut ws);
                let p_b = ws.body_pose(s.body).inverse().transform_point(&s.point_w);
                point_jacobian(model, q, s.body, &p_b, &mut ws, &mut jac);
                &basis_t * jac.select_columns(&dofs).transpose()
            })
            .collect();
        let mut first_moment = DMatrix::zeros(3, model.nv());
        for b in (0..model.nbodies()).map(BodyId) {
            let inertia = model.body_inertia(b);
            if inertia.mass() > 0.0 {
                point_jacobian(model, q, b, &inertia.com(), &mut ws, &mut jac);
                first_moment += inertia.mass() * &jac;
            }
        }
        Self {
            weight_rows: &basis_t * first_moment.select_columns(&dofs).transpose(),
            support_rows,
            dofs,
            basis,
        }
    }

    /// `A` (columns for the supports in `active`, in that order) and `b` at gravity `g_w`.
    pub(crate) fn system(
        &self,
        active: &[usize],
        g_w: &Vector3<f64>,
    ) -> (DMatrix<f64>, DVector<f64>) {
        let up = -g_w.normalize();
        let nrows = self.weight_rows.nrows();
        let mut a = DMatrix::zeros(nrows, active.len());
        for (c, &i) in active.iter().enumerate() {
            a.column_mut(c).copy_from(&(&self.support_rows[i] * up));
        }
        (a, -(&self.weight_rows * g_w))
    }

    /// The joint rates `[nv]` (zero at the locked DoFs) of the admissible motion `z` =
    /// `unbalanced` (see `Balance::unbalanced`): gravity does the work `|z|² > 0` on it and
    /// nothing the supports carry opposes it, so it is the way an unbalanced rover goes.
    pub(crate) fn descent(&self, unbalanced: &DVector<f64>, nv: usize) -> DVector<f64> {
        let mut v = DVector::zeros(nv);
        let z = &self.basis * unbalanced;
        for (k, &d) in self.dofs.iter().enumerate() {
            v[d] = z[k];
        }
        v
    }
}
