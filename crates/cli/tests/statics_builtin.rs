//! The quasi-static tip-over prediction (`roverdyn-statics`) on the built-in rovers as the
//! scenario builds them: Type-E's level loads and downslope rear lift-off against the hand
//! analysis of its layout, and for every built-in rover the weight carried and left/right
//! symmetry. Also shows how a `StandingRover` comes out of a built scenario (for
//! `roverdyn stability`): wheels locked through their drive and steer joints, each wheel's
//! support its centre minus r z on the flat ground.

use nalgebra::Vector3;
use roverdyn_multibody::JointId;
use roverdyn_scenario::Scenario;
use roverdyn_statics::{StandingRover, Support, loads, tipover};

const G: f64 = 9.81;

fn builtin(name: &str) -> Scenario {
    let text = roverdyn_scenario::builtin::source(name).unwrap();
    roverdyn_scenario::parse_spec(format!("builtin:{name}"), text)
        .unwrap()
        .build()
        .unwrap()
}

/// The rover standing at the scenario's initial configuration on the plane z = 0 under it.
fn standing(s: &Scenario) -> StandingRover<'_> {
    let model = &s.model;
    let q = &s.initial_state.q;
    let supports = s
        .spec
        .contact
        .wheels
        .iter()
        .map(|w| {
            let body = model.body_by_name(&w.body).unwrap();
            let name = w.label();
            let centre_b = Vector3::from(w.center_m);
            Support::sphere_on_plane(model, q, name, body, centre_b, w.radius_m, Vector3::z())
        })
        .collect();
    let dt = s.spec.drivetrain.as_ref().unwrap();
    let joints = dt
        .drive
        .iter()
        .map(|d| &d.joint)
        .chain(dt.steer.iter().map(|d| &d.joint));
    let locked: Vec<JointId> = joints.map(|j| model.joint_by_name(j).unwrap()).collect();
    StandingRover {
        model,
        q,
        supports,
        locked,
    }
}

fn weight_n(s: &Scenario) -> f64 {
    let m: f64 = (0..s.model.nbodies())
        .map(|b| s.model.body_inertia(roverdyn_multibody::BodyId(b)).mass())
        .sum();
    m * G
}

#[test]
fn type_e_stands_on_level_ground_as_its_hand_statics_says_and_lifts_its_rear_wheels_first() {
    let s = builtin("type-e");
    let rover = standing(&s);
    let n = loads(&rover, Vector3::new(0.0, 0.0, -G)).unwrap();
    // crates/statics/tests/type_e.rs by hand: 50.5 kg·g on each corner wheel, 49 on the
    // middles (their 1.5 kg brackets ride on the corners), from the file's masses and layout.
    for (sup, got) in rover.supports.iter().zip(&n) {
        let kg = if sup.name.contains("_m") { 49.0 } else { 50.5 };
        // The written configuration puts every wheel on one plane to round-off (the builder's
        // loop projection is not involved: Type-E has no loops).
        assert!(
            (got - kg * G).abs() < 1e-6 * weight_n(&s),
            "{}: {got} N",
            sup.name
        );
    }
    let downslope = tipover(&rover, 0.0).unwrap();
    // The rear wheels lift first (a group's names keep the order of lifting). The balance below
    // tips the rover at the very slope where the rears unload, so the middles unload at that
    // slope too and may fall in the same 0.1° group, after the rears; never a front wheel.
    let first = &downslope.liftoffs[0].names;
    assert_eq!(first[..2], ["wheel_rl", "wheel_rr"], "{first:?}");
    assert!(
        first[2..].iter().all(|n| n.starts_with("wheel_m")),
        "{first:?}"
    );
    // The chassis with the rear bogie balances about the side pivots' axis (x 0.325 m, z 0.25 m)
    // when the rear wheels unload: Σ m (x + z tan θ) = M (0.325 + 0.25 tan θ) over the chassis
    // (234 kg at z 0.6579 m), rear bogie (8 kg, z 0.19625 m), its brackets (3 kg, z 0.2025 m)
    // and wheels (12 kg, z 0.1425 m), all but the chassis at x = −0.65 m.
    let (m, mx): (f64, f64) = (257.0, -0.65 * 23.0);
    let mz = 234.0 * 0.6579 + 8.0 * 0.19625 + 3.0 * 0.2025 + 12.0 * 0.1425;
    let by_hand = ((m * 0.325 - mx) / (mz - m * 0.25)).atan();
    assert!(
        (downslope.tipover_rad - by_hand).abs() < 1e-6,
        "{downslope:?} against {by_hand}"
    );
}

#[test]
fn every_builtin_rover_carries_its_weight_and_tips_alike_to_the_left_and_right() {
    for name in roverdyn_scenario::builtin::names() {
        let s = builtin(name);
        let rover = standing(&s);
        let n = loads(&rover, Vector3::new(0.0, 0.0, -G)).unwrap();
        let total: f64 = n.iter().sum();
        assert!(
            (total - weight_n(&s)).abs() < 1e-6 * weight_n(&s),
            "{name}: {n:?}"
        );
        println!("{name}: level loads {n:.2?} N");
        for k in 0..24 {
            let psi = (15.0 * k as f64).to_radians();
            let got = tipover(&rover, psi).unwrap();
            let mirror = tipover(&rover, -psi).unwrap();
            let seq: Vec<String> = got
                .liftoffs
                .iter()
                .map(|l| format!("{:.2}° {:?}", l.slope_rad.to_degrees(), l.names))
                .collect();
            println!(
                "{name} {:>3}°: tip {:.2}°  {}",
                15 * k,
                got.tipover_rad.to_degrees(),
                seq.join(", ")
            );
            // A built-in rover is left/right symmetric to the digits of its file; 1e-6 rad is
            // round-off on lever arms written to 4–6 digits.
            assert!(
                (got.tipover_rad - mirror.tipover_rad).abs() < 1e-6,
                "{name} ±{}°: {got:?} against {mirror:?}",
                15 * k
            );
        }
    }
}

/// Type-D's parallelogram hinges have no stops, but each is tied by its loop to a rocker or
/// bogie pivot that has one, so no lift-off may hold one where it is: holding the carrier's
/// hinge when a middle wheel lifts would lock that side's rocker through the parallelogram
/// (at ψ = 30° the rover then stood rigid to 53.2°, where the simulation tips at 42.1° and the
/// prediction with the rocker free to its stop gives 42.3°).
#[test]
fn type_d_never_holds_a_parallelogram_hinge_its_loop_ties_to_a_stopped_pivot() {
    let s = builtin("type-d");
    let rover = standing(&s);
    for psi_deg in [15.0_f64, 30.0, 60.0, 120.0, 180.0] {
        let p = tipover(&rover, psi_deg.to_radians()).unwrap();
        for l in &p.liftoffs {
            let hinges: Vec<&String> = l
                .held_joints
                .iter()
                .filter(|j| j.starts_with("hinge_"))
                .collect();
            assert!(
                hinges.is_empty(),
                "ψ = {psi_deg}°: lifting {:?} at {:.2}° held {hinges:?}",
                l.names,
                l.slope_rad.to_degrees()
            );
        }
    }
}
