//! Recorders: where a run's samples go. The simulation hands every sample row, with the
//! kinematics it was measured on, to each [`Recorder`]; recorders write the time series, the
//! body poses and the summary. Files are written to a temporary sibling and renamed into place
//! when the run finishes (also when it diverged), so a reader never sees a half-written file.

use crate::output::{OutputError, TimeSeries, write_json};
use crate::run::Summary;
use roverdyn_multibody::{BodyId, Model, Workspace};
use serde::Serialize;
use std::fs::{self, File};
use std::io::{self, BufWriter};
use std::path::{Path, PathBuf};

/// What a recorder learns when the run starts.
pub struct RunInfo<'a> {
    /// The mechanism.
    pub model: &'a Model,
    /// The time-series columns, `t` first.
    pub columns: &'a [String],
}

/// One sample.
pub struct SampleRow<'a> {
    /// Time [s].
    pub t: f64,
    /// The values of [`RunInfo::columns`].
    pub values: &'a [f64],
    /// The mechanism's kinematics at this sample (body poses `X_WB`, twists).
    pub ws: &'a Workspace,
}

/// A destination for a run's samples.
pub trait Recorder {
    /// Called once before the first sample.
    fn begin(&mut self, info: &RunInfo<'_>) -> Result<(), OutputError>;
    /// Called at every sample time.
    fn record(&mut self, sample: &SampleRow<'_>) -> Result<(), OutputError>;
    /// Called once when the run has ended, completed or diverged.
    fn finish(&mut self, summary: &Summary) -> Result<(), OutputError>;
}

/// Keeps the samples in memory, as a [`TimeSeries`].
#[derive(Debug, Default)]
pub struct SeriesRecorder {
    series: TimeSeries,
}

impl SeriesRecorder {
    /// The samples recorded.
    pub fn into_series(self) -> TimeSeries {
        self.series
    }
}

impl Recorder for SeriesRecorder {
    fn begin(&mut self, info: &RunInfo<'_>) -> Result<(), OutputError> {
        self.series = TimeSeries::new(info.columns.to_vec());
        Ok(())
    }

    fn record(&mut self, sample: &SampleRow<'_>) -> Result<(), OutputError> {
        self.series.rows.push(sample.values.to_vec());
        Ok(())
    }

    fn finish(&mut self, _: &Summary) -> Result<(), OutputError> {
        Ok(())
    }
}

/// A CSV file written row by row into a temporary sibling and renamed over the target at the
/// end. Fields are quoted where a name needs it (a comma, a quote, a line break), so no name
/// can break a column; numbers use Rust's shortest round-trip form, so the file reproduces the
/// simulated values bit for bit.
pub struct CsvFile {
    path: PathBuf,
    tmp: PathBuf,
    writer: Option<csv::Writer<BufWriter<File>>>,
    field: String,
}

impl CsvFile {
    /// A CSV file at `path` (not yet created).
    pub fn new(path: impl Into<PathBuf>) -> Self {
        let path = path.into();
        let tmp = temporary_sibling(&path);
        Self {
            path,
            tmp,
            writer: None,
            field: String::new(),
        }
    }

    fn error(&self, source: impl Into<io::Error>) -> OutputError {
        OutputError {
            path: self.path.clone(),
            source: source.into(),
        }
    }

    /// Creates the temporary file and writes the header.
    pub fn create<S: AsRef<str>>(&mut self, header: &[S]) -> Result<(), OutputError> {
        let file = File::create(&self.tmp).map_err(|e| self.error(e))?;
        let mut w = csv::WriterBuilder::new()
            .quote_style(csv::QuoteStyle::Necessary)
            .from_writer(BufWriter::new(file));
        w.write_record(header.iter().map(|h| h.as_ref()))
            .map_err(|e| self.error(io::Error::other(e)))?;
        self.writer = Some(w);
        Ok(())
    }

    /// Appends one row of numbers.
    pub fn write_row(&mut self, values: &[f64]) -> Result<(), OutputError> {
        let Some(w) = self.writer.as_mut() else {
            return Err(self.error(io::Error::other("the file was not created")));
        };
        let path = &self.path;
        let fail = |e: csv::Error| OutputError {
            path: path.clone(),
            source: io::Error::other(e),
        };
        for v in values {
            self.field.clear();
            // `Display` for f64 is the shortest representation that round-trips.
            use std::fmt::Write as _;
            let _ = write!(self.field, "{v}");
            w.write_field(&self.field).map_err(fail)?;
        }
        w.write_record(None::<&[u8]>).map_err(fail)
    }

    /// Flushes, syncs and renames the file into place.
    pub fn commit(&mut self) -> Result<(), OutputError> {
        let Some(w) = self.writer.take() else {
            return Err(self.error(io::Error::other("the file was not created")));
        };
        let result = (|| {
            let buffered = w
                .into_inner()
                .map_err(|e| io::Error::other(e.to_string()))?;
            let file = buffered.into_inner().map_err(|e| e.into_error())?;
            file.sync_all()?;
            fs::rename(&self.tmp, &self.path)
        })();
        result.map_err(|e| self.error(e))
    }
}

impl Drop for CsvFile {
    /// A file that was never committed leaves nothing behind.
    fn drop(&mut self) {
        if self.writer.take().is_some() {
            let _ = fs::remove_file(&self.tmp);
        }
    }
}

/// The hidden temporary sibling a file is written to before its rename.
fn temporary_sibling(path: &Path) -> PathBuf {
    let name = path
        .file_name()
        .map_or_else(String::new, |n| n.to_string_lossy().into_owned());
    path.with_file_name(format!(".{name}.tmp-{}", std::process::id()))
}

/// The time series as CSV (`timeseries.csv`): the columns of [`RunInfo::columns`].
pub struct CsvRecorder {
    file: CsvFile,
}

impl CsvRecorder {
    /// A recorder writing to `path`.
    pub fn new(path: impl Into<PathBuf>) -> Self {
        Self {
            file: CsvFile::new(path),
        }
    }
}

impl Recorder for CsvRecorder {
    fn begin(&mut self, info: &RunInfo<'_>) -> Result<(), OutputError> {
        self.file.create(info.columns)
    }

    fn record(&mut self, sample: &SampleRow<'_>) -> Result<(), OutputError> {
        self.file.write_row(sample.values)
    }

    fn finish(&mut self, _: &Summary) -> Result<(), OutputError> {
        self.file.commit()
    }
}

/// Each body's pose `X_WB` per sample (`poses.csv`: `t`, then per body `<body>.px .py .pz`
/// (origin in the world [m]) and `.qw .qx .qy .qz` (orientation, world from body)), and beside
/// it a scene file with the geometry to draw them with (`scene.json`, any serialisable value),
/// for viewers.
pub struct PoseRecorder<S: Serialize> {
    poses: CsvFile,
    scene_path: PathBuf,
    scene: S,
    row: Vec<f64>,
    nbodies: usize,
}

/// Suffixes of a body's pose columns.
pub const POSE_COLUMNS: [&str; 7] = ["px", "py", "pz", "qw", "qx", "qy", "qz"];

impl<S: Serialize> PoseRecorder<S> {
    /// Poses to `poses_path`, and `scene` to `scene_path` when the run finishes.
    pub fn new(poses_path: impl Into<PathBuf>, scene_path: impl Into<PathBuf>, scene: S) -> Self {
        Self {
            poses: CsvFile::new(poses_path),
            scene_path: scene_path.into(),
            scene,
            row: Vec::new(),
            nbodies: 0,
        }
    }
}

impl<S: Serialize> Recorder for PoseRecorder<S> {
    fn begin(&mut self, info: &RunInfo<'_>) -> Result<(), OutputError> {
        self.nbodies = info.model.nbodies();
        let mut header = vec!["t".to_string()];
        for b in 0..info.model.nbodies() {
            let name = info.model.body_name(BodyId(b));
            header.extend(POSE_COLUMNS.iter().map(|c| format!("{name}.{c}")));
        }
        self.poses.create(&header)
    }

    fn record(&mut self, sample: &SampleRow<'_>) -> Result<(), OutputError> {
        self.row.clear();
        self.row.push(sample.t);
        for b in 0..self.nbodies {
            let x_wb = sample.ws.body_pose(BodyId(b));
            let p = x_wb.translation;
            let r = x_wb.quaternion();
            self.row.extend([p.x, p.y, p.z, r.w, r.i, r.j, r.k]);
        }
        self.poses.write_row(&self.row)
    }

    fn finish(&mut self, _: &Summary) -> Result<(), OutputError> {
        self.poses.commit()?;
        write_json(&self.scene_path, &self.scene)
    }
}

/// The summary as JSON (`summary.json`), written when the run finishes.
pub struct SummaryRecorder {
    path: PathBuf,
}

impl SummaryRecorder {
    /// A recorder writing to `path`.
    pub fn new(path: impl Into<PathBuf>) -> Self {
        Self { path: path.into() }
    }
}

impl Recorder for SummaryRecorder {
    fn begin(&mut self, _: &RunInfo<'_>) -> Result<(), OutputError> {
        Ok(())
    }

    fn record(&mut self, _: &SampleRow<'_>) -> Result<(), OutputError> {
        Ok(())
    }

    fn finish(&mut self, summary: &Summary) -> Result<(), OutputError> {
        write_json(&self.path, summary)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn temp_dir(tag: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("roverdyn-rec-{tag}-{}", std::process::id()));
        fs::create_dir_all(&d).unwrap();
        d
    }

    #[test]
    fn names_that_would_break_a_column_are_quoted_and_read_back() {
        let dir = temp_dir("quote");
        let path = dir.join("ts.csv");
        let mut f = CsvFile::new(&path);
        let names = ["t", "a,b", "say \"hi\"", "two\nlines", "plain.name"];
        f.create(&names).unwrap();
        f.write_row(&[0.0, 0.1 + 0.2, -1.0 / 3.0, 1e-300, f64::MAX])
            .unwrap();
        f.commit().unwrap();
        let mut r = csv::Reader::from_path(&path).unwrap();
        let header: Vec<String> = r.headers().unwrap().iter().map(String::from).collect();
        assert_eq!(header, names);
        let row: Vec<f64> = r
            .records()
            .next()
            .unwrap()
            .unwrap()
            .iter()
            .map(|v| v.parse().unwrap())
            .collect();
        assert_eq!(row, vec![0.0, 0.1 + 0.2, -1.0 / 3.0, 1e-300, f64::MAX]);
        // Plain names stay unquoted: the header line is the names joined by commas.
        let text = fs::read_to_string(&path).unwrap();
        assert!(text.starts_with("t,\"a,b\","));
        fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn an_uncommitted_file_leaves_nothing_behind() {
        let dir = temp_dir("drop");
        {
            let mut f = CsvFile::new(dir.join("ts.csv"));
            f.create(&["t"]).unwrap();
            f.write_row(&[1.0]).unwrap();
        }
        assert_eq!(fs::read_dir(&dir).unwrap().count(), 0);
        fs::remove_dir_all(&dir).unwrap();
    }
}
