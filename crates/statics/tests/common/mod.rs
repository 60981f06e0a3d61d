//! Mechanisms the statics tests stand on a plane: a rigid vehicle on locked wheels, and a
//! Type-E-like triple-bogie rover.

#![allow(dead_code)] // each test file uses its own part of these builders

use nalgebra::{DVector, Matrix3, Unit, Vector3};
use roverdyn_multibody::{
    BodyId, JointId, JointKind, JointSpec, LoopKind, LoopSpec, Model, ModelBuilder,
};
use roverdyn_spatial::{Pose, SpatialInertia};
use roverdyn_statics::{ContactSprings, StandingRover, Support};

/// Standard gravity [m/s²].
pub const G: f64 = 9.81;

/// A built mechanism with its standing configuration, supports and drive/steer joints.
pub struct Rig {
    pub model: Model,
    pub q: DVector<f64>,
    pub supports: Vec<Support>,
    pub locked: Vec<JointId>,
}

impl Rig {
    pub fn rover(&self) -> StandingRover<'_> {
        StandingRover {
            model: &self.model,
            q: &self.q,
            supports: self.supports.clone(),
            locked: self.locked.clone(),
        }
    }
}

/// `rig` with every support on the contact springs `springs`.
pub fn with_springs(mut rig: Rig, springs: ContactSprings) -> Rig {
    rig.supports = rig
        .supports
        .into_iter()
        .map(|s| s.on_springs(springs))
        .collect();
    rig
}

fn box_inertia(mass: f64, com: Vector3<f64>) -> SpatialInertia {
    SpatialInertia::new(mass, com, Matrix3::from_diagonal_element(0.1 * mass))
}

fn revolute(axis: Vector3<f64>) -> JointKind {
    JointKind::Revolute {
        axis: Unit::new_normalize(axis),
    }
}

/// A rigid chassis of `chassis_kg` with its centre of mass at `com_m` (chassis frame = world at
/// the start, on the ground), on a free joint, with a wheel of `wheel_kg` and radius `radius_m`
/// at each ground point `corners_m` (its centre `radius_m` above), on a spin joint about y that
/// is listed as locked.
pub fn rigid_vehicle(
    chassis_kg: f64,
    com_m: Vector3<f64>,
    corners_m: &[(&str, [f64; 2])],
    wheel_kg: f64,
    radius_m: f64,
) -> Rig {
    let mut b = ModelBuilder::new();
    b.set_gravity(Vector3::new(0.0, 0.0, -G));
    let chassis = b.add_body("chassis", box_inertia(chassis_kg, com_m));
    b.add_joint(JointSpec::new(
        "float",
        JointKind::Free,
        None,
        chassis,
        Pose::identity(),
    ))
    .unwrap();
    let mut spins = Vec::new();
    for (name, [x, y]) in corners_m {
        let wheel = b.add_body(*name, box_inertia(wheel_kg, Vector3::zeros()));
        let at = Pose::from_translation(Vector3::new(*x, *y, radius_m));
        let spin = JointSpec::new(
            format!("spin_{name}"),
            revolute(Vector3::y()),
            Some(chassis),
            wheel,
            at,
        );
        spins.push(b.add_joint(spin).unwrap());
    }
    let names: Vec<&str> = corners_m.iter().map(|c| c.0).collect();
    finish(b, &spins, &names, radius_m)
}

/// The built model's neutral configuration, the drive and steer joints mapped to model ids,
/// and a sphere-wheel support under each wheel body of `wheels`, in that order (named as the
/// body).
fn finish(b: ModelBuilder, drive_and_steer: &[JointId], wheels: &[&str], radius_m: f64) -> Rig {
    let model = b.build().unwrap();
    let q = model.neutral_configuration();
    let locked = drive_and_steer
        .iter()
        .map(|&j| model.joint_from_builder(j).unwrap())
        .collect();
    let supports = wheels
        .iter()
        .map(|&name| {
            let body = model.body_by_name(name).unwrap();
            Support::sphere_on_plane(
                &model,
                &q,
                name,
                body,
                Vector3::zeros(),
                radius_m,
                Vector3::z(),
            )
        })
        .collect();
    Rig {
        model,
        q,
        supports,
        locked,
    }
}

/// The whole rover's centre of mass at its standing configuration [m].
pub fn centre_of_mass(rig: &Rig) -> Vector3<f64> {
    let mut ws = roverdyn_multibody::Workspace::new(&rig.model);
    roverdyn_multibody::forward_kinematics(&rig.model, &rig.q, &mut ws);
    let (mut m, mut c) = (0.0, Vector3::zeros());
    for b in (0..rig.model.nbodies()).map(BodyId) {
        let i = rig.model.body_inertia(b);
        m += i.mass();
        c += ws.body_pose(b).transform_point(&i.com()) * i.mass();
    }
    c / m
}

/// The model's total mass [kg].
pub fn total_mass(rig: &Rig) -> f64 {
    (0..rig.model.nbodies())
        .map(|b| rig.model.body_inertia(BodyId(b)).mass())
        .sum()
}

/// Type-E's layout and masses (crates/scenario/rovers/type_e.toml's header): chassis 234 kg
/// with its CoM 0.6579 m up; side bogies on pitch pivots at (0.325, ±0.6, 0.25) with wheels
/// ±0.325 m fore and aft of them; a rear bogie on a roll pivot at (−0.65, 0, 0.25) with wheels
/// ±0.6 m to the sides; wheel centres 0.1075 m below the pivots (radius 0.1425 m); 8 kg per
/// bogie (CoM 0.05375 m below its pivot), 6 kg per wheel, 1.5 kg per steering bracket (CoM
/// 0.06 m above the wheel centre) on the four corner wheels. Whole rover: 300 kg, CoM 0.55 m.
pub const TYPE_E_RADIUS_M: f64 = 0.1425;

/// How the rear bogie hangs on the chassis.
#[derive(Clone, Copy, PartialEq)]
pub enum RearPivot {
    /// A revolute joint about x (as in the built-in rover).
    Joint,
    /// A free joint closed on the chassis by a revolute loop about x: the same mechanism
    /// through the loop-closure path.
    Loop,
}

pub fn type_e(rear: RearPivot) -> Rig {
    type_e_with_chassis_com(rear, 0.6579)
}

/// Type-E with the whole rover's CoM `com_height_m` above the ground, moved by the chassis's
/// CoM alone (the file header's rule: rover CoM = (234 z + 11.055 kg m) / 300 kg).
pub fn type_e_with_com_height(rear: RearPivot, com_height_m: f64) -> Rig {
    type_e_with_chassis_com(rear, (300.0 * com_height_m - 11.055) / 234.0)
}

/// Type-E with the chassis's CoM `chassis_z` [m] above its frame on the ground.
fn type_e_with_chassis_com(rear: RearPivot, chassis_z: f64) -> Rig {
    let mut b = ModelBuilder::new();
    b.set_gravity(Vector3::new(0.0, 0.0, -G));
    let chassis = b.add_body(
        "chassis",
        box_inertia(234.0, Vector3::new(0.0, 0.0, chassis_z)),
    );
    b.add_joint(JointSpec::new(
        "float",
        JointKind::Free,
        None,
        chassis,
        Pose::identity(),
    ))
    .unwrap();
    let bogie_com = Vector3::new(0.0, 0.0, -0.05375);
    let mut drive_and_steer = Vec::new();
    let bogie = |b: &mut ModelBuilder, name: &str, at: [f64; 3], axis: Vector3<f64>| {
        let body = b.add_body(name, box_inertia(8.0, bogie_com));
        let x_pj = Pose::from_translation(Vector3::from(at));
        b.add_joint(JointSpec::new(
            format!("pivot_{name}"),
            revolute(axis),
            Some(chassis),
            body,
            x_pj,
        ))
        .unwrap();
        body
    };
    let bogie_l = bogie(&mut b, "l", [0.325, 0.6, 0.25], Vector3::y());
    let bogie_r = bogie(&mut b, "r", [0.325, -0.6, 0.25], Vector3::y());
    let bogie_rear = match rear {
        RearPivot::Joint => bogie(&mut b, "rear", [-0.65, 0.0, 0.25], Vector3::x()),
        RearPivot::Loop => {
            let body = b.add_body("rear", box_inertia(8.0, bogie_com));
            let x_pj = Pose::from_translation(Vector3::new(-0.65, 0.0, 0.25));
            b.add_joint(JointSpec::new(
                "float_rear",
                JointKind::Free,
                None,
                body,
                x_pj,
            ))
            .unwrap();
            b.add_loop(LoopSpec {
                name: "pivot_rear".into(),
                body_a: chassis,
                x_af: x_pj,
                body_b: body,
                x_bg: Pose::identity(),
                kind: LoopKind::Revolute {
                    axis: Unit::new_normalize(Vector3::x()),
                },
            })
            .unwrap();
            body
        }
    };
    let wheels = [
        ("wheel_fl", bogie_l, [0.325, 0.0], true),
        ("wheel_ml", bogie_l, [-0.325, 0.0], false),
        ("wheel_fr", bogie_r, [0.325, 0.0], true),
        ("wheel_mr", bogie_r, [-0.325, 0.0], false),
        ("wheel_rl", bogie_rear, [0.0, 0.6], true),
        ("wheel_rr", bogie_rear, [0.0, -0.6], true),
    ];
    for (name, parent, [x, y], steered) in wheels {
        let centre = Pose::from_translation(Vector3::new(x, y, -0.1075));
        let (carrier, at) = if steered {
            let bracket = b.add_body(
                format!("bracket_{name}"),
                box_inertia(1.5, Vector3::new(0.0, 0.0, 0.06)),
            );
            let steer = JointSpec::new(
                format!("steer_{name}"),
                revolute(Vector3::z()),
                Some(parent),
                bracket,
                centre,
            );
            drive_and_steer.push(b.add_joint(steer).unwrap());
            (bracket, Pose::identity())
        } else {
            (parent, centre)
        };
        let wheel = b.add_body(name, box_inertia(6.0, Vector3::zeros()));
        let spin = JointSpec::new(
            format!("spin_{name}"),
            revolute(Vector3::y()),
            Some(carrier),
            wheel,
            at,
        );
        drive_and_steer.push(b.add_joint(spin).unwrap());
    }
    let names = wheels.map(|w| w.0);
    finish(b, &drive_and_steer, &names, TYPE_E_RADIUS_M)
}
