//! What a wheel test prints and writes: the table, JSON lines, CSV and plots.

use super::Args;
use anyhow::{Context, anyhow};
use roverdyn_contact::wheel_model::WongReeceSpec;
use roverdyn_plot::{LineChart, write_atomic};
use roverdyn_terramechanics::testbed::TestPoint;
use std::path::Path;

/// One plot of the sweep: file stem, title, y-axis label, and the plotted column.
pub(super) type Chart = (&'static str, &'static str, &'static str, &'static str);

/// The plots of every sweep.
pub(super) const SLIP_CHARTS: [Chart; 3] = [
    (
        "drawbar_pull",
        "Drawbar pull",
        "drawbar pull [N]",
        "drawbar_pull_n",
    ),
    ("torque", "Driving torque", "torque [N·m]", "torque_nm"),
    ("sinkage", "Sinkage", "sinkage [m]", "sinkage_m"),
];

/// The plot of a sweep at a nonzero slip angle.
pub(super) const LATERAL_CHART: Chart = (
    "lateral_force",
    "Lateral force",
    "lateral force [N]",
    "lateral_force_n",
);

pub(super) fn json_line(p: &TestPoint) -> serde_json::Value {
    serde_json::json!({
        "slip": p.slip,
        "sinkage_m": p.sinkage_m,
        "entry_angle_rad": p.entry_angle_rad,
        "drawbar_pull_n": p.drawbar_pull_n,
        "torque_nm": p.torque_nm,
        "thrust_n": p.thrust_n,
        "resistance_n": p.resistance_n,
        "lateral_force_n": p.lateral_force_n,
    })
}

pub(super) fn print_table(args: &Args, spec: &WongReeceSpec, points: &[TestPoint]) {
    let (soil, options) = (&spec.soil, spec);
    println!(
        "wong-reece wheel r = {} m, b = {} m, W = {} N on `{}` ({})",
        args.radius_m, args.width_m, args.load_n, soil.name, soil.citation
    );
    let mut setup = vec![format!("slip angle {} deg", args.slip_angle_deg)];
    if let Some(g) = options.grousers {
        setup.push(format!(
            "grousers h = {} m, lambda = {}",
            g.height_m, g.shear_height_fraction
        ));
    }
    if let Some(s) = options.slip_sinkage {
        setup.push(format!("slip-sinkage n1 = {}, n2 = {}", s.n1, s.n2));
    }
    if options.front_bulldozing {
        setup.push("front bulldozing".into());
    }
    if let Some(rho) = soil.density_kg_per_m3 {
        setup.push(format!("soil density {rho} kg/m3"));
    }
    println!("{}", setup.join("; "));
    println!(
        "{:>8} {:>11} {:>12} {:>14} {:>11} {:>11} {:>13} {:>15}",
        "slip",
        "sinkage_m",
        "entry_deg",
        "drawbar_pull_n",
        "torque_nm",
        "thrust_n",
        "resistance_n",
        "lateral_force_n"
    );
    for p in points {
        println!(
            "{:>8.3} {:>11.5} {:>12.3} {:>14.3} {:>11.4} {:>11.3} {:>13.3} {:>15.3}",
            p.slip,
            p.sinkage_m,
            roverdyn_units::deg_from_rad(p.entry_angle_rad),
            p.drawbar_pull_n,
            p.torque_nm,
            p.thrust_n,
            p.resistance_n,
            p.lateral_force_n
        );
    }
}

/// Writes `wheel_test.csv` (`columns`, the first being the slip) and PNG/SVG plots of the
/// `charts` against slip into `dir`, all atomically.
pub(super) fn write_outputs(
    dir: &Path,
    soil: &str,
    columns: &[&str],
    rows: &[Vec<f64>],
    charts: &[Chart],
) -> anyhow::Result<()> {
    std::fs::create_dir_all(dir).with_context(|| format!("--out {}", dir.display()))?;
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(columns)?;
    for row in rows {
        w.write_record(row.iter().map(|v| v.to_string()))?;
    }
    let bytes = w.into_inner().map_err(|e| anyhow!("csv: {e}"))?;
    write_atomic(&dir.join("wheel_test.csv"), &bytes)?;
    for &(file, title, y, column) in charts {
        let k = columns
            .iter()
            .position(|c| *c == column)
            .ok_or_else(|| anyhow!("no column {column}"))?;
        let chart = LineChart {
            title: format!("{title} against slip ({soil})"),
            x_label: "slip [-]".into(),
            y_label: y.into(),
            series: vec![(
                soil.to_string(),
                rows.iter().map(|r| (r[0], r[k])).collect(),
            )],
        };
        chart.write_png(&dir.join(format!("{file}.png")), 800, 600)?;
        chart.write_svg(&dir.join(format!("{file}.svg")), 800, 600)?;
    }
    Ok(())
}
