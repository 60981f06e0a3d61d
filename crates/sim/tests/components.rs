//! Components joined at the mechanism's ports: the assembly's energy audit closes, and bad
//! connections are rejected with the component and port named.

mod common;

use common::models::*;
use roverdyn_integrators::IntegratorKind;
use roverdyn_multibody::State;
use roverdyn_sim::{
    Component, ComponentPower, Gives, MechanismView, PortEfforts, PortRef, PortUse, SetupError,
    simulate_assembly,
};
use roverdyn_system::ComponentStates;

/// A Maxwell element (spring k in series with damper c) between the world and joint `joint`,
/// plus a constant torque source `tau0`. State: the spring's deflection s.
/// The damper's rate is q̇ − ṡ, and the series force is k s = c (q̇ − ṡ), so ṡ = q̇ − k s / c.
struct MaxwellAndSource {
    joint: String,
    dof: usize,
    k: f64,
    c: f64,
    tau0: f64,
}

impl Component for MaxwellAndSource {
    fn name(&self) -> &str {
        "maxwell"
    }
    fn ports(&self) -> Vec<PortUse> {
        vec![PortUse::joint_effort(self.joint.clone())]
    }
    fn n_states(&self) -> usize {
        1
    }
    fn evaluate(
        &mut self,
        view: &MechanismView<'_>,
        s: ComponentStates<'_>,
        ds: &mut [f64],
        e: &mut PortEfforts,
    ) -> ComponentPower {
        let s = s.continuous;
        let qd = view.v[self.dof];
        let force = self.k * s[0];
        ds[0] = qd - force / self.c;
        e.tau[self.dof] += -force + self.tau0;
        let damper_rate = qd - ds[0];
        ComponentPower {
            supplied_w: self.tau0 * qd,
            dissipated_w: self.c * damper_rate * damper_rate,
        }
    }
    fn stored_energy(&self, _view: &MechanismView<'_>, s: ComponentStates<'_>) -> f64 {
        0.5 * self.k * s.continuous[0] * s.continuous[0]
    }
    fn signal_names(&self) -> Vec<String> {
        vec!["deflection".into()]
    }
    fn signals(&self, _view: &MechanismView<'_>, s: ComponentStates<'_>, out: &mut Vec<f64>) {
        out.push(s.continuous[0]);
    }
}

#[test]
fn assembly_energy_audit_closes_with_a_stateful_component_and_a_source() {
    let model = pendulum(1.5, 0.7, 0.05);
    let mut s = State::neutral(&model);
    s.q[0] = 0.9;
    let c = MaxwellAndSource {
        joint: "hinge".into(),
        dof: 0,
        k: 40.0,
        c: 2.0,
        tau0: 0.8,
    };
    let out = simulate_assembly(
        &model,
        vec![Box::new(c)],
        &s,
        &settings(IntegratorKind::Rk4, 8.0, 1e-3, 0.01),
        &mut |_| {},
    )
    .unwrap();
    let supplied = *out
        .series
        .column("energy.supplied")
        .unwrap()
        .last()
        .unwrap();
    let dissipated = *out
        .series
        .column("energy.dissipated")
        .unwrap()
        .last()
        .unwrap();
    // Both the source and the resistors moved real energy ...
    assert!(
        supplied.abs() > 0.1 && dissipated > 0.1,
        "supplied {supplied} J, dissipated {dissipated} J"
    );
    // ... the spring's deflection is an output column ...
    assert!(
        out.series
            .column("maxwell.deflection")
            .unwrap()
            .iter()
            .any(|d| d.abs() > 1e-3)
    );
    // ... every sample carries the component's own audit columns: the power through its port is
    // τ q̇ = (τ0 − k s) q̇, its source supplies τ0 q̇, it stores ½ k s² ...
    let col = |n: &str| {
        out.series
            .column(n)
            .unwrap_or_else(|| panic!("no column {n}"))
    };
    let (qd, s_defl) = (col("hinge.v"), col("maxwell.deflection"));
    let (port, supplied_w, stored) = (
        col("audit.maxwell.port_w"),
        col("audit.maxwell.supplied_w"),
        col("audit.maxwell.stored_j"),
    );
    for k in 0..qd.len() {
        // The same products evaluated twice: equal to round-off.
        assert!((port[k] - (0.8 - 40.0 * s_defl[k]) * qd[k]).abs() < 1e-12 * (1.0 + port[k].abs()));
        assert!((supplied_w[k] - 0.8 * qd[k]).abs() < 1e-12 * (1.0 + supplied_w[k].abs()));
        assert!((stored[k] - 20.0 * s_defl[k] * s_defl[k]).abs() < 1e-12);
    }
    // ... and the assembly's ΔH (mechanism + spring) equals supplied − dissipated to RK4's
    // error (h = 1 ms, fastest mode k/c = 20 1/s: local error ~(20·1e-3)^5 relative, ~1e-10 J).
    assert!(
        out.summary.max_abs_energy_residual_j < 1e-8,
        "residual {}",
        out.summary.max_abs_energy_residual_j
    );
    // The ledger: the component's source put in ∫ τ0 q̇ dt = τ0 (q(T) − q(0)), integrated by the
    // same RK4 stages as q itself, so equal to its error; its resistors' share and the hinge's
    // own damping add up to the total dissipation (a sum of states: round-off).
    let ledger = &out.summary.components;
    assert_eq!(ledger.len(), 1);
    assert_eq!(ledger[0].name, "maxwell");
    let q = col("hinge.q");
    let delta_q = q.last().unwrap() - 0.9;
    assert!(
        (ledger[0].supplied_j - 0.8 * delta_q).abs() < 1e-9,
        "{ledger:?}"
    );
    assert!((ledger[0].supplied_j - supplied).abs() < 1e-12 * supplied.abs());
    assert!(out.summary.mechanism_dissipated_j > 0.0);
    assert!(
        (ledger[0].dissipated_j + out.summary.mechanism_dissipated_j - dissipated).abs()
            < 1e-12 * dissipated
    );
    assert_eq!(
        *col("audit.maxwell.supplied_j").last().unwrap(),
        ledger[0].supplied_j
    );
}

struct Misfit(PortUse);

impl Component for Misfit {
    fn name(&self) -> &str {
        "misfit"
    }
    fn ports(&self) -> Vec<PortUse> {
        vec![self.0.clone()]
    }
    fn evaluate(
        &mut self,
        _: &MechanismView<'_>,
        _: ComponentStates<'_>,
        _: &mut [f64],
        _: &mut PortEfforts,
    ) -> ComponentPower {
        ComponentPower::default()
    }
}

fn assembly_error(port: PortUse) -> String {
    let model = pendulum(1.0, 1.0, 0.0);
    let s = State::neutral(&model);
    match simulate_assembly(
        &model,
        vec![Box::new(Misfit(port))],
        &s,
        &settings(IntegratorKind::Rk4, 0.1, 1e-3, 1e-3),
        &mut |_| {},
    ) {
        Err(SetupError::Assembly(e)) => e.to_string(),
        Err(other) => panic!("wrong error {other}"),
        Ok(_) => panic!("the assembly should have been rejected"),
    }
}

#[test]
fn bad_connections_are_rejected_naming_component_and_port() {
    let unknown = assembly_error(PortUse::joint_effort("elbow"));
    assert!(
        unknown.contains("misfit") && unknown.contains("`elbow`: no such joint"),
        "{unknown}"
    );
    let dim = assembly_error(PortUse {
        port: PortRef::Joint("hinge".into()),
        gives: Gives::Effort,
        dim: 6,
    });
    assert!(dim.contains("dimension mismatch"), "{dim}");
    let causal = assembly_error(PortUse {
        port: PortRef::Joint("hinge".into()),
        gives: Gives::Flow,
        dim: 1,
    });
    assert!(causal.contains("causal conflict"), "{causal}");
    let body = assembly_error(PortUse::frame_wrench("wheel"));
    assert!(body.contains("`wheel`: no such body"), "{body}");
}

/// A torque source that fails (as a lost contact track would) once t > 0.05 s.
struct FailsLater {
    error: Option<String>,
}

impl Component for FailsLater {
    fn name(&self) -> &str {
        "flaky"
    }
    fn ports(&self) -> Vec<PortUse> {
        vec![PortUse::joint_effort("hinge")]
    }
    fn evaluate(
        &mut self,
        view: &MechanismView<'_>,
        _: ComponentStates<'_>,
        _: &mut [f64],
        e: &mut PortEfforts,
    ) -> ComponentPower {
        if view.t > 0.05 {
            self.error
                .get_or_insert_with(|| "projection diverged".into());
            e.tau[0] = f64::NAN;
        }
        ComponentPower::default()
    }
    fn take_error(&mut self) -> Option<String> {
        self.error.take()
    }
}

#[test]
fn a_failing_component_stops_the_run_and_is_named_as_the_cause() {
    let model = pendulum(1.0, 1.0, 0.0);
    let mut s = State::neutral(&model);
    s.q[0] = 0.5;
    let out = simulate_assembly(
        &model,
        vec![Box::new(FailsLater { error: None })],
        &s,
        &settings(IntegratorKind::Rk4, 1.0, 1e-3, 1e-2),
        &mut |_| {},
    )
    .unwrap();
    match &out.summary.status {
        roverdyn_sim::RunStatus::Diverged { t_s, reason } => {
            assert!(*t_s <= 0.051, "stopped at {t_s}");
            assert_eq!(reason, "component `flaky`: projection diverged");
        }
        other => panic!("the run should have stopped: {other:?}"),
    }
    // The samples up to the failure are kept and finite.
    assert!(out.series.rows.len() >= 5 && out.series.rows.iter().flatten().all(|x| x.is_finite()));
}
