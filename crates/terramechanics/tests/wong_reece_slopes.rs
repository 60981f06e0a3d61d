//! The wong-reece wheel's force slopes (`WongReeceModel::force_slope`), which the contact gives
//! the implicit integrator as its damper:
//! - at pure rolling inside the rest speed the law's operating point does not move with the
//!   spin (slip 0), so the slope is the rest blend's derivative times the full force, by hand;
//! - while driving and side-slipping, against a central difference of `evaluate` at a hundred
//!   times the step (a second difference scheme), with the signs of a passive contact;
//! - next to `v_y = 0` on a soil with a density, where side bulldozing switches on, the slope
//!   stays that of the side-slipping wheel instead of the jump's.

use roverdyn_terramechanics::SoilDatabase;
use roverdyn_terramechanics::models::wong_reece_model::{WongReeceModel, rest_blend};
use roverdyn_terramechanics::models::{ContactInput, VelocityChange, WheelState};
use roverdyn_terramechanics::wong_reece::{DEFAULT_QUADRATURE_POINTS, WongReece, WongReeceWheel};

/// The built-in Type-E's wheel and soil: r = 0.1425 m, b = 0.12 m on LETE sand, dn = 3000 N·s/m,
/// rest speed 0.01 m/s (crates/scenario/rovers/type_e.toml, the section's default).
const R: f64 = 0.1425;
const REST: f64 = 0.01;

fn model(soil: &str, density_kg_per_m3: Option<f64>) -> WongReeceModel {
    let mut soil = SoilDatabase::built_in().unwrap().get(soil).unwrap().clone();
    soil.density_kg_per_m3 = density_kg_per_m3.or(soil.density_kg_per_m3);
    let wheel = WongReeceWheel {
        radius_m: R,
        width_m: 0.12,
        exit_angle_rad: 0.0,
        c1: 0.43,
        c2: 0.32,
        grousers: None,
        slip_sinkage: None,
        front_bulldozing: false,
        gravity_m_per_s2: 9.81,
    };
    let wr = WongReece::new(wheel, DEFAULT_QUADRATURE_POINTS).unwrap();
    WongReeceModel::new(wr, soil, 3000.0, REST).unwrap()
}

/// The wheel at 9 mm sinkage (its static sinkage under 490 N, type_e.toml), axle speed `v`,
/// rim speed `u`, lateral slip velocity `vy`, not sinking.
fn input(v: f64, u: f64, vy: f64) -> ContactInput {
    ContactInput {
        penetration_m: 0.009,
        spin_rate_rad_per_s: u / R,
        forward_speed_m_per_s: v,
        slip_velocity_m_per_s: [v - u, vy],
        radius_m: R,
        width_m: 0.12,
        ..Default::default()
    }
}

/// The three directions the contact asks for: the contact point's velocity along x (the axle
/// moves with it at a fixed spin) and y, and the spin at a fixed point velocity (the axle's
/// speed then moves by the lever, the radius for this upright wheel).
fn directions() -> [VelocityChange; 3] {
    [
        VelocityChange::point_x(),
        VelocityChange::point_y(),
        VelocityChange::spin(R),
    ]
}

fn slope(m: &WongReeceModel, at: &ContactInput, change: &VelocityChange) -> [f64; 4] {
    let state = WheelState::default();
    m.force_slope(at, &state, &m.evaluate(at, &state), change)
}

fn outputs(m: &WongReeceModel, at: &ContactInput) -> [f64; 4] {
    let o = m.evaluate(at, &WheelState::default());
    [o.force_n[0], o.force_n[1], o.force_n[2], o.axle_moment_nm]
}

#[test]
fn at_pure_rolling_inside_the_rest_speed_the_spin_slope_is_the_blends_derivative_times_the_force() {
    let m = model("lete-sand", None);
    // Above the rest speed, pure rolling (slip 0, no slip angle) gives the full force.
    let full = outputs(&m, &input(0.2, 0.2, 0.0));
    assert!(full[0] < 0.0 && full[2] > 100.0, "{full:?}");
    for x in [0.2, 0.5, 0.8] {
        let s = slope(&m, &input(x * REST, x * REST, 0.0), &directions()[2]);
        // The spin at a fixed point velocity keeps V = rω, so slip 0: the forces are
        // rest_blend(rω/REST) times the full ones, of slope 6x(1 − x) r / REST in ω.
        let d_blend = 6.0 * x * (1.0 - x) * R / REST;
        // Forward difference with Δx = 1e-6 REST / 2r · r / REST = 5e-7: truncation
        // |blend''/blend'| Δx / 2 ≤ 1e-6 relative at these x; 1e-5 bounds it.
        for k in [0, 3] {
            let want = d_blend * full[k];
            assert!(
                (s[k] - want).abs() < 1e-5 * want.abs(),
                "x {x}, output {k}: {} vs {want}",
                s[k]
            );
        }
        // The vertical load does not depend on the blend at slip 0; no lateral force.
        assert_eq!([s[1], s[2]], [0.0, 0.0], "x {x}");
        // Check the blend it was derived from: C¹ smoothstep, 1 at the rest speed.
        assert_eq!(rest_blend(1.0), 1.0);
    }
}

#[test]
fn driving_slopes_match_a_central_difference_and_resist_the_slip() {
    let m = model("lete-sand", None);
    // Type-E's drive: rω = 0.285 m/s at 15 % slip (its mean slip), side-slipping at 2°.
    let at = input(0.285 * 0.85, 0.285, 0.285 * 0.85 * 2f64.to_radians().tan());
    for (axis, change) in directions().iter().enumerate() {
        let fd = slope(&m, &at, change);
        // A central difference at 1e-4 of the speed: truncation ~ f''' h² / 6 ~ 1e-8 of the
        // slope, while the forward difference's f'' h / 2 is ~ 1e-6; 1e-4 of the largest
        // output's slope bounds both, and a wrong factor or sign is off by O(1).
        let h = 1e-4 * 0.285;
        let (hi, lo) = (
            outputs(&m, &at.moved(change, h)),
            outputs(&m, &at.moved(change, -h)),
        );
        let scale = fd.iter().fold(0.0f64, |a, s| a.max(s.abs()));
        for k in 0..4 {
            let central = (hi[k] - lo[k]) / (2.0 * h);
            assert!(
                (fd[k] - central).abs() < 1e-4 * scale,
                "direction {axis}, output {k}: {} vs {central}",
                fd[k]
            );
        }
        // A passive contact resists each slip velocity: the diagonal slope is negative.
        let diagonal = [fd[0], fd[1], fd[3]][axis];
        assert!(diagonal < 0.0, "direction {axis}: {diagonal}");
    }
}

#[test]
fn next_to_zero_side_slip_the_slope_is_not_the_side_bulldozing_jump() {
    // A soil with a density switches Hegedus side bulldozing on at any slip angle ≠ 0
    // (crate::wong_reece): the lateral force jumps at v_y = 0 by twice that force.
    let m = model("lete-sand", Some(1600.0));
    let (v, u) = (0.285 * 0.85, 0.285);
    let jump = outputs(&m, &input(v, u, -1e-12))[1] - outputs(&m, &input(v, u, 1e-12))[1];
    assert!(jump > 1.0, "side bulldozing: {jump} N");
    let lateral = directions()[1];
    // At v_y just below the difference's step (1e-6 × 0.285 m/s), on either side, the slope is
    // that of the side slip (within 1 % of it at 1e-4 m/s), not jump / step ~ 1e7 N·s/m.
    for side in [1.0, -1.0] {
        let near = slope(&m, &input(v, u, side * 1e-7), &lateral)[1];
        let away = slope(&m, &input(v, u, side * 1e-4), &lateral)[1];
        assert!(near < 0.0, "side {side}: {near}");
        assert!(
            (near / away - 1.0).abs() < 0.01,
            "side {side}: {near} vs {away} N·s/m"
        );
    }
}
