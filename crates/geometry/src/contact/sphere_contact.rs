//! The closest pair of a sphere wheel and any environment surface, by projecting the centre.
//!
//! For a sphere the four-unknown closest-pair problem reduces to two: the environment's point is
//! the foot of the perpendicular from the sphere's centre (the centre's projection onto the
//! surface, `(c − g₁) ∥ z₁`), and the sphere's point is a radius from the centre along `−z₁`. On
//! a plane the foot is in closed form; on any other surface Newton finds it from a warm start,
//! evaluating only the environment's local geometry. The solution record is then built from
//! both surfaces' local geometry at those parameters, exactly as [`super::project`] builds it at
//! its converged parameters, so the two agree to the projection's tolerance (tested) and a
//! tracked pair may switch between them.

use super::closest_point::ProjectionOptions;
use super::height_field_foot::FootJet;
use super::pair::ContactSolution;
use super::point_foot::{foot_by_newton, inclined_gradient, plane_foot};
use super::sphere_on_plane::sphere_on_plane;
use super::sphere_on_surface::sphere_on_surface;
use crate::shapes::{EnvironmentSurface, WheelSurface};
use crate::{GeometryError, LocalGeometry};
use roverdyn_spatial::Pose;

/// `|sin latitude|` above which the sphere point is too close to a pole of its latitude-longitude
/// parameters (the axle nearly along the plane's normal, a wheel lying flat); the caller falls
/// back to the general search there, as the projection itself would fail at the pole.
const POLE_SIN: f64 = 0.999;

/// The closest pair when surface 2 is a sphere at `x_12`: in closed form on a plane, by Newton
/// on the environment's parameters from `warm_uv1` on other surfaces. `None` (leave it to the
/// general search) for a wheel that is not a sphere, a surface with no warm start, a Newton
/// that does not converge, or a sphere point near a pole of its latitude-longitude parameters.
///
/// With the solution comes whether it is settled: from a warm start at its own environment
/// parameters this function returns it again, bit for bit (always on planes, whose foot does
/// not read the warm start; on other surfaces when Newton's last step moved no bit).
pub fn sphere_contact(
    env: &EnvironmentSurface,
    wheel: &WheelSurface,
    x_12: &Pose,
    warm_uv1: Option<[f64; 2]>,
    opts: &ProjectionOptions,
) -> Option<Result<(ContactSolution, bool), GeometryError>> {
    sphere_contact_with(env, wheel, x_12, warm_uv1, None, opts)
        .map(|r| r.map(|(s, settled, _)| (s, settled)))
}

/// A sphere's closest pair, whether it is settled, and the terrain's jet at its parameters.
pub type SphereContact = (ContactSolution, bool, Option<FootJet>);

/// [`sphere_contact`], reading the terrain's jet `known` instead of evaluating it where the
/// foot's Newton meets its parameters, and giving back the jet at the answer's (`None` on
/// planes and obstacles): a caller whose next warm start is the answer keeps it for the next
/// solve, which then starts without evaluating the terrain. The same numbers, bit for bit.
pub fn sphere_contact_with(
    env: &EnvironmentSurface,
    wheel: &WheelSurface,
    x_12: &Pose,
    warm_uv1: Option<[f64; 2]>,
    known: Option<&FootJet>,
    opts: &ProjectionOptions,
) -> Option<Result<SphereContact, GeometryError>> {
    let WheelSurface::Sphere(sphere) = wheel else {
        return None;
    };
    let c = x_12.translation;
    let (uv1, normal, foot, settled, jet) = match env {
        EnvironmentSurface::Plane(p) => {
            let (uv, n) = plane_foot(c, (p.height_m, 0.0, 0.0));
            (uv, n, None, true, None)
        }
        EnvironmentSurface::InclinedPlane(p) => {
            let (uv, n) = plane_foot(c, inclined_gradient(p));
            (uv, n, None, true, None)
        }
        _ => {
            let (g, settled, jet) = foot_by_newton(env, c, warm_uv1?, known, opts)?;
            (g.uv, g.normal(), Some(g), settled, jet)
        }
    };
    // The sphere point facing the environment, in the sphere's frame: r (cos θ cos φ,
    // cos θ sin φ, sin θ) along −z₁.
    let d = x_12.rotation.inverse() * (-normal);
    if d.z.abs() > POLE_SIN {
        return None;
    }
    let (theta, phi) = (d.z.asin(), d.y.atan2(d.x));
    let sol = match env {
        // The common case in closed form, the same numbers without the AD geometries.
        EnvironmentSurface::Plane(p) => sphere_on_plane(p, sphere, x_12, uv1, [theta, phi]),
        // The foot's geometry is the environment's at uv1, unless a periodic parameter wraps
        // differently when evaluated again; the sphere's half in closed form.
        _ => match foot.filter(|g| g.outward_again(env)) {
            Some(g) => sphere_on_surface(&g, sphere, x_12, [theta, phi]),
            None => LocalGeometry::outward(env, uv1[0], uv1[1])
                .and_then(|g| sphere_on_surface(&g, sphere, x_12, [theta, phi])),
        },
    };
    // As the projection does: a pair whose relative curvature is not positive (a pit tighter
    // than the wheel) is not a locally unique closest pair; the general search decides.
    match sol {
        Ok(s) if s.relative_curvature_min > 0.0 => Some(Ok((s, settled, jet))),
        Ok(_) => None,
        Err(e) => Some(Err(e)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::pair::{PairGeometry, solution};
    use crate::contact::project;
    use crate::terrain::{InclinedPlane, Plane};
    use crate::wheel::Sphere;
    use nalgebra::{UnitQuaternion, Vector3};

    /// Poses of a 0.2 m sphere: above, touching and sunk into the plane, tilted and yawed.
    fn poses() -> Vec<Pose> {
        let mut out = Vec::new();
        for (k, z) in [0.35, 0.2, 0.17, 0.05].iter().enumerate() {
            for (roll, pitch, yaw) in [(1.3, 0.2, 0.4), (-1.6, -0.3, 2.0), (1.57, 0.0, -1.0)] {
                let q = UnitQuaternion::from_euler_angles(roll, pitch, yaw + k as f64);
                out.push(Pose::new(
                    q.to_rotation_matrix(),
                    Vector3::new(0.3 * k as f64, -0.1, *z),
                ));
            }
        }
        out
    }

    fn terrains() -> [EnvironmentSurface; 2] {
        [
            EnvironmentSurface::Plane(Plane { height_m: 0.02 }),
            EnvironmentSurface::InclinedPlane(InclinedPlane {
                slope_rad: 0.35,
                downhill_azimuth_rad: 0.7,
                height_m: -0.01,
            }),
        ]
    }

    #[test]
    fn closed_form_agrees_with_the_newton_projection() {
        // Second algorithm: Newton from a warm start 5 cm and 0.2 rad off. Its step tolerance
        // is 1e-12 m; parameters agree to that over the radius, frames and distance likewise.
        let wheel = WheelSurface::Sphere(Sphere { radius_m: 0.2 });
        for env in terrains() {
            for x in poses() {
                let a = sphere_contact(&env, &wheel, &x, None, &ProjectionOptions::default())
                    .unwrap()
                    .unwrap()
                    .0;
                let uv1 = [a.coords.uv1[0] + 0.05, a.coords.uv1[1] - 0.05];
                let uv2 = [a.coords.uv2[0] + 0.2, a.coords.uv2[1] - 0.2];
                let b = project(&env, &wheel, &x, uv1, uv2, &ProjectionOptions::default()).unwrap();
                let close = |p: f64, q: f64, what: &str| {
                    assert!((p - q).abs() < 1e-10, "{what}: {p} vs {q} ({env:?}, {x:?})")
                };
                close(a.coords.distance_m, b.coords.distance_m, "distance");
                close(a.coords.psi_rad, b.coords.psi_rad, "psi");
                for k in 0..2 {
                    close(a.coords.uv1[k], b.coords.uv1[k], "uv1");
                    close(a.coords.uv2[k], b.coords.uv2[k], "uv2");
                }
                let (fa, fb) = (a.frame1.rotation.matrix(), b.frame1.rotation.matrix());
                assert!(
                    (fa - fb).norm() < 1e-10
                        && (a.frame2.translation - b.frame2.translation).norm() < 1e-10
                );
                close(
                    a.relative_curvature_min,
                    b.relative_curvature_min,
                    "curvature",
                );
            }
        }
    }

    #[test]
    fn on_planes_the_warm_start_changes_no_bit() {
        // What lets a caller reuse a plane's answer across warm starts (`foot_in_closed_form`).
        let wheel = WheelSurface::Sphere(Sphere { radius_m: 0.2 });
        let opts = ProjectionOptions::default();
        for env in terrains() {
            assert!(crate::contact::foot_in_closed_form(&env));
            for x in poses() {
                let cold = sphere_contact(&env, &wheel, &x, None, &opts)
                    .unwrap()
                    .unwrap();
                assert!(cold.1, "a plane's answer is always settled");
                for warm in [[0.0, 0.0], [3.0, -2.0], [x.translation.x, x.translation.y]] {
                    let warmed = sphere_contact(&env, &wheel, &x, Some(warm), &opts);
                    assert_eq!(warmed.unwrap().unwrap(), cold, "{env:?} from {warm:?}");
                }
            }
        }
        let hills = EnvironmentSurface::Sinusoid(crate::terrain::Sinusoid {
            amplitude_m: 0.01,
            wavelength_m: 1.0,
            azimuth_rad: 0.0,
            phase_rad: 0.0,
        });
        assert!(!crate::contact::foot_in_closed_form(&hills));
    }

    #[test]
    fn the_distance_is_the_centre_height_less_the_radius() {
        // Analytic: a sphere of radius r centred h above a horizontal plane is h − r from it.
        let wheel = WheelSurface::Sphere(Sphere { radius_m: 0.2 });
        let env = EnvironmentSurface::Plane(Plane { height_m: 0.0 });
        for x in poses() {
            let a = sphere_contact(&env, &wheel, &x, None, &ProjectionOptions::default())
                .unwrap()
                .unwrap()
                .0;
            assert!((a.coords.distance_m - (x.translation.z - 0.2)).abs() < 1e-14);
        }
    }

    #[test]
    fn cold_curved_surfaces_and_poles_are_left_to_the_search() {
        let sphere = WheelSurface::Sphere(Sphere { radius_m: 0.2 });
        let plane = EnvironmentSurface::Plane(Plane { height_m: 0.0 });
        // Axle along the normal: the facing point is a pole of the sphere's parameters.
        let flat = Pose::new(nalgebra::Rotation3::identity(), Vector3::new(0.0, 0.0, 0.3));
        assert!(
            sphere_contact(&plane, &sphere, &flat, None, &ProjectionOptions::default()).is_none()
        );
        let hills = EnvironmentSurface::Sinusoid(crate::terrain::Sinusoid {
            amplitude_m: 0.01,
            wavelength_m: 1.0,
            azimuth_rad: 0.0,
            phase_rad: 0.0,
        });
        let upright = poses()[0];
        // Without a warm start a curved surface is left to the global search.
        assert!(
            sphere_contact(
                &hills,
                &sphere,
                &upright,
                None,
                &ProjectionOptions::default()
            )
            .is_none()
        );
    }

    #[test]
    fn newton_foot_agrees_with_the_four_unknown_projection_on_curved_terrain() {
        // A sinusoid and Gaussian hills, the sphere above and sunk, from a warm start 3 cm off.
        let wheel = WheelSurface::Sphere(Sphere { radius_m: 0.2 });
        let opts = ProjectionOptions::default();
        for env in curved() {
            for x in poses() {
                let warm = [x.translation.x + 0.03, x.translation.y - 0.03];
                let a = sphere_contact(&env, &wheel, &x, Some(warm), &opts)
                    .unwrap()
                    .unwrap()
                    .0;
                // The general Newton from the same warm start (and the sphere 0.1 rad off).
                let uv2 = [a.coords.uv2[0] + 0.1, a.coords.uv2[1] - 0.1];
                let b = project(&env, &wheel, &x, warm, uv2, &opts).unwrap();
                assert!(
                    (a.coords.distance_m - b.coords.distance_m).abs() < 1e-10,
                    "{env:?}"
                );
                for k in 0..2 {
                    assert!((a.coords.uv1[k] - b.coords.uv1[k]).abs() < 1e-10);
                    assert!((a.coords.uv2[k] - b.coords.uv2[k]).abs() < 1e-10);
                }
            }
        }
    }

    /// The curved terrains of the Newton tests: a corrugation and a Gaussian hill.
    fn curved() -> [EnvironmentSurface; 2] {
        [
            EnvironmentSurface::Sinusoid(crate::terrain::Sinusoid {
                amplitude_m: 0.05,
                wavelength_m: 1.3,
                azimuth_rad: 0.4,
                phase_rad: 0.2,
            }),
            EnvironmentSurface::GaussianHills(crate::terrain::GaussianHills {
                base_m: 0.0,
                hills: vec![crate::terrain::GaussianHill {
                    centre_m: [0.2, -0.1],
                    height_m: 0.08,
                    sigma_m: 0.4,
                }],
            }),
        ]
    }

    #[test]
    fn the_record_is_the_one_built_from_scratch_at_its_parameters() {
        // The foot's geometry is reused for the record: the same bits as evaluating both
        // surfaces again at the solution's parameters, but for the relative curvature,
        // κ₁,min + 1/r in closed form (`sphere_on_surface`), the AD pair's to round-off.
        let wheel = WheelSurface::Sphere(Sphere { radius_m: 0.2 });
        let opts = ProjectionOptions::default();
        for env in curved() {
            for x in poses() {
                let warm = [x.translation.x + 0.03, x.translation.y - 0.03];
                let (a, _) = sphere_contact(&env, &wheel, &x, Some(warm), &opts)
                    .unwrap()
                    .unwrap();
                let pg = PairGeometry::eval(&env, &wheel, &x, a.coords.uv1, a.coords.uv2);
                let b = solution(&pg.unwrap(), 0);
                assert!((a.relative_curvature_min - b.relative_curvature_min).abs() < 1e-12 / 0.2);
                let exact = ContactSolution {
                    relative_curvature_min: b.relative_curvature_min,
                    ..a
                };
                assert_eq!(exact, b, "{env:?}");
            }
        }
    }

    #[test]
    fn a_settled_answer_comes_back_bit_for_bit_from_its_own_parameters() {
        // From a warm start 3 cm off, then again from each answer's parameters: a settled
        // answer must be returned unchanged; most converged answers are settled (Newton's
        // step there is far below the parameters' last bit).
        let wheel = WheelSurface::Sphere(Sphere { radius_m: 0.2 });
        let opts = ProjectionOptions::default();
        let (mut settled, mut total) = (0, 0);
        for env in curved() {
            for x in poses() {
                let warm = [x.translation.x + 0.03, x.translation.y - 0.03];
                let mut answer = sphere_contact(&env, &wheel, &x, Some(warm), &opts)
                    .unwrap()
                    .unwrap();
                for _ in 0..3 {
                    let again = sphere_contact(&env, &wheel, &x, Some(answer.0.coords.uv1), &opts)
                        .unwrap()
                        .unwrap();
                    total += 1;
                    if answer.1 {
                        settled += 1;
                        assert_eq!(again, answer, "{env:?} at {x:?}");
                    }
                    answer = again;
                }
            }
        }
        assert!(
            settled * 2 > total,
            "only {settled} of {total} answers settled"
        );
    }

    /// A pit tighter than the wheel (bottom curvature |H|/σ² = 10 /m against the wheel's
    /// 1/r = 3.3 /m) has no locally unique closest pair at its bottom: the relative curvature
    /// is negative there, so the shortcut leaves it to the general search, as the projection
    /// refuses it.
    #[test]
    fn a_pit_tighter_than_the_wheel_is_left_to_the_general_search() {
        use crate::terrain::{GaussianHill, GaussianHills};
        let pit = EnvironmentSurface::GaussianHills(GaussianHills {
            base_m: 0.0,
            hills: vec![GaussianHill {
                centre_m: [0.0, 0.0],
                height_m: -0.1,
                sigma_m: 0.1,
            }],
        });
        let wheel = WheelSurface::Sphere(Sphere { radius_m: 0.3 });
        let x_12 = Pose::new(
            UnitQuaternion::from_euler_angles(std::f64::consts::FRAC_PI_2, 0.0, 0.0).into(),
            Vector3::new(0.0, 0.0, 0.25),
        );
        let opts = ProjectionOptions::default();
        // The warm start is the pit's bottom, a stationary point of the distance.
        assert!(sphere_contact(&pit, &wheel, &x_12, Some([0.0, 0.0]), &opts).is_none());
    }
}
