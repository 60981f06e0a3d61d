//! Bad drivetrain sections and connections are rejected with the field path and the reason.

use nalgebra::{Matrix3, Vector3};
use roverdyn_drivetrain::{BondGraphComponent, ComponentError};
use roverdyn_drivetrain::{DrivetrainSpec, build_component, parse_drivetrain};
use roverdyn_multibody::{JointKind, JointSpec, Model, ModelBuilder};
use roverdyn_spatial::{Pose, SpatialInertia};
use roverdyn_system::{Component, Gives, check_assembly};

/// Joints: "hinge" and "elbow" (revolute), "weld" (fixed), "float" (free).
fn model() -> Model {
    let mut b = ModelBuilder::new();
    let mut add = |name: &str, kind: JointKind, parent| {
        let body = b.add_body(
            format!("{name}_body"),
            SpatialInertia::new(
                1.0,
                Vector3::new(0.0, 0.0, -0.5),
                Matrix3::identity() * 0.01,
            ),
        );
        b.add_joint(JointSpec::new(name, kind, parent, body, Pose::identity()))
            .unwrap();
        body
    };
    let upper = add(
        "hinge",
        JointKind::Revolute {
            axis: Vector3::y_axis(),
        },
        None,
    );
    add(
        "elbow",
        JointKind::Revolute {
            axis: Vector3::y_axis(),
        },
        Some(upper),
    );
    add("weld", JointKind::Fixed, None);
    add("float", JointKind::Free, None);
    b.build().unwrap()
}

fn example() -> toml::Table {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/dc_motor_pendulum.toml"
    );
    let text = std::fs::read_to_string(path).unwrap();
    let mut file: toml::Table = toml::from_str(&text).unwrap();
    match file.remove("drivetrain") {
        Some(toml::Value::Table(t)) => t,
        _ => panic!("no [drivetrain] table"),
    }
}

fn build(section: toml::Table) -> Result<BondGraphComponent, ComponentError> {
    let spec: DrivetrainSpec = toml::Value::Table(section).try_into().unwrap();
    build_component(&spec, &model())
}

fn error(section: toml::Table) -> ComponentError {
    match build(section) {
        Ok(_) => panic!("accepted"),
        Err(e) => e,
    }
}

fn connect(pairs: &[(&str, &str)]) -> toml::Value {
    toml::Value::Array(
        pairs
            .iter()
            .map(|(p, j)| {
                let mut t = toml::Table::new();
                t.insert("port".into(), (*p).into());
                t.insert("joint".into(), (*j).into());
                toml::Value::Table(t)
            })
            .collect(),
    )
}

fn with_connect(pairs: &[(&str, &str)]) -> toml::Table {
    let mut s = example();
    s.insert("connect".into(), connect(pairs));
    s
}

fn assert_error(e: &ComponentError, path: &str, words: &[&str]) {
    assert_eq!(e.path, path, "{e}");
    for w in words {
        assert!(e.reason.contains(w), "'{w}' missing from: {e}");
    }
}

#[test]
fn the_example_section_builds_and_passes_the_assembly_checks() {
    let c = build(example()).unwrap();
    assert_eq!(c.connections(), vec![("pendulum.joint", "hinge")]);
    let ports = c.ports();
    assert_eq!(ports.len(), 1);
    assert_eq!((ports[0].gives, ports[0].dim), (Gives::Effort, 1));
    let boxed: Vec<Box<dyn Component>> = vec![Box::new(c)];
    check_assembly(&model(), &boxed).unwrap();
}

#[test]
fn unknown_joint_and_unknown_port() {
    let e = error(with_connect(&[("pendulum.joint", "knee")]));
    assert_error(
        &e,
        "drivetrain.connect[0].joint",
        &["no joint 'knee'", "hinge", "elbow"],
    );
    let e = error(with_connect(&[("pendulum.jiont", "hinge")]));
    assert_error(
        &e,
        "drivetrain.connect[0].port",
        &["no element 'pendulum.jiont'", "pendulum.joint"],
    );
    let e = error(with_connect(&[("Ra", "hinge")]));
    assert_error(
        &e,
        "drivetrain.connect[0].port",
        &["'Ra' is a R, not a port"],
    );
}

#[test]
fn a_port_left_unconnected_or_connected_twice() {
    let e = error(with_connect(&[]));
    assert_error(
        &e,
        "drivetrain.connect",
        &["port 'pendulum.joint' is left unconnected"],
    );
    let e = error(with_connect(&[
        ("pendulum.joint", "hinge"),
        ("pendulum.joint", "elbow"),
    ]));
    assert_error(
        &e,
        "drivetrain.connect[1].port",
        &["already connected to joint 'hinge'"],
    );
}

#[test]
fn a_joint_driven_by_two_ports() {
    // A second flow-in port on the same shaft, both mapped to "hinge".
    let mut s = with_connect(&[("pendulum.joint", "hinge"), ("second.joint", "hinge")]);
    let mut port = toml::Table::new();
    port.insert("name".into(), "second.joint".into());
    port.insert("type".into(), "port".into());
    port.insert("causality".into(), "flow_in".into());
    let mut bond = toml::Table::new();
    bond.insert("from".into(), "shaft".into());
    bond.insert("to".into(), "second.joint".into());
    for (key, item) in [("element", port), ("bond", bond)] {
        s.get_mut(key)
            .and_then(|v| v.as_array_mut())
            .unwrap()
            .push(toml::Value::Table(item));
    }
    let e = error(s);
    assert_error(
        &e,
        "drivetrain.connect[1].joint",
        &["joint 'hinge' is already driven by port 'pendulum.joint'"],
    );
}

#[test]
fn dimension_mismatch_names_port_and_joint() {
    for joint in ["weld", "float"] {
        let e = error(with_connect(&[("pendulum.joint", joint)]));
        assert_error(
            &e,
            "drivetrain.connect[0]",
            &[
                "dimension mismatch",
                "'pendulum.joint' has a 1-D bond",
                &format!("joint '{joint}'"),
            ],
        );
    }
}

#[test]
fn an_effort_in_port_is_a_causal_conflict_with_the_mechanism() {
    // Causal on its own (the outside imposes a torque on an inertia with friction), but at a
    // joint both the mechanism and the graph would give the joint's rate.
    let text = r#"
        [drivetrain]
        [[drivetrain.element]]
        name = "p"
        type = "port"
        causality = "effort_in"
        [[drivetrain.element]]
        name = "hub"
        type = "1"
        [[drivetrain.element]]
        name = "J"
        type = "I"
        inertia_kg_m2 = 0.1
        [[drivetrain.element]]
        name = "b"
        type = "R"
        damping_n_m_s_per_rad = 0.5
        [[drivetrain.bond]]
        from = "p"
        to = "hub"
        [[drivetrain.bond]]
        from = "hub"
        to = "J"
        [[drivetrain.bond]]
        from = "hub"
        to = "b"
        [[drivetrain.connect]]
        port = "p"
        joint = "hinge"
    "#;
    let spec = parse_drivetrain(text).unwrap();
    let e = build_component(&spec, &model()).expect_err("rejected");
    assert_error(
        &e,
        "drivetrain.connect[0]",
        &[
            "causal conflict between port 'p' and joint 'hinge'",
            "flow_in",
        ],
    );
}

#[test]
fn bad_graph_parts_carry_their_section_path() {
    let mut s = example();
    let ra = s["element"].as_array_mut().unwrap()[2]
        .as_table_mut()
        .unwrap();
    ra.insert("resistance_ohm".into(), (-0.3).into());
    let e = error(s);
    assert_error(
        &e,
        "drivetrain.element[2] 'Ra' (R)",
        &["resistance_ohm must be >= 0, got -0.3"],
    );

    let mut s = example();
    s.get_mut("bond").unwrap().as_array_mut().unwrap()[0]
        .as_table_mut()
        .unwrap()
        .insert("to".into(), "nowhere".into());
    let e = error(s);
    assert!(
        e.path.starts_with("drivetrain.bond[0]") && e.reason.contains("nowhere"),
        "{e}"
    );

    let mut s = example();
    s.get_mut("output").unwrap().as_array_mut().unwrap()[0]
        .as_table_mut()
        .unwrap()
        .insert("signal".into(), "flow:b_missing".into());
    let e = error(s);
    assert_error(
        &e,
        "drivetrain.output[0].signal",
        &["names no bond 'b_missing'"],
    );

    let mut s = example();
    s.get_mut("output").unwrap().as_array_mut().unwrap()[1]
        .as_table_mut()
        .unwrap()
        .insert("name".into(), "pendulum.joint.effort".into());
    let e = error(s);
    assert_error(&e, "drivetrain.output[1].name", &["names another column"]);

    // Unknown keys are errors, as everywhere in scenario files.
    let e = parse_drivetrain("[drivetrain]\nconect = []\n")
        .err()
        .unwrap();
    assert!(
        e.path == "drivetrain" && e.reason.contains("unknown field `conect`"),
        "{e}"
    );
}

#[test]
fn a_graph_that_cannot_be_made_causal_names_its_elements() {
    // Two inertias on one 1-junction: one is in derivative causality.
    let text = r#"
        [drivetrain]
        [[drivetrain.element]]
        name = "p"
        type = "port"
        causality = "flow_in"
        [[drivetrain.element]]
        name = "hub"
        type = "1"
        [[drivetrain.element]]
        name = "J"
        type = "I"
        inertia_kg_m2 = 0.1
        [[drivetrain.bond]]
        from = "hub"
        to = "p"
        [[drivetrain.bond]]
        from = "hub"
        to = "J"
        [[drivetrain.connect]]
        port = "p"
        joint = "hinge"
    "#;
    let e = build_component(&parse_drivetrain(text).unwrap(), &model()).expect_err("rejected");
    assert_eq!(e.path, "drivetrain");
    assert!(
        e.reason.contains("derivative") && e.reason.contains("'J'"),
        "{e}"
    );
}
