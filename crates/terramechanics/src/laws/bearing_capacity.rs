//! Bearing-capacity factors of a soil: the terms of the bulldozing resistance that depend on
//! its friction angle alone.

use std::f64::consts::{FRAC_PI_4, PI};

/// Bearing-capacity factors `(Nq, Nc, Nγ)` for friction angle `φ`.
///
/// Terzaghi's factors are charts; these are their standard closed forms: Prandtl-Reissner
/// `Nq = e^(π tan φ) tan²(45° + φ/2)`, `Nc = (Nq − 1) cot φ` (→ π + 2 as φ → 0) and Vesić (1973)
/// `Nγ = 2 (Nq + 1) tan φ`.
pub fn factors(friction_angle_rad: f64) -> (f64, f64, f64) {
    let phi = friction_angle_rad;
    let nq = (PI * phi.tan()).exp() * (FRAC_PI_4 + phi / 2.0).tan().powi(2);
    let nc = if phi < 1e-9 {
        PI + 2.0
    } else {
        (nq - 1.0) / phi.tan()
    };
    (nq, nc, 2.0 * (nq + 1.0) * phi.tan())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bearing_factors_match_standard_tables() {
        // φ = 30°: Nq = 18.40, Nc = 30.14, Nγ(Vesić) = 22.40 (e.g. Das, Principles of
        // Foundation Engineering, Table 3.3); 2-decimal table values: 0.01 absolute.
        let (nq, nc, ng) = factors(30f64.to_radians());
        assert!(
            (nq - 18.40).abs() < 0.01 && (nc - 30.14).abs() < 0.01 && (ng - 22.40).abs() < 0.01,
            "{nq} {nc} {ng}"
        );
        // φ = 0: Nc = π + 2 (Prandtl), Nq = 1, Nγ = 0.
        let (nq, nc, ng) = factors(0.0);
        assert!((nq - 1.0).abs() < 1e-12 && (nc - (PI + 2.0)).abs() < 1e-12 && ng == 0.0);
    }
}
