//! The tip watcher ends its runs itself, through `Recorder::stop_request`: a run whose rover
//! tips ends at the first sample [`HISTORY_FOLLOW_S`] past the detection (with its history
//! kept; without, at the detection), and a rover that stands is run to the profile's end.
//! Polling the run in stretches would overshoot by up to a stretch.

use roverdyn_stability::watch::HISTORY_FOLLOW_S;
use roverdyn_stability::{Procedure, Profile, Rover, Verdict, history_run};
use std::path::Path;

fn box_vehicle() -> Rover {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/box_vehicle.toml");
    Rover::from_spec(roverdyn_scenario::load_spec(&path).unwrap()).unwrap()
}

#[test]
fn a_tipping_run_ends_one_follow_time_after_the_tip_and_a_standing_one_at_its_end() {
    let rover = box_vehicle();
    let p = Procedure::standard();
    // The box tips at ψ = 0 where the gravity line leaves its 0.5 m half-length:
    // atan(0.5 / h) (tests/rigid_vehicles.rs); 5° above it tips, 5° below it stands.
    let tip_deg = (0.5 / rover.com_height_m().unwrap()).atan().to_degrees();

    let tipped = history_run(&rover, &p, 0.0, tip_deg + 5.0);
    let Verdict::Tipped { t_s, .. } = tipped.verdict else {
        panic!("{:?}", tipped.verdict)
    };
    let last_s = tipped.history.unwrap().last().unwrap().t_s;
    // The watcher asks to stop at the first sample at or after t + follow; sample times are
    // sums of the 4.5 ms interval, so 1e-9 s covers their round-off.
    let end_s = t_s + HISTORY_FOLLOW_S;
    assert!(
        last_s >= end_s && last_s < end_s + p.sample_interval_s + 1e-9,
        "tipped at {t_s} s, last sample {last_s} s"
    );

    let slope_deg = tip_deg - 5.0;
    let stood = history_run(&rover, &p, 0.0, slope_deg);
    assert_eq!(stood.verdict, Verdict::Stood);
    let last_s = stood.history.unwrap().last().unwrap().t_s;
    let duration_s = Profile::settled(&p, slope_deg.to_radians(), None).duration_s;
    assert!(
        (last_s - duration_s).abs() < 1e-9,
        "{last_s} s of {duration_s} s"
    );
}
