//! What the statics is asked about: a mechanism standing at a configuration on its supports.

use nalgebra::{DVector, Vector3};
use roverdyn_multibody::{BodyId, JointId, Model, Workspace, forward_kinematics};

use crate::StaticsError;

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

/// A point where the ground carries the rover: a sphere wheel's contact point on a plane.
#[derive(Clone, Debug, PartialEq)]
pub struct Support {
    /// The wheel's name (the contact wheel's `name`, e.g. `wheel_rl`), used in outputs.
    pub name: String,
    /// The body the wheel is fixed in.
    pub body: BodyId,
    /// The contact point in the world at the standing configuration [m].
    pub point_w: Vector3<f64>,
    /// The wheel's centre in the body's frame [m].
    pub centre_b: Vector3<f64>,
    /// The wheel's radius [m].
    pub radius_m: f64,
    /// The plane's outward unit normal in the world.
    pub normal_w: Vector3<f64>,
    /// The wheel's contact springs, if it stands on springs (see [`crate::tipover_along_path`]);
    /// without them its load is along gravity. All supports of a rover have them or none.
    pub springs: Option<ContactSprings>,
}

impl Support {
    /// The support of a sphere wheel of radius `radius_m` standing on a plane of outward normal
    /// `normal_w`: the wheel centre minus `radius_m · n`. The centre is `centre_b` [m] in the
    /// wheel body's frame (a contact wheel's `center_m`), placed by the configuration `q`.
    pub fn sphere_on_plane(
        model: &Model,
        q: &DVector<f64>,
        name: impl Into<String>,
        body: BodyId,
        centre_b: Vector3<f64>,
        radius_m: f64,
        normal_w: Vector3<f64>,
    ) -> Self {
        let mut ws = Workspace::new(model);
        forward_kinematics(model, q, &mut ws);
        let mut support = Self {
            name: name.into(),
            body,
            point_w: Vector3::zeros(),
            centre_b,
            radius_m,
            normal_w: normal_w.normalize(),
            springs: None,
        };
        support.point_w = support.contact_point_w(&ws);
        support
    }

    /// The same support on the contact springs `springs`.
    pub fn on_springs(mut self, springs: ContactSprings) -> Self {
        self.springs = Some(springs);
        self
    }

    /// The contact point at the kinematics in `ws`: the wheel's centre less `r n`. As the wheel
    /// turns with its body the point moves round its rim.
    pub(crate) fn contact_point_w(&self, ws: &Workspace) -> Vector3<f64> {
        ws.body_pose(self.body).transform_point(&self.centre_b) - self.radius_m * self.normal_w
    }

    /// How far the wheel stands off its plane [m] (negative: into it) at the kinematics in
    /// `ws`, the plane being the one it touched at the standing configuration.
    pub(crate) fn clearance_m(&self, ws: &Workspace, standing: &Support) -> f64 {
        self.normal_w
            .dot(&(self.contact_point_w(ws) - standing.point_w))
    }
}

/// A rover standing on a plane: its model, its configuration, its wheel supports and the
/// joints held fixed for the test (drive and steer).
#[derive(Clone, Debug)]
pub struct StandingRover<'a> {
    /// The mechanism.
    pub model: &'a Model,
    /// The standing configuration (loop closures satisfied), `[nq]`.
    pub q: &'a DVector<f64>,
    /// The wheels' contact points.
    pub supports: Vec<Support>,
    /// Joints held fixed besides those the model already locks: the drive and steer joints.
    pub locked: Vec<JointId>,
}

impl StandingRover<'_> {
    /// Checks the supports, the locked joints and the configuration against the model.
    pub(crate) fn validate(&self) -> Result<(), StaticsError> {
        let model = self.model;
        if self.supports.is_empty() {
            return Err(StaticsError::NoSupports);
        }
        if self.q.len() != model.nq() {
            return Err(StaticsError::ConfigurationLength {
                got: self.q.len(),
                expected: model.nq(),
            });
        }
        for s in &self.supports {
            if s.body.0 >= model.nbodies() {
                return Err(StaticsError::UnknownBody {
                    support: s.name.clone(),
                    body: s.body.0,
                    nbodies: model.nbodies(),
                });
            }
            if !s.point_w.iter().all(|x| x.is_finite()) {
                return Err(StaticsError::NonFinitePoint {
                    support: s.name.clone(),
                    point_w: s.point_w.into(),
                });
            }
        }
        let on_springs = self.supports.iter().filter(|s| s.springs.is_some()).count();
        if on_springs != 0 && on_springs != self.supports.len() {
            return Err(StaticsError::MixedSupports {
                on_springs,
                supports: self.supports.len(),
            });
        }
        if let Some(s) = self.supports.iter().find(|s| {
            s.springs.is_some_and(|k| {
                let values = [
                    k.normal_n_per_m,
                    k.tangential_n_per_m,
                    k.friction_coefficient,
                ];
                !values.iter().all(|x| x.is_finite() && *x > 0.0)
            })
        }) {
            return Err(StaticsError::BadInput {
                what: "contact springs",
                value: s
                    .springs
                    .map(|k| {
                        vec![
                            k.normal_n_per_m,
                            k.tangential_n_per_m,
                            k.friction_coefficient,
                        ]
                    })
                    .unwrap_or_default(),
            });
        }
        if let Some(j) = self.locked.iter().find(|j| j.0 >= model.joints().len()) {
            return Err(StaticsError::UnknownJoint {
                joint: j.0,
                njoints: model.joints().len(),
            });
        }
        if total_mass(model) <= 0.0 {
            return Err(StaticsError::NoMass);
        }
        Ok(())
    }

    /// Which joints are held at the start: the model's own locks and `locked`, `[njoints]`.
    pub(crate) fn initial_locks(&self) -> Vec<bool> {
        let mut locked: Vec<bool> = self.model.joints().iter().map(|j| j.locked).collect();
        for j in &self.locked {
            locked[j.0] = true;
        }
        locked
    }
}

/// The model's total mass [kg].
pub(crate) fn total_mass(model: &Model) -> f64 {
    (0..model.nbodies())
        .map(|b| model.body_inertia(BodyId(b)).mass())
        .sum()
}
