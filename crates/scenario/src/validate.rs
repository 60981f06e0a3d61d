//! Raw file → validated [`ScenarioSpec`]: every number finite, units converted to SI and radians
//! (the one place where degrees become radians), names resolved, keys checked against the joint
//! type, and the joint graph checked to be a tree rooted at the world.
//!
//! Physical validity of masses and inertias is checked by the model builder
//! (`roverdyn_multibody::ModelBuilder::build`); its errors are mapped back to file paths in
//! [`crate::build`].

use crate::error::{ScenarioError, fmt_list};
use crate::raw::{
    RawBody, RawJoint, RawLoop, RawMesh, RawOutput, RawScenario, RawSimulation, RawStop,
};
use crate::spec::{BodyEntry, BodyMesh, InitialJointState, JointEntry, ScenarioSpec, SimSettings};
use nalgebra::{Matrix3, Unit, UnitQuaternion, Vector3};
use roverdyn_integrators::IntegratorKind;
use roverdyn_io::names::{Dots, check_name};
use roverdyn_multibody::{BodyId, JointKind, JointSpec, JointStop, LoopKind, LoopSpec};
use roverdyn_spatial::{Pose, SpatialInertia, Twist};
use std::collections::BTreeMap;
use std::path::Path;

/// The only format version this loader reads.
pub const FORMAT_VERSION: i64 = 1;

/// The reserved name of the world (the root of the joint tree).
pub const WORLD: &str = "world";

type Result<T> = std::result::Result<T, ScenarioError>;

/// Validates a parsed file.
pub(crate) fn validate(file: &Path, raw: RawScenario) -> Result<ScenarioSpec> {
    let cx = Cx { file };
    check_version(&cx, raw.version)?;
    let settings = settings(&cx, raw.simulation.as_ref(), raw.output.as_ref())?;
    let gravity = vec3(
        &cx,
        "gravity_m_per_s2",
        raw.gravity_m_per_s2.as_deref(),
        Vector3::new(0.0, 0.0, -9.81),
    )?;
    let gravity_schedule = raw
        .gravity_schedule
        .as_ref()
        .map(|g| crate::gravity_schedule::validate(file, g))
        .transpose()?;
    let bodies = bodies(&cx, &raw.bodies)?;
    let names: BTreeMap<&str, usize> = raw
        .bodies
        .iter()
        .enumerate()
        .map(|(i, b)| (b.name.as_str(), i))
        .collect();
    unique_names(&cx, "joints", raw.joints.iter().map(|j| j.name.as_str()))?;
    unique_names(&cx, "loops", raw.loops.iter().map(|l| l.name.as_str()))?;
    let joints = raw
        .joints
        .iter()
        .enumerate()
        .map(|(i, j)| joint(&cx, &format!("joints[{i}]"), j, &names))
        .collect::<Result<Vec<_>>>()?;
    check_tree(&cx, &raw.bodies, &joints)?;
    let loops = raw
        .loops
        .iter()
        .enumerate()
        .map(|(i, l)| loop_closure(&cx, &format!("loops[{i}]"), l, &names))
        .collect::<Result<Vec<_>>>()?;
    Ok(ScenarioSpec {
        file: file.to_path_buf(),
        name: raw.name,
        description: raw.description,
        gravity,
        gravity_schedule,
        bodies,
        joints,
        loops,
        settings,
        drivetrain: crate::locomotion_actuators::feed(
            file,
            raw.locomotion.as_ref(),
            raw.drivetrain,
        )?,
        servos: raw.servos,
        locomotion: raw.locomotion,
        contact: rock_fields_expanded(file, raw.contact)?,
        report: crate::report::validate(file, raw.report.as_ref())?,
        inherited: crate::Inherited::default(),
    })
}

/// `[contact]` with its `[[contact.rock_fields]]` drawn into obstacles, so every later stage
/// (the build, the scene, the viewer) sees ordinary obstacles.
fn rock_fields_expanded(
    file: &Path,
    contact: roverdyn_contact::ContactSection,
) -> Result<roverdyn_contact::ContactSection> {
    let base_dir = file.parent().unwrap_or_else(|| Path::new("."));
    contact
        .with_rock_fields_expanded(base_dir)
        .map_err(|e| match e {
            roverdyn_contact::ContactError::Invalid { path, reason } => {
                ScenarioError::new(file, format!("contact.{path}"), reason)
            }
            other => ScenarioError::new(file, "contact.rock_fields", other.to_string()),
        })
}

/// Error context: the file.
struct Cx<'a> {
    file: &'a Path,
}

impl Cx<'_> {
    fn err<T>(&self, path: impl Into<String>, reason: impl Into<String>) -> Result<T> {
        Err(ScenarioError::new(self.file, path, reason))
    }
}

fn check_version(cx: &Cx<'_>, version: Option<i64>) -> Result<()> {
    match version {
        None => cx.err(
            "version",
            format!("missing; the file must start with `version = {FORMAT_VERSION}`"),
        ),
        Some(FORMAT_VERSION) => Ok(()),
        Some(v) => cx.err(
            "version",
            format!("unsupported format version {v}; this roverdyn reads version {FORMAT_VERSION}"),
        ),
    }
}

// ---- numbers, vectors, rotations ----

fn finite(cx: &Cx<'_>, path: &str, x: f64) -> Result<f64> {
    if x.is_finite() {
        Ok(x)
    } else {
        cx.err(path, format!("must be a finite number, got {x}"))
    }
}

fn positive(cx: &Cx<'_>, path: &str, x: f64) -> Result<f64> {
    if x > 0.0 && x.is_finite() {
        Ok(x)
    } else {
        cx.err(path, format!("must be > 0, got {x}"))
    }
}

fn non_negative(cx: &Cx<'_>, path: &str, x: f64) -> Result<f64> {
    if x >= 0.0 && x.is_finite() {
        Ok(x)
    } else {
        cx.err(path, format!("must be >= 0, got {x}"))
    }
}

fn vec3(cx: &Cx<'_>, path: &str, v: Option<&[f64]>, default: Vector3<f64>) -> Result<Vector3<f64>> {
    let Some(v) = v else { return Ok(default) };
    if v.len() != 3 {
        return cx.err(
            path,
            format!(
                "must have 3 entries [x, y, z], got {} ({})",
                v.len(),
                fmt_list(v)
            ),
        );
    }
    if !v.iter().all(|x| x.is_finite()) {
        return cx.err(path, format!("entries must be finite, got {}", fmt_list(v)));
    }
    Ok(Vector3::new(v[0], v[1], v[2]))
}

/// A unit axis. Vectors shorter than this are rejected rather than normalised: they are typos.
const MIN_AXIS_NORM: f64 = 1e-9;

fn axis(cx: &Cx<'_>, path: &str, v: Option<&[f64]>) -> Result<Unit<Vector3<f64>>> {
    let Some(raw) = v else {
        return cx.err(path, "missing; give the axis as [x, y, z]");
    };
    let a = vec3(cx, path, Some(raw), Vector3::zeros())?;
    if a.norm() < MIN_AXIS_NORM {
        return cx.err(
            path,
            format!("must be a non-zero vector, got {}", fmt_list(raw)),
        );
    }
    Ok(Unit::new_normalize(a))
}

/// Roll, pitch, yaw in degrees about the fixed x, y, z axes: `R = Rz(yaw) Ry(pitch) Rx(roll)`
/// (the URDF convention).
fn rpy(cx: &Cx<'_>, path: &str, v: Option<&[f64]>) -> Result<UnitQuaternion<f64>> {
    let d = vec3(cx, path, v, Vector3::zeros())?.map(roverdyn_units::rad_from_deg);
    Ok(UnitQuaternion::from_euler_angles(d.x, d.y, d.z))
}

fn pose(
    cx: &Cx<'_>,
    base: &str,
    (xyz_key, xyz): (&str, Option<&[f64]>),
    (rpy_key, r): (&str, Option<&[f64]>),
) -> Result<Pose> {
    let p = vec3(cx, &format!("{base}.{xyz_key}"), xyz, Vector3::zeros())?;
    let q = rpy(cx, &format!("{base}.{rpy_key}"), r)?;
    Ok(Pose::from_quaternion(&q, p))
}

/// An angle given in radians or in degrees (not both), in radians.
fn angle(
    cx: &Cx<'_>,
    base: &str,
    (rad_key, rad): (&str, Option<f64>),
    (deg_key, deg): (&str, Option<f64>),
) -> Result<Option<f64>> {
    match (rad, deg) {
        (Some(_), Some(_)) => cx.err(
            format!("{base}.{deg_key}"),
            format!("give either `{rad_key}` or `{deg_key}`, not both"),
        ),
        (Some(r), None) => finite(cx, &format!("{base}.{rad_key}"), r).map(Some),
        (None, Some(d)) => finite(cx, &format!("{base}.{deg_key}"), d)
            .map(|d| Some(roverdyn_units::rad_from_deg(d))),
        (None, None) => Ok(None),
    }
}

// ---- settings ----

fn settings(
    cx: &Cx<'_>,
    sim: Option<&RawSimulation>,
    out: Option<&RawOutput>,
) -> Result<SimSettings> {
    let Some(sim) = sim else {
        return cx.err(
            "simulation",
            "missing table [simulation] with duration_s, dt_s and integrator",
        );
    };
    let duration_s = positive(cx, "simulation.duration_s", sim.duration_s)?;
    let dt_s = positive(cx, "simulation.dt_s", sim.dt_s)?;
    if dt_s > duration_s {
        return cx.err(
            "simulation.dt_s",
            format!("must not exceed duration_s = {duration_s}, got {dt_s}"),
        );
    }
    let steps = (duration_s / dt_s).ceil();
    if steps > SimSettings::MAX_STEPS {
        // Finite: both values are within `magnitude::MAX_MAGNITUDE` and `MIN_MAGNITUDE`.
        return cx.err(
            "simulation.duration_s",
            format!(
                "{duration_s:e} s at dt_s = {dt_s:e} s would take {steps:.3e} steps, more than the {:.0e} a run may take; shorten the run or lengthen the step",
                SimSettings::MAX_STEPS
            ),
        );
    }
    let integrator: IntegratorKind = match sim.integrator.parse() {
        Ok(k) => k,
        Err(e) => return cx.err("simulation.integrator", e.to_string()),
    };
    let tolerance = |key: &str, x: Option<f64>, default: f64| {
        match x {
        Some(_) if !integrator.is_adaptive() => cx.err(
            format!("simulation.{key}"),
            format!("only the adaptive integrator \"dopri5\" uses tolerances; remove it or set integrator = \"dopri5\" (is \"{integrator}\")"),
        ),
        Some(x) => positive(cx, &format!("simulation.{key}"), x),
        None => Ok(default),
    }
    };
    let rtol = tolerance("rtol", sim.rtol, SimSettings::DEFAULT_RTOL)?;
    let atol = tolerance("atol", sim.atol, SimSettings::DEFAULT_ATOL)?;
    let max_relative_energy_residual = match sim.max_relative_energy_residual {
        Some(x) => positive(cx, "simulation.max_relative_energy_residual", x)?,
        None => SimSettings::DEFAULT_MAX_RELATIVE_ENERGY_RESIDUAL,
    };
    let sample_interval_s = match out.and_then(|o| o.sample_interval_s) {
        Some(s) => positive(cx, "output.sample_interval_s", s)?,
        None => dt_s,
    };
    if sample_interval_s > duration_s {
        return cx.err(
            "output.sample_interval_s",
            format!(
                "must not exceed simulation.duration_s = {duration_s}, got {sample_interval_s}"
            ),
        );
    }
    if !integrator.is_adaptive() {
        // Output times land exactly on steps only if the interval is a whole number of steps.
        let ratio = sample_interval_s / dt_s;
        if ratio < 1.0 - 1e-9 || (ratio - ratio.round()).abs() > 1e-9 * ratio {
            return cx.err(
                "output.sample_interval_s",
                format!("must be a whole multiple of simulation.dt_s = {dt_s} for the fixed-step integrator \"{integrator}\", got {sample_interval_s}"),
            );
        }
    }
    Ok(SimSettings {
        duration_s,
        dt_s,
        integrator,
        rtol,
        atol,
        sample_interval_s,
        max_relative_energy_residual,
    })
}

// ---- bodies ----

fn unique_names<'a>(cx: &Cx<'_>, table: &str, names: impl Iterator<Item = &'a str>) -> Result<()> {
    let mut seen: BTreeMap<&str, usize> = BTreeMap::new();
    for (i, name) in names.enumerate() {
        if let Err(reason) = check_name(name, Dots::Forbidden) {
            return cx.err(format!("{table}[{i}].name"), reason);
        }
        if let Some(first) = seen.insert(name, i) {
            return cx.err(
                format!("{table}[{i}].name"),
                format!("`{name}` is already the name of {table}[{first}]"),
            );
        }
    }
    Ok(())
}

fn bodies(cx: &Cx<'_>, raw: &[RawBody]) -> Result<Vec<BodyEntry>> {
    if raw.is_empty() {
        return cx.err("bodies", "a scenario needs at least one [[bodies]] entry");
    }
    unique_names(cx, "bodies", raw.iter().map(|b| b.name.as_str()))?;
    raw.iter()
        .enumerate()
        .map(|(i, b)| body(cx, &format!("bodies[{i}]"), b))
        .collect()
}

fn body(cx: &Cx<'_>, base: &str, b: &RawBody) -> Result<BodyEntry> {
    if b.name == WORLD {
        return cx.err(
            format!("{base}.name"),
            format!("`{WORLD}` is reserved for the fixed world frame"),
        );
    }
    // The sign of the mass and the positivity of the inertia are physics, checked by the builder.
    let mass = finite(cx, &format!("{base}.mass_kg"), b.mass_kg)?;
    let com = vec3(
        cx,
        &format!("{base}.com_m"),
        b.com_m.as_deref(),
        Vector3::zeros(),
    )?;
    let inertia = inertia_tensor(cx, &format!("{base}.inertia_kg_m2"), &b.inertia_kg_m2)?;
    let mesh = b
        .mesh
        .as_ref()
        .map(|m| body_mesh(cx, &format!("{base}.mesh"), m))
        .transpose()?;
    Ok(BodyEntry {
        name: b.name.clone(),
        inertia: SpatialInertia::new(mass, com, inertia),
        mesh,
    })
}

/// File extensions a body mesh may have (lower case).
const MESH_EXTENSIONS: [&str; 2] = ["stl", "obj"];

/// A body's mesh: a readable `.stl` or `.obj` file beside the scenario, a positive scale and its
/// pose. The file is only checked to exist here; the viewer parses it.
fn body_mesh(cx: &Cx<'_>, base: &str, m: &RawMesh) -> Result<BodyMesh> {
    let path_key = format!("{base}.path");
    let ext = std::path::Path::new(&m.path)
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    if !ext.as_deref().is_some_and(|e| MESH_EXTENSIONS.contains(&e)) {
        return cx.err(
            path_key,
            format!(
                "{}: a mesh must be an .stl or .obj file",
                roverdyn_io::names::quoted(&m.path)
            ),
        );
    }
    let dir = cx.file.parent().unwrap_or(std::path::Path::new("."));
    let path = dir.join(&m.path);
    match std::fs::metadata(&path) {
        Ok(meta) if meta.is_file() => {}
        Ok(_) => {
            let shown = roverdyn_io::names::quoted(&path.display().to_string());
            return cx.err(path_key, format!("{shown} is not a regular file"));
        }
        Err(e) => {
            let shown = roverdyn_io::names::quoted(&path.display().to_string());
            return cx.err(path_key, format!("cannot read {shown}: {e}"));
        }
    }
    let scale = m.scale.unwrap_or(1.0);
    if !(scale.is_finite() && scale > 0.0) {
        return cx.err(
            format!("{base}.scale"),
            format!("must be finite and > 0, got {scale}"),
        );
    }
    let x_bm = pose(
        cx,
        base,
        ("xyz_m", m.xyz_m.as_deref()),
        ("rpy_deg", m.rpy_deg.as_deref()),
    )?;
    Ok(BodyMesh { path, scale, x_bm })
}

/// `[Ixx, Iyy, Izz]` (principal axes along the body axes) or `[Ixx, Iyy, Izz, Ixy, Ixz, Iyz]`,
/// where the products are the off-diagonal entries of the tensor, `Ixy = −∫ x y dm`.
fn inertia_tensor(cx: &Cx<'_>, path: &str, v: &[f64]) -> Result<Matrix3<f64>> {
    if !v.iter().all(|x| x.is_finite()) {
        return cx.err(path, format!("entries must be finite, got {}", fmt_list(v)));
    }
    match *v {
        [ixx, iyy, izz] => Ok(Matrix3::from_diagonal(&Vector3::new(ixx, iyy, izz))),
        [ixx, iyy, izz, ixy, ixz, iyz] => {
            Ok(Matrix3::new(ixx, ixy, ixz, ixy, iyy, iyz, ixz, iyz, izz))
        }
        _ => cx.err(
            path,
            format!(
                "must be [Ixx, Iyy, Izz] or [Ixx, Iyy, Izz, Ixy, Ixz, Iyz], got {} entries ({})",
                v.len(),
                fmt_list(v)
            ),
        ),
    }
}

// ---- joints ----

/// Which keys a joint of each type takes; the others are rejected with the key to use instead.
#[derive(Clone, Copy, PartialEq)]
enum JointType {
    Revolute,
    Prismatic,
    Fixed,
    Free,
}

impl JointType {
    fn parse(cx: &Cx<'_>, path: &str, s: &str) -> Result<Self> {
        match s {
            "revolute" => Ok(Self::Revolute),
            "prismatic" => Ok(Self::Prismatic),
            "fixed" => Ok(Self::Fixed),
            "free" => Ok(Self::Free),
            _ => cx.err(path, format!("unknown joint type {s:?}, expected one of \"revolute\", \"prismatic\", \"fixed\", \"free\"")),
        }
    }

    fn name(self) -> &'static str {
        match self {
            Self::Revolute => "revolute",
            Self::Prismatic => "prismatic",
            Self::Fixed => "fixed",
            Self::Free => "free",
        }
    }
}

/// Rejects every present key in `keys` with `reason(key)`.
fn forbid(
    cx: &Cx<'_>,
    base: &str,
    keys: &[(&str, bool)],
    reason: impl Fn(&str) -> String,
) -> Result<()> {
    match keys.iter().find(|(_, present)| *present) {
        Some((key, _)) => cx.err(format!("{base}.{key}"), reason(key)),
        None => Ok(()),
    }
}

/// The key of the other unit family: an angle key for a length key and vice versa.
fn unit_counterpart(key: &str) -> &'static str {
    match key {
        "q0_m" => "`q0_rad` or `q0_deg`",
        "v0_m_per_s" => "`v0_rad_per_s`",
        "damping_n_s_per_m" => "`damping_n_m_s_per_rad`",
        "q0_rad" | "q0_deg" => "`q0_m`",
        "v0_rad_per_s" => "`v0_m_per_s`",
        "damping_n_m_s_per_rad" => "`damping_n_s_per_m`",
        "lower_m" => "`lower_rad` or `lower_deg`",
        "upper_m" => "`upper_rad` or `upper_deg`",
        "stiffness_n_per_m" => "`stiffness_n_m_per_rad`",
        "lower_rad" | "lower_deg" => "`lower_m`",
        "upper_rad" | "upper_deg" => "`upper_m`",
        "stiffness_n_m_per_rad" => "`stiffness_n_per_m`",
        _ => "the key of the other unit",
    }
}

fn joint(
    cx: &Cx<'_>,
    base: &str,
    j: &RawJoint,
    names: &BTreeMap<&str, usize>,
) -> Result<JointEntry> {
    let ty = JointType::parse(cx, &format!("{base}.type"), &j.kind)?;
    let parent = match j.parent.as_str() {
        WORLD => None,
        name => Some(resolve(cx, &format!("{base}.parent"), name, names)?),
    };
    if j.child == WORLD {
        return cx.err(
            format!("{base}.child"),
            "the world cannot be the child of a joint",
        );
    }
    let child = resolve(cx, &format!("{base}.child"), &j.child, names)?;
    let x_pj = pose(
        cx,
        base,
        ("xyz_m", j.xyz_m.as_deref()),
        ("rpy_deg", j.rpy_deg.as_deref()),
    )?;
    check_joint_keys(cx, base, ty, j)?;
    let kind = match ty {
        JointType::Revolute => JointKind::Revolute {
            axis: axis(cx, &format!("{base}.axis"), j.axis.as_deref())?,
        },
        JointType::Prismatic => JointKind::Prismatic {
            axis: axis(cx, &format!("{base}.axis"), j.axis.as_deref())?,
        },
        JointType::Fixed => JointKind::Fixed,
        JointType::Free => JointKind::Free,
    };
    let (damping, stop, initial) = match ty {
        JointType::Revolute => (
            non_negative(
                cx,
                &format!("{base}.damping_n_m_s_per_rad"),
                j.damping_n_m_s_per_rad.unwrap_or(0.0),
            )?,
            j.stop
                .as_ref()
                .map(|s| stop(cx, &format!("{base}.stop"), ty, s))
                .transpose()?,
            InitialJointState::Scalar {
                q: angle(cx, base, ("q0_rad", j.q0_rad), ("q0_deg", j.q0_deg))?.unwrap_or(0.0),
                v: finite(
                    cx,
                    &format!("{base}.v0_rad_per_s"),
                    j.v0_rad_per_s.unwrap_or(0.0),
                )?,
            },
        ),
        JointType::Prismatic => (
            non_negative(
                cx,
                &format!("{base}.damping_n_s_per_m"),
                j.damping_n_s_per_m.unwrap_or(0.0),
            )?,
            j.stop
                .as_ref()
                .map(|s| stop(cx, &format!("{base}.stop"), ty, s))
                .transpose()?,
            InitialJointState::Scalar {
                q: finite(cx, &format!("{base}.q0_m"), j.q0_m.unwrap_or(0.0))?,
                v: finite(
                    cx,
                    &format!("{base}.v0_m_per_s"),
                    j.v0_m_per_s.unwrap_or(0.0),
                )?,
            },
        ),
        JointType::Fixed => (0.0, None, InitialJointState::None),
        JointType::Free => (0.0, None, free_initial(cx, base, j)?),
    };
    let locked = j.locked.unwrap_or(false);
    if locked && moves(&initial) {
        return cx.err(
            format!("{base}.locked"),
            "a locked joint must start at rest; remove its initial rate",
        );
    }
    let spec = JointSpec {
        name: j.name.clone(),
        kind,
        parent: parent.map(BodyId),
        child: BodyId(child),
        x_pj,
        damping,
        stop,
        locked,
    };
    Ok(JointEntry { spec, initial })
}

fn moves(initial: &InitialJointState) -> bool {
    match initial {
        InitialJointState::None => false,
        InitialJointState::Scalar { v, .. } => *v != 0.0,
        InitialJointState::Free { twist, .. } => twist.0.iter().any(|x| *x != 0.0),
    }
}

fn resolve(cx: &Cx<'_>, path: &str, name: &str, names: &BTreeMap<&str, usize>) -> Result<usize> {
    names.get(name).copied().map_or_else(
        || {
            let known: Vec<String> = names.keys().map(|n| format!("`{n}`")).collect();
            cx.err(
                path,
                format!(
                    "no body named `{name}`; the bodies are {} (and `{WORLD}`)",
                    roverdyn_io::names::list(&known)
                ),
            )
        },
        Ok,
    )
}

/// Keys that do not fit the joint type, with the key to use instead.
fn check_joint_keys(cx: &Cx<'_>, base: &str, ty: JointType, j: &RawJoint) -> Result<()> {
    let angular = [
        ("q0_rad", j.q0_rad.is_some()),
        ("q0_deg", j.q0_deg.is_some()),
        ("v0_rad_per_s", j.v0_rad_per_s.is_some()),
        ("damping_n_m_s_per_rad", j.damping_n_m_s_per_rad.is_some()),
    ];
    let linear = [
        ("q0_m", j.q0_m.is_some()),
        ("v0_m_per_s", j.v0_m_per_s.is_some()),
        ("damping_n_s_per_m", j.damping_n_s_per_m.is_some()),
    ];
    let free = [
        ("p0_m", j.p0_m.is_some()),
        ("rpy0_deg", j.rpy0_deg.is_some()),
        ("omega0_rad_per_s", j.omega0_rad_per_s.is_some()),
        ("vel0_m_per_s", j.vel0_m_per_s.is_some()),
    ];
    let one_dof = [("axis", j.axis.is_some()), ("stop", j.stop.is_some())];
    let t = ty.name();
    let only_free =
        |_: &str| format!("only free joints take an initial pose and twist; this joint is {t}");
    match ty {
        JointType::Revolute => {
            forbid(cx, base, &linear, |k| {
                format!(
                    "a revolute joint's coordinate is an angle: use {} instead",
                    unit_counterpart(k)
                )
            })?;
            forbid(cx, base, &free, only_free)
        }
        JointType::Prismatic => {
            forbid(cx, base, &angular, |k| {
                format!(
                    "a prismatic joint's coordinate is a length: use {} instead",
                    unit_counterpart(k)
                )
            })?;
            forbid(cx, base, &free, only_free)
        }
        JointType::Fixed => {
            let no_motion = |_: &str| {
                "a fixed joint has no coordinate, rate, axis, damping, stop or lock; remove it"
                    .to_string()
            };
            forbid(cx, base, &angular, no_motion)?;
            forbid(cx, base, &linear, no_motion)?;
            forbid(cx, base, &one_dof, no_motion)?;
            forbid(cx, base, &[("locked", j.locked.is_some())], no_motion)?;
            forbid(cx, base, &free, only_free)
        }
        JointType::Free => {
            let use_free = |_: &str| {
                "a free joint takes p0_m, rpy0_deg, omega0_rad_per_s and vel0_m_per_s, and no axis, damping or stop".to_string()
            };
            forbid(cx, base, &angular, use_free)?;
            forbid(cx, base, &linear, use_free)?;
            forbid(cx, base, &one_dof, use_free)
        }
    }
}

/// A free joint's initial pose `X_JC` and twist `[ω_C; v_C]`; the file gives the origin's
/// velocity in the joint frame, `ṗ_J`, and `v_C = R_JCᵀ ṗ_J`.
fn free_initial(cx: &Cx<'_>, base: &str, j: &RawJoint) -> Result<InitialJointState> {
    let x_jc = pose(
        cx,
        base,
        ("p0_m", j.p0_m.as_deref()),
        ("rpy0_deg", j.rpy0_deg.as_deref()),
    )?;
    let omega = vec3(
        cx,
        &format!("{base}.omega0_rad_per_s"),
        j.omega0_rad_per_s.as_deref(),
        Vector3::zeros(),
    )?;
    let p_dot = vec3(
        cx,
        &format!("{base}.vel0_m_per_s"),
        j.vel0_m_per_s.as_deref(),
        Vector3::zeros(),
    )?;
    let v_c = x_jc.rotation.inverse() * p_dot;
    Ok(InitialJointState::Free {
        x_jc,
        twist: Twist::new(omega, v_c),
    })
}

fn stop(cx: &Cx<'_>, base: &str, ty: JointType, s: &RawStop) -> Result<JointStop> {
    let angular = [
        ("lower_rad", s.lower_rad.is_some()),
        ("lower_deg", s.lower_deg.is_some()),
        ("upper_rad", s.upper_rad.is_some()),
        ("upper_deg", s.upper_deg.is_some()),
        ("stiffness_n_m_per_rad", s.stiffness_n_m_per_rad.is_some()),
        ("damping_n_m_s_per_rad", s.damping_n_m_s_per_rad.is_some()),
    ];
    let linear = [
        ("lower_m", s.lower_m.is_some()),
        ("upper_m", s.upper_m.is_some()),
        ("stiffness_n_per_m", s.stiffness_n_per_m.is_some()),
        ("damping_n_s_per_m", s.damping_n_s_per_m.is_some()),
    ];
    let required = |key: &str, x: Option<f64>| match x {
        Some(x) => Ok(x),
        None => cx.err(
            format!("{base}.{key}"),
            "missing; a stop needs its lower and upper limits and its stiffness",
        ),
    };
    let (lower, upper, stiffness, damping, keys) = if ty == JointType::Revolute {
        forbid(cx, base, &linear, |k| {
            format!(
                "a revolute joint's stop is angular: use {} instead",
                unit_counterpart(k)
            )
        })?;
        let lower = angle(
            cx,
            base,
            ("lower_rad", s.lower_rad),
            ("lower_deg", s.lower_deg),
        )?;
        let upper = angle(
            cx,
            base,
            ("upper_rad", s.upper_rad),
            ("upper_deg", s.upper_deg),
        )?;
        (
            required("lower_rad", lower)?,
            required("upper_rad", upper)?,
            required("stiffness_n_m_per_rad", s.stiffness_n_m_per_rad)?,
            s.damping_n_m_s_per_rad.unwrap_or(0.0),
            [
                "lower_rad",
                "upper_rad",
                "stiffness_n_m_per_rad",
                "damping_n_m_s_per_rad",
            ],
        )
    } else {
        forbid(cx, base, &angular, |k| {
            format!(
                "a prismatic joint's stop is linear: use {} instead",
                unit_counterpart(k)
            )
        })?;
        (
            required("lower_m", s.lower_m)?,
            required("upper_m", s.upper_m)?,
            required("stiffness_n_per_m", s.stiffness_n_per_m)?,
            s.damping_n_s_per_m.unwrap_or(0.0),
            [
                "lower_m",
                "upper_m",
                "stiffness_n_per_m",
                "damping_n_s_per_m",
            ],
        )
    };
    let [lower_key, upper_key, stiffness_key, damping_key] = keys;
    let lower = finite(cx, &format!("{base}.{lower_key}"), lower)?;
    let upper = finite(cx, &format!("{base}.{upper_key}"), upper)?;
    if lower > upper {
        return cx.err(
            format!("{base}.{upper_key}"),
            format!("must be >= the lower limit {lower}, got {upper}"),
        );
    }
    let stiffness = positive(cx, &format!("{base}.{stiffness_key}"), stiffness)?;
    let damping = non_negative(cx, &format!("{base}.{damping_key}"), damping)?;
    Ok(JointStop {
        lower,
        upper,
        stiffness,
        damping,
    })
}

/// Each body is the child of exactly one joint, no joint connects a body to itself, and
/// following parents from any body reaches the world.
fn check_tree(cx: &Cx<'_>, bodies: &[RawBody], joints: &[JointEntry]) -> Result<()> {
    let mut inbound: Vec<Option<usize>> = vec![None; bodies.len()];
    for (i, j) in joints.iter().enumerate() {
        let c = j.spec.child.0;
        if j.spec.parent == Some(j.spec.child) {
            return cx.err(
                format!("joints[{i}].parent"),
                format!("a joint cannot connect body `{}` to itself", bodies[c].name),
            );
        }
        if let Some(first) = inbound[c] {
            return cx.err(
                format!("joints[{i}].child"),
                format!(
                    "body `{}` is already the child of joints[{first}] (`{}`): this closes a kinematic loop; \
                     declare the closure as a [[loops]] entry instead of a second joint",
                    bodies[c].name, joints[first].spec.name
                ),
            );
        }
        inbound[c] = Some(i);
    }
    for (b, joint) in inbound.iter().enumerate() {
        if joint.is_none() {
            return cx.err(
                format!("bodies[{b}]"),
                format!("body `{}` is not the child of any joint; attach it (type = \"fixed\" welds it to its parent)", bodies[b].name),
            );
        }
    }
    // Every body has one inbound joint, so walking up from a body either reaches the world or
    // revisits a body: a cycle of joints that never reaches the world.
    for start in 0..bodies.len() {
        let mut path = vec![start];
        let mut b = start;
        while let Some(Some(j)) = inbound.get(b) {
            let Some(BodyId(parent)) = joints[*j].spec.parent else {
                break;
            };
            if let Some(pos) = path.iter().position(|&p| p == parent) {
                let cycle: Vec<&str> = path[pos..]
                    .iter()
                    .rev()
                    .map(|&p| bodies[p].name.as_str())
                    .collect();
                return cx.err(
                    format!("joints[{j}]"),
                    format!(
                        "the joints connect bodies {} in a cycle that never reaches the world; \
                         attach one of them to the world and declare the closure as a [[loops]] entry",
                        cycle.join(" → ")
                    ),
                );
            }
            path.push(parent);
            b = parent;
        }
    }
    Ok(())
}

// ---- loops ----

fn loop_closure(
    cx: &Cx<'_>,
    base: &str,
    l: &RawLoop,
    names: &BTreeMap<&str, usize>,
) -> Result<LoopSpec> {
    let body = |key: &str, name: &str| {
        if name == WORLD {
            return cx.err(
                format!("{base}.{key}"),
                "loop frames sit on bodies, not on the world; add a ground body attached to the world by a \
                 fixed joint and close the loop on it",
            );
        }
        resolve(cx, &format!("{base}.{key}"), name, names)
    };
    let body_a = body("body_a", &l.body_a)?;
    let body_b = body("body_b", &l.body_b)?;
    if body_a == body_b {
        return cx.err(
            format!("{base}.body_b"),
            format!("must differ from body_a (both are `{}`)", l.body_a),
        );
    }
    let x_af = pose(
        cx,
        base,
        ("xyz_a_m", l.xyz_a_m.as_deref()),
        ("rpy_a_deg", l.rpy_a_deg.as_deref()),
    )?;
    let x_bg = pose(
        cx,
        base,
        ("xyz_b_m", l.xyz_b_m.as_deref()),
        ("rpy_b_deg", l.rpy_b_deg.as_deref()),
    )?;
    let kind = match l.kind.as_str() {
        "weld" | "ball" if l.axis.is_some() => {
            return cx.err(
                format!("{base}.axis"),
                format!("only revolute loops take an axis; this loop is {}", l.kind),
            );
        }
        "weld" => LoopKind::Weld,
        "ball" => LoopKind::Ball,
        "revolute" => LoopKind::Revolute {
            axis: axis(cx, &format!("{base}.axis"), l.axis.as_deref())?,
        },
        other => {
            return cx.err(
                format!("{base}.type"),
                format!(
                    "unknown loop type {other:?}, expected one of \"weld\", \"ball\", \"revolute\""
                ),
            );
        }
    };
    Ok(LoopSpec {
        name: l.name.clone(),
        body_a: BodyId(body_a),
        x_af,
        body_b: BodyId(body_b),
        x_bg,
        kind,
    })
}
