//! The locomotion servos' joint dampers for the implicit integrator (`PortEfforts::
//! joint_dampers` when dampers are requested) against the slope of their own efforts in the
//! joint rates, by central differences: `kv` at a drive, `kd` at a steer joint, and nothing
//! where the servo saturates.

mod common;

use common::{GAINS, WHEELS, scenario};
use nalgebra::DVector;
use roverdyn_multibody::{Workspace, forward_kinematics, forward_velocities};
use roverdyn_sim::MechanismView;
use roverdyn_system::{ComponentStates, PortEfforts, TerrainState};

/// The test rover under an Ackermann command of `speed_m_per_s` on a 5 km radius.
fn rover(speed_m_per_s: f64) -> roverdyn_scenario::Scenario {
    scenario(
        1.0,
        &format!(
            "[locomotion]\nchassis = \"chassis\"\nmode = \"ackermann\"\n\
             speed_m_per_s = {speed_m_per_s}\nyaw_rate_rad_per_s = {}\n{GAINS}{WHEELS}",
            speed_m_per_s / 5.0
        ),
    )
    .unwrap()
}

/// The locomotion's efforts and joint dampers at joint rates `v` (the initial configuration).
fn efforts(v: &DVector<f64>, speed_m_per_s: f64) -> (DVector<f64>, DVector<f64>) {
    let s = rover(speed_m_per_s);
    let mut components = s.components().unwrap();
    let loco = components
        .iter_mut()
        .find(|c| c.name() == "locomotion")
        .unwrap();
    let mut ws = Workspace::new(&s.model);
    let q = &s.initial_state.q;
    forward_kinematics(&s.model, q, &mut ws);
    forward_velocities(&s.model, v, &mut ws);
    let view = MechanismView {
        t: 0.0,
        model: &s.model,
        q,
        v,
        ws: &ws,
    };
    let mut discrete = vec![0.0; loco.n_discrete()];
    loco.initial_discrete(&mut discrete);
    let terrain = TerrainState::default();
    let states = ComponentStates {
        continuous: &[],
        discrete: &discrete,
        terrain: &terrain,
        inputs: &[],
    };
    let mut out = PortEfforts::new(s.model.nv());
    out.request_dampers(true);
    loco.evaluate(&view, states, &mut [], &mut out);
    (out.tau, out.joint_dampers)
}

#[test]
fn the_joint_dampers_are_the_servos_slopes_and_vanish_where_they_saturate() {
    let nv = rover(0.0).model.nv();
    let v = DVector::from_fn(nv, |k, _| 0.01 * (k as f64 + 1.0).sin());
    // The efforts are linear in the rates below saturation: a central difference is exact to
    // round-off (τ ~ 10 N·m known to 1e-14 over h = 1e-6 rad/s: 1e-8 N·m·s/rad).
    let h = 1e-6;
    // 0.05 m/s: the drives' kv ω* = 50 × 0.35 = 17.5 N·m and the steers' kp δ* ≤ 200 × 0.13
    // stay below their limits (60, 50 N·m); at 50 m/s every drive is on its limit.
    for (label, speed) in [("driving", 0.05), ("saturated", 50.0)] {
        let (_, dampers) = efforts(&v, speed);
        let mut steps = 0;
        for k in 0..nv {
            let (mut hi, mut lo) = (v.clone(), v.clone());
            hi[k] += h;
            lo[k] -= h;
            let slope = -(efforts(&hi, speed).0[k] - efforts(&lo, speed).0[k]) / (2.0 * h);
            assert!(
                (slope - dampers[k]).abs() < 1e-6,
                "{label}, dof {k}: slope {slope}, damper {}",
                dampers[k]
            );
            steps += usize::from(dampers[k] > 0.0);
        }
        // Six drives at kv and four steers at kd; saturated, only the steers.
        let want = if speed < 1.0 { 10 } else { 4 };
        assert_eq!(steps, want, "{label}: {dampers}");
    }
}
