//! The rotation group SO(3): exponential, logarithm and the Jacobians of the exponential.
//!
//! Formulas: Murray, Li & Sastry (1994), *A Mathematical Introduction to Robotic Manipulation*,
//! eqs. 2.14 (Rodrigues) and 2.36; Bullo & Murray (1995), "Proportional derivative control on the
//! Euclidean group", for the Jacobian of the exponential and its inverse.

use nalgebra::{Matrix3, Quaternion, UnitQuaternion, Vector3};

/// Below this angle [rad] the series of sin(θ/2)/θ and (1 − cos θ)/θ² are used; the closed
/// forms have no cancellation, so this only avoids 0/0, and the two-term series truncated there
/// has a relative error below θ⁴/360 ≈ 3e-19.
const TINY_ANGLE_RAD: f64 = 1e-4;

/// Below this angle [rad] the series of (θ − sin θ)/θ³ and of the inverse-Jacobian coefficient are
/// used. Their closed forms cancel: the relative rounding error is ≈ 12 ε/θ², i.e. 3e-14 at 0.1.
/// The series, truncated after the θ⁶ term, err by < θ⁸/4e7 ≈ 3e-16 there.
const SMALL_ANGLE_RAD: f64 = 0.1;

/// The skew-symmetric matrix `â` with `â b = a × b`.
#[inline]
pub fn skew(a: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -a.z, a.y, a.z, 0.0, -a.x, -a.y, a.x, 0.0)
}

/// The exponential map of so(3): the rotation by `|w|` radians about `w / |w|`.
pub fn so3_exp(w: &Vector3<f64>) -> UnitQuaternion<f64> {
    let theta = w.norm();
    let half = 0.5 * theta;
    // sin(θ/2)/θ, with its series near zero.
    let k = if theta < TINY_ANGLE_RAD {
        0.5 - theta * theta / 48.0
    } else {
        half.sin() / theta
    };
    UnitQuaternion::new_unchecked(Quaternion::new(half.cos(), k * w.x, k * w.y, k * w.z))
}

/// The logarithm of SO(3): the rotation vector `θ n` with `θ ∈ [0, π]`.
pub fn so3_log(q: &UnitQuaternion<f64>) -> Vector3<f64> {
    // q and −q are the same rotation; pick the hemisphere with w ≥ 0 so that θ ≤ π.
    let (w, xyz) = if q.w < 0.0 {
        (-q.w, -q.imag())
    } else {
        (q.w, q.imag())
    };
    let s = xyz.norm();
    let theta = 2.0 * s.atan2(w);
    // θ / sin(θ/2) = θ/s; below s = 1e-8 its limit 2/w has relative error O(s²) < 1e-16.
    let k = if s < 1e-8 { 2.0 / w } else { theta / s };
    xyz * k
}

/// The left Jacobian of the SO(3) exponential,
/// `J_l(θ) = I + (1 − cos θ)/θ² θ̂ + (θ − sin θ)/θ³ θ̂²`.
///
/// It maps a rotation vector rate to the spatial angular velocity, `ω_s = J_l(θ) θ̇`, and it is the
/// matrix that takes the linear part of an se(3) twist to the translation of its exponential.
pub fn so3_left_jacobian(w: &Vector3<f64>) -> Matrix3<f64> {
    let t2 = w.norm_squared();
    let theta = t2.sqrt();
    let a = if theta < TINY_ANGLE_RAD {
        0.5 - t2 / 24.0
    } else {
        // 1 − cos θ = 2 sin²(θ/2) avoids cancellation.
        let s = (0.5 * theta).sin();
        2.0 * s * s / t2
    };
    let b = if theta < SMALL_ANGLE_RAD {
        1.0 / 6.0 - t2 / 120.0 + t2 * t2 / 5040.0 - t2 * t2 * t2 / 362_880.0
    } else {
        (theta - theta.sin()) / (t2 * theta)
    };
    let k = skew(w);
    Matrix3::identity() + k * a + k * k * b
}

/// Coefficient `c(θ) = (1 − (θ/2) cot(θ/2)) / θ²` of θ̂² in the inverse Jacobians; its series
/// follows from that of x cot x (Abramowitz & Stegun 1964, eq. 4.3.70).
fn inverse_jacobian_coefficient(w: &Vector3<f64>) -> f64 {
    let t2 = w.norm_squared();
    let theta = t2.sqrt();
    if theta < SMALL_ANGLE_RAD {
        1.0 / 12.0 + t2 / 720.0 + t2 * t2 / 30_240.0 + t2 * t2 * t2 / 1_209_600.0
    } else {
        let half = 0.5 * theta;
        (1.0 - half / half.tan()) / t2
    }
}

/// The inverse of [`so3_left_jacobian`]: `J_l⁻¹(θ) = I − ½ θ̂ + c(θ) θ̂²`. Valid for `|θ| < 2π`.
pub fn so3_left_jacobian_inv(w: &Vector3<f64>) -> Matrix3<f64> {
    let k = skew(w);
    Matrix3::identity() - k * 0.5 + k * k * inverse_jacobian_coefficient(w)
}

/// The rate of the rotation vector θ of a right-perturbed orientation `R(t) = R₀ exp(θ(t))` whose
/// body angular velocity is `omega`: `θ̇ = J_r⁻¹(θ) ω = (I + ½ θ̂ + c(θ) θ̂²) ω`.
///
/// This is the RKMK correction ("dexp⁻¹") for orientations that are retracted on the right,
/// as the free joint does (`R ← R exp(δθ)` with body angular velocity). Valid for `|θ| < 2π`.
pub fn so3_dexp_inv(theta: &Vector3<f64>, omega: &Vector3<f64>) -> Vector3<f64> {
    let c = inverse_jacobian_coefficient(theta);
    let t_x_w = theta.cross(omega);
    omega + t_x_w * 0.5 + theta.cross(&t_x_w) * c
}
