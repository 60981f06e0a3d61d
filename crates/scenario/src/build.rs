//! Validated spec → built `roverdyn_multibody::Model`, initial `State` and settings. The model
//! builder's own errors are mapped back to the file path of the body, joint or loop they name.

use crate::error::ScenarioError;
use crate::spec::{InitialJointState, ScenarioSpec, SimSettings};
use nalgebra::DVector;
use roverdyn_multibody::{
    BuildError, ConstraintViolation, JointId, Model, ModelBuilder, State, Workspace,
    constraint_violation, project_positions, project_velocities,
};
use roverdyn_system::Component;

/// Loop-closure error below which the initial configuration counts as assembled [m or rad]:
/// Gauss–Newton converges quadratically, so this is reached in a few iterations from any
/// configuration near the constraint manifold, and it is far below any physical tolerance.
pub const ASSEMBLY_TOL: f64 = 1e-10;

/// Gauss–Newton iterations allowed to assemble the initial configuration.
const ASSEMBLY_MAX_ITER: usize = 50;

/// A loaded scenario: the validated spec, the built model, its initial state and the settings.
#[derive(Clone, Debug)]
pub struct Scenario {
    /// What the file says, validated.
    pub spec: ScenarioSpec,
    /// The built mechanism.
    pub model: Model,
    /// The initial state: joint coordinates and rates from the file, projected onto the loop
    /// constraints if there are loops.
    pub initial_state: State,
    /// Simulation and output settings.
    pub settings: SimSettings,
    /// How far the file's initial state was from satisfying the loop closures, and how far the
    /// projected one is; `None` without loops.
    pub assembly: Option<Assembly>,
    /// The `[contact]` terrain and obstacles, built once here (an elevation map is read once)
    /// and shared by every wheel of every run.
    pub contact_environment: roverdyn_contact::Environment,
}

impl Scenario {
    /// What looks unstable before the run starts ([`crate::stability`]); one message each.
    pub fn warnings(&self) -> Vec<String> {
        let mut warnings = crate::stability::contact_step_warnings(&self.spec, &self.model);
        // A scenario whose components cannot be built says why when the run builds them.
        if let Ok(components) = self.components() {
            warnings.extend(crate::stability::component_step_warnings(
                &components,
                &self.settings,
            ));
        }
        warnings
    }

    /// What looks wrong in the first sample, given its `columns` and `row` (a wheel that starts
    /// deep in the ground; [`crate::stability::initial_penetration_warnings`]).
    pub fn start_warnings(&self, columns: &[String], row: &[f64]) -> Vec<String> {
        crate::stability::initial_penetration_warnings(&self.spec, columns, row)
    }

    /// Fresh components for one run from the initial state (see [`ScenarioSpec::components`]).
    pub fn components(&self) -> Result<Vec<Box<dyn Component>>, ScenarioError> {
        self.spec.components(
            &self.model,
            &self.contact_environment,
            &self.initial_state.q,
        )
    }
}

/// The loop-closure violation of the initial state before and after assembly.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Assembly {
    /// Violation of the state as written in the file.
    pub as_written: ConstraintViolation,
    /// Violation of [`Scenario::initial_state`].
    pub assembled: ConstraintViolation,
}

impl ScenarioSpec {
    /// Builds the model and the initial state.
    ///
    /// With loop closures, the file's joint coordinates need only be near a closed configuration:
    /// they are projected onto the constraints with the least change in the kinetic-energy metric
    /// (`roverdyn_multibody::project_positions`), and the rates likewise onto `G v = 0`.
    pub fn build(self) -> Result<Scenario, ScenarioError> {
        let model = self.model()?;
        let mut state = self.initial_state(&model)?;
        let assembly = if model.nloops() > 0 {
            Some(self.assemble(&model, &mut state)?)
        } else {
            None
        };
        self.contact
            .validate(&model)
            .map_err(|e| self.contact_error(e))?;
        let contact_environment =
            roverdyn_contact::Environment::build(&self.contact, self.base_dir())
                .map_err(|e| self.contact_error(e))?;
        // Build the components once now, so that a bad connection is reported at load time.
        self.components(&model, &contact_environment, &state.q)?;
        let settings = self.settings;
        Ok(Scenario {
            spec: self,
            model,
            initial_state: state,
            settings,
            assembly,
            contact_environment,
        })
    }

    fn model(&self) -> Result<Model, ScenarioError> {
        let mut builder = ModelBuilder::new();
        builder.set_gravity(self.gravity);
        if let Some(s) = &self.gravity_schedule {
            builder.set_gravity_schedule(s.clone());
        }
        for b in &self.bodies {
            builder.add_body(b.name.clone(), b.inertia);
        }
        for j in &self.joints {
            builder
                .add_joint(j.spec.clone())
                .map_err(|e| self.map_build_error(e))?;
        }
        for l in &self.loops {
            builder
                .add_loop(l.clone())
                .map_err(|e| self.map_build_error(e))?;
        }
        builder.build().map_err(|e| self.map_build_error(e))
    }

    /// Fresh components for one run of `model` in the built contact `environment`: the wheel
    /// contacts, the drivetrain and the servos, if any. Each run needs its own, because components carry
    /// mutable state (warm starts, spring anchors); the environment they touch is shared. Wheels
    /// that track their contact by the contact equations start from the closest pairs at
    /// configuration `q0`.
    pub fn components(
        &self,
        model: &Model,
        environment: &roverdyn_contact::Environment,
        q0: &DVector<f64>,
    ) -> Result<Vec<Box<dyn Component>>, ScenarioError> {
        let mut components =
            roverdyn_contact::build_components_at(model, &self.contact, environment, q0)
                .map_err(|e| self.contact_error(e))?;
        if let Some(d) = &self.drivetrain {
            let c = roverdyn_drivetrain::build_component(d, model)
                .map_err(|e| self.error(e.path, e.reason))?;
            components.push(Box::new(c));
        }
        let servos = roverdyn_drivetrain::build_servos(&self.servos, model)
            .map_err(|e| self.error(e.path, e.reason))?;
        components.extend(
            servos
                .into_iter()
                .map(|s| Box::new(s) as Box<dyn Component>),
        );
        if let Some(l) = &self.locomotion {
            components.push(Box::new(self.locomotion_component(l, model, q0)?));
        }
        Ok(components)
    }

    /// Elevation maps are read relative to the scenario file's folder.
    pub(crate) fn base_dir(&self) -> &std::path::Path {
        self.file.parent().unwrap_or(std::path::Path::new("."))
    }

    /// A `[contact]` error, with its field path under `contact.`.
    fn contact_error(&self, e: roverdyn_contact::ContactError) -> ScenarioError {
        match e {
            roverdyn_contact::ContactError::Invalid { path, reason } => {
                self.error(format!("contact.{path}"), reason)
            }
            other => self.error("contact", other.to_string()),
        }
    }

    /// The file's joint coordinates and rates written into the neutral state.
    fn initial_state(&self, model: &Model) -> Result<State, ScenarioError> {
        let mut state = State::neutral(model);
        for (i, entry) in self.joints.iter().enumerate() {
            let Some(id) = model.joint_from_builder(JointId(i)) else {
                return Err(
                    self.error(format!("joints[{i}]"), "joint missing from the built model")
                );
            };
            let joint = model.joint(id);
            let (qo, vo) = (joint.q_offset, joint.v_offset);
            match entry.initial {
                InitialJointState::None => {}
                InitialJointState::Scalar { q, v } => {
                    state.q[qo] = q;
                    state.v[vo] = v;
                }
                InitialJointState::Free { x_jc, twist } => {
                    let r = x_jc.quaternion();
                    let p = x_jc.translation;
                    state
                        .q
                        .rows_mut(qo, 7)
                        .copy_from_slice(&[p.x, p.y, p.z, r.w, r.i, r.j, r.k]);
                    state.v.rows_mut(vo, 6).copy_from(&twist.0);
                }
            }
        }
        Ok(state)
    }

    /// Projects the initial state onto the loop constraints.
    fn assemble(&self, model: &Model, state: &mut State) -> Result<Assembly, ScenarioError> {
        let mut ws = Workspace::new(model);
        let as_written = constraint_violation(model, &state.q, &state.v, &mut ws);
        let dynamics_error = |e: roverdyn_multibody::DynamicsError| {
            self.error(
                "loops",
                format!("cannot assemble the initial configuration: {e}"),
            )
        };
        let closed = project_positions(
            model,
            &mut state.q,
            ASSEMBLY_TOL,
            ASSEMBLY_MAX_ITER,
            &mut ws,
        )
        .map_err(dynamics_error)?;
        let residual = closed.position_m.max(closed.rotation_rad);
        if residual.is_nan() || residual > ASSEMBLY_TOL {
            return Err(self.error(
                self.worst_loop_path(model, &ws),
                format!(
                    "the initial joint coordinates cannot be brought onto the loop closures: {residual:e} (m or rad) remains \
                     after {ASSEMBLY_MAX_ITER} iterations, from {:e} m and {:e} rad as written; check q0 of the joints in the loops \
                     and where the loop's frames sit",
                    as_written.position_m, as_written.rotation_rad
                ),
            ));
        }
        project_velocities(model, &state.q, &mut state.v, &mut ws).map_err(dynamics_error)?;
        let assembled = constraint_violation(model, &state.q, &state.v, &mut ws);
        Ok(Assembly {
            as_written,
            assembled,
        })
    }

    /// An error at `path`, saying which template the value came from if it was inherited.
    pub(crate) fn error(
        &self,
        path: impl Into<String>,
        reason: impl Into<String>,
    ) -> ScenarioError {
        self.inherited
            .annotate(ScenarioError::new(&self.file, path, reason))
    }

    fn body_path(&self, name: &str) -> String {
        self.bodies
            .iter()
            .position(|b| b.name == name)
            .map_or_else(|| "bodies".into(), |i| format!("bodies[{i}]"))
    }

    /// Where a singular mass matrix at `joint` comes from: the body it moves, when that body
    /// has neither mass nor inertia (what the user wrote wrong), else the joint.
    fn singular_at(&self, joint: &str) -> (String, String) {
        let child = self
            .joints
            .iter()
            .find(|j| j.spec.name == joint)
            .map(|j| j.spec.child.0)
            .filter(|&i| i < self.bodies.len());
        if let Some(i) = child {
            let b = &self.bodies[i];
            if b.inertia.mass() == 0.0 && b.inertia.inertia_com().iter().all(|x| *x == 0.0) {
                return (
                    format!("bodies[{i}].mass_kg"),
                    format!(
                        "body `{}` has neither mass nor inertia, so joint `{joint}` moves nothing and the mass matrix is singular (give it mass or rotational inertia)",
                        b.name
                    ),
                );
            }
        }
        (
            self.joint_path(joint),
            format!(
                "the mass matrix is singular: the motion of joint `{joint}` moves no mass or inertia \
                 (give the bodies it carries mass off its axis, or rotational inertia about it)"
            ),
        )
    }

    fn joint_path(&self, name: &str) -> String {
        self.joints
            .iter()
            .position(|j| j.spec.name == name)
            .map_or_else(|| "joints".into(), |i| format!("joints[{i}]"))
    }

    /// The path of the loop with the largest error left by the last constraint evaluation in
    /// `ws` (a NaN counts as largest), so that a loop that cannot close is named.
    fn worst_loop_path(&self, model: &Model, ws: &Workspace) -> String {
        let errors = ws.constraint_position_error();
        let error_of = |l: usize| {
            model
                .loop_rows(roverdyn_multibody::LoopId(l))
                .map(|r| errors[r].abs())
                .fold(
                    0.0_f64,
                    |m, e| if e.is_nan() { f64::INFINITY } else { m.max(e) },
                )
        };
        (0..model.nloops())
            .max_by(|&a, &b| error_of(a).total_cmp(&error_of(b)))
            .map_or_else(
                || "loops".into(),
                |l| self.loop_path(&model.loops()[l].name),
            )
    }

    fn loop_path(&self, name: &str) -> String {
        self.loops
            .iter()
            .position(|l| l.name == name)
            .map_or_else(|| "loops".into(), |i| format!("loops[{i}]"))
    }

    fn item_path(&self, item: &str, name: &str) -> String {
        if item == "loop" {
            self.loop_path(name)
        } else {
            self.joint_path(name)
        }
    }

    /// The file path and reason for a model-builder error.
    fn map_build_error(&self, e: BuildError) -> ScenarioError {
        let (path, reason) = match &e {
            BuildError::DuplicateName { kind, name } => {
                let base = match *kind {
                    "body" => self.body_path(name),
                    "loop" => self.loop_path(name),
                    _ => self.joint_path(name),
                };
                (
                    format!("{base}.name"),
                    format!("`{name}` is used more than once"),
                )
            }
            BuildError::MissingParent {
                item, name, field, ..
            } => (
                format!("{}.{field}", self.item_path(item, name)),
                e.to_string(),
            ),
            BuildError::CycleWithoutLoop { joint, reason } => (
                self.joint_path(joint),
                format!("{reason}; declare closed chains as [[loops]] entries"),
            ),
            BuildError::BodyWithoutJoint { body } => (
                self.body_path(body),
                format!("body `{body}` is not the child of any joint"),
            ),
            BuildError::NegativeMass { body, mass } => (
                format!("{}.mass_kg", self.body_path(body)),
                format!("must be >= 0, got {mass}"),
            ),
            BuildError::InertiaNotPositiveDefinite { body, reason } => (
                format!("{}.inertia_kg_m2", self.body_path(body)),
                reason.clone(),
            ),
            BuildError::InvalidParameter {
                item,
                name,
                field,
                reason,
            } => (
                format!("{}.{field}", self.item_path(item, name)),
                reason.clone(),
            ),
            BuildError::SingularMassMatrix { joint } => self.singular_at(joint),
        };
        self.error(path, reason)
    }
}
