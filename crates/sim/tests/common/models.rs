//! Small mechanisms built directly with the model builder, shared by the physics tests.

#![allow(dead_code)]

use nalgebra::{Matrix3, Unit, Vector3};
use roverdyn_integrators::{IntegratorKind, IntegratorSettings};
use roverdyn_multibody::{JointKind, JointSpec, LoopKind, LoopSpec, Model, ModelBuilder, State};
use roverdyn_sim::RunSettings;
use roverdyn_spatial::{Pose, SpatialInertia};

pub const G: f64 = 9.81;

pub fn y_axis() -> Unit<Vector3<f64>> {
    Vector3::y_axis()
}

pub fn settings(
    kind: IntegratorKind,
    duration_s: f64,
    dt_s: f64,
    sample_interval_s: f64,
) -> RunSettings {
    let mut integrator = IntegratorSettings::new(kind);
    integrator.rtol = 1e-10;
    integrator.atol = 1e-12;
    RunSettings::new(duration_s, dt_s, integrator).sampled_every(sample_interval_s)
}

/// A point mass `m` on a massless rod of length `l` hinged about world y; q = 0 hangs down.
pub fn pendulum(m: f64, l: f64, damping: f64) -> Model {
    let mut b = ModelBuilder::new();
    b.set_gravity(Vector3::new(0.0, 0.0, -G));
    let bob = b.add_body(
        "bob",
        SpatialInertia::point_mass(m, Vector3::new(0.0, 0.0, -l)),
    );
    let mut j = JointSpec::new(
        "hinge",
        JointKind::Revolute { axis: y_axis() },
        None,
        bob,
        Pose::identity(),
    );
    j.damping = damping;
    b.add_joint(j).unwrap();
    b.build().unwrap()
}

/// Two point masses on massless rods, both hinges about world y; q = 0 hangs down.
/// The second joint angle is relative to the first link.
pub fn double_pendulum(m1: f64, m2: f64, l1: f64, l2: f64) -> Model {
    let mut b = ModelBuilder::new();
    b.set_gravity(Vector3::new(0.0, 0.0, -G));
    let a = b.add_body(
        "upper",
        SpatialInertia::point_mass(m1, Vector3::new(0.0, 0.0, -l1)),
    );
    let c = b.add_body(
        "lower",
        SpatialInertia::point_mass(m2, Vector3::new(0.0, 0.0, -l2)),
    );
    b.add_joint(JointSpec::new(
        "shoulder",
        JointKind::Revolute { axis: y_axis() },
        None,
        a,
        Pose::identity(),
    ))
    .unwrap();
    let elbow = Pose::from_translation(Vector3::new(0.0, 0.0, -l1));
    b.add_joint(JointSpec::new(
        "elbow",
        JointKind::Revolute { axis: y_axis() },
        Some(a),
        c,
        elbow,
    ))
    .unwrap();
    b.build().unwrap()
}

/// One free body with principal inertia `i` (kg·m²), centre of mass at its origin.
pub fn free_body(mass: f64, i: [f64; 3], gravity: bool) -> Model {
    let g_w = if gravity {
        Vector3::new(0.0, 0.0, -G)
    } else {
        Vector3::zeros()
    };
    roverdyn_test_support::free_body("body", mass, i, g_w)
}

// Not every test binary that includes this module starts a free body.
#[allow(unused_imports)]
pub use roverdyn_test_support::free_state;

/// A uniform slender rod of mass `m` and length `l` along body −z from its origin.
fn rod_down(m: f64, l: f64) -> SpatialInertia {
    let i = m * l * l / 12.0;
    SpatialInertia::new(
        m,
        Vector3::new(0.0, 0.0, -0.5 * l),
        Matrix3::from_diagonal(&Vector3::new(i, i, 1e-6 * i)),
    )
}

/// A uniform slender rod along body +x.
fn rod_x(m: f64, l: f64) -> SpatialInertia {
    let i = m * l * l / 12.0;
    SpatialInertia::new(
        m,
        Vector3::new(0.5 * l, 0.0, 0.0),
        Matrix3::from_diagonal(&Vector3::new(1e-6 * i, i, i)),
    )
}

/// A hanging parallelogram four-bar in the x–z plane: cranks of length `a` hinged at the world
/// origin and at (d, 0, 0), joined at their lower ends by a coupler of length `d`. The coupler's
/// far end is closed onto the second crank by a revolute loop about y.
/// With crank angle θ the consistent configuration is q = (θ, −θ, θ).
pub fn parallelogram_four_bar(a: f64, d: f64) -> Model {
    let mut b = ModelBuilder::new();
    b.set_gravity(Vector3::new(0.0, 0.0, -G));
    let crank = b.add_body("crank", rod_down(1.0, a));
    let coupler = b.add_body("coupler", rod_x(2.0, d));
    let rocker = b.add_body("rocker", rod_down(1.0, a));
    let rev = || JointKind::Revolute { axis: y_axis() };
    b.add_joint(JointSpec::new(
        "j_crank",
        rev(),
        None,
        crank,
        Pose::identity(),
    ))
    .unwrap();
    b.add_joint(JointSpec::new(
        "j_coupler",
        rev(),
        Some(crank),
        coupler,
        Pose::from_translation(Vector3::new(0.0, 0.0, -a)),
    ))
    .unwrap();
    b.add_joint(JointSpec::new(
        "j_rocker",
        rev(),
        None,
        rocker,
        Pose::from_translation(Vector3::new(d, 0.0, 0.0)),
    ))
    .unwrap();
    b.add_loop(LoopSpec {
        name: "close".into(),
        body_a: coupler,
        x_af: Pose::from_translation(Vector3::new(d, 0.0, 0.0)),
        body_b: rocker,
        x_bg: Pose::from_translation(Vector3::new(0.0, 0.0, -a)),
        kind: LoopKind::Revolute { axis: y_axis() },
    })
    .unwrap();
    b.build().unwrap()
}

/// Sets joint `name`'s coordinate and rate (1-DoF joints). The model orders joints parents
/// first, which need not be the order they were added in, so tests address them by name.
pub fn set_joint(model: &Model, s: &mut State, name: &str, q: f64, v: f64) {
    let j = model.joint(model.joint_by_name(name).unwrap());
    s.q[j.q_offset] = q;
    s.v[j.v_offset] = v;
}
