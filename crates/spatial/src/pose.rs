//! Poses: elements of SE(3), and the adjoint maps they induce on twists and wrenches.

use crate::{Twist, Wrench, skew};
use nalgebra::{Matrix3, Matrix6, Rotation3, Unit, UnitQuaternion, Vector3};
use std::ops::Mul;

/// A rigid transform `X_AB = (R_AB, p_AB_A)`: the pose of frame B in frame A.
///
/// It maps coordinates in B to coordinates in A: `p_A = R_AB p_B + p_AB_A`. The rotation is kept
/// as a matrix because the multibody algorithms apply poses far more often than they compose them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pose {
    /// `R_AB`, the orientation of B in A.
    pub rotation: Rotation3<f64>,
    /// `p_AB_A`, the position of B's origin from A's origin, expressed in A [m].
    pub translation: Vector3<f64>,
}

impl Default for Pose {
    fn default() -> Self {
        Self::identity()
    }
}

impl Pose {
    /// The identity transform.
    #[inline]
    pub fn identity() -> Self {
        Self {
            rotation: Rotation3::identity(),
            translation: Vector3::zeros(),
        }
    }

    /// A pose from a rotation and a translation.
    #[inline]
    pub fn new(rotation: Rotation3<f64>, translation: Vector3<f64>) -> Self {
        Self {
            rotation,
            translation,
        }
    }

    /// A pose from a unit quaternion and a translation.
    pub fn from_quaternion(q: &UnitQuaternion<f64>, translation: Vector3<f64>) -> Self {
        Self::new(q.to_rotation_matrix(), translation)
    }

    /// A pure translation.
    #[inline]
    pub fn from_translation(translation: Vector3<f64>) -> Self {
        Self::new(Rotation3::identity(), translation)
    }

    /// A pure rotation by `angle_rad` about the unit `axis`.
    pub fn from_axis_angle(axis: &Unit<Vector3<f64>>, angle_rad: f64) -> Self {
        Self::new(
            Rotation3::from_axis_angle(axis, angle_rad),
            Vector3::zeros(),
        )
    }

    /// The rotation as a unit quaternion.
    pub fn quaternion(&self) -> UnitQuaternion<f64> {
        UnitQuaternion::from_rotation_matrix(&self.rotation)
    }

    /// The inverse transform `X_BA = X_AB⁻¹ = (Rᵀ, −Rᵀ p)`.
    #[inline]
    pub fn inverse(&self) -> Self {
        let rt = self.rotation.inverse();
        Self::new(rt, -(rt * self.translation))
    }

    /// Maps a point from B coordinates to A coordinates.
    #[inline]
    pub fn transform_point(&self, p_b: &Vector3<f64>) -> Vector3<f64> {
        self.rotation * p_b + self.translation
    }

    /// Rotates a free vector from B coordinates to A coordinates.
    #[inline]
    pub fn transform_vector(&self, v_b: &Vector3<f64>) -> Vector3<f64> {
        self.rotation * v_b
    }

    /// The adjoint map on twists: `V_A = Ad(X_AB) V_B`, `Ad = [[R, 0], [p̂R, R]]`.
    #[inline]
    pub fn ad_twist(&self, v_b: &Twist) -> Twist {
        let w = self.rotation * v_b.angular();
        let v = self.rotation * v_b.linear() + self.translation.cross(&w);
        Twist::new(w, v)
    }

    /// The inverse adjoint: `V_B = Ad(X_AB)⁻¹ V_A`, computed without forming the inverse pose.
    #[inline]
    pub fn ad_twist_inv(&self, v_a: &Twist) -> Twist {
        let w_a = v_a.angular();
        let v = v_a.linear() - self.translation.cross(&w_a);
        let rt = self.rotation.inverse();
        Twist::new(rt * w_a, rt * v)
    }

    /// The co-adjoint map on wrenches: `F_A = Ad(X_AB)^{-T} F_B = [[R, p̂R], [0, R]] F_B`.
    /// It is dual to [`Pose::ad_twist`]: power is preserved.
    #[inline]
    pub fn ad_wrench(&self, f_b: &Wrench) -> Wrench {
        let f = self.rotation * f_b.force();
        let t = self.rotation * f_b.torque() + self.translation.cross(&f);
        Wrench::new(t, f)
    }

    /// The inverse co-adjoint: `F_B = Ad(X_AB)ᵀ F_A`.
    #[inline]
    pub fn ad_wrench_inv(&self, f_a: &Wrench) -> Wrench {
        let f_w = f_a.force();
        let t = f_a.torque() - self.translation.cross(&f_w);
        let rt = self.rotation.inverse();
        Wrench::new(rt * t, rt * f_w)
    }

    /// The 6×6 matrix of [`Pose::ad_twist`].
    pub fn adjoint_matrix(&self) -> Matrix6<f64> {
        let r = *self.rotation.matrix();
        let mut m = Matrix6::zeros();
        m.fixed_view_mut::<3, 3>(0, 0).copy_from(&r);
        m.fixed_view_mut::<3, 3>(3, 3).copy_from(&r);
        m.fixed_view_mut::<3, 3>(3, 0)
            .copy_from(&(skew(&self.translation) * r));
        m
    }

    /// The 6×6 matrix of [`Pose::ad_wrench`], equal to `adjoint_matrix()^{-T}`.
    pub fn coadjoint_matrix(&self) -> Matrix6<f64> {
        let r: Matrix3<f64> = *self.rotation.matrix();
        let mut m = Matrix6::zeros();
        m.fixed_view_mut::<3, 3>(0, 0).copy_from(&r);
        m.fixed_view_mut::<3, 3>(3, 3).copy_from(&r);
        m.fixed_view_mut::<3, 3>(0, 3)
            .copy_from(&(skew(&self.translation) * r));
        m
    }
}

impl Mul for Pose {
    type Output = Pose;
    /// Composition `X_AC = X_AB * X_BC`.
    #[inline]
    fn mul(self, rhs: Pose) -> Pose {
        Pose::new(
            self.rotation * rhs.rotation,
            self.rotation * rhs.translation + self.translation,
        )
    }
}

impl Mul<&Pose> for &Pose {
    type Output = Pose;
    /// Composition `X_AC = X_AB * X_BC`.
    #[inline]
    fn mul(self, rhs: &Pose) -> Pose {
        *self * *rhs
    }
}
