//! The example scenario `examples/dc_motor_pendulum.toml`: a DC motor and gearbox (bond graph)
//! lifting the multibody pendulum through a joint port, with the assembly's energy audit.

use roverdyn_drivetrain::{DrivetrainSpec, build_component};
use roverdyn_sim::{RunOutcome, RunSettings, simulate_assembly};
use std::path::PathBuf;

fn examples() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../examples")
}

/// Runs the example with step `dt_s` over `duration_s`.
fn run(dt_s: f64, duration_s: f64) -> RunOutcome {
    run_with(dt_s, duration_s, |_| {})
}

/// Runs the example with its drivetrain section changed by `edit`.
fn run_with(dt_s: f64, duration_s: f64, edit: impl FnOnce(&mut DrivetrainSpec)) -> RunOutcome {
    // Mechanism and drivetrain section both through the scenario loader.
    let scenario = roverdyn_scenario::load(examples().join("dc_motor_pendulum.toml"))
        .unwrap_or_else(|e| panic!("{e}"));
    let mut spec = scenario
        .spec
        .drivetrain
        .clone()
        .expect("the example has a [drivetrain] section");
    edit(&mut spec);
    let component = build_component(&spec, &scenario.model).unwrap_or_else(|e| panic!("{e}"));
    let s = scenario.settings;
    let settings = RunSettings::new(duration_s, dt_s, s.integrator_settings())
        .sampled_every(s.sample_interval_s);
    simulate_assembly(
        &scenario.model,
        vec![Box::new(component)],
        &scenario.initial_state,
        &settings,
        &mut |_| {},
    )
    .unwrap()
}

fn last(out: &RunOutcome, column: &str) -> f64 {
    *out.series
        .column(column)
        .unwrap_or_else(|| panic!("no column {column}: {:?}", out.series.columns))
        .last()
        .unwrap()
}

/// Supply voltage, motor and load constants of the example files.
const V: f64 = 2.0;
const R_OHM: f64 = 0.299;
const K_NM_PER_A: f64 = 0.0302;
const N: f64 = 156.0;
const MGL_NM: f64 = 49.05;
const ML2_KG_M2: f64 = 2.5;

#[test]
fn electrical_energy_in_equals_stored_change_plus_dissipation() {
    let out = run(1e-4, 4.0);
    let supplied = last(&out, "energy.supplied");
    let dissipated = last(&out, "energy.dissipated");
    // H = T + V, with V = gravity + the drivetrain's stored energy (inductor, rotor, shaft).
    let h0 = out.series.column("energy.potential").unwrap()[0]
        + out.series.column("energy.kinetic").unwrap()[0];
    let dh = last(&out, "energy.kinetic") + last(&out, "energy.potential") - h0;
    println!("supplied {supplied:.4} J = ΔH {dh:.4} J + dissipated {dissipated:.4} J");
    // The numbers the example's header states, to its digits (half a unit of the last).
    assert!((supplied - 37.53).abs() < 5e-3, "{supplied}");
    assert!((dh - 6.08).abs() < 5e-3, "{dh}");
    assert!((dissipated - 31.45).abs() < 5e-3, "{dissipated}");
    // The only source is the supply: the component's supplied power is V·i at every sample.
    let p_src = out.series.column("drivetrain.supplied_w").unwrap();
    let p_el = out.series.column("drivetrain.supply_power_w").unwrap();
    let v = out.series.column("drivetrain.supply_voltage_v").unwrap();
    let i = out.series.column("drivetrain.motor_current_a").unwrap();
    for k in 0..p_src.len() {
        assert!((p_src[k] - p_el[k]).abs() < 1e-12 * (1.0 + p_el[k].abs()));
        assert!((p_el[k] - v[k] * i[k]).abs() < 1e-12 * (1.0 + p_el[k].abs()));
    }
    // Balance: the residual H(t) − H(0) − (E_in − E_diss) is RK4's global error alone. The
    // fastest mode is the armature's, |λ| ≈ R/L = 3.6e3 1/s, so |λ|h = 0.36 at h = 0.1 ms; the
    // voltage step puts ~L i²/2 ≈ 2e-3 J through it, with a relative RK4 error of ~(|λ|h)⁵/120
    // ≈ 5e-5 per step over a few steps: ~1e-6 J. The bound is ten times that, and the
    // convergence test below shows that what is left is fourth-order integration error.
    assert!(
        out.summary.max_abs_energy_residual_j < 1e-5,
        "{:?}",
        out.summary
    );
    assert!((supplied - dh - dissipated).abs() < 1e-5);
}

#[test]
fn example_audit_residual_converges_at_fourth_order() {
    // A missing or double-counted power term leaves a residual that does not shrink with h;
    // integration error shrinks by 2⁴ = 16 per halving (RK4). Accept 10..26 for the
    // pre-asymptotic range.
    let r: Vec<f64> = [2e-4, 1e-4, 5e-5]
        .iter()
        .map(|&dt| run(dt, 4.0).summary.max_abs_energy_residual_j)
        .collect();
    for w in r.windows(2) {
        let ratio = w[0] / w[1];
        assert!((10.0..26.0).contains(&ratio), "residuals {r:?}");
    }
}

#[test]
fn the_port_torque_is_what_lifts_the_pendulum() {
    let out = run(1e-4, 4.0);
    let q = out.series.column("hinge.q").unwrap();
    let qd = out.series.column("hinge.v").unwrap();
    let tau = out
        .series
        .column("drivetrain.pendulum.joint.effort")
        .unwrap();
    let flow = out.series.column("drivetrain.pendulum.joint.flow").unwrap();
    // The motor can at most hold the pendulum where the stall torque N k V / R balances gravity
    // (the smoothed Coulomb friction vanishes at rest): θ∞ = asin(31.5 / 49.05) = 0.698 rad, the
    // header's figures.
    let stall_nm = N * K_NM_PER_A * V / R_OHM;
    let theta_inf = (stall_nm / MGL_NM).asin();
    assert!((stall_nm - 31.5).abs() < 0.05 && (theta_inf - 0.698).abs() < 5e-4);
    assert!(q.iter().all(|&x| (0.0..theta_inf).contains(&x)));
    // The header's "at t = 4 s the pendulum is at θ = 0.499 rad drawing 6.2 A", to the digits
    // it writes (half a unit of the last digit).
    let current = last(&out, "drivetrain.motor_current_a");
    assert!(
        (*q.last().unwrap() - 0.499).abs() < 5e-4,
        "the pendulum rose to {} rad",
        q.last().unwrap()
    );
    assert!((current - 6.2).abs() < 0.05, "current at 4 s: {current} A");
    // The port's flow is the joint rate, and its effort the torque in the pendulum's equation
    // m l² θ̈ = τ − m g l sin θ: checked with θ̈ by central differences of the sampled rate
    // (Δt = 10 ms; error Δt² θ⁗/6, with θ varying on the 0.1–1 s scale: < 1e-2 of the torque).
    let dt = 0.01;
    for k in (1..q.len() - 1).step_by(10).skip(5) {
        assert!((flow[k] - qd[k]).abs() < 1e-12);
        let qdd = (qd[k + 1] - qd[k - 1]) / (2.0 * dt);
        let lhs = ML2_KG_M2 * qdd;
        let rhs = tau[k] - MGL_NM * q[k].sin();
        assert!(
            (lhs - rhs).abs() < 1e-2 * tau[k].abs(),
            "t = {}: {lhs} vs {rhs}",
            k as f64 * dt
        );
    }
}

#[test]
fn the_port_bond_may_point_either_way() {
    // With the half-arrow out of the port, its bond's flow is −q̇ and the power into the port is
    // still τ q̇: the same physics, bit for bit up to the sign of zero.
    let a = run(1e-4, 0.5);
    let b = run_with(1e-4, 0.5, |s| {
        let joint = s
            .bond
            .iter_mut()
            .find(|b| b.to == "pendulum.joint")
            .unwrap();
        std::mem::swap(&mut joint.from, &mut joint.to);
    });
    let (qa, qb) = (
        a.series.column("hinge.q").unwrap(),
        b.series.column("hinge.q").unwrap(),
    );
    assert!(qa.iter().zip(&qb).all(|(x, y)| (x - y).abs() <= 1e-14));
    assert!(qa.last().unwrap() > &0.02);
}
