//! Bekker's bulldozing resistance: soil pushed ahead of a sunk rigid wheel.

use super::bearing_capacity;
use roverdyn_units::deg_from_rad;
use std::f64::consts::{FRAC_PI_4, PI};

/// Bekker's bulldozing resistance [N] of a rigid wheel of diameter `D`, width `b`, sinkage `z`
/// (Bekker 1956, *Theory of Land Locomotion*; in the form restated by Apostolopoulos (2001),
/// *Analytical configuration of wheeled robotic locomotion*, CMU-RI-TR-01-08, ch. 3):
///
/// `Rb = b sin(α+φ)/(2 sin α cos φ) (2 z c Kc + γ z² Kγ) + π l0³ γ (90° − φ)/540 + π c l0²/180
///       + c l0² tan(45° + φ/2)`,
/// with `α = acos(1 − 2z/D)`, `l0 = z tan²(45° − φ/2)`, `Kc = (Nc − tan φ) cos² φ`,
/// `Kγ = (2 Nγ/tan φ + 1) cos² φ`; `γ` is the weight density [N/m³] and angles in the
/// empirical 540 and 180 terms are in degrees, as in the source.
///
/// The sinkage is taken in [0, D/2]: the frontal angle α ends at 90° when the wheel is sunk to
/// its axle, and a deeper wheel is held there.
pub fn bekker_wheel_n(
    diameter_m: f64,
    width_m: f64,
    sinkage_m: f64,
    cohesion_pa: f64,
    friction_angle_rad: f64,
    weight_density_n_per_m3: f64,
) -> f64 {
    let z = sinkage_m.clamp(0.0, diameter_m / 2.0);
    if z <= 0.0 {
        return 0.0;
    }
    let (phi, c, gamma) = (friction_angle_rad, cohesion_pa, weight_density_n_per_m3);
    let (nq, nc, _) = bearing_capacity::factors(phi);
    let cos2 = phi.cos().powi(2);
    let kc = (nc - phi.tan()) * cos2;
    // 2 Nγ / tan φ = 4 (Nq + 1) with Vesić's Nγ: finite at φ = 0.
    let kgamma = (4.0 * (nq + 1.0) + 1.0) * cos2;
    let alpha = (1.0 - 2.0 * z / diameter_m).acos();
    let l0 = z * (FRAC_PI_4 - phi / 2.0).tan().powi(2);
    let front = width_m * (alpha + phi).sin() / (2.0 * alpha.sin() * phi.cos())
        * (2.0 * z * c * kc + gamma * z * z * kgamma);
    let phi_deg = deg_from_rad(phi);
    front
        + PI * l0.powi(3) * gamma * (90.0 - phi_deg) / 540.0
        + PI * c * l0 * l0 / 180.0
        + c * l0 * l0 * (FRAC_PI_4 + phi / 2.0).tan()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bulldozing_vanishes_without_sinkage_and_grows_with_it() {
        let f = |z| bekker_wheel_n(0.5, 0.2, z, 1040.0, 28f64.to_radians(), 1600.0 * 9.81);
        assert_eq!(f(0.0), 0.0);
        let mut last = 0.0;
        for z in [0.005, 0.01, 0.02, 0.04, 0.08] {
            let r = f(z);
            assert!(r.is_finite() && r > last, "z = {z}: {r}");
            last = r;
        }
    }

    #[test]
    fn bekker_bulldozing_by_hand() {
        // D = 0.5 m, b = 0.2 m, z = 0.03 m, c = 1040 Pa, φ = 28°, γ = 1600 × 9.81 N/m³,
        // worked from the restated formula in the doc comment alone:
        // Nq = e^(π tan φ) tan²(59°) = 14.7199, Nc = (Nq − 1) cot φ = 25.8033 and
        // Nγ = 2 (Nq + 1) tan φ = 16.7168 (Das, Principles of Foundation Engineering, Table
        // 3.3, at 28°: 14.72, 25.80, 16.72); Kc = (Nc − tan φ) cos² φ = 19.7017,
        // Kγ = (2 Nγ / tan φ + 1) cos² φ = 49.8002; α = acos(1 − 2z/D) = 0.494934 rad,
        // l0 = z tan²(31°) = 0.0108310 m; the front term is 383.6997 N and the three l0 terms
        // add 0.2124 N: Rb = 383.9121 N. Evaluated independently in double precision, so
        // only round-off separates the two (1e-9 relative).
        let r = bekker_wheel_n(0.5, 0.2, 0.03, 1040.0, 28f64.to_radians(), 1600.0 * 9.81);
        assert!((r - 383.912_082_024_748_8).abs() < 1e-9 * r, "{r}");
        // φ = 0 (Nc → π + 2, Nγ = 0, l0 = z): c = 5000 Pa gives 171.7620 N.
        let r0 = bekker_wheel_n(0.5, 0.2, 0.03, 5000.0, 0.0, 1600.0 * 9.81);
        assert!((r0 - 171.761_976_396_341_9).abs() < 1e-9 * r0, "{r0}");
    }

    #[test]
    fn a_wheel_sunk_to_its_axle_by_hand_and_no_deeper() {
        // z = D/2: α = acos(0) = 90°, so sin(α + φ)/(2 sin α cos φ) = 1/2 and the front term is
        // b (2 z c Kc + γ z² Kγ)/2 = 5909.8916 N (Kc, Kγ as in `bekker_bulldozing_by_hand`);
        // l0 = z tan²(31°) = 0.0902584 m adds 4.1629 + 0.1479 + 14.1005 N: Rb = 5928.3029 N,
        // evaluated independently in double precision (round-off only: 1e-9 relative).
        let f = |z| bekker_wheel_n(0.5, 0.2, z, 1040.0, 28f64.to_radians(), 1600.0 * 9.81);
        let axle = f(0.25);
        assert!((axle - 5_928.302_945_381_114).abs() < 1e-9 * axle, "{axle}");
        // The restated formula's frontal angle ends at 90°: a wheel sunk past its axle (an
        // input the contact can produce) is held at the axle's value, not extrapolated along
        // acos(1 − 2z/D) towards α = 180°.
        for z in [0.3, 0.4, 0.5, 0.8] {
            assert_eq!(f(z), axle, "z = {z}");
        }
    }
}
