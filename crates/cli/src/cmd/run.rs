//! `roverdyn run [SCENARIO] --out DIR`: simulate and write `timeseries.csv`, `summary.json`,
//! and the body poses with their scene (`poses.csv`, `scene.json`); `--viewer` adds
//! `viewer.html`; a rover run adds its report and `figures/` ([`super::rover_figures`]).
//! SIGINT and SIGTERM end the run at the end of its step with `status = "interrupted"`
//! ([`super::signals`]).

use anyhow::Context;
use indicatif::{ProgressBar, ProgressStyle};
use roverdyn_scenario::Scenario;
use roverdyn_sim::{
    CsvRecorder, PoseRecorder, Recorder, RoverReport, RunStatus, Simulation, Summary,
    SummaryRecorder,
};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

use super::{Failure, load_scenario_with};

#[derive(clap::Args)]
pub struct Args {
    /// Scenario file (TOML) or `builtin:NAME` (see `--list-builtin`). Without it, the built-in
    /// default scenario (`builtin:type-e`) runs.
    scenario: Option<PathBuf>,
    /// List the built-in scenarios and exit.
    #[arg(long)]
    list_builtin: bool,
    /// Override a scenario key, validated like the file: `--set simulation.dt_s=5e-4`,
    /// `--set contact.wheels[2].radius_m=0.15` (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    set: Vec<String>,
    /// Output folder; created if needed.
    #[arg(long, default_value = "out")]
    out: PathBuf,
    /// Do not draw a progress bar.
    #[arg(long)]
    quiet: bool,
    /// Print the wall time spent in each stage of the step.
    #[arg(long)]
    timings: bool,
    /// Also write `viewer.html` (as `roverdyn view` does), also after a divergence.
    #[arg(long)]
    viewer: bool,
    /// Print nothing on stdout (`traverse --json` prints its own record there).
    #[arg(skip)]
    silent: bool,
    /// End the run at the end of the step whose sample found the rover stuck (`traverse`).
    #[arg(skip)]
    stop_when_stuck: bool,
}

impl Args {
    /// The run `roverdyn traverse` starts: `scenario` with `set`, into `out`, without a
    /// progress bar; `silent` keeps stdout for the traverse's JSON.
    pub(crate) fn for_traverse(
        scenario: PathBuf,
        set: Vec<String>,
        out: PathBuf,
        silent: bool,
    ) -> Self {
        Self {
            scenario: Some(scenario),
            list_builtin: false,
            set,
            out,
            quiet: true,
            timings: false,
            viewer: false,
            silent,
            stop_when_stuck: true,
        }
    }
}

pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    if args.list_builtin {
        for name in roverdyn_scenario::builtin::names() {
            println!("{}{name}", roverdyn_scenario::builtin::PREFIX);
        }
        return Ok(ExitCode::SUCCESS);
    }
    let scenario = load_scenario_with(args.scenario.as_deref(), &args.set)?;
    let Scenario {
        model,
        initial_state,
        settings,
        spec,
        ..
    } = &scenario;
    let mut run_settings = super::run_settings(settings);
    run_settings.stage_timings = args.timings;
    let components = scenario
        .components()
        .map_err(|e| Failure::BadInput.wrap(e))?;
    // The folder is made and probed before the run, so an unwritable output fails at once.
    roverdyn_sim::output::ensure_writable_dir(&args.out).map_err(|e| Failure::Output.wrap(e))?;
    let mut sim = Simulation::new(model, components, initial_state, &run_settings)
        .map_err(|e| super::bad_assembly(args.scenario.as_deref(), e))?;
    super::warn_about_start(&scenario, &mut sim);
    let signals = super::signals::StopSignals::install()?;
    sim.stop_on(signals.flag.clone());
    let mut csv = CsvRecorder::new(args.out.join("timeseries.csv"));
    let mut poses = PoseRecorder::new(
        args.out.join("poses.csv"),
        args.out.join("scene.json"),
        spec.scene(),
    );
    let mut summary_file = SummaryRecorder::with_stuck_criteria(
        args.out.join("summary.json"),
        super::stuck_criteria(&spec.report),
    );
    if args.stop_when_stuck {
        summary_file = summary_file.stopping_when_stuck();
    }
    let bar = progress_bar(settings.duration_s, args.quiet);
    let started = Instant::now();
    let mut navigation = super::navigation::NavigationReport::default();
    let recorders: &mut [&mut dyn Recorder] =
        &mut [&mut csv, &mut poses, &mut summary_file, &mut navigation];
    let s = sim
        .run(recorders, &mut |t| bar.set_position((t * 1e3) as u64))
        .map_err(|e| Failure::Output.wrap(e))?;
    let total_s = started.elapsed().as_secs_f64();
    bar.finish_and_clear();

    if !args.silent {
        println!(
            "{}: {} steps, {:.3} s simulated in {:.3} s (real-time factor {:.1}), energy residual {:.3e} J, loop drift {:.3e} m",
            args.out.display(),
            s.steps,
            s.simulated_time_s,
            s.wall_time_s,
            s.real_time_factor,
            s.final_energy_residual_j,
            s.max_loop_violation_m
        );
        for line in navigation.lines() {
            println!("{line}");
        }
    }
    if args.timings {
        print_timings(&s, total_s);
    }
    if !args.quiet {
        print_ledger(&s);
    }
    if let Some(report) = summary_file.rover_report() {
        let figures = super::rover_figures::write(&args.out, &report)?;
        if !args.silent {
            print_rover_report(&report);
            let names: Vec<String> = figures.iter().map(|p| p.display().to_string()).collect();
            println!("  figures: {}", names.join(", "));
        }
    }
    if args.viewer {
        let scenario_dir = args
            .scenario
            .as_deref()
            .and_then(|p| p.parent())
            .unwrap_or(Path::new("."));
        super::view::write_page(&args.out, scenario_dir)?;
    }
    match &s.status {
        // `traverse` turns a stuck run into its own exit code.
        RunStatus::Completed | RunStatus::Stuck { .. } | RunStatus::Decided { .. } => {
            Ok(ExitCode::SUCCESS)
        }
        RunStatus::Interrupted { t_s } => {
            eprintln!("interrupted at t = {t_s} s; the samples so far were written");
            Ok(ExitCode::from(signals.exit_code()))
        }
        RunStatus::Diverged { t_s, reason } => {
            Err(Failure::Simulation.wrap(anyhow::anyhow!("diverged at t = {t_s} s: {reason}")))
                .context("the samples before the divergence were written")
        }
    }
}

/// The stage table: wall time per stage, its share of the loop, and µs per step.
fn print_timings(s: &Summary, total_s: f64) {
    let Some(stages) = &s.stage_times else {
        return;
    };
    let sum: f64 = stages.iter().map(|t| t.seconds).sum();
    let steps = s.steps.max(1) as f64;
    println!("stage timings ({} steps):", s.steps);
    println!(
        "  {:<18} {:>10} {:>8} {:>12}",
        "stage", "wall [s]", "share", "µs / step"
    );
    for t in stages {
        println!(
            "  {:<18} {:>10.4} {:>7.1}% {:>12.3}",
            t.stage,
            t.seconds,
            100.0 * t.seconds / sum.max(f64::MIN_POSITIVE),
            1e6 * t.seconds / steps
        );
    }
    println!(
        "  {:<18} {:>10.4}   (loop wall time {:.4} s, with output {:.4} s)",
        "sum of stages", sum, s.wall_time_s, total_s
    );
}

/// Where the energy came from and went, one line per component that moved any.
fn print_ledger(s: &Summary) {
    let moved: Vec<_> = s
        .components
        .iter()
        .filter(|c| c.supplied_j != 0.0 || c.dissipated_j != 0.0)
        .collect();
    // The mechanism's share is a difference of totals: below round-off of the components'
    // energies it is not a share.
    let scale: f64 = moved
        .iter()
        .map(|c| c.supplied_j.abs() + c.dissipated_j.abs())
        .sum();
    let mechanism = s.mechanism_dissipated_j;
    let show_mechanism = mechanism.abs() > 1e-9 * scale.max(f64::MIN_POSITIVE);
    if moved.is_empty() && !show_mechanism {
        return;
    }
    println!(
        "energy ledger [J]:  {:>12} {:>12}",
        "supplied", "dissipated"
    );
    for c in moved {
        println!(
            "  {:<30} {:>12.4} {:>12.4}",
            c.name, c.supplied_j, c.dissipated_j
        );
    }
    if show_mechanism {
        println!(
            "  {:<30} {:>12} {:>12.4}",
            "(joint and stop damping)", "", mechanism
        );
    }
}

/// The rover report (`summary.json`'s `rover`): distance, slip, peak wheel loads, energy per
/// metre.
fn print_rover_report(r: &RoverReport) {
    let or_none = |v: Option<f64>, digits: usize| {
        v.map_or_else(|| "n/a".to_string(), |x| format!("{x:.digits$}"))
    };
    println!(
        "rover (chassis joint `{}`): distance {:.3} m (displacement {:.3} m), mean slip {}, energy {:.1} J supplied, {} J/m",
        r.chassis_joint,
        r.distance_m,
        r.displacement_m,
        or_none(r.mean_slip, 3),
        r.supplied_energy_j,
        or_none(r.energy_per_metre_j_per_m, 1)
    );
    let loads: Vec<String> = r
        .peak_wheel_loads
        .iter()
        .map(|w| format!("{} {:.1}", w.wheel, w.peak_normal_force_n))
        .collect();
    println!("  peak wheel loads [N]: {}", loads.join(", "));
    if let Some(s) = &r.stuck {
        println!(
            "  STUCK at t = {:.2} s, chassis at ({:.3}, {:.3}, {:.3}) m: {}; spinning: {}",
            s.t_s,
            s.position_m[0],
            s.position_m[1],
            s.position_m[2],
            s.detail,
            if s.wheels.is_empty() {
                "none".to_string()
            } else {
                s.wheels.join(", ")
            }
        );
    }
}

fn progress_bar(duration_s: f64, quiet: bool) -> ProgressBar {
    // Hidden when stderr is not a terminal, so logs and CI output stay clean.
    if quiet || !std::io::stderr().is_terminal() {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::new((duration_s * 1e3) as u64);
    if let Ok(style) = ProgressStyle::with_template("{bar:40} {pos}/{len} ms simulated, eta {eta}")
    {
        bar.set_style(style);
    }
    bar
}
