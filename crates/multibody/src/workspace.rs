//! Scratch buffers for all algorithms: sized once from the model, never reallocated.

use nalgebra::{DMatrix, DVector, Matrix6, Vector3};
use roverdyn_spatial::{Pose, SpatialInertia, Twist, Wrench};

use crate::{BodyId, Model};

/// All mutable scratch memory of the algorithms. Create one per model with [`Workspace::new`];
/// no algorithm allocates afterwards. Each field says which stage fills it.
#[derive(Clone, Debug)]
pub struct Workspace {
    // --- time (set by the caller before the algorithms run) ---
    /// Gravity in the world at the time being evaluated [m/s²]: the model's by
    /// [`Workspace::new`], the model's [`crate::GravitySchedule`] at t after
    /// [`Workspace::set_time`].
    pub(crate) gravity: Vector3<f64>,
    // --- positions (forward_kinematics) ---
    /// `X_WB` of every body, `[nbodies]`.
    pub(crate) x_wb: Vec<Pose>,
    /// Motion-subspace column of every DoF in the world, at the world origin, `[nv]`.
    pub(crate) s: Vec<Twist>,
    /// Body inertias in the world, about the world origin, `[nbodies]`.
    pub(crate) inertia_w: Vec<SpatialInertia>,
    // --- velocities (forward_velocities) ---
    /// Spatial twist `V_WB_W` of every body, `[nbodies]`.
    pub(crate) v_w: Vec<Twist>,
    // --- accelerations and forces (rnea, aba) ---
    /// Spatial acceleration of every body (derivative of `V_WB_W`), `[nbodies]`.
    pub(crate) a_w: Vec<Twist>,
    /// Net joint wrench transmitted to every body, world, `[nbodies]`.
    pub(crate) f_w: Vec<Wrench>,
    /// External wrench on every body, world, at the world origin, `[nbodies]`.
    pub(crate) f_ext: Vec<Wrench>,
    /// Composite inertias (crba) or articulated inertias (aba), `[nbodies]`.
    pub(crate) composite: Vec<SpatialInertia>,
    pub(crate) articulated: Vec<Matrix6<f64>>,
    /// ABA: `U = I^A S` per DoF, `D⁻¹ u` per DoF, and `u`, `[nv]`.
    pub(crate) aba_u: Vec<Wrench>,
    pub(crate) aba_small: Vec<f64>,
    /// ABA bias accelerations `c_i` and joint-space inverse inertias `D⁻¹`, `[nbodies]`.
    pub(crate) aba_c: Vec<Twist>,
    pub(crate) aba_dinv: Vec<Matrix6<f64>>,
    /// Classical bias accelerations (`v̇ = 0`, no gravity) for `Ġ v`, `[nbodies]`.
    pub(crate) a_bias: Vec<Twist>,
    // --- joint space ---
    /// Mass matrix, overwritten in place by its LTL factor, `[nv × nv]`.
    pub(crate) mass: DMatrix<f64>,
    /// Damping matrix `B = −∂Q/∂v` of the last implicit forward dynamics (zero outside the
    /// ancestor pattern), `[nv × nv]`.
    pub(crate) damping: DMatrix<f64>,
    /// Reciprocals `1 / L_kk` of the factor's diagonal (constrained solve), `[nv]`.
    pub(crate) l_inv_diag: Vec<f64>,
    /// Generalised scratch vectors, `[nv]`.
    pub(crate) rhs: DVector<f64>,
    pub(crate) tmp: DVector<f64>,
    pub(crate) zero_nv: DVector<f64>,
    pub(crate) total_tau: DVector<f64>,
    /// Configuration scratch, `[nq]`.
    pub(crate) q_tmp: DVector<f64>,
    /// Passive joint forces (damping and stops) of the last forward dynamics, `[nv]`.
    pub(crate) passive: DVector<f64>,
    /// Generalised acceleration of the last forward dynamics, `[nv]`.
    pub(crate) vdot: DVector<f64>,
    // --- loop constraints (constrained forward dynamics) ---
    /// Constraint Jacobian `G`, `[nc × nv]`.
    pub(crate) g: DMatrix<f64>,
    /// `Y = G L⁻¹`, `[nc × nv]` (column-major: a loop's rows are contiguous in each column).
    pub(crate) y: DMatrix<f64>,
    /// Delassus matrix `A = G M⁻¹ Gᵀ` (lower triangle), overwritten in place by its pivoted
    /// Cholesky factor `P A Pᵀ = L Lᵀ`, `[nc × nc]`.
    pub(crate) delassus: DMatrix<f64>,
    /// Scratch for `P A Pᵀ` when the reused pivot order is not the natural one, `[nc × nc]`.
    pub(crate) delassus_l: DMatrix<f64>,
    /// Pivot order of the factorisation and rank, `[nc]`. Both are kept between calls: the next
    /// factorisation tries this order first (pivoted_cholesky::refactorise).
    pub(crate) perm: Vec<usize>,
    pub(crate) rank: usize,
    /// Position error `e`, velocity error `G v`, bias `Ġ v`, multipliers λ, scratch, `[nc]`.
    pub(crate) c_pos: DVector<f64>,
    pub(crate) c_vel: DVector<f64>,
    pub(crate) c_bias: DVector<f64>,
    pub(crate) lambda: DVector<f64>,
    pub(crate) c_tmp: DVector<f64>,
    pub(crate) c_work: DVector<f64>,
    pub(crate) c_work2: DVector<f64>,
}

impl Workspace {
    /// Allocates every buffer for `model`.
    pub fn new(model: &Model) -> Self {
        let (nb, nv, nc) = (model.nbodies(), model.nv(), model.nconstraints());
        Self {
            gravity: model.gravity,
            x_wb: vec![Pose::identity(); nb],
            s: vec![Twist::zero(); nv],
            inertia_w: vec![SpatialInertia::zero(); nb],
            v_w: vec![Twist::zero(); nb],
            a_w: vec![Twist::zero(); nb],
            f_w: vec![Wrench::zero(); nb],
            f_ext: vec![Wrench::zero(); nb],
            composite: vec![SpatialInertia::zero(); nb],
            articulated: vec![Matrix6::zeros(); nb],
            aba_u: vec![Wrench::zero(); nv],
            aba_small: vec![0.0; nv],
            aba_c: vec![Twist::zero(); nb],
            aba_dinv: vec![Matrix6::zeros(); nb],
            a_bias: vec![Twist::zero(); nb],
            mass: DMatrix::zeros(nv, nv),
            damping: DMatrix::zeros(nv, nv),
            l_inv_diag: vec![0.0; nv],
            rhs: DVector::zeros(nv),
            tmp: DVector::zeros(nv),
            zero_nv: DVector::zeros(nv),
            total_tau: DVector::zeros(nv),
            q_tmp: DVector::zeros(model.nq()),
            passive: DVector::zeros(nv),
            vdot: DVector::zeros(nv),
            g: DMatrix::zeros(nc, nv),
            y: DMatrix::zeros(nc, nv),
            delassus: DMatrix::zeros(nc, nc),
            delassus_l: DMatrix::zeros(nc, nc),
            perm: (0..nc).collect(),
            rank: 0,
            c_pos: DVector::zeros(nc),
            c_vel: DVector::zeros(nc),
            c_bias: DVector::zeros(nc),
            lambda: DVector::zeros(nc),
            c_tmp: DVector::zeros(nc),
            c_work: DVector::zeros(nc),
            c_work2: DVector::zeros(nc),
        }
    }

    /// Sets the time the next algorithms evaluate at: gravity becomes the model's gravity
    /// schedule at `t_s` (a model without one keeps its constant gravity).
    pub fn set_time(&mut self, model: &Model, t_s: f64) {
        if let Some(s) = model.gravity_schedule() {
            self.gravity = s.gravity_at(model.gravity, t_s);
        }
    }

    /// Copies the kinematics `other` holds (poses, motion subspaces and world inertias of
    /// [`crate::forward_kinematics`], twists of [`crate::forward_velocities`]) into this
    /// workspace; `other` must be a workspace of the same model. Cheaper than recomputing them
    /// when another workspace already holds those of the state wanted.
    pub fn copy_kinematics_from(&mut self, other: &Workspace) {
        self.x_wb.copy_from_slice(&other.x_wb);
        self.s.copy_from_slice(&other.s);
        self.inertia_w.copy_from_slice(&other.inertia_w);
        self.v_w.copy_from_slice(&other.v_w);
    }

    /// Gravity in the world at the time last set [m/s²].
    pub fn gravity(&self) -> Vector3<f64> {
        self.gravity
    }

    /// `X_WB` of a body, as left by the last algorithm that ran forward kinematics.
    pub fn body_pose(&self, b: BodyId) -> &Pose {
        &self.x_wb[b.0]
    }

    /// Spatial twist `V_WB_W` of a body, as left by the last algorithm that computed velocities.
    pub fn body_twist(&self, b: BodyId) -> &Twist {
        &self.v_w[b.0]
    }

    /// Generalised acceleration from the last forward-dynamics call.
    pub fn vdot(&self) -> &DVector<f64> {
        &self.vdot
    }

    /// Passive joint forces (damping and stops) used by the last `forward_dynamics` call.
    pub fn passive_forces(&self) -> &DVector<f64> {
        &self.passive
    }

    /// Loop-constraint multipliers λ from the last constrained forward dynamics, `[nc]`.
    /// Rows dropped as redundant hold 0.
    pub fn lambda(&self) -> &DVector<f64> {
        &self.lambda
    }

    /// Loop-constraint position errors from the last constraint evaluation, `[nc]`.
    pub fn constraint_position_error(&self) -> &DVector<f64> {
        &self.c_pos
    }

    /// Loop-constraint velocity errors `G v` from the last constraint evaluation, `[nc]`.
    pub fn constraint_velocity_error(&self) -> &DVector<f64> {
        &self.c_vel
    }

    /// Numerical rank of the loop constraints found by the last constrained solve.
    pub fn constraint_rank(&self) -> usize {
        self.rank
    }
}
