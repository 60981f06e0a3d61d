//! Multi-pass terrain memory in the dynamic simulation (issue 5, item 2; seed eq. C.4).
//!
//! Rig: one carriage on a horizontal prismatic joint carries two identical wong-reece wheels in
//! line, `SPACING_M` apart, each on its own free vertical slider (its weight is the load) and
//! revolute axle. PI velocity servos hold the carriage speed and both wheels' spin at the same
//! slip. The rear wheel rolls in the front wheel's rut through the section's shared terrain
//! memory, so at steady state the front wheel is the first pass and the rear wheel the second.
//!
//! Reference: the steady-state solver `roverdyn_terramechanics::testbed::sweep` with
//! `passes = 1` and `passes = 2` at the same load and slip: an independent route (Brent's method
//! on the vertical balance with the rut of a solved first pass) to the same two balances.

mod common;

use common::rig::{Rig, mean};
use common::*;
use nalgebra::Vector3;
use roverdyn_contact::{ContactSection, InteractionModel, WheelContact};
use roverdyn_geometry::shapes::WheelSurface;
use roverdyn_geometry::wheel::Sphere;
use roverdyn_multibody::Model;
use roverdyn_sim::{TimeSeries, simulate_assembly};
use roverdyn_spatial::Pose;
use roverdyn_terramechanics::models::wong_reece_model::WongReeceModel;
use roverdyn_terramechanics::testbed::{TestPoint, sweep};
use roverdyn_terramechanics::wong_reece::{DEFAULT_QUADRATURE_POINTS, WongReece, WongReeceWheel};
use roverdyn_terramechanics::{Soil, SoilDatabase};
use std::path::Path;

const R: f64 = 0.15;
const B: f64 = 0.1;
const LOAD: f64 = 100.0;
const SPEED: f64 = 0.2;
const SLIP: f64 = 0.1;
const SPACING_M: f64 = 0.35;
const CELL_M: f64 = 0.01;
const WHEELS: [&str; 2] = ["front", "rear"];
const RIG: Rig = Rig {
    radius_m: R,
    load_n: LOAD,
    speed_m_per_s: SPEED,
    slip: SLIP,
    spacing_m: SPACING_M,
};

fn dry_sand() -> Soil {
    SoilDatabase::built_in()
        .unwrap()
        .get("dry-sand")
        .unwrap()
        .clone()
}

fn wong_reece(soil: &Soil) -> WongReece {
    WongReece::new(
        WongReeceWheel {
            radius_m: R,
            width_m: B,
            exit_angle_rad: 0.0,
            c1: soil.c1.unwrap(),
            c2: soil.c2.unwrap(),
            grousers: None,
            slip_sinkage: None,
            front_bulldozing: false,
            gravity_m_per_s2: G,
        },
        DEFAULT_QUADRATURE_POINTS,
    )
    .unwrap()
}

/// Critical damping of each wheel's vertical mode on the soil's secant stiffness
/// `(n + ½) W / z` (Bekker's W ∝ z^(n+½), seed C.10); it does no work at steady state.
fn normal_damping(soil: &Soil, first: &TestPoint) -> f64 {
    let k = (soil.n + 0.5) * LOAD / first.sinkage_m;
    2.0 * (k * LOAD / G).sqrt()
}

/// Both wheels as built by hand, sharing a rut map of cell side `memory_cell_m` if given (the
/// wheels take user ids 0, 1, … in order).
fn wheels_by_api(
    model: &Model,
    names: &[&str],
    soil: &Soil,
    memory_cell_m: Option<f64>,
) -> Vec<WheelContact> {
    let wr = wong_reece(soil);
    let first = sweep(&wr, soil, LOAD, &[SLIP], 1).unwrap()[0];
    let x_bs = Pose::from_axis_angle(&Vector3::x_axis(), -std::f64::consts::FRAC_PI_2);
    names
        .iter()
        .enumerate()
        .map(|(user, w)| {
            let m =
                WongReeceModel::new(wr.clone(), soil.clone(), normal_damping(soil, &first), 1e-3)
                    .unwrap();
            let mut c = WheelContact::new(
                format!("wheel_{w}_contact"),
                model,
                &format!("wheel_{w}"),
                x_bs,
                WheelSurface::Sphere(Sphere { radius_m: R }),
                R,
                B,
            )
            .unwrap();
            c.set_rest_speed(1e-3);
            c.add_surface(
                "terrain",
                plane(0.0),
                Pose::identity(),
                InteractionModel::wong_reece(m),
            );
            if let Some(cell_m) = memory_cell_m {
                c.set_terrain_memory("terrain", cell_m, user).unwrap();
            }
            c
        })
        .collect()
}

/// Runs the rig for `duration_s`, starting with both wheels just touching.
fn run(model: &Model, wheels: Vec<WheelContact>, duration_s: f64) -> TimeSeries {
    RIG.run(model, &WHEELS, wheels, duration_s, f64::INFINITY)
        .series
}

/// Steady-state figures of one wheel over `[from, to]`.
#[derive(Debug, Clone, Copy)]
struct Measured {
    sinkage_m: f64,
    drawbar_pull_n: f64,
    torque_nm: f64,
    rut_depth_m: f64,
}

fn measure(s: &TimeSeries, w: &str, from: f64, to: f64) -> Measured {
    let c = format!("wheel_{w}_contact.terrain");
    Measured {
        sinkage_m: mean(s, &format!("{c}.penetration_m"), from, to),
        drawbar_pull_n: mean(s, &format!("{c}.longitudinal_force_n"), from, to),
        torque_nm: mean(s, &format!("drive_{w}.effort"), from, to),
        rut_depth_m: s
            .column(&format!("{c}.rut_depth_m"))
            .map_or(0.0, |_| mean(s, &format!("{c}.rut_depth_m"), from, to)),
    }
}

/// The rear wheel enters the front wheel's steady rut `SPACING_M / SPEED` = 1.75 s after the
/// front wheel settles (≈ 0.5 s); 4 s leaves it 1.75 s to settle before the last 0.5 s.
const DURATION_S: f64 = 4.0;

fn compare(label: &str, m: Measured, s: &TestPoint) -> (f64, f64, f64) {
    let dz = (m.sinkage_m - s.sinkage_m) / s.sinkage_m;
    let ddp = (m.drawbar_pull_n - s.drawbar_pull_n) / LOAD;
    let dt = (m.torque_nm - s.torque_nm) / (LOAD * R);
    println!(
        "{label}: sinkage {:.6} / {:.6} m ({dz:+.2e}), DP {:.4} / {:.4} N ({ddp:+.2e} W), \
         T {:.5} / {:.5} N·m ({dt:+.2e} W r), rut {:.6} m, resistance (solver) {:.4} N",
        m.sinkage_m,
        s.sinkage_m,
        m.drawbar_pull_n,
        s.drawbar_pull_n,
        m.torque_nm,
        s.torque_nm,
        m.rut_depth_m,
        s.resistance_n
    );
    (dz.abs(), ddp.abs(), dt.abs())
}

/// Runs the rig on `soil` with memory and checks both wheels against the solver's passes.
fn second_pass_matches_the_solver(soil: &Soil) -> (Measured, Measured, TestPoint, TestPoint) {
    let model = RIG.model(&WHEELS);
    let wheels = wheels_by_api(&model, &WHEELS, soil, Some(CELL_M));
    let out = RIG.run(&model, &WHEELS, wheels, DURATION_S, f64::INFINITY);
    // Energy: the rut changes the soil's state, not a stored energy; the soil dissipates all
    // the power it takes, so the assembly audit closes on a rut as on virgin soil. RK4 at 1 ms:
    // the residual is integration error, bounded (as in the sim crate's testbed) by 1e-6 of the
    // energy dissipated.
    let (res, diss) = audit(&out);
    println!("audit: residual {res:.3e} J of {diss:.3} J dissipated");
    assert!(res < 1e-6 * diss, "residual {res} J vs dissipated {diss} J");
    let s = out.series;
    let wr = wong_reece(soil);
    let pass1 = sweep(&wr, soil, LOAD, &[SLIP], 1).unwrap()[0];
    let pass2 = sweep(&wr, soil, LOAD, &[SLIP], 2).unwrap()[0];
    let (from, to) = (DURATION_S - 0.5, DURATION_S);
    let front = measure(&s, "front", from, to);
    let rear = measure(&s, "rear", from, to);
    // The same window one second earlier, as a measure of the remaining transient.
    let rear_early = measure(&s, "rear", from - 1.0, to - 1.0);
    println!(
        "rear sinkage drift over 1 s: {:.2e}",
        (rear.sinkage_m - rear_early.sinkage_m) / rear.sinkage_m
    );
    let e1 = compare("front (pass 1)", front, &pass1);
    let e2 = compare("rear (pass 2)", rear, &pass2);
    println!("errors pass1 {e1:?} pass2 {e2:?}");
    (front, rear, pass1, pass2)
}

/// Relative bounds on the comparison with the solver. The rig's remaining transient decays
/// (critically damped vertical mode, PI servos): the rear wheel's mean sinkage moved by 7.6e-6
/// (relative) between the last two 0.5 s windows one second apart, and its error against the
/// solver is 3.9e-6, the same order, i.e. transient, not model, error (the front wheel, settled
/// 3 s longer, agrees to 2e-9). The bounds are 5e-5 of the sinkage, of W for the drawbar pull and
/// of W r for the torque: a factor ≥ 6 above the measured drift. The solver's own tolerance is
/// 1e-9 W and the rut cells store the accepted sinkage exactly, so nothing else enters.
const TOL: f64 = 5e-5;

fn assert_close(label: &str, e: (f64, f64, f64)) {
    assert!(
        e.0 < TOL && e.1 < TOL && e.2 < TOL,
        "{label}: relative errors (sinkage, DP/W, T/(W r)) = {e:?}"
    );
}

#[test]
fn on_plastic_soil_the_rear_wheel_reloads_on_the_front_rut_as_the_solver_says() {
    let soil = dry_sand();
    assert!(
        soil.ku_pa_per_m.is_none(),
        "dry sand: fully plastic (no published ku)"
    );
    let (front, rear, pass1, pass2) = second_pass_matches_the_solver(&soil);
    assert_close("front vs pass 1", errors(&front, &pass1));
    assert_close("rear vs pass 2", errors(&rear, &pass2));
    // The rear wheel reads the front wheel's rut: the depth it reloads on is the first pass's
    // sinkage (the cells store it exactly; the mean over the window carries the transient).
    assert!((rear.rut_depth_m - front.sinkage_m).abs() < TOL * front.sinkage_m);
    assert_eq!(front.rut_depth_m, 0.0);
    // Plastic soil (C.4 with ku → ∞): the rut carries nothing above its floor, so the second
    // pass sinks below the floor (total sinkage deeper), but by far less than the first pass
    // did, and with the short arc left its motion resistance is lower: the drive needs less
    // torque and the wheel is held back less (DP = thrust − resistance rises).
    assert!(rear.sinkage_m > front.sinkage_m);
    assert!(rear.sinkage_m - front.sinkage_m < 0.5 * front.sinkage_m);
    assert!(pass2.resistance_n < pass1.resistance_n);
    assert!(rear.torque_nm < front.torque_nm && rear.drawbar_pull_n > front.drawbar_pull_n);
}

#[test]
fn with_a_reloading_slope_the_rut_carries_load_along_c4() {
    // Seed eq. (C.4), p = pu − ku (zu − z) (Wong 2008, ch. 2, repetitive loading). Dry sand has
    // no published ku; ku = 10 pu/zu (at the first pass's zu, pu) puts the rebound point at
    // 0.9 zu, a test value that makes the reloading line matter.
    let mut soil = dry_sand();
    let plastic = sweep(&wong_reece(&soil), &soil, LOAD, &[SLIP], 2).unwrap()[0];
    let first = sweep(&wong_reece(&soil), &soil, LOAD, &[SLIP], 1).unwrap()[0];
    let pu = soil.modulus(B) * first.sinkage_m.powf(soil.n);
    soil.ku_pa_per_m = Some(10.0 * pu / first.sinkage_m);
    let (front, rear, pass1, pass2) = second_pass_matches_the_solver(&soil);
    assert_close("front vs pass 1", errors(&front, &pass1));
    assert_close("rear vs pass 2 (ku)", errors(&rear, &pass2));
    // The reloading line carries part of the load above the rut floor: less extra sinkage than
    // on plastic soil.
    assert!(rear.sinkage_m > front.sinkage_m && rear.sinkage_m < plastic.sinkage_m);
}

fn errors(m: &Measured, s: &TestPoint) -> (f64, f64, f64) {
    (
        ((m.sinkage_m - s.sinkage_m) / s.sinkage_m).abs(),
        ((m.drawbar_pull_n - s.drawbar_pull_n) / LOAD).abs(),
        ((m.torque_nm - s.torque_nm) / (LOAD * R)).abs(),
    )
}

#[test]
fn without_memory_every_pass_meets_virgin_soil_and_memory_changes_nothing_before_a_rut() {
    let soil = dry_sand();
    let model = RIG.model(&WHEELS);
    let plain = run(
        &model,
        wheels_by_api(&model, &WHEELS, &soil, None),
        DURATION_S,
    );
    let with = run(
        &model,
        wheels_by_api(&model, &WHEELS, &soil, Some(CELL_M)),
        DURATION_S,
    );
    // Without a memory both wheels are first passes (today's behaviour).
    let pass1 = sweep(&wong_reece(&soil), &soil, LOAD, &[SLIP], 1).unwrap()[0];
    for w in WHEELS {
        let m = measure(&plain, w, DURATION_S - 0.5, DURATION_S);
        assert_close(&format!("{w} without memory vs pass 1"), errors(&m, &pass1));
        assert!(!plain.columns.iter().any(|n| n.ends_with("rut_depth_m")));
    }
    // With a memory, nothing changes bit for bit until the rear wheel's patch ahead reaches the
    // start of the front rut, at t = (spacing − √(2 r z)) / V ≈ 1.37 s: a wheel never reloads on
    // the rut it is digging, and a forward pass over virgin soil reads virgin soil.
    let t = col(&plain, "t");
    let n = t.iter().position(|&x| x > 1.3).unwrap();
    for name in &plain.columns {
        let (a, b) = (col(&plain, name), col(&with, name));
        for k in 0..n {
            assert_eq!(a[k].to_bits(), b[k].to_bits(), "{name} at t = {}", t[k]);
        }
    }
    let rear = col(&with, "wheel_rear_contact.terrain.penetration_m");
    let rear_plain = col(&plain, "wheel_rear_contact.terrain.penetration_m");
    assert!(rear.last().unwrap() - rear_plain.last().unwrap() > 1e-3);
}

const SECTION: &str = r#"
[contact.terrain]
kind = "plane"
height_m = 0.0

[contact.terrain_memory]
cell_m = 0.01

[[contact.wheels]]
body = "wheel_front"
radius_m = 0.15
width_m = 0.1
model = "wong-reece"
soil = "dry-sand"
normal_damping_n_s_per_m = 600.0
rest_speed_m_per_s = 0.001

[[contact.wheels]]
body = "wheel_rear"
radius_m = 0.15
width_m = 0.1
model = "wong-reece"
soil = "dry-sand"
normal_damping_n_s_per_m = 600.0
rest_speed_m_per_s = 0.001
"#;

#[derive(serde::Deserialize)]
struct Scenario {
    contact: ContactSection,
}

fn section(text: &str) -> ContactSection {
    toml::from_str::<Scenario>(text).unwrap().contact
}

fn run_section() -> TimeSeries {
    let model = RIG.model(&WHEELS);
    let wheels =
        roverdyn_contact::build_wheel_contacts(&model, &section(SECTION), Path::new(".")).unwrap();
    // 2.5 s: the rear wheel is 1.1 s into the front rut.
    run(&model, wheels, 2.5)
}

#[test]
fn a_section_memory_is_shared_by_its_wheels_and_runs_bit_for_bit_twice() {
    let (a, b) = (run_section(), run_section());
    assert_eq!(a.columns, b.columns);
    for (ra, rb) in a.rows.iter().zip(&b.rows) {
        for (x, y) in ra.iter().zip(rb) {
            assert_eq!(x.to_bits(), y.to_bits());
        }
    }
    // Shared: the rear wheel, built as a separate component, reads the front wheel's rut.
    let rut = last(&a, "wheel_rear_contact.terrain.rut_depth_m");
    let front = last(&a, "wheel_front_contact.terrain.penetration_m");
    assert!(rut > 0.9 * front, "rut {rut}, front sinkage {front}");
    assert_eq!(last(&a, "wheel_front_contact.terrain.rut_depth_m"), 0.0);
}

#[test]
fn terrain_memory_errors_name_the_field() {
    let model = RIG.model(&WHEELS);
    let bad = SECTION.replace("cell_m = 0.01", "cell_m = 0.0");
    let e = section(&bad).validate(&model).unwrap_err().to_string();
    assert!(
        e.contains("terrain_memory.cell_m") && e.contains("must be > 0"),
        "{e}"
    );
    let typo = SECTION.replace("cell_m = 0.01", "cell = 0.01");
    assert!(toml::from_str::<Scenario>(&typo).is_err());
    let no_terrain = "[contact.terrain_memory]\ncell_m = 0.01\n";
    let e = section(no_terrain)
        .validate(&model)
        .unwrap_err()
        .to_string();
    assert!(e.contains("terrain_memory"), "{e}");
}

#[test]
fn a_wheel_driven_back_reloads_on_its_own_rut() {
    // One wheel: 3 s forward at slip 0.1 on virgin dry sand (its own rut is pending under it and
    // committed behind it), then 2 s backwards at the same speed and slip over that rut; the
    // last 0.5 s it crosses the rut laid at t ≈ 1.0-1.5 s, after its settling. Driving
    // back is the mirror image of driving forward, so the return leg is the second pass of
    // `sweep(.., passes = 2)`. Same tolerance as above: the turnaround transient has decayed
    // for 1.5 s (the measured drift is printed).
    let soil = dry_sand();
    let names = ["front"];
    let model = RIG.model(&names);
    let wheels = wheels_by_api(&model, &names, &soil, Some(CELL_M));
    let out = RIG.run(&model, &names, wheels, 5.0, 3.0);
    let s = &out.series;
    let wr = wong_reece(&soil);
    let pass1 = sweep(&wr, &soil, LOAD, &[SLIP], 1).unwrap()[0];
    let pass2 = sweep(&wr, &soil, LOAD, &[SLIP], 2).unwrap()[0];
    // The forward window ends a sample before the servos reverse at t = 3 s.
    let out_leg = measure(s, "front", 2.49, 2.99);
    let back = measure(s, "front", 4.5, 5.0);
    let early = measure(s, "front", 4.0, 4.5);
    println!(
        "return-leg sinkage drift over 0.5 s: {:.2e}",
        (back.sinkage_m - early.sinkage_m) / back.sinkage_m
    );
    assert_close("forward vs pass 1", errors(&out_leg, &pass1));
    // Backwards the soil's longitudinal force and the drive torque change sign (mirror image).
    let mirrored = Measured {
        drawbar_pull_n: -back.drawbar_pull_n,
        torque_nm: -back.torque_nm,
        ..back
    };
    compare("back over own rut (pass 2)", mirrored, &pass2);
    assert_close("back vs pass 2", errors(&mirrored, &pass2));
    assert!((back.rut_depth_m - out_leg.sinkage_m).abs() < TOL * out_leg.sinkage_m);
    assert_eq!(out_leg.rut_depth_m, 0.0);
}

#[test]
fn a_ball_sinking_at_rest_on_a_cell_boundary_is_unchanged_by_the_memory() {
    // The ball's contact point sits on x = 0, a cell boundary, and jitters across it by
    // round-off: the wheel's rut stays pending (it never reloads on the rut it is digging), so
    // every column but `rut_depth_m` is bit-identical to the run without a memory.
    let plain = r#"
[contact.terrain]
kind = "plane"
height_m = 0.0

[[contact.wheels]]
body = "ball"
radius_m = 0.15
width_m = 0.1
model = "wong-reece"
soil = "dry-sand"
normal_damping_n_s_per_m = 500.0
"#;
    let with = format!("{plain}\n[contact.terrain_memory]\ncell_m = 0.02\n");
    let model = ball(10.0, 0.15, Vector3::new(0.0, 0.0, -G));
    let s0 = free_state(&model, [0.0, 0.0, 0.15], [0.0; 3], [0.0; 3]);
    let go = |text: &str| {
        let comps =
            roverdyn_contact::build_components(&model, &section(text), Path::new(".")).unwrap();
        simulate_assembly(&model, comps, &s0, &rk4(0.3, 1e-3, 0.01), &mut |_| {})
            .unwrap()
            .series
    };
    let (a, b) = (go(plain), go(&with));
    assert!(last(&a, "ball_contact.terrain.penetration_m") > 0.02);
    assert_eq!(
        col(&b, "ball_contact.terrain.rut_depth_m")
            .iter()
            .sum::<f64>(),
        0.0
    );
    for name in &a.columns {
        let (x, y) = (col(&a, name), col(&b, name));
        assert!(
            x.iter().zip(&y).all(|(p, q)| p.to_bits() == q.to_bits()),
            "{name}"
        );
    }
}
