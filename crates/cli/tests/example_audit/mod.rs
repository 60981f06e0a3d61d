//! Every example's run completes, writes the documented summary keys and energy columns, and
//! closes its energy audit: checked on the determinism runs, which simulate every mechanism
//! example anyway.

use crate::common::{read_csv, summary};
use std::path::Path;

/// Checks the run of example `name` in `run`.
pub fn check(name: &str, run: &Path) {
    let summary = summary(run);
    for key in [
        "steps",
        "simulated_time_s",
        "wall_time_s",
        "real_time_factor",
        "final_energy_residual_j",
        "max_loop_violation_m",
    ] {
        assert!(summary.get(key).is_some(), "{name}: summary lacks {key}");
    }
    assert_eq!(summary["status"], "completed", "{name}");
    let (header, rows) = read_csv(&run.join("timeseries.csv"));
    assert_eq!(header[0], "t");
    for col in ["energy.kinetic", "energy.potential", "energy.residual"] {
        assert!(header.iter().any(|h| h == col), "{name}: no column {col}");
    }
    // Conservative examples with at most light damping: the audit residual is integration
    // error, which for their settings (RK4 at 1 ms or DOPRI5 at rtol ≤ 1e-8) is far below
    // 1e-4 of the energy they move.
    let k = header.iter().position(|h| h == "energy.kinetic").unwrap();
    let scale = rows
        .iter()
        .map(|r| r[k].abs() + r[k + 1].abs())
        .fold(0.0, f64::max);
    let residual = summary["max_abs_energy_residual_j"].as_f64().unwrap();
    // The traverse examples are driven and dissipative, not conservative: a rover on
    // Wong-Reece sand for 20 s at RK4 1 ms, whose energy passes from the drives into the
    // soil. Their K + V hardly changes, so the fitting scale is the energy the drives
    // supplied; the audit closes to 0.6 % of it there (it falls about h^2.7: 14.5 J at 1 ms,
    // 2.3 J at 0.5 ms on the DEM), and 1 % is the bound.
    let bound = if name.starts_with("traverse_") {
        let e = header.iter().position(|h| h == "energy.supplied").unwrap();
        1e-2 * rows.last().unwrap()[e]
    } else {
        1e-4 * scale
    };
    assert!(
        residual < bound,
        "{name}: residual {residual} J vs bound {bound} J (energy scale {scale} J)"
    );
}
