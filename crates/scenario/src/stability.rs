//! Warnings before a run about initial conditions that make the first steps unstable.
//!
//! A contact spring of stiffness k on a body of mass m is an oscillator of ω = √(k/m). An
//! explicit method with a fixed step h is stable for it only while h·ω stays inside the
//! method's stability interval on the imaginary axis: |h·ω| < 2 for semi-implicit (symplectic)
//! Euler and < 2√2 ≈ 2.83 for classic RK4 (Hairer & Wanner, *Solving ODEs II*, §IV.2, the
//! stability function R(iy) of RK4). The wheel's own body mass is the smallest mass the spring
//! can move, so the bound is on the safe side: a wheel whose body is rigidly joined to a heavy
//! chassis may be stable above it. The adaptive method chooses its own steps and is not checked.
//!
//! A component state with a stiff self-term `ẋ = λ x` (λ < 0: a motor winding's `−R/L`) is the
//! other bound: an explicit method is stable on it only while `h|λ|` stays inside its interval
//! on the negative real axis, 2 for explicit Euler (what semi-implicit Euler does to component
//! states) and 2.785 for RK4 (Hairer & Wanner, *Solving ODEs II*, §IV.2, Fig. 2.1). The
//! exponential and implicit-damping methods take that term exactly or linearly implicitly, and
//! have no such bound.

use roverdyn_integrators::IntegratorKind;
use roverdyn_multibody::Model;

use roverdyn_system::Component;

use crate::spec::{ScenarioSpec, SimSettings};

/// Where RK4's stability function `1 + z + z²/2 + z³/6 + z⁴/24` leaves the unit disc on the
/// negative real axis, `z = −2.78529…` (the root of `|R(z)| = 1` there).
const RK4_REAL_AXIS_BOUND: f64 = 2.785_293_563_405_282;

/// The largest h·ω for which `kind` is stable on an undamped oscillator, or `None` when the
/// method picks its own step.
pub fn oscillator_step_bound(kind: IntegratorKind) -> Option<f64> {
    match kind {
        // The implicit-damping method takes the contacts' springs explicitly, as semi-implicit
        // Euler does; only their dampers are implicit.
        IntegratorKind::SemiImplicitEuler | IntegratorKind::ImplicitEuler => Some(2.0),
        // The exponential method takes the contacts' springs explicitly, as RK4 does.
        IntegratorKind::Rk4 | IntegratorKind::Etdrk4 => Some(2.0 * std::f64::consts::SQRT_2),
        IntegratorKind::Dopri5 => None,
    }
}

/// The largest `h|λ|` for which `kind` is stable on a decaying state `ẋ = λ x`, or `None` when
/// it takes stiff self-terms exactly or implicitly, or picks its own step.
pub fn decay_step_bound(kind: IntegratorKind) -> Option<f64> {
    match kind {
        // Component states take an explicit Euler step: |1 + hλ| ≤ 1.
        IntegratorKind::SemiImplicitEuler => Some(2.0),
        IntegratorKind::Rk4 => Some(RK4_REAL_AXIS_BOUND),
        IntegratorKind::ImplicitEuler | IntegratorKind::Etdrk4 | IntegratorKind::Dopri5 => None,
    }
}

/// One message per component whose stiffest self-term (`Component::stiff_diagonal` at its
/// initial states) is faster than the step can follow, naming the component, the time
/// constant and the step it needs.
pub fn component_step_warnings(
    components: &[Box<dyn Component>],
    settings: &SimSettings,
) -> Vec<String> {
    let Some(bound) = decay_step_bound(settings.integrator) else {
        return Vec::new();
    };
    let mut warnings = Vec::new();
    for c in components {
        let n = c.n_states();
        if n == 0 {
            continue;
        }
        let (mut x, mut lambda, mut weight) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        c.initial_states(&mut x);
        c.stiff_diagonal(&x, &mut lambda, &mut weight);
        let fastest = lambda.iter().map(|l| -l).fold(0.0, f64::max);
        let h_lambda = settings.dt_s * fastest;
        if h_lambda > bound {
            warnings.push(format!(
                "component `{}`: a state decays with time constant {:.3e} s (a motor winding's L/R), and dt_s = {:e} s gives h·|λ| = {h_lambda:.3}, above the {bound:.3} within which {} is stable; the run will likely diverge (lower dt_s below {:.3e} s, or take integrator = \"etdrk4\" or \"implicit-euler\", which step it exactly or implicitly)",
                c.name(),
                1.0 / fastest,
                settings.dt_s,
                settings.integrator,
                bound / fastest
            ));
        }
    }
    warnings
}

/// One message per wheel or contact body whose normal contact spring is stiffer than the step
/// can follow, naming the key (`contact.wheels[i].normal_stiffness_n_per_m`,
/// `contact.bodies[i].…`) and the bound used. A body contact's spheres are springs of that
/// stiffness each; one of them alone on the body is the oscillator checked.
pub fn contact_step_warnings(spec: &ScenarioSpec, model: &Model) -> Vec<String> {
    let s = &spec.settings;
    let Some(bound) = oscillator_step_bound(s.integrator) else {
        return Vec::new();
    };
    let wheels = spec.contact.wheels.iter().enumerate().filter_map(|(i, w)| {
        let k = w.normal_stiffness_n_per_m?;
        Some((format!("contact.wheels[{i}]"), k, w.body.as_str()))
    });
    let bodies = spec.contact.bodies.iter().enumerate().map(|(i, b)| {
        let k = b.normal_stiffness_n_per_m;
        (format!("contact.bodies[{i}]"), k, b.body.as_str())
    });
    let mut warnings = Vec::new();
    for (path, k, body_name) in wheels.chain(bodies) {
        let Some(body) = model.body_by_name(body_name) else {
            continue;
        };
        let m = model.body_inertia(body).mass();
        let h_omega = s.dt_s * (k / m).sqrt();
        if h_omega > bound {
            warnings.push(format!(
                "{path}.normal_stiffness_n_per_m: {k:e} N/m on body `{body_name}` ({m} kg) gives h·√(k/m) = {h_omega:.3} at dt_s = {:e} s, above the {bound:.3} within which {} is stable; the first steps will likely diverge (lower the stiffness or dt_s below {:.3e} s)",
                s.dt_s,
                s.integrator,
                bound * (m / k).sqrt()
            ));
        }
    }
    warnings
}

/// The share of its radius a wheel may start inside the terrain or an obstacle before it is
/// flagged: a wheel resting under load sinks a few per cent of it; half is a misplaced body.
pub const MAX_INITIAL_PENETRATION_SHARE: f64 = 0.5;

/// One message per wheel that starts deeper than [`MAX_INITIAL_PENETRATION_SHARE`] of its
/// radius inside the terrain or an obstacle, read from the `<wheel>.<surface>.penetration_m`
/// columns of the first sample (`columns`, `row`), naming the wheel's table.
pub fn initial_penetration_warnings(
    spec: &ScenarioSpec,
    columns: &[String],
    row: &[f64],
) -> Vec<String> {
    let mut warnings = Vec::new();
    for (i, w) in spec.contact.wheels.iter().enumerate() {
        let name = w.label();
        let prefix = format!("{name}.");
        let deepest = columns
            .iter()
            .zip(row)
            .filter(|(c, _)| c.starts_with(&prefix) && c.ends_with(".penetration_m"))
            .max_by(|a, b| a.1.total_cmp(b.1));
        if let Some((column, &depth)) = deepest
            && depth > MAX_INITIAL_PENETRATION_SHARE * w.radius_m
        {
            let surface = &column[prefix.len()..column.len() - ".penetration_m".len()];
            warnings.push(format!(
                "contact.wheels[{i}]: wheel `{name}` starts {depth:.4} m inside the {surface}, more than {MAX_INITIAL_PENETRATION_SHARE} of its radius {} m; check the initial position of body `{}`",
                w.radius_m, w.body
            ));
        }
    }
    warnings
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_rk4_bound_is_where_its_stability_function_leaves_the_unit_circle() {
        // R(iy) = 1 − y²/2 + y⁴/24 + i(y − y³/6); |R(iy)|² = 1 − y⁶/72 + y⁸/576 = 1 at y² = 8.
        let r2 = |y: f64| {
            let re = 1.0 - y * y / 2.0 + y.powi(4) / 24.0;
            let im = y - y.powi(3) / 6.0;
            re * re + im * im
        };
        let b = oscillator_step_bound(IntegratorKind::Rk4).unwrap();
        assert!(r2(b * (1.0 - 1e-6)) < 1.0 && r2(b * (1.0 + 1e-6)) > 1.0);
    }

    #[test]
    fn the_decay_bounds_are_where_the_stability_functions_leave_the_unit_disc() {
        let euler = |z: f64| 1.0 + z;
        let rk4 = |z: f64| 1.0 + z + z * z / 2.0 + z.powi(3) / 6.0 + z.powi(4) / 24.0;
        for (kind, r) in [
            (
                IntegratorKind::SemiImplicitEuler,
                &euler as &dyn Fn(f64) -> f64,
            ),
            (IntegratorKind::Rk4, &rk4),
        ] {
            let b = decay_step_bound(kind).unwrap();
            assert!(r(-b * (1.0 - 1e-9)).abs() < 1.0, "{kind} inside");
            assert!(r(-b * (1.0 + 1e-9)).abs() > 1.0, "{kind} outside");
        }
        assert_eq!(decay_step_bound(IntegratorKind::Etdrk4), None);
        assert_eq!(decay_step_bound(IntegratorKind::ImplicitEuler), None);
    }
}
