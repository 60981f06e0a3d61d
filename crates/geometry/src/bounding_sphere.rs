//! Bounding spheres about a surface frame's origin, for the contacts' broadphase: two surfaces
//! whose bounding spheres are apart cannot touch, so their closest pair need not be solved.
//!
//! Terrains are unbounded (`None`). A superellipsoid lies inside the box of its semi-axes
//! (`F(x) ≥ |x/a|`, `|y/b|`, `|z/c|` for its norm F, module [`crate::obstacle`]), so within that
//! box's half-diagonal. A wheel of revolution lies inside the cylinder of its radius and half
//! width, so within `√(R² + (W/2)²)`.

use crate::obstacle::Superellipsoid;
use crate::shapes::{EnvironmentSurface, WheelSurface};
use crate::wheel::{RoundedWheel, Sphere, Spheroid};
use nalgebra::Vector3;

impl EnvironmentSurface {
    /// The radius of a sphere about the surface frame's origin that holds the whole surface
    /// \[m\], or `None` for the unbounded terrains.
    pub fn bounding_radius_m(&self) -> Option<f64> {
        match self {
            EnvironmentSurface::Obstacle(o) => Some(o.bounding_radius_m()),
            _ => None,
        }
    }
}

impl WheelSurface {
    /// The radius of a sphere about the wheel centre that holds the whole wheel \[m\].
    pub fn bounding_radius_m(&self) -> f64 {
        match self {
            WheelSurface::Sphere(s) => s.bounding_radius_m(),
            WheelSurface::Spheroid(s) => s.bounding_radius_m(),
            WheelSurface::Rounded(s) => s.bounding_radius_m(),
        }
    }
}

impl Superellipsoid {
    /// The half-diagonal of the box of its semi-axes \[m\] (every exponent; exact at the box's
    /// corners as the exponents grow).
    pub fn bounding_radius_m(&self) -> f64 {
        Vector3::from(self.semi_axes_m()).norm()
    }
}

impl Sphere {
    /// Its radius \[m\].
    pub fn bounding_radius_m(&self) -> f64 {
        self.radius_m
    }
}

impl Spheroid {
    /// Its larger semi-axis \[m\].
    pub fn bounding_radius_m(&self) -> f64 {
        self.radius_m.max(self.half_width_m)
    }
}

impl RoundedWheel {
    /// `√(R² + (W/2)²)` from its support function: `h(0) = R` and `h(π/2) = W/2` are the
    /// largest radial and axial extents of the meridian (a support function is the curve's
    /// largest extent along its direction).
    pub fn bounding_radius_m(&self) -> f64 {
        let (radius, _) = self.support(0.0_f64);
        let (half_width, _) = self.support(std::f64::consts::FRAC_PI_2);
        radius.hypot(half_width)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Surface;

    /// The largest distance of sampled surface points from the frame origin (a dense
    /// latitude-longitude grid, the poles' neighbourhood included).
    fn sampled_radius<S: Surface>(s: &S) -> f64 {
        let n = 200;
        let mut r = 0.0_f64;
        for i in 1..n {
            let u = -std::f64::consts::FRAC_PI_2 + std::f64::consts::PI * i as f64 / n as f64;
            for j in 0..n {
                let v = -std::f64::consts::PI + 2.0 * std::f64::consts::PI * j as f64 / n as f64;
                r = r.max(Vector3::from(s.point(u, v)).norm());
            }
        }
        r
    }

    #[test]
    fn every_bounding_sphere_holds_its_surface_and_is_not_loose() {
        // Independent check: sampled points never lie outside the sphere (1e-12: rounding of
        // the norms), and the sphere is not loose: a wheel's within 15 % of its farthest sample
        // (exact for the sphere and spheroid, the shoulder for the rounded wheel), an
        // obstacle's within a factor 2 (the box's half-diagonal is √3 times a ball's radius).
        let obstacles = [
            Superellipsoid::sphere(0.1).unwrap(),
            Superellipsoid::ellipsoid([0.12, 0.1, 0.08]).unwrap(),
            Superellipsoid::new([0.3, 0.2, 0.1], 10, 10).unwrap(),
        ];
        for o in obstacles {
            let (bound, far) = (o.bounding_radius_m(), sampled_radius(&o));
            assert!(far <= bound * (1.0 + 1e-12), "{o:?}: {far} > {bound}");
            assert!(far > 0.5 * bound, "{o:?}: {far} vs {bound}");
        }
        let wheels = [
            WheelSurface::Sphere(Sphere { radius_m: 0.2 }),
            WheelSurface::Spheroid(Spheroid {
                radius_m: 0.15,
                half_width_m: 0.06,
            }),
            WheelSurface::Rounded(RoundedWheel::new(0.2, 0.15, 0.02, 0.3).unwrap()),
        ];
        for w in wheels {
            let (bound, far) = (w.bounding_radius_m(), sampled_radius(&w));
            assert!(far <= bound * (1.0 + 1e-12), "{w:?}: {far} > {bound}");
            assert!(far > 0.85 * bound, "{w:?}: {far} vs {bound}");
        }
        assert_eq!(
            EnvironmentSurface::Plane(crate::terrain::Plane { height_m: 0.0 }).bounding_radius_m(),
            None
        );
    }

    #[test]
    fn an_obstacle_in_the_environment_keeps_its_bounding_sphere() {
        // A rock is bounded, so the broadphase may skip it: as an environment surface it keeps
        // the half-diagonal of its semi-axes' box, by hand √(0.12² + 0.1² + 0.08²) = 0.175499 m
        // (1e-12: rounding), and that sphere holds its sampled surface (an obstacle reported
        // unbounded would never be skipped).
        let rock = Superellipsoid::ellipsoid([0.12, 0.1, 0.08]).unwrap();
        let env = EnvironmentSurface::Obstacle(rock);
        let bound = env.bounding_radius_m().expect("an obstacle is bounded");
        assert!((bound - 0.0308_f64.sqrt()).abs() < 1e-12, "{bound}");
        assert!(sampled_radius(&env) <= bound * (1.0 + 1e-12));
    }
}
