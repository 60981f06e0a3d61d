//! The wong-reece wheel's optional effects from a `[contact]` section: grousers (effective shear
//! radius, Ding et al. 2011), slip-sinkage (Ding et al. 2011), front bulldozing (Bekker) and the
//! lateral force under a slip angle (Ishigami et al. 2007).
//!
//! References:
//! - at one state, the component built from the section against the library's
//!   `WongReece::forces_at_sinkage` called directly, with the slip, slip angle and sinkage worked
//!   out by hand from the state (a second route to the same numbers);
//! - at steady state on the single-wheel rig (`common::rig`), against the library's static
//!   solver `WongReece::solve` at the same load and slip (Brent's method on the vertical balance,
//!   an independent algorithm), and the physics direction of each effect;
//! - the errors, with their field paths.

mod common;

use common::rig::{Rig, mean};
use common::*;
use nalgebra::Vector3;
use roverdyn_contact::{ContactSection, PairReading, WheelContact, build_wheel_contacts};
use roverdyn_multibody::{self as mb, Model, Workspace};
use roverdyn_sim::{MechanismView, RunStatus, simulate_assembly};
use roverdyn_terramechanics::laws::grousers::Grousers;
use roverdyn_terramechanics::laws::slip_sinkage::SlipSinkage;
use roverdyn_terramechanics::wong_reece::{DEFAULT_QUADRATURE_POINTS, Operating, WheelForces};
use roverdyn_terramechanics::{
    Soil, SoilDatabase, SoilMemory, SoilSpec, WongReece, WongReeceWheel,
};
use std::path::Path;

const R: f64 = 0.15;
const B: f64 = 0.1;

/// Test values, not fitted ones: a 1 cm grouser sheared at half its height, and a slip-sinkage
/// exponent that grows by 0.5 per unit slip (0.2 per unit skid).
const GROUSERS: Grousers = Grousers {
    height_m: 0.01,
    shear_height_fraction: 0.5,
};
const SLIP_SINKAGE: SlipSinkage = SlipSinkage { n1: 0.5, n2: 0.2 };
const GROUSER_KEYS: &str = "grouser_height_m = 0.01\ngrouser_shear_fraction = 0.5\n";
const SLIP_SINKAGE_KEYS: &str = "slip_sinkage_n1 = 0.5\nslip_sinkage_n2 = 0.2\n";

/// Dry sand (Wong 2008 Table 2.3) with a bulk density: the bulldozing laws weigh the soil.
const DENSE_SAND: &str = r#"
[[contact.soils]]
name = "dry-sand-with-density"
n = 1.1
kc_n_per_m_n_plus_1 = 990.0
kphi_n_per_m_n_plus_2 = 1528430.0
cohesion_pa = 1040.0
friction_angle_deg = 28.0
shear_modulus_m = 0.025
density_kg_per_m3 = 1600.0
c1 = 0.43
c2 = 0.32
citation = "dry sand of Wong (2008) Table 2.3 with c1, c2 of Wong & Reece (1967); density 1600 kg/m3 is a test value"
"#;

#[derive(serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct Scenario {
    contact: ContactSection,
}

/// A section with one wong-reece wheel on `body` over the plane z = 0, on `soil`, with the
/// `extra` wheel keys.
fn section_text(body: &str, soil: &str, damping: f64, extra: &str) -> String {
    format!(
        r#"
[contact.terrain]
kind = "plane"
height_m = 0.0

[[contact.wheels]]
body = "{body}"
radius_m = {R}
width_m = {B}
model = "wong-reece"
soil = "{soil}"
normal_damping_n_s_per_m = {damping}
rest_speed_m_per_s = 0.001
{extra}
{DENSE_SAND}"#
    )
}

fn section(text: &str) -> ContactSection {
    toml::from_str::<Scenario>(text).unwrap().contact
}

fn soil(name: &str) -> Soil {
    if name == "dry-sand" {
        return SoilDatabase::built_in().unwrap().get(name).unwrap().clone();
    }
    let spec: SoilSpec =
        toml::from_str(DENSE_SAND.replace("[[contact.soils]]", "").trim()).unwrap();
    spec.to_soil("test").unwrap()
}

/// The wheel options, for the library's model built directly.
#[derive(Debug, Clone, Copy, Default)]
struct Options {
    grousers: Option<Grousers>,
    slip_sinkage: Option<SlipSinkage>,
    front_bulldozing: bool,
}

/// The library's model, built directly (not through the section).
fn library(soil: &Soil, options: Options) -> WongReece {
    WongReece::new(
        WongReeceWheel {
            radius_m: R,
            width_m: B,
            exit_angle_rad: 0.0,
            c1: soil.c1.unwrap(),
            c2: soil.c2.unwrap(),
            grousers: options.grousers,
            slip_sinkage: options.slip_sinkage,
            front_bulldozing: options.front_bulldozing,
            gravity_m_per_s2: G,
        },
        DEFAULT_QUADRATURE_POINTS,
    )
    .unwrap()
}

/// The ball (a wheel on a free joint, axle along body y) at height `R − z`, identity
/// orientation, spin `omega` about y and velocity (vx, vy, 0): world and body axes coincide.
struct BallState {
    z: f64,
    omega: f64,
    vx: f64,
    vy: f64,
}

/// The single terrain pair of the wheel built from `text`, read at `s`.
fn read_at(model: &Model, text: &str, s: &BallState) -> PairReading {
    let wheels: Vec<WheelContact> = build_wheel_contacts(model, &section(text), Path::new("."))
        .unwrap_or_else(|e| panic!("{e}"));
    let st = free_state(
        model,
        [0.0, 0.0, R - s.z],
        [0.0, s.omega, 0.0],
        [s.vx, s.vy, 0.0],
    );
    let mut ws = Workspace::new(model);
    mb::forward_kinematics(model, &st.q, &mut ws);
    mb::forward_velocities(model, &st.v, &mut ws);
    let view = MechanismView {
        t: 0.0,
        model,
        q: &st.q,
        v: &st.v,
        ws: &ws,
    };
    wheels[0].read_fresh(&view, &[]).unwrap()[0]
}

/// What the library says at `s`, with slip and slip angle by hand: the axle moves at V = vx,
/// the rim at r ω, i = 1 − V/(r ω) (Wong, driving), β = atan2(vy, V) (notation.md, Contact).
fn by_hand(wr: &WongReece, soil: &Soil, s: &BallState) -> WheelForces {
    let op = Operating {
        slip: 1.0 - s.vx / (R * s.omega),
        slip_angle_rad: s.vy.atan2(s.vx),
    };
    wr.forces_at_sinkage(soil, op, &SoilMemory::default(), s.z)
}

/// Compares the component's force in C and axle moment with the library's forces: fx = DP,
/// fy = lateral, fz = W (the penetration rate is 0: no damping force), and the axle moment
/// −T + r fx (the part of −T not made by fx at the contact point, `WongReeceModel::evaluate`).
fn assert_matches(label: &str, r: &PairReading, f: &WheelForces) {
    let out = r.interaction.output;
    let want = [f.drawbar_pull_n, f.lateral_n, f.vertical_n];
    // The component's inputs come from the Newton projection (converged to round-off for a
    // sphere on a plane) and the twist in C: z, V, r ω agree with the hand values to ~1e-16
    // relative, which moves the forces by ~1e-14 W (dW/dz ~ (n + ½) W / z; measured: equal
    // but for 7e-15 N in fz). 1e-10 N bounds that with four orders of margin; a dropped option
    // moves the forces by 0.27 N (grousers, here) to 109 N (front bulldozing).
    for (k, (got, want)) in out.force_n.iter().zip(want).enumerate() {
        assert!(
            (got - want).abs() < 1e-10,
            "{label}: force[{k}] = {got}, library {want}"
        );
    }
    let moment = -f.torque_nm + R * f.drawbar_pull_n;
    assert!(
        (out.axle_moment_nm - moment).abs() < 1e-10,
        "{label}: axle moment {} vs library {moment}",
        out.axle_moment_nm
    );
}

fn ball_model() -> Model {
    ball(10.0, R, Vector3::new(0.0, 0.0, -G))
}

#[test]
fn each_option_from_the_section_gives_the_library_forces_at_the_same_state() {
    let model = ball_model();
    // 2 cm sinkage, driving at i = 0.1 (V = 0.18 m/s, r ω = 0.2 m/s).
    let straight = BallState {
        z: 0.02,
        omega: 0.2 / R,
        vx: 0.18,
        vy: 0.0,
    };
    // The same, sideslipping at 0.05 m/s (β = 15.5°).
    let sideslip = BallState {
        vy: 0.05,
        ..straight
    };
    let dense = "dry-sand-with-density";
    // (label, soil, section keys, state, and the same options for the library).
    let all = format!("{GROUSER_KEYS}{SLIP_SINKAGE_KEYS}front_bulldozing = true\n");
    let cases = [
        ("plain", "dry-sand", "", &straight, Options::default()),
        (
            "grousers",
            "dry-sand",
            GROUSER_KEYS,
            &straight,
            Options {
                grousers: Some(GROUSERS),
                ..Options::default()
            },
        ),
        (
            "slip-sinkage",
            "dry-sand",
            SLIP_SINKAGE_KEYS,
            &straight,
            Options {
                slip_sinkage: Some(SLIP_SINKAGE),
                ..Options::default()
            },
        ),
        (
            "front bulldozing",
            dense,
            "front_bulldozing = true\n",
            &straight,
            Options {
                front_bulldozing: true,
                ..Options::default()
            },
        ),
        (
            "all, sideslipping",
            dense,
            all.as_str(),
            &sideslip,
            Options {
                grousers: Some(GROUSERS),
                slip_sinkage: Some(SLIP_SINKAGE),
                front_bulldozing: true,
            },
        ),
    ];
    for (label, soil_name, keys, s, options) in cases {
        let r = read_at(&model, &section_text("ball", soil_name, 500.0, keys), s);
        // The component saw the state worked out by hand.
        assert!((r.input.penetration_m - s.z).abs() < 1e-15, "{label}");
        assert!(
            (r.input.forward_speed_m_per_s - s.vx).abs() < 1e-15,
            "{label}"
        );
        assert!(
            (r.input.spin_rate_rad_per_s - s.omega).abs() < 1e-14,
            "{label}"
        );
        let soil = soil(soil_name);
        assert_matches(label, &r, &by_hand(&library(&soil, options), &soil, s));
    }
    // The options change the forces (the comparison above could not pass with them ignored):
    // grousers add thrust at this state, slip-sinkage lowers the pressure (z^N with N > n0 and
    // z < 1 m), bulldozing adds resistance.
    let fx = |soil_name: &str, keys: &str| {
        read_at(
            &model,
            &section_text("ball", soil_name, 500.0, keys),
            &straight,
        )
        .interaction
        .output
        .force_n
    };
    let plain = fx("dry-sand", "");
    // Thresholds far above the 1e-10 N agreement, far below the measured changes (grousers
    // +0.27 N at this low slip, slip-sinkage −13 N of W, bulldozing −109 N of DP).
    assert!(fx("dry-sand", GROUSER_KEYS)[0] > plain[0] + 0.1);
    assert!(fx("dry-sand", SLIP_SINKAGE_KEYS)[2] < plain[2] - 1.0);
    let dense_plain = fx(dense, "");
    assert!(fx(dense, "front_bulldozing = true\n")[0] < dense_plain[0] - 1.0);
}

#[test]
fn slip_sinkage_changes_nothing_at_zero_slip() {
    // N = n0 + n1 · 0 = n0 exactly: the forces are bit for bit those without slip-sinkage.
    let model = ball_model();
    let rolling = BallState {
        z: 0.02,
        omega: 0.2 / R,
        vx: 0.2,
        vy: 0.0,
    };
    let a = read_at(
        &model,
        &section_text("ball", "dry-sand", 500.0, ""),
        &rolling,
    );
    let b = read_at(
        &model,
        &section_text("ball", "dry-sand", 500.0, SLIP_SINKAGE_KEYS),
        &rolling,
    );
    assert_eq!(a.interaction.output.slip, 0.0);
    assert_eq!(a.interaction.output, b.interaction.output);
}

/// A sideslipping wong-reece wheel on a soil without a density, in the dynamic model.
///
/// `WongReece::check` (the static solver's gate) rejects a slip angle on such a soil, because
/// side bulldozing needs the soil's weight. The dynamic model never calls it per evaluation: it
/// computes the lateral force with the lateral shear only (Ishigami et al. 2007's τy term) and
/// leaves the side bulldozing out. So the run does not fail mid-way and the side force is not
/// dropped: only its bulldozing part is.
#[test]
fn a_sideslipping_wheel_on_a_soil_without_density_gets_the_lateral_shear_only() {
    let model = ball_model();
    let s = BallState {
        z: 0.02,
        omega: 0.2 / R,
        vx: 0.18,
        vy: 0.05,
    };
    let sand = soil("dry-sand");
    assert!(sand.density_kg_per_m3.is_none());
    let wr = library(&sand, Options::default());
    let op = Operating {
        slip: 0.1,
        slip_angle_rad: s.vy.atan2(s.vx),
    };
    let e = wr.check(&sand, op).unwrap_err().to_string();
    assert!(e.contains("density_kg_per_m3"), "{e}");
    let r = read_at(&model, &section_text("ball", "dry-sand", 500.0, ""), &s);
    let fy = r.interaction.output.force_n[1];
    // The lateral force opposes the sideslip and is the library's (shear-only) value.
    assert!(fy < -1.0, "fy = {fy}");
    assert_matches("dry sand, sideslip", &r, &by_hand(&wr, &sand, &s));
    // With a density the same state adds the side bulldozing (Hegedus's Rb on the side wall),
    // and nothing else changes: the longitudinal and normal forces are the same numbers.
    let with = read_at(
        &model,
        &section_text("ball", "dry-sand-with-density", 500.0, ""),
        &s,
    );
    let f = with.interaction.output.force_n;
    println!(
        "lateral force: {fy:.4} N shear only, {:.4} N with side bulldozing",
        f[1]
    );
    assert!(f[1] < fy - 1.0, "with density {}, without {fy}", f[1]);
    assert_eq!(
        [f[0], f[2]],
        [
            r.interaction.output.force_n[0],
            r.interaction.output.force_n[2]
        ]
    );
    // A run with the ball rolling and sideslipping into the sand completes, with a lateral
    // force in the output, and the audit closes: RK4 at 1 ms on a vertical mode of period
    // ~0.2 s ((n + ½) W / z ≈ 8 kN/m under 10 kg), so the residual is integration error,
    // bounded as in tests/multi_pass.rs by 1e-6 of the energy dissipated.
    let comps = roverdyn_contact::build_components(
        &model,
        &section(&section_text("ball", "dry-sand", 500.0, "")),
        Path::new("."),
    )
    .unwrap();
    let s0 = free_state(
        &model,
        [0.0, 0.0, R],
        [0.0, 0.3 / R, 0.0],
        [0.27, 0.08, 0.0],
    );
    let out = simulate_assembly(&model, comps, &s0, &rk4(0.2, 1e-3, 0.01), &mut |_| {}).unwrap();
    assert_eq!(out.summary.status, RunStatus::Completed);
    let lateral = col(&out.series, "ball_contact.terrain.lateral_force_n");
    let angle = col(&out.series, "ball_contact.terrain.slip_angle_rad");
    assert!(lateral.iter().all(|x| x.is_finite()));
    assert!(lateral.iter().any(|&x| x < -1.0), "{lateral:?}");
    assert!(angle.iter().any(|&x| x > 0.1), "{angle:?}");
    let (res, diss) = audit(&out);
    println!("sideslip run: residual {res:.3e} J of {diss:.3e} J dissipated");
    assert!(res < 1e-6 * diss, "residual {res} vs dissipated {diss}");
}

/// The rig's steady state: means over the last 0.5 s.
#[derive(Debug, Clone, Copy)]
struct Steady {
    sinkage_m: f64,
    drawbar_pull_n: f64,
    torque_nm: f64,
}

const LOAD: f64 = 100.0;
/// The wheel settles in about 0.5 s (critically damped vertical mode, PI servos at 100 rad/s);
/// the means are taken over the last 0.5 s.
const DURATION_S: f64 = 2.0;

fn rig(slip: f64) -> Rig {
    Rig {
        radius_m: R,
        load_n: LOAD,
        speed_m_per_s: 0.2,
        slip,
        spacing_m: 0.0,
    }
}

/// The steady state of the rig at `slip` and the library's static solution at the same load.
fn steady_and_solved(slip: f64, keys: &str, options: Options) -> (Steady, WheelForces) {
    let sand = soil("dry-sand");
    let op = Operating {
        slip,
        slip_angle_rad: 0.0,
    };
    let solved = library(&sand, options)
        .solve(&sand, op, &SoilMemory::default(), LOAD)
        .unwrap();
    // Critical damping of the vertical mode on the soil's secant stiffness (n + ½) W / z
    // (Bekker's W ∝ z^(n+½), seed C.10); it does no work at steady state.
    let k = (sand.n + 0.5) * LOAD / solved.sinkage_m;
    let damping = 2.0 * (k * LOAD / G).sqrt();
    let rig = rig(slip);
    let names = ["test"];
    let model = rig.model(&names);
    let text = section_text("wheel_test", "dry-sand", damping, keys);
    let wheels = build_wheel_contacts(&model, &section(&text), Path::new(".")).unwrap();
    let out = rig.run(&model, &names, wheels, DURATION_S, f64::INFINITY);
    let (from, to) = (DURATION_S - 0.5, DURATION_S);
    let c = "wheel_test_contact.terrain";
    let s = &out.series;
    let m = Steady {
        sinkage_m: mean(s, &format!("{c}.penetration_m"), from, to),
        drawbar_pull_n: mean(s, &format!("{c}.longitudinal_force_n"), from, to),
        torque_nm: mean(s, "drive_test.effort", from, to),
    };
    (m, solved)
}

/// Relative bounds on rig vs solver (sinkage; DP over W; torque over W r). The solver holds the
/// vertical balance to 1e-9 W; after 1.5 s of settling the rig's errors measured at most
/// 4.9e-9, in the slip-sinkage run (the deepest wheel, whose damping is set with n0 rather than
/// N: it settles slowest, so this is its remaining transient), and ≤ 2e-11 in the other runs.
/// 1e-6 leaves a factor 200 over the largest and sits far below the effects checked (grousers:
/// +5.8e-3 W of DP; slip-sinkage: +78 % sinkage).
const TOL: f64 = 1e-6;

fn assert_steady(label: &str, m: &Steady, s: &WheelForces) {
    let e = [
        ((m.sinkage_m - s.sinkage_m) / s.sinkage_m).abs(),
        ((m.drawbar_pull_n - s.drawbar_pull_n) / LOAD).abs(),
        ((m.torque_nm - s.torque_nm) / (LOAD * R)).abs(),
    ];
    println!("{label}: {m:?}; relative errors (sinkage, DP/W, T/(W r)) {e:?}");
    assert!(
        e.iter().all(|&x| x < TOL),
        "{label}: relative errors (sinkage, DP/W, T/(W r)) = {e:?}"
    );
}

#[test]
fn grousers_raise_the_drawbar_pull_at_a_given_slip_under_the_same_load() {
    let slip = 0.2;
    let (plain, plain_solved) = steady_and_solved(slip, "", Options::default());
    let (with, solved) = steady_and_solved(
        slip,
        GROUSER_KEYS,
        Options {
            grousers: Some(GROUSERS),
            ..Options::default()
        },
    );
    assert_steady("plain", &plain, &plain_solved);
    assert_steady("grousers", &with, &solved);
    // The soil between the grousers shears at r + λ h: a longer shear displacement mobilises
    // more of the shear strength, so the thrust, the drawbar pull and the drive torque rise.
    assert!(with.drawbar_pull_n > plain.drawbar_pull_n + 1e-3 * LOAD);
    assert!(with.torque_nm > plain.torque_nm);
    assert!(solved.thrust_n > plain_solved.thrust_n);
}

#[test]
fn slip_sinkage_deepens_the_wheel_at_high_slip_under_the_same_load() {
    let slip = 0.5;
    let (plain, plain_solved) = steady_and_solved(slip, "", Options::default());
    let (with, solved) = steady_and_solved(
        slip,
        SLIP_SINKAGE_KEYS,
        Options {
            slip_sinkage: Some(SLIP_SINKAGE),
            ..Options::default()
        },
    );
    assert_steady("plain", &plain, &plain_solved);
    assert_steady("slip-sinkage", &with, &solved);
    // N = n0 + n1 i > n0 lowers the pressure k z^N at every depth below 1 m, so the same load
    // sinks the wheel deeper (Ding et al. 2011's slip-sinkage), and the deeper rut resists more:
    // the compaction resistance rises and the drawbar pull falls.
    assert!(with.sinkage_m > 1.2 * plain.sinkage_m);
    assert!(solved.resistance_n > plain_solved.resistance_n);
    assert!(with.drawbar_pull_n < plain.drawbar_pull_n);
}

/// The validation error of the ball's section with the wheel keys `keys` on `soil`.
fn error_of(soil: &str, model_name: &str, keys: &str) -> String {
    let text = section_text("ball", soil, 500.0, keys).replace(
        "model = \"wong-reece\"",
        &format!("model = \"{model_name}\""),
    );
    section(&text)
        .validate(&ball_model())
        .unwrap_err()
        .to_string()
}

#[test]
fn option_errors_name_the_field_and_the_reason() {
    let wr = |keys: &str| error_of("dry-sand", "wong-reece", keys);
    // Pairs: both or neither.
    assert_eq!(
        wr("grouser_height_m = 0.01\n"),
        "wheels[0].grouser_shear_fraction: required with grouser_height_m"
    );
    assert_eq!(
        wr("grouser_shear_fraction = 0.5\n"),
        "wheels[0].grouser_height_m: required with grouser_shear_fraction"
    );
    assert_eq!(
        wr("slip_sinkage_n1 = 0.5\n"),
        "wheels[0].slip_sinkage_n2: required with slip_sinkage_n1"
    );
    assert_eq!(
        wr("slip_sinkage_n2 = 0.2\n"),
        "wheels[0].slip_sinkage_n1: required with slip_sinkage_n2"
    );
    // Ranges.
    assert_eq!(
        wr("grouser_height_m = -0.01\ngrouser_shear_fraction = 0.5\n"),
        "wheels[0].grouser_height_m: must be >= 0, got -0.01"
    );
    assert_eq!(
        wr("grouser_height_m = 0.01\ngrouser_shear_fraction = 1.5\n"),
        "wheels[0].grouser_shear_fraction: must lie in [0, 1], got 1.5"
    );
    assert_eq!(
        wr("grouser_height_m = inf\ngrouser_shear_fraction = 0.5\n"),
        "wheels[0].grouser_height_m: must be >= 0, got inf"
    );
    assert_eq!(
        wr("slip_sinkage_n1 = -0.5\nslip_sinkage_n2 = 0.2\n"),
        "wheels[0].slip_sinkage_n1: must be >= 0, got -0.5"
    );
    assert_eq!(
        wr("slip_sinkage_n1 = 0.5\nslip_sinkage_n2 = nan\n"),
        "wheels[0].slip_sinkage_n2: must be >= 0, got NaN"
    );
    // Front bulldozing weighs the soil: a soil without a density is refused at build time.
    assert_eq!(
        wr("front_bulldozing = true\n"),
        "wheels[0].soil: `dry-sand` has no density_kg_per_m3, which front_bulldozing needs \
         (the bulldozed soil's weight); give one in a user soil ([[contact.soils]] or an \
         inline soil table)"
    );
    // `false` needs nothing; a user soil with a density, named or inline, is accepted.
    let model = ball_model();
    for (soil, keys) in [
        ("dry-sand", "front_bulldozing = false\n"),
        ("dry-sand-with-density", "front_bulldozing = true\n"),
    ] {
        section(&section_text("ball", soil, 500.0, keys))
            .validate(&model)
            .unwrap();
    }
    let inline = section_text("ball", "dry-sand", 500.0, "front_bulldozing = true\n").replace(
        "soil = \"dry-sand\"",
        "soil = { name = \"inline-sand\", n = 1.1, kc_n_per_m_n_plus_1 = 990.0, \
         kphi_n_per_m_n_plus_2 = 1528430.0, cohesion_pa = 1040.0, friction_angle_deg = 28.0, \
         shear_modulus_m = 0.025, density_kg_per_m3 = 1600.0, c1 = 0.43, c2 = 0.32, \
         citation = \"test\" }",
    );
    section(&inline).validate(&model).unwrap();
}

#[test]
fn wong_reece_keys_on_another_model_are_rejected() {
    // A hybrid wheel: springs and a soil; a rigid wheel: springs and a friction coefficient.
    let hybrid = "normal_stiffness_n_per_m = 1e5\ntangential_stiffness_n_per_m = 1e5\n";
    for key in [
        "grouser_height_m = 0.01",
        "grouser_shear_fraction = 0.5",
        "slip_sinkage_n1 = 0.5",
        "slip_sinkage_n2 = 0.2",
        "front_bulldozing = false",
    ] {
        let field = key.split(' ').next().unwrap();
        let e = error_of("dry-sand", "hybrid", &format!("{hybrid}{key}\n"));
        assert_eq!(
            e,
            format!("wheels[0].{field}: not used by the hybrid model")
        );
        let rigid = section_text("ball", "dry-sand", 500.0, &format!("{hybrid}{key}\n"))
            .replace("model = \"wong-reece\"", "model = \"rigid\"")
            .replace("soil = \"dry-sand\"\n", "friction_coefficient = 0.8\n");
        let e = section(&rigid)
            .validate(&ball_model())
            .unwrap_err()
            .to_string();
        assert_eq!(e, format!("wheels[0].{field}: not used by the rigid model"));
    }
    // A misspelt key is a parse error that names it.
    let typo = section_text("ball", "dry-sand", 500.0, "grouser_heigth_m = 0.01\n");
    let msg = toml::from_str::<Scenario>(&typo).err().unwrap().to_string();
    assert!(msg.contains("grouser_heigth_m"), "{msg}");
}
