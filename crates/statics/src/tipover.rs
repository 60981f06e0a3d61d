//! The slope at which a rover loses its support at one heading, and the order its wheels lift.
//!
//! The slope θ rises at heading ψ. The loads follow the least-norm balance of the wheels still
//! down ([`crate::loads`]); where one reaches zero (found by a scan in steps of
//! [`SCAN_STEP_RAD`] and bisection to [`BISECTION_TOL_RAD`]) the wheels whose loads go negative
//! just past it lift. The rover then moves, at that slope, along the motion its remaining
//! wheels cannot hold, until a passive joint meets its stop and is held there and the rover,
//! re-seated on its wheels in that shape, stands again ([`crate::stance`]). The sweep goes on
//! from there; the slope at which no stop catches it (the chassis turns past
//! [`crate::TIP_ROTATION_RAD`]) is the tip-over angle.

use nalgebra::Vector3;
use roverdyn_multibody::{GravitySchedule, Workspace, forward_kinematics};

use crate::loads::{Scale, Verdict, check_gravity, pulling_error, unbalanced_error};
use crate::stance::{Settled, Stance, root_body};
use crate::{StandingRover, StaticsError};

/// The scan's step [rad] (0.25°): a load that dips below zero and recovers within it would be
/// missed, which needs a curvature no rover's load has against slope.
const SCAN_STEP_RAD: f64 = 0.25 * std::f64::consts::PI / 180.0;

/// Edges are located to this [rad], far inside the required 1e-4 rad.
const BISECTION_TOL_RAD: f64 = 1e-9;

/// How far past an edge the lifting wheels are read [rad]: well beyond the bisection's
/// uncertainty, and small enough that no other wheel's load changes sign on the way.
const PROBE_RAD: f64 = 1e-6;

/// Wheels whose loads reach zero within this slope of the first [rad] lift together (0.1°, the
/// convention shared with `roverdyn stability`): a pair that a symmetry unloads at once is not
/// split by round-off.
const TOGETHER_RAD: f64 = 0.1 * std::f64::consts::PI / 180.0;

/// The steepest slope searched [rad]: at 90° gravity lies in the ground plane.
const LIMIT_RAD: f64 = 0.5 * std::f64::consts::PI - 1e-3;

/// Wheels that lost contact at one slope.
#[derive(Clone, Debug, PartialEq)]
pub struct Liftoff {
    /// The slope at which they lift [rad].
    pub slope_rad: f64,
    /// Their support names: in the order they lifted, those lifting at once in the order of
    /// `StandingRover::supports`.
    pub names: Vec<String>,
    /// The passive joints held from here on (they ran to their stops), by name.
    pub held_joints: Vec<String>,
}

/// The predicted tip-over at one heading.
#[derive(Clone, Debug, PartialEq)]
pub struct TipoverPrediction {
    /// The smallest slope at which the rover cannot stand [rad].
    pub tipover_rad: f64,
    /// The lift-offs up to the tip-over, in order; the first is where the rover first loses a
    /// support with every passive joint free.
    pub liftoffs: Vec<Liftoff>,
    /// The 1-DoF joints' coordinates [rad or m] in the last shape that stood, by name.
    pub joints_at_tipover: Vec<(String, f64)>,
    /// [`crate::tipover_along_path`] only: the slope below `tipover_rad` just past which the
    /// rover snaps to a new shape releasing more energy than that shape's energy stability
    /// margin, so that the snap may carry it over [rad]. `None` for [`tipover`], and where no
    /// snap does.
    pub snap_tipover_rad: Option<f64>,
}

/// The yaw of the root body (the chassis, see [`root_body`]) [rad]: headings are measured from
/// its forward axis +x. Zero for a model without one.
fn root_yaw(rover: &StandingRover<'_>) -> f64 {
    let model = rover.model;
    let Some(root) = root_body(model) else {
        return 0.0;
    };
    let mut ws = Workspace::new(model);
    forward_kinematics(model, rover.q, &mut ws);
    let x_w = ws.body_pose(root).rotation * Vector3::x();
    x_w.y.atan2(x_w.x)
}

/// Gravity on the slopes at one heading: level gravity turned about the horizontal axis across
/// the downhill direction, whose azimuth is the heading from the chassis's forward axis.
pub(crate) struct SlopeGravity {
    pub(crate) level: Vector3<f64>,
    azimuth_rad: f64,
}

impl SlopeGravity {
    /// Checks the rover and the heading `heading_rad`.
    pub(crate) fn new(rover: &StandingRover<'_>, heading_rad: f64) -> Result<Self, StaticsError> {
        rover.validate()?;
        if !heading_rad.is_finite() {
            return Err(StaticsError::BadInput {
                what: "heading",
                value: vec![heading_rad],
            });
        }
        let level = rover.model.gravity();
        check_gravity(&level)?;
        Ok(Self {
            level,
            azimuth_rad: heading_rad + root_yaw(rover),
        })
    }

    /// Gravity on the slope `slope_rad`.
    pub(crate) fn at(&self, slope_rad: f64) -> Vector3<f64> {
        GravitySchedule::tilt(slope_rad, self.azimuth_rad) * self.level
    }
}

/// The predicted tip-over angle at heading `heading_rad` (the downhill direction's azimuth in
/// the rover's frame, counter-clockwise from its forward axis), with the lift-off sequence.
///
/// Errors if the rover is malformed, cannot stand on level ground with every wheel down, or
/// still stands just below 90°.
pub fn tipover(
    rover: &StandingRover<'_>,
    heading_rad: f64,
) -> Result<TipoverPrediction, StaticsError> {
    let slopes = SlopeGravity::new(rover, heading_rad)?;
    if rover.supports.iter().any(|s| s.springs.is_some()) {
        return crate::tipover_along_path(rover, heading_rad);
    }
    let (g0, gravity_at) = (slopes.level, |s: f64| slopes.at(s));
    let scale = Scale::new(rover, &g0);
    let mut stance = Stance::new(rover);
    let level = stance.balance(&g0);
    match level.verdict(&scale) {
        Verdict::Stands => {}
        Verdict::Pulls(p) => return Err(pulling_error(rover, &stance.down, &level, &p)),
        Verdict::Unbalanced => return Err(unbalanced_error(&level)),
    }
    let mut liftoffs: Vec<Liftoff> = Vec::new();
    // The last slope that stood, and the slope the rover is settled at.
    let (mut edge, mut slope) = (0.0, 0.0);
    let mut shape = stance.joint_angles();
    loop {
        let mut lifted = |l: Liftoff| record(&mut liftoffs, l);
        if stance.settle(&gravity_at(slope), &scale, edge, &mut lifted) == Settled::Tipped {
            break;
        }
        shape = stance.joint_angles();
        edge = find_edge(slope, |s| stands(&stance, &scale, &gravity_at(s)))?;
        // The wheels whose loads reach zero within TOGETHER_RAD of the edge lift together.
        let window = stance.balance(&gravity_at(edge + TOGETHER_RAD));
        if let Verdict::Pulls(p) = window.verdict(&scale) {
            record(&mut liftoffs, stance.lift(&p, edge));
        }
        slope = edge + PROBE_RAD;
    }
    Ok(TipoverPrediction {
        tipover_rad: edge,
        liftoffs,
        joints_at_tipover: shape,
        snap_tipover_rad: None,
    })
}

fn stands(stance: &Stance<'_, '_>, scale: &Scale, g_w: &Vector3<f64>) -> bool {
    stance.balance(g_w).verdict(scale) == Verdict::Stands
}

/// The last slope above `from` at which `stands` holds, to [`BISECTION_TOL_RAD`]: a scan for
/// the first slope where it fails, then bisection.
fn find_edge(from: f64, stands: impl Fn(f64) -> bool) -> Result<f64, StaticsError> {
    let mut lo = from;
    let hi = loop {
        let next = (lo + SCAN_STEP_RAD).min(LIMIT_RAD);
        if !stands(next) {
            break next;
        }
        if next >= LIMIT_RAD {
            return Err(StaticsError::NoTipover {
                limit_rad: LIMIT_RAD,
            });
        }
        lo = next;
    };
    let mut hi = hi;
    while hi - lo > BISECTION_TOL_RAD {
        let mid = 0.5 * (lo + hi);
        if stands(mid) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Ok(lo)
}

/// Appends a lift-off, merged into the last one if it came within [`TOGETHER_RAD`] of it.
pub(crate) fn record(liftoffs: &mut Vec<Liftoff>, next: Liftoff) {
    match liftoffs.last_mut() {
        Some(last) if next.slope_rad - last.slope_rad <= TOGETHER_RAD => {
            // A wheel that touched down and lifted again inside the window is named once.
            for n in next.names {
                if !last.names.contains(&n) {
                    last.names.push(n);
                }
            }
            last.held_joints.extend(next.held_joints);
        }
        _ => liftoffs.push(next),
    }
}
