//! `examples/rover_on_sand.toml` end to end: a four-wheeled rover with speed-controlled DC wheel
//! drives on Wong-Reece dry sand reaches a steady traverse, and every wheel is where the
//! single-wheel steady-state solver (`roverdyn wheel-test`) puts a wheel at the same load and
//! slip. The two routes share only the soil law: one is the whole vehicle (free-floating
//! chassis, contact geometry, drivetrain bond graphs, RK4), the other Brent's method on one
//! wheel's vertical balance.

use std::path::{Path, PathBuf};

mod common;
use common::roverdyn;

fn example() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/rover_on_sand.toml")
}

/// `timeseries.csv` as a lookup `(column, t) -> value` at the first sample at or after `t`.
fn table(dir: &Path) -> impl Fn(&str, f64) -> f64 + use<> {
    let text = std::fs::read_to_string(dir.join("timeseries.csv")).unwrap();
    let mut lines = text.lines();
    let header: Vec<String> = lines
        .next()
        .unwrap()
        .split(',')
        .map(str::to_string)
        .collect();
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    move |name: &str, t: f64| {
        let k = header
            .iter()
            .position(|h| h == name)
            .unwrap_or_else(|| panic!("no column {name}"));
        let row = rows
            .iter()
            .find(|r| r[0] >= t - 1e-9)
            .unwrap_or_else(|| rows.last().unwrap());
        row[k]
    }
}

/// `roverdyn wheel-test` for this rover's wheel at one load and slip.
fn solver(load_n: f64, slip: f64) -> serde_json::Value {
    let (load, slip) = (load_n.to_string(), slip.to_string());
    let o = roverdyn(&[
        "wheel-test",
        "--soil",
        "dry-sand",
        "--radius-m",
        "0.15",
        "--width-m",
        "0.1",
        "--load-n",
        &load,
        "--slip",
        &slip,
        "--json",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    serde_json::from_slice(&o.stdout).unwrap()
}

/// Runs `file` through the CLI into a fresh directory and returns the directory.
fn run_example(file: &Path, tag: &str) -> PathBuf {
    let out = std::env::temp_dir().join(format!("roverdyn-rover-{tag}-{}", std::process::id()));
    let o = roverdyn(&[
        "run",
        file.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    out
}

const WHEELS: [&str; 4] = ["fl", "fr", "rl", "rr"];
const RADIUS_M: f64 = 0.15;
const WHEELBASE_M: f64 = 0.6;
/// Chassis and four wheels [kg].
const MASS_KG: f64 = 36.0 + 4.0 * 1.0;

/// What one wheel does at the end of a run.
struct WheelEnd {
    load_n: f64,
    pull_n: f64,
    torque_nm: f64,
}

/// At the end of the run in `out` (time `end`), each wheel is where the steady-state solver puts
/// a wheel at its load and slip, its drive supplies the soil's torque, and the whole vehicle is
/// in Newton-Euler balance: the soil's wrenches carry the weight and have no moment about the
/// centre of mass (the chassis origin: the wheels sit symmetrically about it).
fn assert_steady_traverse(
    out: &Path,
    end: f64,
) -> std::collections::BTreeMap<&'static str, WheelEnd> {
    let at = table(out);
    let col = |name: &str| at(name, end);
    let r = RADIUS_M;
    let mut wheels = std::collections::BTreeMap::new();
    let centre = [col("float.px"), col("float.py"), col("float.pz")];
    let (mut force, mut moment_y) = ([0.0; 3], 0.0);
    for w in WHEELS {
        let c = |s: &str| col(&format!("wheel_{w}_contact.terrain.{s}"));
        let (fz, slip) = (c("normal_force_n"), c("slip"));
        let fx = c("longitudinal_force_n");
        // The soil's moment on the wheel about its axle: the couple plus the contact force's
        // moment, −r Fx, about the centre; the driving torque T is its opposite.
        let t_soil = -(c("axle_moment_nm") - r * fx);
        let s = solver(fz, slip);
        let f = |k: &str| s[k].as_f64().unwrap();
        println!(
            "{w}: load {fz:.4} N, slip {slip:.5}: DP {fx:.5} / {:.5} N, T {t_soil:.5} / {:.5} N·m, z {:.6} / {:.6} m",
            f("drawbar_pull_n"),
            f("torque_nm"),
            c("sinkage_m"),
            f("sinkage_m")
        );
        // The vehicle has reached its steady traverse (the speed loops' slowest pole is near
        // −34 1/s, the pitch and heave modes settle within 2 s), so each wheel is in the
        // solver's balance up to the solver's own tolerance (1e-9 of the load) and the rest of
        // the transient: 1e-5 of the load and of W r is a factor > 10 above the differences
        // measured when this test was written.
        assert!(
            (fx - f("drawbar_pull_n")).abs() < 1e-5 * fz,
            "{w}: drawbar pull"
        );
        assert!(
            (t_soil - f("torque_nm")).abs() < 1e-5 * fz * r,
            "{w}: torque"
        );
        assert!(
            (c("sinkage_m") - f("sinkage_m")).abs() < 1e-5 * f("sinkage_m"),
            "{w}: sinkage"
        );
        // The drive supplies what the soil resists.
        let drive = col(&format!("drivetrain.drive_{w}.joint.effort"));
        assert!(
            (drive - t_soil).abs() < 1e-5 * fz * r,
            "{w}: drive torque {drive}"
        );
        // The wheel receives the opposite of the environment port's wrench (world axes,
        // moment about the contact point).
        let f_w = [
            -c("env_force_x_n"),
            -c("env_force_y_n"),
            -c("env_force_z_n"),
        ];
        let arm = [
            c("contact_x_m") - centre[0],
            c("contact_y_m") - centre[1],
            c("contact_z_m") - centre[2],
        ];
        moment_y += arm[2] * f_w[0] - arm[0] * f_w[2] - c("env_moment_y_nm");
        for k in 0..3 {
            force[k] += f_w[k];
        }
        wheels.insert(
            w,
            WheelEnd {
                load_n: fz,
                pull_n: fx,
                torque_nm: t_soil,
            },
        );
    }
    let weight = MASS_KG * 9.81;
    println!(
        "Σ F = [{:.3e}, {:.3e}, {:.6}] N (weight {weight:.6} N), Σ My about the centre {moment_y:.3e} N·m",
        force[0], force[1], force[2]
    );
    // Steady state to the same 1e-5 as the wheel balances, on the weight and on weight × L.
    assert!(force[0].abs() < 1e-5 * weight && force[1].abs() < 1e-5 * weight);
    assert!((force[2] - weight).abs() < 1e-5 * weight);
    assert!(moment_y.abs() < 1e-5 * weight * WHEELBASE_M);
    wheels
}

/// The run's audit closes, from the motor supplies to the soil, to `share` of the energy
/// supplied.
fn assert_audit_closes(out: &Path, end: f64, share: f64) {
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let residual = summary["max_abs_energy_residual_j"].as_f64().unwrap();
    let supplied = table(out)("energy.supplied", end);
    println!("audit residual {residual:.3e} J of {supplied:.3} J supplied");
    assert!(residual < share * supplied);
}

#[test]
fn every_wheel_of_the_traversing_rover_matches_the_steady_state_solver() {
    let out = run_example(&example(), "flat");
    let end = 4.0;
    let wheels = assert_steady_traverse(&out, end);
    // Constant speed on flat ground: the drawbar pulls cancel ...
    let pull_sum: f64 = wheels.values().map(|w| w.pull_n).sum();
    assert!(pull_sum.abs() < 1e-4, "sum of drawbar pulls {pull_sum} N");
    // ... and the drive torques' reaction, which pitches the chassis nose-up, moves load from
    // the front wheels to the rear ones: about 2 ΣT / wheelbase per side, less a little for the
    // pitch it causes (the exact balance is the moment check above).
    for (front, rear) in [("fl", "rl"), ("fr", "rr")] {
        println!(
            "{front}/{rear}: load transfer {:.5} N, 2 ΣT / L = {:.5} N",
            wheels[rear].load_n - wheels[front].load_n,
            2.0 * (wheels[front].torque_nm + wheels[rear].torque_nm) / WHEELBASE_M
        );
    }
    // The energy ledger over the last second of the steady traverse: each wheel's soil took
    // T ω − DP V (the power of the soil's wrench on the rolling wheel), the drivetrain's
    // supplies gave Σ V·i. Rates are constant there, so the ledger's difference over 1 s is the
    // rate to the residual transient (1e-5 relative, as above).
    let at = table(&out);
    let col = |name: &str| at(name, end);
    let span = |name: &str| at(name, end) - at(name, end - 1.0);
    let speed = col("float.vx");
    for w in WHEELS {
        let soil = span(&format!("audit.wheel_{w}_contact.dissipated_j"));
        let spin = col(&format!("axle_{w}.v"));
        let expected = wheels[w].torque_nm * spin - wheels[w].pull_n * speed;
        println!("{w}: soil took {soil:.6} J in the last second, T ω − DP V = {expected:.6} W");
        assert!((soil - expected).abs() < 1e-5 * expected, "{w}");
    }
    let electrical: f64 = WHEELS
        .iter()
        .map(|w| col(&format!("drivetrain.drive_{w}.electrical_power_w")))
        .sum();
    let drivetrain = span("audit.drivetrain.supplied_j");
    println!("supplies gave {drivetrain:.6} J in the last second, Σ V i = {electrical:.6} W");
    assert!((drivetrain - electrical).abs() < 1e-5 * electrical);
    assert_flat_header_numbers(&col, electrical);
    // The header's "3.8 N m (front) and 5.5 N m (rear) the wheels need", to its digits.
    for w in WHEELS {
        let torque = wheels[w].torque_nm;
        let stated = if w.starts_with('f') { 3.8 } else { 5.5 };
        assert!((torque - stated).abs() < 0.05, "{w} needs {torque} N m");
    }
    // RK4 at 0.2 ms: measured 1.2e-8 of the supply, almost all of it from the first
    // half-second, when the wheels creep at the rest speed where the rolling forces fade in.
    assert_audit_closes(&out, end, 1e-6);
    std::fs::remove_dir_all(out).unwrap();
}

/// The steady-traverse numbers `examples/rover_on_sand.toml`'s header states, to the digits it
/// writes them with (half a unit of the last digit), from the end-of-run sample `col`;
/// `electrical` is Σ V·i there.
fn assert_flat_header_numbers(col: &dyn Fn(&str) -> f64, electrical: f64) {
    let near = |got: f64, stated: f64, half_digit: f64, what: &str| {
        assert!(
            (got - stated).abs() < half_digit,
            "{what}: {got}, header {stated}"
        );
    };
    let speed = col("float.vx");
    near(speed, 0.190, 5e-4, "speed [m/s]");
    for w in WHEELS {
        let slip = col(&format!("wheel_{w}_contact.terrain.slip"));
        near(slip, 0.37, 5e-3, "slip");
        let soil = col(&format!("audit.wheel_{w}_contact.dissipated_w"));
        let stated = if w.starts_with('f') { 7.5 } else { 11.2 };
        near(soil, stated, 0.05, &format!("soil power under {w} [W]"));
    }
    let sum = |name: &str| -> f64 {
        WHEELS
            .iter()
            .map(|w| col(&format!("drivetrain.drive_{w}.{name}")))
            .sum()
    };
    let soil: f64 = WHEELS
        .iter()
        .map(|w| col(&format!("audit.wheel_{w}_contact.dissipated_w")))
        .sum();
    near(electrical, 92.2, 0.05, "supplied [W]");
    near(soil, 37.3, 0.05, "soil [W]");
    near(
        col("drivetrain.dissipated_w"),
        55.0,
        0.05,
        "drivetrains [W]",
    );
    near(sum("gear_friction_loss_w"), 46.7, 0.05, "gear friction [W]");
    near(sum("winding_loss_w"), 6.3, 0.05, "windings [W]");
    near(
        sum("rotor_friction_loss_w"),
        2.0,
        0.05,
        "rotor friction [W]",
    );
    near(electrical / speed, 486.0, 0.5, "energy per metre [J/m]");
}

#[test]
fn the_rover_climbs_a_gentle_sandy_slope_and_slides_back_from_a_steeper_one() {
    let slope =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/rover_on_sandy_slope.toml");
    let out = run_example(&slope, "slope");
    let end = 6.0;
    let wheels = assert_steady_traverse(&out, end);
    // Climbing at constant speed, the soil holds the weight's component along the slope: the
    // drawbar pulls (along the slope, in the contact frames) add up to M g sin α, and the
    // normal forces to M g cos α.
    let alpha = 2f64.to_radians();
    let weight = MASS_KG * 9.81;
    let pull: f64 = wheels.values().map(|w| w.pull_n).sum();
    let normal: f64 = wheels.values().map(|w| w.load_n).sum();
    println!(
        "Σ DP {pull:.6} N vs M g sin α {:.6} N; Σ N {normal:.6} vs M g cos α {:.6} N",
        weight * alpha.sin(),
        weight * alpha.cos()
    );
    assert!((pull - weight * alpha.sin()).abs() < 1e-5 * weight);
    assert!((normal - weight * alpha.cos()).abs() < 1e-5 * weight);
    // The header's M g sin α = 13.7 N, and the climbing slip, about 0.53 (both to their digits).
    assert!((weight * alpha.sin() - 13.7).abs() < 0.05);
    let at = table(&out);
    for w in WHEELS {
        let slip = at(&format!("wheel_{w}_contact.terrain.slip"), end);
        assert!((slip - 0.53).abs() < 5e-3, "{w} climbs at slip {slip}");
    }
    assert!(
        at("float.vx", end) > 0.1,
        "climbing at {} m/s",
        at("float.vx", end)
    );
    // Measured 6.4e-9 of the supply: as on flat sand, the creep of the first half-second.
    assert_audit_closes(&out, end, 1e-6);
    std::fs::remove_dir_all(out).unwrap();
    // At 6° the weight's component, 41 N, exceeds the largest drawbar pull the four wheels can
    // develop at any slip (about 4 × 5.8 N on this sand, `roverdyn wheel-test`): the rover
    // cannot climb; with its wheels spinning it slides back down.
    let text = std::fs::read_to_string(&slope)
        .unwrap()
        .replace("slope_deg = 2", "slope_deg = 6")
        .replace("rpy0_deg = [0.0, -2, 0.0]", "rpy0_deg = [0.0, -6, 0.0]")
        .replace("duration_s = 6.0", "duration_s = 3.0");
    let steep = std::env::temp_dir().join(format!("roverdyn-steep-{}.toml", std::process::id()));
    std::fs::write(&steep, text).unwrap();
    let out = run_example(&steep, "steep");
    let at = table(&out);
    let (x1, x3) = (at("float.px", 1.0), at("float.px", 3.0));
    println!(
        "6°: chassis x {x1:.4} m at 1 s, {x3:.4} m at 3 s; slip {:.3}",
        at("wheel_fl_contact.terrain.slip", 3.0)
    );
    assert!(x3 < x1, "the rover should not make progress up a 6° slope");
    // Spinning against its travel the wheels are in the blend of full slip and a locked slide,
    // and the locked limit's lateral shear (Ishigami's per-axis law, ρ = ∞) is a step in the
    // tiny side-slip: the audit error is first order in the step (measured 1.3e-5 of the supply
    // at 0.2 ms, 0.55e-5 at 0.1 ms). 1e-4 bounds it with the margin of the other runs.
    assert_audit_closes(&out, 3.0, 1e-4);
    std::fs::remove_dir_all(out).unwrap();
    std::fs::remove_file(steep).unwrap();
    // The steady-state estimate for a wheel carrying a quarter of the weight lies between the
    // slope the rover climbed and the one it could not: `wheel-test --gradeability`.
    let load = (MASS_KG * 9.81 / 4.0).to_string();
    let o = roverdyn(&[
        "wheel-test",
        "--soil",
        "dry-sand",
        "--radius-m",
        "0.15",
        "--width-m",
        "0.1",
        "--load-n",
        &load,
        "--gradeability",
        "--json",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let g: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let deg = g["gradeability_deg"].as_f64().unwrap();
    println!("gradeability {deg:.3} deg at slip {}", g["slip"]);
    assert!(deg > 2.0 && deg < 6.0, "gradeability {deg} deg");
    // The header's figures: the largest drawbar pull 5.8 N, about 6 % of the load (one digit:
    // within 0.5 %), a gradeability of 3.4°.
    let pull = g["drawbar_pull_n"].as_f64().unwrap();
    assert!((pull - 5.8).abs() < 0.05, "largest drawbar pull {pull} N");
    assert!((pull / (MASS_KG * 9.81 / 4.0) - 0.06).abs() < 5e-3);
    assert!((deg - 3.4).abs() < 0.05, "gradeability {deg} deg");
}
