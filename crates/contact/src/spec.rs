//! The scenario section `[contact]`: raw serde types (units in the keys, unknown keys rejected),
//! validation with field paths, and the build into [`WheelContact`] components.
//!
//! ```toml
//! [contact.terrain]                # the geometry crate's TerrainSpec
//! kind = "plane"
//! height_m = 0.0
//!
//! [[contact.wheels]]
//! body = "wheel_fl"
//! radius_m = 0.15
//! width_m = 0.1
//! axle = [0.0, 1.0, 0.0]           # in the body frame (default +y)
//! center_m = [0.0, 0.0, 0.0]       # in the body frame (default origin)
//! model = "hybrid"                 # "rigid" | "hybrid" | "wong-reece"
//! soil = "dry-sand"                # or an inline soil table
//! normal_stiffness_n_per_m = 2e5
//! normal_damping_n_s_per_m = 2e3
//! tangential_stiffness_n_per_m = 1e5
//! tangential_damping_n_s_per_m = 1e3
//! tracking = "projection"          # or "kinematics" (contact coordinates as states)
//!
//! [[contact.wheels]]                # a wong-reece wheel; every key below `soil` is optional
//! body = "wheel_fr"
//! radius_m = 0.15
//! width_m = 0.1
//! model = "wong-reece"
//! soil = "dry-sand"
//! normal_damping_n_s_per_m = 600.0
//! exit_angle_deg = 0.0             # θ2 (default 0)
//! c1 = 0.43                        # θm = (c1 + c2 i) θ1; default the soil's
//! c2 = 0.32
//! quadrature_points = 8
//! grouser_height_m = 0.01          # with grouser_shear_fraction: the soil shears at
//! grouser_shear_fraction = 1.0     #   r + λ h (Ding et al. 2011); default no grousers
//! slip_sinkage_n1 = 0.5            # both or neither: exponent n0 + n1 i driving,
//! slip_sinkage_n2 = 0.2            #   n0 + n2 |i| skidding (Ding 2011, 2015); default none
//! front_bulldozing = false         # Bekker's bulldozing ahead; needs the soil's density
//!
//! [contact.terrain_memory]        # optional: multi-pass ruts for the wong-reece wheels
//! cell_m = 0.02                    # grid cell side over world (x, y); absent = no memory
//!
//! [[contact.obstacles]]
//! shape = { kind = "sphere", radius_m = 0.1 }
//! position_m = [1.0, 0.0, 0.0]
//! friction_coefficient = 0.6
//! ```
//!
//! Keys of one model given for another are rejected (`wheels[0].grouser_height_m: not used by
//! the rigid model`). The soil's `density_kg_per_m3` comes from a user soil (`[[contact.soils]]`
//! or an inline `soil = { .. }` table, both the soil database's row format). A wong-reece wheel
//! under a slip angle gets the lateral force of Ishigami et al. (2007): the lateral shear always,
//! plus the side bulldozing only if the soil has a density (the dynamic model leaves it out
//! otherwise; `front_bulldozing = true` without a density is rejected here).
//!
//! Degrees (`exit_angle_deg`, `rpy_deg`, soils' `friction_angle_deg`) are converted here and in
//! the geometry and soil specs this section embeds, as the scenario loader's delegates.

use crate::environment::Environment;
use crate::error::ContactError;
use crate::interaction::InteractionModel;
use crate::wheel_contact::WheelContact;
use crate::wheel_model::{
    HybridSpec, RigidSpec, WheelModelKind, WheelModelSpec, WheelParams, WongReeceSpec,
};
use nalgebra::{DVector, Rotation3, Unit, Vector3};
use roverdyn_geometry::contact::TrackingMethod;
use roverdyn_geometry::shapes::WheelSurface;
use roverdyn_geometry::spec::{ObstacleShapeSpec, ObstacleSpec, TerrainSpec, WheelShapeSpec};
use roverdyn_geometry::wheel::Sphere;
use roverdyn_multibody::{BodyId, Model};
use roverdyn_spatial::Pose;
use roverdyn_system::Component;
use roverdyn_terramechanics::models::tangential_spring::KelvinVoigt;
use roverdyn_terramechanics::{Soil, SoilDatabase, SoilSpec};
use serde::Deserialize;
use std::collections::BTreeMap;
use std::path::Path;
use std::sync::Arc;

/// The whole `[contact]` section; empty by default (no contacts).
#[derive(Debug, Clone, PartialEq, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ContactSection {
    /// The terrain surface; `None` means the wheels touch only obstacles.
    #[serde(default)]
    pub terrain: Option<TerrainSpec>,
    /// The wheels in contact.
    #[serde(default)]
    pub wheels: Vec<WheelSpec>,
    /// Fixed obstacles with world poses.
    #[serde(default)]
    pub obstacles: Vec<ObstacleContactSpec>,
    /// User soils, added to the built-in database (a name may not repeat a built-in one).
    #[serde(default)]
    pub soils: Vec<SoilSpec>,
    /// Multi-pass terrain memory shared by the section's wong-reece wheels; `None`: every pass
    /// meets virgin soil.
    #[serde(default)]
    pub terrain_memory: Option<TerrainMemorySpec>,
}

/// `[contact.terrain_memory]`: the grid of the shared rut map ([`roverdyn_system::terrain_state`]).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TerrainMemorySpec {
    /// Side of the square cells over world (x, y) \[m\].
    pub cell_m: f64,
}

/// A soil given by name or inline.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(untagged)]
pub enum SoilRef {
    /// A soil of the database or of `[[contact.soils]]`.
    Name(String),
    /// A soil table written in place (same keys as a `[[soil]]` row).
    Inline(Box<SoilSpec>),
}

/// `[[contact.wheels]]`: one wheel.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WheelSpec {
    /// Component name (output columns `<name>.terrain.*`); default `<body>_contact`.
    #[serde(default)]
    pub name: Option<String>,
    /// The body carrying the wheel.
    pub body: String,
    /// Rim radius \[m\].
    pub radius_m: f64,
    /// Rim width \[m\].
    pub width_m: f64,
    /// Axle direction in the body frame; default `[0, 1, 0]`.
    #[serde(default = "default_axle")]
    pub axle: [f64; 3],
    /// Wheel centre in the body frame \[m\]; default the origin.
    #[serde(default)]
    pub center_m: [f64; 3],
    /// Wheel surface (the geometry crate's spec, z = axle); default a sphere of `radius_m`.
    #[serde(default)]
    pub shape: Option<WheelShapeSpec>,
    /// `"rigid"`, `"hybrid"` or `"wong-reece"`.
    pub model: String,
    /// Soil (hybrid, wong-reece).
    #[serde(default)]
    pub soil: Option<SoilRef>,
    /// Normal Kelvin-Voigt stiffness kn [N/m] (rigid, hybrid; and any wheel touching obstacles).
    #[serde(default)]
    pub normal_stiffness_n_per_m: Option<f64>,
    /// Normal damping dn [N·s/m] (all models; default 0).
    #[serde(default)]
    pub normal_damping_n_s_per_m: Option<f64>,
    /// Tangential stiffness ks [N/m] (rigid, hybrid; obstacles).
    #[serde(default)]
    pub tangential_stiffness_n_per_m: Option<f64>,
    /// Tangential damping ds [N·s/m] (rigid, hybrid; obstacles; default 0).
    #[serde(default)]
    pub tangential_damping_n_s_per_m: Option<f64>,
    /// Coulomb friction coefficient on the terrain (rigid only).
    #[serde(default)]
    pub friction_coefficient: Option<f64>,
    /// Wong-Reece exit angle θ2 \[deg\]; default 0.
    #[serde(default)]
    pub exit_angle_deg: Option<f64>,
    /// Wong-Reece c1; default the soil's.
    #[serde(default)]
    pub c1: Option<f64>,
    /// Wong-Reece c2; default the soil's.
    #[serde(default)]
    pub c2: Option<f64>,
    /// Wong-Reece Gauss-Legendre points per arc segment; default 8.
    #[serde(default)]
    pub quadrature_points: Option<usize>,
    /// Wong-Reece grouser height h \[m\], with `grouser_shear_fraction`; default no grousers.
    #[serde(default)]
    pub grouser_height_m: Option<f64>,
    /// Wong-Reece fraction λ ∈ [0, 1] of the grouser height at which the soil shears (shear
    /// radius r + λ h, Ding et al. 2011), with `grouser_height_m`.
    #[serde(default)]
    pub grouser_shear_fraction: Option<f64>,
    /// Wong-Reece slip-sinkage n1 of the exponent n0 + n1 i when driving (Ding et al. 2011), with
    /// `slip_sinkage_n2`; default no slip-sinkage.
    #[serde(default)]
    pub slip_sinkage_n1: Option<f64>,
    /// Wong-Reece slip-sinkage n2 of the exponent n0 + n2 |i| when skidding (the skid branch of
    /// Ding et al. 2015), with `slip_sinkage_n1`; fitted apart from n1, so it has no default.
    #[serde(default)]
    pub slip_sinkage_n2: Option<f64>,
    /// Wong-Reece: add Bekker's bulldozing resistance ahead of the wheel (needs the soil's
    /// `density_kg_per_m3`); default false.
    #[serde(default)]
    pub front_bulldozing: Option<bool>,
    /// Below this axle and rim speed the slip is taken as 0 [m/s]; default 0.01.
    #[serde(default)]
    pub rest_speed_m_per_s: Option<f64>,
    /// Contact tracking (issue 4): `"projection"` (default; Newton closest-point projection
    /// each evaluation) or `"kinematics"` (the contact coordinates integrated as states from
    /// the generalised contact equations).
    #[serde(default)]
    pub tracking: Option<String>,
}

fn default_axle() -> [f64; 3] {
    [0.0, 1.0, 0.0]
}

/// `[[contact.obstacles]]`: a fixed obstacle.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ObstacleContactSpec {
    /// Label of its output columns; default `obstacle<k>`.
    #[serde(default)]
    pub name: Option<String>,
    /// The shape (the geometry crate's spec).
    pub shape: ObstacleShapeSpec,
    /// Position of the obstacle frame in the world \[m\].
    pub position_m: [f64; 3],
    /// Roll, pitch, yaw \[deg\].
    #[serde(default)]
    pub rpy_deg: [f64; 3],
    /// Coulomb friction coefficient between wheels and this obstacle (rigid contact).
    pub friction_coefficient: f64,
}

/// The tracking method names, with the method each selects.
const TRACKING: [(&str, TrackingMethod); 2] = [
    ("projection", TrackingMethod::Projection),
    ("kinematics", TrackingMethod::Kinematics),
];

pub(crate) fn geometry_error(e: roverdyn_geometry::GeometryError) -> ContactError {
    match e {
        roverdyn_geometry::GeometryError::Invalid { path, reason } => {
            ContactError::Invalid { path, reason }
        }
        other => ContactError::Geometry {
            context: "contact".into(),
            source: other,
        },
    }
}

pub(crate) fn positive(path: &str, v: f64) -> Result<f64, ContactError> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(ContactError::invalid(path, format!("must be > 0, got {v}")))
    }
}

pub(crate) fn non_negative(path: &str, v: f64) -> Result<f64, ContactError> {
    if v.is_finite() && v >= 0.0 {
        Ok(v)
    } else {
        Err(ContactError::invalid(
            path,
            format!("must be >= 0, got {v}"),
        ))
    }
}

pub(crate) fn required(path: &str, v: Option<f64>, why: &str) -> Result<f64, ContactError> {
    v.ok_or_else(|| ContactError::invalid(path, format!("required {why}")))
}

/// Two keys that are given together or not at all, as `(key, value)` under `path`.
pub(crate) fn both_or_neither(
    path: &str,
    a: (&str, Option<f64>),
    b: (&str, Option<f64>),
) -> Result<Option<(f64, f64)>, ContactError> {
    let missing = |k: &str, with: &str| {
        ContactError::invalid(format!("{path}.{k}"), format!("required with {with}"))
    };
    match (a.1, b.1) {
        (Some(x), Some(y)) => Ok(Some((x, y))),
        (None, None) => Ok(None),
        (Some(_), None) => Err(missing(b.0, a.0)),
        (None, Some(_)) => Err(missing(a.0, b.0)),
    }
}

/// The soils a section can name: the built-in database plus `[[contact.soils]]`.
pub(crate) struct Soils {
    db: SoilDatabase,
    user: BTreeMap<String, Soil>,
}

impl Soils {
    fn new(specs: &[SoilSpec]) -> Result<Self, ContactError> {
        let db = SoilDatabase::built_in().map_err(|source| ContactError::Terra {
            context: "built-in soil database".into(),
            source,
        })?;
        let mut user = BTreeMap::new();
        for (i, s) in specs.iter().enumerate() {
            let path = format!("soils[{i}]");
            let soil = s.to_soil(&path).map_err(|source| ContactError::Terra {
                context: path.clone(),
                source,
            })?;
            if db.get(&soil.name).is_ok() || user.contains_key(&soil.name) {
                return Err(ContactError::invalid(
                    format!("{path}.name"),
                    format!("soil `{}` is already defined", soil.name),
                ));
            }
            user.insert(soil.name.clone(), soil);
        }
        Ok(Self { db, user })
    }

    fn resolve(&self, path: &str, r: &SoilRef) -> Result<Soil, ContactError> {
        match r {
            SoilRef::Inline(spec) => spec.to_soil(path).map_err(|source| ContactError::Terra {
                context: path.into(),
                source,
            }),
            SoilRef::Name(name) => {
                if let Some(s) = self.user.get(name) {
                    return Ok(s.clone());
                }
                self.db.get(name).cloned().map_err(|_| {
                    let mut known = self.db.names();
                    known.extend(self.user.keys().cloned());
                    known.sort();
                    ContactError::invalid(
                        path,
                        format!("unknown soil `{name}`; known soils: {}", known.join(", ")),
                    )
                })
            }
        }
    }
}

/// One wheel, checked and ready to build.
struct WheelPlan {
    name: String,
    body: String,
    x_bs: Pose,
    surface: WheelSurface,
    params: WheelParams,
    tracking: TrackingMethod,
    terrain: Option<InteractionModel>,
    obstacles: Vec<InteractionModel>,
}

fn axle_pose(path: &str, axle: [f64; 3], center: [f64; 3]) -> Result<Pose, ContactError> {
    let a = Vector3::from(axle);
    if !(a.iter().all(|x| x.is_finite()) && a.norm() > 1e-12) {
        return Err(ContactError::invalid(
            format!("{path}.axle"),
            format!("must be a finite non-zero vector, got {axle:?}"),
        ));
    }
    for (i, c) in center.iter().enumerate() {
        if !c.is_finite() {
            return Err(ContactError::invalid(
                format!("{path}.center_m[{i}]"),
                format!("must be finite, got {c}"),
            ));
        }
    }
    // R_BS turns the surface frame's z (the wheel convention) onto the axle.
    let a = Unit::new_normalize(a);
    let r = Rotation3::rotation_between(&Vector3::z(), &a)
        .unwrap_or_else(|| Rotation3::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI));
    Ok(Pose::new(r, Vector3::from(center)))
}

fn body_names(model: &Model) -> Vec<String> {
    let mut names: Vec<String> = (0..model.nbodies())
        .map(|i| model.body_name(BodyId(i)).to_string())
        .collect();
    names.sort();
    names
}

impl WheelSpec {
    /// The normal and tangential Kelvin–Voigt springs, required `why`.
    pub(crate) fn springs(
        &self,
        path: &str,
        why: &str,
    ) -> Result<(KelvinVoigt, KelvinVoigt), ContactError> {
        let kn = required(
            &format!("{path}.normal_stiffness_n_per_m"),
            self.normal_stiffness_n_per_m,
            why,
        )?;
        let ks = required(
            &format!("{path}.tangential_stiffness_n_per_m"),
            self.tangential_stiffness_n_per_m,
            why,
        )?;
        Ok((
            KelvinVoigt {
                stiffness_n_per_m: positive(&format!("{path}.normal_stiffness_n_per_m"), kn)?,
                damping_n_s_per_m: self.normal_damping(path)?,
            },
            KelvinVoigt {
                stiffness_n_per_m: positive(&format!("{path}.tangential_stiffness_n_per_m"), ks)?,
                damping_n_s_per_m: non_negative(
                    &format!("{path}.tangential_damping_n_s_per_m"),
                    self.tangential_damping_n_s_per_m.unwrap_or(0.0),
                )?,
            },
        ))
    }

    /// `normal_damping_n_s_per_m`, default 0.
    pub(crate) fn normal_damping(&self, path: &str) -> Result<f64, ContactError> {
        non_negative(
            &format!("{path}.normal_damping_n_s_per_m"),
            self.normal_damping_n_s_per_m.unwrap_or(0.0),
        )
    }

    /// The soil, required by the model `model`.
    pub(crate) fn soil_for(
        &self,
        path: &str,
        model: &str,
        soils: &Soils,
    ) -> Result<Soil, ContactError> {
        let r = self.soil.as_ref().ok_or_else(|| {
            ContactError::invalid(
                format!("{path}.soil"),
                format!("required by the {model} model"),
            )
        })?;
        soils.resolve(&format!("{path}.soil"), r)
    }

    /// The model-specific keys given, in the order an unused one is reported.
    fn model_keys_given(&self) -> [(&'static str, bool); 11] {
        [
            ("exit_angle_deg", self.exit_angle_deg.is_some()),
            ("c1", self.c1.is_some()),
            ("c2", self.c2.is_some()),
            ("quadrature_points", self.quadrature_points.is_some()),
            ("grouser_height_m", self.grouser_height_m.is_some()),
            (
                "grouser_shear_fraction",
                self.grouser_shear_fraction.is_some(),
            ),
            ("slip_sinkage_n1", self.slip_sinkage_n1.is_some()),
            ("slip_sinkage_n2", self.slip_sinkage_n2.is_some()),
            ("front_bulldozing", self.front_bulldozing.is_some()),
            ("soil", self.soil.is_some()),
            ("friction_coefficient", self.friction_coefficient.is_some()),
        ]
    }

    /// Rejects keys the chosen model does not read, so that a typo'd model is not silently
    /// run with parameters meant for another one.
    fn check_unused(&self, path: &str, kind: WheelModelKind) -> Result<(), ContactError> {
        let unused = self
            .model_keys_given()
            .into_iter()
            .find(|(k, given)| *given && !kind.keys().contains(k));
        match unused {
            Some((k, _)) => Err(ContactError::invalid(
                format!("{path}.{k}"),
                format!("not used by the {} model", kind.name()),
            )),
            None => Ok(()),
        }
    }

    /// The terrain model of this wheel, with its options.
    fn model_spec(
        &self,
        path: &str,
        kind: WheelModelKind,
        soils: &Soils,
    ) -> Result<WheelModelSpec, ContactError> {
        Ok(match kind {
            WheelModelKind::Rigid => WheelModelSpec::Rigid(RigidSpec::from_raw(self, path)?),
            WheelModelKind::Hybrid => {
                WheelModelSpec::Hybrid(HybridSpec::from_raw(self, path, soils)?)
            }
            WheelModelKind::WongReece => {
                WheelModelSpec::WongReece(WongReeceSpec::from_raw(self, path, soils)?)
            }
        })
    }

    fn tracking(&self, path: &str) -> Result<TrackingMethod, ContactError> {
        let Some(name) = &self.tracking else {
            return Ok(TrackingMethod::Projection);
        };
        TRACKING
            .iter()
            .find(|(n, _)| n == name)
            .map(|&(_, t)| t)
            .ok_or_else(|| {
                let known: Vec<&str> = TRACKING.iter().map(|(n, _)| *n).collect();
                ContactError::invalid(
                    format!("{path}.tracking"),
                    format!(
                        "unknown tracking `{name}`; known tracking methods: {}",
                        known.join(", ")
                    ),
                )
            })
    }

    fn rest_speed(&self, path: &str) -> Result<f64, ContactError> {
        positive(
            &format!("{path}.rest_speed_m_per_s"),
            self.rest_speed_m_per_s.unwrap_or(0.01),
        )
    }

    fn plan(
        &self,
        path: &str,
        model: &Model,
        section: &ContactSection,
        soils: &Soils,
    ) -> Result<WheelPlan, ContactError> {
        if model.body_by_name(&self.body).is_none() {
            return Err(ContactError::invalid(
                format!("{path}.body"),
                format!(
                    "unknown body `{}`; known bodies: {}",
                    self.body,
                    body_names(model).join(", ")
                ),
            ));
        }
        let radius_m = positive(&format!("{path}.radius_m"), self.radius_m)?;
        let width_m = positive(&format!("{path}.width_m"), self.width_m)?;
        let kind = WheelModelKind::from_name(&format!("{path}.model"), &self.model)?;
        self.check_unused(path, kind)?;
        let tracking = self.tracking(path)?;
        let x_bs = axle_pose(path, self.axle, self.center_m)?;
        let surface = match &self.shape {
            None => WheelSurface::Sphere(Sphere { radius_m }),
            Some(s) => {
                let shape_radius = match s {
                    WheelShapeSpec::Sphere { radius_m }
                    | WheelShapeSpec::Spheroid { radius_m, .. }
                    | WheelShapeSpec::RoundedCylinder { radius_m, .. } => *radius_m,
                };
                // The soil models read radius_m; the geometry must be the same wheel.
                if shape_radius != radius_m {
                    return Err(ContactError::invalid(
                        format!("{path}.shape.radius_m"),
                        format!("must equal {path}.radius_m = {radius_m}, got {shape_radius}"),
                    ));
                }
                s.build(&format!("{path}.shape")).map_err(geometry_error)?
            }
        };
        let g = model.gravity().norm();
        let params = WheelParams {
            radius_m,
            width_m,
            rest_speed_m_per_s: self.rest_speed(path)?,
            gravity_m_per_s2: if g > 0.0 { g } else { 9.81 },
        };
        let terrain = match &section.terrain {
            Some(_) => Some(self.model_spec(path, kind, soils)?.build(path, &params)?),
            None => None,
        };
        let obstacles = section
            .obstacles
            .iter()
            .enumerate()
            .map(|(k, o)| {
                let (normal, tangential) = self.springs(path, "for contact with obstacles")?;
                let friction_coefficient = non_negative(
                    &format!("obstacles[{k}].friction_coefficient"),
                    o.friction_coefficient,
                )?;
                WheelModelSpec::Rigid(RigidSpec {
                    normal,
                    tangential,
                    friction_coefficient,
                })
                .build(&format!("{path} against obstacles[{k}]"), &params)
            })
            .collect::<Result<Vec<_>, _>>()?;
        Ok(WheelPlan {
            name: self
                .name
                .clone()
                .unwrap_or_else(|| format!("{}_contact", self.body)),
            body: self.body.clone(),
            x_bs,
            surface,
            params,
            tracking,
            terrain,
            obstacles,
        })
    }
}

impl ObstacleContactSpec {
    pub(crate) fn geometry(&self) -> ObstacleSpec {
        ObstacleSpec {
            shape: self.shape.clone(),
            position_m: self.position_m,
            rpy_deg: self.rpy_deg,
        }
    }
}

impl ContactSection {
    fn plans(&self, model: &Model) -> Result<Vec<WheelPlan>, ContactError> {
        if !self.wheels.is_empty() && self.terrain.is_none() && self.obstacles.is_empty() {
            return Err(ContactError::invalid(
                "terrain",
                "missing: wheels need a terrain or obstacles to touch",
            ));
        }
        if let Some(t) = &self.terrain {
            t.validate("terrain").map_err(geometry_error)?;
        }
        let mut labels = vec!["terrain".to_string()];
        for (k, o) in self.obstacles.iter().enumerate() {
            let path = format!("obstacles[{k}]");
            o.geometry().validate(&path).map_err(geometry_error)?;
            let label = o.name.clone().unwrap_or_else(|| format!("obstacle{k}"));
            if labels.contains(&label) {
                return Err(ContactError::invalid(
                    format!("{path}.name"),
                    format!("`{label}` is used twice"),
                ));
            }
            labels.push(label);
        }
        if let Some(m) = &self.terrain_memory {
            positive("terrain_memory.cell_m", m.cell_m)?;
            if self.terrain.is_none() {
                return Err(ContactError::invalid(
                    "terrain_memory",
                    "needs a [contact.terrain] to remember",
                ));
            }
        }
        let soils = Soils::new(&self.soils)?;
        let mut plans: Vec<WheelPlan> = Vec::with_capacity(self.wheels.len());
        for (i, w) in self.wheels.iter().enumerate() {
            let path = format!("wheels[{i}]");
            let plan = w.plan(&path, model, self, &soils)?;
            if plans.iter().any(|p| p.name == plan.name) {
                return Err(ContactError::invalid(
                    format!("{path}.name"),
                    format!("`{}` is used by another wheel", plan.name),
                ));
            }
            plans.push(plan);
        }
        Ok(plans)
    }

    /// Checks every value against `model` without reading elevation files.
    pub fn validate(&self, model: &Model) -> Result<(), ContactError> {
        self.plans(model).map(|_| ())
    }
}

/// Validates `section` against `model` and builds one [`WheelContact`] per wheel, with its
/// environment built here; elevation-map paths are resolved against `base_dir` (the scenario
/// file's directory).
pub fn build_components(
    model: &Model,
    section: &ContactSection,
    base_dir: &Path,
) -> Result<Vec<Box<dyn Component>>, ContactError> {
    Ok(build_wheel_contacts(model, section, base_dir)?
        .into_iter()
        .map(|w| Box::new(w) as Box<dyn Component>)
        .collect())
}

/// As [`build_components`] in the already built `environment` of `section`, for a run starting
/// at the configuration `q0`: wheels with `tracking = "kinematics"` start their contact
/// coordinates from the initial-contact search at `q0` ([`WheelContact::initialize`]) instead
/// of seeding them after the first step.
pub fn build_components_at(
    model: &Model,
    section: &ContactSection,
    environment: &Environment,
    q0: &DVector<f64>,
) -> Result<Vec<Box<dyn Component>>, ContactError> {
    let mut wheels = wheels_in(model, section, section.plans(model)?, environment)?;
    for w in &mut wheels {
        if w.tracking() == TrackingMethod::Kinematics {
            w.initialize(model, q0)?;
        }
    }
    Ok(wheels
        .into_iter()
        .map(|w| Box::new(w) as Box<dyn Component>)
        .collect())
}

/// As [`build_components`], with the concrete type.
pub fn build_wheel_contacts(
    model: &Model,
    section: &ContactSection,
    base_dir: &Path,
) -> Result<Vec<WheelContact>, ContactError> {
    let plans = section.plans(model)?;
    let environment = Environment::build(section, base_dir)?;
    wheels_in(model, section, plans, &environment)
}

/// The planned wheels in `environment`: every wheel shares its terrain and obstacle surfaces.
fn wheels_in(
    model: &Model,
    section: &ContactSection,
    plans: Vec<WheelPlan>,
    environment: &Environment,
) -> Result<Vec<WheelContact>, ContactError> {
    // One map for the whole section, so that the wheels roll in each other's ruts; wheels
    // take their user ids in file order.
    let memory_cell_m = section.terrain_memory.as_ref().map(|m| m.cell_m);
    let mut next_user = 0;
    plans
        .into_iter()
        .map(|p| {
            let mut w = WheelContact::new(
                p.name,
                model,
                &p.body,
                p.x_bs,
                p.surface,
                p.params.radius_m,
                p.params.width_m,
            )?;
            w.set_rest_speed(p.params.rest_speed_m_per_s);
            w.set_tracking(p.tracking);
            if let (Some(surface), Some(m)) = (&environment.terrain, p.terrain) {
                let wong_reece = m.kind() == WheelModelKind::WongReece;
                w.add_surface("terrain", Arc::clone(surface), Pose::identity(), m);
                // Only the wong-reece model reloads along C.4; rigid and hybrid ignore ruts.
                if let (Some(cell_m), true) = (memory_cell_m, wong_reece) {
                    w.set_terrain_memory("terrain", cell_m, next_user)?;
                    next_user += 1;
                }
            }
            for (o, m) in environment.obstacles.iter().zip(p.obstacles) {
                w.add_surface(o.label.clone(), Arc::clone(&o.surface), o.x_wo, m);
            }
            Ok(w)
        })
        .collect()
}
