//! `[[servos]]`: a saturated velocity servo spins up a flywheel as the closed form says, the
//! audit books its work as supplied, and bad tables are errors at their field.

use roverdyn_scenario::parse_spec;
use roverdyn_sim::{RunSettings, TimeSeries, simulate_assembly};

/// A flywheel J = 2 kg·m² on a hinge about z, no gravity, under the servo table `servo`.
fn flywheel(servo: &str) -> String {
    format!(
        r#"
version = 1
gravity_m_per_s2 = [0, 0, 0]
[simulation]
duration_s = 2.0
dt_s = 1e-3
integrator = "rk4"
[output]
sample_interval_s = 0.1
[[bodies]]
name = "wheel"
mass_kg = 1.0
inertia_kg_m2 = [1.0, 1.0, 2.0]
[[joints]]
name = "spin"
type = "revolute"
parent = "world"
child = "wheel"
axis = [0, 0, 1]
{servo}
"#
    )
}

fn run(text: &str) -> TimeSeries {
    let s = parse_spec("servo.toml", text)
        .and_then(|s| s.build())
        .unwrap_or_else(|e| panic!("{e}"));
    let st = &s.settings;
    let settings = RunSettings::new(st.duration_s, st.dt_s, st.integrator_settings())
        .sampled_every(st.sample_interval_s);
    let out = simulate_assembly(
        &s.model,
        s.components().unwrap(),
        &s.initial_state,
        &settings,
        &mut |_| {},
    )
    .unwrap();
    out.series
}

fn at(s: &TimeSeries, name: &str, t: f64) -> f64 {
    let ts = s.column("t").unwrap();
    let k = ts.iter().position(|&x| (x - t).abs() < 1e-9).unwrap();
    s.column(name).unwrap()[k]
}

#[test]
fn a_saturated_servo_spins_up_a_flywheel_as_the_closed_form_says() {
    // kv = 4 N·m·s/rad, limit 5 N·m, ω* = 3 rad/s, J = 2 kg·m². Saturated while
    // kv (ω* − ω) > 5, i.e. ω < 1.75: ω = (5 / 2) t until t₁ = 0.7 s; then
    // ω = 3 − 1.25 exp(−kv (t − t₁) / J).
    let s = run(&flywheel(
        "[[servos]]\njoint = \"spin\"\ngain_n_m_s_per_rad = 4.0\ntorque_limit_n_m = 5.0\nspeed_rad_per_s = 3.0",
    ));
    let omega = |t: f64| {
        if t <= 0.7 {
            2.5 * t
        } else {
            3.0 - 1.25 * (-2.0 * (t - 0.7)).exp()
        }
    };
    // RK4 is exact to round-off on each phase (a linear ODE, 1 ms steps: its local error
    // (h λ)⁵/120 with λ = 2/s is 3e-16); the step across the kink at t₁ errs by about
    // h² kv ω̇ / J ≈ 5e-6 rad/s. 1e-4 is 20 times that and far below the phases' difference.
    for t in [0.3, 0.5, 0.7, 1.0, 1.5, 2.0] {
        let got = at(&s, "spin.v", t);
        assert!(
            (got - omega(t)).abs() < 1e-4,
            "t = {t}: {got} vs {}",
            omega(t)
        );
    }
    assert_eq!(at(&s, "spin_servo.effort", 0.5), 5.0);
    assert_eq!(at(&s, "spin_servo.setpoint", 0.5), 3.0);
    // Energy: the servo's work is the flywheel's kinetic energy, ½ J ω².
    let supplied = at(&s, "audit.spin_servo.supplied_j", 2.0);
    let kinetic = 0.5 * 2.0 * at(&s, "spin.v", 2.0).powi(2);
    assert!(
        (supplied - kinetic).abs() < 1e-9 * kinetic,
        "{supplied} vs {kinetic}"
    );
}

#[test]
fn a_servo_follows_a_schedule_and_takes_a_template() {
    let s = run(&flywheel(
        "[templates.servo.fast]\ngain_n_m_s_per_rad = 1000.0\n\
         [[servos]]\ntemplate = \"fast\"\nname = \"drive\"\njoint = \"spin\"\n\
         speed_schedule = { time_s = [0.0, 1.0], rad_per_s = [0.0, 2.0] }",
    ));
    // A stiff servo (time constant J / kv = 2 ms) tracks the ramp 2t with the lag
    // ω̇ J / kv = 2 × 2 / 1000 = 4 mrad/s.
    let got = at(&s, "spin.v", 0.5);
    assert!((got - (1.0 - 0.004)).abs() < 1e-6, "{got}");
    assert_eq!(at(&s, "drive.setpoint", 1.5), 2.0);
}

#[test]
fn bad_servo_tables_are_errors_at_their_field() {
    let cases = [
        (
            "joint = \"elbow\"\ngain_n_m_s_per_rad = 1.0\nspeed_rad_per_s = 1.0",
            "servos[0].joint",
        ),
        (
            "joint = \"spin\"\ngain_n_m_s_per_rad = 0.0\nspeed_rad_per_s = 1.0",
            "servos[0].gain_n_m_s_per_rad",
        ),
        (
            "joint = \"spin\"\ngain_n_m_s_per_rad = 1.0\ntorque_limit_n_m = -1.0\nspeed_rad_per_s = 1.0",
            "servos[0].torque_limit_n_m",
        ),
        (
            "joint = \"spin\"\ngain_n_m_s_per_rad = 1.0",
            "servos[0].speed_rad_per_s",
        ),
        (
            "name = \"a,b\"\njoint = \"spin\"\ngain_n_m_s_per_rad = 1.0\nspeed_rad_per_s = 1.0",
            "servos[0].name",
        ),
        (
            "joint = \"spin\"\ngain_n_m_s_per_rad = 1.0\nspeed_rad_per_s = 1.0\nspeed_schedule = { time_s = [0.0], rad_per_s = [1.0] }",
            "servos[0].speed_schedule",
        ),
    ];
    for (table, field) in cases {
        let text = flywheel(&format!("[[servos]]\n{table}"));
        let e = parse_spec("servo.toml", &text)
            .and_then(|s| s.build())
            .err()
            .unwrap_or_else(|| panic!("{field}: accepted"))
            .to_string();
        assert!(e.contains(field), "{field}: {e}");
    }
}
