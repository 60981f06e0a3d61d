//! The implicit-damping Euler method on a mass–spring–damper `m q̈ = −k q − c q̇`, whose exact
//! solution is closed form, and whose implicit recurrence can be written by hand:
//! `(m + h c) v̇ = −k q − c v`, `v₊ = v + h v̇`, `q₊ = q + h v₊`.

use nalgebra::DVector;
use roverdyn_integrators::{Integrator, IntegratorKind, IntegratorSettings, ManifoldOde};

/// `x = [v, E_dissipated]`; the damper's power `c v²` is booked at `v`, as the simulator's
/// audit books it.
struct MassSpringDamper {
    m: f64,
    k: f64,
    c: f64,
    /// Whether it provides `rates_implicit` (without, the method is semi-implicit Euler).
    implicit: bool,
}

impl MassSpringDamper {
    fn force(&self, q: f64, v: f64) -> f64 {
        -self.k * q - self.c * v
    }

    fn energy(&self, q: f64, v: f64) -> f64 {
        0.5 * self.m * v * v + 0.5 * self.k * q * q
    }

    /// Exact `(q, v)` at `t` from `q(0) = 1`, `v(0) = 0`, for an overdamped or underdamped
    /// system (`c² ≠ 4 m k`), from the complex roots of `m r² + c r + k = 0`.
    fn exact(&self, t: f64) -> (f64, f64) {
        let disc = self.c * self.c - 4.0 * self.m * self.k;
        let a = -self.c / (2.0 * self.m);
        if disc > 0.0 {
            let s = disc.sqrt() / (2.0 * self.m);
            let (r1, r2) = (a + s, a - s);
            // A + B = 1, A r1 + B r2 = 0.
            let b = r1 / (r1 - r2);
            let a1 = 1.0 - b;
            (
                a1 * (r1 * t).exp() + b * (r2 * t).exp(),
                a1 * r1 * (r1 * t).exp() + b * r2 * (r2 * t).exp(),
            )
        } else {
            let w = (-disc).sqrt() / (2.0 * self.m);
            let e = (a * t).exp();
            let (s, c) = (w * t).sin_cos();
            (e * (c - a / w * s), -e * s * (w + a * a / w))
        }
    }
}

impl ManifoldOde for MassSpringDamper {
    fn nq(&self) -> usize {
        1
    }
    fn nt(&self) -> usize {
        1
    }
    fn nx(&self) -> usize {
        2
    }
    fn rates(
        &mut self,
        _t: f64,
        q: &DVector<f64>,
        x: &DVector<f64>,
        dq: &mut DVector<f64>,
        dx: &mut DVector<f64>,
    ) {
        dq[0] = x[0];
        dx[0] = self.force(q[0], x[0]) / self.m;
        dx[1] = self.c * x[0] * x[0];
    }
    fn rates_implicit(
        &mut self,
        t: f64,
        q: &DVector<f64>,
        x: &DVector<f64>,
        h: f64,
        dq: &mut DVector<f64>,
        dx: &mut DVector<f64>,
    ) -> bool {
        if !self.implicit {
            return false;
        }
        self.rates(t, q, x, dq, dx);
        dx[0] = self.force(q[0], x[0]) / (self.m + h * self.c);
        true
    }
    fn damping_form(&self, a: &[f64], b: &[f64]) -> f64 {
        a[0] * self.c * b[0]
    }
    fn retract(&self, q: &DVector<f64>, dq: &DVector<f64>, out: &mut DVector<f64>) {
        out[0] = q[0] + dq[0];
    }
}

/// The end of a run of `n` steps to `t_end`: `(q, v)`, the booked dissipation and the summed
/// numerical dissipation.
struct Run {
    q: f64,
    v: f64,
    dissipated_j: f64,
    numerical_j: f64,
}

fn run(sys: &mut MassSpringDamper, kind: IntegratorKind, t_end: f64, n: u32) -> Run {
    let h = t_end / f64::from(n);
    let mut integ = Integrator::for_system(&IntegratorSettings::new(kind), sys).unwrap();
    let (mut q, mut x) = (DVector::from_element(1, 1.0), DVector::zeros(2));
    let (mut t, mut numerical_j) = (0.0, 0.0);
    for _ in 0..n {
        let info = integ.step(sys, t, &mut q, &mut x, h).unwrap();
        numerical_j += info.numerical_dissipation_j;
        t += h;
    }
    Run {
        q: q[0],
        v: x[0],
        dissipated_j: x[1],
        numerical_j,
    }
}

/// A damper with `c h / m = 10`: explicit Euler's amplification of the damper mode is
/// `|1 − c h/m| = 9`, so the step is five times beyond its bound of 2.
const STIFF: MassSpringDamper = MassSpringDamper {
    m: 1.0,
    k: 100.0,
    c: 1000.0,
    implicit: true,
};
const STIFF_STEP_S: f64 = 0.01;

#[test]
fn a_stiff_damper_follows_the_implicit_recurrence_where_semi_implicit_euler_diverges() {
    let mut sys = STIFF;
    let n = 200;
    let end = run(
        &mut sys,
        IntegratorKind::ImplicitEuler,
        n as f64 * STIFF_STEP_S,
        n,
    );
    let (s, h) = (STIFF, STIFF_STEP_S);
    let (mut q, mut v) = (1.0, 0.0);
    for _ in 0..n {
        v += h * s.force(q, v) / (s.m + h * s.c);
        q += h * v;
    }
    // The same floating-point operations in the same order, up to the integrator's
    // factorisation of `h·(f / (m + hc))`: a few ulps per step, compounded over 200 steps of a
    // contracting map (the recurrence is stable, so errors do not grow).
    assert!(
        (end.q - q).abs() < 1e-12 && (end.v - v).abs() < 1e-12,
        "{} {}",
        end.q,
        q
    );
    assert!(
        end.q.abs() < 1.0 && end.q > 0.0,
        "overdamped decay, q = {}",
        end.q
    );
    let mut explicit = MassSpringDamper {
        implicit: false,
        ..STIFF
    };
    let blown = run(&mut explicit, IntegratorKind::ImplicitEuler, 0.1, 10);
    assert!(
        blown.q.abs() > 1e3,
        "semi-implicit Euler should diverge, q = {}",
        blown.q
    );
}

/// Max error of `(q, v)` at `t_end` against the closed form.
fn error(sys: &MassSpringDamper, kind: IntegratorKind, t_end: f64, n: u32) -> f64 {
    let mut s = MassSpringDamper { ..*sys };
    let r = run(&mut s, kind, t_end, n);
    let (qe, ve) = sys.exact(t_end);
    (r.q - qe).abs().max((r.v - ve).abs())
}

fn orders(values: &[f64]) -> Vec<f64> {
    values.windows(2).map(|w| (w[0] / w[1]).log2()).collect()
}

// Bands on an observed order: ±0.15, as in `harmonic_oscillator.rs`: the O(h) correction to the
// leading error term at these steps; a method of order 0 or 2 falls outside.

#[test]
fn it_converges_at_first_order_on_a_stiff_damper() {
    let t_end = 2.0;
    // From c h/m = 10 down to 1.25: every step is beyond explicit Euler's bound.
    let errors: Vec<f64> = [200, 400, 800, 1600]
        .map(|n| error(&STIFF, IntegratorKind::ImplicitEuler, t_end, n))
        .to_vec();
    let p = orders(&errors);
    let shown: Vec<String> = errors.iter().map(|e| format!("{e:.3e}")).collect();
    eprintln!("stiff damper: errors {shown:?}, orders {p:.3?}");
    for o in p {
        assert!((o - 1.0).abs() < 0.15, "order {o}");
    }
}

/// An underdamped oscillator (ζ = 0.25) at steps inside explicit Euler's bound.
const MILD: MassSpringDamper = MassSpringDamper {
    m: 1.0,
    k: 4.0,
    c: 1.0,
    implicit: true,
};

#[test]
fn at_small_steps_it_reproduces_semi_implicit_euler_at_first_order() {
    let t_end = 5.0;
    let gaps: Vec<f64> = [100, 200, 400, 800]
        .map(|n| {
            let a = run(
                &mut MassSpringDamper { ..MILD },
                IntegratorKind::ImplicitEuler,
                t_end,
                n,
            );
            let b = run(
                &mut MassSpringDamper { ..MILD },
                IntegratorKind::SemiImplicitEuler,
                t_end,
                n,
            );
            (a.q - b.q).abs().max((a.v - b.v).abs())
        })
        .to_vec();
    let p = orders(&gaps);
    eprintln!("implicit vs semi-implicit Euler: gaps {gaps:.3?}, orders {p:.3?}");
    for o in &p {
        assert!((o - 1.0).abs() < 0.15, "order {o}");
    }
    let errors: Vec<f64> = [100, 200, 400, 800]
        .map(|n| error(&MILD, IntegratorKind::ImplicitEuler, t_end, n))
        .to_vec();
    for o in orders(&errors) {
        assert!((o - 1.0).abs() < 0.15, "order against the closed form {o}");
    }
}

#[test]
fn its_numerical_dissipation_vanishes_at_first_order_and_closes_the_audit() {
    let t_end = 2.0;
    let audit = |n: u32| {
        let mut s = MassSpringDamper { ..STIFF };
        let r = run(&mut s, IntegratorKind::ImplicitEuler, t_end, n);
        let change = STIFF.energy(r.q, r.v) - STIFF.energy(1.0, 0.0);
        (
            r.numerical_j,
            change + r.dissipated_j,
            change + r.dissipated_j + r.numerical_j,
        )
    };
    let rows: Vec<(f64, f64, f64)> = [200, 400, 800, 1600].map(audit).to_vec();
    eprintln!("(numerical, residual without it, residual with it): {rows:.4?}");
    let numerical: Vec<f64> = rows.iter().map(|r| r.0.abs()).collect();
    for o in orders(&numerical) {
        assert!(
            (o - 1.0).abs() < 0.15,
            "order of the numerical dissipation {o}"
        );
    }
    for (numerical, without, with) in rows {
        assert!(numerical != 0.0);
        assert!(with.abs() < without.abs(), "{with} vs {without}");
    }
}
