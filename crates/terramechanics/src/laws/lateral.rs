//! Lateral (side) force of a rigid wheel under a slip angle (Ishigami et al. 2007).
//!
//! Ishigami, Miwa, Nagatani & Yoshida (2007), *Terramechanics-based model for steering
//! maneuver of planetary exploration rovers on loose soil*, J. Field Robotics 24(3):233-250:
//! the side force is the lateral shear on the rim plus the side bulldozing of the soil piled
//! against the wheel's side wall:
//! `Fs = ∫ [r b τy(θ) + Rb(h(θ)) (r − h(θ) cos θ)] dθ` over the contact arc,
//! `τy = (c + σ tan φ)(1 − exp(−jy/Ky))`, `jy = ρ r (θ1 − θ) tan β`, `h(θ) = r (cos θ − cos θ1)`,
//! `Rb` from Hegedus (see `hegedus_bulldozing::hegedus_per_width_n_per_m`).

/// The lateral shear displacement [m] at rim angle `θ`: the lateral speed `V tan β` times the
/// time `(θ1 − θ)/ω` the point has spent in contact, i.e. `ρ r (θ1 − θ) tan β` with `ρ = V/(rω)`
/// (Ishigami et al. 2007 write `(1 − i)` for the driving case). A locked wheel (`ρ = ∞`) gives
/// an infinite displacement of the sign of `tan β` (full lateral sliding).
pub fn shear_displacement_m(
    radius_m: f64,
    entry_angle_rad: f64,
    theta_rad: f64,
    speed_ratio: f64,
    tan_slip_angle: f64,
) -> f64 {
    let arc = entry_angle_rad - theta_rad;
    if tan_slip_angle == 0.0 || arc <= 0.0 {
        return 0.0;
    }
    if speed_ratio.is_infinite() {
        return f64::INFINITY * tan_slip_angle.signum();
    }
    speed_ratio * radius_m * arc * tan_slip_angle
}

/// The lever `r − h cos θ` [m] of the side-bulldozing force at rim angle `θ` (Ishigami et al. 2007).
pub fn bulldozing_lever_m(radius_m: f64, depth_m: f64, theta_rad: f64) -> f64 {
    bulldozing_lever_with_cos_m(radius_m, depth_m, theta_rad.cos())
}

/// [`bulldozing_lever_m`] with `cos θ` given (a quadrature node's, which it has already).
pub fn bulldozing_lever_with_cos_m(radius_m: f64, depth_m: f64, cos_theta: f64) -> f64 {
    radius_m - depth_m * cos_theta
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn no_slip_angle_no_lateral_displacement() {
        assert_eq!(shear_displacement_m(0.2, 0.5, 0.1, 0.9, 0.0), 0.0);
    }

    #[test]
    fn displacement_is_lateral_speed_times_contact_time() {
        // V = 0.9 m/s, rω = 1 m/s (ρ = 0.9), β with tan β = 0.2, r = 0.2, θ1 − θ = 0.4:
        // time in contact = 0.4 / (1/0.2) = 0.08 s; lateral speed 0.18 m/s → j = 0.0144 m.
        assert!((shear_displacement_m(0.2, 0.5, 0.1, 0.9, 0.2) - 0.0144).abs() < 1e-15);
    }

    #[test]
    fn outside_the_contact_arc_nothing_has_slid() {
        // θ > θ1: the point has not yet entered the soil (found by cargo-mutants: `||` → `&&`).
        assert_eq!(shear_displacement_m(0.2, 0.5, 0.6, 0.9, 0.2), 0.0);
    }

    #[test]
    fn a_locked_wheel_slides_fully_sideways_in_the_sign_of_the_slip_angle() {
        // ρ = ∞: full lateral sliding, towards the side tan β points to.
        assert_eq!(
            shear_displacement_m(0.2, 0.5, 0.1, f64::INFINITY, 0.2),
            f64::INFINITY
        );
        assert_eq!(
            shear_displacement_m(0.2, 0.5, 0.1, f64::INFINITY, -0.2),
            f64::NEG_INFINITY
        );
    }
}
