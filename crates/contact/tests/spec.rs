//! The `[contact]` scenario section: parsing with units in the keys, field-path errors, and a
//! built section that runs (a rigid ball dropped on the plane rests at m g / kn).

mod common;

use common::*;
use nalgebra::Vector3;
use roverdyn_contact::{
    ContactError, ContactSection, Environment, build_components, build_components_at,
};
use roverdyn_sim::{RunStatus, simulate_assembly};
use std::path::Path;

/// How the lead embeds the section in a scenario file: `#[serde(default)] contact: ContactSection`.
#[derive(serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct Scenario {
    #[serde(default)]
    contact: ContactSection,
}

const GOOD: &str = r#"
[contact.terrain]
kind = "plane"
height_m = 0.0

[[contact.wheels]]
body = "ball"
radius_m = 0.2
width_m = 0.1
axle = [0.0, 1.0, 0.0]
model = "rigid"
normal_stiffness_n_per_m = 1e5
normal_damping_n_s_per_m = 1e3
tangential_stiffness_n_per_m = 1e5
tangential_damping_n_s_per_m = 1e3
friction_coefficient = 0.8

[[contact.obstacles]]
name = "rock"
shape = { kind = "sphere", radius_m = 0.1 }
position_m = [3.0, 0.0, 0.0]
friction_coefficient = 0.6

[[contact.soils]]
name = "my-sand"
n = 1.1
kc_n_per_m_n_plus_1 = 990.0
kphi_n_per_m_n_plus_2 = 1528430.0
cohesion_pa = 1040.0
friction_angle_deg = 28.0
shear_modulus_m = 0.025
citation = "test copy of Wong (2008) Table 2.3 dry sand"
"#;

fn parse(text: &str) -> ContactSection {
    toml::from_str::<Scenario>(text).unwrap().contact
}

fn error_of(text: &str) -> String {
    let model = ball(10.0, 0.2, Vector3::new(0.0, 0.0, -G));
    let e: ContactError = parse(text).validate(&model).unwrap_err();
    e.to_string()
}

#[test]
fn a_scenario_without_contact_has_an_empty_section() {
    let c = toml::from_str::<Scenario>("").unwrap().contact;
    assert!(c.wheels.is_empty() && c.terrain.is_none());
}

#[test]
fn good_section_builds_and_runs_to_the_static_deflection() {
    let model = ball(10.0, 0.2, Vector3::new(0.0, 0.0, -G));
    let c = parse(GOOD);
    let comps = build_components(&model, &c, Path::new(".")).unwrap();
    assert_eq!(comps.len(), 1);
    let names = comps[0].signal_names();
    assert!(names.contains(&"rock.normal_force_n".to_string()));
    let s0 = free_state(&model, [0.0, 0.0, 0.205], [0.0; 3], [0.0; 3]);
    let out = simulate_assembly(&model, comps, &s0, &rk4(1.0, 1e-3, 0.05), &mut |_| {}).unwrap();
    assert_eq!(out.summary.status, RunStatus::Completed);
    let pen = last(&out.series, "ball_contact.terrain.penetration_m");
    assert!((pen - 10.0 * G / 1e5).abs() < 1e-9); // as in tests/drop.rs
    assert_eq!(last(&out.series, "ball_contact.rock.in_contact"), 0.0);
}

#[test]
fn errors_name_the_field_and_the_reason() {
    let e = error_of(&GOOD.replace("radius_m = 0.2", "radius_m = -0.1"));
    assert_eq!(e, "wheels[0].radius_m: must be > 0, got -0.1");
    let e = error_of(&GOOD.replace("body = \"ball\"", "body = \"wheel9\""));
    assert!(
        e.starts_with("wheels[0].body: unknown body `wheel9`; known bodies:"),
        "{e}"
    );
    assert!(e.contains("ball"));
    let e = error_of(&GOOD.replace("model = \"rigid\"", "model = \"magic\""));
    assert_eq!(
        e,
        "wheels[0].model: unknown model `magic`; known models: rigid, hybrid, wong-reece"
    );
    let e = error_of(&GOOD.replace("friction_coefficient = 0.8", ""));
    assert_eq!(
        e,
        "wheels[0].friction_coefficient: required by the rigid model"
    );
    let e = error_of(&GOOD.replace(
        "width_m = 0.1\n",
        "width_m = 0.1\nshape = { kind = \"spheroid\", radius_m = 0.25, half_width_m = 0.05 }\n",
    ));
    assert_eq!(
        e,
        "wheels[0].shape.radius_m: must equal wheels[0].radius_m = 0.2, got 0.25"
    );
    let e = error_of(&GOOD.replace("axle = [0.0, 1.0, 0.0]", "axle = [0.0, 0.0, 0.0]"));
    assert!(
        e.starts_with("wheels[0].axle: must be a finite non-zero vector"),
        "{e}"
    );
}

#[test]
fn soil_errors_list_the_known_soils() {
    let hybrid = GOOD
        .replace(
            "model = \"rigid\"",
            "model = \"hybrid\"\nsoil = \"moon-cheese\"",
        )
        .replace("friction_coefficient = 0.8\n", "");
    let e = error_of(&hybrid);
    assert!(
        e.starts_with("wheels[0].soil: unknown soil `moon-cheese`; known soils: "),
        "{e}"
    );
    assert!(e.contains("dry-sand") && e.contains("my-sand"), "{e}");
    // A user soil is found by name; a missing soil is named.
    let ok = hybrid.replace("moon-cheese", "my-sand");
    let model = ball(10.0, 0.2, Vector3::new(0.0, 0.0, -G));
    parse(&ok).validate(&model).unwrap();
    let e = error_of(&hybrid.replace("soil = \"moon-cheese\"\n", ""));
    assert_eq!(e, "wheels[0].soil: required by the hybrid model");
    // A user soil may not shadow a built-in one.
    let e = error_of(&GOOD.replace("name = \"my-sand\"", "name = \"dry-sand\""));
    assert_eq!(e, "soils[0].name: soil `dry-sand` is already defined");
}

#[test]
fn wong_reece_needs_c1_c2_from_the_soil_or_the_wheel() {
    let wr = GOOD
        .replace(
            "model = \"rigid\"",
            "model = \"wong-reece\"\nsoil = \"my-sand\"",
        )
        .replace("friction_coefficient = 0.8\n", "");
    let e = error_of(&wr);
    assert_eq!(
        e,
        "wheels[0].c1: required: soil `my-sand` has no published c1"
    );
    let model = ball(10.0, 0.2, Vector3::new(0.0, 0.0, -G));
    let ok = wr.replace("soil = \"my-sand\"", "soil = \"dry-sand\"");
    parse(&ok).validate(&model).unwrap();
    let e = error_of(&ok.replace(
        "model = \"wong-reece\"",
        "model = \"wong-reece\"\nexit_angle_deg = 95.0",
    ));
    assert_eq!(e, "wheels[0].exit_angle_deg: must lie in [0, 90), got 95");
}

#[test]
fn unknown_keys_are_rejected() {
    let r =
        toml::from_str::<Scenario>(&GOOD.replace("width_m = 0.1", "width_m = 0.1\nwidht_m = 2.0"));
    let msg = r.err().unwrap().to_string();
    assert!(msg.contains("widht_m"), "{msg}");
}

#[test]
fn tracking_names_are_checked_with_the_field_path() {
    let e = error_of(&GOOD.replace(
        "model = \"rigid\"",
        "model = \"rigid\"\ntracking = \"magic\"",
    ));
    assert_eq!(
        e,
        "wheels[0].tracking: unknown tracking `magic`; known tracking methods: projection, kinematics"
    );
}

/// A section with `tracking = "kinematics"`, built without an initial pose (`build_components`,
/// the scenario loader's path today: the coordinates are seeded after the first step) and with
/// one (`build_components_at`: seeded by the initial-contact search), integrates the contact
/// coordinates and must reach the same static deflection as projection tracking, to the same
/// 1e-9 m.
#[test]
fn kinematics_tracking_from_the_section_reaches_the_static_deflection() {
    let model = ball(10.0, 0.2, Vector3::new(0.0, 0.0, -G));
    let c = parse(&GOOD.replace(
        "model = \"rigid\"",
        "model = \"rigid\"\ntracking = \"kinematics\"",
    ));
    let s0 = free_state(&model, [0.0, 0.0, 0.205], [0.0; 3], [0.0; 3]);
    let seeded_later = build_components(&model, &c, Path::new(".")).unwrap();
    let env = Environment::build(&c, Path::new(".")).unwrap();
    let seeded_at_start = build_components_at(&model, &c, &env, &s0.q).unwrap();
    // Springs (2) and coordinates (7) for each of the terrain and the rock.
    assert_eq!(seeded_later[0].n_states(), 2 * (2 + 7));
    let mut x0 = vec![0.0; 18];
    seeded_at_start[0].initial_states(&mut x0);
    // The terrain's block [2..9] holds the closest pair: d = 5 mm above the plane, seeded.
    assert!((x0[7] - 0.005).abs() < 1e-12 && x0[8] == 1.0, "{x0:?}");
    for comps in [seeded_later, seeded_at_start] {
        let out =
            simulate_assembly(&model, comps, &s0, &rk4(1.0, 1e-3, 0.05), &mut |_| {}).unwrap();
        assert_eq!(out.summary.status, RunStatus::Completed);
        let pen = last(&out.series, "ball_contact.terrain.penetration_m");
        assert!((pen - 10.0 * G / 1e5).abs() < 1e-9, "{pen}");
        assert_eq!(last(&out.series, "ball_contact.rock.in_contact"), 0.0);
    }
}
