//! Spatial inertia of a rigid body about the origin of a frame.

use crate::{Pose, Twist, Wrench, skew};
use nalgebra::{Matrix3, Matrix6, Vector3};
use std::ops::{Add, AddAssign};

/// The spatial inertia of a rigid body expressed in some frame B.
///
/// Stored as mass `m`, first moment `h = m c` (c: centre of mass in B) and rotational inertia
/// `I_o = Ī + m ĉ ĉᵀ` about B's origin. This representation (Featherstone 2008, *Rigid Body
/// Dynamics Algorithms*, §2.13) adds linearly, which the composite-inertia and articulated-body
/// algorithms rely on, and it stays finite for massless bodies.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpatialInertia {
    mass: f64,
    first_moment: Vector3<f64>,
    inertia_origin: Matrix3<f64>,
}

impl Default for SpatialInertia {
    fn default() -> Self {
        Self::zero()
    }
}

impl SpatialInertia {
    /// A body of `mass` [kg] whose centre of mass is `com` [m] and whose rotational inertia about
    /// the centre of mass is `inertia_com` [kg·m²], all in B. No validation happens here;
    /// the multibody model builder validates physical consistency.
    pub fn new(mass: f64, com: Vector3<f64>, inertia_com: Matrix3<f64>) -> Self {
        let c = skew(&com);
        Self {
            mass,
            first_moment: com * mass,
            inertia_origin: inertia_com - c * c * mass,
        }
    }

    /// A point mass (zero rotational inertia about its own centre).
    pub fn point_mass(mass: f64, com: Vector3<f64>) -> Self {
        Self::new(mass, com, Matrix3::zeros())
    }

    /// The zero inertia (a massless frame).
    pub fn zero() -> Self {
        Self {
            mass: 0.0,
            first_moment: Vector3::zeros(),
            inertia_origin: Matrix3::zeros(),
        }
    }

    /// Mass [kg].
    #[inline]
    pub fn mass(&self) -> f64 {
        self.mass
    }

    /// First moment `m c` [kg·m].
    #[inline]
    pub fn first_moment(&self) -> Vector3<f64> {
        self.first_moment
    }

    /// Centre of mass [m]; the origin for a massless body.
    pub fn com(&self) -> Vector3<f64> {
        if self.mass > 0.0 {
            self.first_moment / self.mass
        } else {
            Vector3::zeros()
        }
    }

    /// Rotational inertia about the frame origin [kg·m²].
    #[inline]
    pub fn inertia_origin(&self) -> Matrix3<f64> {
        self.inertia_origin
    }

    /// Rotational inertia about the centre of mass [kg·m²] (parallel-axis theorem).
    pub fn inertia_com(&self) -> Matrix3<f64> {
        let c = skew(&self.com());
        self.inertia_origin + c * c * self.mass
    }

    /// The 6×6 matrix `[[I_o, ĥ], [ĥᵀ, m 1]]` acting on twists `[ω; v]`.
    #[inline]
    pub fn matrix(&self) -> Matrix6<f64> {
        let h = skew(&self.first_moment);
        let mut m = Matrix6::zeros();
        m.fixed_view_mut::<3, 3>(0, 0)
            .copy_from(&self.inertia_origin);
        m.fixed_view_mut::<3, 3>(0, 3).copy_from(&h);
        m.fixed_view_mut::<3, 3>(3, 0).copy_from(&h.transpose());
        m.fixed_view_mut::<3, 3>(3, 3)
            .copy_from(&(Matrix3::identity() * self.mass));
        m
    }

    /// The momentum `h = I V = [I_o ω + h × v; m v − h × ω]`, a wrench-like co-vector.
    #[inline]
    pub fn momentum(&self, v: &Twist) -> Wrench {
        let (w, lin) = (v.angular(), v.linear());
        Wrench::new(
            self.inertia_origin * w + self.first_moment.cross(&lin),
            lin * self.mass - self.first_moment.cross(&w),
        )
    }

    /// The kinetic energy `½ Vᵀ I V` [J].
    #[inline]
    pub fn kinetic_energy(&self, v: &Twist) -> f64 {
        0.5 * self.momentum(v).power(v)
    }

    /// Re-expresses this inertia, given in B, in frame A, with `x_ab` the pose of B in A:
    /// `I_A = Ad(X_AB)^{-T} I_B Ad(X_AB)⁻¹`.
    #[inline]
    pub fn transform(&self, x_ab: &Pose) -> SpatialInertia {
        let r = x_ab.rotation.matrix();
        let p = x_ab.translation;
        let h = r * self.first_moment;
        // I_o,A = R I_o Rᵀ − (ĥ p̂ + p̂ ĥ) − m p̂ p̂ with h = R h_B (parallel axis, shifted origin).
        // With â b̂ = b aᵀ − (a·b) 1 this is R I_o Rᵀ − (p hᵀ + h pᵀ) − m p pᵀ + (2 h·p + m |p|²) 1,
        // which avoids forming skew matrices.
        let mut i = r * self.inertia_origin * r.transpose();
        let diag = 2.0 * h.dot(&p) + self.mass * p.norm_squared();
        for col in 0..3 {
            for row in 0..3 {
                i[(row, col)] -= p[row] * h[col] + h[row] * p[col] + self.mass * p[row] * p[col];
            }
            i[(col, col)] += diag;
        }
        SpatialInertia {
            mass: self.mass,
            first_moment: h + p * self.mass,
            inertia_origin: i,
        }
    }
}

impl Add for SpatialInertia {
    type Output = SpatialInertia;
    #[inline]
    fn add(self, rhs: SpatialInertia) -> SpatialInertia {
        SpatialInertia {
            mass: self.mass + rhs.mass,
            first_moment: self.first_moment + rhs.first_moment,
            inertia_origin: self.inertia_origin + rhs.inertia_origin,
        }
    }
}

impl AddAssign for SpatialInertia {
    #[inline]
    fn add_assign(&mut self, rhs: SpatialInertia) {
        *self = *self + rhs;
    }
}
