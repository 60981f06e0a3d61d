//! `roverdyn stability SCENARIO --headings 0:360:15 [--com-height-m 0.45,0.55] [--json]
//! [--margin-deg 40] [--out DIR]`: the seed's static-stability study (§4.1) in every heading
//! ([`roverdyn_stability`]): θ_tip per heading and centre-of-mass height, on every core, as
//! `stability.csv`, `stability.json`, a polar plot and the Fig. 8 time histories of one heading.
//! Exit code 1 when a case failed (it is still in the tables).

use roverdyn_integrators::IntegratorKind;
use roverdyn_stability::{
    HeadingResult, Procedure, Rover, StabilityError, Status, Study, headings, output, plots,
};
use std::path::PathBuf;
use std::process::ExitCode;

use super::Failure;

#[derive(clap::Args)]
pub struct Args {
    /// Scenario file (TOML), or `builtin:NAME`: a rover on a free joint with contact wheels.
    scenario: PathBuf,
    /// Headings ψ [deg] (downhill direction from the rover's forward axis, counter-clockwise):
    /// `START:STOP:STEP` (STOP excluded) or a comma list.
    #[arg(long, default_value = "0:360:15", allow_hyphen_values = true)]
    headings: String,
    /// Centre-of-mass heights above the ground [m], a comma list; default the scenario's own.
    #[arg(long = "com-height-m", value_name = "H1,H2,…")]
    com_height_m: Option<String>,
    /// List the headings whose tip-over slope is below this requirement [deg].
    #[arg(long = "margin-deg")]
    margin_deg: Option<f64>,
    /// The heading of the time histories [deg].
    #[arg(
        long = "history-heading",
        default_value_t = 0.0,
        allow_hyphen_values = true
    )]
    history_heading: f64,
    /// Fixed step of every run [s] (default 1.5e-3).
    #[arg(long = "dt-s")]
    dt_s: Option<f64>,
    /// Integrator of every run (fixed step): `implicit-euler` (default),
    /// `semi-implicit-euler` or `rk4`.
    #[arg(long)]
    integrator: Option<String>,
    /// Hold time of each settled run [s].
    #[arg(long = "hold-s")]
    hold_s: Option<f64>,
    /// Duration of each settled run's smooth rise to its slope [s].
    #[arg(long = "rise-s")]
    rise_s: Option<f64>,
    /// Override a scenario key, as `run --set` does (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    set: Vec<String>,
    /// Worker threads; 0 means one per core.
    #[arg(long, default_value_t = 0)]
    threads: usize,
    /// Print one JSON object on stdout (the table goes to stderr).
    #[arg(long)]
    json: bool,
    /// Output folder; created if needed.
    #[arg(long, default_value = "out/stability")]
    out: PathBuf,
}

pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    let bad = |e: String| Failure::BadInput.wrap(anyhow::anyhow!(e));
    let headings_deg =
        headings::parse_headings(&args.headings).map_err(|e| bad(format!("--headings {e}")))?;
    let procedure = procedure(&args).map_err(|e| Failure::BadInput.wrap(e))?;
    let overrides = args
        .set
        .iter()
        .map(|s| roverdyn_scenario::Override::parse(s).map_err(|e| bad(format!("--set {e}"))))
        .collect::<anyhow::Result<Vec<_>>>()?;
    let (file, text) = super::scenario_source(Some(&args.scenario))?;
    let spec = roverdyn_scenario::parse_spec_with(&file, &text, &overrides)
        .map_err(|e| Failure::BadInput.wrap(e))?;
    let rover = Rover::from_spec(spec).map_err(|e| Failure::BadInput.wrap(e))?;
    let heights = match &args.com_height_m {
        Some(text) => headings::list(text).map_err(|e| bad(format!("--com-height-m {e}")))?,
        None => vec![
            rover
                .com_height_m()
                .map_err(|e| Failure::BadInput.wrap(e))?,
        ],
    };
    if let Some(h) = heights.iter().find(|h| **h <= 0.0) {
        return Err(bad(format!("--com-height-m: heights must be > 0, got {h}")));
    }
    let rovers = heights
        .iter()
        .map(|&h| rover.with_com_height(h).map(|r| (h, r)))
        .collect::<Result<Vec<_>, _>>()
        .map_err(|e| Failure::BadInput.wrap(e))?;
    roverdyn_io::ensure_writable_dir(&args.out).map_err(|e| Failure::Output.wrap(e))?;
    let study = Study {
        rovers: &rovers,
        headings_deg: &headings_deg,
        procedure,
        threads: args.threads,
    };
    let started = std::time::Instant::now();
    let results = roverdyn_stability::run_study(&study, &|r: &HeadingResult| {
        eprintln!(
            "heading {}°, CoM {} m: {} ({} runs)",
            r.heading_deg,
            r.com_height_m,
            r.tipover_deg
                .map_or(r.status.name().to_string(), |t| format!("{t:.2}°")),
            r.runs
        );
    })
    .map_err(anyhow::Error::new)?;
    eprintln!(
        "{} cases in {:.2} s",
        results.len(),
        started.elapsed().as_secs_f64()
    );
    let label = file.display().to_string();
    let report = output::Report {
        scenario: &label,
        headings_deg: &headings_deg,
        com_heights_m: &heights,
        wheels: &rover.wheels,
        results: &results,
        margin_deg: args.margin_deg,
        procedure: &procedure,
    };
    report
        .write(&args.out)
        .map_err(|e| Failure::Output.wrap(e))?;
    write_figures(&args, &rovers[0], &procedure, &results, &heights).map_err(output_error)?;
    print_results(&args, &report, &results);
    let failed = results.iter().any(|r| r.status == Status::Failed);
    Ok(if failed {
        ExitCode::from(1)
    } else {
        ExitCode::SUCCESS
    })
}

/// The procedure with the command line's changes, checked.
fn procedure(args: &Args) -> anyhow::Result<Procedure> {
    let mut p = Procedure::standard();
    if let Some(dt) = args.dt_s {
        if !(dt > 0.0 && dt <= 0.01) {
            anyhow::bail!("--dt-s: must be in (0, 0.01] s, got {dt}");
        }
        p.dt_s = dt;
        // A sample every 5 ms (0.05° of the ramp), or every step if that is longer.
        p.sample_interval_s = (5e-3 / dt).round().max(1.0) * dt;
    }
    if let Some(name) = &args.integrator {
        let kind: IntegratorKind = name
            .parse()
            .map_err(|e| anyhow::anyhow!("--integrator: {e}"))?;
        if kind.is_adaptive() {
            anyhow::bail!("--integrator: a fixed-step method is needed, got `{name}`");
        }
        p.integrator = kind;
    }
    if let Some(h) = args.hold_s {
        if !(h > 0.0 && h <= 600.0) {
            anyhow::bail!("--hold-s: must be in (0, 600] s, got {h}");
        }
        p.hold_s = h;
    }
    if let Some(r) = args.rise_s {
        if !(r > 0.0 && r <= 600.0) {
            anyhow::bail!("--rise-s: must be in (0, 600] s, got {r}");
        }
        p.rise_s = r;
    }
    Ok(p)
}

fn output_error(e: StabilityError) -> anyhow::Error {
    Failure::Output.wrap(e)
}

/// The polar plot, and the time histories of the history heading at the first height: a
/// settled run at the gentlest slope it was seen to tip on (found again if the heading was not
/// in the sweep).
fn write_figures(
    args: &Args,
    rover: &(f64, Rover),
    procedure: &Procedure,
    results: &[HeadingResult],
    heights: &[f64],
) -> Result<(), StabilityError> {
    plots::polar(&args.out, results, heights, args.margin_deg)?;
    let (height, rover) = rover;
    let found = results
        .iter()
        .find(|r| r.heading_deg == args.history_heading && r.com_height_m == *height)
        .cloned()
        .unwrap_or_else(|| {
            roverdyn_stability::sweep::guarded(rover, procedure, args.history_heading, *height)
        });
    let Some([_, tipped]) = found.bracket_deg else {
        eprintln!(
            "no time histories: heading {}° has no tip-over slope ({})",
            args.history_heading,
            found.status.name()
        );
        return Ok(());
    };
    let trial = roverdyn_stability::history_run(rover, procedure, args.history_heading, tipped);
    let rows = trial.history.unwrap_or_default();
    plots::history_csv(&args.out, &rows, &rover.wheels)?;
    plots::history(
        &args.out,
        &rows,
        &rover.wheels,
        args.history_heading,
        tipped,
    )
}

fn print_results(args: &Args, report: &output::Report<'_>, results: &[HeadingResult]) {
    let table = output::table(results);
    let shortfalls = args.margin_deg.map(|m| (m, output::shortfalls(results, m)));
    let mut margin_text = String::new();
    if let Some((m, below)) = &shortfalls {
        if below.is_empty() {
            margin_text.push_str(&format!("every heading found meets {m}°\n"));
        }
        for s in below {
            margin_text.push_str(&format!(
                "below {m}°: heading {}°, CoM {} m: {:.2}°, short by {:.2}°\n",
                s.heading_deg, s.com_height_m, s.tipover_deg, s.short_by_deg
            ));
        }
    }
    if args.json {
        eprint!("{table}{margin_text}");
        println!("{}", report.json());
    } else {
        print!("{table}{margin_text}");
        println!("{}", args.out.join("stability.csv").display());
    }
}
