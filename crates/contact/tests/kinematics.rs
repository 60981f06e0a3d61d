//! The contact kinematics are consistent with the geometry: the penetration rate the
//! interaction model receives is the time derivative of the penetration found by projection
//! (checked by central differences along the motion), which is what makes the spring energy
//! ½ kn z² and its power kn z ż agree in the audit.

mod common;

use common::*;
use nalgebra::{DVector, Vector3};
use roverdyn_geometry::shapes::EnvironmentSurface;
use roverdyn_geometry::terrain::InclinedPlane;
use roverdyn_multibody::{self as mb, Workspace};
use roverdyn_sim::MechanismView;
use roverdyn_spatial::Pose;

fn penetration_and_rate(
    model: &roverdyn_multibody::Model,
    wheel: &roverdyn_contact::WheelContact,
    q: &DVector<f64>,
    v: &DVector<f64>,
) -> (f64, f64) {
    let mut ws = Workspace::new(model);
    mb::forward_kinematics(model, q, &mut ws);
    mb::forward_velocities(model, v, &mut ws);
    let view = MechanismView {
        t: 0.0,
        model,
        q,
        v,
        ws: &ws,
    };
    let r = wheel.read_fresh(&view, &[0.0, 0.0]).unwrap();
    (
        r[0].kinematics.penetration_m,
        r[0].kinematics.penetration_rate_m_per_s,
    )
}

#[test]
fn penetration_rate_is_the_derivative_of_the_projected_penetration() {
    let r = 0.2;
    let model = ball(10.0, r, Vector3::new(0.0, 0.0, -G));
    let mut wheel = sphere_wheel(&model, "ball", r);
    let slope = EnvironmentSurface::InclinedPlane(InclinedPlane {
        slope_rad: 0.3,
        downhill_azimuth_rad: 0.4,
        height_m: 0.0,
    });
    wheel.add_surface(
        "terrain",
        slope,
        Pose::identity(),
        rigid(1e5, 0.0, 1e5, 0.0, 1.0),
    );
    // A tumbling, translating ball slightly overlapping the slope.
    let s = free_state(
        &model,
        [0.1, -0.2, 0.17],
        [3.0, 11.0, -2.0],
        [0.7, -0.4, 0.3],
    );
    let mut dq = DVector::zeros(model.nv());
    mb::config_rate(&model, &s.q, &s.v, &mut dq);
    let h = 1e-6;
    let step = |sign: f64| {
        let mut q = s.q.clone();
        mb::retract(&model, &s.q, &(dq.clone() * (sign * h)), &mut q);
        penetration_and_rate(&model, &wheel, &q, &s.v).0
    };
    let (_, rate) = penetration_and_rate(&model, &wheel, &s.q, &s.v);
    let fd = (step(1.0) - step(-1.0)) / (2.0 * h);
    // Central differences: truncation O(h²·z⃛) ~ 1e-12 m/s, round-off ~ 1e-16 m / 1e-6 s = 1e-10.
    assert!(
        (fd - rate).abs() < 1e-8,
        "finite difference {fd}, rate {rate}"
    );
}

/// Obstacles use relative poses and adjoints (seed B.18-B.19): an ellipsoid with semi-axes
/// (a, b, c) turned 90° about z is the ellipsoid (b, a, c), so a ball pressed against either
/// gets the same penetration, normal force and wrench.
#[test]
fn a_rotated_obstacle_acts_like_the_equivalent_unrotated_one() {
    use roverdyn_geometry::obstacle::Superellipsoid;
    let r = 0.2;
    let model = ball(10.0, r, Vector3::new(0.0, 0.0, -G));
    let rock = |axes: [f64; 3], yaw: f64| {
        let mut w = sphere_wheel(&model, "ball", r);
        let x_wo = Pose::new(
            nalgebra::Rotation3::from_euler_angles(0.0, 0.0, yaw),
            Vector3::new(0.5, 0.1, 0.0),
        );
        w.add_surface(
            "rock",
            EnvironmentSurface::Obstacle(Superellipsoid::ellipsoid(axes).unwrap()),
            x_wo,
            rigid(1e5, 300.0, 1e5, 0.0, 0.5),
        );
        w
    };
    let turned = rock([0.3, 0.15, 0.2], std::f64::consts::FRAC_PI_2);
    let plain = rock([0.15, 0.3, 0.2], 0.0);
    // Ball approaching the rock's -x side, overlapping by a few mm, tumbling.
    let s = free_state(
        &model,
        [0.16, 0.12, 0.05],
        [1.0, 2.0, -3.0],
        [0.4, 0.1, -0.2],
    );
    let mut ws = Workspace::new(&model);
    mb::forward_kinematics(&model, &s.q, &mut ws);
    mb::forward_velocities(&model, &s.v, &mut ws);
    let view = MechanismView {
        t: 0.0,
        model: &model,
        q: &s.q,
        v: &s.v,
        ws: &ws,
    };
    let (a, b) = (
        turned.read_fresh(&view, &[0.0, 0.0]).unwrap()[0],
        plain.read_fresh(&view, &[0.0, 0.0]).unwrap()[0],
    );
    assert!(a.in_contact && b.in_contact);
    // Both are Newton solutions to 1e-12 m of the same geometry in different frames.
    assert!((a.kinematics.penetration_m - b.kinematics.penetration_m).abs() < 1e-10);
    assert!((a.wrench_w.0 - b.wrench_w.0).norm() < 1e-6);
}
