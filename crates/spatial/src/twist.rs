//! Twists: elements of se(3), stored `[ω; v]`.

use crate::skew;
use nalgebra::{Matrix6, Vector3, Vector6};
use std::ops::{Add, AddAssign, Mul, Neg, Sub, SubAssign};

/// A twist `[ω; v]` (rad/s, m/s): angular velocity, then the velocity of the body point that
/// coincides with the origin of the expressing frame. Also used for spatial accelerations and
/// joint motion-subspace columns, which live in the same space.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Twist(pub Vector6<f64>);

impl Twist {
    /// A twist from its angular part `w` and linear part `v`.
    #[inline]
    pub fn new(w: Vector3<f64>, v: Vector3<f64>) -> Self {
        Self(Vector6::new(w.x, w.y, w.z, v.x, v.y, v.z))
    }

    /// The zero twist.
    #[inline]
    pub fn zero() -> Self {
        Self(Vector6::zeros())
    }

    /// The angular part ω.
    #[inline]
    pub fn angular(&self) -> Vector3<f64> {
        Vector3::new(self.0[0], self.0[1], self.0[2])
    }

    /// The linear part v.
    #[inline]
    pub fn linear(&self) -> Vector3<f64> {
        Vector3::new(self.0[3], self.0[4], self.0[5])
    }

    /// The Lie bracket `ad(self) other = [ω₁ × ω₂; ω₁ × v₂ + v₁ × ω₂]`
    /// (Featherstone's motion cross product `self × other`).
    #[inline]
    pub fn ad(&self, other: &Twist) -> Twist {
        let (w1, v1) = (self.angular(), self.linear());
        let (w2, v2) = (other.angular(), other.linear());
        Twist::new(w1.cross(&w2), w1.cross(&v2) + v1.cross(&w2))
    }

    /// The 6×6 matrix of [`Twist::ad`], `[[ω̂, 0], [v̂, ω̂]]`.
    pub fn ad_matrix(&self) -> Matrix6<f64> {
        let wx = skew(&self.angular());
        let vx = skew(&self.linear());
        let mut m = Matrix6::zeros();
        m.fixed_view_mut::<3, 3>(0, 0).copy_from(&wx);
        m.fixed_view_mut::<3, 3>(3, 3).copy_from(&wx);
        m.fixed_view_mut::<3, 3>(3, 0).copy_from(&vx);
        m
    }
}

impl Add for Twist {
    type Output = Twist;
    #[inline]
    fn add(self, rhs: Twist) -> Twist {
        Twist(self.0 + rhs.0)
    }
}

impl Sub for Twist {
    type Output = Twist;
    #[inline]
    fn sub(self, rhs: Twist) -> Twist {
        Twist(self.0 - rhs.0)
    }
}

impl Neg for Twist {
    type Output = Twist;
    #[inline]
    fn neg(self) -> Twist {
        Twist(-self.0)
    }
}

impl Mul<f64> for Twist {
    type Output = Twist;
    #[inline]
    fn mul(self, s: f64) -> Twist {
        Twist(self.0 * s)
    }
}

impl AddAssign for Twist {
    #[inline]
    fn add_assign(&mut self, rhs: Twist) {
        self.0 += rhs.0;
    }
}

impl SubAssign for Twist {
    #[inline]
    fn sub_assign(&mut self, rhs: Twist) {
        self.0 -= rhs.0;
    }
}
