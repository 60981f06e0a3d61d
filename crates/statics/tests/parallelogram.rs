//! A wheel on a parallelogram leg lifts, and the rocker that carries it turns to its stop: the
//! leg's hinge has no stop of its own, but the loop ties it to the rocker, so the prediction
//! must not hold it where it is (holding it would lock the rocker, and Type-D, whose legs
//! all hang on such parallelograms, would stand rigid to 50° at ψ = 120° where it tips at 38°).
//!
//! The rover, in the xz-plane of its centreline: a chassis on a rear axle (two wheels at
//! x = −a, y = ±b, centres at the wheel radius r) and a rocker on a pitch pivot P = (x_p, z_p)
//! with a stop at ±s; the rocker carries a middle wheel rigidly at L behind P, and a front
//! wheel at L ahead on a leg that an upper bar keeps parallel to the chassis (a
//! parallelogram: the leg's hinge and the loop closing it on the upper bar, neither with a
//! stop). Every part but the chassis weighs 1 g.
//!
//! Heading upslope (ψ = 180°, downhill behind), with the loads along gravity:
//! 1. The rocker shares its pivot load between its wheels by the moments about P of forces
//!    along −g at their contact points (z_p below P, ±L along x): the front's vanishes at
//!    tan θ₁ = L / z_p, and past it the front wheel lifts.
//! 2. The middle wheel alone turns the rocker front-up until it meets its stop at φ = −s
//!    relative to the chassis; the chassis pitches about the rear axle by β so that the
//!    middle wheel's centre is back at height r: with v the middle wheel's centre from the
//!    rear axle in the chassis frame (at φ), tan β = v_z / v_x.
//! 3. The rover, rigid in that shape, tips over the rear axle: tan θ_tip = w_x / w_z with w
//!    the centre of mass from the rear contact line in the world.

use nalgebra::{DVector, Matrix3, Unit, Vector3};
use roverdyn_multibody::{
    JointKind, JointSpec, JointStop, LoopKind, LoopSpec, Model, ModelBuilder,
};
use roverdyn_spatial::{Pose, SpatialInertia};
use roverdyn_statics::{StandingRover, Support, tipover};

const A: f64 = 0.5;
const B: f64 = 0.4;
const R: f64 = 0.1;
const PIVOT: [f64; 2] = [0.3, 0.3];
const L: f64 = 0.25;
/// The upper bar's pivot above the lower one's [m].
const BAR_GAP: f64 = 0.05;
const STOP_RAD: f64 = 15.0 * std::f64::consts::PI / 180.0;
const CHASSIS_KG: f64 = 100.0;
const CHASSIS_COM: [f64; 2] = [0.1, 0.4];
const PART_KG: f64 = 1e-3;

/// The seven 1 g parts move the centre of mass by at most 7e-3 kg / 100 kg times 0.7 m (their
/// farthest from it) = 5e-5 m against a 0.4 m height, 1.2e-4 rad; the statics itself is
/// exact to 1e-9 rad. Holding the hinge would be off by 0.087 rad.
const ANGLE_TOL_RAD: f64 = 3e-4;

fn inertia(mass: f64, com: Vector3<f64>) -> SpatialInertia {
    SpatialInertia::new(mass, com, Matrix3::from_diagonal_element(0.1 * mass))
}

fn pitch() -> JointKind {
    JointKind::Revolute {
        axis: Unit::new_normalize(Vector3::y()),
    }
}

fn at(x: f64, z: f64) -> Pose {
    Pose::from_translation(Vector3::new(x, 0.0, z))
}

struct Rig {
    model: Model,
    q: DVector<f64>,
    supports: Vec<Support>,
}

fn rocker_rover() -> Rig {
    let mut b = ModelBuilder::new();
    b.set_gravity(Vector3::new(0.0, 0.0, -9.81));
    let com = Vector3::new(CHASSIS_COM[0], 0.0, CHASSIS_COM[1]);
    let chassis = b.add_body("chassis", inertia(CHASSIS_KG, com));
    let free = JointSpec::new("float", JointKind::Free, None, chassis, Pose::identity());
    b.add_joint(free).unwrap();
    let part =
        |b: &mut ModelBuilder, name: &str| b.add_body(name, inertia(PART_KG, Vector3::zeros()));
    let [xp, zp] = PIVOT;
    let rocker = part(&mut b, "rocker");
    let mut pivot = JointSpec::new("pivot", pitch(), Some(chassis), rocker, at(xp, zp));
    pivot.stop = Some(JointStop {
        lower: -STOP_RAD,
        upper: STOP_RAD,
        stiffness: 1e4,
        damping: 10.0,
    });
    b.add_joint(pivot).unwrap();
    let upper = part(&mut b, "upper_bar");
    let upper_pivot = at(xp, zp + BAR_GAP);
    b.add_joint(JointSpec::new(
        "pivot_upper",
        pitch(),
        Some(chassis),
        upper,
        upper_pivot,
    ))
    .unwrap();
    let leg = part(&mut b, "leg");
    b.add_joint(JointSpec::new(
        "hinge",
        pitch(),
        Some(rocker),
        leg,
        at(L, 0.0),
    ))
    .unwrap();
    b.add_loop(LoopSpec {
        name: "close".into(),
        body_a: leg,
        x_af: at(0.0, BAR_GAP),
        body_b: upper,
        x_bg: at(L, 0.0),
        kind: LoopKind::Revolute {
            axis: Unit::new_normalize(Vector3::y()),
        },
    })
    .unwrap();
    let wheels = [
        ("front", leg, at(0.0, R - zp)),
        ("middle", rocker, at(-L, R - zp)),
        (
            "rear_l",
            chassis,
            Pose::from_translation(Vector3::new(-A, B, R)),
        ),
        (
            "rear_r",
            chassis,
            Pose::from_translation(Vector3::new(-A, -B, R)),
        ),
    ];
    for (name, parent, x_pj) in wheels {
        let wheel = part(&mut b, name);
        let mut spin = JointSpec::new(format!("spin_{name}"), pitch(), Some(parent), wheel, x_pj);
        spin.locked = true;
        b.add_joint(spin).unwrap();
    }
    let model = b.build().unwrap();
    let q = model.neutral_configuration();
    let supports = wheels
        .iter()
        .map(|(name, _, _)| {
            let body = model.body_by_name(name).unwrap();
            Support::sphere_on_plane(&model, &q, *name, body, Vector3::zeros(), R, Vector3::z())
        })
        .collect();
    Rig { model, q, supports }
}

/// Step 1: the slope at which the front wheel lifts [rad].
fn front_liftoff_by_hand() -> f64 {
    (L / PIVOT[1]).atan()
}

/// Steps 2 and 3: the chassis pitch at the stop and the tip-over angle over the rear axle [rad].
fn stopped_tipover_by_hand() -> (f64, f64) {
    let [xp, zp] = PIVOT;
    let phi = -STOP_RAD;
    // The middle wheel's centre from the pivot, the rocker turned by φ about y.
    let mx = -L * phi.cos() + (R - zp) * phi.sin();
    let mz = L * phi.sin() + (R - zp) * phi.cos();
    let (vx, vz) = (xp + mx + A, zp + mz - R);
    let beta = (vz / vx).atan();
    let (dx, dz) = (CHASSIS_COM[0] + A, CHASSIS_COM[1] - R);
    let wx = dx * beta.cos() + dz * beta.sin();
    let wz = R - dx * beta.sin() + dz * beta.cos();
    (beta, (wx / wz).atan())
}

#[test]
fn a_lifted_wheel_on_a_parallelogram_leg_lets_its_rocker_turn_to_its_stop() {
    let rig = rocker_rover();
    let rover = StandingRover {
        model: &rig.model,
        q: &rig.q,
        supports: rig.supports.clone(),
        locked: Vec::new(),
    };
    let p = tipover(&rover, std::f64::consts::PI).unwrap();
    let first = &p.liftoffs[0];
    assert_eq!(first.names, ["front"]);
    let lift = front_liftoff_by_hand();
    assert!(
        (first.slope_rad - lift).abs() < ANGLE_TOL_RAD,
        "front lifts at {} rad, by hand {lift} rad",
        first.slope_rad
    );
    assert!(
        first.held_joints.is_empty(),
        "nothing hangs free: {:?}",
        first.held_joints
    );
    let joint = |n: &str| p.joints_at_tipover.iter().find(|j| j.0 == n).unwrap().1;
    // Held at its stop exactly; the parallelogram keeps the leg parallel to the chassis.
    assert_eq!(joint("pivot"), -STOP_RAD);
    assert!(
        (joint("hinge") - STOP_RAD).abs() < 1e-9,
        "{}",
        joint("hinge")
    );
    let (beta, tip) = stopped_tipover_by_hand();
    assert!(beta.abs() > 0.05, "the chassis pitches: {beta} rad");
    assert!(
        (p.tipover_rad - tip).abs() < ANGLE_TOL_RAD,
        "tips at {} rad, by hand {tip} rad (rigid in the standing shape: {} rad)",
        p.tipover_rad,
        ((CHASSIS_COM[0] + A) / CHASSIS_COM[1]).atan()
    );
}
