//! `roverdyn bench [SCENARIO…]`: steps per second and real-time factor of whole scenarios,
//! printed as a table. Without arguments it measures every mechanism example in `examples/`.
//! Build with `--release` for meaningful numbers.

use roverdyn_sim::{RunStatus, simulate_assembly};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use super::{Failure, load_scenario};

#[derive(clap::Args)]
pub struct Args {
    /// Scenario files; default: every mechanism scenario in ./examples.
    scenarios: Vec<PathBuf>,
    /// Runs per scenario; the fastest is reported (the least disturbed by other load).
    #[arg(long, default_value_t = 3)]
    repeat: usize,
}

pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    let files = if args.scenarios.is_empty() {
        default_examples(Path::new("examples"))?
    } else {
        args.scenarios
    };
    println!(
        "{:<40} {:>10} {:>8} {:>12} {:>14} {:>14}",
        "scenario", "integrator", "nv", "steps", "steps/s", "real-time ×"
    );
    for file in files {
        let scenario = load_scenario(Some(&file))?;
        let s = &scenario.settings;
        // Sample once at the end: the table measures the dynamics, not the output.
        let settings = super::run_settings(s).sampled_every(s.duration_s);
        let mut best: Option<roverdyn_sim::Summary> = None;
        for _ in 0..args.repeat.max(1) {
            let components = scenario
                .components()
                .map_err(|e| Failure::BadInput.wrap(e))?;
            let out = simulate_assembly(
                &scenario.model,
                components,
                &scenario.initial_state,
                &settings,
                &mut |_| {},
            )
            .map_err(|e| Failure::BadInput.wrap(e))?;
            if out.summary.status != RunStatus::Completed {
                return Err(Failure::Simulation.wrap(anyhow::anyhow!(
                    "{}: {:?}",
                    file.display(),
                    out.summary.status
                )));
            }
            if best
                .as_ref()
                .is_none_or(|b| out.summary.wall_time_s < b.wall_time_s)
            {
                best = Some(out.summary);
            }
        }
        if let Some(b) = best {
            println!(
                "{:<40} {:>10} {:>8} {:>12} {:>14.0} {:>14.1}",
                file.display(),
                b.integrator,
                scenario.model.nv(),
                b.steps,
                b.steps_per_s,
                b.real_time_factor
            );
        }
    }
    Ok(ExitCode::SUCCESS)
}

/// Every `*.toml` in `dir` that describes a mechanism (has `[[bodies]]`), sorted.
fn default_examples(dir: &Path) -> anyhow::Result<Vec<PathBuf>> {
    let entries = std::fs::read_dir(dir)
        .map_err(|e| Failure::BadInput.wrap(anyhow::anyhow!("{}: {e}", dir.display())))?;
    let mut files: Vec<PathBuf> = entries
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .filter(|p| std::fs::read_to_string(p).is_ok_and(|t| t.contains("[[bodies]]")))
        .collect();
    files.sort();
    Ok(files)
}
