//! The study's tables: `stability.csv`, `stability.json` (also what `--json` prints), the
//! printed table and the headings that miss a slope requirement.
//!
//! # `stability.json`
//! - `headings_deg`: the headings, in order.
//! - `com_heights_m`: the centre-of-mass heights, in order.
//! - `tipover_deg`, `first_liftoff`, `status`: with one height, one entry per heading; with
//!   several, one array per height, each with one entry per heading. `tipover_deg` entries are
//!   numbers or `null` (not found: see `status`), `first_liftoff` entries lists of wheel names
//!   in the scenario's wheel order. The grouping rule: the wheels whose normal load first
//!   reaches zero on the bracketing ramp at a slope within `search::TOGETHER_DEG` (0.1°) of the
//!   first wheel's (the ramp's samples are 0.05° apart, so a pair a symmetry unloads at once
//!   is one entry).
//! - `analytic_tipover_deg`, `analytic_first_liftoff`: the quasi-static prediction
//!   (`crate::analytic`, `roverdyn-statics`) in the same shapes as `tipover_deg` and
//!   `first_liftoff`; its grouping is the same window on the slope at which each wheel's
//!   predicted load reaches zero (wheels that would reach zero within 0.1° above the first
//!   lift with it), in the order they lift.
//! - `analytic_snap_tipover_deg`: the same shape, numbers or `null`: the slope below the
//!   prediction's θ_tip at which its rover first snaps to a shape (a rocker running to its
//!   stop) releasing more energy than that shape's energy stability margin, so that the snap,
//!   if it kept its energy, would carry it over; `null` where no snap does. The quasi-static
//!   prediction cannot tell whether the dampers take enough of a snap's energy; the simulated
//!   θ_tip of a slow rise lies between the two.
//! - `wheels`: the contact wheels' names (the order of each result's `liftoff_deg`).
//! - `margin`: with a requirement, `{ "requirement_deg", "below": [{ heading_deg,
//!   com_height_m, tipover_deg, short_by_deg }] }`, else `null`.
//! - `procedure`: the step, integrator and slope profile used.
//! - `results`: every case in full (`HeadingResult`), height-major.

use crate::search::{HeadingResult, Status};
use crate::trial::Procedure;
use roverdyn_io::OutputError;
use serde::Serialize;
use serde_json::{Value, json};
use std::path::Path;

/// A case whose θ_tip is below the requirement.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Shortfall {
    /// Heading [deg].
    pub heading_deg: f64,
    /// Centre-of-mass height [m].
    pub com_height_m: f64,
    /// θ_tip [deg].
    pub tipover_deg: f64,
    /// How far below the requirement [deg].
    pub short_by_deg: f64,
}

/// The found cases below `requirement_deg`, in result order.
pub fn shortfalls(results: &[HeadingResult], requirement_deg: f64) -> Vec<Shortfall> {
    results
        .iter()
        .filter_map(|r| {
            let t = r.tipover_deg?;
            (t < requirement_deg).then_some(Shortfall {
                heading_deg: r.heading_deg,
                com_height_m: r.com_height_m,
                tipover_deg: t,
                short_by_deg: requirement_deg - t,
            })
        })
        .collect()
}

/// Everything `stability.json` holds.
pub struct Report<'a> {
    /// The scenario as named on the command line.
    pub scenario: &'a str,
    /// Headings [deg].
    pub headings_deg: &'a [f64],
    /// Heights [m].
    pub com_heights_m: &'a [f64],
    /// The contact wheels' names.
    pub wheels: &'a [String],
    /// Every case, height-major.
    pub results: &'a [HeadingResult],
    /// The requirement, if asked for [deg].
    pub margin_deg: Option<f64>,
    /// How the runs were made.
    pub procedure: &'a Procedure,
}

impl Report<'_> {
    /// The JSON object (see the module documentation for its keys and shapes).
    pub fn json(&self) -> Value {
        let per = |f: &dyn Fn(&HeadingResult) -> Value| -> Value {
            let rows: Vec<Value> = self
                .results
                .chunks(self.headings_deg.len().max(1))
                .map(|c| Value::Array(c.iter().map(f).collect()))
                .collect();
            match rows.as_slice() {
                [one] => one.clone(),
                _ => Value::Array(rows),
            }
        };
        let p = self.procedure;
        json!({
            "scenario": self.scenario,
            "headings_deg": self.headings_deg,
            "com_heights_m": self.com_heights_m,
            "tipover_deg": per(&|r| json!(r.tipover_deg)),
            "first_liftoff": per(&|r| json!(r.first_liftoff)),
            "status": per(&|r| json!(r.status)),
            "analytic_tipover_deg": per(&|r| json!(r.analytic_tipover_deg)),
            "analytic_first_liftoff": per(&|r| json!(r.analytic_first_liftoff)),
            "analytic_snap_tipover_deg": per(&|r| json!(r.analytic_snap_tipover_deg)),
            "wheels": self.wheels,
            "margin": self.margin_deg.map(|m| json!({
                "requirement_deg": m,
                "below": shortfalls(self.results, m),
            })),
            "procedure": {
                "dt_s": p.dt_s,
                "integrator": p.integrator.to_string(),
                "sample_interval_s": p.sample_interval_s,
                "settle_s": p.settle_s,
                "ramp_rate_deg_per_s": roverdyn_units::deg_from_rad(p.ramp_rate_rad_per_s),
                "rise_s": p.rise_s,
                "hold_s": p.hold_s,
                "tip_rotation_deg": roverdyn_units::deg_from_rad(crate::watch::TIP_ROTATION_RAD),
                "resolution_deg": crate::search::RESOLUTION_DEG,
            },
            "results": self.results,
        })
    }

    /// Writes `stability.csv` and `stability.json` into `dir`.
    pub fn write(&self, dir: &Path) -> Result<(), OutputError> {
        roverdyn_io::write_bytes_atomic(
            &dir.join("stability.csv"),
            csv_text(self.results).as_bytes(),
        )?;
        let text = serde_json::to_string_pretty(&self.json()).unwrap_or_default();
        roverdyn_io::write_bytes_atomic(&dir.join("stability.json"), format!("{text}\n").as_bytes())
    }
}

/// The columns of `stability.csv`, one row per case.
const CSV_HEADER: [&str; 11] = [
    "heading_deg",
    "com_height_m",
    "tipover_deg",
    "stood_deg",
    "tipped_deg",
    "first_liftoff",
    "status",
    "runs",
    "analytic_tipover_deg",
    "analytic_first_liftoff",
    "analytic_snap_tipover_deg",
];

/// `stability.csv`: wheel names joined by `+` (names have no `+`… nor commas, see
/// `roverdyn_io::names`); empty cells where there is no value.
fn csv_text(results: &[HeadingResult]) -> String {
    let opt = |v: Option<f64>| v.map_or(String::new(), |v| format!("{v}"));
    let mut out = csv::Writer::from_writer(Vec::new());
    // Writing to memory cannot fail.
    let _ = out.write_record(CSV_HEADER);
    for r in results {
        let _ = out.write_record([
            format!("{}", r.heading_deg),
            format!("{}", r.com_height_m),
            opt(r.tipover_deg),
            opt(r.bracket_deg.map(|b| b[0])),
            opt(r.bracket_deg.map(|b| b[1])),
            r.first_liftoff.join("+"),
            r.status.name().to_string(),
            r.runs.to_string(),
            opt(r.analytic_tipover_deg),
            r.analytic_first_liftoff.join("+"),
            opt(r.analytic_snap_tipover_deg),
        ]);
    }
    String::from_utf8(out.into_inner().unwrap_or_default()).unwrap_or_default()
}

/// The printed table: one line per case.
pub fn table(results: &[HeadingResult]) -> String {
    let mut text = format!(
        "{:>11} {:>12} {:>11} {:>12}  {:<16} {}\n",
        "heading_deg", "com_height_m", "tipover_deg", "analytic_deg", "status", "first_liftoff"
    );
    for r in results {
        let tip = r.tipover_deg.map_or("-".to_string(), |t| format!("{t:.2}"));
        let analytic = r
            .analytic_tipover_deg
            .map_or("-".to_string(), |t| format!("{t:.2}"));
        let mut status = r.status.name().to_string();
        if r.status == Status::Failed && !r.message.is_empty() {
            status = format!("{status} ({})", r.message);
        }
        text.push_str(&format!(
            "{:>11.1} {:>12.3} {:>11} {:>12}  {:<16} {}\n",
            r.heading_deg,
            r.com_height_m,
            tip,
            analytic,
            status,
            r.first_liftoff.join(" ")
        ));
    }
    text
}
