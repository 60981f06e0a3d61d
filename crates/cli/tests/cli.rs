//! The `roverdyn` binary end to end: outputs have the documented layout, and bad input or a
//! divergence gives the documented exit code. (That every example runs and closes its energy
//! audit is checked on the determinism test's runs of them: `example_audit/`.)

use std::path::PathBuf;
use std::process::Output;

mod common;
use common::{read_csv, repo, roverdyn, stderr, temp_dir};

/// Runs `roverdyn run` on an example into a fresh folder; returns the folder and the CSV.
fn run_example(file: &str, tag: &str) -> (PathBuf, Vec<String>, Vec<Vec<f64>>) {
    let out = temp_dir(tag);
    let path = repo().join(file);
    let o = roverdyn(&[
        "run",
        path.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ]);
    assert!(o.status.success(), "{file}: {}", stderr(&o));
    let (header, rows) = read_csv(&out.join("timeseries.csv"));
    (out, header, rows)
}

#[test]
fn the_pendulum_example_swings_with_its_documented_period() {
    let (out, header, rows) = run_example("examples/simple_pendulum.toml", "pendulum-period");
    let v = header.iter().position(|h| h == "hinge.v").unwrap();
    let down: Vec<f64> = (1..rows.len())
        .filter(|&k| rows[k - 1][v] > 0.0 && rows[k][v] <= 0.0)
        .map(|k| {
            rows[k - 1][0]
                + (rows[k][0] - rows[k - 1][0]) * rows[k - 1][v] / (rows[k - 1][v] - rows[k][v])
        })
        .collect();
    let period = down[1] - down[0];
    // The file's header derives T = 4 √(L/g) K(sin 30°) = 2.152874666880516 s. Sampling every
    // 10 ms, linear interpolation of the velocity's zero crossing is good to ~(0.01)²·|v̈/v̇|/8 ≈ 1e-5 s.
    assert!(
        (period - 2.152874666880516).abs() < 5e-5,
        "period {period} s"
    );
    std::fs::remove_dir_all(out).unwrap();
}

#[test]
fn the_default_scenario_runs_without_a_file() {
    let out = temp_dir("default");
    // The default is the built-in Type-E traverse; a second of it shows it runs (its full run
    // and report are checked in tests/type_e.rs).
    let o = roverdyn(&[
        "run",
        "--set",
        "simulation.duration_s=1",
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(out.join("timeseries.csv").is_file() && out.join("summary.json").is_file());
    let check = roverdyn(&["check"]);
    assert!(check.status.success(), "{}", stderr(&check));
    assert!(String::from_utf8_lossy(&check.stdout).contains("wheel_fl"));
    std::fs::remove_dir_all(out).unwrap();
}

#[test]
fn bad_scenarios_exit_with_code_2_and_name_file_field_and_reason() {
    let dir = temp_dir("bad");
    let file = dir.join("bad.toml");
    let text = std::fs::read_to_string(repo().join("examples/simple_pendulum.toml")).unwrap();
    std::fs::write(&file, text.replace("mass_kg = 1.0", "mass_kg = -1.0")).unwrap();
    let run_args = [
        "run",
        file.to_str().unwrap(),
        "--out",
        dir.to_str().unwrap(),
    ];
    let check_args = ["check", file.to_str().unwrap()];
    for (cmd, args) in [("run", &run_args[..]), ("check", &check_args[..])] {
        let o = roverdyn(args);
        assert_eq!(o.status.code(), Some(2), "{cmd}: {}", stderr(&o));
        let e = stderr(&o);
        assert!(
            e.contains("bad.toml") && e.contains("bodies[0].mass_kg"),
            "{cmd}: {e}"
        );
    }
    let missing = roverdyn(&["check", "/nonexistent/roverdyn.toml"]);
    assert_eq!(missing.status.code(), Some(2));
    assert!(
        !dir.join("timeseries.csv").exists(),
        "nothing is written for a bad scenario"
    );
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn a_diverging_scenario_exits_with_code_1_and_keeps_its_samples() {
    let dir = temp_dir("diverge");
    let file = dir.join("stiff.toml");
    // A 1e9 N·m/rad stop hit with explicit 10 ms steps: ω_stop·h ≈ 300, far outside RK4's
    // stability region, so the run must blow up.
    let text = std::fs::read_to_string(repo().join("examples/simple_pendulum.toml")).unwrap();
    let text = text.replace("dt_s = 1e-3", "dt_s = 1e-2").replace(
        "[[joints]]",
        "[[joints]]\nstop = { lower_deg = -10, upper_deg = 10, stiffness_n_m_per_rad = 1e9, damping_n_m_s_per_rad = 0 }",
    );
    std::fs::write(&file, text).unwrap();
    let o = roverdyn(&[
        "run",
        file.to_str().unwrap(),
        "--out",
        dir.to_str().unwrap(),
        "--quiet",
    ]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("diverged"), "{}", stderr(&o));
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["status"], "diverged");
    let (_, rows) = read_csv(&dir.join("timeseries.csv"));
    assert!(!rows.is_empty() && rows.iter().flatten().all(|x| x.is_finite()));
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn graph_draws_bond_graph_files_and_scenario_drivetrains() {
    for file in [
        "examples/bondgraph_dc_motor_gearbox.toml",
        "examples/dc_motor_pendulum.toml",
    ] {
        let o = roverdyn(&["graph", repo().join(file).to_str().unwrap()]);
        assert!(o.status.success(), "{file}: {}", stderr(&o));
        let dot = String::from_utf8_lossy(&o.stdout);
        // Every bond is drawn with a half-arrow; causal strokes are `tee` arrow shapes.
        assert!(
            dot.starts_with("digraph") && dot.contains("lvee") && dot.contains("tee"),
            "{file}"
        );
    }
    let o = roverdyn(&[
        "graph",
        repo()
            .join("examples/simple_pendulum.toml")
            .to_str()
            .unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("no [drivetrain] section"));
}

#[test]
fn the_ball_example_rolls_down_its_slope_as_rigid_body_mechanics_predicts() {
    let (out, header, rows) = run_example("examples/ball_rolling_down_slope.toml", "ball");
    let col = |n: &str| header.iter().position(|h| h == n).unwrap();
    let (first, last) = (&rows[0], rows.last().unwrap());
    let dx = last[col("float.px")] - first[col("float.px")];
    let dz = last[col("float.pz")] - first[col("float.pz")];
    let t = last[0];
    let a = 5.0 / 7.0 * 9.81 * 20f64.to_radians().sin();
    // Rolling without slip: s = ½ (5/7) g sin α t². The contact springs add a ~1e-4 m
    // deflection and RK4 at 0.2 ms is exact to far better, so 1e-4 relative bounds the error.
    let s = (dx * dx + dz * dz).sqrt();
    assert!(
        (s - 0.5 * a * t * t).abs() < 1e-4 * s,
        "travelled {s} m, expected {} m",
        0.5 * a * t * t
    );
    // The spin matches the speed: ω = v / r about the axle (body y).
    let v = a * t;
    assert!((last[col("float.wy")] - v / 0.2).abs() < 1e-3 * v / 0.2);
    // The speed: under constant acceleration the last 10 ms chord is exactly v(t − 5 ms).
    let before = &rows[rows.len() - 2];
    let (cx, cz) = (
        last[col("float.px")] - before[col("float.px")],
        last[col("float.pz")] - before[col("float.pz")],
    );
    let dt = t - before[0];
    let chord_speed = cx.hypot(cz) / dt;
    assert!(
        (chord_speed - a * (t - dt / 2.0)).abs() < 1e-3 * v,
        "speed {chord_speed} m/s"
    );
    // The header's figures for these references (to its digits): a, ½ a t², v and v / r at 2 s.
    assert!((t - 2.0).abs() < 1e-9);
    assert!((a - 2.39658).abs() < 5e-6 && (0.5 * a * t * t - 4.79317).abs() < 5e-6);
    assert!((v - 4.79317).abs() < 5e-6 && (v / 0.2 - 23.9658).abs() < 5e-5);
    // The ball stays in contact and carries m g cos α on the slope.
    let normal = last[col("ball_contact.terrain.normal_force_n")];
    assert!(
        (normal - 10.0 * 9.81 * 20f64.to_radians().cos()).abs() < 1e-3 * normal,
        "normal force {normal} N"
    );
    std::fs::remove_dir_all(out).unwrap();
}

#[test]
fn wheel_test_dynamic_mode_agrees_with_the_steady_state_solver() {
    let common = [
        "wheel-test",
        "--soil",
        "dry-sand",
        "--radius-m",
        "0.15",
        "--width-m",
        "0.1",
        "--load-n",
        "100",
        "--slip",
        "0.1,0.4",
        "--json",
    ];
    let parse = |o: &Output| -> Vec<serde_json::Value> {
        assert!(o.status.success(), "{}", stderr(o));
        String::from_utf8_lossy(&o.stdout)
            .lines()
            .map(|l| serde_json::from_str(l).unwrap())
            .collect()
    };
    let steady = parse(&roverdyn(&common));
    let mut dynamic_args = common.to_vec();
    dynamic_args.push("--dynamic");
    let dynamic = parse(&roverdyn(&dynamic_args));
    for (s, d) in steady.iter().zip(&dynamic) {
        for key in ["sinkage_m", "drawbar_pull_n", "torque_nm"] {
            let (a, b) = (s[key].as_f64().unwrap(), d[key].as_f64().unwrap());
            // At steady state the rig's servo forces are the wheel's forces; the residual
            // transient after 3 s (servo poles ≥ 10 1/s, e^-25) is far below 1e-4 relative.
            assert!(
                (a - b).abs() <= 1e-4 * a.abs().max(1.0),
                "{key}: steady {a}, dynamic {b}"
            );
        }
    }
}

#[test]
fn wheel_test_writes_csv_and_plots_in_both_modes() {
    for mode in ["steady", "dynamic"] {
        let out = temp_dir(&format!("wheel-{mode}"));
        let mut args = vec![
            "wheel-test",
            "--soil",
            "dry-sand",
            "--radius-m",
            "0.15",
            "--width-m",
            "0.1",
            "--load-n",
            "100",
        ];
        args.extend(["--slip", "0.1,0.3", "--out", out.to_str().unwrap()]);
        if mode == "dynamic" {
            args.push("--dynamic");
        }
        let o = roverdyn(&args);
        assert!(o.status.success(), "{mode}: {}", stderr(&o));
        let (header, rows) = read_csv(&out.join("wheel_test.csv"));
        assert_eq!(rows.len(), 2, "{mode}");
        for col in [
            "slip",
            "sinkage_m",
            "entry_angle_rad",
            "drawbar_pull_n",
            "torque_nm",
        ] {
            assert!(header.iter().any(|h| h == col), "{mode}: no column {col}");
        }
        for plot in ["drawbar_pull", "torque", "sinkage"] {
            for ext in ["png", "svg"] {
                let f = out.join(format!("{plot}.{ext}"));
                assert!(
                    std::fs::metadata(&f).is_ok_and(|m| m.len() > 100),
                    "{mode}: {}",
                    f.display()
                );
            }
        }
        std::fs::remove_dir_all(out).unwrap();
    }
}

/// `wheel-test` arguments for r = 0.15 m, b = 0.1 m, W = 100 N, before the slips.
const WHEEL: [&str; 7] = [
    "wheel-test",
    "--radius-m",
    "0.15",
    "--width-m",
    "0.1",
    "--load-n",
    "100",
];

#[test]
fn wheel_test_runs_the_compliant_models_on_the_dynamic_rig() {
    let mut args = WHEEL.to_vec();
    args.extend([
        "--slip",
        "0.2",
        "--dynamic",
        "--json",
        "--normal-stiffness-n-per-m",
        "1e5",
        "--tangential-stiffness-n-per-m",
        "1e5",
    ]);
    let mut rigid = args.clone();
    rigid.extend(["--model", "rigid", "--friction-coefficient", "0.6"]);
    let o = roverdyn(&rigid);
    assert!(o.status.success(), "{}", stderr(&o));
    let p: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    // Coulomb friction fully developed at slip 0.2: DP = μ W = 60 N (the rig's transient is
    // below 1e-5 W after 3 s; crates/testbed/tests/testbed.rs checks this in detail).
    let dp = p["drawbar_pull_n"].as_f64().unwrap();
    assert!((dp - 60.0).abs() < 1e-3, "rigid drawbar pull {dp}");
    let mut hybrid = args.clone();
    hybrid.extend(["--model", "hybrid", "--soil", "dry-sand"]);
    let o = roverdyn(&hybrid);
    assert!(o.status.success(), "{}", stderr(&o));
    let p: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    // The seed's capacity c A + W tan φ on dry sand (c = 1.04 kPa, φ = 28°, Wong 2008 Table
    // 2.3): above W tan φ = 53.2 N, and below it plus c times the largest area the model
    // allows, b r π/2 (θ1 ≤ 90°), i.e. 24.5 N more. crates/testbed/tests/testbed.rs checks the value.
    let dp = p["drawbar_pull_n"].as_f64().unwrap();
    let friction = 100.0 * 28f64.to_radians().tan();
    let cohesion_max = 1040.0 * 0.1 * 0.15 * std::f64::consts::FRAC_PI_2;
    assert!(
        dp > friction && dp < friction + cohesion_max,
        "hybrid drawbar pull {dp}"
    );
}

#[test]
fn wheel_test_bad_input_names_the_field_and_exits_2() {
    let cases: [(&[&str], &str); 9] = [
        (
            &["--soil", "moon-cheese", "--slip", "0.1"],
            "unknown soil `moon-cheese`",
        ),
        (
            &["--n", "1", "--kc", "1000", "--slip", "0.1"],
            "missing parameter --kphi",
        ),
        (
            &[
                "--soil",
                "dry-sand",
                "--friction-angle-deg",
                "90",
                "--slip",
                "0.1",
            ],
            "friction_angle_deg: must lie in [0, 90) deg",
        ),
        (
            &["--soil", "dry-sand", "--n", "0", "--slip", "0.1"],
            "n: must be finite and > 0",
        ),
        (
            &["--soil", "dry-sand", "--slip", "1.5"],
            "slip[0]: must lie in [-1, 1]",
        ),
        (
            &[
                "--soil", "dry-sand", "--kc", "1", "--kphi", "1", "--slip", "0.1",
            ],
            "cannot bear",
        ),
        (
            &["--soil", "mars-viking-drift", "--slip", "0.1"],
            "only its cohesion and friction",
        ),
        (
            &["--soil", "dry-sand", "--slip", "0.1", "--model", "hybrid"],
            "add --dynamic",
        ),
        (
            &["--slip", "0.1", "--model", "rigid", "--dynamic"],
            "missing parameter --normal-stiffness-n-per-m",
        ),
    ];
    for (extra, expected) in cases {
        let mut args = WHEEL.to_vec();
        args.extend_from_slice(extra);
        let o = roverdyn(&args);
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{extra:?}: {e}");
        assert!(e.contains(expected), "{extra:?}: {e}");
        assert!(o.stdout.is_empty(), "{extra:?}: printed results");
    }
}

/// Dry sand given inline (Wong 2008, Table 2.3; c1, c2 of Wong & Reece 1967) with an assumed
/// bulk density of 1600 kg/m³, so that the CLI builds exactly the soil of [`inline_dry_sand`].
const DRY_SAND_INLINE: [&str; 18] = [
    "--n",
    "1.1",
    "--kc",
    "990",
    "--kphi",
    "1528430",
    "--cohesion-pa",
    "1040",
    "--friction-angle-deg",
    "28",
    "--shear-modulus-m",
    "0.025",
    "--c1",
    "0.43",
    "--c2",
    "0.32",
    "--density-kg-per-m3",
    "1600",
];

/// The soil the CLI builds from [`DRY_SAND_INLINE`], by the same conversion.
fn inline_dry_sand() -> roverdyn_terramechanics::Soil {
    roverdyn_terramechanics::SoilSpec {
        name: "inline".into(),
        description: None,
        n: 1.1,
        kc_n_per_m_n_plus_1: Some(990.0),
        kphi_n_per_m_n_plus_2: Some(1_528_430.0),
        k1_pa: None,
        k2_pa_per_m: None,
        cohesion_pa: 1040.0,
        friction_angle_deg: 28.0,
        shear_modulus_m: 0.025,
        lateral_shear_modulus_m: None,
        density_kg_per_m3: Some(1600.0),
        c1: None,
        c2: None,
        ku_pa_per_m: None,
        citation: "given on the command line".into(),
    }
    .to_soil("soil")
    .unwrap()
}

/// The library's sweep for the [`WHEEL`] wheel on [`inline_dry_sand`] with grousers `(h, λ)`.
fn library_sweep(
    grousers: Option<(f64, f64)>,
    slip_angle_deg: f64,
    slips: &[f64],
) -> Vec<roverdyn_terramechanics::testbed::TestPoint> {
    use roverdyn_terramechanics::laws::grousers::Grousers;
    use roverdyn_terramechanics::wong_reece::{
        DEFAULT_QUADRATURE_POINTS, WongReece, WongReeceWheel,
    };
    let wheel = WongReeceWheel {
        radius_m: 0.15,
        width_m: 0.1,
        exit_angle_rad: 0.0,
        c1: 0.43,
        c2: 0.32,
        grousers: grousers.map(|(height_m, shear_height_fraction)| Grousers {
            height_m,
            shear_height_fraction,
        }),
        slip_sinkage: None,
        front_bulldozing: false,
        gravity_m_per_s2: 9.81,
    };
    let model = WongReece::new(wheel, DEFAULT_QUADRATURE_POINTS).unwrap();
    roverdyn_terramechanics::testbed::sweep_at_slip_angle(
        &model,
        &inline_dry_sand(),
        100.0,
        slip_angle_deg.to_radians(),
        slips,
        1,
    )
    .unwrap()
}

/// Runs `wheel-test` with [`WHEEL`], [`DRY_SAND_INLINE`], `extra` and `--json`; the JSON lines.
fn wheel_json(extra: &[&str]) -> Vec<serde_json::Value> {
    let mut args = WHEEL.to_vec();
    args.extend(DRY_SAND_INLINE);
    args.extend_from_slice(extra);
    args.push("--json");
    let o = roverdyn(&args);
    assert!(o.status.success(), "{extra:?}: {}", stderr(&o));
    String::from_utf8_lossy(&o.stdout)
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect()
}

fn field(p: &serde_json::Value, key: &str) -> f64 {
    p[key]
        .as_f64()
        .unwrap_or_else(|| panic!("no number `{key}` in {p}"))
}

/// The JSON line carries the library's test point: the same computation, so the same bits,
/// except that serde_json's default float parser (without its `float_roundtrip` feature) may
/// land one ulp off the printed shortest representation; 2 ulp relative covers it.
fn assert_same_point(p: &serde_json::Value, q: &roverdyn_terramechanics::testbed::TestPoint) {
    let expected = [
        ("slip", q.slip),
        ("sinkage_m", q.sinkage_m),
        ("entry_angle_rad", q.entry_angle_rad),
        ("drawbar_pull_n", q.drawbar_pull_n),
        ("torque_nm", q.torque_nm),
        ("thrust_n", q.thrust_n),
        ("resistance_n", q.resistance_n),
        ("lateral_force_n", q.lateral_force_n),
    ];
    for (key, value) in expected {
        let parsed = field(p, key);
        assert!(
            (parsed - value).abs() <= 2.0 * f64::EPSILON * value.abs(),
            "{key}: CLI {parsed}, library {value}"
        );
    }
}

#[test]
fn wheel_test_slip_angle_gives_a_lateral_force_against_the_lateral_velocity() {
    let slips = [0.1, 0.3];
    let plus = wheel_json(&["--slip", "0.1,0.3", "--slip-angle-deg", "5"]);
    let minus = wheel_json(&["--slip", "0.1,0.3", "--slip-angle-deg", "-5"]);
    let straight = wheel_json(&["--slip", "0.1,0.3"]);
    let library = library_sweep(None, 5.0, &slips);
    for k in 0..slips.len() {
        // β = +5° means v_y > 0 (β = atan2(v_y, v_x)): the soil's side force is along −y, and
        // mirrored (to rounding, 1e-12 relative) at β = −5°; straight running has none.
        let fy = field(&plus[k], "lateral_force_n");
        assert!(fy < 0.0, "slip {}: fy = {fy}", slips[k]);
        let fy_minus = field(&minus[k], "lateral_force_n");
        assert!((fy + fy_minus).abs() <= 1e-12 * fy.abs(), "{fy} {fy_minus}");
        assert_eq!(field(&straight[k], "lateral_force_n"), 0.0);
        assert_same_point(&plus[k], &library[k]);
    }
}

#[test]
fn wheel_test_grousers_raise_the_drawbar_pull() {
    // Grousers shear the soil at r + λ h instead of r: the shear displacement j ∝ r_s is longer
    // at every rim angle, so more of the shear strength is mobilised and the thrust, hence the
    // drawbar pull, rises at the same slip (Ding et al. 2011).
    let slips = [0.05, 0.2];
    let plain = wheel_json(&["--slip", "0.05,0.2"]);
    let grousered = wheel_json(&[
        "--slip",
        "0.05,0.2",
        "--grouser-height-m",
        "0.01",
        "--grouser-shear-fraction",
        "1",
    ]);
    let library_plain = library_sweep(None, 0.0, &slips);
    let library_grousered = library_sweep(Some((0.01, 1.0)), 0.0, &slips);
    for k in 0..slips.len() {
        let (a, b) = (
            field(&plain[k], "drawbar_pull_n"),
            field(&grousered[k], "drawbar_pull_n"),
        );
        assert!(
            b > a,
            "slip {}: DP {b} with grousers, {a} without",
            slips[k]
        );
        assert_same_point(&plain[k], &library_plain[k]);
        assert_same_point(&grousered[k], &library_grousered[k]);
    }
}

#[test]
fn wheel_test_dynamic_rig_takes_grousers_slip_sinkage_and_bulldozing() {
    // Each effect changes the figures by more than the 1e-4 bound below (grousers: thrust,
    // slip-sinkage: sinkage, bulldozing: resistance), so the rig agrees only if it has all three.
    let effects = [
        "--slip",
        "0.1",
        "--grouser-height-m",
        "0.01",
        "--grouser-shear-fraction",
        "0.5",
        "--slip-sinkage-n1",
        "0.5",
        "--slip-sinkage-n2",
        "0.3",
        "--front-bulldozing",
    ];
    let steady = wheel_json(&effects);
    let mut dynamic_args = effects.to_vec();
    dynamic_args.push("--dynamic");
    let dynamic = wheel_json(&dynamic_args);
    for key in ["sinkage_m", "drawbar_pull_n", "torque_nm"] {
        let (a, b) = (field(&steady[0], key), field(&dynamic[0], key));
        // As in the test without the effects above: after 3 s the rig's transient is far
        // below 1e-4 (crates/testbed/tests/testbed.rs measures 3e-6 at 2 s for this wheel law).
        assert!(
            (a - b).abs() <= 1e-4 * a.abs().max(1.0),
            "{key}: steady {a}, dynamic {b}"
        );
    }
}

#[test]
fn wheel_test_plots_the_lateral_force_only_under_a_slip_angle() {
    for (beta, lateral_plot) in [("0", false), ("4", true)] {
        let out = temp_dir(&format!("wheel-beta-{beta}"));
        let mut args = WHEEL.to_vec();
        args.extend(DRY_SAND_INLINE);
        args.extend(["--slip", "0.1,0.3", "--slip-angle-deg", beta]);
        args.extend(["--out", out.to_str().unwrap()]);
        let o = roverdyn(&args);
        assert!(o.status.success(), "β = {beta}: {}", stderr(&o));
        let table = String::from_utf8_lossy(&o.stdout);
        assert!(table.contains("lateral_force_n"), "{table}");
        let (header, rows) = read_csv(&out.join("wheel_test.csv"));
        let k = header.iter().position(|h| h == "lateral_force_n").unwrap();
        assert_eq!(rows.iter().all(|r| r[k] < 0.0), lateral_plot, "{rows:?}");
        for ext in ["png", "svg"] {
            let f = out.join(format!("lateral_force.{ext}"));
            assert_eq!(f.exists(), lateral_plot, "β = {beta}: {}", f.display());
        }
        std::fs::remove_dir_all(out).unwrap();
    }
}

#[test]
fn wheel_test_bad_effect_flags_name_the_flag_and_exit_2() {
    let cases: [(&[&str], &str); 10] = [
        (
            &["--slip-angle-deg", "90"],
            "--slip-angle-deg: slip_angle_rad: must be finite and within ±1.5 rad",
        ),
        (
            &["--slip-angle-deg", "-120"],
            "--slip-angle-deg: slip_angle_rad: must be finite",
        ),
        (
            &["--slip-angle-deg", "5", "--dynamic"],
            "missing parameter --density-kg-per-m3: soil `dry-sand` has no density, and the side",
        ),
        (
            &["--grouser-height-m", "0.01"],
            "missing parameter --grouser-shear-fraction",
        ),
        (
            &["--grouser-shear-fraction", "0.5"],
            "missing parameter --grouser-height-m",
        ),
        (
            &[
                "--grouser-height-m",
                "-0.01",
                "--grouser-shear-fraction",
                "0.5",
            ],
            "grousers.height_m: must be finite and >= 0, got -0.01",
        ),
        (
            &["--slip-angle-deg", "5"],
            "missing parameter --density-kg-per-m3: soil `dry-sand` has no density",
        ),
        (
            &["--slip-sinkage-n1", "0.5"],
            "missing parameter --slip-sinkage-n2",
        ),
        (
            &["--slip-sinkage-n1", "-0.5", "--slip-sinkage-n2", "0"],
            "slip_sinkage.n1: must be finite and >= 0, got -0.5",
        ),
        (
            &["--front-bulldozing", "--dynamic"],
            "missing parameter --density-kg-per-m3: soil `dry-sand` has no density, and --front-bulldozing needs it",
        ),
    ];
    for (extra, expected) in cases {
        let mut args = WHEEL.to_vec();
        args.extend(["--soil", "dry-sand", "--slip", "0.1"]);
        args.extend_from_slice(extra);
        let o = roverdyn(&args);
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{extra:?}: {e}");
        assert!(e.contains(expected), "{extra:?}: {e}");
        assert!(o.stdout.is_empty(), "{extra:?}: printed results");
    }
}

#[test]
fn wheel_test_warns_when_the_dynamic_rig_does_not_settle() {
    // Slip-sinkage at high slip puts this rig in a limit cycle (crates/testbed/tests/testbed.rs);
    // the run still reports its averages, and says they are not a steady state.
    let mut args = WHEEL.to_vec();
    args.extend([
        "--soil",
        "dry-sand",
        "--slip",
        "0.4",
        "--dynamic",
        "--slip-sinkage-n1",
        "0.5",
        "--slip-sinkage-n2",
        "0.3",
    ]);
    let o = roverdyn(&args);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("warning: slip 0.4: the rig did not settle"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn run_prints_the_energy_ledger_of_the_summary() {
    let out = temp_dir("ledger");
    let file = repo().join("examples/dc_motor_pendulum.toml");
    let o = roverdyn(&[
        "run",
        file.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let c = &summary["components"][0];
    assert_eq!(c["name"], "drivetrain");
    let (supplied, dissipated) = (
        c["supplied_j"].as_f64().unwrap(),
        c["dissipated_j"].as_f64().unwrap(),
    );
    // The example's header: 37.53 J in, 31.45 J dissipated over the 4 s.
    assert!((supplied - 37.53).abs() < 0.005 && (dissipated - 31.45).abs() < 0.005);
    let stdout = String::from_utf8_lossy(&o.stdout);
    let line = stdout
        .lines()
        .find(|l| l.trim_start().starts_with("drivetrain"))
        .unwrap_or_else(|| panic!("no ledger line in {stdout}"));
    assert!(line.contains(&format!("{supplied:.4}")), "{line}");
    std::fs::remove_dir_all(out).unwrap();
}

#[test]
fn wheel_test_dynamic_rig_under_a_slip_angle_agrees_with_the_steady_state_solver() {
    let mut common = WHEEL.to_vec();
    common.extend([
        "--soil",
        "dry-sand",
        "--density-kg-per-m3",
        "1600",
        "--slip-angle-deg",
        "8",
        "--slip",
        "0.2",
        "--json",
    ]);
    let parse = |o: &Output| -> serde_json::Value {
        assert!(o.status.success(), "{}", stderr(o));
        serde_json::from_slice(&o.stdout).unwrap()
    };
    let steady = parse(&roverdyn(&common));
    common.push("--dynamic");
    let dynamic = parse(&roverdyn(&common));
    for key in [
        "sinkage_m",
        "drawbar_pull_n",
        "torque_nm",
        "lateral_force_n",
    ] {
        let (a, b) = (
            steady[key].as_f64().unwrap(),
            dynamic[key].as_f64().unwrap(),
        );
        // As for β = 0 above: the rig's transient after 3 s is far below 1e-4.
        assert!(
            (a - b).abs() <= 1e-4 * a.abs().max(1.0),
            "{key}: steady {a}, dynamic {b}"
        );
    }
    assert!(steady["lateral_force_n"].as_f64().unwrap() < -1.0);
}
