//! Local differential geometry of a parametrised surface.
//!
//! The surface's jet ([`Surface::jet`]: g, its gradient and its Hessian in (u, v), by dual
//! numbers through [`Surface::point`] or in closed form for height fields) gives, in closed
//! form:
//!
//! - the normalised Gauss frame (seed B.1–B.4): `x = g_u/|g_u|`, `y` = the unit part of `g_v`
//!   orthogonal to `x` (Gram–Schmidt), `z = x × y`;
//! - the frame derivatives `x_k, y_k, z_k` (k = u, v);
//! - Montana's (1988) metric, curvature and torsion (seed B.5–B.7), generalised to
//!   non-orthogonal parametrisations: `[g_u g_v] = [x y] M` (M upper triangular),
//!   `K = [x y]ᵀ [z_u z_v] M⁻¹`, `T = yᵀ [x_u x_v] M⁻¹`.
//!
//! For an orthogonal parametrisation `M = diag(|g_u|, |g_v|)` and these are exactly B.5–B.7;
//! for a non-orthogonal one (height fields on slopes) Gram–Schmidt keeps the frame orthonormal
//! and `K` remains the shape operator in that orthonormal basis (hence symmetric), which is what
//! Montana's contact equations use.

use crate::GeometryError;
use crate::jet::SurfaceJet;
use crate::surface::{Orientation, Surface};
use crate::symmetric_eigen2::symmetric_eigenvalues;
use nalgebra::{Matrix2, Matrix3, RowVector2, Vector2, Vector3};

/// Frame, metric, curvature and torsion of a surface at one parameter point.
///
/// Vectors are in the surface's frame. `params` gives the parameter order that the frame
/// follows: `[0, 1]` for (u, v), `[1, 0]` when [`LocalGeometry::outward`] swapped them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LocalGeometry {
    /// Parameter values (u, v) in the surface's own order.
    pub uv: [f64; 2],
    /// Whether the frame uses the swapped parameter order (v, u).
    pub swapped: bool,
    /// The point g \[m\].
    pub p: Vector3<f64>,
    /// Tangent vectors `∂g/∂s_k` for the frame's parameter order s = (s₀, s₁) \[m\].
    pub tangent: [Vector3<f64>; 2],
    /// The Gauss frame axes x, y, z (z the unit normal).
    pub frame: Matrix3<f64>,
    /// Derivatives of x with respect to s₀, s₁.
    pub dx: [Vector3<f64>; 2],
    /// Derivatives of y with respect to s₀, s₁.
    pub dy: [Vector3<f64>; 2],
    /// Derivatives of z with respect to s₀, s₁.
    pub dz: [Vector3<f64>; 2],
    /// Montana's metric M \[m\] (seed B.5; upper triangular in general).
    pub metric: Matrix2<f64>,
    /// Montana's curvature K \[1/m\] (seed B.6).
    pub curvature: Matrix2<f64>,
    /// Montana's torsion T \[1/m\] (seed B.7), a row vector.
    pub torsion: RowVector2<f64>,
}

/// Derivative of `a/|a|` given `a` and its derivative `da`.
fn d_unit(a: &Vector3<f64>, da: &Vector3<f64>) -> Vector3<f64> {
    let n = a.norm();
    let e = a / n;
    (da - e * e.dot(da)) / n
}

impl LocalGeometry {
    /// The geometry exactly as the seed defines it (B.1–B.7): frame from (g_u, g_v) in this
    /// order, whatever the orientation. For the seed's sphere (B.8) this reproduces B.9–B.14.
    pub fn seed<S: Surface + ?Sized>(s: &S, u: f64, v: f64) -> Result<Self, GeometryError> {
        Self::compute(s, u, v, false)
    }

    /// The geometry with the outward normal (Montana's convention: convex ⇒ K positive).
    /// For [`Orientation::Inward`] surfaces the parameter order is swapped, `(s₀, s₁) = (v, u)`,
    /// so that `z = g_v × g_u` points outward.
    pub fn outward<S: Surface + ?Sized>(s: &S, u: f64, v: f64) -> Result<Self, GeometryError> {
        Self::compute(s, u, v, s.orientation() == Orientation::Inward)
    }

    /// Whether [`LocalGeometry::outward`] at this geometry's own parameters would return it
    /// again, bit for bit: each parameter normalizes to itself (a periodic one's wrap may move
    /// its last bit), and the geometry is the outward one.
    pub fn outward_again<S: Surface + ?Sized>(&self, s: &S) -> bool {
        let dom = s.domain();
        let keeps = |range: &crate::ParamRange, x: f64| {
            range
                .normalize(x, "", "")
                .is_ok_and(|y| y.to_bits() == x.to_bits())
        };
        self.swapped == (s.orientation() == Orientation::Inward)
            && keeps(&dom.u, self.uv[0])
            && keeps(&dom.v, self.uv[1])
    }

    /// The outward geometry at parameters (u, v) already normalised into the surface's domain,
    /// from the surface's jet `j` there (a caller that has the jet need not evaluate it again).
    pub fn outward_from_jet<S: Surface + ?Sized>(
        s: &S,
        u: f64,
        v: f64,
        j: &SurfaceJet,
    ) -> Result<Self, GeometryError> {
        Self::from_jet(s.name(), u, v, j, s.orientation() == Orientation::Inward)
    }

    fn compute<S: Surface + ?Sized>(
        s: &S,
        u: f64,
        v: f64,
        swapped: bool,
    ) -> Result<Self, GeometryError> {
        let dom = s.domain();
        let name = s.name();
        let u = dom.u.normalize(u, name, "u")?;
        let v = dom.v.normalize(v, name, "v")?;
        Self::from_jet(name, u, v, &s.jet(u, v), swapped)
    }

    fn from_jet(
        name: &'static str,
        u: f64,
        v: f64,
        j: &SurfaceJet,
        swapped: bool,
    ) -> Result<Self, GeometryError> {
        // Frame parameter order s = (s0, s1): a = ∂g/∂s0, b = ∂g/∂s1.
        let (a, b, aa, ab, bb) = if swapped {
            (j.gv, j.gu, j.gvv, j.guv, j.guu)
        } else {
            (j.gu, j.gv, j.guu, j.guv, j.gvv)
        };
        let degenerate = |reason| GeometryError::Degenerate {
            surface: name,
            u,
            v,
            reason,
        };
        let na = a.norm();
        if na.is_nan() || na <= 1e-12 {
            return Err(degenerate("first tangent vanishes"));
        }
        let x = a / na;
        let w = b - x * b.dot(&x);
        let nw = w.norm();
        if nw.is_nan() || nw <= 1e-12 * b.norm().max(1.0) {
            return Err(degenerate("tangents are parallel"));
        }
        let y = w / nw;
        let z = x.cross(&y);
        // ∂a/∂s_k and ∂b/∂s_k.
        let da = [aa, ab];
        let db = [ab, bb];
        let mut dx = [Vector3::zeros(); 2];
        let mut dy = [Vector3::zeros(); 2];
        let mut dz = [Vector3::zeros(); 2];
        for k in 0..2 {
            dx[k] = d_unit(&a, &da[k]);
            // w = b − (b·x) x  ⇒  dw = db − (db·x + b·dx) x − (b·x) dx.
            let dw = db[k] - x * (db[k].dot(&x) + b.dot(&dx[k])) - dx[k] * b.dot(&x);
            dy[k] = d_unit(&w, &dw);
            dz[k] = dx[k].cross(&y) + x.cross(&dy[k]);
        }
        // [a b] = [x y] M with M upper triangular (Gram–Schmidt).
        let metric = Matrix2::new(na, b.dot(&x), 0.0, nw);
        let minv = Matrix2::new(1.0 / na, -b.dot(&x) / (na * nw), 0.0, 1.0 / nw);
        let xz = Matrix2::new(x.dot(&dz[0]), x.dot(&dz[1]), y.dot(&dz[0]), y.dot(&dz[1]));
        let curvature = xz * minv;
        let torsion = RowVector2::new(y.dot(&dx[0]), y.dot(&dx[1])) * minv;
        let out = LocalGeometry {
            uv: [u, v],
            swapped,
            p: j.p,
            tangent: [a, b],
            frame: Matrix3::from_columns(&[x, y, z]),
            dx,
            dy,
            dz,
            metric,
            curvature,
            torsion,
        };
        if out.is_finite() {
            Ok(out)
        } else {
            Err(GeometryError::NonFinite { what: name })
        }
    }

    fn is_finite(&self) -> bool {
        self.p.iter().all(|c| c.is_finite())
            && self.frame.iter().all(|c| c.is_finite())
            && self.curvature.iter().all(|c| c.is_finite())
            && self.torsion.iter().all(|c| c.is_finite())
            && self
                .dz
                .iter()
                .chain(&self.dx)
                .chain(&self.dy)
                .all(|d| d.iter().all(|c| c.is_finite()))
    }

    /// The unit normal z.
    pub fn normal(&self) -> Vector3<f64> {
        self.frame.column(2).into_owned()
    }

    /// The x axis of the Gauss frame.
    pub fn x_axis(&self) -> Vector3<f64> {
        self.frame.column(0).into_owned()
    }

    /// The y axis of the Gauss frame.
    pub fn y_axis(&self) -> Vector3<f64> {
        self.frame.column(1).into_owned()
    }

    /// Principal curvatures κ₁ ≤ κ₂ \[1/m\]: eigenvalues of the (symmetrised) shape operator K.
    pub fn principal_curvatures(&self) -> [f64; 2] {
        symmetric_eigenvalues(&self.curvature)
    }

    /// Converts a rate in the frame's parameter order to the surface's own (u, v) order.
    pub fn to_uv(&self, s: Vector2<f64>) -> [f64; 2] {
        if self.swapped {
            [s[1], s[0]]
        } else {
            [s[0], s[1]]
        }
    }

    /// Converts (u, v)-ordered values to the frame's parameter order.
    pub fn from_uv(&self, uv: [f64; 2]) -> Vector2<f64> {
        if self.swapped {
            Vector2::new(uv[1], uv[0])
        } else {
            Vector2::new(uv[0], uv[1])
        }
    }
}
