//! The search for the largest climbable height: the listed heights in parallel, then a
//! k-section between the largest success and the smallest failure above it until the bracket
//! is within the tolerance. k = [`SECTION_POINTS`] is fixed, not the thread count, so the
//! heights tried (and so every number) are the same on any machine.
//! A failure below the largest success is reported as non-monotonic, never smoothed over. A
//! `diverged` run is recorded and says nothing about the height: it is neither the success nor
//! the failure that bounds the bracket, so the search goes on around it.

use crate::outcome::Outcome;
use crate::run::{ClimbSetup, HeightRun};
use rayon::prelude::*;
use serde::Serialize;

/// Heights run in each narrowing round: two, so a round takes one run's time on two cores
/// and shrinks the bracket threefold.
pub const SECTION_POINTS: usize = 2;

/// What a search found.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SearchResult {
    /// Every run, listed and bisection heights alike, by increasing height.
    pub runs: Vec<HeightRun>,
    /// The largest height climbed below the smallest failure above it [m]; `None` when the
    /// lowest height failed.
    pub max_climbable_m: Option<f64>,
    /// The smallest failing height above it [m]; `None` when every height was climbed or
    /// diverged (the limit is above the list).
    pub min_failed_m: Option<f64>,
    /// Failing heights (not diverged ones) below `max_climbable_m` [m]: a non-monotonic
    /// result.
    pub failures_below_m: Vec<f64>,
}

/// Runs `heights` (sorted, distinct) then narrows the bracket to `tolerance_m`, with
/// `threads` workers (0: one per core).
pub fn search(
    setup: &ClimbSetup,
    heights: &[f64],
    tolerance_m: f64,
    threads: usize,
) -> Result<SearchResult, String> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| format!("cannot start {threads} worker threads: {e}"))?;
    let run_all = |hs: &[f64]| -> Vec<HeightRun> {
        pool.install(|| hs.par_iter().map(|&h| setup.run(h)).collect())
    };
    Ok(narrow(heights, tolerance_m, run_all))
}

/// The search with `run_all` running a list of heights: the listed ones, then k-section.
fn narrow(
    heights: &[f64],
    tolerance_m: f64,
    run_all: impl Fn(&[f64]) -> Vec<HeightRun>,
) -> SearchResult {
    let mut runs = run_all(heights);
    while let Some((lo, hi)) = bracket(&runs) {
        if hi - lo <= tolerance_m {
            break;
        }
        let points = interior(lo, hi, SECTION_POINTS);
        runs.extend(run_all(&points));
        runs.sort_by(|a, b| a.height_m.total_cmp(&b.height_m));
    }
    runs.sort_by(|a, b| a.height_m.total_cmp(&b.height_m));
    summarise(runs)
}

/// A run that failed to climb: stuck, tipped or high-centred, not diverged.
fn failed(run: &HeightRun) -> bool {
    !matches!(run.outcome, Outcome::Climbed | Outcome::Diverged)
}

/// The largest success and the smallest failure above it, when both exist.
fn bracket(runs: &[HeightRun]) -> Option<(f64, f64)> {
    let lo = largest_success(runs)?;
    let hi = runs
        .iter()
        .filter(|r| failed(r) && r.height_m > lo)
        .map(|r| r.height_m)
        .reduce(f64::min)?;
    Some((lo, hi))
}

fn largest_success(runs: &[HeightRun]) -> Option<f64> {
    runs.iter()
        .filter(|r| r.outcome == Outcome::Climbed)
        .map(|r| r.height_m)
        .reduce(f64::max)
}

/// `k` points splitting (lo, hi) into k + 1 equal parts.
fn interior(lo: f64, hi: f64, k: usize) -> Vec<f64> {
    (1..=k)
        .map(|i| lo + (hi - lo) * i as f64 / (k + 1) as f64)
        .collect()
}

fn summarise(runs: Vec<HeightRun>) -> SearchResult {
    let max = largest_success(&runs);
    let min_failed = bracket(&runs).map(|(_, hi)| hi);
    let failures_below_m = max.map_or_else(Vec::new, |m| {
        runs.iter()
            .filter(|r| failed(r) && r.height_m < m)
            .map(|r| r.height_m)
            .collect()
    });
    SearchResult {
        runs,
        max_climbable_m: max,
        min_failed_m: min_failed,
        failures_below_m,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(h: f64, ok: bool) -> HeightRun {
        HeightRun {
            height_m: h,
            outcome: if ok { Outcome::Climbed } else { Outcome::Stuck },
            time_s: 0.0,
            reason: String::new(),
        }
    }

    #[test]
    fn the_bracket_is_the_largest_success_and_the_smallest_failure_above_it() {
        let runs = [
            run(0.1, true),
            run(0.2, false),
            run(0.3, true),
            run(0.4, false),
            run(0.5, false),
        ];
        assert_eq!(bracket(&runs), Some((0.3, 0.4)));
        let s = summarise(runs.to_vec());
        assert_eq!(s.max_climbable_m, Some(0.3));
        assert_eq!(s.min_failed_m, Some(0.4));
        assert_eq!(
            s.failures_below_m,
            vec![0.2],
            "the failure below a success is reported"
        );
    }

    #[test]
    fn all_climbed_or_none_climbed_leave_the_bracket_open() {
        assert_eq!(bracket(&[run(0.1, true), run(0.2, true)]), None);
        assert_eq!(bracket(&[run(0.1, false), run(0.2, false)]), None);
        let none = summarise(vec![run(0.1, false)]);
        assert_eq!((none.max_climbable_m, none.min_failed_m), (None, None));
    }

    #[test]
    fn a_diverged_height_is_recorded_and_the_search_narrows_around_it() {
        // A rover that climbs up to 0.137 m, and whose run at exactly 0.2 m diverges.
        let fake = |hs: &[f64]| -> Vec<HeightRun> {
            hs.iter()
                .map(|&h| HeightRun {
                    outcome: if h == 0.2 {
                        Outcome::Diverged
                    } else if h <= 0.137 {
                        Outcome::Climbed
                    } else {
                        Outcome::Stuck
                    },
                    ..run(h, true)
                })
                .collect()
        };
        // The first bracket passes over the diverged 0.2 m to the stuck 0.3 m.
        assert_eq!(bracket(&fake(&[0.1, 0.2, 0.3])), Some((0.1, 0.3)));
        let s = narrow(&[0.1, 0.2, 0.3], 0.005, fake);
        // The diverged run is kept, and the search went on to the true limit.
        assert!(
            s.runs
                .iter()
                .any(|r| r.height_m == 0.2 && r.outcome == Outcome::Diverged)
        );
        let (lo, hi) = (s.max_climbable_m.unwrap(), s.min_failed_m.unwrap());
        assert!(
            lo <= 0.137 && 0.137 < hi && hi - lo <= 0.005,
            "[{lo}, {hi}]"
        );
        assert!(s.failures_below_m.is_empty());
        // A diverged run alone brackets nothing.
        let only = summarise(vec![
            run(0.1, true),
            HeightRun {
                outcome: Outcome::Diverged,
                ..run(0.2, false)
            },
        ]);
        assert_eq!((only.max_climbable_m, only.min_failed_m), (Some(0.1), None));
    }

    #[test]
    fn interior_points_split_the_bracket_evenly() {
        let p = interior(0.0, 0.3, 2);
        assert!((p[0] - 0.1).abs() < 1e-15 && (p[1] - 0.2).abs() < 1e-15);
    }
}
