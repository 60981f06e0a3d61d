//! Property tests of the Wong-Reece wheel: non-negative stresses, Mohr-Coulomb bound, vertical
//! balance at every solution, drawbar pull rising with slip at small slip, skid and multi-pass.

use proptest::prelude::*;
use roverdyn_terramechanics::testbed;
use roverdyn_terramechanics::wong_reece::{
    DEFAULT_QUADRATURE_POINTS, Operating, WongReece, WongReeceWheel,
};
use roverdyn_terramechanics::{Soil, SoilDatabase, SoilMemory, TerraError};

fn wheel(radius_m: f64, width_m: f64) -> WongReece {
    WongReece::new(
        WongReeceWheel {
            radius_m,
            width_m,
            exit_angle_rad: 0.0,
            c1: 0.43,
            c2: 0.32,
            grousers: None,
            slip_sinkage: None,
            front_bulldozing: false,
            gravity_m_per_s2: 9.81,
        },
        DEFAULT_QUADRATURE_POINTS,
    )
    .unwrap()
}

fn soils() -> Vec<Soil> {
    SoilDatabase::built_in().unwrap().iter().cloned().collect()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    #[test]
    fn stresses_are_non_negative_and_within_mohr_coulomb(
        soil_index in 0usize..64, slip in -1.0f64..1.0, theta1 in 0.01f64..1.5, frac in 0.0f64..1.0,
    ) {
        let all = soils();
        let soil = &all[soil_index % all.len()];
        let m = wheel(0.2, 0.15);
        let op = Operating { slip, slip_angle_rad: 0.0 };
        let theta = frac * theta1;
        let s = m.rim_stress(soil, op, &SoilMemory::default(), theta1, theta);
        prop_assert!(s.normal_pa >= 0.0 && s.normal_pa.is_finite());
        // |τ| ≤ c + σ tan φ (C.1) up to rounding.
        prop_assert!(s.shear_pa.abs() <= s.shear_strength_pa * (1.0 + 1e-12));
    }

    #[test]
    fn vertical_balance_holds_at_every_solution(
        soil_index in 0usize..64, slip in -0.9f64..0.9, load in 20.0f64..400.0,
    ) {
        let all = soils();
        let soil = &all[soil_index % all.len()];
        let m = wheel(0.25, 0.2);
        match m.solve(soil, Operating { slip, slip_angle_rad: 0.0 }, &SoilMemory::default(), load) {
            Ok(f) => {
                // The root finder's load tolerance is 1e-9 relative.
                prop_assert!((f.vertical_n - load).abs() <= 1e-8 * load, "W = {} vs {}", f.vertical_n, load);
                prop_assert!(f.sinkage_m > 0.0 && f.sinkage_m <= 0.25);
                prop_assert!(f.drawbar_pull_n.is_finite() && f.torque_nm.is_finite());
            }
            Err(TerraError::LoadNotBearable { .. }) => {}
            Err(e) => prop_assert!(false, "unexpected error {e}"),
        }
    }
}

#[test]
fn drawbar_pull_rises_with_slip_at_small_slip() {
    // With c2 = 0 the stress peak does not move with slip and DP must rise with slip on every
    // soil (more shear displacement, same sinkage law). With Wong & Reece's c2 = 0.32 the peak
    // moves forward and adds compaction resistance; the property is checked there on the sands
    // that c1, c2 were measured on (Wong & Reece 1967).
    let mut sand_c2 = wheel(0.25, 0.2).wheel().clone();
    sand_c2.c2 = 0.0;
    let flat = WongReece::new(sand_c2, DEFAULT_QUADRATURE_POINTS).unwrap();
    let wr = wheel(0.25, 0.2);
    let slips = [0.0, 0.02, 0.05, 0.1, 0.15, 0.2];
    for soil in soils() {
        let mut models = vec![&flat];
        if soil.c2.is_some() {
            models.push(&wr);
        }
        for m in models {
            let pts = testbed::sweep(m, &soil, 300.0, &slips, 1).unwrap();
            for w in pts.windows(2) {
                assert!(
                    w[1].drawbar_pull_n > w[0].drawbar_pull_n,
                    "{}: DP not rising between {} and {}",
                    soil.name,
                    w[0].slip,
                    w[1].slip
                );
                assert!(
                    w[1].torque_nm > w[0].torque_nm,
                    "{}: torque not rising",
                    soil.name
                );
            }
        }
    }
}

#[test]
fn braking_gives_negative_torque_and_drawbar_pull() {
    // A skidding wheel is dragged: the soil shear opposes the rim, so the torque is negative
    // (braking torque) and the drawbar pull is a drag.
    let soil = SoilDatabase::built_in()
        .unwrap()
        .get("dry-sand")
        .unwrap()
        .clone();
    let m = wheel(0.25, 0.2);
    let f = m
        .solve(
            &soil,
            Operating {
                slip: -0.3,
                slip_angle_rad: 0.0,
            },
            &SoilMemory::default(),
            300.0,
        )
        .unwrap();
    assert!(f.torque_nm < 0.0 && f.drawbar_pull_n < 0.0, "{f:?}");
    let locked = m
        .solve(
            &soil,
            Operating {
                slip: -1.0,
                slip_angle_rad: 0.0,
            },
            &SoilMemory::default(),
            300.0,
        )
        .unwrap();
    assert!(locked.torque_nm < f.torque_nm && locked.drawbar_pull_n.is_finite());
}

#[test]
fn second_pass_sinks_deeper_and_reloading_stiffness_limits_it() {
    // Multi-pass (C.4): on the rut of the first pass the wheel sinks at least as deep. On fully
    // plastic soil (no ku: vertical reloading line) the rut carries nothing above its floor; a
    // finite reloading slope ku makes the rut floor carry load earlier, so the extra sinkage
    // must be smaller than on plastic soil.
    let mut soil = SoilDatabase::built_in()
        .unwrap()
        .get("lunar-nominal")
        .unwrap()
        .clone();
    let m = wheel(0.25, 0.2);
    let first = testbed::sweep(&m, &soil, 300.0, &[0.1], 1).unwrap()[0];
    let plastic = testbed::sweep(&m, &soil, 300.0, &[0.1], 2).unwrap()[0];
    assert!(plastic.sinkage_m > first.sinkage_m);
    // ku = 10 pu/zu: the reloading line reaches zero pressure at 0.9 zu.
    let pu = soil.modulus(0.2) * first.sinkage_m.powf(soil.n);
    soil.ku_pa_per_m = Some(10.0 * pu / first.sinkage_m);
    let elastic = testbed::sweep(&m, &soil, 300.0, &[0.1], 2).unwrap()[0];
    assert!(
        elastic.sinkage_m > first.sinkage_m && elastic.sinkage_m < plastic.sinkage_m,
        "{first:?} {elastic:?} {plastic:?}"
    );
}

#[test]
fn lateral_force_opposes_the_slip_angle_and_grows_with_it() {
    let soil = SoilDatabase::built_in()
        .unwrap()
        .get("lunar-nominal")
        .unwrap()
        .clone();
    let m = wheel(0.25, 0.2);
    let mem = SoilMemory::default();
    let f = |beta: f64| {
        m.forces_at_sinkage(
            &soil,
            Operating {
                slip: 0.1,
                slip_angle_rad: beta,
            },
            &mem,
            0.02,
        )
        .lateral_n
    };
    assert_eq!(f(0.0), 0.0);
    assert!(f(0.1) < 0.0 && f(0.2) < f(0.1));
    assert!((f(-0.1) + f(0.1)).abs() < 1e-9 * f(0.1).abs());
}

#[test]
fn grousers_raise_thrust_and_slip_sinkage_deepens_the_rut() {
    use roverdyn_terramechanics::laws::grousers::Grousers;
    use roverdyn_terramechanics::laws::slip_sinkage::SlipSinkage;
    let soil = SoilDatabase::built_in()
        .unwrap()
        .get("dry-sand")
        .unwrap()
        .clone();
    let base = wheel(0.25, 0.2);
    let mut spec = base.wheel().clone();
    spec.grousers = Some(Grousers {
        height_m: 0.01,
        shear_height_fraction: 1.0,
    });
    let grousered = WongReece::new(spec.clone(), DEFAULT_QUADRATURE_POINTS).unwrap();
    let op = Operating {
        slip: 0.05,
        slip_angle_rad: 0.0,
    };
    let mem = SoilMemory::default();
    let a = base.solve(&soil, op, &mem, 300.0).unwrap();
    let b = grousered.solve(&soil, op, &mem, 300.0).unwrap();
    assert!(b.thrust_n > a.thrust_n);
    spec.grousers = None;
    spec.slip_sinkage = Some(SlipSinkage { n1: 0.5, n2: 0.0 });
    // With k z^N and z < 1 m, a larger N needs a deeper rut for the same load.
    let ss = WongReece::new(spec, DEFAULT_QUADRATURE_POINTS).unwrap();
    let c = ss
        .solve(
            &soil,
            Operating {
                slip: 0.5,
                slip_angle_rad: 0.0,
            },
            &mem,
            300.0,
        )
        .unwrap();
    let d = base
        .solve(
            &soil,
            Operating {
                slip: 0.5,
                slip_angle_rad: 0.0,
            },
            &mem,
            300.0,
        )
        .unwrap();
    assert!(c.sinkage_m > d.sinkage_m);
}

#[test]
fn overload_and_bad_slip_are_errors() {
    let soil = SoilDatabase::built_in()
        .unwrap()
        .get("snow-us")
        .unwrap()
        .clone();
    let m = wheel(0.1, 0.05);
    assert!(matches!(
        m.solve(&soil, Operating::default(), &SoilMemory::default(), 1e6),
        Err(TerraError::LoadNotBearable { .. })
    ));
    assert!(testbed::sweep(&m, &soil, 10.0, &[1.5], 1).is_err());
    assert!(testbed::sweep(&m, &soil, 10.0, &[f64::NAN], 1).is_err());
}
