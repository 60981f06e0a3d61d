//! `roverdyn run` prints the navigation report of `examples/rover_navigation.toml`: every
//! waypoint reached, in order (the locomotion crate's tests check the physics of it).

use std::path::Path;
use std::process::Command;

#[test]
fn run_reports_every_waypoint_of_the_navigation_example() {
    let repo = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let out = std::env::temp_dir().join(format!("roverdyn-nav-{}", std::process::id()));
    let o = Command::new(env!("CARGO_BIN_EXE_roverdyn"))
        .arg("run")
        .arg(repo.join("examples/rover_navigation.toml"))
        .arg("--out")
        .arg(&out)
        .arg("--quiet")
        .output()
        .unwrap();
    std::fs::remove_dir_all(&out).unwrap();
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let lines: Vec<&str> = stdout
        .lines()
        .filter(|l| l.starts_with("locomotion: waypoint"))
        .collect();
    assert_eq!(lines.len(), 4, "{stdout}");
    for (k, line) in lines.iter().enumerate() {
        assert!(
            line.starts_with(&format!("locomotion: waypoint {k} reached at t = ")),
            "{line}"
        );
    }
    // The header's "the last at t = 52.3 s", to its digits.
    let last_s: f64 = lines[3]
        .trim_start_matches("locomotion: waypoint 3 reached at t = ")
        .trim_end_matches(" s")
        .parse()
        .unwrap_or_else(|e| panic!("{}: {e}", lines[3]));
    assert!((last_s - 52.3).abs() < 0.05, "{}", lines[3]);
}
