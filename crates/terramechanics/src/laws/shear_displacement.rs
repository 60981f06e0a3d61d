//! Shear displacement of the soil along the rim of a rigid wheel.

/// The shear displacement `j = ∫ v dt` [m] of a plate sliding at constant speed `v` for `t` s.
///
/// Seed eq. (C.5) for a constant slip velocity.
pub fn plate_m(slip_velocity_m_per_s: f64, time_s: f64) -> f64 {
    slip_velocity_m_per_s * time_s
}

/// The shear displacement [m] at rim angle `θ` of a rigid wheel with entry angle `θ1`.
///
/// `j(θ) = r [(θ1 − θ) − ρ (sin θ1 − sin θ)]` with `ρ = V/(rω)`, the integral of the rim slip
/// velocity `rω [1 − ρ cos θ]` (seed eq. C.13) over the time the point has been in contact.
/// For driving, `ρ = 1 − i` and this is seed eq. (C.14); for braking with skid
/// `i = rω/V − 1`, `ρ = 1/(1 + i)`: the same kinematic integral of (C.13), only the slip
/// definition changes.
/// A locked wheel (`ρ = ∞`) slides by the whole travelled distance; `speed_ratio = INFINITY`
/// returns `-INFINITY` for `θ < θ1`.
pub fn rigid_wheel_m(radius_m: f64, entry_angle_rad: f64, theta_rad: f64, speed_ratio: f64) -> f64 {
    let sines = (entry_angle_rad.sin(), theta_rad.sin());
    rigid_wheel_with_sines_m(radius_m, entry_angle_rad, theta_rad, sines, speed_ratio)
}

/// [`rigid_wheel_m`] with `(sin θ1, sin θ)` given: a quadrature over the rim reuses the sine
/// of each node's angle and the entry angle's sine for every node.
pub fn rigid_wheel_with_sines_m(
    radius_m: f64,
    entry_angle_rad: f64,
    theta_rad: f64,
    (sin_entry, sin_theta): (f64, f64),
    speed_ratio: f64,
) -> f64 {
    let sin_part = sin_entry - sin_theta;
    if speed_ratio.is_infinite() {
        return if sin_part > 0.0 {
            f64::NEG_INFINITY
        } else {
            0.0
        };
    }
    radius_m * ((entry_angle_rad - theta_rad) - speed_ratio * sin_part)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_locked_wheel_has_slid_by_the_whole_arc_except_at_entry() {
        // The point entering at θ = θ1 has not slid yet, locked wheel or not (found by
        // cargo-mutants: `>` → `>=`); behind it a locked wheel has slid without bound.
        assert_eq!(rigid_wheel_m(0.2, 0.5, 0.5, f64::INFINITY), 0.0);
        assert_eq!(
            rigid_wheel_m(0.2, 0.5, 0.1, f64::INFINITY),
            f64::NEG_INFINITY
        );
    }

    #[test]
    fn plate_is_speed_times_time() {
        assert_eq!(plate_m(0.02, 3.0), 0.06);
    }

    #[test]
    fn full_slip_equals_arc_length() {
        // i = 1 (ρ = 0): the rim slides over the soil by its own arc length r (θ1 − θ).
        let j = rigid_wheel_m(0.25, 0.6, 0.1, 0.0);
        assert!((j - 0.25 * 0.5).abs() < 1e-15);
    }

    #[test]
    fn zero_at_the_entry_point() {
        assert_eq!(rigid_wheel_m(0.25, 0.6, 0.6, 0.9), 0.0);
    }

    #[test]
    fn pure_rolling_is_small_and_positive() {
        // i = 0 (ρ = 1): j = r[(θ1 − θ) − (sin θ1 − sin θ)] ≥ 0 because sin' = cos ≤ 1;
        // for θ1 = 0.6, θ = 0: j = 0.25 (0.6 − 0.5646425) = 0.0088394 m.
        let j = rigid_wheel_m(0.25, 0.6, 0.0, 1.0);
        assert!((j - 0.25 * (0.6 - 0.6_f64.sin())).abs() < 1e-15);
        assert!(j > 0.0);
    }
}
