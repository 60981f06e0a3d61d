//! `roverdyn traverse SCENARIO [--out DIR] [--json]`: a rover scenario with waypoints run as
//! `roverdyn run` runs it (the same outputs in `DIR`), except that it ends at the end of the step
//! whose sample met a stuck criterion of `[report]` (status `stuck`), then summarised as a
//! traverse:
//!
//! - `path.csv`: `t_s, x_m, y_m, z_m, mean_slip` of the chassis origin per sample (the mean
//!   slip of the wheels touching the terrain; `NaN` when none does);
//! - `traverse.json` (keys below, stable): how the run and the traverse ended, the distance,
//!   energy and energy per metre, per wheel its mean and peak slip, sinkage and load, per
//!   motor its mean and peak power and energy ([`analysis`]), each waypoint's outcome;
//! - `figures/traverse_path.png` and `.svg`: the path over the terrain's height map, coloured
//!   by the mean slip, with the obstacles and the waypoints ([`figure`]).
//!
//! `traverse.json`: `scenario`, `status` (the run's: `completed`, `stuck`, `diverged`,
//! `interrupted`), `outcome` (`reached`: every waypoint reached; `stuck`: a stuck criterion of
//! `[report]` was met; `not_reached`: some waypoint was abandoned or still pending at the end;
//! `completed`: no waypoints, not stuck), `stuck` (null, or `{t_s, position_m, reason, detail,
//! wheels}` as in `summary.json`'s `rover.stuck`; `wheels`: the spinning ones), `duration_s`, `distance_m`, `displacement_m`, `mean_slip`,
//! `supplied_energy_j`, `energy_per_metre_j_per_m`, `waypoints` (`[{index, outcome, time_s}]`),
//! `wheels` (`[{wheel, mean_slip, peak_slip, mean_sinkage_m, peak_sinkage_m, mean_load_n,
//! peak_load_n}]`), `motors` (`[{motor, mean_power_w, peak_power_w, energy_j}]`). Numbers
//! that do not exist (a slip without contact) are null.
//!
//! Exit codes: 0 when the traverse ended without getting stuck, **4 when it got stuck** (every
//! output is written), and the run's codes otherwise (1 diverged, 2 bad input, 3 output,
//! 130/143 interrupted); a diverged run still gets its `traverse.json` (status `diverged`).

mod analysis;
mod figure;

use analysis::Series;
use serde_json::{Value, json};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use super::Failure;

/// Exit code of a traverse that got stuck.
pub const STUCK_EXIT_CODE: u8 = 4;

#[derive(clap::Args)]
pub struct Args {
    /// Scenario file (TOML) or `builtin:NAME`: a rover with `[locomotion.navigation]`
    /// waypoints (or any rover run).
    scenario: PathBuf,
    /// Override a scenario key, as for `run` (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    set: Vec<String>,
    /// Output folder; created if needed.
    #[arg(long, default_value = "out")]
    out: PathBuf,
    /// Print `traverse.json` on stdout instead of the summary lines.
    #[arg(long)]
    json: bool,
}

pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    let ran = super::run::run(super::run::Args::for_traverse(
        args.scenario.clone(),
        args.set.clone(),
        args.out.clone(),
        args.json,
    ));
    // A run that ended before writing its summary (bad input, unwritable output) has nothing
    // to summarise; a diverged one has, and gets its traverse.json before its error.
    if !args.out.join("summary.json").is_file() {
        return ran;
    }
    if let Err(e) = &ran
        && super::exit_code_for(e) != ExitCode::from(1)
    {
        return ran;
    }
    let scenario = super::load_scenario_with(Some(&args.scenario), &args.set)?;
    let record = summarise(&args, &scenario)?;
    let text = serde_json::to_string_pretty(&record)? + "\n";
    roverdyn_io::write_bytes_atomic(&args.out.join("traverse.json"), text.as_bytes())
        .map_err(|e| Failure::Output.wrap(e))?;
    if args.json {
        print!("{text}");
    } else {
        print_lines(&record, &args.out);
    }
    let code = ran?;
    Ok(if record["outcome"] == "stuck" {
        ExitCode::from(STUCK_EXIT_CODE)
    } else {
        code
    })
}

/// Reads the run's outputs in `args.out` and writes `path.csv` and the figure; returns the
/// `traverse.json` record.
fn summarise(args: &Args, scenario: &roverdyn_scenario::Scenario) -> anyhow::Result<Value> {
    let out = &args.out;
    let summary: Value = read_json(&out.join("summary.json"))?;
    let rover = summary.get("rover").cloned().ok_or_else(|| {
        Failure::BadInput.wrap(anyhow::anyhow!(
            "{}: not a rover run (no free-floating chassis with wheel contacts): nothing to traverse",
            args.scenario.display()
        ))
    })?;
    let series = read_series(&out.join("timeseries.csv"))?;
    let chassis = rover["chassis_joint"]
        .as_str()
        .unwrap_or_default()
        .to_string();
    let wheels: Vec<String> = rover["peak_wheel_loads"]
        .as_array()
        .map(|a| {
            a.iter()
                .filter_map(|w| w["wheel"].as_str().map(String::from))
                .collect()
        })
        .unwrap_or_default();
    let slip = analysis::mean_slip_per_row(&series, &wheels);
    let path = chassis_path(&series, &chassis, &slip)?;
    write_path_csv(&out.join("path.csv"), &path)?;
    let figures = out.join("figures");
    std::fs::create_dir_all(&figures)
        .map_err(|e| Failure::Output.wrap(anyhow::anyhow!("{}: {e}", figures.display())))?;
    figure::write(&figures.join("traverse_path"), scenario, &path)?;
    let waypoints = analysis::waypoint_outcomes(&series);
    let stuck = rover.get("stuck").cloned().unwrap_or(Value::Null);
    let outcome = if !stuck.is_null() {
        "stuck"
    } else if waypoints.is_empty() {
        "completed"
    } else if waypoints.iter().all(|w| w.1 == "reached") {
        "reached"
    } else {
        "not_reached"
    };
    let duration = path.last().map_or(0.0, |p| p[0]) - path.first().map_or(0.0, |p| p[0]);
    Ok(json!({
        "scenario": args.scenario.display().to_string(),
        "status": summary["status"],
        "outcome": outcome,
        "stuck": stuck,
        "duration_s": duration,
        "distance_m": rover["distance_m"],
        "displacement_m": rover["displacement_m"],
        "mean_slip": rover["mean_slip"],
        "supplied_energy_j": rover["supplied_energy_j"],
        "energy_per_metre_j_per_m": rover["energy_per_metre_j_per_m"],
        "waypoints": waypoints
            .iter()
            .map(|&(index, outcome, time_s)| json!({"index": index, "outcome": outcome, "time_s": time_s}))
            .collect::<Vec<_>>(),
        "wheels": analysis::wheel_figures(&series, &wheels),
        "motors": analysis::motor_figures(&series),
    }))
}

/// `[t, x, y, z, mean slip]` of the chassis origin per row.
fn chassis_path(s: &Series, chassis: &str, slip: &[f64]) -> anyhow::Result<Vec<[f64; 5]>> {
    let index = |axis: &str| {
        let name = format!("{chassis}.{axis}");
        s.columns.iter().position(|c| *c == name).ok_or_else(|| {
            Failure::Output.wrap(anyhow::anyhow!("timeseries.csv: no column `{name}`"))
        })
    };
    let (x, y, z) = (index("px")?, index("py")?, index("pz")?);
    Ok(s.rows
        .iter()
        .zip(slip)
        .map(|(r, &m)| [r[0], r[x], r[y], r[z], m])
        .collect())
}

fn write_path_csv(file: &Path, path: &[[f64; 5]]) -> anyhow::Result<()> {
    let mut text = String::from("t_s,x_m,y_m,z_m,mean_slip\n");
    for p in path {
        text.push_str(&format!("{},{},{},{},{}\n", p[0], p[1], p[2], p[3], p[4]));
    }
    roverdyn_io::write_bytes_atomic(file, text.as_bytes()).map_err(|e| Failure::Output.wrap(e))
}

fn read_json(file: &Path) -> anyhow::Result<Value> {
    let text = std::fs::read_to_string(file)
        .map_err(|e| Failure::Output.wrap(anyhow::anyhow!("{}: {e}", file.display())))?;
    serde_json::from_str(&text)
        .map_err(|e| Failure::Output.wrap(anyhow::anyhow!("{}: {e}", file.display())))
}

fn read_series(file: &Path) -> anyhow::Result<Series> {
    let fail = |e: &dyn std::fmt::Display| {
        Failure::Output.wrap(anyhow::anyhow!("{}: {e}", file.display()))
    };
    let mut r = csv::Reader::from_path(file).map_err(|e| fail(&e))?;
    let columns: Vec<String> = r
        .headers()
        .map_err(|e| fail(&e))?
        .iter()
        .map(String::from)
        .collect();
    let mut rows = Vec::new();
    for record in r.records() {
        let record = record.map_err(|e| fail(&e))?;
        // The recorder writes NaN for a failed read; anything unparsable is NaN too.
        rows.push(
            record
                .iter()
                .map(|v| v.parse::<f64>().unwrap_or(f64::NAN))
                .collect(),
        );
    }
    Ok(Series { columns, rows })
}

fn print_lines(record: &Value, out: &Path) {
    let num = |key: &str, digits: usize| {
        record[key]
            .as_f64()
            .map_or_else(|| "n/a".to_string(), |x| format!("{x:.digits$}"))
    };
    println!(
        "traverse: {} ({}), {} m in {} s, mean slip {}, {} J/m",
        record["outcome"].as_str().unwrap_or_default(),
        record["status"].as_str().unwrap_or_default(),
        num("distance_m", 3),
        num("duration_s", 2),
        num("mean_slip", 3),
        num("energy_per_metre_j_per_m", 1),
    );
    if let Some(s) = record["stuck"].as_object() {
        println!(
            "  STUCK at t = {} s, position {}: {}; spinning: {}",
            s["t_s"],
            s["position_m"],
            s["detail"].as_str().unwrap_or_default(),
            s["wheels"]
        );
    }
    println!(
        "  wrote {}, {}, {}",
        out.join("traverse.json").display(),
        out.join("path.csv").display(),
        out.join("figures/traverse_path.{png,svg}").display()
    );
}
