//! The foot of the perpendicular from a point onto an environment surface: the closest point
//! of a terrain or obstacle to a sphere's centre, shared by sphere wheels
//! ([`super::sphere_contact`]) and by the contact spheres of other bodies.
//!
//! On a plane the foot is in closed form; on any other surface Newton finds it from a warm
//! start, evaluating only the environment's local geometry. A point's distance to the surface
//! along the outward normal at the foot is then `(c − foot)·n` (negative inside).

use super::closest_point::ProjectionOptions;
use super::height_field_foot::{FootJet, height_field_foot};
use crate::LocalGeometry;
use crate::shapes::EnvironmentSurface;
use crate::terrain::InclinedPlane;
use nalgebra::{Matrix2, Vector2, Vector3};

/// The foot of the perpendicular from a point, in the surface's frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Foot {
    /// Surface parameters of the foot (the next warm start).
    pub uv: [f64; 2],
    /// The foot \[m\].
    pub point: Vector3<f64>,
    /// The outward unit normal there.
    pub normal: Vector3<f64>,
    /// A unit tangent there: the Gauss frame's x axis on curved surfaces, the projected x axis
    /// of the frame on planes.
    pub tangent_x: Vector3<f64>,
}

/// The foot from `c` onto `env`: in closed form on planes, by Newton elsewhere from `warm_uv`,
/// or without one from [`cold_start`]. `None` if Newton does not converge or leaves the
/// surface's domain.
pub fn point_foot(
    env: &EnvironmentSurface,
    c: Vector3<f64>,
    warm_uv: Option<[f64; 2]>,
    opts: &ProjectionOptions,
) -> Option<Foot> {
    let plane = |gradient: (f64, f64, f64)| {
        let (uv, normal) = plane_foot(c, gradient);
        let point = c - (c - Vector3::new(0.0, 0.0, gradient.0)).dot(&normal) * normal;
        let x = Vector3::x();
        Foot {
            uv,
            point,
            normal,
            tangent_x: (x - normal * normal.dot(&x)).normalize(),
        }
    };
    match env {
        EnvironmentSurface::Plane(p) => Some(plane((p.height_m, 0.0, 0.0))),
        EnvironmentSurface::InclinedPlane(p) => Some(plane(inclined_gradient(p))),
        _ => {
            let start = warm_uv.unwrap_or_else(|| cold_start(env, c));
            let (g, _, _) = foot_by_newton(env, c, start, None, opts)?;
            Some(Foot {
                uv: g.uv,
                point: g.p,
                normal: g.normal(),
                tangent_x: g.x_axis(),
            })
        }
    }
}

/// Whether the foot on `env` is in closed form (planes), so that neither it nor a sphere wheel's
/// closest pair ([`super::sphere_contact`]) depends on the warm start.
pub fn foot_in_closed_form(env: &EnvironmentSurface) -> bool {
    matches!(
        env,
        EnvironmentSurface::Plane(_) | EnvironmentSurface::InclinedPlane(_)
    )
}

/// A start for Newton from nothing but the point: a height field's parameters are (x, y), so
/// the point's own; a star-shaped obstacle's are the angles of the point's direction from its
/// centre (exact on a sphere).
pub fn cold_start(env: &EnvironmentSurface, c: Vector3<f64>) -> [f64; 2] {
    match env {
        EnvironmentSurface::Obstacle(_) => {
            // d = (cos θ cos φ, sin θ, cos θ sin φ) (see the superellipsoid's parametrisation).
            let n = c.norm();
            if n > 0.0 {
                [(c.y / n).clamp(-1.0, 1.0).asin(), c.z.atan2(c.x)]
            } else {
                [0.0, 0.0]
            }
        }
        _ => [c.x, c.y],
    }
}

/// The foot of the perpendicular from `c` on the plane `h = h0 + gx x + gy y`, and the plane's
/// outward normal.
pub(super) fn plane_foot(
    c: Vector3<f64>,
    (h0, gx, gy): (f64, f64, f64),
) -> ([f64; 2], Vector3<f64>) {
    let n = Vector3::new(-gx, -gy, 1.0).normalize();
    let foot = c - (c - Vector3::new(0.0, 0.0, h0)).dot(&n) * n;
    ([foot.x, foot.y], n)
}

/// The foot from `c` by Newton from `uv1`: on a height field in its own parameters from the
/// height jet alone ([`height_field_foot`]), on an obstacle on the Gauss frame ([`frame_foot`]).
/// Returns the local geometry at the foot, and whether it is settled: Newton started from the
/// foot's own parameters would return this same geometry, bit for bit (so a caller whose next
/// warm start is the foot may keep the answer).
/// On a height field `known` is a jet Newton may read instead of evaluating it (where the
/// parameters have its bits), and the jet at the answer comes back with it.
pub(super) fn foot_by_newton(
    env: &EnvironmentSurface,
    c: Vector3<f64>,
    uv1: [f64; 2],
    known: Option<&FootJet>,
    opts: &ProjectionOptions,
) -> Option<(LocalGeometry, bool, Option<FootJet>)> {
    match env {
        EnvironmentSurface::Obstacle(_) => {
            frame_foot(env, c, uv1, opts).map(|(g, settled)| (g, settled, None))
        }
        _ => height_field_foot(env, c, uv1, known, opts)
            .map(|(g, settled, jet)| (g, settled, Some(jet))),
    }
}

/// Newton on `r = (x₁·D, y₁·D) = 0`, `D = c − g₁`: the first two rows of the projection's
/// system with the sphere's centre in place of its surface point, so its Jacobian (from the
/// same AD frame derivatives) is `∂ₖx₁·D − x₁·∂ₖg₁`, `∂ₖy₁·D − y₁·∂ₖg₁`. Steps are limited to
/// `max_step_m` and convergence is the projection's step tolerance. Returns what
/// [`foot_by_newton`] returns.
pub(super) fn frame_foot(
    env: &EnvironmentSurface,
    c: Vector3<f64>,
    uv1: [f64; 2],
    opts: &ProjectionOptions,
) -> Option<(LocalGeometry, bool)> {
    let mut uv = uv1;
    for _ in 0..opts.max_iterations {
        let g = LocalGeometry::outward(env, uv[0], uv[1]).ok()?;
        let (next, len) = foot_step(c, uv, &g, opts)?;
        if len < opts.step_tolerance_m {
            if same_bits(next, uv) {
                // The last step moved no parameter: the geometry there is this one, and from
                // its own parameters (these, unless a periodic one wrapped) Newton stops here.
                let settled = if same_bits(uv, g.uv) {
                    g.outward_again(env)
                } else {
                    settled(env, c, &g, opts)
                };
                return Some((g, settled));
            }
            let at = LocalGeometry::outward(env, next[0], next[1]).ok()?;
            return Some((at, settled(env, c, &at, opts)));
        }
        uv = next;
    }
    None
}

/// One Newton step of the foot from the parameters `uv`, whose geometry is `g`: the next
/// parameters and the step's physical length before the `max_step_m` limit. `None` for a
/// singular Jacobian or a non-finite step.
fn foot_step(
    c: Vector3<f64>,
    uv: [f64; 2],
    g: &LocalGeometry,
    opts: &ProjectionOptions,
) -> Option<([f64; 2], f64)> {
    let d = c - g.p;
    let (x, y) = (g.x_axis(), g.y_axis());
    let r = Vector2::new(x.dot(&d), y.dot(&d));
    let j = Matrix2::new(
        g.dx[0].dot(&d) - x.dot(&g.tangent[0]),
        g.dx[1].dot(&d) - x.dot(&g.tangent[1]),
        g.dy[0].dot(&d) - y.dot(&g.tangent[0]),
        g.dy[1].dot(&d) - y.dot(&g.tangent[1]),
    );
    let step = j.lu().solve(&(-r))?;
    let len = (g.tangent[0] * step[0] + g.tangent[1] * step[1]).norm();
    if !len.is_finite() {
        return None;
    }
    let ds = g.to_uv(step * step_scale(len, opts));
    Some(([uv[0] + ds[0], uv[1] + ds[1]], len))
}

/// Whether Newton from the parameters of `g`, the geometry at a foot, stops there at once:
/// the geometry it evaluates first is `g`, and its step is below tolerance and moves no bit.
fn settled(
    env: &EnvironmentSurface,
    c: Vector3<f64>,
    g: &LocalGeometry,
    opts: &ProjectionOptions,
) -> bool {
    g.outward_again(env)
        && foot_step(c, g.uv, g, opts)
            .is_some_and(|(next, len)| len < opts.step_tolerance_m && same_bits(next, g.uv))
}

/// The factor that limits a Newton step of physical length `len` to `max_step_m`.
pub(super) fn step_scale(len: f64, opts: &ProjectionOptions) -> f64 {
    if len > opts.max_step_m {
        opts.max_step_m / len
    } else {
        1.0
    }
}

pub(super) fn same_bits(a: [f64; 2], b: [f64; 2]) -> bool {
    a[0].to_bits() == b[0].to_bits() && a[1].to_bits() == b[1].to_bits()
}

/// `(h0, ∂h/∂x, ∂h/∂y)` of an inclined plane.
pub(super) fn inclined_gradient(p: &InclinedPlane) -> (f64, f64, f64) {
    let t = p.slope_rad.tan();
    let (s, c) = p.downhill_azimuth_rad.sin_cos();
    (p.height_m, -t * c, -t * s)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::obstacle::Superellipsoid;
    use crate::terrain::{Plane, Sinusoid};

    #[test]
    fn the_foot_on_a_sphere_obstacle_is_along_the_radius() {
        // Analytic: from c, the closest point of a sphere of radius R at the origin is R c/|c|,
        // at distance |c| − R, outside and inside; Newton's step tolerance is 1e-12 m.
        let env = EnvironmentSurface::Obstacle(Superellipsoid::sphere(0.3).unwrap());
        let opts = ProjectionOptions::default();
        for c in [
            Vector3::new(0.5, 0.1, 0.2),
            Vector3::new(-0.1, 0.05, 0.2),
            Vector3::new(0.0, -0.2, -0.6),
        ] {
            let f = point_foot(&env, c, None, &opts).unwrap();
            assert!((f.point - 0.3 * c.normalize()).norm() < 1e-10, "{c}");
            assert!(((c - f.point).dot(&f.normal) - (c.norm() - 0.3)).abs() < 1e-10);
            assert!(f.tangent_x.dot(&f.normal).abs() < 1e-12);
        }
    }

    #[test]
    fn the_foot_is_where_the_point_looks_along_the_normal() {
        // Defining property on a sinusoid (Newton from the point's own (x, y)) and a tilted
        // plane (closed form): c − foot is along the normal there.
        let opts = ProjectionOptions::default();
        let envs = [
            EnvironmentSurface::Sinusoid(Sinusoid {
                amplitude_m: 0.05,
                wavelength_m: 1.3,
                azimuth_rad: 0.4,
                phase_rad: 0.2,
            }),
            EnvironmentSurface::InclinedPlane(InclinedPlane {
                slope_rad: 0.3,
                downhill_azimuth_rad: 1.0,
                height_m: 0.1,
            }),
            EnvironmentSurface::Plane(Plane { height_m: -0.2 }),
        ];
        for env in envs {
            for c in [Vector3::new(0.3, -0.2, 0.25), Vector3::new(1.1, 0.4, -0.01)] {
                let f = point_foot(&env, c, None, &opts).unwrap();
                let d = c - f.point;
                assert!((d - f.normal * d.dot(&f.normal)).norm() < 1e-10, "{env:?}");
                assert!(f.tangent_x.dot(&f.normal).abs() < 1e-12);
            }
        }
    }
}
