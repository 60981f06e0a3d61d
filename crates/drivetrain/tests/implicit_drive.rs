//! The linearly implicit drivetrain step (`crates/drivetrain/src/implicit.rs`) against the
//! explicit RK4 at a small step (a second algorithm): a DC wheel drive (maxon RE 40, 156:1
//! gearhead with its 3000 N·m/rad shaft spring, PI speed control) spinning a rover wheel up
//! against a viscous load. The shaft spring on the wheel's 0.01125 kg·m² is the stiff mode
//! that bounds an explicit step: ω = √(k/J) = 516 rad/s with c/J = 444 /s, so explicit Euler on
//! the spring's twist is unstable above 1.7 ms; the winding's R/L = 3646 /s bounds RK4 at
//! 0.76 ms. The wheel starts at rest, where the audit's runaway check has only its 1e-9 J
//! floor as the energy scale and the explicit booking of the drive's first steps (each step's
//! supply power taken at its start) trips it at any step; the check is relaxed and the tests
//! judge the audit's residual against the energy the drive supplied.

use roverdyn_integrators::IntegratorKind;
use roverdyn_sim::{RunOutcome, RunSettings, RunStatus, simulate_assembly};

const SCENARIO: &str = r#"
version = 1
name = "a DC wheel drive spinning a wheel against a viscous load"
gravity_m_per_s2 = [0, 0, -9.81]

[simulation]
duration_s = 1.0
dt_s = 1e-4
integrator = "rk4"

[output]
sample_interval_s = 0.01

[[bodies]]
name = "wheel"
mass_kg = 1.0
inertia_kg_m2 = [0.00646, 0.01125, 0.00646]

[[joints]]
name = "axle"
type = "revolute"
parent = "world"
child = "wheel"
axis = [0, 1, 0]
damping_n_m_s_per_rad = 2.0

[[drivetrain.drive]]
name = "drive"
joint = "axle"
motor = "maxon-re40-148867"
gearbox = "wheel-gearhead-156"
speed_schedule = { time_s = [0.0, 0.1, 0.4], rad_per_s = [0.0, 0.0, 2.0] }
speed_kp_v_s_per_rad = 2.0
speed_ki_v_per_rad = 200.0
"#;

fn run(kind: IntegratorKind, dt_s: f64) -> RunOutcome {
    let dir = std::env::temp_dir().join(format!("roverdyn-implicit-drive-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    // One file per test thread: the tests of this binary run at once, and one writing the
    // file while another reads it gave the reader an empty scenario.
    let file =
        dir.join(format!("drive-{:?}.toml", std::thread::current().id()).replace(['(', ')'], ""));
    std::fs::write(&file, SCENARIO).unwrap();
    let s = roverdyn_scenario::load(&file).unwrap_or_else(|e| panic!("{e}"));
    let mut integ = s.settings.integrator_settings();
    integ.kind = kind;
    let mut settings = RunSettings::new(s.settings.duration_s, dt_s, integ).sampled_every(0.01);
    settings.max_relative_energy_residual = 1e6;
    simulate_assembly(
        &s.model,
        s.components().unwrap(),
        &s.initial_state,
        &settings,
        &mut |_| {},
    )
    .unwrap()
}

fn last(out: &RunOutcome, column: &str) -> f64 {
    *out.series.column(column).unwrap().last().unwrap()
}

#[test]
fn implicit_euler_converges_to_rk4_at_first_order_and_books_its_dissipation() {
    let reference = run(IntegratorKind::Rk4, 2e-5);
    let angle = last(&reference, "axle.q");
    let mut errors = Vec::new();
    let mut dissipation = Vec::new();
    for h in [4e-4, 2e-4, 1e-4] {
        let out = run(IntegratorKind::ImplicitEuler, h);
        assert_eq!(out.summary.status, RunStatus::Completed);
        errors.push((last(&out, "axle.q") - angle).abs());
        dissipation.push(out.summary.numerical_dissipation_j.unwrap());
        println!(
            "h = {h:e}: angle error {:.3e} rad, numerical dissipation {:.3e} J, residual {:.3e} J",
            errors.last().unwrap(),
            dissipation.last().unwrap(),
            out.summary.final_energy_residual_j
        );
    }
    // First order: halving the step halves the error; 1.7 to 2.3 leaves room for the second
    // order terms at these steps, and excludes order 0 (ratio 1) and order 2 (ratio 4).
    for w in errors.windows(2) {
        let ratio = w[0] / w[1];
        assert!(
            (1.7..2.3).contains(&ratio),
            "error ratio {ratio}: {errors:?}"
        );
    }
    // The energy the implicit terms remove is O(h) over the run: it halves with the step.
    for w in dissipation.windows(2) {
        let ratio = w[0] / w[1];
        assert!(
            (1.7..2.3).contains(&ratio),
            "dissipation ratio {ratio}: {dissipation:?}"
        );
    }
}

#[test]
fn implicit_euler_steps_the_drive_at_five_milliseconds_where_the_explicit_methods_diverge() {
    let reference = run(IntegratorKind::Rk4, 2e-5);
    let explicit = run(IntegratorKind::SemiImplicitEuler, 5e-3);
    println!(
        "semi-implicit Euler at 5 ms: {:?}, final speed {}",
        explicit.summary.status,
        last(&explicit, "axle.v")
    );
    assert_ne!(explicit.summary.status, RunStatus::Completed);
    let out = run(IntegratorKind::ImplicitEuler, 5e-3);
    assert_eq!(
        out.summary.status,
        RunStatus::Completed,
        "{:?}",
        out.summary.status
    );
    let (angle, want) = (last(&out, "axle.q"), last(&reference, "axle.q"));
    let (speed, want_speed) = (last(&out, "axle.v"), last(&reference, "axle.v"));
    let energy = last(&reference, "energy.supplied");
    let residual = out.summary.final_energy_residual_j;
    let dissipated = out.summary.numerical_dissipation_j.unwrap();
    println!(
        "5 ms: angle {angle} vs {want} rad, speed {speed} vs {want_speed} rad/s, supplied \
         {energy} J, numerical dissipation {dissipated:.3e} J, residual {residual:.3e} J"
    );
    // Issue 10's 1 % on the quantity of interest, the wheel's travel.
    assert!((angle / want - 1.0).abs() < 0.01, "{angle} vs {want}");
    // The PI loop holds the set speed at the end whatever the step.
    assert!((speed - want_speed).abs() < 1e-3 * want_speed);
    // The audit closes: the implicit step's losses are booked as numerical dissipation and
    // what is left is a small part of the energy moved.
    assert!(
        residual.abs() < 0.01 * energy,
        "residual {residual} J of {energy} J"
    );
}
