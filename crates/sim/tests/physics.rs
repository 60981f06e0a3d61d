//! The simulator against closed-form mechanics: each test runs the full loop (`simulate`) and
//! compares with a reference derived independently of the multibody algorithms.

mod common;

use common::models::*;
use common::*;
use nalgebra::{Matrix3, Quaternion, UnitQuaternion, Vector3};
use roverdyn_integrators::IntegratorKind;
use roverdyn_multibody::State;
use roverdyn_sim::{RunStatus, TimeSeries, simulate};

fn col(series: &TimeSeries, name: &str) -> Vec<f64> {
    series
        .column(name)
        .unwrap_or_else(|| panic!("no column {name}"))
}

/// Times at which `y` crosses zero downwards (+ to −), by linear interpolation between samples.
fn down_crossings(t: &[f64], y: &[f64]) -> Vec<f64> {
    (1..y.len())
        .filter(|&k| y[k - 1] > 0.0 && y[k] <= 0.0)
        .map(|k| t[k - 1] + (t[k] - t[k - 1]) * y[k - 1] / (y[k - 1] - y[k]))
        .collect()
}

#[test]
fn large_amplitude_pendulum_period_matches_elliptic_integral() {
    let (l, theta0) = (1.0, 2.0); // 115°: far outside the small-angle regime (T/T₀ − 1 ≈ 32 %)
    let model = pendulum(1.0, l, 0.0);
    let mut s = State::neutral(&model);
    s.q[0] = theta0;
    let expected = pendulum_period(l, G, theta0);
    let dt = 1e-3;
    let out = simulate(
        &model,
        &s,
        &settings(IntegratorKind::Rk4, 2.2 * expected, dt, dt),
        &mut |_| {},
    )
    .unwrap();
    assert_eq!(out.summary.status, RunStatus::Completed);
    let t = col(&out.series, "t");
    let crossings = down_crossings(&t, &col(&out.series, "hinge.v"));
    assert!(crossings.len() >= 2, "pendulum must swing twice");
    let period = crossings[1] - crossings[0];
    // RK4 at h = 1 ms has a phase error ~1e-11 s per period; the linear interpolation of the
    // crossing, where v is smooth with |v̈/v̇| h² ~ 1e-6, contributes below 1e-7 s. 1e-6 s bounds both.
    assert!(
        (period - expected).abs() < 1e-6,
        "period {period} s, elliptic integral gives {expected} s"
    );
}

#[test]
fn double_pendulum_matches_closed_form_equations_of_motion() {
    let p = DoublePendulum {
        m1: 1.0,
        m2: 0.5,
        l1: 1.0,
        l2: 0.7,
        g: G,
    };
    let model = double_pendulum(p.m1, p.m2, p.l1, p.l2);
    let mut s = State::neutral(&model);
    let (th1, th2, w1, w2) = (1.0, 0.3, 0.0, 1.5);
    set_joint(&model, &mut s, "shoulder", th1, w1);
    set_joint(&model, &mut s, "elbow", th2 - th1, w2 - w1);
    let t_end = 3.0;
    let out = simulate(
        &model,
        &s,
        &settings(IntegratorKind::Dopri5, t_end, 0.01, 0.5),
        &mut |_| {},
    )
    .unwrap();
    // The reference integrates the Lagrangian equations in absolute angles with RK4 at 0.1 ms
    // (global error ~1e-13 here); the simulator's DOPRI5 runs at rtol 1e-10. Over 3 s of this
    // moderately chaotic motion (finite-time Lyapunov growth below 10³, measured by halving the
    // tolerances), both errors stay below 1e-7 rad, the bound used.
    let reference = p.integrate([th1, th2, w1, w2], t_end, 1e-4);
    let last = out.series.rows.len() - 1;
    let q1 = col(&out.series, "shoulder.q")[last];
    let q2 = col(&out.series, "elbow.q")[last];
    let v1 = col(&out.series, "shoulder.v")[last];
    let v2 = col(&out.series, "elbow.v")[last];
    assert!(
        (q1 - reference[0]).abs() < 1e-7,
        "θ1 {q1} vs {}",
        reference[0]
    );
    assert!(
        (q1 + q2 - reference[1]).abs() < 1e-7,
        "θ2 {} vs {}",
        q1 + q2,
        reference[1]
    );
    assert!(
        (v1 - reference[2]).abs() < 1e-6,
        "θ̇1 {v1} vs {}",
        reference[2]
    );
    assert!(
        (v1 + v2 - reference[3]).abs() < 1e-6,
        "θ̇2 {} vs {}",
        v1 + v2,
        reference[3]
    );
}

fn world_angular_momentum(i: [f64; 3], row: &[f64], series: &TimeSeries) -> Vector3<f64> {
    let get = |n: &str| row[series.columns.iter().position(|c| c == n).unwrap()];
    let r = UnitQuaternion::from_quaternion(Quaternion::new(
        get("float.qw"),
        get("float.qx"),
        get("float.qy"),
        get("float.qz"),
    ));
    let w_b = Vector3::new(get("float.wx"), get("float.wy"), get("float.wz"));
    r * (Matrix3::from_diagonal(&Vector3::from(i)) * w_b)
}

#[test]
fn torque_free_body_conserves_energy_and_momentum_and_flips_about_intermediate_axis() {
    let i = [1.0, 2.0, 3.0];
    let model = free_body(5.0, i, false);
    let w0 = [1e-3, 2.0, 1e-3];
    let s = free_state(&model, [0.0; 3], w0, [0.0; 3]);
    let expected = euler_period(i, w0);
    let out = simulate(
        &model,
        &s,
        &settings(IntegratorKind::Dopri5, 2.5 * expected, 0.05, 0.005),
        &mut |_| {},
    )
    .unwrap();
    assert_eq!(out.summary.status, RunStatus::Completed);
    let rows = &out.series.rows;
    let l0 = world_angular_momentum(i, &rows[0], &out.series);
    let e0 = col(&out.series, "energy.kinetic")[0];
    // DOPRI5 at rtol 1e-10 over ~2.5 periods: the drift of first integrals stays within a few
    // hundred local tolerances, far below 1e-7 relative.
    for row in rows {
        let l = world_angular_momentum(i, row, &out.series);
        assert!(
            (l - l0).norm() < 1e-7 * l0.norm(),
            "angular momentum drifted to {l} from {l0}"
        );
    }
    for e in col(&out.series, "energy.kinetic") {
        assert!((e - e0).abs() < 1e-7 * e0);
    }
    // Dzhanibekov flip: ω₂ reverses sign, and does so with the period of Euler's equations.
    let w2 = col(&out.series, "float.wy");
    assert!(
        w2.iter().cloned().fold(f64::INFINITY, f64::min) < -0.99 * w0[1],
        "ω₂ must reverse"
    );
    let crossings = down_crossings(&col(&out.series, "t"), &w2);
    assert!(crossings.len() >= 2);
    let period = crossings[1] - crossings[0];
    // ω₂ crosses zero steeply (|ω̇₂| ≈ 1 rad/s²), so linear interpolation at 5 ms is good to 1e-5 s
    // relative to a period of ~8 s.
    assert!(
        (period - expected).abs() < 1e-4 * expected,
        "flip period {period} s vs {expected} s"
    );
}

#[test]
fn free_fall_follows_the_parabola_while_spinning() {
    let model = free_body(2.0, [0.1, 0.2, 0.3], true);
    let (p0, v0) = ([0.0, 0.0, 10.0], [1.0, 0.0, 3.0]);
    // Identity orientation at t = 0, so the body-frame linear velocity equals the world one.
    let s = free_state(&model, p0, [0.3, -0.2, 1.0], v0);
    let out = simulate(
        &model,
        &s,
        &settings(IntegratorKind::Rk4, 1.0, 1e-3, 0.1),
        &mut |_| {},
    )
    .unwrap();
    for (k, row) in out.series.rows.iter().enumerate() {
        let t = row[0];
        let z = p0[2] + v0[2] * t - 0.5 * G * t * t;
        let x = p0[0] + v0[0] * t;
        // The centre of mass is the body origin, so translation decouples from the spin and the
        // world position is a quadratic in t, which RK4 integrates exactly; only round-off remains.
        assert!(
            (col(&out.series, "float.pz")[k] - z).abs() < 1e-10,
            "z at t={t}"
        );
        assert!(
            (col(&out.series, "float.px")[k] - x).abs() < 1e-10,
            "x at t={t}"
        );
        assert!((col(&out.series, "float.vz")[k] - (v0[2] - G * t)).abs() < 1e-10);
    }
}

#[test]
fn four_bar_loop_drift_stays_bounded_over_a_long_run() {
    let (a, d) = (0.5, 0.6);
    let model = parallelogram_four_bar(a, d);
    let mut s = State::neutral(&model);
    let theta = 0.8;
    set_joint(&model, &mut s, "j_crank", theta, 0.5);
    set_joint(&model, &mut s, "j_coupler", -theta, -0.5);
    set_joint(&model, &mut s, "j_rocker", theta, 0.5);
    let out = simulate(
        &model,
        &s,
        &settings(IntegratorKind::Rk4, 60.0, 1e-3, 0.01),
        &mut |_| {},
    )
    .unwrap();
    assert_eq!(out.summary.status, RunStatus::Completed);
    // With Baumgarte stabilisation the drift is driven only by the local truncation error
    // (RK4, h = 1 ms: ~1e-13 m per step) and decays at ω = 20 rad/s, so it must stay at round-off
    // level over 60 000 steps instead of growing linearly.
    assert!(
        out.summary.max_loop_violation_m < 1e-9,
        "drift {} m",
        out.summary.max_loop_violation_m
    );
    // The mechanism has one DoF: both cranks keep the same angle.
    for (qa, qc) in col(&out.series, "j_crank.q")
        .iter()
        .zip(col(&out.series, "j_rocker.q"))
    {
        assert!((qa - qc).abs() < 1e-8);
    }
    // Conservative mechanism: the energy audit closes up to integration error plus the
    // stabilisation's work, which itself must be negligible.
    assert!(
        out.summary.max_abs_energy_residual_j < 1e-8,
        "residual {}",
        out.summary.max_abs_energy_residual_j
    );
    assert!(out.summary.constraint_work_j.abs() < 1e-8);
}

#[test]
fn energy_audit_closes_on_a_damped_pendulum() {
    let model = pendulum(2.0, 0.8, 0.3);
    let mut s = State::neutral(&model);
    s.q[0] = 1.2;
    let out = simulate(
        &model,
        &s,
        &settings(IntegratorKind::Rk4, 10.0, 1e-3, 0.01),
        &mut |_| {},
    )
    .unwrap();
    let dissipated = *col(&out.series, "energy.dissipated").last().unwrap();
    let h0 = col(&out.series, "energy.kinetic")[0] + col(&out.series, "energy.potential")[0];
    let last = out.series.rows.len() - 1;
    let h1 = col(&out.series, "energy.kinetic")[last] + col(&out.series, "energy.potential")[last];
    // The damper took a real share of the energy ...
    assert!(
        dissipated > 0.5 * (h0 - h1) && dissipated > 1.0,
        "dissipated {dissipated} J"
    );
    // ... and ΔH + E_diss = 0 up to RK4's error on the joint energy states (h = 1 ms: ~1e-12 J).
    assert!(
        out.summary.max_abs_energy_residual_j < 1e-9,
        "residual {}",
        out.summary.max_abs_energy_residual_j
    );
}

#[test]
fn semi_implicit_euler_keeps_pendulum_energy_bounded() {
    let model = pendulum(1.0, 1.0, 0.0);
    let mut s = State::neutral(&model);
    s.q[0] = 1.0;
    let dt = 1e-2;
    let out = simulate(
        &model,
        &s,
        &settings(IntegratorKind::SemiImplicitEuler, 200.0, dt, 0.1),
        &mut |_| {},
    )
    .unwrap();
    // A symplectic method's energy error oscillates with amplitude O(h) and does not drift:
    // for this pendulum (H₀ ≈ 4.5 J, ω ≈ 3 rad/s) the bound ~h·ω·H₀ ≈ 0.15 J; the residual at
    // 200 s (≈ 300 periods) must stay below it, where an explicit Euler would have blown up.
    let residual = out.summary.max_abs_energy_residual_j;
    assert!(
        residual < 0.15,
        "symplectic Euler energy error {residual} J"
    );
}

#[test]
fn the_same_run_gives_the_same_numbers() {
    let p = DoublePendulum {
        m1: 1.0,
        m2: 1.0,
        l1: 1.0,
        l2: 1.0,
        g: G,
    };
    let model = double_pendulum(p.m1, p.m2, p.l1, p.l2);
    let mut s = State::neutral(&model);
    set_joint(&model, &mut s, "shoulder", 2.0, 0.0);
    set_joint(&model, &mut s, "elbow", 1.0, 0.0);
    let run = || {
        simulate(
            &model,
            &s,
            &settings(IntegratorKind::Dopri5, 5.0, 0.01, 0.01),
            &mut |_| {},
        )
        .unwrap()
        .series
    };
    let (a, b) = (run(), run());
    assert_eq!(a.rows.len(), b.rows.len());
    for (ra, rb) in a.rows.iter().zip(&b.rows) {
        let bits = |r: &Vec<f64>| r.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(ra), bits(rb));
    }
}

#[test]
fn a_diverging_run_stops_and_keeps_its_samples() {
    // A stiff stop (k = 1e9 N·m/rad) hit with a 10 ms explicit step is far outside the stability
    // limit h < 2/ω_stop ≈ 6e-5 s, so the energy must blow up and the guard must stop the run.
    let mut b = roverdyn_multibody::ModelBuilder::new();
    b.set_gravity(Vector3::new(0.0, 0.0, -G));
    let bob = b.add_body(
        "bob",
        roverdyn_spatial::SpatialInertia::point_mass(1.0, Vector3::new(0.0, 0.0, -1.0)),
    );
    let mut j = roverdyn_multibody::JointSpec::new(
        "hinge",
        roverdyn_multibody::JointKind::Revolute { axis: y_axis() },
        None,
        bob,
        roverdyn_spatial::Pose::identity(),
    );
    j.stop = Some(roverdyn_multibody::JointStop {
        lower: -0.1,
        upper: 0.1,
        stiffness: 1e9,
        damping: 0.0,
    });
    b.add_joint(j).unwrap();
    let model = b.build().unwrap();
    let mut s = State::neutral(&model);
    s.v[0] = 2.0;
    let out = simulate(
        &model,
        &s,
        &settings(IntegratorKind::Rk4, 10.0, 1e-2, 1e-2),
        &mut |_| {},
    )
    .unwrap();
    match &out.summary.status {
        RunStatus::Diverged { t_s, reason } => {
            assert!(*t_s < 10.0);
            assert!(
                reason.contains("energy runaway") || reason.contains("finite"),
                "{reason}"
            );
        }
        other => panic!("the run should have diverged: {other:?}"),
    }
    assert!(
        out.series.rows.len() >= 2,
        "samples before the divergence are kept"
    );
    assert!(
        out.series.rows.iter().flatten().all(|x| x.is_finite()),
        "no garbage rows"
    );
}
