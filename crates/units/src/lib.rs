//! roverdyn-units: the one place where angles change unit.
//!
//! Files and command-line flags give angles in degrees (keys ending in `_deg`); everything inside
//! works in radians. Specs convert on the way in with [`rad_from_deg`], and printed or written
//! results convert on the way out with [`deg_from_rad`], so the arithmetic of the conversion is
//! the same everywhere and a value read twice gives the same bits.

/// Radians from degrees: `deg · (π / 180)`, the product with the correctly rounded constant.
pub fn rad_from_deg(deg: f64) -> f64 {
    deg.to_radians()
}

/// Degrees from radians: `rad · (180 / π)`, the product with the correctly rounded constant.
pub fn deg_from_rad(rad: f64) -> f64 {
    rad.to_degrees()
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};

    /// Degree values of the kinds the examples and tests use: integers, halves, tenths, small
    /// and large, positive and negative.
    fn samples() -> impl Iterator<Item = f64> {
        (-3600..=3600)
            .map(|k| k as f64 * 0.1)
            .chain([1e-12, 85.9, 1e6])
    }

    #[test]
    fn the_right_angles_are_exact() {
        // π/180 rounds so that these products round back to the nearest doubles of π/4, π/2
        // and π: the conversion introduces no error beyond the representation of π.
        assert_eq!(rad_from_deg(45.0), FRAC_PI_4);
        assert_eq!(rad_from_deg(90.0), FRAC_PI_2);
        assert_eq!(rad_from_deg(180.0), PI);
        assert_eq!(deg_from_rad(PI), 180.0);
        assert_eq!(deg_from_rad(FRAC_PI_2), 90.0);
        assert_eq!(rad_from_deg(0.0), 0.0);
    }

    #[test]
    fn equals_the_product_with_pi_over_180_bit_for_bit() {
        // The drivetrain's steering setpoints were converted as `x * (PI / 180.0)` before this
        // module existed; their runs stay bit-identical only if that form and this one agree.
        for d in samples() {
            assert_eq!(
                rad_from_deg(d).to_bits(),
                (d * (PI / 180.0)).to_bits(),
                "{d} deg"
            );
        }
    }

    #[test]
    fn round_trip_is_within_a_few_ulps() {
        // Two correctly rounded products: the relative error is at most about 2 ε (plus the
        // error of the rounded constants), so 4 ε bounds it.
        for d in samples() {
            let back = deg_from_rad(rad_from_deg(d));
            assert!(
                (back - d).abs() <= 4.0 * f64::EPSILON * d.abs(),
                "{d} deg came back as {back}"
            );
        }
    }
}
