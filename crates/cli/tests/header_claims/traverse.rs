//! What each traverse example's header says a run gives ("What to expect"), read from the
//! `traverse.json` that `roverdyn traverse` wrote into the determinism run's folder.

use std::path::Path;

/// One header's claims.
struct Claim {
    waypoint_times_s: [(f64, i32); 2],
    distance_m: f64,
    mean_slip: (f64, i32),
    supplied_energy_j: f64,
    energy_per_metre_j_per_m: f64,
    /// The header's peak load: (wheel, N).
    peak_load_n: (&'static str, f64),
}

/// "both waypoints reached (t = 10.6 s and 20.25 s; the run ends there), 3.65 m driven … at a
/// mean slip of 0.145 …, 2418 J supplied, 662 J/m; the rear wheels carry the most (peak 721 N).
/// … Not stuck."
pub fn traverse_dem(run: &Path) {
    check(
        run,
        &Claim {
            waypoint_times_s: [(10.6, 1), (20.25, 2)],
            distance_m: 3.65,
            mean_slip: (0.145, 3),
            supplied_energy_j: 2418.0,
            energy_per_metre_j_per_m: 662.0,
            peak_load_n: ("wheel_rl_contact", 721.0),
        },
    );
}

/// "both waypoints reached (t = 10.2 s and 20.0 s; the run ends there), 3.67 m driven at a
/// mean slip of 0.13 …, 2260 J supplied …, 615 J/m. The front-left wheel meets a rock: its peak
/// load … is 909 N … Not stuck."
pub fn traverse_rock_field(run: &Path) {
    check(
        run,
        &Claim {
            waypoint_times_s: [(10.2, 1), (20.0, 1)],
            distance_m: 3.67,
            mean_slip: (0.13, 2),
            supplied_energy_j: 2260.0,
            energy_per_metre_j_per_m: 615.0,
            peak_load_n: ("wheel_fl_contact", 909.0),
        },
    );
}

/// `value` printed to `digits` decimals is `shown`: a header's number is asserted to the
/// precision it is written with (the run is deterministic, so this is exact, not a tolerance
/// on noise).
fn shows(value: &serde_json::Value, digits: i32, shown: f64) -> bool {
    let v = value.as_f64().unwrap_or(f64::NAN);
    (v - shown).abs() <= 0.5 * 10f64.powi(-digits) + 1e-12
}

fn check(run: &Path, c: &Claim) {
    let file = run.join("traverse.json");
    let text = std::fs::read_to_string(&file)
        .unwrap_or_else(|e| panic!("{}: {e} (run by `roverdyn traverse`?)", file.display()));
    let r: serde_json::Value = serde_json::from_str(&text).unwrap();
    let name = run.display();
    assert_eq!(r["outcome"], "reached", "{name}: {r}");
    assert!(r["stuck"].is_null(), "{name}: not stuck");
    let waypoints = r["waypoints"].as_array().unwrap();
    assert_eq!(waypoints.len(), 2, "{name}");
    for (w, &(t, digits)) in waypoints.iter().zip(&c.waypoint_times_s) {
        assert_eq!(w["outcome"], "reached", "{name}: {w}");
        assert!(shows(&w["time_s"], digits, t), "{name}: {w} vs {t}");
    }
    assert!(shows(&r["distance_m"], 2, c.distance_m), "{name}: {r}");
    let (slip, digits) = c.mean_slip;
    assert!(shows(&r["mean_slip"], digits, slip), "{name}: {r}");
    assert!(
        shows(&r["supplied_energy_j"], 0, c.supplied_energy_j),
        "{name}: {r}"
    );
    let per_metre = &r["energy_per_metre_j_per_m"];
    assert!(
        shows(per_metre, 0, c.energy_per_metre_j_per_m),
        "{name}: {r}"
    );
    let wheels = r["wheels"].as_array().unwrap();
    let peak = |w: &serde_json::Value| w["peak_load_n"].as_f64().unwrap();
    let heaviest = wheels
        .iter()
        .max_by(|a, b| peak(a).total_cmp(&peak(b)))
        .unwrap();
    // The named wheel carries the peak, to the header's 1 N: traverse_dem's two rear wheels
    // share it (721 N each, from the rover's symmetry, apart by the DEM's asymmetry).
    let (wheel, load) = c.peak_load_n;
    let named = wheels.iter().find(|w| w["wheel"] == wheel).unwrap();
    assert!(shows(&named["peak_load_n"], 0, load), "{name}: {named}");
    assert!(peak(named) >= peak(heaviest) - 0.5, "{name}: {heaviest}");
}
