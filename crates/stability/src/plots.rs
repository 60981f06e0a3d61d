//! The study's figures (PNG and SVG, through `roverdyn_plot`): θ_tip against heading as a polar
//! curve per centre-of-mass height, simulated and predicted (with the predicted interval's
//! lower end where a snap could carry the rover over), and the seed's Fig. 8 time histories of
//! one heading.
//!
//! The polar curve is drawn on equal Cartesian axes: the point of heading ψ and angle θ sits
//! at (θ cos ψ, θ sin ψ), so its distance from the origin is θ in degrees and its direction the
//! downhill direction in the rover's frame (forward to the right, left upwards). Dashed-free
//! rings at the requirement (if given) and every 10° up to the largest angle give the scale.

use crate::error::StabilityError;
use crate::search::HeadingResult;
use crate::watch::HistoryRow;
use roverdyn_plot::LineChart;
use roverdyn_units::{deg_from_rad, rad_from_deg};
use std::path::Path;

/// Figure size in pixels.
const SIZE: (u32, u32) = (900, 800);

/// Points on a ring.
const RING_POINTS: usize = 121;

/// Writes `polar.png` and `polar.svg` into `dir`.
pub fn polar(
    dir: &Path,
    results: &[HeadingResult],
    heights_m: &[f64],
    margin_deg: Option<f64>,
) -> Result<(), StabilityError> {
    let mut series = Vec::new();
    for &h in heights_m {
        let at_height = || results.iter().filter(move |r| r.com_height_m == h);
        series.push((
            format!("CoM {h:.3} m"),
            closed_curve(at_height().map(|r| (r.heading_deg, r.tipover_deg))),
        ));
        series.push((
            format!("predicted, CoM {h:.3} m"),
            closed_curve(at_height().map(|r| (r.heading_deg, r.analytic_tipover_deg))),
        ));
        // Where a snap could carry the rover over, the prediction is an interval: its lower
        // end, the snap, or the end where there is none.
        if at_height().any(|r| r.analytic_snap_tipover_deg.is_some()) {
            let lower = at_height().map(|r| {
                let end = r.analytic_tipover_deg;
                (r.heading_deg, r.analytic_snap_tipover_deg.or(end))
            });
            series.push((format!("predicted snap, CoM {h:.3} m"), closed_curve(lower)));
        }
    }
    let largest = results
        .iter()
        .filter_map(|r| r.tipover_deg)
        .fold(0.0, f64::max);
    let top = (largest / 10.0).ceil().max(1.0) as usize * 10;
    for r in (10..=top).step_by(10) {
        series.push((format!("{r}°"), ring(r as f64)));
    }
    if let Some(m) = margin_deg {
        series.push((format!("requirement {m}°"), ring(m)));
    }
    let chart = LineChart {
        title: "Tip-over slope against heading (polar: radius = slope)".into(),
        x_label: "θ_tip cos ψ [deg] (ψ = 0: downhill ahead)".into(),
        y_label: "θ_tip sin ψ [deg] (ψ = 90°: downhill left)".into(),
        series,
    };
    chart.write_png(&dir.join("polar.png"), SIZE.0, SIZE.1)?;
    chart.write_svg(&dir.join("polar.svg"), SIZE.0, SIZE.1)?;
    Ok(())
}

/// The polar points of the `(heading, angle)` pairs that have an angle, closed on the first.
fn closed_curve(angles: impl Iterator<Item = (f64, Option<f64>)>) -> Vec<(f64, f64)> {
    let mut pts: Vec<(f64, f64)> = angles
        .filter_map(|(psi, angle)| angle.map(|a| polar_point(psi, a)))
        .collect();
    if let Some(&first) = pts.first() {
        pts.push(first);
    }
    pts
}

fn polar_point(heading_deg: f64, angle_deg: f64) -> (f64, f64) {
    let psi = rad_from_deg(heading_deg);
    (angle_deg * psi.cos(), angle_deg * psi.sin())
}

fn ring(radius_deg: f64) -> Vec<(f64, f64)> {
    (0..RING_POINTS)
        .map(|k| polar_point(360.0 * k as f64 / (RING_POINTS - 1) as f64, radius_deg))
        .collect()
}

/// Writes `history_attitude.{png,svg}` (slope, pitch and rotation against time) and
/// `history_loads.{png,svg}` (each wheel's normal load against time) into `dir`.
pub fn history(
    dir: &Path,
    rows: &[HistoryRow],
    wheels: &[String],
    heading_deg: f64,
    slope_deg: f64,
) -> Result<(), StabilityError> {
    let angle = |f: &dyn Fn(&HistoryRow) -> f64| -> Vec<(f64, f64)> {
        rows.iter().map(|r| (r.t_s, deg_from_rad(f(r)))).collect()
    };
    let attitude = LineChart {
        title: format!("Heading {heading_deg}°, slope {slope_deg:.2}°: attitude"),
        x_label: "t [s]".into(),
        y_label: "angle [deg]".into(),
        series: vec![
            ("slope".into(), angle(&|r| r.slope_rad)),
            (
                "chassis pitch (nose down +)".into(),
                angle(&|r| r.pitch_rad),
            ),
            ("chassis rotation".into(), angle(&|r| r.rotation_rad)),
        ],
    };
    attitude.write_png(&dir.join("history_attitude.png"), SIZE.0, SIZE.1)?;
    attitude.write_svg(&dir.join("history_attitude.svg"), SIZE.0, SIZE.1)?;
    let loads = LineChart {
        title: format!("Heading {heading_deg}°, slope {slope_deg:.2}°: wheel normal loads"),
        x_label: "t [s]".into(),
        y_label: "normal force [N]".into(),
        series: wheels
            .iter()
            .enumerate()
            .map(|(k, w)| {
                (
                    w.clone(),
                    rows.iter().map(|r| (r.t_s, r.loads_n[k])).collect(),
                )
            })
            .collect(),
    };
    loads.write_png(&dir.join("history_loads.png"), SIZE.0, SIZE.1)?;
    loads.write_svg(&dir.join("history_loads.svg"), SIZE.0, SIZE.1)?;
    Ok(())
}

/// The history as `history.csv`: t, slope, pitch, rotation [deg] and each wheel's load [N].
pub fn history_csv(
    dir: &Path,
    rows: &[HistoryRow],
    wheels: &[String],
) -> Result<(), StabilityError> {
    let mut out = csv::Writer::from_writer(Vec::new());
    let mut header = vec![
        "t_s".to_string(),
        "slope_deg".into(),
        "pitch_deg".into(),
        "rotation_deg".into(),
    ];
    header.extend(wheels.iter().map(|w| crate::watch::load_column(w)));
    // Writing to memory cannot fail.
    let _ = out.write_record(&header);
    for r in rows {
        let mut rec = vec![
            r.t_s.to_string(),
            deg_from_rad(r.slope_rad).to_string(),
            deg_from_rad(r.pitch_rad).to_string(),
            deg_from_rad(r.rotation_rad).to_string(),
        ];
        rec.extend(r.loads_n.iter().map(|l| l.to_string()));
        let _ = out.write_record(&rec);
    }
    let bytes = out.into_inner().unwrap_or_default();
    roverdyn_io::write_bytes_atomic(&dir.join("history.csv"), &bytes)?;
    Ok(())
}
