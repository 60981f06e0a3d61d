//! Shared types and the pair geometry evaluated in frame 1.

use crate::symmetric_eigen2::symmetric_eigenvalues;
use crate::{GeometryError, LocalGeometry, Surface};
use nalgebra::{Matrix2, Matrix3};
use roverdyn_spatial::Pose;

/// The six contact coordinates (seed §3.3), parameters in each surface's own (u, v) order.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ContactCoords {
    /// (u₁, v₁) on surface 1 (terrain / obstacle).
    pub uv1: [f64; 2],
    /// (u₂, v₂) on surface 2 (wheel).
    pub uv2: [f64; 2],
    /// Relative angle ψ between the Gauss frames \[rad\].
    pub psi_rad: f64,
    /// Signed distance d along the outward normal of surface 1 \[m\]; negative = overlap.
    pub distance_m: f64,
}

/// A solved contact pair.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactSolution {
    /// The contact coordinates.
    pub coords: ContactCoords,
    /// `X_1C1`: the outward Gauss frame of surface 1 at its point, in frame 1.
    pub frame1: Pose,
    /// `X_1C2`: the outward Gauss frame of surface 2 at its point, in frame 1.
    pub frame2: Pose,
    /// Smallest eigenvalue of the relative curvature sym(K₁ + K̃₂) \[1/m\] (> 0 required).
    pub relative_curvature_min: f64,
    /// Newton iterations used.
    pub iterations: usize,
    /// Surface 2's point in its own frame, where a closed form had it at hand (a sphere on a
    /// plane): the numbers `Surface::point` forms at `coords.uv2`.
    pub point2_own: Option<[f64; 3]>,
}

/// The outward geometry of both surfaces, with surface 2's quantities rotated into frame 1.
pub(crate) struct PairGeometry {
    pub g1: LocalGeometry,
    pub g2: LocalGeometry,
}

/// Re-expresses a local geometry in another frame (`x_ab` maps its frame into the target).
pub(crate) fn transformed(g: &LocalGeometry, x_ab: &Pose) -> LocalGeometry {
    let r = x_ab.rotation;
    let rv = |v: &nalgebra::Vector3<f64>| r * v;
    LocalGeometry {
        p: x_ab.transform_point(&g.p),
        tangent: [rv(&g.tangent[0]), rv(&g.tangent[1])],
        frame: r.matrix() * g.frame,
        dx: [rv(&g.dx[0]), rv(&g.dx[1])],
        dy: [rv(&g.dy[0]), rv(&g.dy[1])],
        dz: [rv(&g.dz[0]), rv(&g.dz[1])],
        ..*g
    }
}

impl PairGeometry {
    pub fn eval<S1: Surface + ?Sized, S2: Surface + ?Sized>(
        s1: &S1,
        s2: &S2,
        x_12: &Pose,
        uv1: [f64; 2],
        uv2: [f64; 2],
    ) -> Result<Self, GeometryError> {
        let g1 = LocalGeometry::outward(s1, uv1[0], uv1[1])?;
        Self::with_g1(g1, s2, x_12, uv2)
    }

    /// The pair with surface 1's outward geometry `g1` already evaluated.
    pub fn with_g1<S2: Surface + ?Sized>(
        g1: LocalGeometry,
        s2: &S2,
        x_12: &Pose,
        uv2: [f64; 2],
    ) -> Result<Self, GeometryError> {
        let g2 = transformed(&LocalGeometry::outward(s2, uv2[0], uv2[1])?, x_12);
        Ok(PairGeometry { g1, g2 })
    }

    /// `P = [x₁ y₁]ᵀ [x₂ y₂]`: surface 2's tangent basis in surface 1's (→ R_ψ at a solution).
    pub fn tangent_map(&self) -> Matrix2<f64> {
        let f1 = self.g1.frame;
        let f2 = self.g2.frame;
        let m: Matrix3<f64> = f1.transpose() * f2;
        m.fixed_view::<2, 2>(0, 0).into_owned()
    }
}

/// Smallest eigenvalue of sym(K₁ + P K₂ Pᵀ), the relative curvature of the pair (Montana 1988):
/// the closest pair is locally unique and both tracking methods are well posed iff it is > 0
/// (seed §3.3).
pub fn relative_curvature_min(k1: &Matrix2<f64>, k2: &Matrix2<f64>, p: &Matrix2<f64>) -> f64 {
    symmetric_eigenvalues(&(k1 + p * k2 * p.transpose()))[0]
}

/// Builds the solution record from a converged pair.
pub(crate) fn solution(pg: &PairGeometry, iterations: usize) -> ContactSolution {
    let (g1, g2) = (&pg.g1, &pg.g2);
    let d = (g2.p - g1.p).dot(&g1.normal());
    let x2 = g2.x_axis();
    let psi = (-x2.dot(&g1.y_axis())).atan2(x2.dot(&g1.x_axis()));
    let lam = relative_curvature_min(&g1.curvature, &g2.curvature, &pg.tangent_map());
    let pose =
        |g: &LocalGeometry| Pose::new(nalgebra::Rotation3::from_matrix_unchecked(g.frame), g.p);
    ContactSolution {
        coords: ContactCoords {
            uv1: g1.uv,
            uv2: g2.uv,
            psi_rad: psi,
            distance_m: d,
        },
        frame1: pose(g1),
        frame2: pose(g2),
        relative_curvature_min: lam,
        iterations,
        point2_own: None,
    }
}

/// Every number of a record's coordinates and frames, as bits: what the closed forms are
/// compared by against the general record.
#[cfg(test)]
pub(crate) fn solution_bits(s: &ContactSolution) -> Vec<u64> {
    let c = &s.coords;
    let mut v = vec![
        c.uv1[0],
        c.uv1[1],
        c.uv2[0],
        c.uv2[1],
        c.psi_rad,
        c.distance_m,
    ];
    for f in [&s.frame1, &s.frame2] {
        v.extend(f.rotation.matrix().iter());
        v.extend(f.translation.iter());
    }
    v.iter().map(|x| x.to_bits()).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::surface::{CurvatureBounds, Domain, Orientation, Scalar};
    use crate::wheel::RoundedWheel;
    use nalgebra::{Rotation3, Vector3};

    /// A surface placed by a pose: g'(u, v) = X · g(u, v), differentiated by the same
    /// automatic differentiation as any surface, so its geometry is computed from scratch.
    struct Placed<'a, S> {
        surface: &'a S,
        pose: Pose,
    }

    impl<S: Surface> Surface for Placed<'_, S> {
        fn name(&self) -> &'static str {
            "placed"
        }
        fn point<D: Scalar>(&self, u: D, v: D) -> [D; 3] {
            let p = self.surface.point(u, v);
            let (r, t) = (self.pose.rotation.matrix(), self.pose.translation);
            std::array::from_fn(|i| p[0] * r[(i, 0)] + p[1] * r[(i, 1)] + p[2] * r[(i, 2)] + t[i])
        }
        fn domain(&self) -> Domain {
            self.surface.domain()
        }
        fn orientation(&self) -> Orientation {
            self.surface.orientation()
        }
        fn curvature_bounds(&self) -> Option<CurvatureBounds> {
            self.surface.curvature_bounds()
        }
    }

    /// Re-expressing a surface's local geometry in another frame is the geometry of the surface
    /// placed in that frame: every vector rotated (frame derivatives too), every intrinsic
    /// quantity (metric, curvature, torsion) unchanged.
    #[test]
    fn a_transformed_geometry_is_the_geometry_of_the_placed_surface() {
        let wheel = RoundedWheel::new(0.2, 0.15, 0.02, 0.3).unwrap();
        let pose = Pose::new(
            Rotation3::from_euler_angles(0.4, -1.1, 2.3),
            Vector3::new(0.3, -1.2, 0.7),
        );
        let placed = Placed {
            surface: &wheel,
            pose,
        };
        for (u, v) in [(0.3, -1.2), (-0.05, 2.0), (0.1, 0.4)] {
            let moved = transformed(&LocalGeometry::outward(&wheel, u, v).unwrap(), &pose);
            let direct = LocalGeometry::outward(&placed, u, v).unwrap();
            let close = |a: &Vector3<f64>, b: &Vector3<f64>| (a - b).norm() < 1e-12;
            assert!(close(&moved.p, &direct.p));
            assert!((moved.frame - direct.frame).norm() < 1e-12);
            for k in 0..2 {
                assert!(close(&moved.tangent[k], &direct.tangent[k]), "g_{k}");
                assert!(close(&moved.dx[k], &direct.dx[k]), "∂x/∂σ{k}");
                assert!(close(&moved.dy[k], &direct.dy[k]), "∂y/∂σ{k}");
                assert!(close(&moved.dz[k], &direct.dz[k]), "∂z/∂σ{k}");
            }
            assert!((moved.metric - direct.metric).norm() < 1e-12);
            assert!((moved.curvature - direct.curvature).norm() < 1e-9);
            assert!((moved.torsion - direct.torsion).norm() < 1e-9);
        }
    }
}
