//! The steady-state single-wheel testbed: a wheel under a fixed vertical load driven at a
//! sequence of imposed slips and one fixed slip angle, as on a single-wheel test rig (e.g. the
//! DLR testbed, or the steering rig of Ishigami et al. 2007), solved for the sinkage at each
//! slip with the Wong-Reece model.

use crate::error::TerraError;
use crate::soil::Soil;
use crate::soil_memory::SoilMemory;
use crate::wong_reece::{MAX_SLIP_ANGLE_RAD, Operating, WongReece};
use roverdyn_units::deg_from_rad;

/// One steady-state point of the slip sweep.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TestPoint {
    /// Imposed slip i [-].
    pub slip: f64,
    /// Sinkage [m].
    pub sinkage_m: f64,
    /// Entry angle θ1 [rad].
    pub entry_angle_rad: f64,
    /// Drawbar pull [N].
    pub drawbar_pull_n: f64,
    /// Driving torque [N·m].
    pub torque_nm: f64,
    /// Thrust [N].
    pub thrust_n: f64,
    /// Motion resistance [N].
    pub resistance_n: f64,
    /// Lateral (side) force `fy` in the contact frame [N]: lateral shear plus side bulldozing
    /// (Ishigami et al. 2007), opposing the lateral velocity, so of the sign of −β; 0 at β = 0.
    pub lateral_force_n: f64,
}

/// Checks a slip angle β [rad] (β = atan2(v_y, v_x) in the contact frame): it must be finite
/// and within ±[`MAX_SLIP_ANGLE_RAD`], the Wong-Reece model's limit (about 85.9°, so always
/// |β| < 90°). Returns β.
pub fn check_slip_angle(slip_angle_rad: f64) -> Result<f64, TerraError> {
    if slip_angle_rad.is_finite() && slip_angle_rad.abs() <= MAX_SLIP_ANGLE_RAD {
        return Ok(slip_angle_rad);
    }
    Err(TerraError::InvalidParameter {
        field: "slip_angle_rad".into(),
        reason: format!(
            "must be finite and within ±{MAX_SLIP_ANGLE_RAD} rad (±{:.2} deg; the lateral shear \
             grows with tan β, unbounded at 90 deg), got {slip_angle_rad} rad ({} deg)",
            deg_from_rad(MAX_SLIP_ANGLE_RAD),
            deg_from_rad(slip_angle_rad)
        ),
    })
}

/// The slip sweep at slip angle 0 (straight running): [`sweep_at_slip_angle`] with β = 0.
pub fn sweep(
    model: &WongReece,
    soil: &Soil,
    load_n: f64,
    slips: &[f64],
    passes: usize,
) -> Result<Vec<TestPoint>, TerraError> {
    sweep_at_slip_angle(model, soil, load_n, 0.0, slips, passes)
}

/// Runs the slip sweep at slip angle `slip_angle_rad` (see [`check_slip_angle`]) on virgin
/// soil, or with `passes > 1` on the rut the previous passes at the same slip left (multi-pass,
/// seed eq. C.4); the returned points are those of the last pass. A nonzero slip angle needs
/// the soil density (side bulldozing).
pub fn sweep_at_slip_angle(
    model: &WongReece,
    soil: &Soil,
    load_n: f64,
    slip_angle_rad: f64,
    slips: &[f64],
    passes: usize,
) -> Result<Vec<TestPoint>, TerraError> {
    let slip_angle_rad = check_slip_angle(slip_angle_rad)?;
    if slips.is_empty() {
        return Err(TerraError::InvalidParameter {
            field: "slip".into(),
            reason: "give at least one slip value".into(),
        });
    }
    let passes = passes.max(1);
    let mut out = Vec::with_capacity(slips.len());
    for (k, &slip) in slips.iter().enumerate() {
        if !(slip.is_finite() && (-1.0..=1.0).contains(&slip)) {
            return Err(TerraError::InvalidParameter {
                field: format!("slip[{k}]"),
                reason: format!("must lie in [-1, 1], got {slip}"),
            });
        }
        let op = Operating {
            slip,
            slip_angle_rad,
        };
        let mut memory = SoilMemory::default();
        let mut f = model.solve(soil, op, &memory, load_n)?;
        for _ in 1..passes {
            memory.record(f.sinkage_m);
            f = model.solve(soil, op, &memory, load_n)?;
        }
        out.push(TestPoint {
            slip,
            sinkage_m: f.sinkage_m,
            entry_angle_rad: f.entry_angle_rad,
            drawbar_pull_n: f.drawbar_pull_n,
            torque_nm: f.torque_nm,
            thrust_n: f.thrust_n,
            resistance_n: f.resistance_n,
            lateral_force_n: f.lateral_n,
        });
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::database::SoilDatabase;
    use crate::laws::hegedus_bulldozing::hegedus_per_width_n_per_m;
    use crate::slip::speed_ratio;
    use crate::wong_reece::{DEFAULT_QUADRATURE_POINTS, WongReeceWheel};

    const LOAD_N: f64 = 150.0;
    const SLIPS: [f64; 3] = [-0.2, 0.1, 0.4];

    /// A 0.25 m × 0.15 m wheel with Wong & Reece's (1967) c1, c2 for sand.
    fn model(points: usize) -> WongReece {
        let wheel = WongReeceWheel {
            radius_m: 0.25,
            width_m: 0.15,
            exit_angle_rad: 0.0,
            c1: 0.43,
            c2: 0.32,
            grousers: None,
            slip_sinkage: None,
            front_bulldozing: false,
            gravity_m_per_s2: 9.81,
        };
        WongReece::new(wheel, points).unwrap()
    }

    /// Lunar soil: it carries a density, which the side bulldozing needs.
    fn lunar() -> Soil {
        let db = SoilDatabase::built_in().unwrap();
        db.get("lunar-nominal").unwrap().clone()
    }

    #[test]
    fn zero_slip_angle_reproduces_the_straight_running_solver() {
        // β = 0 must give exactly what the sweep gave before it took a slip angle: the solver
        // at Operating { slip, 0 }, with the rut of the previous passes on later passes.
        let (m, soil) = (model(DEFAULT_QUADRATURE_POINTS), lunar());
        for passes in [1, 2] {
            let points = sweep_at_slip_angle(&m, &soil, LOAD_N, 0.0, &SLIPS, passes).unwrap();
            assert_eq!(points, sweep(&m, &soil, LOAD_N, &SLIPS, passes).unwrap());
            for p in points {
                let op = Operating {
                    slip: p.slip,
                    slip_angle_rad: 0.0,
                };
                let mut memory = SoilMemory::default();
                let mut f = m.solve(&soil, op, &memory, LOAD_N).unwrap();
                if passes == 2 {
                    memory.record(f.sinkage_m);
                    f = m.solve(&soil, op, &memory, LOAD_N).unwrap();
                }
                assert_eq!(p.lateral_force_n, 0.0);
                assert_eq!(
                    [
                        p.sinkage_m,
                        p.entry_angle_rad,
                        p.drawbar_pull_n,
                        p.torque_nm
                    ],
                    [
                        f.sinkage_m,
                        f.entry_angle_rad,
                        f.drawbar_pull_n,
                        f.torque_nm
                    ]
                );
                assert_eq!([p.thrust_n, p.resistance_n], [f.thrust_n, f.resistance_n]);
            }
        }
    }

    #[test]
    fn lateral_force_opposes_the_lateral_velocity_and_grows_with_the_slip_angle() {
        let (m, soil) = (model(DEFAULT_QUADRATURE_POINTS), lunar());
        let lateral = |beta_deg: f64| -> Vec<f64> {
            sweep_at_slip_angle(&m, &soil, LOAD_N, beta_deg.to_radians(), &SLIPS, 1)
                .unwrap()
                .iter()
                .map(|p| p.lateral_force_n)
                .collect()
        };
        let mut last = vec![0.0; SLIPS.len()];
        for beta_deg in [1.0, 2.0, 5.0, 10.0] {
            let plus = lateral(beta_deg);
            let minus = lateral(-beta_deg);
            for k in 0..SLIPS.len() {
                // β > 0 means v_y > 0 (β = atan2(v_y, v_x)): the soil pushes towards −y, and
                // harder the larger the lateral shear displacement ∝ tan β.
                assert!(
                    plus[k] < last[k],
                    "slip {}: β = {beta_deg}°: {} not below {}",
                    SLIPS[k],
                    plus[k],
                    last[k]
                );
                // Mirror symmetry about the wheel plane: β → −β flips fy. The model's terms are
                // odd in tan β term by term, so only rounding (1e-12 relative) may differ.
                assert!(
                    (minus[k] + plus[k]).abs() <= 1e-12 * plus[k].abs(),
                    "{} {}",
                    minus[k],
                    plus[k]
                );
            }
            last = plus;
        }
    }

    #[test]
    fn the_vertical_balance_holds_under_a_slip_angle() {
        let (m, soil) = (model(DEFAULT_QUADRATURE_POINTS), lunar());
        let beta = 8f64.to_radians();
        for p in sweep_at_slip_angle(&m, &soil, LOAD_N, beta, &SLIPS, 1).unwrap() {
            let op = Operating {
                slip: p.slip,
                slip_angle_rad: beta,
            };
            let w = m
                .forces_at_entry_angle(&soil, op, &SoilMemory::default(), p.entry_angle_rad)
                .vertical_n;
            // The solver stops at a load residual of 1e-9 W (its documented tolerance).
            assert!(
                (w - LOAD_N).abs() <= 1e-9 * LOAD_N,
                "slip {}: W = {w}",
                p.slip
            );
        }
    }

    /// Ishigami et al. (2007), J. Field Robotics 24(3):233-250, eqs. 14-19, integrated with
    /// composite Simpson on [0, θm] and [θm, θ1] (σ has a kink at θm) from the rim stresses:
    /// `Fs = −sign(β) ∫ [r b τy + Rb(h) (r − h cos θ)] dθ`, `τy = τmax (1 − exp(−jy/Ky))`,
    /// `jy = ρ r (θ1 − θ) tan β`, `h = r (cos θ − cos θ1)`; for a wheel with exit angle 0, β > 0.
    fn simpson_side_force(m: &WongReece, soil: &Soil, op: Operating, theta1: f64) -> f64 {
        let (r, b) = (m.wheel().radius_m, m.wheel().width_m);
        let memory = SoilMemory::default();
        let theta_m = (m.wheel().c1 + m.wheel().c2 * op.slip) * theta1;
        let rho = speed_ratio(op.slip);
        let ky = soil.lateral_shear_modulus_m.unwrap_or(soil.shear_modulus_m);
        let gamma = soil.density_kg_per_m3.unwrap() * m.wheel().gravity_m_per_s2;
        let integrand = |theta: f64| {
            let tau_max = m
                .rim_stress(soil, op, &memory, theta1, theta)
                .shear_strength_pa;
            let jy = rho * r * (theta1 - theta) * op.slip_angle_rad.tan();
            let tau_y = tau_max * -(-jy / ky).exp_m1();
            let h = r * (theta.cos() - theta1.cos());
            let rb = hegedus_per_width_n_per_m(h, soil.cohesion_pa, soil.friction_angle_rad, gamma);
            r * b * tau_y + rb * (r - h * theta.cos())
        };
        let simpson = |lo: f64, hi: f64, n: usize| {
            let h = (hi - lo) / n as f64;
            let inner: f64 = (1..n)
                .map(|k| integrand(lo + k as f64 * h) * if k % 2 == 1 { 4.0 } else { 2.0 })
                .sum();
            h / 3.0 * (integrand(lo) + inner + integrand(hi))
        };
        -(simpson(0.0, theta_m, 2000) + simpson(theta_m, theta1, 2000))
    }

    #[test]
    fn lateral_force_is_ishigamis_integral() {
        // Lunar soil has n = 1: σ is linear in cos θ on each side of θm and every integrand is
        // smooth on each piece, so Simpson's error with 2000 intervals (∝ h⁴, h ≈ 3e-4 rad) is
        // ~1e-13 relative, and the library's Gauss-Legendre rule converges as fast (measured
        // agreement: 1e-16 at 64 points, 1.4e-13 at the default 8). The bound 1e-9 keeps a
        // wide margin: dropping ρ = 1 − i or the lever's h cos θ moves fy by more than 1e-3.
        let soil = lunar();
        let beta = 6f64.to_radians();
        for points in [64, DEFAULT_QUADRATURE_POINTS] {
            let m = model(points);
            for p in sweep_at_slip_angle(&m, &soil, LOAD_N, beta, &[0.1, 0.4], 1).unwrap() {
                let op = Operating {
                    slip: p.slip,
                    slip_angle_rad: beta,
                };
                let reference = simpson_side_force(&m, &soil, op, p.entry_angle_rad);
                let err = (p.lateral_force_n / reference - 1.0).abs();
                println!(
                    "{points} points, slip {}: fy {} N, Simpson {reference} N, rel. error {err:.2e}",
                    p.slip, p.lateral_force_n
                );
                assert!(err < 1e-9);
            }
        }
    }

    #[test]
    fn bad_slip_angles_name_the_field() {
        let (m, soil) = (model(DEFAULT_QUADRATURE_POINTS), lunar());
        for beta in [f64::NAN, f64::INFINITY, 1.6, -std::f64::consts::FRAC_PI_2] {
            let e = sweep_at_slip_angle(&m, &soil, LOAD_N, beta, &[0.1], 1).unwrap_err();
            assert!(
                e.to_string().starts_with("slip_angle_rad: must be finite"),
                "{e}"
            );
        }
        let mut no_density = soil;
        no_density.density_kg_per_m3 = None;
        let e = sweep_at_slip_angle(&m, &no_density, LOAD_N, 0.1, &[0.1], 1).unwrap_err();
        assert!(e.to_string().contains("density_kg_per_m3"), "{e}");
    }
}
