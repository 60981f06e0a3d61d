//! The foot of the perpendicular from a point onto a height field z = h(x, y), by Newton in the
//! field's own two parameters, reading only the height jet (h, ∇h, ∇²h) at each iterate.
//!
//! The foot is a stationary point of `½ |g(x, y) − c|²`, `g = (x, y, h)`: its gradient
//! `F = ((g − c)·g_x, (g − c)·g_y)`, with `g_x = (1, 0, h_x)`, `g_y = (0, 1, h_y)`, is
//! `F = (x − c_x + e h_x, y − c_y + e h_y)`, `e = h − c_z`, and its Hessian is
//! `J = I + ∇h ∇hᵀ + e ∇²h` (symmetric). These are the tangent components of `g − c` on the
//! tangents `g_x`, `g_y` instead of the Gauss frame's unit axes (the general foot,
//! [`super::point_foot`]), so the root is the same and so is Newton's quadratic convergence; an
//! iterate needs no frame, no frame derivatives and no curvature. J is positive definite at the
//! foot exactly where the point is nearer than the focal distance of every principal curvature,
//! the pair's relative-curvature condition for a sphere centred there.
//!
//! Steps are limited to `max_step_m` and convergence is the projection's step tolerance on the
//! step's physical length `|s_x g_x + s_y g_y|`. Past convergence at most [`POLISH`] more
//! steps (each below the tolerance) look for a settled point, where a step moves no bit: from
//! it Newton returns it again, bit for bit, so a caller whose next warm start is that point may
//! keep the answer (a step below the tolerance that still moves a bit changes the answer by
//! rounding only). The local geometry is then evaluated once, at the answer, from its jet.

use super::closest_point::ProjectionOptions;
use super::point_foot::{same_bits, step_scale};
use crate::LocalGeometry;
use crate::jet::HeightJet;
use crate::shapes::EnvironmentSurface;
use crate::surface::Surface;
use nalgebra::Vector3;

/// Steps below the tolerance taken, after the first, in search of a settled point: each such
/// step moves the answer by rounding (the tolerance is 1e-12 m; the steps there are ~1e-16 m),
/// so a settled answer is as converged as the first, and the next evaluation adopts it instead
/// of solving again.
const POLISH: usize = 2;

/// A height field's jet at parameters `uv` (normalised into its domain), kept by a caller
/// whose next warm start is `uv`: the jet is a pure function of the field and the parameters'
/// bits, so Newton starting there need not evaluate it again.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FootJet {
    /// The parameters (x, y) \[m\].
    pub uv: [f64; 2],
    /// The field's height jet there.
    pub jet: HeightJet,
}

/// The foot from `c` on the height field `env` (a terrain: `None` for an obstacle), by Newton
/// from `uv1`, reading `known`'s jet instead of evaluating it where the parameters have its
/// bits: the local geometry there, whether it is settled, and the jet at the answer. `None` if
/// Newton does not converge, meets a singular Hessian or leaves the field's domain.
pub(super) fn height_field_foot(
    env: &EnvironmentSurface,
    c: Vector3<f64>,
    uv1: [f64; 2],
    known: Option<&FootJet>,
    opts: &ProjectionOptions,
) -> Option<(LocalGeometry, bool, FootJet)> {
    let (dom, name) = (env.domain(), env.name());
    let mut uv = uv1;
    let mut below_tolerance = 0;
    for _ in 0..opts.max_iterations + POLISH {
        let at = [
            dom.u.normalize(uv[0], name, "u").ok()?,
            dom.v.normalize(uv[1], name, "v").ok()?,
        ];
        let jet = match known {
            Some(k) if same_bits(k.uv, at) => k.jet,
            _ => env.height_jet(at[0], at[1])?,
        };
        let (next, len) = height_step(c, at, &jet, opts)?;
        if len < opts.step_tolerance_m {
            let settled = same_bits(next, at);
            if settled || below_tolerance == POLISH {
                let g = LocalGeometry::outward_from_jet(
                    env,
                    at[0],
                    at[1],
                    &jet.surface_jet(at[0], at[1]),
                );
                return Some((g.ok()?, settled, FootJet { uv: at, jet }));
            }
            below_tolerance += 1;
        }
        uv = next;
    }
    None
}

/// One Newton step from `at`, whose height jet is `jet`: the next parameters and the step's
/// physical length before the `max_step_m` limit. `None` for a singular Hessian or a
/// non-finite step.
fn height_step(
    c: Vector3<f64>,
    at: [f64; 2],
    jet: &HeightJet,
    opts: &ProjectionOptions,
) -> Option<([f64; 2], f64)> {
    let [hx, hy] = jet.gradient;
    let [hxx, hxy, hyy] = jet.hessian;
    let e = jet.h_m - c.z;
    let f = [at[0] - c.x + e * hx, at[1] - c.y + e * hy];
    let (j00, j01, j11) = (
        1.0 + hx * hx + e * hxx,
        hx * hy + e * hxy,
        1.0 + hy * hy + e * hyy,
    );
    let det = j00 * j11 - j01 * j01;
    let s = [
        (j01 * f[1] - j11 * f[0]) / det,
        (j01 * f[0] - j00 * f[1]) / det,
    ];
    let rise = hx * s[0] + hy * s[1];
    let len = (s[0] * s[0] + s[1] * s[1] + rise * rise).sqrt();
    if !len.is_finite() {
        return None;
    }
    let scale = step_scale(len, opts);
    Some(([at[0] + s[0] * scale, at[1] + s[1] * scale], len))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dem::{ElevationMap, HeightGrid};
    use crate::terrain::{GaussianHill, GaussianHills, Sinusoid};

    /// A DEM of `h` sampled on a 41 × 41 grid of 0.1 m from (−2, −2).
    fn dem_of(h: impl Fn(f64, f64) -> f64) -> EnvironmentSurface {
        let n = 41;
        let (x0, dx) = (-2.0, 0.1);
        let heights_m = (0..n * n)
            .map(|k| h(x0 + (k % n) as f64 * dx, x0 + (k / n) as f64 * dx))
            .collect();
        let grid = HeightGrid {
            nx: n,
            ny: n,
            x0_m: x0,
            y0_m: x0,
            dx_m: dx,
            dy_m: dx,
            heights_m,
        };
        EnvironmentSurface::Dem(ElevationMap::new(&grid, "test").unwrap())
    }

    #[test]
    fn on_a_tilted_plane_given_as_a_dem_the_foot_is_the_closed_form() {
        // Analytic: the bicubic spline reproduces a linear field exactly, and the foot of c on
        // the plane h = h₀ + a x + b y is c − ((c − (0, 0, h₀))·n) n, n = (−a, −b, 1)/|…|.
        // The answer is the Newton's to its tolerance (1e-12 m) and the DEM's rounding.
        let (h0, a, b) = (0.1, 0.3, -0.2);
        let env = dem_of(|x, y| h0 + a * x + b * y);
        let n = Vector3::new(-a, -b, 1.0).normalize();
        let opts = ProjectionOptions::default();
        for c in [
            Vector3::new(0.3, -0.4, 0.6),
            Vector3::new(-1.1, 0.7, 0.2),
            Vector3::new(0.5, 0.5, 0.05),
        ] {
            let foot = c - (c - Vector3::new(0.0, 0.0, h0)).dot(&n) * n;
            let (g, _, _) = height_field_foot(&env, c, [c.x, c.y], None, &opts).unwrap();
            assert!((g.p - foot).norm() < 1e-12, "{c}: {} vs {foot}", g.p);
            assert!((g.normal() - n).norm() < 1e-12);
        }
    }

    #[test]
    fn on_a_paraboloid_given_as_a_dem_the_foot_is_where_the_point_was_placed_along_the_normal() {
        // Analytic: the bicubic spline reproduces h = k (x² + y²) exactly; a point placed at
        // distance s < 1/κ_max = 1/(2k) along the normal at a surface point has that point as
        // its foot. Tolerance: Newton's 1e-12 m and the spline's rounding.
        let k = 0.4;
        let env = dem_of(|x, y| k * (x * x + y * y));
        let opts = ProjectionOptions::default();
        for (x, y, s) in [
            (0.3, -0.2, 0.14),
            (-0.8, 0.5, 0.3),
            (1.1, 1.0, -0.05),
            (0.0, 0.0, 1.0),
        ] {
            let p = Vector3::new(x, y, k * (x * x + y * y));
            let n = Vector3::new(-2.0 * k * x, -2.0 * k * y, 1.0).normalize();
            let c = p + s * n;
            let (g, _, _) =
                height_field_foot(&env, c, [c.x + 0.02, c.y - 0.03], None, &opts).unwrap();
            assert!((g.p - p).norm() < 1e-12, "({x}, {y}, {s}): {} vs {p}", g.p);
        }
    }

    #[test]
    fn agrees_with_the_gauss_frame_newton_and_settles() {
        // Second algorithm: the general foot's Newton on the Gauss frame's axes (as for an
        // obstacle), from the same warm starts 3 cm off, over a corrugation, a hill and a DEM
        // of the hill. Both stop below a 1e-12 m step; their answers agree to that. Most
        // answers are settled, and a settled one comes back bit for bit from itself.
        let hill = |x: f64, y: f64| 0.08 * (-((x - 0.2).powi(2) + (y + 0.1).powi(2)) / 0.32).exp();
        let envs = [
            EnvironmentSurface::Sinusoid(Sinusoid {
                amplitude_m: 0.05,
                wavelength_m: 1.3,
                azimuth_rad: 0.4,
                phase_rad: 0.2,
            }),
            EnvironmentSurface::GaussianHills(GaussianHills {
                base_m: 0.0,
                hills: vec![GaussianHill {
                    centre_m: [0.2, -0.1],
                    height_m: 0.08,
                    sigma_m: 0.4,
                }],
            }),
            dem_of(hill),
        ];
        let opts = ProjectionOptions::default();
        let (mut settled, mut total) = (0, 0);
        for env in &envs {
            for i in 0..40 {
                let t = i as f64;
                let c = Vector3::new(
                    (t * 0.37).sin(),
                    (t * 0.21).cos() - 0.2,
                    0.1 + 0.03 * (t * 0.5).sin(),
                );
                let warm = [c.x + 0.03, c.y - 0.03];
                let (a, is_settled, jet) = height_field_foot(env, c, warm, None, &opts).unwrap();
                let (b, _) = super::super::point_foot::frame_foot(env, c, warm, &opts).unwrap();
                assert!((a.p - b.p).norm() < 1e-12, "{env:?} from {c}");
                assert!((a.normal() - b.normal()).norm() < 1e-12);
                assert_eq!(jet.uv, a.uv);
                total += 1;
                if is_settled {
                    settled += 1;
                    let again = height_field_foot(env, c, a.uv, None, &opts).unwrap();
                    assert_eq!(again, (a, true, jet), "{env:?} from {c}");
                }
            }
        }
        assert!(
            settled * 10 > total * 9,
            "only {settled} of {total} answers settled"
        );
    }

    #[test]
    fn a_known_jet_changes_no_bit_and_is_read_only_at_its_own_parameters() {
        // The answer and its jet from a warm start, then the next solve (the centre moved
        // 50 µm, as in one rover step) with that jet known: the same bits as evaluating it, and
        // a jet known at other parameters (here a wrong one) is never read.
        let env = dem_of(|x, y| 0.05 * (2.0 * x).sin() * (1.5 * y).cos());
        let opts = ProjectionOptions::default();
        for c in [Vector3::new(0.3, -0.4, 0.2), Vector3::new(-1.0, 0.6, 0.15)] {
            let (first, _, jet) = height_field_foot(&env, c, [c.x, c.y], None, &opts).unwrap();
            let moved = c + Vector3::new(5e-5, -2e-5, 1e-6);
            let fresh = height_field_foot(&env, moved, first.uv, None, &opts).unwrap();
            let memo = height_field_foot(&env, moved, first.uv, Some(&jet), &opts).unwrap();
            assert_eq!(memo, fresh);
            let elsewhere = FootJet {
                uv: [first.uv[0] + 1e-3, first.uv[1]],
                jet: HeightJet {
                    h_m: 5.0,
                    ..jet.jet
                },
            };
            let ignored = height_field_foot(&env, moved, first.uv, Some(&elsewhere), &opts);
            assert_eq!(ignored.unwrap(), fresh);
        }
    }

    #[test]
    fn off_the_dem_or_on_an_obstacle_there_is_no_foot() {
        let env = dem_of(|x, y| 0.1 * x * y);
        let opts = ProjectionOptions::default();
        let off = height_field_foot(&env, Vector3::new(2.5, 0.0, 0.2), [2.5, 0.0], None, &opts);
        assert!(off.is_none());
        let rock =
            EnvironmentSurface::Obstacle(crate::obstacle::Superellipsoid::sphere(0.2).unwrap());
        let c = Vector3::new(0.0, 0.0, 0.5);
        assert!(height_field_foot(&rock, c, [0.0, 0.0], None, &opts).is_none());
    }
}
