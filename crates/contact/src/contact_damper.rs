//! The damper of one wheel contact for the implicit-damping integrator: the slopes of the
//! interaction's force and axle moment in the velocities they do work on, clamped to a
//! positive semi-definite part, and that matrix seen from the wheel body's twist.
//!
//! The contact's outputs `y = (f_x, f_y, f_z, M)` (force at the contact point C in C's axes,
//! moment about the axle) are conjugate to `w = (v_x, v_y, v_z, ω)` (the velocity of the
//! wheel's material point at C in C's axes, the spin about the axle): their power is `y · w`
//! (the port power `F_W · V_WB_W` of the wrench they make). With `w = G V_WB_W`, the wrench is
//! `F_W = Gᵀ y`, so a slope `K = −∂y/∂w` gives the body damper `D = −∂F_W/∂V_WB_W = Gᵀ K G`,
//! symmetric and positive semi-definite whenever K is.

use nalgebra::{Matrix3x6, Matrix4, Matrix4x6, Vector3};
use roverdyn_multibody::{BodyDamper, BodyId};
use roverdyn_spatial::Pose;

/// The positive semi-definite part of the symmetric part of `k`: `Q max(Λ, 0) Qᵀ` of
/// `(k + kᵀ)/2 = Q Λ Qᵀ`.
///
/// The implicit step solves `(M + h·B) Δv = h·f` with a Cholesky-type factor, which needs
/// `M + h·B` positive definite at every step `h`: a negative eigenvalue of B would make it
/// indefinite once `h` is large enough. Along such a direction the force grows with the
/// velocity (a driven wheel's thrust as it spins up): the contact supplies power there, and a
/// linearly implicit step on a negative damper amplifies instead of damping, so those
/// directions stay explicit. The antisymmetric part does no work (`wᵀ A w = 0`) and the
/// damping matrix's quadratic form, whose work the audit books as numerical dissipation, does
/// not see it.
pub fn psd_part(k: &Matrix4<f64>) -> Matrix4<f64> {
    let eigen = k.symmetric_part().symmetric_eigen();
    let lambda = eigen.eigenvalues.map(|l| l.max(0.0));
    let q = eigen.eigenvectors;
    q * Matrix4::from_diagonal(&lambda) * q.transpose()
}

/// How much the axle's forward speed (along C's x) changes per unit of spin about the axle
/// `axle_w` while the wheel's point at C keeps its velocity [m]: `x_C · (a × (c − p))` for the
/// wheel centre `centre_w` (the radius, for a wheel upright on its contact normal).
pub fn spin_lever_m(x_wc: &Pose, axle_w: &Vector3<f64>, centre_w: &Vector3<f64>) -> f64 {
    let heading = x_wc.rotation * Vector3::x();
    heading.dot(&axle_w.cross(&(centre_w - x_wc.translation)))
}

/// The body damper of a contact at `x_wc` whose slopes in `w` are `k` (symmetric positive
/// semi-definite), on `body` spinning about `axle_w`.
pub fn body_damper(
    body: BodyId,
    x_wc: &Pose,
    axle_w: &Vector3<f64>,
    k: &Matrix4<f64>,
) -> BodyDamper {
    // v_P = v − p × ω for the spatial twist [ω; v] at the world origin, in C's axes.
    let mut point = Matrix3x6::zeros();
    point
        .fixed_view_mut::<3, 3>(0, 0)
        .copy_from(&(-x_wc.translation.cross_matrix()));
    point
        .fixed_view_mut::<3, 3>(0, 3)
        .copy_from(&nalgebra::Matrix3::identity());
    let mut g = Matrix4x6::zeros();
    g.fixed_view_mut::<3, 6>(0, 0)
        .copy_from(&(x_wc.rotation.matrix().transpose() * point));
    g.fixed_view_mut::<1, 3>(3, 0)
        .copy_from(&axle_w.transpose());
    BodyDamper {
        body,
        d_w: g.transpose() * k * g,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Rotation3, Vector4, Vector6};

    #[test]
    fn the_psd_part_keeps_the_positive_eigenvalues_and_drops_the_rest() {
        // Q diag(3, −2, 0.5, 0) Qᵀ plus an antisymmetric part: the PSD part of the symmetric
        // part is Q diag(3, 0, 0.5, 0) Qᵀ. Round-off of a 4 × 4 Jacobi eigensolver: ~1e-15
        // of the largest eigenvalue; 1e-12 bounds it, a kept −2 would be off by 2.
        let r = Rotation3::from_euler_angles(0.3, -0.7, 1.1);
        let mut q = Matrix4::identity();
        q.fixed_view_mut::<3, 3>(0, 0).copy_from(r.matrix());
        let q = q * Matrix4::new_rotation(nalgebra::Vector3::new(0.0, 0.0, 0.4));
        let sym = |l: [f64; 4]| q * Matrix4::from_diagonal(&Vector4::from(l)) * q.transpose();
        let mut skew = Matrix4::zeros();
        skew[(0, 3)] = 5.0;
        skew[(3, 0)] = -5.0;
        let got = psd_part(&(sym([3.0, -2.0, 0.5, 0.0]) + skew));
        let want = sym([3.0, 0.0, 0.5, 0.0]);
        assert!((got - want).abs().max() < 1e-12, "{got} vs {want}");
    }

    #[test]
    fn the_body_damper_does_the_work_of_k_on_the_point_velocity_and_the_spin() {
        // A wheel centred at c, contact point p, tilted frame C, axle a: for a twist V,
        // Vᵀ D V must equal wᵀ K w with w by hand: v_P = v_c + ω × (p − c) in C, ω · a.
        let x_wc = Pose::new(
            Rotation3::from_euler_angles(0.1, 0.2, -0.4),
            Vector3::new(1.0, -2.0, 0.3),
        );
        let axle = (x_wc.rotation * Vector3::new(0.05, 1.0, 0.02)).normalize();
        let k = {
            let m = Matrix4::new(
                4.0, 1.0, 0.5, 0.2, 1.0, 3.0, -0.3, 0.1, 0.5, -0.3, 2.0, 0.0, 0.2, 0.1, 0.0, 1.0,
            );
            m * m.transpose()
        };
        let d = body_damper(BodyId(0), &x_wc, &axle, &k);
        let omega = Vector3::new(0.3, -1.2, 0.7);
        let v_origin = Vector3::new(0.4, 0.1, -0.2);
        // The spatial twist's linear part is the velocity of the body point at the origin.
        let v_p = v_origin + omega.cross(&x_wc.translation);
        let v_p_c = x_wc.rotation.inverse() * v_p;
        let w = Vector4::new(v_p_c.x, v_p_c.y, v_p_c.z, omega.dot(&axle));
        // The twist [ω; v] at the world origin.
        let vv = Vector6::new(
            omega.x, omega.y, omega.z, v_origin.x, v_origin.y, v_origin.z,
        );
        let (got, want) = ((vv.transpose() * d.d_w * vv)[0], (w.transpose() * k * w)[0]);
        // Round-off on O(10) terms of O(10): 1e-12 relative.
        assert!((got - want).abs() < 1e-12 * want, "{got} vs {want}");
        assert!((d.d_w - d.d_w.transpose()).abs().max() < 1e-12);
    }

    #[test]
    fn the_spin_lever_of_an_upright_wheel_is_its_radius() {
        // Centre 0.1425 m above its contact point on level ground, axle along y: rolling
        // forward at a fixed contact-point velocity, V = v_P + r ω.
        let x_wc = Pose::new(Rotation3::identity(), Vector3::new(2.0, 1.0, 0.0));
        let centre = Vector3::new(2.0, 1.0, 0.1425);
        let lever = spin_lever_m(&x_wc, &Vector3::y(), &centre);
        assert!((lever - 0.1425).abs() < 1e-15, "{lever}");
    }
}
