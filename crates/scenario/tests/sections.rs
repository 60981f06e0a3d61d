//! The `[contact]` and `[drivetrain]` sections inside scenario files: errors carry the file and
//! the full field path, and good sections build their components.

use std::path::Path;

fn example(name: &str) -> (std::path::PathBuf, String) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../examples")
        .join(name);
    let text = std::fs::read_to_string(&path).unwrap();
    (path, text)
}

fn error_of(file: &Path, text: &str) -> String {
    match roverdyn_scenario::parse_spec(file, text).and_then(|s| s.build()) {
        Ok(_) => panic!("the scenario should have been rejected"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn sections_build_their_components() {
    for (name, count) in [
        ("ball_rolling_down_slope.toml", 1),
        ("block_on_tilting_ground.toml", 1),
        ("dc_motor_pendulum.toml", 1),
        ("simple_pendulum.toml", 0),
    ] {
        let (path, text) = example(name);
        let scenario = roverdyn_scenario::parse_spec(&path, &text)
            .unwrap()
            .build()
            .unwrap();
        let components = scenario.components().unwrap();
        assert_eq!(components.len(), count, "{name}");
    }
}

#[test]
fn contact_errors_name_the_section_field() {
    let (path, text) = example("ball_rolling_down_slope.toml");
    let e = error_of(&path, &text.replace("radius_m = 0.2", "radius_m = -0.1"));
    assert!(
        e.contains("ball_rolling_down_slope.toml")
            && e.contains("contact.wheels[0].radius_m")
            && e.contains("-0.1"),
        "{e}"
    );
    let e = error_of(&path, &text.replace("body = \"ball\"", "body = \"wheel\""));
    assert!(e.contains("contact.wheels[0].body"), "{e}");
    let e = error_of(
        &path,
        &text.replace("friction_coefficient = 0.8", "friction_coeff = 0.8"),
    );
    assert!(e.contains("friction_coeff"), "{e}");
}

#[test]
fn body_contact_errors_name_the_section_field() {
    let (path, text) = example("block_on_tilting_ground.toml");
    // A body contact may not reuse a wheel's or another body contact's name.
    let twice = format!(
        "{text}\n[[contact.bodies]]\nname = \"block_contact\"\nbody = \"block\"\n\
         shape = {{ kind = \"sphere\", radius_m = 0.1 }}\nnormal_stiffness_n_per_m = 1e5\n\
         tangential_stiffness_n_per_m = 1e5\nfriction_coefficient = 0.5\n"
    );
    let e = error_of(&path, &twice);
    assert!(e.contains("contact.bodies[1].name"), "{e}");
    let e = error_of(
        &path,
        &text.replace("half_extents_m = [0.3,", "half_extents_m = [0.0,"),
    );
    assert!(
        e.contains("contact.bodies[0].shape.half_extents_m[0]"),
        "{e}"
    );
    let e = error_of(
        &path,
        &text.replace("points_per_edge = 2 }", "corners = 2 }"),
    );
    assert!(e.contains("corners"), "{e}");
    // Without a terrain or obstacles there is nothing to touch.
    let bare = text.replace("[contact.terrain]\nkind = \"plane\"\nheight_m = 0.0\n", "");
    let e = error_of(&path, &bare);
    assert!(e.contains("contact.terrain"), "{e}");
}

#[test]
fn a_box_shape_becomes_its_corner_points_and_the_schedule_its_tilt() {
    let (path, text) = example("block_on_tilting_ground.toml");
    let scenario = roverdyn_scenario::parse_spec(&path, &text)
        .unwrap()
        .build()
        .unwrap();
    let components = scenario.components().unwrap();
    let names = components[0].signal_names();
    // 8 corners: three totals, eight per-point loads, the stored energy.
    assert_eq!(names.len(), 3 + 8 + 1, "{names:?}");
    assert_eq!(names[0], "terrain.normal_force_n");
    let s = scenario.model.gravity_schedule().expect("a schedule");
    assert!((s.slope_at(3.5) - 26f64.to_radians()).abs() < 1e-12);
}

#[test]
fn a_body_contact_spring_too_stiff_for_the_step_is_warned_about() {
    // 1e9 N/m on 20 kg: h·√(k/m) = 1e-3 · 7071 = 7.1, beyond RK4's 2.83.
    let (path, text) = example("block_on_tilting_ground.toml");
    let stiff = text.replace(
        "normal_stiffness_n_per_m = 1e5",
        "normal_stiffness_n_per_m = 1e9",
    );
    let scenario = roverdyn_scenario::parse_spec(&path, &stiff)
        .unwrap()
        .build()
        .unwrap();
    let w = roverdyn_scenario::stability::contact_step_warnings(&scenario.spec, &scenario.model);
    assert_eq!(w.len(), 1, "{w:?}");
    assert!(
        w[0].starts_with("contact.bodies[0].normal_stiffness_n_per_m"),
        "{w:?}"
    );
    let (path, text) = example("block_on_tilting_ground.toml");
    let fine = roverdyn_scenario::parse_spec(&path, &text)
        .unwrap()
        .build()
        .unwrap();
    assert!(
        roverdyn_scenario::stability::contact_step_warnings(&fine.spec, &fine.model).is_empty()
    );
}

#[test]
fn a_motor_winding_too_fast_for_the_step_is_warned_about() {
    // The example's winding: R = 0.299 Ω, L = 0.082 mH, so λ = −R/L and RK4 is stable on it
    // for h < 2.7853 L/R = 0.764 ms (the file's 0.1 ms is well inside).
    let (path, text) = example("dc_motor_pendulum.toml");
    let build = |sets: &[&str]| {
        let overrides: Vec<_> = sets
            .iter()
            .map(|s| roverdyn_scenario::Override::parse(s).unwrap())
            .collect();
        roverdyn_scenario::parse_spec_with(&path, &text, &overrides)
            .unwrap()
            .build()
            .unwrap()
    };
    let bound_s = 2.785_293_563_405_282 * 0.082e-3 / 0.299;
    assert!(build(&[]).warnings().is_empty());
    let coarse = build(&["simulation.dt_s=1e-3"]).warnings();
    assert_eq!(coarse.len(), 1, "{coarse:?}");
    assert!(coarse[0].starts_with("component `"), "{coarse:?}");
    assert!(
        coarse[0].contains(&format!("below {bound_s:.3e} s")),
        "{coarse:?}"
    );
    // Just inside and just outside the bound: the warning's edge is the stability edge.
    let at = |share: f64| {
        let dt = share * bound_s;
        let (step, sample) = (
            format!("simulation.dt_s={dt}"),
            format!("output.sample_interval_s={dt}"),
        );
        build(&[&step, &sample]).warnings()
    };
    assert!(at(0.999).is_empty());
    assert_eq!(at(1.001).len(), 1);
    // The exponential method takes the winding exactly.
    let exact = build(&["simulation.dt_s=1e-3", "simulation.integrator=\"etdrk4\""]);
    assert!(exact.warnings().is_empty());
}

#[test]
fn drivetrain_errors_name_the_section_field() {
    let (path, text) = example("dc_motor_pendulum.toml");
    let e = error_of(
        &path,
        &text.replace("joint = \"hinge\"", "joint = \"elbow\""),
    );
    assert!(
        e.contains("dc_motor_pendulum.toml") && e.contains("drivetrain.connect[0].joint"),
        "{e}"
    );
}

/// The contact environment is built once, when the scenario is: a run's components come from
/// the built surfaces, so an elevation map is read once however many runs are started (here
/// the file is gone before the first run).
#[test]
fn an_elevation_map_is_read_once_per_scenario() {
    let dir = std::env::temp_dir().join(format!("roverdyn-scenario-dem-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut grid = String::from("ncols 5\nnrows 5\nxllcenter -4\nyllcenter -4\ncellsize 2\n");
    for _ in 0..5 {
        grid += "0 0 0 0 0\n";
    }
    std::fs::write(dir.join("flat.asc"), grid).unwrap();
    let (_, text) = example("ball_rolling_down_slope.toml");
    let text = text.replace(
        "kind = \"inclined_plane\"\nslope_deg = 20.0\ndownhill_azimuth_deg = 0.0\n",
        "kind = \"dem\"\nformat = \"ascii_grid\"\npath = \"flat.asc\"\n",
    );
    assert!(
        text.contains("flat.asc"),
        "the example's terrain block changed"
    );
    let file = dir.join("dem.toml");
    let scenario = roverdyn_scenario::parse_spec(&file, &text)
        .unwrap()
        .build()
        .unwrap();
    std::fs::remove_dir_all(&dir).unwrap();
    for _run in 0..2 {
        assert_eq!(scenario.components().unwrap().len(), 1);
    }
}

/// A rock field without `ground_height_m` stands on the scenario's own elevation map, read
/// relative to the scenario file like the terrain itself (the heights by hand are in
/// `crates/contact/tests/rock_field_ground.rs`; this checks the loader's wiring).
#[test]
fn a_rock_field_stands_on_the_scenario_s_elevation_map() {
    let (path, text) = example("traverse_dem.toml");
    let field = "\n[[contact.rock_fields]]\nregion_m = [[5.0, -2.0], [15.0, 2.0]]\n\
                 rock_abundance = 0.1\ndiameter_min_m = 0.1\ndiameter_max_m = 0.3\nseed = 3\n\
                 friction_coefficient = 0.6\n";
    let scenario = roverdyn_scenario::parse_spec(&path, &(text + field))
        .unwrap()
        .build()
        .unwrap();
    let terrain = scenario.contact_environment.terrain.as_ref().unwrap();
    let rocks: Vec<_> = scenario
        .spec
        .contact
        .obstacles
        .iter()
        .filter(|o| {
            o.name
                .as_deref()
                .is_some_and(|n| n.starts_with("rock_field0_"))
        })
        .collect();
    assert!(rocks.len() > 5, "{}", rocks.len());
    let mut relief = (f64::INFINITY, f64::NEG_INFINITY);
    for o in rocks {
        let [x, y, z] = o.position_m;
        // The default height fraction 0.5 puts the sphere's centre on the ground.
        let h = terrain.terrain_height_m(x, y).unwrap();
        assert!((z - h).abs() < 1e-12, "({x}, {y}): centre {z}, ground {h}");
        relief = (relief.0.min(h), relief.1.max(h));
    }
    // The map is not flat there, so a fixed ground height would have failed the check.
    assert!(relief.1 - relief.0 > 0.05, "{relief:?}");
}
