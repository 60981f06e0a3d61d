//! The default procedure is converged in its step: Type-E's θ_tip at the default dt and at
//! dt/2 agree, at the two headings where the step matters most (ψ = 135°: a bogie strikes its
//! stop as the rover tips, and `implicit-euler` at 2 ms is 0.5° off there; ψ = 45°: the largest
//! difference between dt and dt/2 over all 24 headings, 0.094°, `examples/stability_sweep.sh`).
//!
//! Tolerance 0.2°: the 0.1° for halving the step, plus 0.1° because each θ_tip is the
//! middle of its own bracket at most 0.1° wide (two runs converged to the digit can still be
//! 0.1° apart). A step that is not converged is off by more (2 ms: 0.5° at ψ = 135°).

use roverdyn_stability::{Procedure, Rover, Status, find_tipover};

const TOLERANCE_DEG: f64 = 0.2;

fn type_e() -> Rover {
    let text = roverdyn_scenario::builtin::source("type-e").unwrap();
    let spec = roverdyn_scenario::parse_spec("builtin:type-e", text).unwrap();
    Rover::from_spec(spec).unwrap()
}

fn tipover_deg(rover: &Rover, procedure: &Procedure, heading_deg: f64) -> f64 {
    let r = find_tipover(rover, procedure, heading_deg, rover.com_height_m().unwrap());
    assert_eq!(r.status, Status::Found, "ψ = {heading_deg}°: {}", r.message);
    r.tipover_deg.unwrap()
}

#[test]
fn halving_the_default_step_moves_type_e_s_tipover_angle_by_less_than_a_tenth_of_a_degree() {
    let rover = type_e();
    let standard = Procedure::standard();
    let mut half = standard;
    half.dt_s /= 2.0;
    for heading_deg in [45.0, 135.0] {
        let at_dt = tipover_deg(&rover, &standard, heading_deg);
        let at_half = tipover_deg(&rover, &half, heading_deg);
        assert!(
            (at_dt - at_half).abs() < TOLERANCE_DEG,
            "ψ = {heading_deg}°: {at_dt}° at dt, {at_half}° at dt/2"
        );
    }
}
