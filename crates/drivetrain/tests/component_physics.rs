//! A bond-graph drivetrain at the multibody mechanism's joint ports, against independent
//! references: the closed-form DC motor step response with the reflected inertia, the steady
//! state of a PI speed loop lifting a load against gravity, and the steady state of a PID
//! steering actuator holding a gravity-loaded joint through its compliant shaft.

use nalgebra::{Matrix3, Vector3};
use roverdyn_bondgraph::controller::PiController;
use roverdyn_bondgraph::drivetrain::{
    DcMotorParams, GearboxParams, Load, Supply, add_dc_motor, add_gearbox, add_steering_actuator,
    datasheet,
};
use roverdyn_bondgraph::{Block, BondGraphBuilder, ElementKind, PortCausality, SignalRef, System};
use roverdyn_drivetrain::{BondGraphComponent, Probe};
use roverdyn_integrators::{IntegratorKind, IntegratorSettings};
use roverdyn_multibody::{JointKind, JointSpec, Model, ModelBuilder, State};
use roverdyn_sim::{RunOutcome, RunSettings, simulate_assembly};
use roverdyn_spatial::{Pose, SpatialInertia};

fn rk4(duration_s: f64, dt_s: f64, sample_interval_s: f64) -> RunSettings {
    RunSettings::new(
        duration_s,
        dt_s,
        IntegratorSettings::new(IntegratorKind::Rk4),
    )
    .sampled_every(sample_interval_s)
}

fn column(out: &RunOutcome, name: &str) -> Vec<f64> {
    out.series
        .column(name)
        .unwrap_or_else(|| panic!("no column {name}: {:?}", out.series.columns))
}

/// A rigid body of inertia `j_kg_m2` about the z axis on a revolute joint "spindle", with no
/// gravity.
fn flywheel(j_kg_m2: f64) -> Model {
    let mut b = ModelBuilder::new();
    b.set_gravity(Vector3::zeros());
    let disc = b.add_body(
        "disc",
        SpatialInertia::new(
            1.0,
            Vector3::zeros(),
            Matrix3::from_diagonal(&Vector3::new(j_kg_m2, j_kg_m2, j_kg_m2)),
        ),
    );
    b.add_joint(JointSpec::new(
        "spindle",
        JointKind::Revolute {
            axis: Vector3::z_axis(),
        },
        None,
        disc,
        Pose::identity(),
    ))
    .unwrap();
    b.build().unwrap()
}

/// (i, ω) of L di/dt = V − R i − k ω, J dω/dt = k i − b ω from rest, by Sylvester's formula for
/// e^{At} (distinct real eigenvalues): the classical armature-controlled DC motor (e.g. Franklin,
/// Powell & Emami-Naeini, Feedback Control of Dynamic Systems, §2.3), written here independently
/// of the bond-graph code.
fn motor_step(r: f64, l: f64, k: f64, j: f64, b: f64, v: f64, t: f64) -> (f64, f64) {
    let a = [[-r / l, -k / l], [k / j, -b / j]];
    let tr = a[0][0] + a[1][1];
    let det = a[0][0] * a[1][1] - a[0][1] * a[1][0];
    let disc = (tr * tr / 4.0 - det).sqrt();
    let (l1, l2) = (tr / 2.0 + disc, tr / 2.0 - disc);
    let (i_ss, w_ss) = (v * b / (r * b + k * k), v * k / (r * b + k * k));
    let d = [-i_ss, -w_ss];
    // e^{At} d = (e^{λ₁t}(A − λ₂I) − e^{λ₂t}(A − λ₁I)) d / (λ₁ − λ₂).
    let shifted = |row: usize, lam: f64| {
        (a[row][0] - if row == 0 { lam } else { 0.0 }) * d[0]
            + (a[row][1] - if row == 1 { lam } else { 0.0 }) * d[1]
    };
    let (e1, e2) = ((l1 * t).exp(), (l2 * t).exp());
    let m = |row: usize| (e1 * shifted(row, l2) - e2 * shifted(row, l1)) / (l1 - l2);
    (i_ss + m(0), w_ss + m(1))
}

/// Motor + ideal gearbox + compliant shaft to a flow-in port named "motor.joint".
fn motor_gearbox(motor: &DcMotorParams, gear: &GearboxParams, supply: Supply) -> (System, Probe) {
    let mut b = BondGraphBuilder::new();
    let m = add_dc_motor(&mut b, "motor", motor, supply).unwrap();
    let g = add_gearbox(&mut b, "motor.gear", m.shaft, gear).unwrap();
    let port = b.add("motor.joint", ElementKind::Port(PortCausality::FlowIn));
    b.named_bond("motor.b_joint", g.shaft, port, 1);
    let sys = System::new(b.build().unwrap()).unwrap();
    (sys, Probe::Flow(m.current_bond, 0))
}

#[test]
fn motor_and_gearbox_on_a_multibody_inertia_follow_the_reflected_inertia_step_response() {
    let motor = datasheet::maxon_re40_148867();
    let (n, j_load, volts) = (10.0, 1e-3, 6.0);
    // The rotor reflected through the gear adds J_r N² at the output: J_total = J_r N² + J_load.
    let j_rotor_out = motor.rotor_inertia_kg_m2 * n * n;
    let j_total = j_rotor_out + j_load;
    // Shaft stiffness for a shaft mode at ω_s = 1e5 rad/s (ζ = 0.5), with the two inertias
    // J_r N² and J_load in series: k = ω_s² J_r N² J_load / J_total.
    let omega_s = 1e5;
    let j_series = j_rotor_out * j_load / j_total;
    let gear = GearboxParams {
        ratio: n,
        coulomb_friction_n_m: 0.0,
        viscous_friction_n_m_s_per_rad: 0.0,
        friction_velocity_scale_rad_s: 1e-2,
        stiffness_n_m_per_rad: omega_s * omega_s * j_series,
        damping_n_m_s_per_rad: 2.0 * 0.5 * omega_s * j_series,
    };
    let (sys, current) = motor_gearbox(&motor, &gear, Supply::Ideal(SignalRef::Constant(volts)));
    let model = flywheel(j_load);
    let c = BondGraphComponent::new("drive", sys, &model, &[("motor.joint", "spindle")])
        .unwrap()
        .with_output("current_a", current)
        .unwrap();
    // RK4 at h = 5 µs: |λ|h = 0.5 for the shaft mode (stable, and it decays in 1/(ζ ω_s) =
    // 20 µs), 0.018 for the armature pole: integration error is negligible next to the bound.
    let out = simulate_assembly(
        &model,
        vec![Box::new(c)],
        &State::neutral(&model),
        &rk4(0.04, 5e-6, 5e-4),
        &mut |_| {},
    )
    .unwrap();
    let (r, l, k, b) = (
        motor.resistance_ohm,
        motor.inductance_h,
        motor.torque_constant_n_m_per_a,
        motor.viscous_friction_n_m_s_per_rad,
    );
    // The rigid reference at the motor side: J = J_total / N².
    let reference = |j_out: f64, t: f64| motor_step(r, l, k, j_out / (n * n), b, volts, t);
    let (t, w, i) = (
        column(&out, "t"),
        column(&out, "spindle.v"),
        column(&out, "drive.current_a"),
    );
    let (i_peak, w_ss) = (
        i.iter().cloned().fold(0.0, f64::max),
        reference(j_total, 1.0).1 / n,
    );
    let err = |j_out: f64| {
        let mut e: (f64, f64) = (0.0, 0.0);
        for s in 1..t.len() {
            let (i_ref, w_ref) = reference(j_out, t[s]);
            e.0 = e.0.max((i[s] - i_ref).abs() / i_peak);
            e.1 = e.1.max((w[s] - w_ref / n).abs() / w_ss);
        }
        e
    };
    let (err_i, err_w) = err(j_total);
    println!(
        "relative errors: current {err_i:.2e}, speed {err_w:.2e}; i_peak {i_peak} A, ω_ss {w_ss} rad/s"
    );
    // The compliant shaft makes the load lag the rigid reference by its twist rate,
    // d(Δθ)/dt = d(τ_shaft/k)/dt = J_load ω̈_L / k in quasi-static approximation (valid as the
    // shaft mode, 1e5 rad/s, is 27× the armature pole R/L and 800× the mechanical one), and
    // ω̈_L is largest at t = 0+, where the torque rises at k V / L: ω̈_max = N k V / (L J_total).
    // So |Δω_L| ≤ J_load ω̈_max / k_shaft, and the back-EMF passes it to the current as
    // |Δi| ≤ (k N / R) |Δω_L|. Bounds: twice those (the sampled maxima sit below them).
    let w_lag = j_load * n * k * volts / (l * j_total) / gear.stiffness_n_m_per_rad;
    let tol_w = 2.0 * w_lag / w_ss;
    let tol_i = 2.0 * k * n / r * w_lag / i_peak;
    println!("bounds: current {tol_i:.2e}, speed {tol_w:.2e}");
    assert!(err_i < tol_i, "current error {err_i:.2e} of the peak");
    assert!(err_w < tol_w, "speed error {err_w:.2e} of the final speed");
    // The test tells reflected inertias apart: J_r N (a wrong reflection) or the load alone
    // miss by far more than the bounds.
    for wrong in [motor.rotor_inertia_kg_m2 * n + j_load, j_load] {
        assert!(err(wrong).1 > 100.0 * tol_w, "J = {wrong} not rejected");
    }
    // The assembly's audit closes: supplied = ΔH + dissipated, to RK4 error.
    assert!(
        out.summary.max_abs_energy_residual_j
            < 1e-9
                * column(&out, "energy.supplied")
                    .last()
                    .unwrap()
                    .abs()
                    .max(1.0),
        "{:?}",
        out.summary
    );
}

/// A point mass `m_kg` on a vertical prismatic joint "lift" under gravity.
fn hoist(m_kg: f64) -> Model {
    let mut b = ModelBuilder::new();
    b.set_gravity(Vector3::new(0.0, 0.0, -G));
    let load = b.add_body("load", SpatialInertia::point_mass(m_kg, Vector3::zeros()));
    b.add_joint(JointSpec::new(
        "lift",
        JointKind::Prismatic {
            axis: Vector3::z_axis(),
        },
        None,
        load,
        Pose::identity(),
    ))
    .unwrap();
    b.build().unwrap()
}

const G: f64 = 9.81;

#[test]
fn pi_speed_loop_holds_the_commanded_speed_against_gravity() {
    let motor = datasheet::maxon_re40_148867();
    let gear = datasheet::wheel_gearhead_156();
    let (m_kg, drum_m, w_set, kp, ki) = (20.0, 0.05, 2.0, 20.0, 200.0);
    // PI on the gearbox output speed → current-limited supply → motor → gearbox → drum
    // (TF r: v = r ω, F = τ / r) → the hoist's prismatic joint.
    let mut b = BondGraphBuilder::new();
    let pi = b.block(
        "speed_pi",
        Block::Step {
            time_s: 0.0,
            before: 0.0,
            after: 0.0,
        },
    );
    let m = add_dc_motor(
        &mut b,
        "motor",
        &motor,
        Supply::Limited(SignalRef::Block(pi)),
    )
    .unwrap();
    let g = add_gearbox(&mut b, "motor.gear", m.shaft, &gear).unwrap();
    b.set_block(
        pi,
        Block::Pi(PiController {
            setpoint: SignalRef::Constant(w_set),
            measured: SignalRef::flow(g.output_bond),
            kp,
            ki,
            output_min: -motor.voltage_max_v,
            output_max: motor.voltage_max_v,
        }),
    );
    let drum = b.add("drum", ElementKind::tf(drum_m));
    b.named_bond("b_drum", g.shaft, drum, 1);
    let port = b.add("hoist.joint", ElementKind::Port(PortCausality::FlowIn));
    b.named_bond("b_joint", drum, port, 1);
    let sys = System::new(b.build().unwrap()).unwrap();
    let model = hoist(m_kg);
    let c = BondGraphComponent::new("drive", sys, &model, &[("hoist.joint", "lift")])
        .unwrap()
        .with_output("current_a", Probe::Flow(m.current_bond, 0))
        .unwrap()
        .with_output("voltage_v", Probe::Effort(m.supply_bond, 0))
        .unwrap()
        .with_output("pi_v", Probe::Block(pi))
        .unwrap()
        .with_output("gear_speed_rad_s", Probe::Flow(g.output_bond, 0))
        .unwrap();
    // RK4 at h = 0.1 ms: |λ|h = 0.36 for the armature pole R/L, the fastest.
    let out = simulate_assembly(
        &model,
        vec![Box::new(c)],
        &State::neutral(&model),
        &rk4(3.0, 1e-4, 0.01),
        &mut |_| {},
    )
    .unwrap();
    let end = |c: &str| *column(&out, c).last().unwrap();
    // The steady state of a type-1 loop under a constant load (final-value theorem): zero speed
    // error, so the load rises at r ω_set, and the motor carries the load, the gear friction and
    // its own viscous loss: i = ((r m g + τ_c tanh(ω/ω_c)) / N + b N ω) / k, V = R i + k N ω.
    let (k, r_a, n) = (
        motor.torque_constant_n_m_per_a,
        motor.resistance_ohm,
        gear.ratio,
    );
    let tau_out = drum_m * m_kg * G
        + gear.coulomb_friction_n_m * (w_set / gear.friction_velocity_scale_rad_s).tanh();
    let i_ss = (tau_out / n + motor.viscous_friction_n_m_s_per_rad * n * w_set) / k;
    let v_ss = r_a * i_ss + k * n * w_set;
    println!(
        "v {} m/s, ω {} rad/s, i {} A (ss {i_ss}), V {} V (ss {v_ss})",
        end("lift.v"),
        end("drive.gear_speed_rad_s"),
        end("drive.current_a"),
        end("drive.voltage_v")
    );
    // Linearised about the steady state, the loop's characteristic polynomial is
    // J s² + (B + K kp) s + K ki with K = k N / R = 15.8 N·m/V, B = k² N² / R = 74 N·m·s/rad,
    // J = J_r N² + m r² = 0.40 kg·m²: poles at −8.2 and −975 1/s. After 3 s the slowest mode
    // has decayed by e^(−8.2·(3 − 0.3)) < 1e-9 even allowing 0.3 s at the current limit, so
    // 1e-6 relative is a test of the steady state, not of the transient.
    let rel = |x: f64, y: f64| (x - y).abs() / y.abs();
    assert!(rel(end("lift.v"), drum_m * w_set) < 1e-6);
    assert!(rel(end("drive.gear_speed_rad_s"), w_set) < 1e-6);
    assert!(rel(end("drive.current_a"), i_ss) < 1e-6);
    assert!(rel(end("drive.voltage_v"), v_ss) < 1e-6);
    // The PI's output is the applied voltage (neither the supply nor the current limit binds).
    assert!(rel(end("drive.pi_v"), v_ss) < 1e-6 && i_ss < motor.current_max_a);
    // The port carries the load's weight: F = m g at constant speed, power m g v.
    assert!(rel(end("drive.hoist.joint.effort"), m_kg * G) < 1e-6);
    // The load really was lifted, and the audit closes to RK4 error (see the example's test).
    assert!(end("lift.q") > 0.1);
    assert!(
        out.summary.max_abs_energy_residual_j < 1e-5,
        "{:?}",
        out.summary
    );
}

#[test]
fn steering_actuator_holds_its_angle_and_the_joint_lags_by_the_shaft_twist() {
    let motor = datasheet::maxon_re40_148867();
    let gear = datasheet::wheel_gearhead_156();
    let (set_rad, mgl) = (0.2, 10.0 * G * 0.5);
    let mut b = BondGraphBuilder::new();
    let st = add_steering_actuator(
        &mut b,
        "steer",
        &motor,
        &gear,
        SignalRef::Constant(set_rad),
        [200.0, 1000.0, 10.0],
        2e-3,
        Load::JointPort,
    )
    .unwrap();
    let sys = System::new(b.build().unwrap()).unwrap();
    // The 10 kg, 0.5 m pendulum of the example, hinged about y: a gravity load m g l sin q.
    let mut mb = ModelBuilder::new();
    mb.set_gravity(Vector3::new(0.0, 0.0, -G));
    let bob = mb.add_body(
        "bob",
        SpatialInertia::point_mass(10.0, Vector3::new(0.0, 0.0, -0.5)),
    );
    mb.add_joint(JointSpec::new(
        "hinge",
        JointKind::Revolute {
            axis: Vector3::y_axis(),
        },
        None,
        bob,
        Pose::identity(),
    ))
    .unwrap();
    let model = mb.build().unwrap();
    let c = BondGraphComponent::new("steer", sys, &model, &[("steer.joint", "hinge")])
        .unwrap()
        .with_output("encoder_rad", Probe::Block(st.encoder))
        .unwrap()
        .with_output("twist_rad", Probe::State(st.gearbox.spring, 0))
        .unwrap();
    let out = simulate_assembly(
        &model,
        vec![Box::new(c)],
        &State::neutral(&model),
        &rk4(8.0, 1e-4, 0.01),
        &mut |_| {},
    )
    .unwrap();
    let end = |c: &str| *column(&out, c).last().unwrap();
    // At rest the smoothed gear friction is zero, the PID's integral has taken the encoder (the
    // gearbox output angle) to the setpoint, and the shaft twist carries the load:
    // k_t (θ_set − q) = m g l sin q. Solved by fixed-point iteration (contraction factor
    // m g l / k_t = 0.016).
    let k_t = gear.stiffness_n_m_per_rad;
    let mut q_ref = set_rad;
    for _ in 0..20 {
        q_ref = set_rad - mgl * q_ref.sin() / k_t;
    }
    println!(
        "encoder {} rad, q {} rad (ref {q_ref}), twist {} rad",
        end("steer.encoder_rad"),
        end("hinge.q"),
        end("steer.twist_rad")
    );
    // Linearised at rest (gear friction slope τ_c/ω_c = 583 N·m·s/rad, electrical damping
    // k² N² / R = 74, K = k N / R = 15.8 N·m/V, J = J_r N² + m l² = 2.85 kg·m²), the loop's
    // characteristic polynomial J s³ + (B + K kd) s² + (K kp + m g l) s + K ki has its slowest
    // poles at −1.96 ± 3.96i 1/s; 8 s leave e^(−1.96·8) ≈ 2e-7 of the initial 0.2 rad error:
    // 4e-8 rad, so 1e-6 rad tests the steady state, while the twist itself is 3.2e-3 rad.
    assert!((end("steer.encoder_rad") - set_rad).abs() < 1e-6);
    assert!((end("hinge.q") - q_ref).abs() < 1e-6);
    assert!((end("steer.twist_rad") - (set_rad - q_ref)).abs() < 1e-6);
    assert!(set_rad - q_ref > 3e-3);
    assert!(
        out.summary.max_abs_energy_residual_j < 1e-5,
        "{:?}",
        out.summary
    );
}
