//! What forward kinematics needs of a joint's `X_PC(q) = X_PJ X_JC(q)` that depends on the
//! model alone, formed once when the model is built.
//!
//! Each constant here is the very product forward kinematics formed on every call before, so
//! the poses keep their bits: a revolute joint's `X_JC` has no translation, so
//! `p_PC = R_PJ·0 + p_PJ` is fixed (its zeros' signs come from `R_PJ` alone), and the products
//! of its axis's components in Rodrigues' formula are fixed; a prismatic joint's `X_JC` has no
//! rotation, so `R_PC = R_PJ·1` is fixed; a fixed joint's whole `X_PC = X_PJ·1` is. A free
//! joint's pose has no fixed part and is formed as before.

use nalgebra::{DVectorView, Matrix3, Rotation3, Unit, Vector3};
use roverdyn_spatial::Pose;

use crate::JointKind;

/// The model-only part of one joint's `X_PC(q)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum JointFrame {
    /// `R_PC = R_PJ R(axis, q)`, `p_PC` fixed.
    Revolute {
        axis: AxisProducts,
        r_pj: Rotation3<f64>,
        p_pc: Vector3<f64>,
    },
    /// `R_PC` fixed, `p_PC = R_PJ (axis q) + p_PJ`.
    Prismatic {
        axis: Vector3<f64>,
        x_pj: Pose,
        r_pc: Rotation3<f64>,
    },
    /// `X_PC` fixed.
    Fixed { x_pc: Pose },
    /// `X_PJ X_JC(q)` formed in full.
    Free { x_pj: Pose },
}

impl JointFrame {
    /// The fixed parts of a joint of `kind` whose frame in its parent is `x_pj`.
    pub(crate) fn new(kind: &JointKind, x_pj: &Pose) -> Self {
        match kind {
            JointKind::Revolute { axis } => JointFrame::Revolute {
                axis: AxisProducts::new(axis),
                r_pj: x_pj.rotation,
                p_pc: (*x_pj * Pose::from_axis_angle(axis, 0.0)).translation,
            },
            JointKind::Prismatic { axis } => JointFrame::Prismatic {
                axis: axis.into_inner(),
                x_pj: *x_pj,
                r_pc: (*x_pj * Pose::from_translation(Vector3::zeros())).rotation,
            },
            JointKind::Fixed => JointFrame::Fixed {
                x_pc: *x_pj * Pose::identity(),
            },
            JointKind::Free => JointFrame::Free { x_pj: *x_pj },
        }
    }

    /// `X_PC` at the joint's coordinates `q`, bit for bit `X_PJ * kind.transform(q)`.
    #[inline]
    pub(crate) fn x_pc(&self, kind: &JointKind, q: DVectorView<'_, f64>) -> Pose {
        match self {
            JointFrame::Revolute { axis, r_pj, p_pc } => {
                Pose::new(r_pj * axis.rotation(q[0]), *p_pc)
            }
            JointFrame::Prismatic { axis, x_pj, r_pc } => {
                Pose::new(*r_pc, x_pj.rotation * (axis * q[0]) + x_pj.translation)
            }
            JointFrame::Fixed { x_pc } => *x_pc,
            JointFrame::Free { x_pj } => *x_pj * kind.transform(q),
        }
    }
}

/// The products of a unit axis's components that Rodrigues' formula takes, in the grouping of
/// nalgebra's `Rotation3::from_axis_angle`, whose rotation [`AxisProducts::rotation`] gives
/// bit for bit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct AxisProducts {
    u: Vector3<f64>,
    /// `uᵢ²`.
    sq: Vector3<f64>,
    /// `1 − uᵢ²`.
    one_m_sq: Vector3<f64>,
    /// `ux uy`, `ux uz`, `uy uz`.
    xy: f64,
    xz: f64,
    yz: f64,
}

impl AxisProducts {
    pub(crate) fn new(axis: &Unit<Vector3<f64>>) -> Self {
        let u = axis.into_inner();
        let sq = u.component_mul(&u);
        Self {
            u,
            sq,
            one_m_sq: sq.map(|s| 1.0 - s),
            xy: u.x * u.y,
            xz: u.x * u.z,
            yz: u.y * u.z,
        }
    }

    /// The rotation by `angle` [rad] about the axis (the identity at exactly 0, as nalgebra).
    #[inline]
    pub(crate) fn rotation(&self, angle: f64) -> Rotation3<f64> {
        if angle == 0.0 {
            return Rotation3::identity();
        }
        let (s, c) = angle.sin_cos();
        let omc = 1.0 - c;
        let (u, sq, om) = (&self.u, &self.sq, &self.one_m_sq);
        Rotation3::from_matrix_unchecked(Matrix3::new(
            sq.x + om.x * c,
            self.xy * omc - u.z * s,
            self.xz * omc + u.y * s,
            self.xy * omc + u.z * s,
            sq.y + om.y * c,
            self.yz * omc - u.x * s,
            self.xz * omc - u.y * s,
            self.yz * omc + u.x * s,
            sq.z + om.z * c,
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{DVector, UnitQuaternion};

    fn bits(p: &Pose) -> Vec<u64> {
        p.rotation
            .matrix()
            .iter()
            .chain(p.translation.iter())
            .map(|e| e.to_bits())
            .collect()
    }

    /// Joint frames with zero, negative and general entries, axes along and off the axes
    /// (with negative and zero components, whose products carry signed zeros).
    fn frames() -> Vec<Pose> {
        let turn = UnitQuaternion::from_euler_angles(0.3, -1.1, 2.0);
        vec![
            Pose::identity(),
            Pose::from_translation(Vector3::new(0.0, -0.25, 1.5)),
            Pose::from_quaternion(&turn, Vector3::new(-0.0, 0.4, -2.0)),
            Pose::new(
                Rotation3::from_axis_angle(&Vector3::y_axis(), -0.7),
                Vector3::zeros(),
            ),
        ]
    }

    fn kinds() -> Vec<JointKind> {
        let axes = [
            Vector3::y_axis(),
            -Vector3::x_axis(),
            Unit::new_normalize(Vector3::new(0.6, -0.8, 0.0)),
            Unit::new_normalize(Vector3::new(-0.2, 0.5, 0.9)),
        ];
        let mut kinds = vec![JointKind::Fixed, JointKind::Free];
        for axis in axes {
            kinds.push(JointKind::Revolute { axis });
            kinds.push(JointKind::Prismatic { axis });
        }
        kinds
    }

    #[test]
    fn the_joint_pose_is_the_product_it_replaces_bit_for_bit() {
        // Coordinates at zero (both signs), tiny (cos = 1, so 1 − cos is a signed zero's
        // factor), general and large, both signs.
        let angles = [0.0, -0.0, 1e-12, -3e-9, 0.4, -1.3, 3.0, -12.5, 1e5];
        for x_pj in frames() {
            for kind in kinds() {
                let frame = JointFrame::new(&kind, &x_pj);
                for &a in &angles {
                    let q = match kind {
                        JointKind::Free => DVector::from_vec(vec![a, 0.2, -a, 0.8, 0.0, -0.6, a]),
                        JointKind::Fixed => DVector::zeros(0),
                        _ => DVector::from_vec(vec![a]),
                    };
                    let want = x_pj * kind.transform(q.rows(0, q.len()));
                    let got = frame.x_pc(&kind, q.rows(0, q.len()));
                    assert_eq!(bits(&got), bits(&want), "{kind:?} at {a} in {x_pj:?}");
                }
            }
        }
    }

    #[test]
    fn a_non_finite_coordinate_gives_a_non_finite_pose() {
        let kind = JointKind::Revolute {
            axis: Vector3::z_axis(),
        };
        let frame = JointFrame::new(&kind, &Pose::identity());
        for a in [f64::NAN, f64::INFINITY] {
            let q = DVector::from_vec(vec![a]);
            let r = frame.x_pc(&kind, q.rows(0, 1)).rotation;
            assert!(r.matrix().iter().any(|e| e.is_nan()), "{a}");
        }
    }
}
