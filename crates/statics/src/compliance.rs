//! The wheel loads of a rover on contact springs: the small-displacement equilibrium of the
//! mechanism on stuck, linear springs at its wheels, the model of a simulation whose wheels are
//! locked and held by high friction on stiff normal and tangential springs (seed §4.1).
//!
//! Each wheel down carries `F_i = −K_i δp_i` with `K_i = k_t (I − n nᵀ) + k_n n nᵀ` (n the
//! plane's normal) for the displacement `δp_i = J_i B z` of its contact point under an
//! admissible motion `z` from the standing configuration. Equilibrium in every admissible
//! motion is `(Σ_i S_i K_i S_iᵀ) z = f`, with `S_i = Bᵀ J_iᵀ` and `f = Bᵀ J_mᵀ g` (what
//! [`crate::equations`] keeps). Where the forces-along-gravity rule fixes each wheel's
//! tangential force as `N_i tan θ`, the springs share it by compatibility; a module whose pivot
//! stands above the ground (a bogie) is turned by the tangential forces under it, so the two
//! rules give different normal loads for a mechanism (on Type-E cross-slope the rear bogie keeps
//! a quarter of its load where the other rule lifts it), and the same loads for a rigid body on
//! a plane (tangential forces on the ground have no moment about an axis in it).
//!
//! The system is singular along a motion no spring resists (two wheels left on a line turn
//! about it); gravity's work along it is what stays unbalanced.

use nalgebra::{DMatrix, DVector, Matrix3, Vector3};

use crate::Support;

/// A singular value of the stiffness below this share of the largest counts as zero: the
/// springs' own stiffnesses are exact to round-off and a genuine mode of a rover is not 1e-10
/// softer than its stiffest.
const PINV_TOL: f64 = 1e-10;

/// Re-solves with the sliding wheels updated, at most this often: each pass only adds wheels
/// that slide, so it ends within one pass per wheel.
const MAX_SLIP_PASSES: usize = 16;

/// A wheel's contact springs [N/m] and its Coulomb friction.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactSprings {
    /// Along the plane's normal.
    pub normal_n_per_m: f64,
    /// Across it (both directions).
    pub tangential_n_per_m: f64,
    /// Coulomb's μ: a wheel whose tangential force would exceed μ N slides.
    pub friction_coefficient: f64,
}

impl ContactSprings {
    /// The force on the wheel is `−C δp`: stuck, `C = k_t (I − n nᵀ) + k_n n nᵀ`; sliding
    /// with its tangential force along `t`, `C = k_n (n + μ t) nᵀ`.
    fn matrix(&self, n: &Vector3<f64>, sliding: Option<Vector3<f64>>) -> Matrix3<f64> {
        let nn = n * n.transpose();
        match sliding {
            None => self.tangential_n_per_m * (Matrix3::identity() - nn) + self.normal_n_per_m * nn,
            Some(t) => self.normal_n_per_m * (n + self.friction_coefficient * t) * n.transpose(),
        }
    }
}

/// The loads [N] on the supports `active` (normal components of the spring forces), and the
/// part of `f` no spring balances (gravity does the work `|r|²` along it).
pub(crate) fn spring_loads(
    supports: &[Support],
    support_rows: &[DMatrix<f64>],
    active: &[usize],
    f: &DVector<f64>,
) -> (Vec<f64>, DVector<f64>) {
    let nm = f.len();
    if nm == 0 {
        return (vec![0.0; active.len()], f.clone());
    }
    let mut sliding: Vec<Option<Vector3<f64>>> = vec![None; supports.len()];
    let mut pass = 0;
    loop {
        let (forces, unbalanced) = solve(supports, support_rows, active, f, &sliding);
        let mut changed = false;
        for (&i, force) in active.iter().zip(&forces) {
            let s = &supports[i];
            let mu = s.springs.map_or(f64::INFINITY, |k| k.friction_coefficient);
            let normal = s.normal_w.dot(force);
            let tangential = force - normal * s.normal_w;
            if sliding[i].is_none() && tangential.norm() > mu * normal.max(0.0) {
                sliding[i] = Some(tangential.normalize());
                changed = true;
            }
        }
        pass += 1;
        if !changed || pass == MAX_SLIP_PASSES {
            let loads = active
                .iter()
                .zip(&forces)
                .map(|(&i, force)| supports[i].normal_w.dot(force))
                .collect();
            return (loads, unbalanced);
        }
    }
}

/// The spring forces on the supports `active` (in that order) with the wheels of `sliding`
/// sliding, and `f − K z`.
fn solve(
    supports: &[Support],
    support_rows: &[DMatrix<f64>],
    active: &[usize],
    f: &DVector<f64>,
    sliding: &[Option<Vector3<f64>>],
) -> (Vec<Vector3<f64>>, DVector<f64>) {
    let nm = f.len();
    let spring = |i: usize| {
        let s = &supports[i];
        let springs = s.springs.expect("checked by StandingRover::validate");
        springs.matrix(&s.normal_w, sliding[i])
    };
    let mut k = DMatrix::zeros(nm, nm);
    for &i in active {
        let s = &support_rows[i];
        k += s * spring(i) * s.transpose();
    }
    let svd = k.clone().svd(true, true);
    let eps = PINV_TOL * svd.singular_values.max();
    let z = svd
        .solve(f, eps)
        .expect("the SVD was asked for U and V, and eps is non-negative");
    let forces = active
        .iter()
        .map(|&i| -spring(i) * (support_rows[i].transpose() * &z))
        .collect();
    (forces, f - k * z)
}
