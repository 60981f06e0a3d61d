//! Cost of whole simulation steps, every stage included (integrate with its rate evaluations,
//! health check, after-step; no sample is recorded inside the measured span): the one-joint
//! pendulum with RK4 (issue 10's per-step goal) and the MuJoCo peer's flat Type-E-like rover
//! with semi-implicit Euler.

use criterion::{Criterion, criterion_group, criterion_main};
use roverdyn_scenario::{Scenario, load};
use roverdyn_sim::{RunSettings, Simulation};
use std::path::Path;

fn scenario(file: &str) -> Scenario {
    load(
        Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../examples")
            .join(file),
    )
    .unwrap()
}

/// `steps` steps per iteration of a run that records only at its very end, far away.
fn bench_steps(c: &mut Criterion, label: &str, file: &str, steps: u32) {
    let s = scenario(file);
    let dt = s.settings.dt_s;
    let settings = RunSettings::new(1e6, dt, s.settings.integrator_settings()).sampled_every(1e6);
    let mut sim = Simulation::new(
        &s.model,
        s.components().unwrap(),
        &s.initial_state,
        &settings,
    )
    .unwrap();
    c.bench_function(label, |b| {
        b.iter(|| {
            let t_stop = sim.state().t + f64::from(steps) * dt * 0.999;
            sim.run_until(t_stop, &mut [], &mut |_| {}).unwrap();
        })
    });
}

fn bench(c: &mut Criterion) {
    bench_steps(
        c,
        "step/simple_pendulum_rk4_x100",
        "simple_pendulum.toml",
        100,
    );
    bench_steps(
        c,
        "step/type_e_like_flat_sie_x10",
        "peer/type_e_like_flat.toml",
        10,
    );
}

criterion_group!(benches, bench);
criterion_main!(benches);
