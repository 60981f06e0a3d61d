//! `--set PATH=VALUE` overrides: they replace a key before templates are expanded, and are
//! validated like the file's own values.

use roverdyn_scenario::{Override, ScenarioSpec, parse_spec, parse_spec_with};
use std::path::Path;

fn example(name: &str) -> (std::path::PathBuf, String) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../examples")
        .join(name);
    let text = std::fs::read_to_string(&path).unwrap();
    (path, text)
}

fn with(name: &str, sets: &[&str]) -> Result<ScenarioSpec, String> {
    let (path, text) = example(name);
    let overrides: Vec<Override> = sets.iter().map(|s| Override::parse(s).unwrap()).collect();
    parse_spec_with(&path, &text, &overrides).map_err(|e| e.to_string())
}

#[test]
fn an_override_replaces_a_key_and_the_rest_is_unchanged() {
    let (path, text) = example("simple_pendulum.toml");
    let plain = parse_spec(&path, &text).unwrap();
    let set = with("simple_pendulum.toml", &["simulation.dt_s=5e-4"]).unwrap();
    assert_eq!(set.settings.dt_s, 5e-4);
    assert_ne!(plain.settings.dt_s, 5e-4);
    let mut back = set.clone();
    back.settings.dt_s = plain.settings.dt_s;
    assert_eq!(format!("{back:?}"), format!("{plain:?}"));
}

#[test]
fn an_indexed_override_wins_over_the_template_for_that_entry_only() {
    let (path, text) = example("rover_on_sand.toml");
    let plain = parse_spec(&path, &text).unwrap();
    let set = with("rover_on_sand.toml", &["contact.wheels[2].radius_m=0.2"]).unwrap();
    let r: Vec<f64> = set.contact.wheels.iter().map(|w| w.radius_m).collect();
    let r0: Vec<f64> = plain.contact.wheels.iter().map(|w| w.radius_m).collect();
    assert_eq!(r[2], 0.2);
    assert_eq!([r[0], r[1], r[3]], [r0[0], r0[1], r0[3]]);
    // A bare word is a string, and a new key is added.
    let set = with(
        "rover_on_sand.toml",
        &["name=sweep_case_7", "contact.terrain_memory.cell_m=0.05"],
    )
    .unwrap();
    assert_eq!(set.name.as_deref(), Some("sweep_case_7"));
    assert_eq!(set.contact.terrain_memory.unwrap().cell_m, 0.05);
}

#[test]
fn a_bad_override_is_refused_at_its_key_naming_the_override() {
    let cases = [
        ("simulation.dt_s=-1", "simulation.dt_s", "must be > 0"),
        (
            "simulation.dt_s=abc",
            "simulation.dt_s",
            "--set simulation.dt_s=abc",
        ),
        (
            "simulation.dtt_s=1e-3",
            "simulation",
            "unknown key `dtt_s`; did you mean `dt_s`? (from --set",
        ),
        (
            "contact.wheels[9].radius_m=0.1",
            "contact.wheels[9].radius_m",
            "there are 4 entries",
        ),
        (
            "contact.wheels.radius_m=0.1",
            "contact.wheels.radius_m",
            "give an index",
        ),
        (
            "simulation={ dt_s = 1 }",
            "simulation",
            "set its keys one by one",
        ),
    ];
    for (set, path, why) in cases {
        let e = with("rover_on_sand.toml", &[set]).expect_err(set);
        assert!(e.contains(path) && e.contains(why), "{set}: {e}");
    }
    assert!(Override::parse("simulation.dt_s").is_err());
    assert!(Override::parse("contact.wheels[x].radius_m=1").is_err());
}
