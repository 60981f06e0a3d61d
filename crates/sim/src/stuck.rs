//! Stuck detection for a rover run, from the recorded columns sample by sample: a rover is
//! stuck when its wheels' mean slip on the terrain, averaged over the last `slip_time_s`, is
//! above a threshold (the wheels spin in place: the soil cannot carry the thrust), or, when it navigates, when the
//! distance to its current waypoint has not shrunk by a set amount for a set time. The first
//! time either holds is reported ([`Stuck`]), and later samples change nothing.
//!
//! The slip is the mean over the wheels in terrain contact of `<wheel>.terrain.slip` (the
//! longitudinal slip ratio, 1 for a wheel spinning on the spot), averaged over the samples of
//! the window: a wheel that reads 0 for a sample (its rim and axle speeds both under the rest
//! speed, as a wheel rocking on a slope it slides down does) dips one sample, not the verdict.
//! The window must lie in one stretch of samples with some wheel on the terrain; the progress is read from
//! `<nav>.nav.waypoint` and `<nav>.nav.distance_m` of the first navigating component. Once
//! that component has settled its last waypoint the rover is parked, and neither criterion
//! applies.

use serde::Serialize;
use std::collections::VecDeque;

/// When a run counts as stuck.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StuckCriteria {
    /// Mean slip above which the wheels count as spinning.
    pub slip: f64,
    /// The window over which the mean slip must be above [`Self::slip`] [s].
    pub slip_time_s: f64,
    /// Least decrease of the distance to the current waypoint that counts as progress [m].
    pub progress_m: f64,
    /// How long without progress before the rover counts as stuck [s].
    pub progress_time_s: f64,
}

impl Default for StuckCriteria {
    /// Slip above 0.8 for 5 s, or less than 0.1 m of progress in 10 s.
    fn default() -> Self {
        Self {
            slip: 0.8,
            slip_time_s: 5.0,
            progress_m: 0.1,
            progress_time_s: 10.0,
        }
    }
}

/// Where and why a run got stuck (`rover.stuck` in `summary.json`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Stuck {
    /// Time at which the criterion was met [s].
    pub t_s: f64,
    /// The chassis origin in the world then [m].
    pub position_m: [f64; 3],
    /// `"slip"` or `"no_progress"`.
    pub reason: String,
    /// The criterion, in words, with the numbers.
    pub detail: String,
    /// The wheels whose own slip, averaged over the samples of the slip window in which each
    /// touched the terrain, is above the slip threshold (the ones spinning), in column order.
    pub wheels: Vec<String>,
}

/// Where one wheel's slip is in a row.
#[derive(Debug, Clone, PartialEq)]
pub struct WheelSlipColumns {
    /// The wheel's contact component.
    pub name: String,
    /// `<wheel>.terrain.slip`.
    pub slip: usize,
    /// `<wheel>.terrain.in_contact`.
    pub in_contact: usize,
}

/// The columns the detector reads, by index in a row.
#[derive(Debug, Clone)]
pub struct StuckColumns {
    /// The chassis origin's x, y and (if recorded) z.
    pub position: [Option<usize>; 3],
    /// Each wheel's slip and contact columns.
    pub wheels: Vec<WheelSlipColumns>,
    /// `(nav.waypoint, nav.distance_m, number of waypoints)` of the first navigating
    /// component.
    pub navigation: Option<(usize, usize, usize)>,
}

impl StuckColumns {
    /// Finds the navigation columns in `columns`, with the chassis and wheel columns given.
    pub fn new(
        columns: &[String],
        position: [Option<usize>; 3],
        wheels: Vec<WheelSlipColumns>,
    ) -> Self {
        let index = |name: &str| columns.iter().position(|c| c == name);
        let navigation = columns
            .iter()
            .filter_map(|c| c.strip_suffix(".nav.waypoint"))
            .find_map(|prefix| {
                let n = (0..)
                    .take_while(|k| index(&format!("{prefix}.nav.wp{k}.outcome")).is_some())
                    .count();
                Some((
                    index(&format!("{prefix}.nav.waypoint"))?,
                    index(&format!("{prefix}.nav.distance_m"))?,
                    n,
                ))
            });
        Self {
            position,
            wheels,
            navigation,
        }
    }
}

/// The detector's memory between samples.
#[derive(Debug, Clone, Default)]
pub struct StuckDetector {
    criteria: StuckCriteria,
    /// Since when some wheel has been on the terrain.
    touching_since: Option<f64>,
    /// The samples' `(t, mean slip, each wheel's slip or NaN off the terrain)` in the last
    /// `slip_time_s`.
    window: VecDeque<(f64, f64, Vec<f64>)>,
    /// The waypoint followed, the best distance to it and when it was last improved.
    progress: Option<(f64, f64, f64)>,
    stuck: Option<Stuck>,
}

impl StuckDetector {
    /// A detector with `criteria`.
    pub fn new(criteria: StuckCriteria) -> Self {
        Self {
            criteria,
            ..Self::default()
        }
    }

    /// The verdict so far.
    pub fn stuck(&self) -> Option<&Stuck> {
        self.stuck.as_ref()
    }

    /// Adds the sample `v` (a row of the columns `c`) at time `t`.
    pub fn record(&mut self, c: &StuckColumns, t: f64, v: &[f64]) {
        if self.stuck.is_some() {
            return;
        }
        // A rover that has settled its last waypoint is told to stand still: its wheels' slip
        // then reads the creep of a parked rover, and it has nowhere to progress to.
        if c.navigation.is_some_and(|(wp, _, n)| v[wp] >= n as f64) {
            self.touching_since = None;
            self.window.clear();
            self.progress = None;
            return;
        }
        let reason = self
            .slip_verdict(c, t, v)
            .or_else(|| self.progress_verdict(c, t, v));
        if let Some((reason, detail)) = reason {
            let at = |i: Option<usize>| i.map_or(0.0, |i| v[i]);
            self.stuck = Some(Stuck {
                t_s: t,
                position_m: [at(c.position[0]), at(c.position[1]), at(c.position[2])],
                reason: reason.into(),
                detail,
                wheels: self.spinning_wheels(c),
            });
        }
    }

    fn slip_verdict(
        &mut self,
        c: &StuckColumns,
        t: f64,
        v: &[f64],
    ) -> Option<(&'static str, String)> {
        let slips: Vec<f64> = c
            .wheels
            .iter()
            .map(|w| {
                if v[w.in_contact] > 0.5 {
                    v[w.slip]
                } else {
                    f64::NAN
                }
            })
            .collect();
        let touching: Vec<f64> = slips.iter().copied().filter(|s| !s.is_nan()).collect();
        let mean =
            (!touching.is_empty()).then(|| touching.iter().sum::<f64>() / touching.len() as f64);
        let k = self.criteria;
        let Some(mean) = mean else {
            self.touching_since = None;
            self.window.clear();
            return None;
        };
        let since = *self.touching_since.get_or_insert(t);
        self.window.push_back((t, mean, slips));
        while self
            .window
            .front()
            .is_some_and(|&(t0, ..)| t - t0 > k.slip_time_s)
        {
            self.window.pop_front();
        }
        let average = self.window.iter().map(|w| w.1).sum::<f64>() / self.window.len() as f64;
        (t - since >= k.slip_time_s && average > k.slip).then(|| {
            (
                "slip",
                format!(
                    "mean wheel slip {average:.3} over the last {} s, above {}",
                    k.slip_time_s, k.slip
                ),
            )
        })
    }

    /// The wheels whose mean slip over the window's samples on the terrain is above the
    /// threshold.
    fn spinning_wheels(&self, c: &StuckColumns) -> Vec<String> {
        c.wheels
            .iter()
            .enumerate()
            .filter(|&(k, _)| {
                let on: Vec<f64> = self
                    .window
                    .iter()
                    .map(|w| w.2[k])
                    .filter(|s| !s.is_nan())
                    .collect();
                !on.is_empty() && on.iter().sum::<f64>() / on.len() as f64 > self.criteria.slip
            })
            .map(|(_, w)| w.name.clone())
            .collect()
    }

    fn progress_verdict(
        &mut self,
        c: &StuckColumns,
        t: f64,
        v: &[f64],
    ) -> Option<(&'static str, String)> {
        let (wp, dist, _) = c.navigation?;
        let (waypoint, distance) = (v[wp], v[dist]);
        if !distance.is_finite() {
            // All waypoints done: nothing to make progress towards.
            self.progress = None;
            return None;
        }
        let k = self.criteria;
        let (w, best, since) = match self.progress {
            Some((w, best, since)) if w == waypoint && distance > best - k.progress_m => {
                (w, best, since)
            }
            _ => (waypoint, distance, t),
        };
        self.progress = Some((w, best, since));
        (t - since >= k.progress_time_s).then(|| {
            (
                "no_progress",
                format!(
                    "the distance to waypoint {w} shrank by less than {} m in {} s (from t = {since:.2} s)",
                    k.progress_m, k.progress_time_s
                ),
            )
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn columns() -> StuckColumns {
        // t, x, y, slip, in_contact, waypoint, distance
        StuckColumns {
            position: [Some(1), Some(2), None],
            wheels: vec![WheelSlipColumns {
                name: "w".into(),
                slip: 3,
                in_contact: 4,
            }],
            navigation: Some((5, 6, 2)),
        }
    }

    #[test]
    fn slip_averaged_over_the_window_decides_and_a_one_sample_dip_does_not() {
        let c = columns();
        let criteria = StuckCriteria {
            progress_time_s: 1e9,
            ..StuckCriteria::default()
        };
        let mut d = StuckDetector::new(criteria);
        let mut low = StuckDetector::new(criteria);
        for k in 0..=40 {
            let t = k as f64 * 0.25;
            // A dip to 0 at t = 2 s: the window's mean stays above 0.8 once it is 5 s long.
            let slip = if k == 8 { 0.0 } else { 0.95 };
            d.record(&c, t, &[t, 1.0, 2.0, slip, 1.0, 0.0, 5.0 - 0.1 * t]);
            low.record(&c, t, &[t, 1.0, 2.0, 0.75, 1.0, 0.0, 5.0 - 0.1 * t]);
        }
        let s = d.stuck().expect("stuck");
        assert_eq!(s.reason, "slip");
        // The window reaches 5 s at t = 5 s: 21 samples, one of them 0, mean 0.905.
        assert_eq!(s.t_s, 5.0);
        assert_eq!(s.position_m, [1.0, 2.0, 0.0]);
        assert_eq!(s.wheels, ["w"]);
        assert!(low.stuck().is_none());
    }

    #[test]
    fn the_verdict_names_the_spinning_wheels_only() {
        // t, x, y, then (slip, in_contact) of wheels a, b, c; no navigation.
        let wheel = |name: &str, slip| WheelSlipColumns {
            name: name.into(),
            slip,
            in_contact: slip + 1,
        };
        let c = StuckColumns {
            position: [Some(1), Some(2), None],
            wheels: vec![wheel("a", 3), wheel("b", 5), wheel("c", 7)],
            navigation: None,
        };
        let mut d = StuckDetector::new(StuckCriteria::default());
        for k in 0..=20 {
            let t = k as f64 * 0.25;
            // a spins (0.98), b slips at 0.7, below the threshold, and c spins in the air: off
            // the terrain it counts for nothing. The mean over a and b, 0.84, is above 0.8.
            d.record(&c, t, &[t, 0.0, 0.0, 0.98, 1.0, 0.7, 1.0, 1.0, 0.0]);
        }
        let s = d.stuck().expect("the mean slip 0.84 is above 0.8");
        assert_eq!(s.wheels, ["a"]);
    }

    #[test]
    fn a_rover_parked_at_its_last_waypoint_is_not_stuck() {
        let c = columns();
        let mut d = StuckDetector::new(StuckCriteria::default());
        for k in 0..100 {
            let t = k as f64 * 0.25;
            // Both waypoints settled (index 2 of 2): spinning or not, nothing is judged.
            d.record(&c, t, &[t, 0.0, 0.0, 1.0, 1.0, 2.0, f64::INFINITY]);
        }
        assert!(d.stuck().is_none());
    }

    #[test]
    fn slip_off_the_ground_does_not_count() {
        let c = columns();
        let mut d = StuckDetector::new(StuckCriteria::default());
        for k in 0..100 {
            let t = k as f64 * 0.25;
            d.record(&c, t, &[t, 0.0, 0.0, 1.0, 0.0, 0.0, 5.0 - 0.1 * t]);
        }
        assert!(d.stuck().is_none());
    }

    #[test]
    fn no_progress_towards_the_waypoint_is_stuck_and_a_new_waypoint_resets() {
        let c = columns();
        let mut d = StuckDetector::new(StuckCriteria::default());
        // Progress until t = 4 s, then a new waypoint at t = 6 s, then standing still.
        for k in 0..=100 {
            let t = k as f64 * 0.25;
            let (wp, dist) = match t {
                t if t <= 4.0 => (0.0, 5.0 - t),
                t if t < 6.0 => (0.0, 1.0),
                _ => (1.0, 3.0),
            };
            d.record(&c, t, &[t, 0.0, 0.0, 0.1, 1.0, wp, dist]);
        }
        let s = d.stuck().expect("stuck");
        assert_eq!(s.reason, "no_progress");
        assert_eq!(s.t_s, 16.0);
    }
}
