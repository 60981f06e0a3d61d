//! The rover report of a run: how far the chassis went, how much the wheels slipped, the peak
//! load on each wheel and the energy supplied per metre. Computed from the recorded columns
//! alone, for any run with a free-floating chassis and wheel contacts: the chassis is the body of
//! the model's first free joint (`<joint>.px`, `.py`), a wheel is the first segment of the
//! contact columns `<wheel>.<surface>.normal_force_n` of pairs that also record a `slip` (which
//! a wheel pair always does and a `[[contact.bodies]]` contact never), its slip is
//! `<wheel>.terrain.slip`, and
//! the energy is the run's `energy.supplied`. Written into `summary.json` as `rover`, with
//! `stuck` when the run met a stuck criterion ([`crate::stuck`]).

use crate::recorder::{RunInfo, SampleRow};
use crate::stuck::{Stuck, StuckColumns, StuckCriteria, StuckDetector, WheelSlipColumns};
use roverdyn_multibody::JointKind;
use serde::Serialize;

/// What a rover run reports.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RoverReport {
    /// The free joint that carries the chassis.
    pub chassis_joint: String,
    /// Length of the chassis origin's horizontal path, summed over the samples [m].
    pub distance_m: f64,
    /// Horizontal distance from the chassis origin's first to its last sample position [m].
    pub displacement_m: f64,
    /// Slip ratio of the wheels on the terrain, averaged over the wheels and over the chassis
    /// path while each is in contact (a sample weighs the distance travelled since the last
    /// one, so a rover at rest adds nothing). `None` without travel in contact.
    pub mean_slip: Option<f64>,
    /// Energy the sources supplied over the run, `energy.supplied` at the end less at the
    /// start [J].
    pub supplied_energy_j: f64,
    /// `supplied_energy_j / distance_m` [J/m]; `None` when the chassis did not move.
    pub energy_per_metre_j_per_m: Option<f64>,
    /// Each wheel's largest normal load over the samples, the sum over its contact pairs
    /// (terrain and obstacles) [N], in column order.
    pub peak_wheel_loads: Vec<WheelPeak>,
    /// Where and why the rover got stuck, if it did.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub stuck: Option<Stuck>,
}

/// One wheel's peak normal load.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct WheelPeak {
    /// The wheel's contact component.
    pub wheel: String,
    /// The largest normal load [N].
    pub peak_normal_force_n: f64,
}

/// Where a wheel's figures are in a row.
#[derive(Debug, Clone)]
struct WheelColumns {
    name: String,
    normal_forces: Vec<usize>,
    terrain_slip: Option<usize>,
    terrain_contact: Option<usize>,
    /// Whether any of its pairs records a slip: a wheel's do.
    records_slip: bool,
}

/// The columns the report reads.
#[derive(Debug, Clone)]
struct Layout {
    chassis_joint: String,
    px: usize,
    py: usize,
    supplied: usize,
    wheels: Vec<WheelColumns>,
    stuck: StuckColumns,
}

/// What the report has gathered so far.
#[derive(Debug, Clone, Default)]
struct Tally {
    first: Option<([f64; 2], f64)>,
    last: Option<([f64; 2], f64)>,
    distance_m: f64,
    slip_times_distance: f64,
    distance_in_contact: f64,
    peaks: Vec<f64>,
}

/// Builds the [`RoverReport`] sample by sample; inactive (no report) for runs without a free
/// joint or without wheel contacts.
#[derive(Debug, Clone, Default)]
pub struct RoverReportBuilder {
    layout: Option<Layout>,
    tally: Tally,
    criteria: StuckCriteria,
    stuck: StuckDetector,
}

impl RoverReportBuilder {
    /// A builder that judges stuck by `criteria`.
    pub fn with_criteria(criteria: StuckCriteria) -> Self {
        Self {
            criteria,
            ..Self::default()
        }
    }

    /// Finds the columns in `info`; a run that is not a rover leaves the builder inactive.
    pub fn begin(&mut self, info: &RunInfo<'_>) {
        self.layout = layout(info);
        self.stuck = StuckDetector::new(self.criteria);
        self.tally = Tally {
            peaks: self
                .layout
                .as_ref()
                .map_or_else(Vec::new, |l| vec![0.0; l.wheels.len()]),
            ..Tally::default()
        };
    }

    /// Adds one sample.
    pub fn record(&mut self, sample: &SampleRow<'_>) {
        let Some(layout) = &self.layout else {
            return;
        };
        let v = sample.values;
        let t = &mut self.tally;
        let here = [v[layout.px], v[layout.py]];
        let step = t
            .last
            .map_or(0.0, |(p, _)| (here[0] - p[0]).hypot(here[1] - p[1]));
        t.distance_m += step;
        for (k, w) in layout.wheels.iter().enumerate() {
            let load: f64 = w.normal_forces.iter().map(|&c| v[c]).sum();
            t.peaks[k] = t.peaks[k].max(load);
            let in_contact = w.terrain_contact.is_some_and(|c| v[c] > 0.5);
            if let (true, Some(c)) = (in_contact, w.terrain_slip) {
                t.slip_times_distance += v[c] * step;
                t.distance_in_contact += step;
            }
        }
        self.stuck.record(&layout.stuck, sample.t, v);
        let supplied = v[layout.supplied];
        t.first.get_or_insert((here, supplied));
        t.last = Some((here, supplied));
    }

    /// Where and why the rover got stuck, once it has.
    pub fn stuck(&self) -> Option<&Stuck> {
        self.stuck.stuck()
    }

    /// The report, if this is a rover run with at least one sample.
    pub fn report(&self) -> Option<RoverReport> {
        let layout = self.layout.as_ref()?;
        let t = &self.tally;
        let ((p0, e0), (p1, e1)) = (t.first?, t.last?);
        let supplied_energy_j = e1 - e0;
        let moved = t.distance_m > 0.0;
        Some(RoverReport {
            chassis_joint: layout.chassis_joint.clone(),
            distance_m: t.distance_m,
            displacement_m: (p1[0] - p0[0]).hypot(p1[1] - p0[1]),
            mean_slip: (t.distance_in_contact > 0.0)
                .then(|| t.slip_times_distance / t.distance_in_contact),
            supplied_energy_j,
            energy_per_metre_j_per_m: moved.then(|| supplied_energy_j / t.distance_m),
            peak_wheel_loads: layout
                .wheels
                .iter()
                .zip(&t.peaks)
                .map(|(w, &p)| WheelPeak {
                    wheel: w.name.clone(),
                    peak_normal_force_n: p,
                })
                .collect(),
            stuck: self.stuck.stuck().cloned(),
        })
    }
}

/// The report's columns in `info`, or `None` if the run has no free joint or no wheel contact.
fn layout(info: &RunInfo<'_>) -> Option<Layout> {
    let index = |name: &str| info.columns.iter().position(|c| c == name);
    let chassis = info
        .model
        .joints()
        .iter()
        .find(|j| matches!(j.kind, JointKind::Free))?;
    let chassis_joint = chassis.name.clone();
    let px = index(&format!("{chassis_joint}.px"))?;
    let py = index(&format!("{chassis_joint}.py"))?;
    let supplied = index("energy.supplied")?;
    let wheels = wheel_columns(info.columns);
    if wheels.is_empty() {
        return None;
    }
    let slips = wheels
        .iter()
        .filter_map(|w| {
            Some(WheelSlipColumns {
                name: w.name.clone(),
                slip: w.terrain_slip?,
                in_contact: w.terrain_contact?,
            })
        })
        .collect();
    let pz = index(&format!("{chassis_joint}.pz"));
    let stuck = StuckColumns::new(info.columns, [Some(px), Some(py), pz], slips);
    Some(Layout {
        chassis_joint,
        px,
        py,
        supplied,
        wheels,
        stuck,
    })
}

/// The wheels among `columns`: `<wheel>.<surface>.normal_force_n` grouped by `<wheel>` (names
/// carry no dots, `roverdyn_io::names`), in order of first appearance; a group without any
/// `<wheel>.<surface>.slip` is a body contact, not a wheel.
fn wheel_columns(columns: &[String]) -> Vec<WheelColumns> {
    let mut wheels: Vec<WheelColumns> = Vec::new();
    for (c, column) in columns.iter().enumerate() {
        let parts: Vec<&str> = column.split('.').collect();
        let [wheel, surface, signal] = parts[..] else {
            continue;
        };
        let known = wheels.iter().position(|w| w.name == wheel);
        let k = known.unwrap_or_else(|| {
            wheels.push(WheelColumns {
                name: wheel.to_string(),
                normal_forces: Vec::new(),
                terrain_slip: None,
                terrain_contact: None,
                records_slip: false,
            });
            wheels.len() - 1
        });
        let w = &mut wheels[k];
        match (surface, signal) {
            (_, "normal_force_n") => w.normal_forces.push(c),
            (_, "slip") if surface != "terrain" => w.records_slip = true,
            ("terrain", "slip") => {
                w.terrain_slip = Some(c);
                w.records_slip = true;
            }
            ("terrain", "in_contact") => w.terrain_contact = Some(c),
            _ => {}
        }
    }
    wheels.retain(|w| w.records_slip && !w.normal_forces.is_empty());
    wheels
}

#[cfg(test)]
mod tests {
    use super::*;

    fn names(list: &[&str]) -> Vec<String> {
        list.iter().map(|s| s.to_string()).collect()
    }

    #[test]
    fn wheels_are_grouped_by_their_first_segment() {
        let columns = names(&[
            "t",
            "float.px",
            "w1.terrain.in_contact",
            "w1.terrain.normal_force_n",
            "w1.terrain.slip",
            "w1.rock.normal_force_n",
            "drive.motor.current_a",
            "w2.terrain.normal_force_n",
            "w2.rock.slip",
            "belly.terrain.normal_force_n",
            "belly.terrain.points_in_contact",
        ]);
        let w = wheel_columns(&columns);
        // The belly records no slip: a body contact, not a wheel.
        assert_eq!(w.len(), 2);
        assert_eq!(w[0].name, "w1");
        assert_eq!(w[0].normal_forces, vec![3, 5]);
        assert_eq!(w[0].terrain_slip, Some(4));
        assert_eq!(w[0].terrain_contact, Some(2));
        assert_eq!(w[1].normal_forces, vec![7]);
        assert_eq!(w[1].terrain_slip, None);
    }
}
