//! Reading a run folder: `poses.csv`, `timeseries.csv` and `scene.json` as `roverdyn run`
//! writes them, checked for what a viewer cannot draw (no samples, non-finite poses, rows that
//! do not line up).

use crate::ViewerError;
use roverdyn_scenario::Scene;
use std::path::{Path, PathBuf};

/// Suffixes of a body's pose columns in `poses.csv`, in order.
const POSE_SUFFIXES: [&str; 7] = ["px", "py", "pz", "qw", "qx", "qy", "qz"];

/// A CSV table of numbers: its header and its rows.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    /// Column names, `t` first.
    pub columns: Vec<String>,
    /// One row per sample.
    pub rows: Vec<Vec<f64>>,
}

/// Per sample, per body, `X_WB` as `[px, py, pz, qw, qx, qy, qz]`.
pub type PoseRows = Vec<Vec<[f64; 7]>>;

/// The files of one run.
#[derive(Debug, Clone)]
pub struct RunFiles {
    /// The scene the run was drawn from.
    pub scene: Scene,
    /// Body names in `poses.csv` column order.
    pub body_names: Vec<String>,
    /// Per sample, per body, `X_WB`.
    pub poses: PoseRows,
    /// Sample times [s].
    pub times_s: Vec<f64>,
    /// The time series (`t` first).
    pub series: Table,
}

/// Reads and checks the run in `dir`.
pub fn read_run(dir: &Path) -> Result<RunFiles, ViewerError> {
    let scene = read_scene(&dir.join("scene.json"))?;
    let poses_path = dir.join("poses.csv");
    let table = read_table(&poses_path)?;
    let (body_names, poses) = split_poses(&poses_path, &table)?;
    let series_path = dir.join("timeseries.csv");
    let series = read_table(&series_path)?;
    if series.rows.len() != table.rows.len() {
        return Err(ViewerError::input(
            &series_path,
            format!(
                "{} samples, but poses.csv has {}: the files are from different runs",
                series.rows.len(),
                table.rows.len()
            ),
        ));
    }
    let times_s = table.rows.iter().map(|r| r[0]).collect();
    Ok(RunFiles {
        scene,
        body_names,
        poses,
        times_s,
        series,
    })
}

fn read_scene(path: &Path) -> Result<Scene, ViewerError> {
    let text =
        std::fs::read_to_string(path).map_err(|e| ViewerError::input(path, e.to_string()))?;
    serde_json::from_str(&text).map_err(|e| ViewerError::input(path, e.to_string()))
}

/// Reads a numeric CSV with a `t` column first and at least one sample; non-finite values
/// are kept (the time series may hold them; the poses are checked separately).
pub fn read_table(path: &Path) -> Result<Table, ViewerError> {
    let err = |reason: String| ViewerError::input(path, reason);
    let mut reader = csv::Reader::from_path(path).map_err(|e| err(csv_reason(&e)))?;
    let columns: Vec<String> = reader
        .headers()
        .map_err(|e| err(csv_reason(&e)))?
        .iter()
        .map(str::to_string)
        .collect();
    if columns.first().map(String::as_str) != Some("t") {
        return Err(err("the first column must be `t`".into()));
    }
    let mut rows = Vec::new();
    for (i, record) in reader.records().enumerate() {
        let record = record.map_err(|e| err(csv_reason(&e)))?;
        let row = record
            .iter()
            .enumerate()
            .map(|(j, v)| {
                v.trim().parse::<f64>().map_err(|_| {
                    err(format!(
                        "row {}, column `{}`: not a number: {v:?}",
                        i + 1,
                        columns[j]
                    ))
                })
            })
            .collect::<Result<Vec<_>, _>>()?;
        rows.push(row);
    }
    if rows.is_empty() {
        return Err(err("no samples: the run recorded nothing to show".into()));
    }
    Ok(Table { columns, rows })
}

fn csv_reason(e: &csv::Error) -> String {
    match e.kind() {
        csv::ErrorKind::Io(io) => io.to_string(),
        _ => e.to_string(),
    }
}

/// Groups the pose columns by body and checks every pose is finite.
fn split_poses(path: &Path, table: &Table) -> Result<(Vec<String>, PoseRows), ViewerError> {
    let names = body_names(path, &table.columns)?;
    let mut poses = Vec::with_capacity(table.rows.len());
    for (i, row) in table.rows.iter().enumerate() {
        let mut frame = Vec::with_capacity(names.len());
        for (b, name) in names.iter().enumerate() {
            let mut x = [0.0; 7];
            x.copy_from_slice(&row[1 + 7 * b..8 + 7 * b]);
            if let Some(k) = x.iter().position(|v| !v.is_finite()) {
                return Err(non_finite(path, i, row[0], name, k, x[k]));
            }
            frame.push(x);
        }
        poses.push(frame);
    }
    Ok((names, poses))
}

fn non_finite(path: &Path, row: usize, t: f64, body: &str, k: usize, v: f64) -> ViewerError {
    ViewerError::input(
        PathBuf::from(path),
        format!(
            "row {} (t = {t} s), column `{body}.{}`: the pose is not finite ({v})",
            row + 1,
            POSE_SUFFIXES[k]
        ),
    )
}

/// The body names of the header `t, <b>.px, <b>.py, …, <b>.qz, …`.
fn body_names(path: &Path, columns: &[String]) -> Result<Vec<String>, ViewerError> {
    let pose_columns = &columns[1..];
    if !pose_columns.len().is_multiple_of(7) {
        return Err(ViewerError::input(
            path,
            format!("{} pose columns is not 7 per body", pose_columns.len()),
        ));
    }
    let mut names = Vec::new();
    for group in pose_columns.chunks(7) {
        let name = group[0].strip_suffix(".px").unwrap_or_default().to_string();
        for (c, suffix) in group.iter().zip(POSE_SUFFIXES) {
            if name.is_empty() || *c != format!("{name}.{suffix}") {
                return Err(ViewerError::input(
                    path,
                    format!("column `{c}`: expected `<body>.{suffix}`"),
                ));
            }
        }
        names.push(name);
    }
    Ok(names)
}
