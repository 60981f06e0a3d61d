//! `roverdyn check [SCENARIO]`: validate a scenario and print the model it builds.

use roverdyn_multibody::{JointKind, LoopKind};
use std::path::PathBuf;
use std::process::ExitCode;

use super::load_scenario_with;

#[derive(clap::Args)]
pub struct Args {
    /// Scenario file (TOML). Without it, the built-in default scenario is checked.
    scenario: Option<PathBuf>,
    /// Override a scenario key, validated like the file: `--set simulation.dt_s=5e-4`,
    /// `--set contact.wheels[2].radius_m=0.15` (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    set: Vec<String>,
}

pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    let scenario = load_scenario_with(args.scenario.as_deref(), &args.set)?;
    let model = &scenario.model;
    let s = &scenario.settings;
    // Names of parts follow `roverdyn_io::names`; the scenario's title is free text.
    println!(
        "scenario ok: {}",
        roverdyn_io::names::printable(scenario.spec.name.as_deref().unwrap_or("(unnamed)"))
    );
    println!(
        "  {} bodies, {} joints, {} loops; nq = {}, nv = {}, loop constraint rows = {}",
        model.nbodies(),
        model.joints().len(),
        model.nloops(),
        model.nq(),
        model.nv(),
        model.nconstraints()
    );
    println!("bodies:");
    for b in 0..model.nbodies() {
        let id = roverdyn_multibody::BodyId(b);
        let inertia = model.body_inertia(id);
        let parent = model
            .body_parent(id)
            .map_or("world", |p| model.body_name(p));
        let com = inertia.com();
        println!(
            "  {:<20} mass {:>10.4} kg  com [{:.4}, {:.4}, {:.4}] m  parent {}",
            model.body_name(id),
            inertia.mass(),
            com.x,
            com.y,
            com.z,
            parent
        );
    }
    println!("joints:");
    for j in model.joints() {
        let kind = match j.kind {
            JointKind::Revolute { axis } => format!(
                "revolute about [{:.3}, {:.3}, {:.3}]",
                axis.x, axis.y, axis.z
            ),
            JointKind::Prismatic { axis } => format!(
                "prismatic along [{:.3}, {:.3}, {:.3}]",
                axis.x, axis.y, axis.z
            ),
            JointKind::Fixed => "fixed".to_string(),
            JointKind::Free => "free (quaternion)".to_string(),
        };
        let parent = j.parent.map_or("world", |p| model.body_name(p));
        let mut extras = Vec::new();
        if j.damping > 0.0 {
            extras.push(format!("damping {}", j.damping));
        }
        if let Some(stop) = &j.stop {
            extras.push(format!("stop [{}, {}]", stop.lower, stop.upper));
        }
        if j.locked {
            extras.push("locked".to_string());
        }
        println!(
            "  {:<20} {kind}, parent {parent}, nq {}, nv {} {}",
            j.name,
            j.nq(),
            j.nv(),
            extras.join(", ")
        );
    }
    if model.nloops() > 0 {
        println!("loops:");
        for l in model.loops() {
            let kind = match l.kind {
                LoopKind::Weld => "weld (6 rows)",
                LoopKind::Ball => "ball (3 rows)",
                LoopKind::Revolute { .. } => "revolute (5 rows)",
            };
            println!(
                "  {:<20} {kind}: {} ↔ {}",
                l.name,
                model.body_name(l.body_a),
                model.body_name(l.body_b)
            );
        }
    }
    let components = scenario
        .components()
        .map_err(|e| super::Failure::BadInput.wrap(e))?;
    if !components.is_empty() {
        println!("components:");
        for c in &components {
            let ports: Vec<String> = c
                .ports()
                .iter()
                .map(|u| match &u.port {
                    roverdyn_system::PortRef::Joint(j) => format!("joint {j} (1-D)"),
                    roverdyn_system::PortRef::Frame(b) => format!("frame on {b} (6-D)"),
                })
                .collect();
            println!(
                "  {:<20} {} states, drives {}",
                c.name(),
                c.n_states(),
                ports.join(", ")
            );
        }
        roverdyn_system::check_assembly(model, &components)
            .map_err(|e| super::bad_assembly(args.scenario.as_deref(), e))?;
    }
    roverdyn_sim::columns::unique_columns(model, &components)
        .map_err(|e| super::bad_assembly(args.scenario.as_deref(), e))?;
    let mut sim = roverdyn_sim::Simulation::new(
        model,
        components,
        &scenario.initial_state,
        &super::run_settings(s),
    )
    .map_err(|e| super::bad_assembly(args.scenario.as_deref(), e))?;
    super::warn_about_start(&scenario, &mut sim);
    if let Some(a) = &scenario.assembly {
        println!(
            "initial loop error: {:.3e} m / {:.3e} rad as written, {:.3e} m / {:.3e} rad after assembly",
            a.as_written.position_m,
            a.as_written.rotation_rad,
            a.assembled.position_m,
            a.assembled.rotation_rad
        );
    }
    println!(
        "simulation: {} s, dt {} s, {:?}, samples every {} s",
        s.duration_s, s.dt_s, s.integrator, s.sample_interval_s
    );
    Ok(ExitCode::SUCCESS)
}
