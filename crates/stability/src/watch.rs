//! Watching a run for tip-over: a [`Recorder`] that reads, at every sample, the root body's
//! rotation relative to the ground and each wheel's normal load, notes when each wheel first
//! lifts off, and says when the rover has tipped. It can keep the samples for the Fig. 8 plots.

use nalgebra::{Rotation3, Vector3};
use roverdyn_multibody::BodyId;
use roverdyn_sim::{OutputError, Recorder, RunInfo, SampleRow, Summary};

/// The chassis rotation relative to the ground past which the rover has tipped [rad]: 30°. A
/// rover that stands is rotated only as far as its passive suspension lets the chassis turn
/// while all its modules keep a wheel down (Type-E's side bogies stop at ±20°, its rear bogie
/// at ±15°) plus the contact springs' millimetres; past that, the CoM has left the support
/// and nothing turns it back. Tipping then accelerates (an inverted pendulum), so the
/// threshold's exact value moves the detection time, not the verdict.
pub const TIP_ROTATION_RAD: f64 = roverdyn_statics::TIP_ROTATION_RAD;

/// How far the root body may move from its start while the rover stands [m]: 5 cm. A
/// standing rover moves by its springs' deflections (millimetres); one that slides or falls
/// along the plane (no normal load left, or friction exceeded) cannot stand either, even if
/// it does not turn.
pub const STAND_TRAVEL_M: f64 = 0.05;

/// One kept sample: time, slope, the chassis' pitch and rotation, and each wheel's load.
#[derive(Clone, Debug, PartialEq)]
pub struct HistoryRow {
    /// Time [s].
    pub t_s: f64,
    /// The slope at that time [rad].
    pub slope_rad: f64,
    /// The chassis' pitch relative to the ground, nose down positive [rad]: the Y angle of
    /// its Z-Y-X (yaw-pitch-roll) angles.
    pub pitch_rad: f64,
    /// The chassis' whole rotation relative to its start [rad].
    pub rotation_rad: f64,
    /// Each wheel's normal load [N], in wheel order.
    pub loads_n: Vec<f64>,
}

/// The watcher; `slope_at` gives the schedule's slope at a time.
pub struct TipWatch<'a> {
    root: BodyId,
    wheels: &'a [String],
    slope_at: &'a dyn Fn(f64) -> f64,
    load_columns: Vec<usize>,
    start: Option<(Rotation3<f64>, Vector3<f64>)>,
    /// Time at which the rotation passed [`TIP_ROTATION_RAD`] or the root body travelled
    /// [`STAND_TRAVEL_M`].
    pub tipped_at_s: Option<f64>,
    /// Per wheel, the time and slope at which its load first reached zero.
    pub liftoff: Vec<Option<(f64, f64)>>,
    /// The kept samples, if asked for.
    pub history: Option<Vec<HistoryRow>>,
    /// The largest rotation seen [rad].
    pub max_rotation_rad: f64,
}

impl<'a> TipWatch<'a> {
    /// A watcher of `root` and of the contact `wheels` (component names); keeps the samples
    /// when `keep_history`.
    pub fn new(
        root: BodyId,
        wheels: &'a [String],
        slope_at: &'a dyn Fn(f64) -> f64,
        keep_history: bool,
    ) -> Self {
        Self {
            root,
            wheels,
            slope_at,
            load_columns: Vec::new(),
            start: None,
            tipped_at_s: None,
            liftoff: vec![None; wheels.len()],
            history: keep_history.then(Vec::new),
            max_rotation_rad: 0.0,
        }
    }
}

/// The column of a wheel's normal load on the terrain.
pub fn load_column(wheel: &str) -> String {
    format!("{wheel}.terrain.normal_force_n")
}

impl Recorder for TipWatch<'_> {
    fn begin(&mut self, info: &RunInfo<'_>) -> Result<(), OutputError> {
        self.load_columns = self
            .wheels
            .iter()
            .map(|w| {
                let name = load_column(w);
                info.columns
                    .iter()
                    .position(|c| *c == name)
                    .unwrap_or(usize::MAX)
            })
            .collect();
        Ok(())
    }

    fn record(&mut self, sample: &SampleRow<'_>) -> Result<(), OutputError> {
        let pose = sample.ws.body_pose(self.root);
        let r = pose.rotation;
        let (start, origin) = *self.start.get_or_insert((r, pose.translation));
        let travel = (pose.translation - origin).norm();
        let relative = start.inverse() * r;
        let rotation = relative.angle();
        self.max_rotation_rad = self.max_rotation_rad.max(rotation);
        let slope = (self.slope_at)(sample.t);
        let loads: Vec<f64> = self
            .load_columns
            .iter()
            .map(|&k| sample.values.get(k).copied().unwrap_or(f64::NAN))
            .collect();
        for (first, &load) in self.liftoff.iter_mut().zip(&loads) {
            if first.is_none() && load <= 0.0 {
                *first = Some((sample.t, slope));
            }
        }
        if self.tipped_at_s.is_none() && (rotation > TIP_ROTATION_RAD || travel > STAND_TRAVEL_M) {
            self.tipped_at_s = Some(sample.t);
        }
        if let Some(h) = &mut self.history {
            h.push(HistoryRow {
                t_s: sample.t,
                slope_rad: slope,
                pitch_rad: relative.euler_angles().1,
                rotation_rad: rotation,
                loads_n: loads,
            });
        }
        Ok(())
    }

    fn finish(&mut self, _summary: &Summary) -> Result<(), OutputError> {
        Ok(())
    }
}
