//! The immutable model: topology as flat index arrays, parents before children.

use nalgebra::{DVector, Vector3};
use roverdyn_spatial::{Pose, SpatialInertia};

use crate::{JointKind, JointStop, LoopSpec};

/// Sentinel for "no parent degree of freedom" in the DoF tree.
pub(crate) const NO_DOF: usize = usize::MAX;

/// Baumgarte stabilisation of loop constraints: the constraint error `e` obeys
/// `ë + 2 ζ ω ė + ω² e = 0` (Baumgarte 1972, *Comput. Methods Appl. Mech. Eng.* 1, 1–16).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Baumgarte {
    /// Natural frequency ω [rad/s].
    pub omega_rad_s: f64,
    /// Damping ratio ζ (1 = critical, the fastest decay without overshoot).
    pub zeta: f64,
}

impl Default for Baumgarte {
    /// ω = 20 rad/s, ζ = 1. Critical damping returns drift to zero without oscillation; ω sets
    /// the decay time (≈ 5/ω = 0.25 s to 1 %). It must stay well inside the stability region of
    /// explicit integrators (ω h ≪ 2 for any step h ≲ 10 ms) and well below the mechanism's own
    /// highest frequencies would be ideal but is not required: the stabilisation only acts on
    /// the drift, whose physical solution is zero.
    fn default() -> Self {
        Self {
            omega_rad_s: 20.0,
            zeta: 1.0,
        }
    }
}

/// A joint of a built model.
#[derive(Clone, Debug, PartialEq)]
pub struct Joint {
    /// Unique name.
    pub name: String,
    /// Kinematic kind.
    pub kind: JointKind,
    /// Parent body (`None` = world); its index is smaller than the child's.
    pub parent: Option<crate::BodyId>,
    /// `X_PJ`: the joint frame in the parent frame.
    pub x_pj: Pose,
    /// Viscous damping [N·m·s/rad or N·s/m].
    pub damping: f64,
    /// Compliant stop, if any.
    pub stop: Option<JointStop>,
    /// Whether the joint is locked.
    pub locked: bool,
    /// First index of this joint's coordinates in `q`.
    pub q_offset: usize,
    /// First index of this joint's rates in `v`.
    pub v_offset: usize,
}

impl Joint {
    /// Number of configuration coordinates.
    pub fn nq(&self) -> usize {
        self.kind.nq()
    }

    /// Number of rates.
    pub fn nv(&self) -> usize {
        self.kind.nv()
    }
}

/// An immutable multibody model: a spanning tree of joints plus loop closures.
#[derive(Clone, Debug)]
pub struct Model {
    /// Gravity in the world [m/s²].
    pub(crate) gravity: Vector3<f64>,
    /// Tilt of `gravity` in time, if any (`g(t) = R(t) g`).
    pub(crate) gravity_schedule: Option<crate::GravitySchedule>,
    /// Stabilisation gains of loop constraints.
    pub(crate) baumgarte: Baumgarte,
    /// Body names, `[nbodies]`.
    pub(crate) body_names: Vec<String>,
    /// Body inertias in their own frames, `[nbodies]`.
    pub(crate) inertias: Vec<SpatialInertia>,
    /// Inbound joint of each body (joint i moves body i), `[nbodies]`.
    pub(crate) joints: Vec<Joint>,
    /// The fixed part of each joint's `X_PC(q)`, formed once, `[nbodies]`.
    pub(crate) joint_frames: Vec<crate::joint_frame::JointFrame>,
    /// Loop closures, `[nloops]`.
    pub(crate) loops: Vec<LoopSpec>,
    /// First constraint row of each loop, `[nloops + 1]`.
    pub(crate) loop_row: Vec<usize>,
    /// Body owning each DoF, `[nv]`.
    pub(crate) dof_body: Vec<usize>,
    /// Parent DoF in the DoF tree (`NO_DOF` at a root), `[nv]`. Always smaller than the DoF.
    pub(crate) dof_parent: Vec<usize>,
    /// Strict ancestors of every DoF, nearest first, flattened: DoF k's are
    /// `dof_ancestors[dof_ancestor_start[k]..dof_ancestor_start[k + 1]]`. Walking a slice
    /// instead of the `dof_parent` links avoids a chain of dependent loads in the inner loops.
    pub(crate) dof_ancestors: Vec<usize>,
    pub(crate) dof_ancestor_start: Vec<usize>,
    /// Deepest DoF on the path from the root to each body (`NO_DOF` if none), `[nbodies]`.
    pub(crate) body_last_dof: Vec<usize>,
    /// Whether each DoF is locked, `[nv]`.
    pub(crate) dof_locked: Vec<bool>,
    /// DoFs that can move loop `l`'s frames (ancestors of both bodies), descending, `[nloops][..]`.
    pub(crate) loop_support: Vec<Vec<usize>>,
    /// DoFs in every loop's support (e.g. a floating base's), descending: their columns of
    /// `Y = G L⁻¹` can be non-zero on every constraint row.
    pub(crate) loop_shared_support: Vec<usize>,
    /// Common support of loops `l1 >= l2` without the shared DoFs, at `[l1 (l1 + 1) / 2 + l2]`:
    /// only there (and on the shared DoFs) can both loops' rows of `Y` be non-zero.
    pub(crate) loop_pair_support: Vec<Vec<usize>>,
    /// Map from builder body ids to model body ids, `[nbodies]`.
    pub(crate) from_builder_body: Vec<usize>,
    /// Map from builder joint ids to model joint ids, `[njoints]`.
    pub(crate) from_builder_joint: Vec<usize>,
    /// Total configuration and velocity dimensions.
    pub(crate) nq: usize,
    pub(crate) nv: usize,
}

impl Model {
    /// Number of configuration coordinates.
    pub fn nq(&self) -> usize {
        self.nq
    }

    /// Number of rates (also the tangent dimension of the configuration manifold).
    pub fn nv(&self) -> usize {
        self.nv
    }

    /// Number of bodies (= number of joints).
    pub fn nbodies(&self) -> usize {
        self.joints.len()
    }

    /// Number of loop closures.
    pub fn nloops(&self) -> usize {
        self.loops.len()
    }

    /// Total number of loop-constraint rows.
    pub fn nconstraints(&self) -> usize {
        self.loop_row[self.loops.len()]
    }

    /// Gravity in the world [m/s²].
    pub fn gravity(&self) -> Vector3<f64> {
        self.gravity
    }

    /// The gravity schedule, if gravity tilts in time ([`crate::Workspace::set_time`]).
    pub fn gravity_schedule(&self) -> Option<&crate::GravitySchedule> {
        self.gravity_schedule.as_ref()
    }

    /// Baumgarte stabilisation gains of loop constraints.
    pub fn baumgarte(&self) -> Baumgarte {
        self.baumgarte
    }

    /// A body's name.
    pub fn body_name(&self, b: crate::BodyId) -> &str {
        &self.body_names[b.0]
    }

    /// A body's spatial inertia in its own frame.
    pub fn body_inertia(&self, b: crate::BodyId) -> &SpatialInertia {
        &self.inertias[b.0]
    }

    /// A body's parent body (`None` = world).
    pub fn body_parent(&self, b: crate::BodyId) -> Option<crate::BodyId> {
        self.joints[b.0].parent
    }

    /// All joints, in topological order (joint i moves body i).
    pub fn joints(&self) -> &[Joint] {
        &self.joints
    }

    /// One joint.
    pub fn joint(&self, j: crate::JointId) -> &Joint {
        &self.joints[j.0]
    }

    /// The joint that moves body `b`.
    pub fn joint_of_body(&self, b: crate::BodyId) -> crate::JointId {
        crate::JointId(b.0)
    }

    /// All loop closures.
    pub fn loops(&self) -> &[LoopSpec] {
        &self.loops
    }

    /// Constraint rows `[start, end)` of loop `l`.
    pub fn loop_rows(&self, l: crate::LoopId) -> std::ops::Range<usize> {
        self.loop_row[l.0]..self.loop_row[l.0 + 1]
    }

    /// Finds a body by name.
    pub fn body_by_name(&self, name: &str) -> Option<crate::BodyId> {
        self.body_names
            .iter()
            .position(|n| n == name)
            .map(crate::BodyId)
    }

    /// Finds a joint by name.
    pub fn joint_by_name(&self, name: &str) -> Option<crate::JointId> {
        self.joints
            .iter()
            .position(|j| j.name == name)
            .map(crate::JointId)
    }

    /// Finds a loop by name.
    pub fn loop_by_name(&self, name: &str) -> Option<crate::LoopId> {
        self.loops
            .iter()
            .position(|l| l.name == name)
            .map(crate::LoopId)
    }

    /// Translates a body id returned by [`crate::ModelBuilder::add_body`] into this model's id
    /// (the builder sorts bodies so that parents come first). `None` if out of range.
    pub fn body_from_builder(&self, b: crate::BodyId) -> Option<crate::BodyId> {
        self.from_builder_body.get(b.0).map(|&i| crate::BodyId(i))
    }

    /// Translates a joint id returned by [`crate::ModelBuilder::add_joint`] into this model's id.
    /// (Builder joint ids follow the order of `add_joint` calls.)
    pub fn joint_from_builder(&self, j: crate::JointId) -> Option<crate::JointId> {
        self.from_builder_joint.get(j.0).map(|&i| crate::JointId(i))
    }

    /// Strict ancestors of DoF `k` in the DoF tree, nearest first (all smaller than `k`).
    #[inline]
    pub(crate) fn ancestors(&self, k: usize) -> &[usize] {
        &self.dof_ancestors[self.dof_ancestor_start[k]..self.dof_ancestor_start[k + 1]]
    }

    /// The neutral configuration: zero joint coordinates, identity quaternions.
    pub fn neutral_configuration(&self) -> DVector<f64> {
        let mut q = DVector::zeros(self.nq);
        for j in &self.joints {
            j.kind
                .neutral(&mut q.as_mut_slice()[j.q_offset..j.q_offset + j.nq()]);
        }
        q
    }
}
