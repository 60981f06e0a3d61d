//! The solution record of a sphere whose closest point on a curved surface is known, with the
//! sphere's half in closed form and the numbers the general record ([`super::pair::solution`]
//! on two automatic-differentiation local geometries) gives, bit for bit, but for the relative
//! curvature.
//!
//! The environment's half is its local geometry at the foot of the sphere's centre, which the
//! foot's Newton has just evaluated. The sphere's frame and point are formed as on a plane
//! ([`super::sphere_on_plane::placed_sphere`], the AD geometry's bits), so the distance, ψ, both
//! frames and the parameters are the general record's. A sphere's shape operator is I/r in any
//! orthonormal tangent basis, so K̃₂ = P K₂ Pᵀ = I/r for the rotation P between the frames
//! (Montana 1988) and the pair's relative curvature is κ₁,min + 1/r: reported as such, the
//! general record's to round-off (the contact reads only its sign).

use super::pair::{ContactCoords, ContactSolution};
use super::sphere_on_plane::{PlacedSphere, placed_sphere};
use crate::wheel::Sphere;
use crate::{GeometryError, LocalGeometry};
use nalgebra::Rotation3;
use roverdyn_spatial::Pose;

/// The closest-pair record of `sphere` at `x_12` against the surface whose outward local
/// geometry at the pair's point is `g1`, at the sphere's parameters `theta_phi`: what
/// `solution(PairGeometry::with_g1(g1, ..), 0)` returns, the relative curvature aside.
pub(crate) fn sphere_on_surface(
    g1: &LocalGeometry,
    sphere: &Sphere,
    x_12: &Pose,
    theta_phi: [f64; 2],
) -> Result<ContactSolution, GeometryError> {
    let PlacedSphere {
        uv2, frame2, p2, ..
    } = placed_sphere(sphere, x_12, theta_phi)?;
    let d = (p2 - g1.p).dot(&g1.normal());
    let x2 = frame2.column(0).into_owned();
    let psi = (-x2.dot(&g1.y_axis())).atan2(x2.dot(&g1.x_axis()));
    Ok(ContactSolution {
        coords: ContactCoords {
            uv1: g1.uv,
            uv2,
            psi_rad: psi,
            distance_m: d,
        },
        frame1: Pose::new(Rotation3::from_matrix_unchecked(g1.frame), g1.p),
        frame2: Pose::new(Rotation3::from_matrix_unchecked(frame2), p2),
        relative_curvature_min: g1.principal_curvatures()[0] + 1.0 / sphere.radius_m,
        iterations: 0,
        point2_own: None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::pair::solution_bits as bits;
    use crate::contact::pair::{PairGeometry, solution};
    use crate::shapes::{EnvironmentSurface, WheelSurface};
    use crate::terrain::{GaussianHill, GaussianHills, Sinusoid};
    use nalgebra::{UnitQuaternion, Vector3};

    #[test]
    fn equals_the_general_record_bit_for_bit() {
        // A second algorithm: the sphere's AD local geometry placed by the pose. Poses over all
        // orientations (Euler angles on a grid with irrational steps), the surface's point
        // anywhere on a corrugation and a hill, φ across its wrap at ±π. The relative
        // curvature is the general record's to round-off of the curvatures (1e-12 of 1/r).
        let envs = [
            EnvironmentSurface::Sinusoid(Sinusoid {
                amplitude_m: 0.05,
                wavelength_m: 1.3,
                azimuth_rad: 0.4,
                phase_rad: 0.2,
            }),
            EnvironmentSurface::GaussianHills(GaussianHills {
                base_m: 0.1,
                hills: vec![GaussianHill {
                    centre_m: [0.2, -0.1],
                    height_m: 0.3,
                    sigma_m: 0.4,
                }],
            }),
        ];
        let mut checked = 0;
        for env in &envs {
            for radius in [0.1425, 0.3] {
                let sphere = Sphere { radius_m: radius };
                let wheel = WheelSurface::Sphere(sphere);
                for i in 0..300 {
                    let k = i as f64;
                    let q = UnitQuaternion::from_euler_angles(
                        (k * 0.7137).sin() * 3.1,
                        (k * 0.4311).cos() * 1.5,
                        k * 0.919,
                    );
                    let uv1 = [(k * 0.37).sin() * 1.5, -(k * 0.13).cos()];
                    let g1 = LocalGeometry::outward(env, uv1[0], uv1[1]).unwrap();
                    let c = g1.p + g1.normal() * (radius * (k * 0.05).cos());
                    let x = Pose::new(q.to_rotation_matrix(), c);
                    let d = x.rotation.inverse() * (-g1.normal());
                    if d.z.abs() > 0.999 {
                        continue;
                    }
                    let wrap = if i % 3 == 0 {
                        2.0 * std::f64::consts::PI
                    } else {
                        0.0
                    };
                    let tp = [d.z.asin(), d.y.atan2(d.x) + wrap];
                    let general = solution(&PairGeometry::with_g1(g1, &wheel, &x, tp).unwrap(), 0);
                    let ours = sphere_on_surface(&g1, &sphere, &x, tp).unwrap();
                    assert_eq!(bits(&ours), bits(&general), "pose {i}: {ours:?}");
                    assert!(
                        (ours.relative_curvature_min - general.relative_curvature_min).abs()
                            < 1e-12 / radius,
                        "{} vs {}",
                        ours.relative_curvature_min,
                        general.relative_curvature_min
                    );
                    checked += 1;
                }
            }
        }
        assert!(checked > 1000, "{checked} poses");
    }

    #[test]
    fn a_pole_or_a_parameter_off_its_domain_is_an_error() {
        // As the sphere's local geometry judges them: θ = π/2 − 1e-13 makes g_φ vanish, and a
        // latitude past the pole is off the domain.
        let env = EnvironmentSurface::Sinusoid(Sinusoid {
            amplitude_m: 0.05,
            wavelength_m: 1.3,
            azimuth_rad: 0.0,
            phase_rad: 0.0,
        });
        let g1 = LocalGeometry::outward(&env, 0.3, 0.1).unwrap();
        let sphere = Sphere { radius_m: 0.2 };
        let x = Pose::new(
            nalgebra::Rotation3::identity(),
            g1.p + Vector3::new(0.0, 0.0, 0.2),
        );
        let near_pole = std::f64::consts::FRAC_PI_2 - 1e-13;
        for tp in [[near_pole, 0.3], [2.0, 0.3]] {
            let wheel = WheelSurface::Sphere(sphere);
            assert!(PairGeometry::with_g1(g1, &wheel, &x, tp).is_err());
            assert!(sphere_on_surface(&g1, &sphere, &x, tp).is_err(), "{tp:?}");
        }
    }
}
