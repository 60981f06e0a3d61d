//! Recorders: where a run's samples go. The simulation hands every sample row, with the
//! kinematics it was measured on, to each [`Recorder`]; recorders write the time series, the
//! body poses and the summary. Files are written to a temporary sibling and renamed into place
//! when the run finishes (also when it diverged), so a reader never sees a half-written file.

use crate::output::{CsvFile, OutputError, TimeSeries, write_json};
use crate::rover_report::{RoverReport, RoverReportBuilder};
use crate::summary::Summary;
use roverdyn_multibody::{BodyId, Model, Workspace};
use serde::Serialize;
use std::path::PathBuf;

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
    /// Asked after a step that handed it a sample (and after the first step of each
    /// [`Simulation::run_until`](crate::Simulation::run_until) call), so it must depend only
    /// on what it was handed: a recorder that has seen enough ends the run at the end of
    /// that step, as [`RunStatus::Stuck`](crate::RunStatus::Stuck) for [`StopRequest::Stuck`]
    /// and as [`RunStatus::Decided`](crate::RunStatus::Decided) for [`StopRequest::Decided`].
    fn stop_request(&self) -> Option<StopRequest> {
        None
    }
}

/// Why a recorder ends a run before its end time.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StopRequest {
    /// The rover met a stuck criterion ([`crate::stuck`]).
    Stuck,
    /// The recorder has the answer it watches the run for (a climb's verdict): the rest of
    /// the run would not change it.
    Decided,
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

/// The summary as JSON (`summary.json`), written when the run finishes; a rover run's summary
/// carries its [`RoverReport`] as `rover`.
pub struct SummaryRecorder {
    path: PathBuf,
    rover: RoverReportBuilder,
    /// Whether a stuck verdict ends the run ([`SummaryRecorder::stopping_when_stuck`]).
    stop_when_stuck: bool,
}

impl SummaryRecorder {
    /// A recorder writing to `path`.
    pub fn new(path: impl Into<PathBuf>) -> Self {
        Self {
            path: path.into(),
            rover: RoverReportBuilder::default(),
            stop_when_stuck: false,
        }
    }

    /// A recorder writing to `path` whose rover report judges stuck by `criteria`.
    pub fn with_stuck_criteria(path: impl Into<PathBuf>, criteria: crate::StuckCriteria) -> Self {
        Self {
            path: path.into(),
            rover: RoverReportBuilder::with_criteria(criteria),
            stop_when_stuck: false,
        }
    }

    /// The same recorder, asking the run to end at the end of the step whose sample found the
    /// rover stuck (`roverdyn traverse`: nothing after it is part of the traverse).
    pub fn stopping_when_stuck(self) -> Self {
        Self {
            stop_when_stuck: true,
            ..self
        }
    }

    /// The rover report of the samples so far, if the run is a rover's.
    pub fn rover_report(&self) -> Option<RoverReport> {
        self.rover.report()
    }
}

/// `summary.json`: the summary's keys, and `rover` for a rover run.
#[derive(Serialize)]
struct SummaryFile<'a> {
    #[serde(flatten)]
    summary: &'a Summary,
    #[serde(skip_serializing_if = "Option::is_none")]
    rover: Option<RoverReport>,
}

impl Recorder for SummaryRecorder {
    fn begin(&mut self, info: &RunInfo<'_>) -> Result<(), OutputError> {
        self.rover.begin(info);
        Ok(())
    }

    fn record(&mut self, sample: &SampleRow<'_>) -> Result<(), OutputError> {
        self.rover.record(sample);
        Ok(())
    }

    fn finish(&mut self, summary: &Summary) -> Result<(), OutputError> {
        let file = SummaryFile {
            summary,
            rover: self.rover.report(),
        };
        write_json(&self.path, &file)
    }

    fn stop_request(&self) -> Option<StopRequest> {
        (self.stop_when_stuck && self.rover.stuck().is_some()).then_some(StopRequest::Stuck)
    }
}
