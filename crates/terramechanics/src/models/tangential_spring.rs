//! Kelvin-Voigt contact springs with sliding anchors (seed eqs. 4 and 5).
//!
//! Normal: `Fn = kn z + dn ż` (seed eq. 4), never pulling. Tangential: `F = −(ks y + ds ẏ)`
//! (seed eq. 5), where `y` is the extension of a spring between the wheel's contact point and an
//! anchor on the ground. When the force would exceed the capacity the anchor slides so the
//! force stays on the limit: per axis for the seed's decoupled model, on the force norm for
//! isotropic Coulomb friction.

/// Stiffness and damping of one Kelvin-Voigt element.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KelvinVoigt {
    /// Stiffness [N/m].
    pub stiffness_n_per_m: f64,
    /// Damping [N·s/m].
    pub damping_n_s_per_m: f64,
}

/// How the force limit couples the two tangential directions.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Coupling {
    /// Each axis limited separately (the seed's hybrid model, section 3.4 and C.2.1).
    PerAxis,
    /// The force vector limited in norm (Coulomb's friction circle).
    Isotropic,
}

/// The normal force [N] and the power it dissipates [W] at penetration `z` and rate `ż`.
///
/// Dissipation = power delivered `Fn ż` minus the rate of stored energy `kn z ż`; it equals
/// `dn ż²` while the force is positive and stays ≥ 0 when the no-pull clamp is active.
pub fn normal(kv: KelvinVoigt, z: f64, z_rate: f64) -> (f64, f64) {
    if z <= 0.0 {
        return (0.0, 0.0);
    }
    let f = (kv.stiffness_n_per_m * z + kv.damping_n_s_per_m * z_rate).max(0.0);
    (f, f * z_rate - kv.stiffness_n_per_m * z * z_rate)
}

/// Tangential forces [N] for spring extension `y` and slip velocity `v`, limited by `capacity`,
/// and whether each axis is on its limit.
pub fn tangential(
    kv: KelvinVoigt,
    y: [f64; 2],
    v: [f64; 2],
    capacity_n: f64,
    coupling: Coupling,
) -> ([f64; 2], [bool; 2]) {
    let cap = capacity_n.max(0.0);
    let mut f = [0.0; 2];
    for a in 0..2 {
        f[a] = -(kv.stiffness_n_per_m * y[a] + kv.damping_n_s_per_m * v[a]);
    }
    match coupling {
        Coupling::PerAxis => {
            let mut sat = [false; 2];
            for a in 0..2 {
                if f[a].abs() > cap {
                    f[a] = cap * f[a].signum();
                    sat[a] = true;
                }
            }
            (f, sat)
        }
        Coupling::Isotropic => {
            if clearly_inside(f, cap) {
                return (f, [false; 2]);
            }
            let norm = f[0].hypot(f[1]);
            if norm > cap {
                let s = if norm > 0.0 { cap / norm } else { 0.0 };
                ([f[0] * s, f[1] * s], [true; 2])
            } else {
                (f, [false; 2])
            }
        }
    }
}

/// The power dissipated by the tangential springs [W]: `−F·v − ks y·ẏ`, with `ẏ = v` on a
/// sticking axis and `ẏ = 0` on a sliding one (its anchor moves with the wheel).
pub fn tangential_dissipation(
    kv: KelvinVoigt,
    y: [f64; 2],
    v: [f64; 2],
    f: [f64; 2],
    saturated: [bool; 2],
) -> f64 {
    (0..2)
        .map(|a| {
            let y_rate = if saturated[a] { 0.0 } else { v[a] };
            -f[a] * v[a] - kv.stiffness_n_per_m * y[a] * y_rate
        })
        .sum()
}

/// Slides the anchor so that the spring force alone respects the capacity: the extension is
/// clamped to `capacity / ks` (per axis, or in norm for isotropic Coulomb friction).
pub fn slide_anchor(kv: KelvinVoigt, y: &mut [f64; 2], capacity_n: f64, coupling: Coupling) {
    let cap_y = capacity_n.max(0.0) / kv.stiffness_n_per_m;
    match coupling {
        Coupling::PerAxis => {
            for ya in y.iter_mut() {
                *ya = ya.clamp(-cap_y, cap_y);
            }
        }
        Coupling::Isotropic => {
            if clearly_inside(*y, cap_y) {
                return;
            }
            let norm = y[0].hypot(y[1]);
            if norm > cap_y {
                let s = cap_y / norm;
                y[0] *= s;
                y[1] *= s;
            }
        }
    }
}

/// Whether `(a, b)` is so far inside the circle of radius `cap` that `hypot(a, b) > cap` is
/// certainly false, decided on the squares without `hypot`'s cost. The margin, a relative 1e-9
/// of `cap²`, is far above the squares' rounding (a few 1e-16 relative) and `hypot`'s (one
/// ulp); `cap > 1e-100` keeps `cap²` a normal number far above what underflow can take from the
/// sum of squares. NaN or an overflowing square compares false: `hypot` decides.
fn clearly_inside([a, b]: [f64; 2], cap: f64) -> bool {
    cap > 1e-100 && a * a + b * b < (cap * cap) * (1.0 - 1e-9)
}

#[cfg(test)]
mod tests {
    use super::*;

    const KV: KelvinVoigt = KelvinVoigt {
        stiffness_n_per_m: 1e5,
        damping_n_s_per_m: 1e3,
    };

    proptest::proptest! {
        /// The squares' shortcut never keeps a force `hypot` would cap: at radii within a few
        /// 1e-9 of the limit (on both sides of the margin) and within rounding of it, over
        /// magnitudes from 1e-120 to 1e120 and all directions.
        #[test]
        fn the_squares_never_contradict_hypot(
            angle in -4.0f64..4.0,
            log_cap in -120.0f64..120.0,
            rel in proptest::prop_oneof![-5e-9f64..5e-9, -1e-15f64..1e-15],
        ) {
            let cap = 10f64.powf(log_cap);
            let r = cap * (1.0 + rel);
            let f = [r * angle.cos(), r * angle.sin()];
            if clearly_inside(f, cap) {
                proptest::prop_assert!(f[0].hypot(f[1]) <= cap);
            }
        }
    }

    #[test]
    fn the_squares_decide_well_inside_and_leave_the_rest_to_hypot() {
        assert!(clearly_inside([3.0, 4.0], 5.0 * (1.0 + 2e-9)));
        assert!(!clearly_inside([3.0, 4.0], 5.0));
        // Within the margin `hypot` decides, even where the squares alone would not cap.
        assert!(!clearly_inside([3.0, 4.0], 5.0 * (1.0 + 1e-12)));
        assert!(!clearly_inside([f64::NAN, 0.0], 1.0));
        assert!(!clearly_inside([1e200, 0.0], f64::INFINITY));
        assert!(!clearly_inside([0.0, 0.0], 1e-101));
        // The capped force is unchanged by the shortcut: sliding and sticking springs.
        let (f, sat) = tangential(KV, [0.01, -0.02], [0.3, 0.1], 1e9, Coupling::Isotropic);
        assert_eq!(
            (f, sat),
            (
                [-(1e5 * 0.01 + 1e3 * 0.3), -(1e5 * -0.02 + 1e3 * 0.1)],
                [false; 2]
            )
        );
    }

    #[test]
    fn normal_force_is_kelvin_voigt_and_never_pulls() {
        let (f, p) = normal(KV, 0.01, 0.1);
        assert!((f - (1e3 + 1e2)).abs() < 1e-9);
        assert!((p - 1e3 * 0.01).abs() < 1e-9); // dn ż² = 1000 × 0.01
        let (f, p) = normal(KV, 0.001, -1.0); // fast rebound: clamp active
        assert_eq!(f, 0.0);
        assert!(p > 0.0);
    }

    #[test]
    fn sticking_spring_dissipates_only_in_its_damper() {
        let y = [1e-3, -2e-3];
        let v = [0.01, 0.02];
        let (f, sat) = tangential(KV, y, v, 1e9, Coupling::PerAxis);
        let p = tangential_dissipation(KV, y, v, f, sat);
        assert!((p - KV.damping_n_s_per_m * (0.01f64.powi(2) + 0.02f64.powi(2))).abs() < 1e-9);
    }

    #[test]
    fn sliding_force_sits_on_the_capacity_and_dissipates_f_times_v() {
        let (f, sat) = tangential(KV, [0.1, 0.0], [0.5, 0.0], 200.0, Coupling::Isotropic);
        assert!((f[0] + 200.0).abs() < 1e-9 && sat[0]);
        let p = tangential_dissipation(KV, [0.1, 0.0], [0.5, 0.0], f, sat);
        assert!((p - 100.0).abs() < 1e-9);
    }

    #[test]
    fn sliding_the_anchor_clamps_to_the_limit() {
        // An extension of v dt = 1.0 × 0.01 m, beyond the 50 N / ks the capacity allows.
        let mut y = [0.01, 0.0];
        slide_anchor(KV, &mut y, 50.0, Coupling::PerAxis);
        assert!((y[0] - 50.0 / 1e5).abs() < 1e-15);
    }
}
