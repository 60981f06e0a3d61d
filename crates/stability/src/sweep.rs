//! Every heading at every centre-of-mass height on a rayon pool: one search per case, each
//! with its own single-threaded runs, so the numbers do not depend on the thread count. A case
//! that panics is recorded as failed and the sweep goes on.

use crate::error::StabilityError;
use crate::search::{HeadingResult, Status, find_tipover};
use crate::trial::Procedure;
use crate::variant::Rover;
use rayon::prelude::*;

/// One rover per centre-of-mass height, and the headings to search [deg].
pub struct Study<'a> {
    /// The rovers, one per height, with their heights [m].
    pub rovers: &'a [(f64, Rover)],
    /// Headings [deg].
    pub headings_deg: &'a [f64],
    /// How to run.
    pub procedure: Procedure,
    /// Worker threads; 0 means one per core.
    pub threads: usize,
}

/// Runs every (height, heading) case; results in height-major order, headings inside.
pub fn run_study(
    study: &Study<'_>,
    done: &(dyn Fn(&HeadingResult) + Sync),
) -> Result<Vec<HeadingResult>, StabilityError> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(study.threads)
        .build()
        .map_err(|e| StabilityError::Pool {
            threads: study.threads,
            reason: e.to_string(),
        })?;
    let cases: Vec<(&(f64, Rover), f64)> = study
        .rovers
        .iter()
        .flat_map(|r| study.headings_deg.iter().map(move |&h| (r, h)))
        .collect();
    Ok(pool.install(|| {
        cases
            .par_iter()
            .map(|((height, rover), heading)| {
                let result = guarded(rover, &study.procedure, *heading, *height);
                done(&result);
                result
            })
            .collect()
    }))
}

/// [`find_tipover`], with a panic turned into a failed result.
pub fn guarded(
    rover: &Rover,
    procedure: &Procedure,
    heading_deg: f64,
    height_m: f64,
) -> HeadingResult {
    let ran = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        find_tipover(rover, procedure, heading_deg, height_m)
    }));
    ran.unwrap_or_else(|panic| {
        let what = panic
            .downcast_ref::<String>()
            .map(String::as_str)
            .or_else(|| panic.downcast_ref::<&str>().copied())
            .unwrap_or("no message");
        HeadingResult {
            heading_deg,
            com_height_m: height_m,
            tipover_deg: None,
            bracket_deg: None,
            first_liftoff: Vec::new(),
            liftoff_deg: Vec::new(),
            status: Status::Failed,
            message: format!("panicked: {what}"),
            runs: 0,
            analytic_tipover_deg: None,
            analytic_first_liftoff: Vec::new(),
            analytic_snap_tipover_deg: None,
            analytic_message: String::new(),
        }
    })
}
