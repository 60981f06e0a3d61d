//! Model building and validation.

use nalgebra::{Matrix3, SymmetricEigen, Vector3};
use roverdyn_spatial::SpatialInertia;

use crate::joint_frame::JointFrame;
use crate::model::NO_DOF;
use crate::{
    Baumgarte, BodyId, BuildError, Joint, JointId, JointKind, JointSpec, LoopId, LoopSpec, Model,
    Workspace,
};

/// Relative tolerance for the symmetry, semi-definiteness and triangle-inequality checks of a
/// rotational inertia: inertias typed into files carry 6–10 significant digits, so 1e-9 of the
/// largest entry accepts rounding in the input but rejects any physically wrong value.
const INERTIA_REL_TOL: f64 = 1e-9;

/// Builds a [`Model`]: add bodies, joints and loops in any order, then [`ModelBuilder::build`].
#[derive(Clone, Debug, Default)]
pub struct ModelBuilder {
    gravity: Vector3<f64>,
    gravity_schedule: Option<crate::GravitySchedule>,
    baumgarte: Baumgarte,
    bodies: Vec<(String, SpatialInertia)>,
    joints: Vec<JointSpec>,
    loops: Vec<LoopSpec>,
}

impl ModelBuilder {
    /// An empty builder with gravity `(0, 0, −9.81) m/s²`.
    pub fn new() -> Self {
        Self {
            gravity: Vector3::new(0.0, 0.0, -9.81),
            gravity_schedule: None,
            ..Default::default()
        }
    }

    /// Tilts gravity in time by `schedule` (`g(t) = R(t) g`, g from [`Self::set_gravity`]).
    pub fn set_gravity_schedule(&mut self, schedule: crate::GravitySchedule) -> &mut Self {
        self.gravity_schedule = Some(schedule);
        self
    }

    /// Sets gravity in the world [m/s²].
    pub fn set_gravity(&mut self, g: Vector3<f64>) -> &mut Self {
        self.gravity = g;
        self
    }

    /// Sets the Baumgarte gains of the loop constraints (default: [`Baumgarte::default`]).
    pub fn set_baumgarte(&mut self, b: Baumgarte) -> &mut Self {
        self.baumgarte = b;
        self
    }

    /// Adds a body with its inertia in its own frame; validated in [`ModelBuilder::build`].
    pub fn add_body(&mut self, name: impl Into<String>, inertia: SpatialInertia) -> BodyId {
        self.bodies.push((name.into(), inertia));
        BodyId(self.bodies.len() - 1)
    }

    /// Adds a joint. Checks the body ids, that the child has no other joint, and the parameters.
    pub fn add_joint(&mut self, spec: JointSpec) -> Result<JointId, BuildError> {
        let body_ok = |b: BodyId| b.0 < self.bodies.len();
        if let Some(p) = spec.parent.filter(|&p| !body_ok(p)) {
            return Err(missing("joint", &spec.name, "parent", p));
        }
        if !body_ok(spec.child) {
            return Err(missing("joint", &spec.name, "child", spec.child));
        }
        if spec.parent == Some(spec.child) {
            return Err(cycle(
                &spec.name,
                "parent and child are the same body".into(),
            ));
        }
        if let Some(other) = self.joints.iter().find(|j| j.child == spec.child) {
            let reason = format!(
                "body `{}` is already the child of joint `{}`",
                self.bodies[spec.child.0].0, other.name
            );
            return Err(cycle(&spec.name, reason));
        }
        validate_joint_parameters(&spec)?;
        self.joints.push(spec);
        Ok(JointId(self.joints.len() - 1))
    }

    /// Adds a loop closure between two bodies.
    pub fn add_loop(&mut self, spec: LoopSpec) -> Result<LoopId, BuildError> {
        for (field, b) in [("body_a", spec.body_a), ("body_b", spec.body_b)] {
            if b.0 >= self.bodies.len() {
                return Err(missing("loop", &spec.name, field, b));
            }
        }
        if spec.body_a == spec.body_b {
            return Err(BuildError::InvalidParameter {
                item: "loop",
                name: spec.name.clone(),
                field: "body_b",
                reason: "must differ from body_a".into(),
            });
        }
        let finite = spec
            .x_af
            .translation
            .iter()
            .chain(spec.x_bg.translation.iter())
            .all(|x| x.is_finite());
        if !finite {
            return Err(BuildError::InvalidParameter {
                item: "loop",
                name: spec.name.clone(),
                field: "x_af/x_bg",
                reason: "translations must be finite".into(),
            });
        }
        self.loops.push(spec);
        Ok(LoopId(self.loops.len() - 1))
    }

    /// Validates everything and builds the model, sorting bodies so that parents come first.
    pub fn build(self) -> Result<Model, BuildError> {
        check_unique("body", self.bodies.iter().map(|b| b.0.as_str()))?;
        check_unique("joint", self.joints.iter().map(|j| j.name.as_str()))?;
        check_unique("loop", self.loops.iter().map(|l| l.name.as_str()))?;
        for (name, inertia) in &self.bodies {
            validate_inertia(name, inertia)?;
        }
        let inbound = self.inbound_joints()?;
        let order = self.topological_order(&inbound)?;
        let model = self.assemble(&inbound, &order);
        check_mass_matrix(&model)?;
        Ok(model)
    }

    /// The joint index moving each body.
    fn inbound_joints(&self) -> Result<Vec<usize>, BuildError> {
        let mut inbound = vec![usize::MAX; self.bodies.len()];
        for (j, spec) in self.joints.iter().enumerate() {
            inbound[spec.child.0] = j;
        }
        if let Some(b) = inbound.iter().position(|&j| j == usize::MAX) {
            return Err(BuildError::BodyWithoutJoint {
                body: self.bodies[b].0.clone(),
            });
        }
        Ok(inbound)
    }

    /// Builder body indices with every parent before its children; detects parent cycles.
    fn topological_order(&self, inbound: &[usize]) -> Result<Vec<usize>, BuildError> {
        let n = self.bodies.len();
        let mut depth = vec![usize::MAX; n];
        for start in 0..n {
            // Walk up until the world or a body of known depth; a walk longer than n is a cycle.
            let mut path = Vec::new();
            let mut b = start;
            let mut next_depth = 0;
            loop {
                if depth[b] != usize::MAX {
                    next_depth = depth[b] + 1;
                    break;
                }
                if path.len() > n {
                    let joint = &self.joints[inbound[b]].name;
                    return Err(cycle(
                        joint,
                        "its parent chain loops back onto itself".into(),
                    ));
                }
                path.push(b);
                match self.joints[inbound[b]].parent {
                    Some(p) => b = p.0,
                    None => break,
                }
            }
            for &pb in path.iter().rev() {
                depth[pb] = next_depth;
                next_depth += 1;
            }
        }
        let mut order: Vec<usize> = (0..n).collect();
        // Stable sort by depth keeps the user's order among bodies of equal depth.
        order.sort_by_key(|&b| depth[b]);
        Ok(order)
    }

    /// Assembles the model arrays in topological order.
    fn assemble(self, inbound: &[usize], order: &[usize]) -> Model {
        let n = self.bodies.len();
        let mut new_index = vec![0; n];
        for (i, &b) in order.iter().enumerate() {
            new_index[b] = i;
        }
        let (mut nq, mut nv) = (0, 0);
        let mut joints = Vec::with_capacity(n);
        let (mut dof_body, mut dof_parent, mut dof_locked) = (Vec::new(), Vec::new(), Vec::new());
        let mut body_last_dof = vec![NO_DOF; n];
        for (i, &b) in order.iter().enumerate() {
            let spec = &self.joints[inbound[b]];
            let parent = spec.parent.map(|p| BodyId(new_index[p.0]));
            let mut last = parent.map_or(NO_DOF, |p| body_last_dof[p.0]);
            for _ in 0..spec.kind.nv() {
                dof_body.push(i);
                dof_parent.push(last);
                dof_locked.push(spec.locked);
                last = dof_body.len() - 1;
            }
            body_last_dof[i] = last;
            joints.push(Joint {
                name: spec.name.clone(),
                kind: spec.kind,
                parent,
                x_pj: spec.x_pj,
                damping: spec.damping,
                stop: spec.stop,
                locked: spec.locked,
                q_offset: nq,
                v_offset: nv,
            });
            nq += spec.kind.nq();
            nv += spec.kind.nv();
        }
        let loops: Vec<LoopSpec> = self
            .loops
            .into_iter()
            .map(|mut l| {
                l.body_a = BodyId(new_index[l.body_a.0]);
                l.body_b = BodyId(new_index[l.body_b.0]);
                l
            })
            .collect();
        let mut loop_row = vec![0];
        for l in &loops {
            loop_row.push(loop_row.last().copied().unwrap_or(0) + l.kind.rows());
        }
        let loop_support: Vec<Vec<usize>> = loops
            .iter()
            .map(|l| support(&dof_parent, &body_last_dof, l))
            .collect();
        let loop_shared_support = shared_support(&loop_support);
        let loop_pair_support = pair_supports(&loop_support, &loop_shared_support);
        let (mut dof_ancestors, mut dof_ancestor_start) = (Vec::new(), vec![0]);
        for k in 0..dof_parent.len() {
            let mut j = dof_parent[k];
            while j != NO_DOF {
                dof_ancestors.push(j);
                j = dof_parent[j];
            }
            dof_ancestor_start.push(dof_ancestors.len());
        }
        let from_builder_joint = self.joints.iter().map(|j| new_index[j.child.0]).collect();
        Model {
            gravity: self.gravity,
            gravity_schedule: self.gravity_schedule.clone(),
            baumgarte: self.baumgarte,
            body_names: order.iter().map(|&b| self.bodies[b].0.clone()).collect(),
            inertias: order.iter().map(|&b| self.bodies[b].1).collect(),
            joint_frames: joints
                .iter()
                .map(|j| JointFrame::new(&j.kind, &j.x_pj))
                .collect(),
            joints,
            loops,
            loop_row,
            dof_body,
            dof_parent,
            dof_ancestors,
            dof_ancestor_start,
            body_last_dof,
            dof_locked,
            loop_support,
            loop_shared_support,
            loop_pair_support,
            from_builder_body: new_index,
            from_builder_joint,
            nq,
            nv,
        }
    }
}

/// DoFs on the root paths of both loop bodies, in descending order.
fn support(dof_parent: &[usize], body_last_dof: &[usize], l: &LoopSpec) -> Vec<usize> {
    let mut dofs = Vec::new();
    for b in [l.body_a, l.body_b] {
        let mut k = body_last_dof[b.0];
        while k != NO_DOF {
            dofs.push(k);
            k = dof_parent[k];
        }
    }
    dofs.sort_unstable_by(|a, b| b.cmp(a));
    dofs.dedup();
    dofs
}

/// The DoFs in every loop's support (a floating base's), in descending order.
fn shared_support(supports: &[Vec<usize>]) -> Vec<usize> {
    match supports.split_first() {
        Some((first, rest)) => first
            .iter()
            .copied()
            .filter(|k| rest.iter().all(|s| s.contains(k)))
            .collect(),
        None => Vec::new(),
    }
}

/// Intersections of the loop supports without the shared DoFs, for every pair `l1 >= l2`, in
/// descending order.
fn pair_supports(supports: &[Vec<usize>], shared: &[usize]) -> Vec<Vec<usize>> {
    let mut out = Vec::new();
    for (l1, s1) in supports.iter().enumerate() {
        for s2 in &supports[..=l1] {
            out.push(
                s1.iter()
                    .copied()
                    .filter(|k| s2.contains(k) && !shared.contains(k))
                    .collect(),
            );
        }
    }
    out
}

fn missing(item: &'static str, name: &str, field: &'static str, id: BodyId) -> BuildError {
    BuildError::MissingParent {
        item,
        name: name.to_string(),
        field,
        id: id.0,
    }
}

fn cycle(joint: &str, reason: String) -> BuildError {
    BuildError::CycleWithoutLoop {
        joint: joint.to_string(),
        reason,
    }
}

fn check_unique<'a>(
    kind: &'static str,
    names: impl Iterator<Item = &'a str>,
) -> Result<(), BuildError> {
    let mut seen = std::collections::BTreeSet::new();
    for name in names {
        if !seen.insert(name) {
            return Err(BuildError::DuplicateName {
                kind,
                name: name.to_string(),
            });
        }
    }
    Ok(())
}

fn invalid(spec: &JointSpec, field: &'static str, reason: String) -> BuildError {
    BuildError::InvalidParameter {
        item: "joint",
        name: spec.name.clone(),
        field,
        reason,
    }
}

fn validate_joint_parameters(spec: &JointSpec) -> Result<(), BuildError> {
    let one_dof = matches!(
        spec.kind,
        JointKind::Revolute { .. } | JointKind::Prismatic { .. }
    );
    let pose_finite = spec.x_pj.translation.iter().all(|x| x.is_finite())
        && spec.x_pj.rotation.matrix().iter().all(|x| x.is_finite());
    if !pose_finite {
        return Err(invalid(spec, "x_pj", "must be finite".into()));
    }
    if let JointKind::Revolute { axis } | JointKind::Prismatic { axis } = spec.kind
        && !axis.iter().all(|x| x.is_finite())
    {
        return Err(invalid(spec, "axis", "must be a finite unit vector".into()));
    }
    if !(spec.damping.is_finite() && spec.damping >= 0.0) {
        return Err(invalid(
            spec,
            "damping",
            format!("must be finite and >= 0, got {}", spec.damping),
        ));
    }
    if spec.damping > 0.0 && !one_dof {
        return Err(invalid(
            spec,
            "damping",
            "only revolute and prismatic joints take damping".into(),
        ));
    }
    if let Some(stop) = &spec.stop {
        if !one_dof {
            return Err(invalid(
                spec,
                "stop",
                "only revolute and prismatic joints take stops".into(),
            ));
        }
        if !(stop.lower.is_finite() && stop.upper.is_finite() && stop.lower <= stop.upper) {
            let reason = format!(
                "need finite lower <= upper, got [{}, {}]",
                stop.lower, stop.upper
            );
            return Err(invalid(spec, "stop", reason));
        }
        for (field, x) in [
            ("stop.stiffness", stop.stiffness),
            ("stop.damping", stop.damping),
        ] {
            if !(x.is_finite() && x >= 0.0) {
                return Err(invalid(
                    spec,
                    field,
                    format!("must be finite and >= 0, got {x}"),
                ));
            }
        }
    }
    Ok(())
}

/// Mass >= 0; rotational inertia about the centre of mass symmetric, positive semi-definite and
/// obeying the triangle inequality `I₁ + I₂ >= I₃` of principal moments (any real mass
/// distribution does; a point mass has all moments zero, a thin rod one zero moment).
fn validate_inertia(name: &str, inertia: &SpatialInertia) -> Result<(), BuildError> {
    let m = inertia.mass();
    if !(m.is_finite() && m >= 0.0) {
        return Err(BuildError::NegativeMass {
            body: name.to_string(),
            mass: m,
        });
    }
    let bad = |reason: String| BuildError::InertiaNotPositiveDefinite {
        body: name.to_string(),
        reason,
    };
    let i: Matrix3<f64> = inertia.inertia_com();
    if !i.iter().all(|x| x.is_finite()) || !inertia.com().iter().all(|x| x.is_finite()) {
        return Err(bad("entries and centre of mass must be finite".into()));
    }
    // The centroidal inertia is recovered from the stored inertia about the frame origin by the
    // parallel-axis theorem, so its rounding scales with the larger of the two.
    let scale = i.amax().max(inertia.inertia_origin().amax());
    let tol = INERTIA_REL_TOL * scale.max(f64::MIN_POSITIVE);
    if (i - i.transpose()).amax() > tol {
        return Err(bad("must be symmetric".into()));
    }
    // I = ∫ r² dm vanishes with the mass: a massless body with rotational inertia is a typo
    // (often a mass written in the wrong key), and it would make the mass matrix lie about the
    // body's translational response.
    if m == 0.0 && i.amax() > 0.0 {
        return Err(bad(format!(
            "a body of zero mass cannot have rotational inertia (largest moment {} kg·m²); give it a mass or zero inertia",
            i.amax()
        )));
    }
    let mut e = SymmetricEigen::new(i).eigenvalues;
    e.as_mut_slice().sort_by(f64::total_cmp);
    if e[0] < -tol {
        return Err(bad(format!(
            "must be positive semi-definite, smallest principal moment is {} kg·m²",
            e[0]
        )));
    }
    if e[0] + e[1] < e[2] - tol {
        return Err(bad(format!(
            "principal moments {}, {}, {} violate the triangle inequality I1 + I2 >= I3",
            e[0], e[1], e[2]
        )));
    }
    Ok(())
}

/// The mass matrix at the neutral configuration must be positive definite on unlocked DoFs.
fn check_mass_matrix(model: &Model) -> Result<(), BuildError> {
    let mut ws = Workspace::new(model);
    let q = model.neutral_configuration();
    crate::kinematics::forward_kinematics(model, &q, &mut ws);
    match crate::crba::factorise_from_kinematics(model, &mut ws) {
        Ok(()) => Ok(()),
        Err(crate::DynamicsError::SingularMassMatrix { joint }) => {
            Err(BuildError::SingularMassMatrix { joint })
        }
        Err(_) => Ok(()),
    }
}
