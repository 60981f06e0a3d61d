//! The dynamic-simulation wheel models: the seed's shear capacity by hand, stick-slip of the
//! anchors, mirror symmetry and power bookkeeping of the Wong-Reece model.

use roverdyn_terramechanics::SoilDatabase;
use roverdyn_terramechanics::models::hybrid::HybridModel;
use roverdyn_terramechanics::models::tangential_spring::{self as spring, Coupling, KelvinVoigt};
use roverdyn_terramechanics::models::wong_reece_model::WongReeceModel;
use roverdyn_terramechanics::models::{ContactInput, WheelModel, WheelState};
use roverdyn_terramechanics::wong_reece::{DEFAULT_QUADRATURE_POINTS, WongReece, WongReeceWheel};

const KN: KelvinVoigt = KelvinVoigt {
    stiffness_n_per_m: 1e5,
    damping_n_s_per_m: 1e3,
};
const KT: KelvinVoigt = KelvinVoigt {
    stiffness_n_per_m: 5e4,
    damping_n_s_per_m: 500.0,
};

#[test]
fn hybrid_shear_capacity_by_hand() {
    // Lunar nominal soil (n = 1, kc = 1400, kφ = 820 000, c = 170 Pa, φ = 35°), r = 0.25 m,
    // b = 0.2 m, Fn = 300 N. k = 1400/0.2 + 820 000 = 827 000.
    // C.10: z = [3 × 300 / (0.2 × 2 × 827 000 × √0.5)]^(2/3) = (900 / 233 910.9)^(2/3)
    //        = 0.00384762^(2/3) = 0.0245543 m.
    // θ1 = acos(1 − 0.0245543/0.25) = acos(0.9017827) = 0.446920 rad; A = 0.2 × 0.25 × θ1 = 0.0223460 m².
    // FSmax = 170 × 0.0223460 + 300 × tan 35° = 3.7988 + 210.0623 = 213.861 N.
    let soil = SoilDatabase::built_in()
        .unwrap()
        .get("lunar-nominal")
        .unwrap()
        .clone();
    let m = HybridModel::new(KN, KT, soil).unwrap();
    let cap = m.shear_capacity_n(300.0, 0.25, 0.2);
    assert!((cap / 213.861 - 1.0).abs() < 1e-5, "FSmax = {cap}");
}

#[test]
fn hybrid_sticks_then_slides_at_the_capacity() {
    let soil = SoilDatabase::built_in()
        .unwrap()
        .get("lunar-nominal")
        .unwrap()
        .clone();
    let model = WheelModel::Hybrid(HybridModel::new(KN, KT, soil).unwrap());
    let input = ContactInput {
        penetration_m: 0.003,
        slip_velocity_m_per_s: [0.05, 0.0],
        radius_m: 0.25,
        width_m: 0.2,
        ..Default::default()
    };
    let mut state = WheelState::default();
    let dt = 1e-3;
    let fz = KN.stiffness_n_per_m * 0.003;
    let cap = match &model {
        WheelModel::Hybrid(h) => h.shear_capacity_n(fz, 0.25, 0.2),
        _ => unreachable!(),
    };
    let mut forces = Vec::new();
    for _ in 0..400 {
        let out = model.evaluate(&input, &state);
        assert!(
            out.dissipated_power_w >= -1e-9,
            "passive contact: {}",
            out.dissipated_power_w
        );
        forces.push(out.force_n[0]);
        // As the contact component advances it: the extension integrates the slip, and the
        // anchor slides to hold the spring force within the capacity.
        let v = input.slip_velocity_m_per_s;
        let y = &mut state.spring_extension_m;
        for a in 0..2 {
            y[a] += v[a] * dt;
        }
        spring::slide_anchor(KT, y, cap, Coupling::PerAxis);
    }
    // The force opposes the slip, grows while sticking and ends on the capacity (eq. 6).
    assert!(forces[1] < 0.0 && forces[10] < forces[1]);
    assert!(
        (forces.last().unwrap() + cap).abs() < 1e-9 * cap,
        "{} vs {}",
        forces.last().unwrap(),
        cap
    );
}

fn wong_reece_model() -> WheelModel {
    let db = SoilDatabase::built_in().unwrap();
    let soil = db.get("lunar-nominal").unwrap().clone();
    let wheel = WongReeceWheel {
        radius_m: 0.25,
        width_m: 0.2,
        exit_angle_rad: 0.0,
        c1: 0.43,
        c2: 0.32,
        grousers: None,
        slip_sinkage: None,
        front_bulldozing: false,
        gravity_m_per_s2: 1.62,
    };
    let wr = WongReece::new(wheel, DEFAULT_QUADRATURE_POINTS).unwrap();
    WheelModel::WongReece(WongReeceModel::new(wr, soil, 0.0, 1e-3).unwrap())
}

#[test]
fn wong_reece_model_is_mirror_symmetric_in_reverse() {
    let m = wong_reece_model();
    let fwd = ContactInput {
        penetration_m: 0.02,
        spin_rate_rad_per_s: 4.0,
        forward_speed_m_per_s: 0.9,
        radius_m: 0.25,
        width_m: 0.2,
        slip_velocity_m_per_s: [0.9 - 1.0, 0.0],
        ..Default::default()
    };
    let rev = ContactInput {
        spin_rate_rad_per_s: -4.0,
        forward_speed_m_per_s: -0.9,
        slip_velocity_m_per_s: [-0.9 + 1.0, 0.0],
        ..fwd
    };
    let a = m.evaluate(&fwd, &WheelState::default());
    let b = m.evaluate(&rev, &WheelState::default());
    assert!(
        (a.force_n[0] + b.force_n[0]).abs() < 1e-9 && (a.force_n[2] - b.force_n[2]).abs() < 1e-9
    );
    assert!((a.axle_moment_nm + b.axle_moment_nm).abs() < 1e-9);
    assert!((a.slip - 0.1).abs() < 1e-12 && (b.slip + 0.1).abs() < 1e-12);
}

#[test]
fn wong_reece_model_power_matches_torque_and_drawbar_work() {
    // Steady driving: soil takes T ω − DP V from the wheel (the contact-point force and the
    // residual axle moment together must give exactly this), and it is positive.
    let m = wong_reece_model();
    let (v, w, r) = (0.8, 4.0, 0.25);
    let input = ContactInput {
        penetration_m: 0.02,
        spin_rate_rad_per_s: w,
        forward_speed_m_per_s: v,
        radius_m: r,
        width_m: 0.2,
        slip_velocity_m_per_s: [v - r * w, 0.0],
        ..Default::default()
    };
    let out = m.evaluate(&input, &WheelState::default());
    let total_moment = out.axle_moment_nm - r * out.force_n[0];
    let expected = -total_moment * w - out.force_n[0] * v;
    assert!((out.dissipated_power_w - expected).abs() < 1e-9 * expected.abs());
    assert!(out.dissipated_power_w > 0.0);
}

#[test]
fn no_contact_no_force() {
    let m = wong_reece_model();
    let out = m.evaluate(
        &ContactInput {
            penetration_m: -0.01,
            radius_m: 0.25,
            width_m: 0.2,
            ..Default::default()
        },
        &WheelState::default(),
    );
    assert_eq!(out.force_n, [0.0; 3]);
}

/// The Wong-Reece model's input for a wheel with axle speed `v` and rim speed `u` at 2 cm.
fn rolling_input(v: f64, u: f64) -> ContactInput {
    ContactInput {
        penetration_m: 0.02,
        spin_rate_rad_per_s: u / 0.25,
        forward_speed_m_per_s: v,
        radius_m: 0.25,
        width_m: 0.2,
        slip_velocity_m_per_s: [v - u, 0.0],
        ..Default::default()
    }
}

#[test]
fn wong_reece_wheel_at_rest_is_carried_by_normal_stress_alone() {
    // Wong-Reece shear is the displacement a rolling rim accumulates; a wheel at rest has none,
    // so it feels only the normal force, and that is the static (zero-slip) one.
    let m = wong_reece_model();
    let rest = m.evaluate(&rolling_input(0.0, 0.0), &WheelState::default());
    assert_eq!(rest.force_n[0], 0.0);
    assert_eq!(rest.force_n[1], 0.0);
    assert_eq!(rest.axle_moment_nm, 0.0);
    assert!(rest.force_n[2] > 0.0);
    assert_eq!(rest.dissipated_power_w, 0.0);
    // At 1 mm/s (the rest speed) and above, the forces are Wong-Reece's unchanged: the model at
    // 2 mm/s is the model at 2 m/s scaled in speed (slip is a ratio of speeds).
    let slow = m.evaluate(&rolling_input(0.0018, 0.002), &WheelState::default());
    let fast = m.evaluate(&rolling_input(1.8, 2.0), &WheelState::default());
    for k in 0..3 {
        assert!((slow.force_n[k] - fast.force_n[k]).abs() < 1e-9 * fast.force_n[2]);
    }
    assert!((slow.axle_moment_nm - fast.axle_moment_nm).abs() < 1e-9 * fast.force_n[2]);
}

#[test]
fn wong_reece_forces_are_continuous_through_a_reversal() {
    // Creeping through zero speed (a wheel rocking at rest, a rover reversing) the forces must
    // not jump, or an explicit integrator chatters between the two branches. Sweep the rim speed
    // through zero at a fixed 20 % slip-like ratio and bound the change per step by the
    // smoothstep's largest slope (1.5 per unit of speed/rest speed) times the full force.
    let m = wong_reece_model();
    let full = m.evaluate(&rolling_input(0.8, 1.0), &WheelState::default());
    let scale = full.force_n[0].abs().max(full.axle_moment_nm.abs()) + full.force_n[2];
    let du = 1e-5; // 1 % of the rest speed per step
    let mut prev = m.evaluate(&rolling_input(-0.8 * 2e-3, -2e-3), &WheelState::default());
    let mut u = -2e-3 + du;
    while u <= 2e-3 {
        let now = m.evaluate(&rolling_input(0.8 * u, u), &WheelState::default());
        let jump = (now.force_n[0] - prev.force_n[0])
            .abs()
            .max((now.axle_moment_nm - prev.axle_moment_nm).abs())
            .max((now.force_n[2] - prev.force_n[2]).abs());
        assert!(
            jump < 1.5 * (du / 1e-3) * scale * 1.01,
            "jump {jump} at u = {u}"
        );
        prev = now;
        u += du;
    }
}

#[test]
fn wong_reece_forces_are_continuous_all_around_the_speed_plane() {
    // Round the circle |(V, rω)| = 0.5 m/s (above the rest speed) through all four quadrants,
    // including the two where the wheel spins against its travel (outside the law's slip range,
    // where the model blends its two saturated limits). A smooth force changes per step by at
    // most its slope times the step; a jump would be a step of the order of the force itself.
    let m = wong_reece_model();
    let full = m.evaluate(&rolling_input(0.8, 1.0), &WheelState::default());
    let scale = full.force_n[2];
    let n = 20_000;
    let dphi = std::f64::consts::TAU / n as f64;
    let at = |k: usize| {
        let phi = k as f64 * dphi;
        m.evaluate(
            &rolling_input(0.5 * phi.cos(), 0.5 * phi.sin()),
            &WheelState::default(),
        )
    };
    let mut prev = at(0);
    let mut steepest: f64 = 0.0;
    for k in 1..=n {
        let now = at(k);
        let jump = (now.force_n[0] - prev.force_n[0])
            .abs()
            .max((now.axle_moment_nm - prev.axle_moment_nm).abs() / 0.25)
            .max((now.force_n[2] - prev.force_n[2]).abs());
        steepest = steepest.max(jump / (dphi * scale));
        prev = now;
    }
    println!("steepest change: {steepest:.3} × the normal force per radian");
    // Measured 4.5 per radian when written (the slip ratio's own slope near |V| = |rω|); a
    // jump of even 1 % of the normal force in one step would read 32.
    assert!(steepest < 10.0, "steepest {steepest}");
}
