//! Hegedus's bulldozing force of a blade: soil pushed beside (or ahead of) a sunk wheel.

use std::f64::consts::FRAC_PI_4;

/// Hegedus's bulldozing force per unit length of a blade sunk by `h` [N/m], as used for the side
/// bulldozing of a wheel by Ishigami et al. (2007), J. Field Robotics 24(3):233-250, eqs. 17-19:
/// `Rb = D1 (c h + D2 γ h²/2)`, `D1 = cot X + tan(X + φ)`, `D2 = cot X + cot² X / cot φ`,
/// `X = 45° − φ/2`; `γ` is the weight density [N/m³].
pub fn hegedus_per_width_n_per_m(
    depth_m: f64,
    cohesion_pa: f64,
    friction_angle_rad: f64,
    weight_density_n_per_m3: f64,
) -> f64 {
    let d = coefficients(friction_angle_rad);
    per_width_with_n_per_m(d, depth_m, cohesion_pa, weight_density_n_per_m3)
}

/// `(D1, D2)` of [`hegedus_per_width_n_per_m`] for friction angle `φ`: a soil's constants, so a
/// quadrature along the rim takes them once.
pub fn coefficients(friction_angle_rad: f64) -> (f64, f64) {
    let phi = friction_angle_rad;
    let x = FRAC_PI_4 - phi / 2.0;
    let cot_x = 1.0 / x.tan();
    let d1 = cot_x + (x + phi).tan();
    let d2 = cot_x + cot_x * cot_x * phi.tan();
    (d1, d2)
}

/// [`hegedus_per_width_n_per_m`] with its [`coefficients`] `(D1, D2)` given.
pub fn per_width_with_n_per_m(
    (d1, d2): (f64, f64),
    depth_m: f64,
    cohesion_pa: f64,
    weight_density_n_per_m3: f64,
) -> f64 {
    let h = depth_m.max(0.0);
    d1 * (cohesion_pa * h + d2 * weight_density_n_per_m3 * h * h / 2.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hegedus_pure_cohesion() {
        // φ = 0: X = 45°, D1 = 1 + 1 = 2, D2 = 1 + 0 = 1: Rb = 2 (c h + γ h²/2).
        let r = hegedus_per_width_n_per_m(0.1, 1000.0, 0.0, 10_000.0);
        assert!((r - 2.0 * (100.0 + 50.0)).abs() < 1e-9);
    }

    #[test]
    fn hegedus_at_thirty_degrees_by_hand() {
        // φ = 30°: X = 30°, cot X = √3, tan(X + φ) = tan 60° = √3, so D1 = 2√3, and
        // D2 = √3 + 3 tan 30° = 2√3: Rb = 2√3 c h + 6 γ h². With h = 0.05 m, c = 800 Pa,
        // γ = 1600 × 9.81 N/m³: 80√3 + 235.44 = 374.004 N/m. Round-off only: 1e-12.
        let gamma = 1600.0 * 9.81;
        let r = hegedus_per_width_n_per_m(0.05, 800.0, 30f64.to_radians(), gamma);
        let want = 2.0 * 3f64.sqrt() * 800.0 * 0.05 + 6.0 * gamma * 0.05 * 0.05;
        assert!((r - want).abs() < 1e-12 * want, "{r} vs {want}");
        assert!((want - 374.004_064_6).abs() < 1e-6);
    }
}
