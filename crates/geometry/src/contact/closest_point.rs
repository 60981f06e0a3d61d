//! Closest-point projection by Newton's method (tracking method b, and the refinement step of
//! the initial contact).
//!
//! Unknowns: the frame-ordered parameters σ₁, σ₂ of both surfaces. Equations (the stationarity
//! conditions of seed B.17, written so that they stay regular at touching, d = 0, and under
//! overlap, d < 0, where ‖D‖ itself is not differentiable or not minimal):
//!
//! ```text
//! r = ( x₁·D, y₁·D, x₁·z₂, y₁·z₂ ) = 0,   D = g₂ − g₁ (in frame 1)
//! ```
//! i.e. D is normal to surface 1 and the normals are parallel; the branch z₂ = −z₁ is selected
//! afterwards. The Jacobian is exact, assembled from the AD frame derivatives:
//! `∂(x₁·D)/∂σ₁ₖ = ∂ₖx₁·D − x₁·∂ₖg₁`, `∂(x₁·D)/∂σ₂ₖ = x₁·∂ₖg₂`, `∂(x₁·z₂)/∂σ₁ₖ = ∂ₖx₁·z₂`,
//! `∂(x₁·z₂)/∂σ₂ₖ = x₁·∂ₖz₂` (and the same with y₁). At a solution its determinant vanishes
//! exactly when `K₁ + K̃₂ + d K̃₂K₁` is singular, the same matrix the contact equations invert.

use super::pair::{ContactSolution, PairGeometry, solution};
use crate::{GeometryError, Surface};
use nalgebra::{Matrix4, Vector4};
use roverdyn_spatial::Pose;

/// Newton options.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ProjectionOptions {
    /// Maximum Newton iterations.
    pub max_iterations: usize,
    /// Convergence: physical length of the last step on both surfaces \[m\].
    pub step_tolerance_m: f64,
    /// Largest physical step per iteration on either surface \[m\] (damping far from the solution).
    pub max_step_m: f64,
}

impl Default for ProjectionOptions {
    fn default() -> Self {
        ProjectionOptions {
            max_iterations: 50,
            step_tolerance_m: 1e-12,
            max_step_m: 0.05,
        }
    }
}

fn residual_and_jacobian(pg: &PairGeometry) -> (Vector4<f64>, Matrix4<f64>) {
    let (g1, g2) = (&pg.g1, &pg.g2);
    let d = g2.p - g1.p;
    let (x1, y1, n2) = (g1.x_axis(), g1.y_axis(), g2.normal());
    let r = Vector4::new(x1.dot(&d), y1.dot(&d), x1.dot(&n2), y1.dot(&n2));
    let mut j = Matrix4::zeros();
    for k in 0..2 {
        j[(0, k)] = g1.dx[k].dot(&d) - x1.dot(&g1.tangent[k]);
        j[(1, k)] = g1.dy[k].dot(&d) - y1.dot(&g1.tangent[k]);
        j[(2, k)] = g1.dx[k].dot(&n2);
        j[(3, k)] = g1.dy[k].dot(&n2);
        j[(0, 2 + k)] = x1.dot(&g2.tangent[k]);
        j[(1, 2 + k)] = y1.dot(&g2.tangent[k]);
        j[(2, 2 + k)] = x1.dot(&g2.dz[k]);
        j[(3, 2 + k)] = y1.dot(&g2.dz[k]);
    }
    (r, j)
}

/// Projects to the extremal-distance pair nearest to the warm start `(uv1, uv2)`.
///
/// Errors: a parameter leaves its domain (DEM edge, wheel pole), the Jacobian is singular
/// (relative curvature not positive), Newton does not converge, or it converges to the branch
/// with parallel (not opposite) normals.
pub fn project<S1: Surface + ?Sized, S2: Surface + ?Sized>(
    s1: &S1,
    s2: &S2,
    x_12: &Pose,
    uv1: [f64; 2],
    uv2: [f64; 2],
    opts: &ProjectionOptions,
) -> Result<ContactSolution, GeometryError> {
    project_settled(s1, s2, x_12, uv1, uv2, opts).map(|(s, _)| s)
}

/// [`project`], and whether its answer is settled: started from the answer's own parameters,
/// the projection returns the same pair bit for bit (its iteration count aside), so a caller
/// whose next warm start is the answer may keep it.
pub fn project_settled<S1: Surface + ?Sized, S2: Surface + ?Sized>(
    s1: &S1,
    s2: &S2,
    x_12: &Pose,
    uv1: [f64; 2],
    uv2: [f64; 2],
    opts: &ProjectionOptions,
) -> Result<(ContactSolution, bool), GeometryError> {
    let (mut uv1, mut uv2) = (uv1, uv2);
    let mut last = f64::INFINITY;
    for it in 0..opts.max_iterations {
        let pg = PairGeometry::eval(s1, s2, x_12, uv1, uv2)?;
        let (next1, next2, len) = newton_step(&pg, uv1, uv2, opts)?;
        last = len;
        if len < opts.step_tolerance_m {
            let moved = !(same_bits(next1, uv1) && same_bits(next2, uv2));
            // A last step that moved no parameter leaves the geometry as it is.
            let pg = if moved {
                PairGeometry::eval(s1, s2, x_12, next1, next2)?
            } else {
                pg
            };
            if pg.g1.normal().dot(&pg.g2.normal()) >= 0.0 {
                return Err(GeometryError::NoConvergence {
                    what: "projection (converged to parallel, not opposite, normals)",
                    iterations: it + 1,
                    residual: len,
                });
            }
            let sol = solution(&pg, it + 1);
            if sol.relative_curvature_min <= 0.0 {
                return Err(GeometryError::RelativeCurvature {
                    lambda_min: sol.relative_curvature_min,
                });
            }
            let settled = pg.g1.outward_again(s1)
                && pg.g2.outward_again(s2)
                && newton_step(&pg, pg.g1.uv, pg.g2.uv, opts).is_ok_and(|(n1, n2, l)| {
                    l < opts.step_tolerance_m && same_bits(n1, pg.g1.uv) && same_bits(n2, pg.g2.uv)
                });
            return Ok((sol, settled));
        }
        (uv1, uv2) = (next1, next2);
    }
    Err(GeometryError::NoConvergence {
        what: "closest-point projection",
        iterations: opts.max_iterations,
        residual: last,
    })
}

/// One Newton step from the parameters `(uv1, uv2)`, whose pair geometry is `pg`: the next
/// parameters and the step's physical length (the larger of the two surfaces') before the
/// `max_step_m` limit.
fn newton_step(
    pg: &PairGeometry,
    uv1: [f64; 2],
    uv2: [f64; 2],
    opts: &ProjectionOptions,
) -> Result<([f64; 2], [f64; 2], f64), GeometryError> {
    let (r, j) = residual_and_jacobian(pg);
    let step = j
        .lu()
        .solve(&(-r))
        .ok_or(GeometryError::RelativeCurvature {
            lambda_min: super::pair::relative_curvature_min(
                &pg.g1.curvature,
                &pg.g2.curvature,
                &pg.tangent_map(),
            ),
        })?;
    // Physical lengths of the steps on each surface: |∂g/∂σ · Δσ|.
    let l1 = (pg.g1.tangent[0] * step[0] + pg.g1.tangent[1] * step[1]).norm();
    let l2 = (pg.g2.tangent[0] * step[2] + pg.g2.tangent[1] * step[3]).norm();
    let len = l1.max(l2);
    if !len.is_finite() {
        return Err(GeometryError::NonFinite {
            what: "projection step",
        });
    }
    let scale = if len > opts.max_step_m {
        opts.max_step_m / len
    } else {
        1.0
    };
    let ds1 = pg.g1.to_uv(step.fixed_rows::<2>(0).into_owned() * scale);
    let ds2 = pg.g2.to_uv(step.fixed_rows::<2>(2).into_owned() * scale);
    Ok((
        [uv1[0] + ds1[0], uv1[1] + ds1[1]],
        [uv2[0] + ds2[0], uv2[1] + ds2[1]],
        len,
    ))
}

fn same_bits(a: [f64; 2], b: [f64; 2]) -> bool {
    a[0].to_bits() == b[0].to_bits() && a[1].to_bits() == b[1].to_bits()
}
