//! The solution record of a sphere on a horizontal plane in closed form, with the numbers the
//! general record ([`super::pair::solution`] on two automatic-differentiation local
//! geometries) gives, bit for bit.
//!
//! On the plane z = h the outward Gauss frame is the identity and the point at (u, v) is
//! (u, v, h). On the sphere (seed B.8, parameters (θ, φ), the outward frame in the swapped
//! order (φ, θ)) the frame comes from the tangents
//! `g_φ = r (−cos θ sin φ, cos θ cos φ, 0)` and `g_θ = r (−sin θ cos φ, −sin θ sin φ, cos θ)`
//! by the same Gram–Schmidt as [`crate::LocalGeometry`]. Each product is formed in the order
//! the dual numbers form it (`(cos θ · cos φ) · r`, …), and nonzero IEEE products do not depend
//! on the sign moved between factors, so the frame, distance, ψ and parameters are those of the
//! general path (tested bit for bit). What the general record also computes, the curvatures
//! and frame derivatives, the contact never reads: the relative curvature of a sphere on a
//! plane is 1/r exactly (K₁ = 0, K₂ = I/r, Montana 1988), reported as such.

use super::pair::{ContactCoords, ContactSolution};
use crate::GeometryError;
use crate::surface::Surface;
use crate::terrain::Plane;
use crate::wheel::Sphere;
use nalgebra::{Matrix3, Rotation3, Vector3};
use roverdyn_spatial::Pose;

/// The closest-pair record of `sphere` at `x_12` on `plane`, at the plane's parameters `uv1`
/// and the sphere's `(θ, φ)`: what `solution(PairGeometry::eval(..), 0)` returns.
pub(crate) fn sphere_on_plane(
    plane: &Plane,
    sphere: &Sphere,
    x_12: &Pose,
    uv1: [f64; 2],
    theta_phi: [f64; 2],
) -> Result<ContactSolution, GeometryError> {
    let pd = plane.domain();
    let pn = Surface::name(plane);
    let u1 = [
        pd.u.normalize(uv1[0], pn, "u")?,
        pd.v.normalize(uv1[1], pn, "v")?,
    ];
    // The plane's point as its height function forms it: h(x, y) = x · 0 + h.
    let p1 = Vector3::new(u1[0], u1[1], u1[0] * 0.0 + plane.height_m);
    let PlacedSphere {
        uv2,
        frame2,
        p2,
        p2_own,
    } = placed_sphere(sphere, x_12, theta_phi)?;
    let z1 = Vector3::z();
    let d = (p2 - p1).dot(&z1);
    let x2 = frame2.column(0).into_owned();
    let psi = (-x2.dot(&Vector3::y())).atan2(x2.dot(&Vector3::x()));
    if !d.is_finite() {
        return Err(GeometryError::NonFinite {
            what: sphere.name(),
        });
    }
    Ok(ContactSolution {
        coords: ContactCoords {
            uv1: u1,
            uv2,
            psi_rad: psi,
            distance_m: d,
        },
        frame1: Pose::new(Rotation3::identity(), p1),
        frame2: Pose::new(Rotation3::from_matrix_unchecked(frame2), p2),
        relative_curvature_min: 1.0 / sphere.radius_m,
        iterations: 0,
        point2_own: Some(p2_own.into()),
    })
}

/// The sphere's half of a closest-pair record, placed in frame 1.
pub(super) struct PlacedSphere {
    /// The sphere's parameters (θ, φ), normalized.
    pub uv2: [f64; 2],
    /// Its outward Gauss frame at them, in frame 1.
    pub frame2: Matrix3<f64>,
    /// Its point there, in frame 1 \[m\].
    pub p2: Vector3<f64>,
    /// The same point in the sphere's own frame, as `Sphere::point` forms it \[m\].
    pub p2_own: Vector3<f64>,
}

/// The sphere at `x_12` at its parameters `theta_phi`, with the numbers of its AD local
/// geometry placed by `x_12` (`pair::transformed`); an error where that geometry is one
/// (a parameter off its domain, a pole, a non-finite frame or point).
pub(super) fn placed_sphere(
    sphere: &Sphere,
    x_12: &Pose,
    theta_phi: [f64; 2],
) -> Result<PlacedSphere, GeometryError> {
    let (sd, sn) = (sphere.domain(), sphere.name());
    let theta = sd.u.normalize(theta_phi[0], sn, "u")?;
    let phi = sd.v.normalize(theta_phi[1], sn, "v")?;
    // One sine and cosine of each angle serve the frame and the point (`Sphere::point` forms
    // the point from `f64::sin_cos` too, so its numbers are these).
    let sc = (theta.sin_cos(), phi.sin_cos());
    let frame2 = x_12.rotation.matrix() * sphere_frame(sphere.radius_m, sc, theta, phi)?;
    let p2_own = sphere_point(sphere.radius_m, sc);
    let p2 = x_12.transform_point(&p2_own);
    if !frame2.iter().chain(p2.iter()).all(|c| c.is_finite()) {
        return Err(GeometryError::NonFinite { what: sn });
    }
    Ok(PlacedSphere {
        uv2: [theta, phi],
        frame2,
        p2,
        p2_own,
    })
}

/// Sines and cosines of (θ, φ): `((sin θ, cos θ), (sin φ, cos φ))`.
type SinCos = ((f64, f64), (f64, f64));

/// The sphere's point at (θ, φ) in its own frame, as `Sphere::point` forms it.
fn sphere_point(r: f64, ((st, ct), (sp, cp)): SinCos) -> Vector3<f64> {
    Vector3::new(ct * cp * r, ct * sp * r, st * r)
}

/// The sphere's outward Gauss frame [x y z] at (θ, φ) in its own frame, from their sines and
/// cosines, with [`crate::LocalGeometry`]'s checks for a vanishing or parallel tangent.
fn sphere_frame(
    r: f64,
    ((st, ct), (sp, cp)): SinCos,
    theta: f64,
    phi: f64,
) -> Result<Matrix3<f64>, GeometryError> {
    // Swapped order: a = g_φ, b = g_θ.
    let a = Vector3::new((-sp * ct) * r, (cp * ct) * r, 0.0);
    let b = Vector3::new((-st * cp) * r, (-st * sp) * r, ct * r);
    let degenerate = |reason| GeometryError::Degenerate {
        surface: "sphere",
        u: theta,
        v: phi,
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
    Ok(Matrix3::from_columns(&[x, y, x.cross(&y)]))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::pair::solution_bits as bits;
    use crate::contact::pair::{PairGeometry, solution};
    use crate::shapes::{EnvironmentSurface, WheelSurface};
    use nalgebra::UnitQuaternion;

    #[test]
    fn equals_the_general_record_bit_for_bit() {
        // A second algorithm: the AD local geometries of both surfaces. Poses over all
        // orientations (Euler angles on a grid with irrational steps), heights above, at and
        // inside the plane, both signs of the coordinates, and φ across its wrap at ±π.
        let mut checked = 0;
        for (radius, height) in [(0.2, 0.02), (0.325, 0.0), (1.7, -3.1)] {
            let plane = Plane { height_m: height };
            let sphere = Sphere { radius_m: radius };
            let (env, wheel) = (
                EnvironmentSurface::Plane(plane),
                WheelSurface::Sphere(sphere),
            );
            for i in 0..400 {
                let k = i as f64;
                let q = UnitQuaternion::from_euler_angles(
                    (k * 0.7137).sin() * 3.1,
                    (k * 0.4311).cos() * 1.5,
                    k * 0.919,
                );
                let c = Vector3::new(
                    (k * 0.37).sin() * 5.0,
                    -(k * 0.13).cos() * 2.0,
                    height + radius * (k * 0.05).cos(),
                );
                let x = Pose::new(q.to_rotation_matrix(), c);
                let d = x.rotation.inverse() * (-Vector3::z());
                if d.z.abs() > 0.999 {
                    continue;
                }
                let tp = [
                    d.z.asin(),
                    d.y.atan2(d.x)
                        + if i % 3 == 0 {
                            2.0 * std::f64::consts::PI
                        } else {
                            0.0
                        },
                ];
                let uv1 = [c.x, c.y];
                let general = solution(&PairGeometry::eval(&env, &wheel, &x, uv1, tp).unwrap(), 0);
                let ours = sphere_on_plane(&plane, &sphere, &x, uv1, tp).unwrap();
                assert_eq!(
                    bits(&ours),
                    bits(&general),
                    "pose {i}: {ours:?} vs {general:?}"
                );
                // The sphere's own point is the one the sphere forms at its parameters (the
                // contact reads it instead of forming it again).
                let [t, f] = ours.coords.uv2;
                let own = Surface::point(&sphere, t, f).map(f64::to_bits);
                assert_eq!(ours.point2_own.map(|p| p.map(f64::to_bits)), Some(own));
                // The relative curvature, exact here, is the general path's to round-off.
                assert!(
                    (ours.relative_curvature_min - general.relative_curvature_min).abs()
                        < 1e-12 / radius
                );
                checked += 1;
            }
        }
        assert!(checked > 1000, "{checked} poses");
    }

    /// The closed form makes the general record's checks: a non-finite input is an error, not a
    /// solution with NaNs in it, and the sphere's frame near a pole of its parameters (θ → ±π/2,
    /// where g_φ = r cos θ (…) vanishes) is degenerate, as `LocalGeometry` judges it.
    #[test]
    fn a_non_finite_foot_or_a_pole_is_an_error() {
        let plane = Plane { height_m: 0.1 };
        let sphere = Sphere { radius_m: 0.3 };
        let x_12 = Pose::new(
            Rotation3::from_axis_angle(&Vector3::x_axis(), 1.2),
            Vector3::new(0.2, -0.4, 0.5),
        );
        let nan_foot = sphere_on_plane(&plane, &sphere, &x_12, [f64::NAN, 0.0], [0.1, -1.4]);
        assert!(
            matches!(nan_foot, Err(GeometryError::NonFinite { .. })),
            "{nan_foot:?}"
        );
        let near_pole = std::f64::consts::FRAC_PI_2 - 1e-13;
        let sc = (near_pole.sin_cos(), 0.3f64.sin_cos());
        let pole = sphere_frame(sphere.radius_m, sc, near_pole, 0.3);
        assert!(
            matches!(pole, Err(GeometryError::Degenerate { .. })),
            "{pole:?}"
        );
    }
}
