//! The contracts of the two searches behind a contact, each against a closed form:
//! - the Newton projection moves neither point further than `max_step_m` per iteration, and
//!   reports the iterations it took;
//! - the initial contact's Nelder–Mead stage brings a coarse start within reach of a few
//!   Newton steps, and the search does not depend on where the pair sits in the world.
//!
//! Found by mutation testing (`docs/mutation_testing.md`): the other contact tests start close
//! enough for an undamped Newton iteration alone, so neither the step cap nor the Nelder–Mead
//! stage was exercised.

use nalgebra::{Rotation3, Vector3};
use roverdyn_geometry::contact::{
    InitialContactOptions, ProjectionOptions, initial_contact, project, project_settled,
};
use roverdyn_geometry::terrain::{InclinedPlane, Plane, Sinusoid};
use roverdyn_geometry::wheel::{Sphere, Spheroid};
use roverdyn_geometry::{Domain, GeometryError, HeightField, Orientation, Surface};
use roverdyn_spatial::Pose;
use std::f64::consts::FRAC_PI_2;

/// Wheel pose with the sphere's z (axle) along world −y, centre at `c`: its lowest point is
/// (θ, φ) = (0, −π/2) and its highest (0, π/2) (seed B.8).
fn wheel_pose(c: Vector3<f64>) -> Pose {
    Pose::new(Rotation3::from_axis_angle(&Vector3::x_axis(), FRAC_PI_2), c)
}

/// Newton converges quadratically to a step below 1e-12 m; 1e-9 m leaves three orders for the
/// conditioning, as in `tests/contact.rs`.
const TOL_M: f64 = 1e-9;

/// A plane sloping 30° towards azimuth 45°: its tangents g_x = (1, 0, h_x) and g_y = (0, 1, h_y)
/// are not orthogonal (g_x · g_y = h_x h_y ≠ 0), so a step's physical length is not the sum of
/// squares of its parameter parts.
fn skew_plane() -> InclinedPlane {
    InclinedPlane {
        slope_rad: 30f64.to_radians(),
        downhill_azimuth_rad: 45f64.to_radians(),
        height_m: 0.0,
    }
}

#[test]
fn a_projection_moves_its_points_no_further_than_the_step_cap_per_iteration() {
    let plane = skew_plane();
    let r = 0.3;
    let c = Vector3::new(0.2, -0.1, plane.height(0.2, -0.1) + 0.8);
    let opts = ProjectionOptions {
        max_iterations: 200,
        ..ProjectionOptions::default()
    };
    // Start 2 m away along (1, 1) on the plane, the wheel at its lowest point.
    let start = [c.x + 1.4, c.y + 1.4];
    let sol = project(
        &plane,
        &Sphere { radius_m: r },
        &wheel_pose(c),
        start,
        [0.0, -FRAC_PI_2],
        &opts,
    )
    .unwrap();
    // The foot of the perpendicular from the centre, and the distance, in closed form.
    let n = plane_normal(&plane);
    let d_centre = n.dot(&(c - Vector3::new(0.0, 0.0, plane.height(0.0, 0.0))));
    assert!(
        (sol.coords.distance_m - (d_centre - r)).abs() < TOL_M,
        "{sol:?}"
    );
    let foot = c - n * d_centre;
    let p_start = Vector3::new(start[0], start[1], plane.height(start[0], start[1]));
    // Each iteration moves the plane's point by at most max_step_m, so reaching the foot takes
    // at least |foot − start| / max_step_m of them (an undamped step would take one: Newton is
    // exact on a plane).
    let travel = (foot - p_start).norm();
    let fewest = (travel / opts.max_step_m).ceil() as usize;
    assert!(travel > 1.5, "{travel}");
    assert!(sol.iterations >= fewest, "{} < {fewest}", sol.iterations);
    // And the cap is all that slows it: once within one cap of the pair, Newton converges
    // quadratically (the error goes as κ e² with κ = 1/r ≈ 3.3 /m: 5 cm, 8 mm, 0.2 mm, 1e-7 m,
    // 1e-14 m), so at most five more iterations and one for the partial last cap.
    assert!(
        sol.iterations <= fewest + 6,
        "{} > {fewest} + 6",
        sol.iterations
    );
}

/// The outward (upward) unit normal of an inclined plane, from its tangents.
fn plane_normal(p: &InclinedPlane) -> Vector3<f64> {
    let j = p.height_jet(0.0, 0.0);
    let [hx, hy] = j.gradient;
    Vector3::new(-hx, -hy, 1.0).normalize()
}

/// `project` with a given iteration limit, from a start off the sphere's lowest point.
fn projection_limited(
    max_iterations: usize,
    uv2: [f64; 2],
) -> Result<roverdyn_geometry::contact::ContactSolution, GeometryError> {
    let opts = ProjectionOptions {
        max_iterations,
        ..ProjectionOptions::default()
    };
    let c = Vector3::new(0.1, 0.2, 0.7);
    project(
        &Plane { height_m: 0.05 },
        &Sphere { radius_m: 0.25 },
        &wheel_pose(c),
        [0.3, -0.1],
        uv2,
        &opts,
    )
}

#[test]
fn a_projection_reports_the_iterations_it_took() {
    let off_bottom = [0.2, -FRAC_PI_2 + 0.3];
    let n = projection_limited(50, off_bottom).unwrap().iterations;
    assert!(n > 2, "{n}");
    assert!((projection_limited(n, off_bottom).unwrap().coords.distance_m - 0.4).abs() < TOL_M);
    let short = projection_limited(n - 1, off_bottom).unwrap_err();
    assert!(
        matches!(short, GeometryError::NoConvergence { iterations, .. } if iterations == n - 1),
        "{short:?}"
    );
    // Started near the sphere's highest point it converges to the top, where the normals are
    // parallel, not opposite: an error that also reports the iterations it took.
    let off_top = [0.2, FRAC_PI_2 - 0.3];
    let GeometryError::NoConvergence {
        what, iterations, ..
    } = projection_limited(50, off_top).unwrap_err()
    else {
        panic!("the top is not a contact")
    };
    assert!(what.contains("parallel"), "{what}");
    assert!(iterations > 2, "{iterations}");
    let Err(GeometryError::NoConvergence { what: same, .. }) =
        projection_limited(iterations, off_top)
    else {
        panic!("the top is not a contact")
    };
    assert_eq!(same, what);
    let Err(GeometryError::NoConvergence { what: other, .. }) =
        projection_limited(iterations - 1, off_top)
    else {
        panic!("the top is not a contact")
    };
    assert_ne!(other, what, "one iteration fewer must not reach the top");
}

/// A coarse grid (3 × 3 samples per surface, one start) leaves the start tens of centimetres
/// from the pair, and four Newton steps of at most 5 cm cannot cover that: the Nelder–Mead
/// minimisation of ‖D‖² (seed B.2.3) must bring it close first.
#[test]
fn nelder_mead_brings_a_coarse_start_within_reach_of_a_few_newton_steps() {
    let plane = skew_plane();
    let r = 0.3;
    let newton_only = ProjectionOptions {
        max_iterations: 4,
        ..ProjectionOptions::default()
    };
    let opts = InitialContactOptions {
        grid: 3,
        starts: 1,
        newton: newton_only,
        ..InitialContactOptions::default()
    };
    let n = plane_normal(&plane);
    for c in [
        Vector3::new(0.0, 0.0, 0.9),
        Vector3::new(0.45, -0.3, 0.7),
        Vector3::new(-0.2, 0.35, 1.1),
    ] {
        let d_centre = n.dot(&(c - Vector3::new(0.0, 0.0, plane.height(0.0, 0.0))));
        let sol = initial_contact(&plane, &Sphere { radius_m: r }, &wheel_pose(c), &opts)
            .unwrap_or_else(|e| panic!("c = {c:?}: {e}"));
        assert!(
            (sol.coords.distance_m - (d_centre - r)).abs() < TOL_M,
            "c = {c:?}: {sol:?}"
        );
    }
}

/// The search depends only on where the wheel is relative to the terrain: over a sinusoid the
/// pair found 1000 wavelengths away is the same pair shifted by 1000 wavelengths.
#[test]
fn the_initial_contact_is_the_same_a_thousand_wavelengths_away() {
    let lambda = 1.3;
    let terrain = Sinusoid {
        amplitude_m: 0.06,
        wavelength_m: lambda,
        azimuth_rad: 0.0,
        phase_rad: 0.4,
    };
    let sphere = Sphere { radius_m: 0.25 };
    let opts = InitialContactOptions::default();
    let near = Vector3::new(0.37, -0.2, 0.45);
    let far = near + Vector3::new(1000.0 * lambda, 0.0, 0.0);
    let a = initial_contact(&terrain, &sphere, &wheel_pose(near), &opts).unwrap();
    let b = initial_contact(&terrain, &sphere, &wheel_pose(far), &opts).unwrap();
    // sin at 1000 wavelengths carries ~1e-13 of round-off in its argument; 1e-9 m is Newton's.
    assert!(
        (a.coords.distance_m - b.coords.distance_m).abs() < TOL_M,
        "{a:?}\n{b:?}"
    );
    let shift = b.frame1.translation - a.frame1.translation;
    assert!((shift - (far - near)).norm() < 1e-6, "{shift:?}");
}

/// A surface with no finite point anywhere: the search has no sample to start from.
struct Nowhere;

impl Surface for Nowhere {
    fn name(&self) -> &'static str {
        "nowhere"
    }
    fn point<D: roverdyn_geometry::Scalar>(&self, u: D, _v: D) -> [D; 3] {
        let nan = u * f64::NAN;
        [nan, nan, nan]
    }
    fn domain(&self) -> Domain {
        Domain::UNBOUNDED
    }
    fn orientation(&self) -> Orientation {
        Orientation::Outward
    }
    fn curvature_bounds(&self) -> Option<roverdyn_geometry::CurvatureBounds> {
        None
    }
}

#[test]
fn a_surface_without_a_finite_sample_is_an_error_on_either_side() {
    let pose = wheel_pose(Vector3::new(0.0, 0.0, 0.5));
    let opts = InitialContactOptions::default();
    let sphere = Sphere { radius_m: 0.25 };
    let plane = Plane { height_m: 0.0 };
    for err in [
        initial_contact(&plane, &Nowhere, &pose, &opts).unwrap_err(),
        initial_contact(&Nowhere, &sphere, &pose, &opts).unwrap_err(),
    ] {
        assert!(
            matches!(err, GeometryError::NoConvergence { what, .. } if what.contains("no valid samples")),
            "{err:?}"
        );
    }
}

/// The grid must cover the whole search window, not only the ground under the wheel: straight
/// down from this wheel is a local minimum of the distance (0.45 m to flat ground), but the
/// flank of a hill 0.6 m to the side is closer. The reference is a scan of the distance
/// from the centre to the terrain on a 1 mm grid, refined by a compass search to 1e-11 m
/// (exact for a sphere: d = min |c − q| − r).
#[test]
fn the_closest_pair_on_a_hill_beside_the_wheel_beats_the_ground_under_it() {
    // The hill beside the wheel along x, then along y: the grid must span both parameters.
    for centre_m in [[0.6, 0.05], [0.05, 0.6]] {
        closest_pair_on_a_hill_at(centre_m);
    }
}

/// Two hills on either side of the wheel, one a little taller (each side in turn): starts on each flank
/// descend to their own hill's pair, and the search must keep the closer of the two.
#[test]
fn of_two_hills_beside_the_wheel_the_closer_one_wins() {
    use roverdyn_geometry::terrain::{GaussianHill, GaussianHills};
    let hill = |x: f64, height_m: f64| GaussianHill {
        centre_m: [x, 0.0],
        height_m,
        sigma_m: 0.15,
    };
    for (left, right) in [(0.5, 0.45), (0.45, 0.5)] {
        let hills = GaussianHills {
            base_m: 0.0,
            hills: vec![hill(-0.6, left), hill(0.6, right)],
        };
        let (global, nearest_x) = scanned_closest(&hills, Vector3::new(0.0, 0.0, 0.75), 0.3);
        assert!((nearest_x > 0.0) == (right > left), "{nearest_x}");
        assert_pair_found(&hills, 0.3, Vector3::new(0.0, 0.0, 0.75), global);
    }
}

fn closest_pair_on_a_hill_at(centre_m: [f64; 2]) {
    use roverdyn_geometry::terrain::{GaussianHill, GaussianHills};
    let hills = GaussianHills {
        base_m: 0.0,
        hills: vec![GaussianHill {
            centre_m,
            height_m: 0.5,
            sigma_m: 0.15,
        }],
    };
    let (r, c) = (0.3, Vector3::new(0.0, 0.0, 0.75));
    let below = c.z - hills.height(0.0, 0.0) - r;
    let (global, _) = scanned_closest(&hills, c, r);
    assert!(
        global < below - 0.05,
        "{global} vs {below}: the hill must be closer"
    );
    assert_pair_found(&hills, r, c, global);
}

/// `min |c − q| − r` over the terrain points q (exact for a sphere of radius r at c) and its
/// x: a scan on a 1 mm grid over ±0.8 m, refined by a compass search to 1e-11 m.
fn scanned_closest<H: HeightField>(terrain: &H, c: Vector3<f64>, r: f64) -> (f64, f64) {
    let dist = |x: f64, y: f64| (c - Vector3::new(x, y, terrain.height(x, y))).norm();
    let (mut x, mut y) = (c.x, c.y);
    for i in 0..=1600 {
        for j in 0..=1600 {
            let (xi, yj) = (c.x - 0.8 + i as f64 / 1000.0, c.y - 0.8 + j as f64 / 1000.0);
            if dist(xi, yj) < dist(x, y) {
                (x, y) = (xi, yj);
            }
        }
    }
    let mut step = 1e-3;
    while step > 1e-11 {
        let moved = [(step, 0.0), (-step, 0.0), (0.0, step), (0.0, -step)]
            .into_iter()
            .find(|(dx, dy)| dist(x + dx, y + dy) < dist(x, y));
        match moved {
            Some((dx, dy)) => (x, y) = (x + dx, y + dy),
            None => step *= 0.5,
        }
    }
    (dist(x, y) - r, x)
}

/// The initial contact of a sphere of radius r at c finds the distance `global`.
fn assert_pair_found<H: HeightField>(terrain: &H, r: f64, c: Vector3<f64>, global: f64) {
    let sol = initial_contact(
        terrain,
        &Sphere { radius_m: r },
        &wheel_pose(c),
        &InitialContactOptions::default(),
    )
    .unwrap();
    // At a smooth minimum the distance is flat to second order: a point 1e-11 m off moves it
    // by ~1e-22 m, so the reference is exact to round-off.
    assert!(
        (sol.coords.distance_m - global).abs() < TOL_M,
        "c = {c:?}: {sol:?} vs {global}"
    );
}

/// The foot of the perpendicular on an inclined plane, in closed form: it lies on the plane,
/// the centre lies along the normal from it, and its parameters are its own (x, y).
#[test]
fn the_foot_on_an_inclined_plane_is_on_the_plane_below_the_point() {
    use roverdyn_geometry::contact::point_foot;
    use roverdyn_geometry::shapes::EnvironmentSurface;
    // Raised, so that the plane's height at the origin enters the foot.
    let plane = InclinedPlane {
        height_m: 0.15,
        ..skew_plane()
    };
    let env = EnvironmentSurface::InclinedPlane(plane);
    let c = Vector3::new(0.4, -0.3, 1.2);
    let foot = point_foot(&env, c, None, &ProjectionOptions::default()).unwrap();
    let p = foot.point;
    assert!((p.z - plane.height(p.x, p.y)).abs() < 1e-12, "{foot:?}");
    assert!(
        (foot.normal - plane_normal(&plane)).norm() < 1e-12,
        "{foot:?}"
    );
    assert!((c - p).cross(&foot.normal).norm() < 1e-12, "{foot:?}");
    assert!((c - p).dot(&foot.normal) > 0.0);
    assert_eq!(foot.uv, [p.x, p.y]);
}

/// On a sphere the cold start is exact: the angles of the point's direction from the centre
/// are the foot's own, whatever the point's distance; and a point at the centre still gets a
/// finite start.
#[test]
fn the_cold_start_on_a_spherical_obstacle_is_the_foot_itself() {
    use roverdyn_geometry::contact::cold_start;
    use roverdyn_geometry::obstacle::Superellipsoid;
    use roverdyn_geometry::shapes::EnvironmentSurface;
    let radius = 0.4;
    let rock = Superellipsoid::sphere(radius).unwrap();
    let env = EnvironmentSurface::Obstacle(rock);
    for c in [
        Vector3::new(1.3, -0.6, 0.9),
        Vector3::new(-0.05, 0.02, 0.03),
        Vector3::new(0.0, 2.5, -0.1),
    ] {
        let [u, v] = cold_start(&env, c);
        let p = rock.point(u, v);
        let radial = c * (radius / c.norm());
        assert!(
            (Vector3::from(p) - radial).norm() < 1e-12,
            "c = {c:?}: {p:?}"
        );
    }
    let centre = cold_start(&env, Vector3::zeros());
    assert!(centre.iter().all(|x| x.is_finite()), "{centre:?}");
}

/// A wheel's lowest point is reported as (θ, φ) = (0, −π/2): φ is wrapped into [−π, π), the
/// interval the seed's B.8 parametrisation is written on.
#[test]
fn a_sphere_wheel_reports_its_lowest_point_in_the_principal_interval() {
    let sol = initial_contact(
        &Plane { height_m: 0.0 },
        &Sphere { radius_m: 0.3 },
        &wheel_pose(Vector3::new(0.2, 0.1, 0.5)),
        &InitialContactOptions::default(),
    )
    .unwrap();
    let [theta, phi] = sol.coords.uv2;
    assert!(
        theta.abs() < TOL_M && (phi + FRAC_PI_2).abs() < TOL_M,
        "{theta}, {phi}"
    );
}

/// The foot on a curved terrain is found by Newton with the projection's step cap: from a warm
/// start 1.5 m away it needs at least travel / cap iterations, and once within a cap it
/// converges quadratically (at most six more, as for the projection). Counted as the fewest
/// iterations the search may be given and still succeed; the foot itself is the scanned
/// closest point (a sphere's foot is its centre's closest terrain point). The terrain slopes
/// along both axes (g_x · g_y = h_x h_y ≈ 0.16), so every term of the Jacobian matters.
#[test]
fn the_foot_on_a_wavy_slope_respects_the_step_cap_then_converges_quadratically() {
    use roverdyn_geometry::contact::point_foot;
    use roverdyn_geometry::shapes::EnvironmentSurface;
    use roverdyn_geometry::terrain::FormulaTerrain;
    let terrain = FormulaTerrain::parse("0.4*x + 0.4*y + 0.05*sin(3*x)").unwrap();
    let c = Vector3::new(0.3, -0.2, 0.9);
    let (global, _) = scanned_closest(&terrain, c, 0.0);
    let env = EnvironmentSurface::Formula(terrain.clone());
    // Along (1, 1), where the two tangents add: a length that subtracted them would be short.
    let start = [c.x + 1.2, c.y + 0.9];
    let cap = ProjectionOptions::default().max_step_m;
    let foot_within = |max_iterations: usize| {
        let opts = ProjectionOptions {
            max_iterations,
            ..ProjectionOptions::default()
        };
        point_foot(&env, c, Some(start), &opts)
    };
    let fewest = (1..200).find(|&n| foot_within(n).is_some()).unwrap();
    let foot = foot_within(fewest).unwrap();
    assert!(
        ((c - foot.point).norm() - global).abs() < TOL_M,
        "{foot:?} vs {global}"
    );
    let p_start = Vector3::new(start[0], start[1], terrain.height(start[0], start[1]));
    let at_least = ((foot.point - p_start).norm() / cap).ceil() as usize;
    assert!(fewest >= at_least, "{fewest} < {at_least}");
    assert!(fewest <= at_least + 6, "{fewest} > {at_least} + 6");
}

#[test]
fn a_settled_projection_comes_back_bit_for_bit_from_its_own_parameters() {
    // A spheroid wheel (the four-unknown projection) on a corrugation, at heights above and
    // into the ground and along it: from a start 2 cm and 0.1 rad off, then three times from
    // each answer's own parameters. A settled answer must come back unchanged (its iteration
    // count aside). Fewer are settled than with a sphere's two-unknown foot: both surfaces'
    // steps must move no bit, and the wheel's periodic longitude must normalize to itself.
    let ground = Sinusoid {
        amplitude_m: 0.03,
        wavelength_m: 1.1,
        azimuth_rad: 0.5,
        phase_rad: 0.3,
    };
    let wheel = Spheroid {
        radius_m: 0.2,
        half_width_m: 0.08,
    };
    let opts = ProjectionOptions::default();
    let (mut settled, mut total) = (0, 0);
    for k in 0..12 {
        let x = 0.13 * k as f64;
        let c = Vector3::new(
            x,
            0.05 * x,
            ground.height(x, 0.05 * x) + 0.19 + 0.005 * (k % 3) as f64,
        );
        let pose = wheel_pose(c);
        let mut answer = project_settled(
            &ground,
            &wheel,
            &pose,
            [c.x + 0.02, c.y - 0.02],
            [0.1, -FRAC_PI_2 + 0.1],
            &opts,
        )
        .unwrap();
        for _ in 0..3 {
            let (uv1, uv2) = (answer.0.coords.uv1, answer.0.coords.uv2);
            let again = project_settled(&ground, &wheel, &pose, uv1, uv2, &opts).unwrap();
            total += 1;
            if answer.1 {
                settled += 1;
                let strip = |mut s: roverdyn_geometry::contact::ContactSolution| {
                    s.iterations = 0;
                    s
                };
                assert_eq!(strip(again.0), strip(answer.0), "at {c}");
                assert!(again.1, "a settled answer stays settled");
            }
            answer = again;
        }
    }
    println!("{settled} of {total} answers settled");
    assert!(settled > 0, "no answer settled, so nothing was checked");
}
