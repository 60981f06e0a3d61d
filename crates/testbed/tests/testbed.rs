//! The dynamic single-wheel testbed at steady state agrees with the steady-state solver
//! (`roverdyn_terramechanics::testbed::sweep`) at the same slip and load (issue 5 item 5).
//!
//! The two are independent routes to the same balance: the solver finds the sinkage by Brent's
//! method on W(θ1) = load; the rig lets the wheel sink under its weight through the contact
//! pipeline (projection, contact frame, wrench at the port, multibody dynamics) and reads the
//! drawbar pull and torque off the servos that impose the slip. The compliant models (the
//! seed's hybrid model and Coulomb friction) are checked against their closed-form steady state.

use roverdyn_contact::wheel_model::{HybridSpec, RigidSpec, WheelModelSpec, WongReeceSpec};
use roverdyn_terramechanics::laws::grousers::Grousers;
use roverdyn_terramechanics::laws::slip_sinkage::SlipSinkage;
use roverdyn_terramechanics::models::tangential_spring::KelvinVoigt;
use roverdyn_terramechanics::testbed::sweep_at_slip_angle;
use roverdyn_terramechanics::wong_reece::{DEFAULT_QUADRATURE_POINTS, WongReece, WongReeceWheel};
use roverdyn_terramechanics::{PressureSinkage, Soil, SoilDatabase};
use roverdyn_testbed::{DynamicTestPoint, DynamicTestbed, dynamic_wheel_test};

/// The Wong-Reece options the tests vary; the default has none of them.
#[derive(Debug, Clone, Copy, Default)]
struct WongReeceOptions {
    grousers: Option<Grousers>,
    slip_sinkage: Option<SlipSinkage>,
    front_bulldozing: bool,
}

/// The rig's Wong-Reece wheel on `soil` with its published c1, c2 and `options`.
fn wong_reece(soil: &Soil, options: WongReeceOptions) -> WheelModelSpec {
    WheelModelSpec::WongReece(WongReeceSpec {
        grousers: options.grousers,
        slip_sinkage: options.slip_sinkage,
        front_bulldozing: options.front_bulldozing,
        ..WongReeceSpec::published(soil.clone()).expect("the soil has published c1 and c2")
    })
}

/// Runs the Wong-Reece rig on `soil` with `options` at `slips` and compares each steady state
/// with the solver at the slip the rig measured, after `duration_s` per slip.
fn assert_rig_matches_solver(
    soil: &Soil,
    options: WongReeceOptions,
    duration_s: f64,
    slips: &[f64],
) {
    assert_rig_matches_solver_at(soil, options, duration_s, 0.0, slips);
}

/// [`assert_rig_matches_solver`] with the wheel yawed to slip angle `beta` [rad].
fn assert_rig_matches_solver_at(
    soil: &Soil,
    options: WongReeceOptions,
    duration_s: f64,
    beta: f64,
    slips: &[f64],
) {
    let (r, b, load) = (0.15, 0.1, 100.0);
    let mut rig = DynamicTestbed::with_model(r, b, load, wong_reece(soil, options));
    rig.duration_s = duration_s;
    rig.slip_angle_rad = beta;
    let dynamic = dynamic_wheel_test(&rig, slips).unwrap();
    for d in &dynamic {
        assert!(
            d.settled(load),
            "slip {}: spread {} N",
            d.slip,
            d.drawbar_pull_spread_n
        );
    }
    let wr = WongReece::new(
        WongReeceWheel {
            radius_m: r,
            width_m: b,
            exit_angle_rad: 0.0,
            c1: soil.c1.unwrap(),
            c2: soil.c2.unwrap(),
            grousers: options.grousers,
            slip_sinkage: options.slip_sinkage,
            front_bulldozing: options.front_bulldozing,
            gravity_m_per_s2: 9.81,
        },
        DEFAULT_QUADRATURE_POINTS,
    )
    .unwrap();
    for d in &dynamic {
        let s = sweep_at_slip_angle(&wr, soil, load, beta, &[d.slip], 1).unwrap()[0];
        println!(
            "slip {:+.4} (target {:+.2}): sinkage {:.6} / {:.6} m, DP {:.4} / {:.4} N, T {:.5} / {:.5} N·m, Fn {:.4} N, residual {:.2e} J of {:.3} J dissipated",
            d.slip,
            d.slip_target,
            d.sinkage_m,
            s.sinkage_m,
            d.drawbar_pull_n,
            s.drawbar_pull_n,
            d.torque_nm,
            s.torque_nm,
            d.normal_force_n,
            d.max_energy_residual_j,
            d.dissipated_j
        );
        println!(
            "  rel diff: sinkage {:.2e}, DP/W {:.2e}, Fy/W {:.2e} (Fy {:.4} N), T/(W r) {:.2e}, slip {:.2e}",
            (d.sinkage_m - s.sinkage_m) / s.sinkage_m,
            (d.drawbar_pull_n - s.drawbar_pull_n) / load,
            (d.lateral_force_n - s.lateral_force_n) / load,
            s.lateral_force_n,
            (d.torque_nm - s.torque_nm) / (load * r),
            d.slip - d.slip_target
        );
        // The PI servos remove the slip offset; what remains is the decaying transient of the
        // slowest rig mode (the skid case: 5e-6 in slip, 4e-7 in sinkage at the averaging
        // window). The solver's own load tolerance is 1e-9 W. The bounds leave a factor ~20.
        assert!((d.slip - d.slip_target).abs() < 1e-4);
        assert!((d.sinkage_m - s.sinkage_m).abs() < 1e-5 * s.sinkage_m);
        assert!((d.drawbar_pull_n - s.drawbar_pull_n).abs() < 1e-5 * load);
        assert!((d.torque_nm - s.torque_nm).abs() < 1e-5 * load * r);
        assert!((d.lateral_force_n - s.lateral_force_n).abs() < 1e-5 * load);
        assert!((d.normal_force_n - load).abs() < 1e-5 * load);
        // The audit closes through the soil's dissipation: residual ≪ energy dissipated.
        assert!(d.max_energy_residual_j < 1e-6 * d.dissipated_j);
    }
}

fn dry_sand() -> Soil {
    SoilDatabase::built_in()
        .unwrap()
        .get("dry-sand")
        .unwrap()
        .clone()
}

#[test]
fn dynamic_rig_reaches_the_steady_state_solver() {
    assert_rig_matches_solver(
        &dry_sand(),
        WongReeceOptions::default(),
        2.0,
        &[0.1, 0.4, -0.2],
    );
}

/// The rig passes grousers and slip-sinkage to its wheel, so it stays comparable with the
/// solver. The inputs are illustrative, not fitted: 1 cm grousers sheared at half their height
/// and N = n0 + 0.5 i (skid: n0 + 0.3 |i|); both routes use the same values.
///
/// The exponent follows the instantaneous slip, so the vertical force depends on the spin and
/// couples the vertical mode to the drive servo: the slowest transient decays more slowly than
/// without slip-sinkage (at 2 s, i = 0.1 is still 3.4e-6 off in sinkage, against 7e-9 without;
/// a factor 3 inside the bound), hence 4 s per slip, after which the rig and the solver agree
/// to 1e-10 and the bounds above keep their margin. At i = 0.4 this coupling
/// is unstable on this rig (a limit cycle of ±0.02 in slip and ±5 N in normal force,
/// independent of the step), so there is no steady state to compare; that slip is left out.
#[test]
fn dynamic_rig_with_grousers_and_slip_sinkage_reaches_the_solver() {
    let options = WongReeceOptions {
        grousers: Some(Grousers {
            height_m: 0.01,
            shear_height_fraction: 0.5,
        }),
        slip_sinkage: Some(SlipSinkage { n1: 0.5, n2: 0.3 }),
        front_bulldozing: false,
    };
    assert_rig_matches_solver(&dry_sand(), options, 4.0, &[0.1, 0.3, -0.2]);
}

/// Under a slip angle the yawed wheel's lateral force, read off the lateral servo, is the
/// solver's (Ishigami et al. 2007: lateral shear plus side bulldozing, which needs a density;
/// 1600 kg/m³ is a test value, not a published one for this sand), and so are its drawbar pull,
/// torque and sinkage: the contact frame, the slip-angle convention and the lateral wrench agree
/// between the two routes. Both signs of β, driving and skidding.
#[test]
fn dynamic_rig_under_a_slip_angle_reaches_the_solver() {
    let mut soil = dry_sand();
    soil.density_kg_per_m3 = Some(1600.0);
    for beta_deg in [5.0_f64, -10.0] {
        assert_rig_matches_solver_at(
            &soil,
            WongReeceOptions::default(),
            2.0,
            beta_deg.to_radians(),
            &[0.2, -0.1],
        );
    }
}

/// The limit cycle of slip-sinkage at high slip (above) is reported, not averaged silently.
#[test]
fn a_rig_that_does_not_settle_says_so() {
    let mut rig = DynamicTestbed::with_model(
        0.15,
        0.1,
        100.0,
        wong_reece(
            &dry_sand(),
            WongReeceOptions {
                grousers: None,
                slip_sinkage: Some(SlipSinkage { n1: 0.5, n2: 0.3 }),
                front_bulldozing: false,
            },
        ),
    );
    // The cycle grows out of the start-up transient (0.1 N of spread at 2 s) to its full size
    // by 4 s (8.0 N at 4 s and 8.0 N at 8 s): 80 times the 0.1 N that `settled` allows.
    rig.duration_s = 4.0;
    let d = dynamic_wheel_test(&rig, &[0.4]).unwrap()[0];
    println!("spread {} N", d.drawbar_pull_spread_n);
    assert!(!d.settled(100.0));
}

/// Spring stiffness of the compliant models' tests: static deflection W / k = 1 mm under 100 N.
const K_N_PER_M: f64 = 1e5;

/// Springs damped critically for the mass they move: the normal one carries the rig's vertical
/// mass W / g; the tangential one turns the wheel, whose inertia reflected to the rim is
/// I / r² = ½ m_wheel = 0.1 W / g on this rig. (Damping critical for the larger mass would put
/// the tangential mode's rate d / m ≈ 2000 s⁻¹ near RK4's stability limit at 1 ms.)
fn springs(load: f64) -> (KelvinVoigt, KelvinVoigt) {
    let critical = |m: f64| KelvinVoigt {
        stiffness_n_per_m: K_N_PER_M,
        damping_n_s_per_m: 2.0 * (K_N_PER_M * m).sqrt(),
    };
    (critical(load / 9.81), critical(0.1 * load / 9.81))
}

/// Steady state of a capped-spring model on the rig at any slip ≠ 0: the tangential spring
/// stretches at the slip velocity V − rω until its force reaches the capacity, then its anchor
/// slides, so the drawbar pull is ± the capacity, the torque is that force on the lever arm r
/// (the forces act at the contact point on the wheel's surface, the rim point deepest in the
/// ground, at distance r from the axle), and the sinkage is the static deflection W / k.
fn assert_capped_steady_state(points: &[DynamicTestPoint], load: f64, r: f64, capacity_n: f64) {
    for d in points {
        let expected = capacity_n * d.slip_target.signum();
        let lever = r;
        println!(
            "slip {:+.3}: DP {:.6} (expected {expected:.6}) N, T {:.6} (expected {:.6}) N·m, z {:.3e} m, Fn {:.5} N",
            d.slip_target,
            d.drawbar_pull_n,
            d.torque_nm,
            expected * lever,
            d.sinkage_m,
            d.normal_force_n
        );
        println!(
            "  residual {:.3e} J of {:.4} J dissipated",
            d.max_energy_residual_j, d.dissipated_j
        );
        // Once saturated the force is the capacity exactly; what remains is the servos' and the
        // vertical mode's decaying transient, as in the Wong-Reece rig test above (bound 1e-5 W).
        assert!((d.drawbar_pull_n - expected).abs() < 1e-5 * load);
        assert!((d.torque_nm - expected * lever).abs() < 1e-5 * load * r);
        assert!((d.sinkage_m - load / K_N_PER_M).abs() < 1e-5 * load / K_N_PER_M);
        assert!((d.normal_force_n - load).abs() < 1e-5 * load);
        assert!((d.slip - d.slip_target).abs() < 1e-4);
        // The sliding anchors' dissipation closes the audit, up to the step error of the stiff
        // spring modes and of stick-slip switching at step ends: measured at most 1.4e-6 of
        // the dissipation at 1 ms, 2.3e-7 at 0.5 ms, 1e-8 at 0.25 ms (it converges with the
        // step). The bound 1e-5 leaves a factor 7 at the rig's 1 ms.
        assert!(d.max_energy_residual_j < 1e-5 * d.dissipated_j);
    }
}

#[test]
fn hybrid_rig_pulls_with_the_seeds_shear_capacity() {
    let soil = SoilDatabase::built_in()
        .unwrap()
        .get("dry-sand")
        .unwrap()
        .clone();
    let (r, b, load) = (0.15, 0.1, 100.0);
    let (normal, tangential) = springs(load);
    let mut rig = DynamicTestbed::with_model(
        r,
        b,
        load,
        WheelModelSpec::Hybrid(HybridSpec {
            soil: soil.clone(),
            normal,
            tangential,
        }),
    );
    rig.duration_s = 2.0;
    let points = dynamic_wheel_test(&rig, &[0.2, 0.5, -0.3]).unwrap();
    // Seed eq. (6) with A from Bekker's sinkage (C.10) written out here, independently of the
    // crate: z = [3W / ((3 − n)(kc/b + kφ) b √D)]^(2/(2n+1)), θ1 = acos(1 − z/r), A = b r θ1.
    let PressureSinkage::Bekker {
        kc_n_per_m_n_plus_1: kc,
        kphi_n_per_m_n_plus_2: kphi,
    } = soil.pressure
    else {
        panic!("dry-sand is in Bekker form");
    };
    let n = soil.n;
    let z = (3.0 * load / ((3.0 - n) * (kc / b + kphi) * b * (2.0 * r).sqrt()))
        .powf(2.0 / (2.0 * n + 1.0));
    let area = b * r * (1.0 - z / r).acos();
    let capacity = soil.cohesion_pa * area + load * soil.friction_angle_rad.tan();
    assert_capped_steady_state(&points, load, r, capacity);
}

#[test]
fn rigid_rig_pulls_with_coulomb_friction() {
    let (r, b, load, mu) = (0.15, 0.1, 100.0, 0.6);
    let (normal, tangential) = springs(load);
    let mut rig = DynamicTestbed::with_model(
        r,
        b,
        load,
        WheelModelSpec::Rigid(RigidSpec {
            normal,
            tangential,
            friction_coefficient: mu,
        }),
    );
    rig.duration_s = 2.0;
    let points = dynamic_wheel_test(&rig, &[0.1, -0.1]).unwrap();
    assert_capped_steady_state(&points, load, r, mu * load);
}
