//! Templates (`[templates.KIND.NAME]`, `template = "NAME"` in an entry) give the same validated
//! spec as the long form, and their errors name the entry that is wrong and the template its
//! value came from (issue 9, item 6).

use roverdyn_scenario::{Inherited, ScenarioError, ScenarioSpec, parse_spec};
use std::path::{Path, PathBuf};

const FILE: &str = "test.toml";

fn repo_file(relative: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(relative)
}

fn read(relative: &str) -> String {
    std::fs::read_to_string(repo_file(relative)).unwrap()
}

/// The templated four-wheeled rover.
fn rover() -> String {
    read("../../examples/rover_on_sand.toml")
}

/// `rover()` with `from` replaced by `to` once.
fn rover_with(from: &str, to: &str) -> String {
    let text = rover();
    assert!(text.contains(from), "{from:?} not in the rover example");
    text.replacen(from, to, 1)
}

/// Parses, validates and builds `text`, expecting an error.
fn error_of(text: &str) -> ScenarioError {
    match parse_spec(FILE, text).and_then(ScenarioSpec::build) {
        Ok(_) => panic!("accepted:\n{text}"),
        Err(e) => e,
    }
}

fn assert_error(e: &ScenarioError, path: &str, reason_contains: &[&str]) {
    assert_eq!(e.path, path, "{e}");
    for part in reason_contains {
        assert!(
            e.reason.contains(part),
            "reason {:?} lacks {part:?}",
            e.reason
        );
    }
}

/// The spec without its record of inherited fields, which only error messages read. Debug
/// prints every field, and every float in its shortest round-trip form, so equal strings mean
/// equal specs.
fn without_origins(mut spec: ScenarioSpec) -> String {
    spec.inherited = Inherited::default();
    format!("{spec:?}")
}

#[test]
fn the_templated_rover_examples_equal_their_long_form() {
    for name in ["rover_on_sand", "rover_on_sandy_slope"] {
        let templated = read(&format!("../../examples/{name}.toml"));
        let long = read(&format!("tests/data/{name}_long_form.toml"));
        assert!(templated.contains("[templates.") && !long.contains("[templates."));
        let a = parse_spec(FILE, &templated).unwrap_or_else(|e| panic!("{e}"));
        let b = parse_spec(FILE, &long).unwrap_or_else(|e| panic!("{e}"));
        assert!(!a.inherited.is_empty() && b.inherited.is_empty());
        assert_eq!(without_origins(a), without_origins(b), "{name}");
    }
}

#[test]
fn inherited_fields_remember_their_template() {
    let spec = parse_spec(FILE, &rover()).unwrap();
    let origin = spec.inherited.origin("contact.wheels[2].radius_m").unwrap();
    assert_eq!(origin.template, "sand_wheel");
    assert_eq!(origin.path, "templates.wheel.sand_wheel.radius_m");
    // An entry's own key is not inherited, nor is anything in an entry without a template.
    assert!(spec.inherited.origin("contact.wheels[2].body").is_none());
    assert!(spec.inherited.origin("bodies[0].mass_kg").is_none());
    // A path inside an inherited table has the table's origin.
    let schedule = spec
        .inherited
        .origin("drivetrain.drive[1].speed_schedule.time_s")
        .unwrap();
    assert_eq!(schedule.path, "templates.drive.wheel_drive.speed_schedule");
}

#[test]
fn an_entry_overrides_its_template_key_by_key() {
    let text = rover_with(
        "template = \"wheel_disc\"\nname = \"wheel_rl\"\n",
        "template = \"wheel_disc\"\nname = \"wheel_rl\"\nmass_kg = 2.5\n",
    );
    let spec = parse_spec(FILE, &text).unwrap();
    let mass = |name: &str| {
        let body = spec.bodies.iter().find(|b| b.name == name).unwrap();
        body.inertia.mass()
    };
    assert_eq!(mass("wheel_rl"), 2.5);
    assert_eq!(mass("wheel_fl"), 1.0);
    assert!(spec.inherited.origin("bodies[3].mass_kg").is_none());
    assert!(spec.inherited.origin("bodies[3].inertia_kg_m2").is_some());
}

#[test]
fn a_table_value_is_replaced_whole_not_merged() {
    // The entry's schedule has no `rad_per_s`: merged with the template's it would run, whole it
    // must be rejected for the missing key.
    let text = rover_with(
        "template = \"wheel_drive\"\nname = \"drive_fr\"\n",
        "template = \"wheel_drive\"\nname = \"drive_fr\"\nspeed_schedule = { time_s = [0.0, 1.0] }\n",
    );
    let e = error_of(&text);
    assert!(e.path.starts_with("drivetrain.drive[1]"), "{e}");
    assert!(e.reason.contains("rad_per_s"), "{e}");
}

#[test]
fn a_template_may_name_another_and_the_nearer_key_wins() {
    let text = rover_with(
        "[templates.wheel.sand_wheel]",
        "[templates.wheel.wide]\ntemplate = \"sand_wheel\"\nwidth_m = 0.2\n\n[templates.wheel.sand_wheel]",
    )
    .replacen(
        "template = \"sand_wheel\"\nbody = \"wheel_rr\"",
        "template = \"wide\"\nbody = \"wheel_rr\"",
        1,
    );
    let spec = parse_spec(FILE, &text).unwrap();
    let wheel = &spec.contact.wheels[3];
    assert_eq!((wheel.width_m, wheel.radius_m), (0.2, 0.15));
    assert_eq!(spec.contact.wheels[2].width_m, 0.1);
    let origin = |key: &str| spec.inherited.origin(key).unwrap().template.clone();
    assert_eq!(origin("contact.wheels[3].width_m"), "wide");
    assert_eq!(origin("contact.wheels[3].radius_m"), "sand_wheel");
}

#[test]
fn templates_that_name_each_other_in_a_cycle_are_rejected() {
    let text = rover_with(
        "[templates.wheel.sand_wheel]\n",
        "[templates.wheel.a]\ntemplate = \"b\"\n\n[templates.wheel.b]\ntemplate = \"a\"\n\n\
         [templates.wheel.sand_wheel]\n",
    );
    let e = error_of(&text);
    assert_error(&e, "templates.wheel.b.template", &["cycle: a → b → a"]);
    assert!(e.location.is_some(), "{e}");
    let e = error_of(&rover_with(
        "[templates.wheel.sand_wheel]\n",
        "[templates.wheel.sand_wheel]\ntemplate = \"sand_wheel\"\n",
    ));
    assert_error(
        &e,
        "templates.wheel.sand_wheel.template",
        &["cycle: sand_wheel → sand_wheel"],
    );
}

#[test]
fn an_unknown_template_name_is_an_error_at_the_entry() {
    let e = error_of(&rover_with(
        "template = \"sand_wheel\"\nbody = \"wheel_rl\"",
        "template = \"sand_wheeel\"\nbody = \"wheel_rl\"",
    ));
    assert_error(
        &e,
        "contact.wheels[2].template",
        &[
            "no template `sand_wheeel` in [templates.wheel]",
            "`sand_wheel`",
        ],
    );
    let e = error_of(&rover_with(
        "[templates.wheel.sand_wheel]\n",
        "[templates.wheel.sand_wheel]\ntemplate = \"base\"\n",
    ));
    assert_error(
        &e,
        "templates.wheel.sand_wheel.template",
        &["no template `base`"],
    );
    let e = error_of(&rover_with("template = \"axle\"", "template = 3"));
    assert_error(
        &e,
        "joints[1].template",
        &["must be the name of a template"],
    );
}

#[test]
fn a_bad_inherited_value_is_reported_at_the_entry_and_names_its_template() {
    // Checked by the contact section when the model is built.
    let text = rover_with(
        "[templates.wheel.sand_wheel]",
        "[templates.wheel.rim]\ntemplate = \"sand_wheel\"\nradius_m = -0.15\n\n[templates.wheel.sand_wheel]",
    )
    .replacen(
        "template = \"sand_wheel\"\nbody = \"wheel_rl\"",
        "template = \"rim\"\nbody = \"wheel_rl\"",
        1,
    );
    let e = error_of(&text);
    assert_error(
        &e,
        "contact.wheels[2].radius_m",
        &[
            "must be > 0, got -0.15",
            "inherited from template `rim`, templates.wheel.rim.radius_m",
        ],
    );
    // Checked while validating the raw file.
    let e = error_of(&rover_with("mass_kg = 1.0", "mass_kg = nan"));
    assert_error(
        &e,
        "bodies[1].mass_kg",
        &["finite", "template `wheel_disc`"],
    );
    // Checked by the model builder.
    let e = error_of(&rover_with("mass_kg = 1.0", "mass_kg = -1.0"));
    assert_error(
        &e,
        "bodies[1].mass_kg",
        &["must be >= 0", "template `wheel_disc`"],
    );
    // The same value written in the entry itself mentions no template.
    let e = error_of(&rover_with(
        "template = \"wheel_disc\"\nname = \"wheel_fl\"\n",
        "template = \"wheel_disc\"\nname = \"wheel_fl\"\nmass_kg = -1.0\n",
    ));
    assert_error(&e, "bodies[1].mass_kg", &["must be >= 0"]);
    assert!(!e.reason.contains("template"), "{e}");
}

#[test]
fn a_bad_key_in_a_template_is_reported_at_the_template() {
    let text = rover_with("width_m = 0.1\n", "width_m = 0.1\ncolour = \"red\"\n");
    let e = error_of(&text);
    assert_error(
        &e,
        "templates.wheel.sand_wheel.colour",
        &["unknown key `colour`"],
    );
    let line = text.lines().position(|l| l.starts_with("colour")).unwrap() + 1;
    assert_eq!(e.location, Some((line, 1)), "{e}");
    let e = error_of(&rover_with("mass_kg = 1.0", "mass_kg = \"light\""));
    assert_error(&e, "templates.body.wheel_disc.mass_kg", &["invalid type"]);
}

#[test]
fn unknown_kinds_and_unused_templates_are_errors() {
    let e = error_of(&rover_with(
        "[templates.wheel.sand_wheel]",
        "[templates.wheels.sand_wheel]",
    ));
    assert_error(
        &e,
        "templates.wheels",
        &["unknown template kind `wheels`", "`wheel`"],
    );
    let e = error_of(&rover_with(
        "[templates.wheel.sand_wheel]",
        "[templates.wheel.spare]\nradius_m = 0.2\n\n[templates.wheel.sand_wheel]",
    ));
    assert_error(
        &e,
        "templates.wheel.spare",
        &["no [[contact.wheels]] entry uses this template"],
    );
    let e = error_of(&rover_with(
        "[templates.wheel.sand_wheel]",
        "[templates.wheel.odd]\n[templates.wheel.odd.x]\ny = 1\n\n[templates.wheel.sand_wheel]",
    ));
    assert_error(&e, "templates.wheel.odd", &["no [[contact.wheels]] entry"]);
    let e = error_of(&rover_with(
        "[templates.body.wheel_disc]\n",
        "[templates.body]\ntiny = 1\n\n[templates.body.wheel_disc]\n",
    ));
    assert_error(&e, "templates.body.tiny", &["must be a table of keys"]);
}

#[test]
fn tables_without_a_template_kind_keep_rejecting_the_key() {
    let text = rover_with("[simulation]\n", "[simulation]\ntemplate = \"short\"\n");
    let e = error_of(&text);
    assert_error(&e, "simulation.template", &["unknown key `template`"]);
}

/// The kinds no example uses yet (loops, obstacles, steering actuators) expand into their own
/// arrays exactly as the rover's do: parsed only, so the extra entries need not make a runnable
/// vehicle.
#[test]
fn loops_obstacles_and_steering_take_templates_too() {
    let long_extra = r#"
[[loops]]
name = "tie_front"
type = "ball"
body_a = "wheel_fl"
body_b = "wheel_fr"
xyz_a_m = [0, -0.1, 0]

[[loops]]
name = "tie_rear"
type = "ball"
body_a = "wheel_rl"
body_b = "wheel_rr"
xyz_a_m = [0, 0.1, 0]

[[contact.obstacles]]
shape = { kind = "sphere", radius_m = 0.1 }
position_m = [1.0, 0.0, 0.0]
friction_coefficient = 0.6

[[contact.obstacles]]
shape = { kind = "sphere", radius_m = 0.1 }
position_m = [2.0, 0.5, 0.0]
friction_coefficient = 0.6

[[drivetrain.steer]]
name = "steer_a"
joint = "axle_fl"
motor = "maxon-re40-148867"
gearbox = "wheel-gearhead-156"
angle_deg = 10.0
kp_v_per_rad = 200.0
ki_v_per_rad_s = 0.0
kd_v_s_per_rad = 5.0
derivative_filter_s = 0.005

[[drivetrain.steer]]
name = "steer_b"
joint = "axle_fr"
motor = "maxon-re40-148867"
gearbox = "wheel-gearhead-156"
angle_deg = -10.0
kp_v_per_rad = 200.0
ki_v_per_rad_s = 0.0
kd_v_s_per_rad = 5.0
derivative_filter_s = 0.005
"#;
    let templated_extra = r#"
[templates.loop.tie]
type = "ball"
xyz_a_m = [0, -0.1, 0]

[templates.obstacle.rock]
shape = { kind = "sphere", radius_m = 0.1 }
friction_coefficient = 0.6

[templates.steer.corner]
motor = "maxon-re40-148867"
gearbox = "wheel-gearhead-156"
angle_deg = 10.0
kp_v_per_rad = 200.0
ki_v_per_rad_s = 0.0
kd_v_s_per_rad = 5.0
derivative_filter_s = 0.005

[[loops]]
template = "tie"
name = "tie_front"
body_a = "wheel_fl"
body_b = "wheel_fr"

[[loops]]
template = "tie"
name = "tie_rear"
body_a = "wheel_rl"
body_b = "wheel_rr"
xyz_a_m = [0, 0.1, 0]

[[contact.obstacles]]
template = "rock"
position_m = [1.0, 0.0, 0.0]

[[contact.obstacles]]
template = "rock"
position_m = [2.0, 0.5, 0.0]

[[drivetrain.steer]]
template = "corner"
name = "steer_a"
joint = "axle_fl"

[[drivetrain.steer]]
template = "corner"
name = "steer_b"
joint = "axle_fr"
angle_deg = -10.0
"#;
    let long = read("tests/data/rover_on_sand_long_form.toml") + long_extra;
    let templated = rover() + templated_extra;
    let a = parse_spec(FILE, &templated).unwrap_or_else(|e| panic!("{e}"));
    let b = parse_spec(FILE, &long).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!((a.loops.len(), a.contact.obstacles.len()), (2, 2));
    assert_eq!(without_origins(a), without_origins(b));
}
