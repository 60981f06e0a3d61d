//! The section's environment is built once: every wheel touches the same terrain and obstacle
//! surfaces (one `Arc`, not a copy of an elevation map per wheel).

mod common;

use common::*;
use nalgebra::Vector3;
use roverdyn_contact::{ContactSection, Environment, build_wheel_contacts};
use std::path::PathBuf;
use std::sync::Arc;

/// A 5 × 5 ASCII-grid ramp in a fresh folder.
fn ramp_dir(tag: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("roverdyn-env-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut text = String::from("ncols 5\nnrows 5\nxllcenter -2\nyllcenter -2\ncellsize 1\n");
    for j in (0..5).rev() {
        let row: Vec<String> = (0..5)
            .map(|i| format!("{}", 0.01 * (i + j) as f64))
            .collect();
        text += &(row.join(" ") + "\n");
    }
    std::fs::write(dir.join("ramp.asc"), text).unwrap();
    dir
}

/// Two rigid wheels on one body, a DEM terrain and a rock.
const SECTION: &str = r#"
[terrain]
kind = "dem"
format = "ascii_grid"
path = "ramp.asc"

[[wheels]]
name = "left"
body = "ball"
radius_m = 0.2
width_m = 0.1
model = "rigid"
normal_stiffness_n_per_m = 1e5
tangential_stiffness_n_per_m = 1e5
friction_coefficient = 0.8

[[wheels]]
name = "right"
body = "ball"
radius_m = 0.2
width_m = 0.1
center_m = [0.0, 0.5, 0.0]
model = "rigid"
normal_stiffness_n_per_m = 1e5
tangential_stiffness_n_per_m = 1e5
friction_coefficient = 0.8

[[obstacles]]
name = "rock"
shape = { kind = "sphere", radius_m = 0.1 }
position_m = [1.0, 0.0, 0.0]
friction_coefficient = 0.6
"#;

#[test]
fn wheels_share_one_terrain_and_one_obstacle_surface() {
    let dir = ramp_dir("share");
    let model = ball(10.0, 0.2, Vector3::new(0.0, 0.0, -G));
    let section: ContactSection = toml::from_str(SECTION).unwrap();
    let wheels = build_wheel_contacts(&model, &section, &dir).unwrap();
    assert_eq!(wheels.len(), 2);
    for label in ["terrain", "rock"] {
        let a = wheels[0].surface(label).unwrap();
        let b = wheels[1].surface(label).unwrap();
        assert!(Arc::ptr_eq(a, b), "{label} is copied per wheel");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn an_environment_is_read_once_and_outlives_its_file() {
    let dir = ramp_dir("once");
    let model = ball(10.0, 0.2, Vector3::new(0.0, 0.0, -G));
    let section: ContactSection = toml::from_str(SECTION).unwrap();
    let env = Environment::build(&section, &dir).unwrap();
    // With the file gone, building the wheels again can only succeed from the built surfaces.
    std::fs::remove_dir_all(&dir).unwrap();
    let q0 = free_state(&model, [0.0, 0.0, 0.3], [0.0; 3], [0.0; 3]).q;
    for _run in 0..2 {
        let comps = roverdyn_contact::build_components_at(&model, &section, &env, &q0).unwrap();
        assert_eq!(comps.len(), 2);
    }
    assert!(build_wheel_contacts(&model, &section, &dir).is_err());
}
