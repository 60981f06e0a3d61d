//! The MuJoCo peer's rover as a roverdyn scenario (`examples/peer/type_e_like_flat.toml`):
//! driven by its six velocity servos across flat rigid ground, it carries the static loads of
//! its layout and rolls at the servos' speed.

use std::path::Path;
use std::process::Command;

#[test]
fn the_peer_rover_carries_its_static_loads_and_rolls_at_the_servo_speed() {
    let repo = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let out = std::env::temp_dir().join(format!("roverdyn-peer-{}", std::process::id()));
    let o = Command::new(env!("CARGO_BIN_EXE_roverdyn"))
        .args(["run"])
        .arg(repo.join("examples/peer/type_e_like_flat.toml"))
        .arg("--out")
        .arg(&out)
        .arg("--quiet")
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let mut r = csv::Reader::from_path(out.join("timeseries.csv")).unwrap();
    let header: Vec<String> = r.headers().unwrap().iter().map(String::from).collect();
    let last: Vec<f64> = r
        .records()
        .last()
        .unwrap()
        .unwrap()
        .iter()
        .map(|v| v.parse().unwrap())
        .collect();
    let get = |name: &str| last[header.iter().position(|h| h == name).unwrap()];
    // The layout (type_e_like_layout.json) puts 300 kg with its CoM over the middle of a
    // symmetric six-wheel stance, and its README gives 490.5 N per wheel: M g / 6.
    let w = 300.0 * 9.81 / 6.0;
    // Steady rolling on rigid ground: no rolling resistance, so no drive torque moves load
    // between the axles, and the bogies balance each pair; what remains is round-off and the
    // last ripple of the contact springs (far below 1e-6 of the load by 60 s).
    for wheel in ["fl", "ml", "fr", "mr", "rl", "rr"] {
        let fz = get(&format!("wheel_{wheel}_contact.terrain.normal_force_n"));
        assert!((fz - w).abs() < 1e-6 * w, "wheel {wheel}: {fz} N vs {w} N");
        // The servo holds its setpoint exactly when no load torque opposes it.
        let spin = get(&format!("spin_{wheel}.v"));
        assert!((spin - 0.351).abs() < 1e-9, "wheel {wheel}: {spin} rad/s");
    }
    // Rolling without slip at r ω = 0.1425 × 0.351 = 0.0500175 m/s; the sinkage is W / kn.
    let vx = get("float.vx");
    assert!((vx - 0.1425 * 0.351).abs() < 1e-9, "{vx} m/s");
    let z = get("float.pz");
    assert!((z + w / 4.9e5).abs() < 1e-9, "sinkage {z} m");
    std::fs::remove_dir_all(&out).unwrap();
}
