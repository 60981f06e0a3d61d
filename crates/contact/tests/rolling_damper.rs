//! The damper a wong-reece wheel gives the implicit integrator (`WheelContact` with dampers
//! requested) against the slope of the wrench the component itself gives, by central
//! differences in the wheel's six velocities through the whole contact route (projection,
//! contact frame, slip, law, wrench): a second route to `−∂F_W/∂V_WB_W`.

mod common;

use common::*;
use nalgebra::{DVector, Matrix6, SymmetricEigen, Vector3};
use roverdyn_contact::{ContactSection, WheelContact, build_wheel_contacts};
use roverdyn_multibody::{self as mb, Model, Workspace};
use roverdyn_sim::MechanismView;
use roverdyn_system::{Component, ComponentStates, PortEfforts, TerrainState};
use std::path::Path;

/// The built-in Type-E's wheel on LETE sand (crates/scenario/rovers/type_e.toml).
const R: f64 = 0.1425;
const SECTION: &str = r#"
[contact.terrain]
kind = "plane"
height_m = 0.0

[[contact.wheels]]
body = "ball"
radius_m = 0.1425
width_m = 0.12
model = "wong-reece"
soil = "lete-sand"
normal_damping_n_s_per_m = 3000.0
rest_speed_m_per_s = 0.01
"#;

#[derive(serde::Deserialize)]
struct Scenario {
    contact: ContactSection,
}

fn wheel(model: &Model) -> WheelContact {
    let section = toml::from_str::<Scenario>(SECTION).unwrap().contact;
    build_wheel_contacts(model, &section, Path::new("."))
        .unwrap()
        .remove(0)
}

/// The wheel's twist `V_WB_W` and the terrain's wrench on it `F_W` (world, at the origin) at
/// velocity `v`, 9 mm deep, and, if asked, the damper it gives the implicit integrator.
fn at(model: &Model, w: &mut WheelContact, v: &DVector<f64>) -> ([f64; 6], [f64; 6], Matrix6<f64>) {
    let s = free_state(model, [0.0, 0.0, R - 0.009], [0.0; 3], [0.0; 3]);
    let mut ws = Workspace::new(model);
    mb::forward_kinematics(model, &s.q, &mut ws);
    mb::forward_velocities(model, v, &mut ws);
    let view = MechanismView {
        t: 0.0,
        model,
        q: &s.q,
        v,
        ws: &ws,
    };
    let mut discrete = vec![0.0; w.n_discrete()];
    w.initial_discrete(&mut discrete);
    let terrain = TerrainState::default();
    let states = ComponentStates {
        continuous: &[],
        discrete: &discrete,
        terrain: &terrain,
        inputs: &[],
    };
    let mut efforts = PortEfforts::new(model.nv());
    efforts.request_dampers(true);
    w.evaluate(&view, states, &mut [], &mut efforts);
    let f = w.read(&view, states).unwrap()[0].wrench_w;
    let tw = *ws.body_twist(model.body_by_name("ball").unwrap());
    let d = efforts.dampers.first().map_or(Matrix6::zeros(), |d| d.d_w);
    let six = |a: Vector3<f64>, b: Vector3<f64>| [a.x, a.y, a.z, b.x, b.y, b.z];
    (
        six(tw.angular(), tw.linear()),
        six(f.torque(), f.force()),
        d,
    )
}

/// `−∂F_W/∂V_WB_W` by central differences in the six free-joint velocities around `v`
/// (`ΔF = −S ΔV` solved for S, the twists' map from v being invertible).
fn wrench_slope(model: &Model, w: &mut WheelContact, v: &DVector<f64>, h: f64) -> Matrix6<f64> {
    let (mut dv, mut df) = (Matrix6::zeros(), Matrix6::zeros());
    for k in 0..6 {
        let (mut hi, mut lo) = (v.clone(), v.clone());
        hi[k] += h;
        lo[k] -= h;
        let ((t1, f1, _), (t0, f0, _)) = (at(model, w, &hi), at(model, w, &lo));
        for i in 0..6 {
            dv[(i, k)] = t1[i] - t0[i];
            df[(i, k)] = f1[i] - f0[i];
        }
    }
    -df * dv.try_inverse().unwrap()
}

#[test]
fn the_damper_is_the_symmetric_slope_of_the_wheels_own_wrench_while_driving_and_creeping() {
    let model = ball(6.0, R, Vector3::new(0.0, 0.0, -9.81));
    let mut w = wheel(&model);
    // Driving at Type-E's 15 % slip with a 2° side slip, and creeping inside the rest speed
    // (V = 6 mm/s, rω = 5 mm/s: braking, rest blend 0.65). Body axes are world axes here;
    // the free joint's v is [ω; v_centre]; the axle is body y.
    let cases = [
        ("driving", 0.285 / R, [0.242, 0.0085]),
        ("creeping", 0.005 / R, [0.006, 0.0]),
    ];
    for (label, spin, [vx, vy]) in cases {
        let v = DVector::from_row_slice(&[0.0, spin, 0.0, vx, vy, 0.0]);
        let (_, _, d) = at(&model, &mut w, &v);
        // Central differences at 1e-6 of the speed: truncation ~1e-12 of the slope; the
        // damper's own forward differences are good to ~1e-6 of it (wong_reece_slopes.rs).
        let slope = wrench_slope(&model, &mut w, &v, 1e-6 * 0.285);
        let sym = 0.5 * (slope + slope.transpose());
        let eigen = SymmetricEigen::new(sym).eigenvalues;
        let scale = d.abs().max();
        println!("{label}: eigenvalues of the symmetric slope {eigen:?}, |D| {scale:.3e}");
        // D is symmetric and positive semi-definite (round-off: 1e-12 of its size).
        assert!((d - d.transpose()).abs().max() < 1e-12 * scale);
        let d_eigen = SymmetricEigen::new(d).eigenvalues;
        assert!(d_eigen.min() > -1e-9 * scale, "{label}: {d_eigen:?}");
        // Where the symmetric slope is itself semi-definite the clamp removes nothing, and D
        // is that slope: 1e-4 of D bounds the difference schemes' gap.
        if eigen.min() > -1e-9 * scale {
            let gap = (d - sym).abs().max();
            assert!(gap < 1e-4 * scale, "{label}: gap {gap:.3e} of {scale:.3e}");
        } else {
            // Else the clamp only adds: D − sym is semi-definite.
            let extra = SymmetricEigen::new(d - sym).eigenvalues.min();
            assert!(extra > -1e-4 * scale, "{label}: {extra:.3e}");
        }
    }
}

#[test]
fn a_wheel_at_rest_or_in_the_air_gives_no_tangential_damper() {
    let model = ball(6.0, R, Vector3::new(0.0, 0.0, -9.81));
    let mut w = wheel(&model);
    // At rest the rest blend 3x² − 2x³ and its slope vanish: only the normal damper remains,
    // d_n on the contact point's vertical velocity (v_z of the point under the centre).
    let (_, _, d) = at(&model, &mut w, &DVector::zeros(6));
    let mut want = Matrix6::zeros();
    want[(5, 5)] = 3000.0;
    // The slopes at rest: the forward difference steps 1e-8 m/s, where the blend is 3e-12;
    // its force ~1e-9 N over the step: < 1 N·s/m, against the 3000 of the normal damper.
    assert!((d - want).abs().max() < 1.0, "{d}");
}
