//! Wrenches: elements of se(3)*, stored `[τ; f]`.

use nalgebra::{Vector3, Vector6};
use std::ops::{Add, AddAssign, Mul, Neg, Sub, SubAssign};

/// A wrench `[τ; f]` (N·m, N): the moment about the origin of the expressing frame, then the
/// force. Also used for momenta, which live in the same (dual) space.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Wrench(pub Vector6<f64>);

impl Wrench {
    /// A wrench from its moment `t` and force `f`.
    #[inline]
    pub fn new(t: Vector3<f64>, f: Vector3<f64>) -> Self {
        Self(Vector6::new(t.x, t.y, t.z, f.x, f.y, f.z))
    }

    /// The zero wrench.
    #[inline]
    pub fn zero() -> Self {
        Self(Vector6::zeros())
    }

    /// The moment τ.
    #[inline]
    pub fn torque(&self) -> Vector3<f64> {
        Vector3::new(self.0[0], self.0[1], self.0[2])
    }

    /// The force f.
    #[inline]
    pub fn force(&self) -> Vector3<f64> {
        Vector3::new(self.0[3], self.0[4], self.0[5])
    }
}

impl Add for Wrench {
    type Output = Wrench;
    #[inline]
    fn add(self, rhs: Wrench) -> Wrench {
        Wrench(self.0 + rhs.0)
    }
}

impl Sub for Wrench {
    type Output = Wrench;
    #[inline]
    fn sub(self, rhs: Wrench) -> Wrench {
        Wrench(self.0 - rhs.0)
    }
}

impl Neg for Wrench {
    type Output = Wrench;
    #[inline]
    fn neg(self) -> Wrench {
        Wrench(-self.0)
    }
}

impl Mul<f64> for Wrench {
    type Output = Wrench;
    #[inline]
    fn mul(self, s: f64) -> Wrench {
        Wrench(self.0 * s)
    }
}

impl AddAssign for Wrench {
    #[inline]
    fn add_assign(&mut self, rhs: Wrench) {
        self.0 += rhs.0;
    }
}

impl SubAssign for Wrench {
    #[inline]
    fn sub_assign(&mut self, rhs: Wrench) {
        self.0 -= rhs.0;
    }
}
