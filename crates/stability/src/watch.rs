//! Watching a run for tip-over: a [`Recorder`] that reads, at every sample, the root body's
//! rotation relative to the ground and each wheel's normal load, notes when each wheel first
//! lifts off, and ends the run once the rover has tipped ([`StopRequest::Decided`]). It can
//! keep the samples for the Fig. 8 plots.

use nalgebra::{Rotation3, Vector3};
use roverdyn_multibody::BodyId;
use roverdyn_sim::{OutputError, Recorder, RunInfo, SampleRow, StopRequest, Summary};

/// The chassis rotation relative to the ground past which the rover has tipped [rad], the
/// statics' threshold (see [`roverdyn_statics::TIP_ROTATION_RAD`] for why it is 45°).
pub const TIP_ROTATION_RAD: f64 = roverdyn_statics::TIP_ROTATION_RAD;

/// The rover has slid, and cannot stand even if it does not turn, once every wheel's contact
/// point has moved from its start by more than this many of its wheel's radii. A locked wheel
/// held on its stuck springs moves by their deflections (millimetres) and its contact point
/// migrates round the rim by r φ as the wheel tilts by φ with its leg; a standing rover tilts
/// no wheel by a radian from its start (its chassis turns less than the tip threshold, 45°,
/// and its legs by their stops), so one radius is above what any wheel of a standing rover
/// moves, however far the suspension carries the chassis (Type-D's chassis is carried 7 cm by
/// its rockers and bogies at their stops, the least-moved of its wheels' points 35 mm of a
/// 71 mm radius, and it stands; the 5 cm of chassis travel this replaced called that tipped).
/// Tipping is caught by the rotation; this catches a rover that slides without turning.
pub const SLIDE_RADII: f64 = 1.0;

/// How long a run whose history is kept goes on after the rover was seen to tip [s]: long
/// enough for Type-E's middle wheels to follow its rear ones (seed Fig. 8). Without a history
/// the run ends at the step of the detection: nothing after it changes the verdict.
pub const HISTORY_FOLLOW_S: f64 = 1.0;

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
    radii_m: &'a [f64],
    slope_at: &'a dyn Fn(f64) -> f64,
    load_columns: Vec<usize>,
    /// Per wheel, the columns of its contact point's x, y and z.
    point_columns: Vec<[usize; 3]>,
    /// The root body's attitude and each wheel's contact point at the first sample.
    start: Option<(Rotation3<f64>, Vec<Vector3<f64>>)>,
    /// How long the run goes on past the detection before the watcher ends it [s].
    follow_s: f64,
    /// The time of the latest sample [s].
    last_sample_s: f64,
    /// Time at which the rotation passed [`TIP_ROTATION_RAD`] or every wheel's contact point
    /// travelled [`SLIDE_RADII`] of its radius.
    pub tipped_at_s: Option<f64>,
    /// Per wheel, the time and slope at which its load first reached zero.
    pub liftoff: Vec<Option<(f64, f64)>>,
    /// The kept samples, if asked for.
    pub history: Option<Vec<HistoryRow>>,
    /// The largest rotation seen [rad].
    pub max_rotation_rad: f64,
}

impl<'a> TipWatch<'a> {
    /// A watcher of `root` and of the contact `wheels` (component names) of radii `radii_m`;
    /// keeps the samples when `keep_history`, and then lets the run go on
    /// [`HISTORY_FOLLOW_S`] past the tip.
    pub fn new(
        root: BodyId,
        wheels: &'a [String],
        radii_m: &'a [f64],
        slope_at: &'a dyn Fn(f64) -> f64,
        keep_history: bool,
    ) -> Self {
        Self {
            root,
            wheels,
            radii_m,
            slope_at,
            load_columns: Vec::new(),
            point_columns: Vec::new(),
            start: None,
            follow_s: if keep_history { HISTORY_FOLLOW_S } else { 0.0 },
            last_sample_s: f64::NEG_INFINITY,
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

/// The position of column `name` in `columns`, or `usize::MAX` (read as NaN) if it is absent.
fn column_index(columns: &[String], name: &str) -> usize {
    columns.iter().position(|c| c == name).unwrap_or(usize::MAX)
}

/// The smallest distance, in its wheel's radii, that any wheel's contact point has moved from
/// its start; a point that is not finite counts as moved without bound.
fn least_wheel_travel_radii(start: &[Vector3<f64>], now: &[Vector3<f64>], radii_m: &[f64]) -> f64 {
    start
        .iter()
        .zip(now)
        .zip(radii_m)
        .map(|((a, b), r)| (b - a).norm() / r)
        .map(|d| if d.is_finite() { d } else { f64::INFINITY })
        .fold(f64::INFINITY, f64::min)
}

impl Recorder for TipWatch<'_> {
    fn begin(&mut self, info: &RunInfo<'_>) -> Result<(), OutputError> {
        self.load_columns = self
            .wheels
            .iter()
            .map(|w| column_index(info.columns, &load_column(w)))
            .collect();
        self.point_columns = self
            .wheels
            .iter()
            .map(|w| {
                ["x", "y", "z"]
                    .map(|a| column_index(info.columns, &format!("{w}.terrain.contact_{a}_m")))
            })
            .collect();
        Ok(())
    }

    fn record(&mut self, sample: &SampleRow<'_>) -> Result<(), OutputError> {
        let value = |k: usize| sample.values.get(k).copied().unwrap_or(f64::NAN);
        self.last_sample_s = sample.t;
        let r = sample.ws.body_pose(self.root).rotation;
        let points: Vec<Vector3<f64>> = self
            .point_columns
            .iter()
            .map(|c| Vector3::new(value(c[0]), value(c[1]), value(c[2])))
            .collect();
        let (start, origins) = self.start.get_or_insert_with(|| (r, points.clone()));
        let travel = least_wheel_travel_radii(origins, &points, self.radii_m);
        let relative = start.inverse() * r;
        let rotation = relative.angle();
        self.max_rotation_rad = self.max_rotation_rad.max(rotation);
        let slope = (self.slope_at)(sample.t);
        let loads: Vec<f64> = self.load_columns.iter().map(|&k| value(k)).collect();
        for (first, &load) in self.liftoff.iter_mut().zip(&loads) {
            if first.is_none() && load <= 0.0 {
                *first = Some((sample.t, slope));
            }
        }
        if self.tipped_at_s.is_none() && (rotation > TIP_ROTATION_RAD || travel > SLIDE_RADII) {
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

    fn stop_request(&self) -> Option<StopRequest> {
        self.tipped_at_s
            .is_some_and(|t| self.last_sample_s >= t + self.follow_s)
            .then_some(StopRequest::Decided)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_wheel_that_keeps_its_place_keeps_the_rover_from_sliding() {
        let start = [Vector3::zeros(), Vector3::zeros()];
        let radii = [0.1, 0.2];
        // The first wheel has gone 1 m (lifted, carried by its swinging leg), the second has
        // its contact point 5 cm round its rim: 0.25 of its radius.
        let now = [Vector3::new(1.0, 0.0, 0.0), Vector3::new(0.0, 0.05, 0.0)];
        assert_eq!(least_wheel_travel_radii(&start, &now, &radii), 0.25);
        // Both gone: 0.25 m of a 0.1 m radius, and a point that is no longer reported.
        let slid = [
            Vector3::new(0.25, 0.0, 0.0),
            Vector3::new(f64::NAN, 0.0, 0.0),
        ];
        assert_eq!(least_wheel_travel_radii(&start, &slid, &radii), 2.5);
    }
}
