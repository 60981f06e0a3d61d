//! Units and conventions of the file format: degrees to radians, roll-pitch-yaw, inertia
//! entries, free-joint initial state, defaults.

use approx::assert_relative_eq;
use nalgebra::{Matrix3, Vector3};
use roverdyn_integrators::IntegratorKind;
use roverdyn_multibody::JointKind;
use roverdyn_scenario::{InitialJointState, ScenarioSpec, SimSettings, parse_spec};

fn spec(bodies_and_joints: &str, simulation: &str) -> ScenarioSpec {
    let text = format!("version = 1\n[simulation]\n{simulation}\n{bodies_and_joints}");
    parse_spec("t.toml", &text).unwrap_or_else(|e| panic!("{e}"))
}

const RK4: &str = "duration_s = 1\ndt_s = 0.01\nintegrator = \"rk4\"";

#[test]
fn rpy_is_fixed_axis_roll_pitch_yaw() {
    let s = spec(
        "[[bodies]]\nname = \"b\"\nmass_kg = 1\ninertia_kg_m2 = [1, 1, 1]\n\
         [[joints]]\nname = \"j\"\ntype = \"fixed\"\nparent = \"world\"\nchild = \"b\"\n\
         xyz_m = [1, 2, 3]\nrpy_deg = [90, 0, 90]\n",
        RK4,
    );
    let x = s.joints[0].spec.x_pj;
    assert_eq!(x.translation, Vector3::new(1.0, 2.0, 3.0));
    // R = Rz(90°) Rx(90°): x → y, y → z (Rx) → z, z → −y (Rx) → x.
    let r = x.rotation;
    assert_relative_eq!(r * Vector3::x(), Vector3::y(), epsilon = 1e-15);
    assert_relative_eq!(r * Vector3::y(), Vector3::z(), epsilon = 1e-15);
    assert_relative_eq!(r * Vector3::z(), Vector3::x(), epsilon = 1e-15);
}

#[test]
fn inertia_products_are_tensor_entries() {
    let s = spec(
        "[[bodies]]\nname = \"b\"\nmass_kg = 2\ncom_m = [0.1, 0, 0]\ninertia_kg_m2 = [1, 2, 3, 0.1, 0.2, 0.3]\n\
         [[joints]]\nname = \"j\"\ntype = \"free\"\nparent = \"world\"\nchild = \"b\"\n",
        RK4,
    );
    let i = s.bodies[0].inertia;
    assert_eq!(i.mass(), 2.0);
    assert_relative_eq!(i.com(), Vector3::new(0.1, 0.0, 0.0), epsilon = 1e-15);
    let expected = Matrix3::new(1.0, 0.1, 0.2, 0.1, 2.0, 0.3, 0.2, 0.3, 3.0);
    assert_relative_eq!(i.inertia_com(), expected, epsilon = 1e-14);
}

#[test]
fn revolute_and_prismatic_units() {
    let s = spec(
        "[[bodies]]\nname = \"a\"\nmass_kg = 1\ninertia_kg_m2 = [1, 1, 1]\n\
         [[bodies]]\nname = \"b\"\nmass_kg = 1\ninertia_kg_m2 = [1, 1, 1]\n\
         [[joints]]\nname = \"r\"\ntype = \"revolute\"\nparent = \"world\"\nchild = \"a\"\naxis = [0, 0, 2]\n\
         q0_deg = 90\nv0_rad_per_s = 1.5\ndamping_n_m_s_per_rad = 0.3\n\
         stop = { lower_deg = -45, upper_rad = 1.0, stiffness_n_m_per_rad = 100, damping_n_m_s_per_rad = 2 }\n\
         [[joints]]\nname = \"p\"\ntype = \"prismatic\"\nparent = \"a\"\nchild = \"b\"\naxis = [1, 0, 0]\n\
         q0_m = 0.2\nv0_m_per_s = -0.1\ndamping_n_s_per_m = 4\nlocked = false\n",
        RK4,
    );
    let r = &s.joints[0];
    match r.spec.kind {
        JointKind::Revolute { axis } => assert_eq!(axis.into_inner(), Vector3::z()),
        k => panic!("{k:?}"),
    }
    assert_eq!(
        r.initial,
        InitialJointState::Scalar {
            q: std::f64::consts::FRAC_PI_2,
            v: 1.5
        }
    );
    assert_eq!(r.spec.damping, 0.3);
    let stop = r.spec.stop.unwrap();
    assert_relative_eq!(stop.lower, -std::f64::consts::FRAC_PI_4, epsilon = 1e-15);
    assert_eq!(
        (stop.upper, stop.stiffness, stop.damping),
        (1.0, 100.0, 2.0)
    );
    let p = &s.joints[1];
    assert!(matches!(p.spec.kind, JointKind::Prismatic { .. }));
    assert_eq!(p.initial, InitialJointState::Scalar { q: 0.2, v: -0.1 });
    assert_eq!((p.spec.damping, p.spec.locked), (4.0, false));
    assert_eq!(p.spec.parent, Some(roverdyn_multibody::BodyId(0)));
}

/// The file gives the free body's origin velocity in the joint (here world) frame; the state
/// holds it in the body frame: with the body yawed by 90°, world x is body −y.
#[test]
fn free_joint_initial_twist_is_in_the_body_frame() {
    let s = spec(
        "[[bodies]]\nname = \"b\"\nmass_kg = 1\ninertia_kg_m2 = [1, 1, 1]\n\
         [[joints]]\nname = \"f\"\ntype = \"free\"\nparent = \"world\"\nchild = \"b\"\n\
         p0_m = [1, 2, 3]\nrpy0_deg = [0, 0, 90]\nomega0_rad_per_s = [0.1, 0.2, 0.3]\nvel0_m_per_s = [1, 0, 0]\n",
        RK4,
    );
    let InitialJointState::Free { x_jc, twist } = s.joints[0].initial else {
        panic!()
    };
    assert_eq!(x_jc.translation, Vector3::new(1.0, 2.0, 3.0));
    assert_relative_eq!(twist.angular(), Vector3::new(0.1, 0.2, 0.3));
    assert_relative_eq!(
        twist.linear(),
        Vector3::new(0.0, -1.0, 0.0),
        epsilon = 1e-15
    );
    let built = s.build().unwrap();
    let q = &built.initial_state.q;
    let half = std::f64::consts::FRAC_PI_4;
    assert_relative_eq!(
        q.as_slice(),
        &[1.0, 2.0, 3.0, half.cos(), 0.0, 0.0, half.sin()][..],
        epsilon = 1e-15
    );
    assert_relative_eq!(
        built.initial_state.v.as_slice(),
        &[0.1, 0.2, 0.3, 0.0, -1.0, 0.0][..],
        epsilon = 1e-15
    );
}

#[test]
fn defaults_and_integrator_settings() {
    let body = "[[bodies]]\nname = \"b\"\nmass_kg = 1\ninertia_kg_m2 = [1, 1, 1]\n\
                [[joints]]\nname = \"f\"\ntype = \"free\"\nparent = \"world\"\nchild = \"b\"\n";
    let s = spec(body, RK4);
    assert_eq!(s.gravity, Vector3::new(0.0, 0.0, -9.81));
    assert_eq!(s.settings.sample_interval_s, 0.01);
    assert_eq!(s.settings.steps_per_sample(), Some(1));
    let s = spec(
        &format!("{body}\n[output]\nsample_interval_s = 0.05\n"),
        "duration_s = 2\ndt_s = 0.01\nintegrator = \"dopri5\"\nrtol = 1e-8",
    );
    assert_eq!(
        s.settings,
        SimSettings {
            duration_s: 2.0,
            dt_s: 0.01,
            integrator: IntegratorKind::Dopri5,
            rtol: 1e-8,
            atol: SimSettings::DEFAULT_ATOL,
            sample_interval_s: 0.05,
            max_relative_energy_residual: SimSettings::DEFAULT_MAX_RELATIVE_ENERGY_RESIDUAL,
        }
    );
    let i = s.settings.integrator_settings();
    assert_eq!(
        (i.kind, i.rtol, i.atol),
        (IntegratorKind::Dopri5, 1e-8, SimSettings::DEFAULT_ATOL)
    );
}
