//! Gradeability: the steepest slope of a soil a driven wheel can climb at steady state.
//!
//! On a slope α a wheel carrying its share W of the weight presses on the soil with W cos α
//! and must pull W sin α along the slope (the soil laws act in the slope's frame, as in the
//! dynamic contact). It can climb while its largest drawbar pull at that normal load,
//! `DPmax(W cos α) = max over slip of DP(i, W cos α)`, reaches W sin α; the gradeability is the
//! α where the two meet. This is the usual drawbar-pull estimate of an off-road vehicle's
//! gradeability (for small slopes tan α ≈ DPmax/W) with the normal load reduced to W cos α; it
//! assumes every wheel carries W, so a vehicle whose drive torques move load between axles
//! climbs a little less (the dynamic rover examples bracket it).

use crate::error::TerraError;
use crate::soil::Soil;
use crate::soil_memory::SoilMemory;
use crate::wong_reece::{Operating, WongReece};
use roverdyn_units::rad_from_deg;

/// The steepest slope and the wheel's operating point there.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Gradeability {
    /// The steepest slope the wheel climbs [rad] (0 if it cannot pull on level ground).
    pub slope_rad: f64,
    /// The slip of the largest drawbar pull there [-].
    pub slip: f64,
    /// That drawbar pull, W sin α at the gradeability [N].
    pub drawbar_pull_n: f64,
    /// The normal load on the slope, W cos α [N].
    pub normal_load_n: f64,
}

/// Slip resolution of the search for the largest drawbar pull: a coarse scan, then golden
/// sections to this width.
const SLIP_TOLERANCE: f64 = 1e-7;
/// Slope resolution [rad].
const SLOPE_TOLERANCE_RAD: f64 = 1e-9;

/// The largest drawbar pull over driving slips i ∈ [0, 1] at `load_n`, and its slip.
///
/// A scan at steps of 0.05 brackets the best point, and golden sections refine it; a drawbar
/// pull curve with several maxima closer than the scan step could hide the higher one.
pub fn max_drawbar_pull(
    model: &WongReece,
    soil: &Soil,
    load_n: f64,
) -> Result<(f64, f64), TerraError> {
    let dp = |slip: f64| -> Result<f64, TerraError> {
        let op = Operating {
            slip,
            slip_angle_rad: 0.0,
        };
        Ok(model
            .solve(soil, op, &SoilMemory::default(), load_n)?
            .drawbar_pull_n)
    };
    let n = 20;
    let mut best = (0.0, dp(0.0)?);
    for k in 1..=n {
        let i = k as f64 / n as f64;
        let f = dp(i)?;
        if f > best.1 {
            best = (i, f);
        }
    }
    let step = 1.0 / n as f64;
    let (mut a, mut b) = ((best.0 - step).max(0.0), (best.0 + step).min(1.0));
    let ratio = 0.5 * (5f64.sqrt() - 1.0);
    let (mut x1, mut x2) = (b - ratio * (b - a), a + ratio * (b - a));
    let (mut f1, mut f2) = (dp(x1)?, dp(x2)?);
    while b - a > SLIP_TOLERANCE {
        if f1 < f2 {
            a = x1;
            (x1, f1) = (x2, f2);
            x2 = a + ratio * (b - a);
            f2 = dp(x2)?;
        } else {
            b = x2;
            (x2, f2) = (x1, f1);
            x1 = b - ratio * (b - a);
            f1 = dp(x1)?;
        }
    }
    let refined = if f1 > f2 { (x1, f1) } else { (x2, f2) };
    Ok(if refined.1 > best.1 { refined } else { best })
}

/// The gradeability of a wheel carrying `weight_n` (its share of the vehicle's weight) on
/// `soil`; see the module documentation.
pub fn gradeability(
    model: &WongReece,
    soil: &Soil,
    weight_n: f64,
) -> Result<Gradeability, TerraError> {
    if !(weight_n.is_finite() && weight_n > 0.0) {
        return Err(TerraError::InvalidParameter {
            field: "weight_n".into(),
            reason: format!("must be finite and > 0, got {weight_n}"),
        });
    }
    // Excess pull on slope α: positive while the wheel climbs.
    let excess = |alpha: f64| -> Result<(f64, f64, f64), TerraError> {
        let normal = weight_n * alpha.cos();
        let (slip, dp) = max_drawbar_pull(model, soil, normal)?;
        Ok((dp - weight_n * alpha.sin(), slip, dp))
    };
    let (level, slip0, dp0) = excess(0.0)?;
    if level <= 0.0 {
        return Ok(Gradeability {
            slope_rad: 0.0,
            slip: slip0,
            drawbar_pull_n: dp0,
            normal_load_n: weight_n,
        });
    }
    // Bracket the crossing: W sin α grows to W while the pull at W cos α does not keep up.
    let (mut lo, mut hi) = (0.0, 0.0);
    let mut found = false;
    for k in 1..=80 {
        let alpha = rad_from_deg(k as f64);
        if excess(alpha)?.0 <= 0.0 {
            hi = alpha;
            found = true;
            break;
        }
        lo = alpha;
    }
    if !found {
        return Err(TerraError::InvalidParameter {
            field: "weight_n".into(),
            reason: "the wheel out-pulls the slope up to 80 deg; no gradeability below it".into(),
        });
    }
    while hi - lo > SLOPE_TOLERANCE_RAD {
        let mid = 0.5 * (lo + hi);
        if excess(mid)?.0 > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let alpha = 0.5 * (lo + hi);
    let (_, slip, dp) = excess(alpha)?;
    Ok(Gradeability {
        slope_rad: alpha,
        slip,
        drawbar_pull_n: dp,
        normal_load_n: weight_n * alpha.cos(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::SoilDatabase;
    use crate::wong_reece::{DEFAULT_QUADRATURE_POINTS, WongReeceWheel};

    fn wheel(soil: &Soil) -> WongReece {
        WongReece::new(
            WongReeceWheel {
                radius_m: 0.15,
                width_m: 0.1,
                exit_angle_rad: 0.0,
                c1: soil.c1.unwrap(),
                c2: soil.c2.unwrap(),
                grousers: None,
                slip_sinkage: None,
                front_bulldozing: false,
                gravity_m_per_s2: 9.81,
            },
            DEFAULT_QUADRATURE_POINTS,
        )
        .unwrap()
    }

    fn dry_sand() -> Soil {
        SoilDatabase::built_in()
            .unwrap()
            .get("dry-sand")
            .unwrap()
            .clone()
    }

    #[test]
    fn the_largest_pull_is_not_beaten_by_a_fine_scan() {
        let soil = dry_sand();
        let m = wheel(&soil);
        let (slip, best) = max_drawbar_pull(&m, &soil, 98.1).unwrap();
        for k in 0..=100 {
            let i = k as f64 / 100.0;
            let op = Operating {
                slip: i,
                slip_angle_rad: 0.0,
            };
            let dp = m
                .solve(&soil, op, &SoilMemory::default(), 98.1)
                .unwrap()
                .drawbar_pull_n;
            // The golden section stops at 1e-7 in slip; near a smooth maximum the pull is
            // flat to second order there, far below 1e-9 N.
            assert!(
                dp <= best + 1e-9,
                "slip {i}: {dp} N beats {best} N at {slip}"
            );
        }
    }

    #[test]
    fn at_the_gradeability_the_largest_pull_holds_the_slope() {
        let soil = dry_sand();
        let m = wheel(&soil);
        let w = 98.1;
        let g = gradeability(&m, &soil, w).unwrap();
        println!(
            "gradeability {:.4} deg at slip {:.4}: DP {:.5} N, normal {:.4} N",
            g.slope_rad.to_degrees(),
            g.slip,
            g.drawbar_pull_n,
            g.normal_load_n
        );
        // The balance that defines it, to the bisection's 1e-9 rad (W × 1e-9 N).
        assert!((g.drawbar_pull_n - w * g.slope_rad.sin()).abs() < 1e-6);
        assert!((g.normal_load_n - w * g.slope_rad.cos()).abs() < 1e-9);
        // Slightly steeper, no slip pulls enough; slightly gentler, one does.
        let steeper = g.slope_rad + 1e-4;
        let (_, dp) = max_drawbar_pull(&m, &soil, w * steeper.cos()).unwrap();
        assert!(dp < w * steeper.sin());
        let gentler = g.slope_rad - 1e-4;
        let (_, dp) = max_drawbar_pull(&m, &soil, w * gentler.cos()).unwrap();
        assert!(dp > w * gentler.sin());
    }

    #[test]
    fn a_wheel_that_cannot_pull_on_level_ground_climbs_nothing() {
        // A cohesionless soil of 5° friction angle: the compaction resistance exceeds the thrust
        // at every slip.
        let mut soil = dry_sand();
        soil.cohesion_pa = 0.0;
        soil.friction_angle_rad = 5f64.to_radians();
        let m = wheel(&soil);
        let g = gradeability(&m, &soil, 98.1).unwrap();
        assert_eq!(g.slope_rad, 0.0);
        assert!(g.drawbar_pull_n <= 0.0);
        assert!(gradeability(&m, &soil, -1.0).is_err());
    }
}
