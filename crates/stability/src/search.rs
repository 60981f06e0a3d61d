//! Finding θ_tip at one heading: a ramp to bracket it, then bisection of settled runs.
//!
//! 1. **Ramp.** The slope rises at 10°/s until the chassis has turned past the tip threshold.
//!    The slope at detection lags the true tip-over (the rover needs time to turn past the threshold), so it
//!    is an upper guess; the slope at which the first wheel lifted off is a lower guess (no
//!    rover tips before a wheel has lost its load). Each wheel's lift-off slope on the ramp
//!    gives the lift-off order.
//! 2. **Bracket.** Where the quasi-static prediction (`crate::analytic`, computed for the
//!    table anyway) lies inside the ramp's bracket, settled runs (level, a smooth rise to θ, a
//!    hold) at [`PREDICTION_HALF_WIDTH_DEG`] above and below it narrow the bracket, each only
//!    as far as its own verdict says. Then a settled run must tip at the upper end and stand
//!    at the lower, unless one already did; an end that does not is moved outwards by
//!    [`WIDEN_DEG`]. So every end is a settled run's verdict, never the prediction's.
//! 3. **Bisection** of settled runs until the bracket is at most [`RESOLUTION_DEG`] wide:
//!    θ_tip is its middle, within ±0.05°.

use crate::trial::{self, Procedure, Profile, Trial, Verdict};
use crate::variant::Rover;
use roverdyn_units::{deg_from_rad, rad_from_deg};
use serde::Serialize;

/// The width of the final bracket [deg] (the issue asks for θ_tip to 0.1°).
pub const RESOLUTION_DEG: f64 = 0.1;

/// How far a bracket end that failed its check moves outwards [deg].
pub const WIDEN_DEG: f64 = 3.0;

/// Half the width of the first bracket tried around the quasi-static prediction [deg]: it
/// holds θ_tip in the 17 of Type-E's 24 headings where the prediction is within 1.5° (the
/// README's comparison), and its 3° halves to the resolution in 5 runs against the 7 or 8 of
/// the ramp's 10°–20° bracket. Where the prediction is further off, the one or two runs spent
/// on it still narrow the ramp's bracket.
pub const PREDICTION_HALF_WIDTH_DEG: f64 = 1.5;

/// Wheels whose lift-off slopes on the ramp lie within this of the first count as lifting
/// together [deg] (conventions).
pub const TOGETHER_DEG: f64 = 0.1;

/// How far below the ramp's first lift-off a snapping rover's slow rise starts [deg]: the
/// ramp's 10°/s lags the quasi-static lift-off by a few tenths of a degree at most.
pub const SLOW_BELOW_LIFTOFF_DEG: f64 = 1.0;

/// How the search at one heading ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Status {
    /// θ_tip was found within the resolution.
    Found,
    /// The rover stands even at 90°.
    NoTip,
    /// The rover tips on level ground.
    UnstableAtRest,
    /// A run diverged or could not be built (see the message).
    Failed,
}

impl Status {
    /// The name written in the tables.
    pub fn name(self) -> &'static str {
        match self {
            Self::Found => "found",
            Self::NoTip => "no_tip",
            Self::UnstableAtRest => "unstable_at_rest",
            Self::Failed => "failed",
        }
    }
}

/// The result at one heading and centre-of-mass height. New columns (the analytic prediction)
/// are new fields here and a line each in [`crate::output`].
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct HeadingResult {
    /// Heading ψ: the downhill direction from the rover's forward axis, counter-clockwise [deg].
    pub heading_deg: f64,
    /// Centre-of-mass height above the ground [m].
    pub com_height_m: f64,
    /// θ_tip, the middle of the final bracket [deg]; `None` unless `status` is `found`.
    pub tipover_deg: Option<f64>,
    /// The final bracket: the steepest slope it stood on and the gentlest it tipped on [deg].
    pub bracket_deg: Option<[f64; 2]>,
    /// The wheels that lost contact first on the ramp (within [`TOGETHER_DEG`]).
    pub first_liftoff: Vec<String>,
    /// Each wheel's lift-off slope on the ramp [deg], `None` if it kept contact, wheel order.
    pub liftoff_deg: Vec<Option<f64>>,
    /// How the search ended.
    pub status: Status,
    /// Why it failed, or nothing.
    pub message: String,
    /// Runs made (the ramp included).
    pub runs: usize,
    /// The quasi-static prediction's θ_tip [deg] (`crate::analytic`), `None` if it failed.
    pub analytic_tipover_deg: Option<f64>,
    /// The wheels the quasi-static prediction lifts first.
    pub analytic_first_liftoff: Vec<String>,
    /// The slope below it at which the prediction's rover first snaps to a shape whose energy
    /// stability margin is less than what the snap released [deg]: where a snap that kept its
    /// energy would carry it over. `None` where no snap does, or the prediction failed.
    pub analytic_snap_tipover_deg: Option<f64>,
    /// Why the prediction failed, or nothing.
    pub analytic_message: String,
}

/// The search's state: the rover, the procedure, the heading, and the runs made so far.
struct Search<'a> {
    rover: &'a Rover,
    procedure: &'a Procedure,
    heading_rad: f64,
    runs: usize,
    /// Where the settled runs' slow rise starts [deg] (see `Profile::settled`), if earlier
    /// than their approach.
    slow_from_deg: Option<f64>,
}

/// What a settled run said about one slope.
enum Outcome {
    Stands,
    Tips,
    Failed(String),
}

impl Search<'_> {
    fn settled(&mut self, slope_deg: f64) -> Outcome {
        self.runs += 1;
        let slow_from = self.slow_from_deg.map(rad_from_deg);
        let profile = Profile::settled(self.procedure, rad_from_deg(slope_deg), slow_from);
        match trial::run(
            self.rover,
            self.procedure,
            &profile,
            self.heading_rad,
            false,
        )
        .verdict
        {
            Verdict::Stood => Outcome::Stands,
            Verdict::Tipped { .. } => Outcome::Tips,
            Verdict::Failed(m) => Outcome::Failed(format!("settled run at {slope_deg}°: {m}")),
        }
    }
}

/// Finds θ_tip of `rover` at `heading_deg`.
pub fn find_tipover(
    rover: &Rover,
    procedure: &Procedure,
    heading_deg: f64,
    com_height_m: f64,
) -> HeadingResult {
    let mut search = Search {
        rover,
        procedure,
        heading_rad: rad_from_deg(heading_deg),
        runs: 1,
        slow_from_deg: None,
    };
    let ramp = trial::run(
        rover,
        procedure,
        &Profile::ramp(procedure),
        search.heading_rad,
        false,
    );
    let mut result = HeadingResult {
        heading_deg,
        com_height_m,
        tipover_deg: None,
        bracket_deg: None,
        first_liftoff: first_liftoff(rover, &ramp),
        liftoff_deg: ramp
            .liftoff
            .iter()
            .map(|l| l.map(|(_, s)| deg_from_rad(s)))
            .collect(),
        status: Status::Failed,
        message: String::new(),
        runs: 0,
        analytic_tipover_deg: None,
        analytic_first_liftoff: Vec::new(),
        analytic_snap_tipover_deg: None,
        analytic_message: String::new(),
    };
    match crate::analytic::predict(rover, heading_deg) {
        Ok(p) => {
            result.analytic_tipover_deg = Some(p.tipover_deg);
            result.analytic_first_liftoff = p.first_liftoff;
            result.analytic_snap_tipover_deg = p.snap_tipover_deg;
        }
        Err(m) => result.analytic_message = m,
    }
    let guess = match &ramp.verdict {
        Verdict::Tipped { slope_rad, .. } => deg_from_rad(*slope_rad),
        Verdict::Stood => {
            result.status = Status::NoTip;
            result.runs = search.runs;
            return result;
        }
        Verdict::Failed(m) => {
            // Wheels that left the ground as the run blew up say nothing about stability.
            result.first_liftoff.clear();
            result.liftoff_deg.clear();
            result.message = format!("ramp: {m}");
            result.runs = search.runs;
            return result;
        }
    };
    let first_lift = result
        .liftoff_deg
        .iter()
        .flatten()
        .copied()
        .fold(guess, f64::min);
    let ramp_bracket = [(first_lift - 1.0).max(0.0), guess];
    // Where the prediction's rover snaps on the way up, the settled runs rise slowly from
    // just below the ramp's first lift-off, before which the rover keeps its shape.
    if result.analytic_snap_tipover_deg.is_some() {
        search.slow_from_deg = Some(first_lift - SLOW_BELOW_LIFTOFF_DEG);
    }
    match bisect(&mut search, ramp_bracket, result.analytic_tipover_deg) {
        Ok(Some([lo, hi])) => {
            result.status = Status::Found;
            result.tipover_deg = Some(0.5 * (lo + hi));
            result.bracket_deg = Some([lo, hi]);
        }
        Ok(None) => result.status = Status::UnstableAtRest,
        Err((status, m)) => {
            result.status = status;
            result.message = m;
        }
    }
    result.runs = search.runs;
    result
}

/// Narrows the ramp's bracket `[lo, hi]` to [`PREDICTION_HALF_WIDTH_DEG`] either side of the
/// quasi-static `prediction` where settled runs confirm it, checks and widens what is left
/// unconfirmed, then halves it down to [`RESOLUTION_DEG`]. `Ok(None)`: the rover tips even on
/// level ground.
fn bisect(
    search: &mut Search<'_>,
    [lo, hi]: [f64; 2],
    prediction: Option<f64>,
) -> Result<Option<[f64; 2]>, (Status, String)> {
    let fail = |m: String| (Status::Failed, m);
    let mut bracket = Bracket {
        lo,
        hi,
        lo_stands: false,
        hi_tips: false,
    };
    if let Some(p) = prediction.filter(|p| *p > lo && *p < hi) {
        bracket.try_prediction(search, p).map_err(fail)?;
    }
    let Bracket { mut lo, mut hi, .. } = bracket;
    if !bracket.hi_tips {
        raise_until_it_tips(search, &mut lo, &mut hi)?;
    }
    if !bracket.lo_stands && !lower_until_it_stands(search, &mut lo, &mut hi)? {
        return Ok(None);
    }
    while hi - lo > RESOLUTION_DEG {
        let mid = 0.5 * (lo + hi);
        match search.settled(mid) {
            Outcome::Stands => lo = mid,
            Outcome::Tips => hi = mid,
            Outcome::Failed(m) => return Err(fail(m)),
        }
    }
    Ok(Some([lo, hi]))
}

/// Checks that the rover tips at `hi`, moving both ends up by [`WIDEN_DEG`] while it stands.
fn raise_until_it_tips(
    search: &mut Search<'_>,
    lo: &mut f64,
    hi: &mut f64,
) -> Result<(), (Status, String)> {
    loop {
        match search.settled(*hi) {
            Outcome::Tips => return Ok(()),
            Outcome::Stands if *hi >= 90.0 => return Err((Status::NoTip, String::new())),
            Outcome::Stands => {
                *lo = lo.max(*hi);
                *hi = (*hi + WIDEN_DEG).min(90.0);
            }
            Outcome::Failed(m) => return Err((Status::Failed, m)),
        }
    }
}

/// Checks that the rover stands at `lo`, moving both ends down by [`WIDEN_DEG`] while it
/// tips; `Ok(false)` if it tips even on level ground.
fn lower_until_it_stands(
    search: &mut Search<'_>,
    lo: &mut f64,
    hi: &mut f64,
) -> Result<bool, (Status, String)> {
    loop {
        match search.settled(*lo) {
            Outcome::Stands => return Ok(true),
            Outcome::Tips if *lo <= 0.0 => return Ok(false),
            Outcome::Tips => {
                *hi = hi.min(*lo);
                *lo = (*lo - WIDEN_DEG).max(0.0);
            }
            Outcome::Failed(m) => return Err((Status::Failed, m)),
        }
    }
}

/// A bracket and which of its ends a settled run has confirmed.
struct Bracket {
    lo: f64,
    hi: f64,
    lo_stands: bool,
    hi_tips: bool,
}

impl Bracket {
    /// Settled runs just above and just below the prediction `p`: each that goes the way the
    /// prediction says becomes a confirmed end, one that does not still moves the other end.
    fn try_prediction(&mut self, search: &mut Search<'_>, p: f64) -> Result<(), String> {
        let above = (p + PREDICTION_HALF_WIDTH_DEG).min(self.hi);
        match search.settled(above) {
            Outcome::Tips => (self.hi, self.hi_tips) = (above, true),
            Outcome::Stands => (self.lo, self.lo_stands) = (above, true),
            Outcome::Failed(m) => return Err(m),
        }
        let below = (p - PREDICTION_HALF_WIDTH_DEG).max(self.lo);
        if self.hi_tips && below > self.lo {
            match search.settled(below) {
                Outcome::Stands => (self.lo, self.lo_stands) = (below, true),
                Outcome::Tips => self.hi = below,
                Outcome::Failed(m) => return Err(m),
            }
        }
        Ok(())
    }
}

/// The wheels that lifted off first on the ramp: those within [`TOGETHER_DEG`] of the first.
fn first_liftoff(rover: &Rover, ramp: &Trial) -> Vec<String> {
    let slopes: Vec<Option<f64>> = ramp
        .liftoff
        .iter()
        .map(|l| l.map(|(_, s)| deg_from_rad(s)))
        .collect();
    let Some(first) = slopes.iter().flatten().copied().reduce(f64::min) else {
        return Vec::new();
    };
    rover
        .wheels
        .iter()
        .zip(&slopes)
        .filter(|(_, s)| s.is_some_and(|s| s <= first + TOGETHER_DEG))
        .map(|(w, _)| w.clone())
        .collect()
}
