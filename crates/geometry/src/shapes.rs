//! Closed sets of surface kinds for run-time configuration: [`EnvironmentSurface`] (terrains
//! and obstacles) and [`WheelSurface`], each dispatching [`Surface`] to its variant.

use crate::GeometryError;
use crate::dem::ElevationMap;
use crate::jet::{HeightJet, SurfaceJet};
use crate::obstacle::Superellipsoid;
use crate::surface::{CurvatureBounds, Domain, Orientation, Scalar, Surface};
use crate::terrain::{FormulaTerrain, GaussianHills, InclinedPlane, Plane, Sinusoid};
use crate::wheel::{RoundedWheel, Sphere, Spheroid};

macro_rules! dispatch_surface {
    ($ty:ident { $($var:ident),* }) => {
        impl Surface for $ty {
            fn name(&self) -> &'static str {
                match self { $($ty::$var(s) => s.name()),* }
            }
            fn point<D: Scalar>(&self, u: D, v: D) -> [D; 3] {
                match self { $($ty::$var(s) => s.point(u, v)),* }
            }
            fn jet(&self, u: f64, v: f64) -> SurfaceJet {
                match self { $($ty::$var(s) => s.jet(u, v)),* }
            }
            fn domain(&self) -> Domain {
                match self { $($ty::$var(s) => s.domain()),* }
            }
            fn orientation(&self) -> Orientation {
                match self { $($ty::$var(s) => s.orientation()),* }
            }
            fn curvature_bounds(&self) -> Option<CurvatureBounds> {
                match self { $($ty::$var(s) => s.curvature_bounds()),* }
            }
            fn search_window(&self, centre: [f64; 3], radius_m: f64) -> [[f64; 2]; 2] {
                match self { $($ty::$var(s) => s.search_window(centre, radius_m)),* }
            }
        }
    };
}

/// A terrain or obstacle surface.
#[derive(Clone, Debug, PartialEq)]
pub enum EnvironmentSurface {
    /// Horizontal plane.
    Plane(Plane),
    /// Inclined plane.
    InclinedPlane(InclinedPlane),
    /// Sinusoidal terrain.
    Sinusoid(Sinusoid),
    /// Sum of Gaussian hills.
    GaussianHills(GaussianHills),
    /// Formula terrain.
    Formula(FormulaTerrain),
    /// Elevation map (bicubic spline).
    Dem(ElevationMap),
    /// Sphere, ellipsoid, superellipsoid or rounded box obstacle.
    Obstacle(Superellipsoid),
}

dispatch_surface!(EnvironmentSurface {
    Plane,
    InclinedPlane,
    Sinusoid,
    GaussianHills,
    Formula,
    Dem,
    Obstacle
});

impl EnvironmentSurface {
    /// The terrain's height jet (h, ∇h, ∇²h) at (x, y), already normalised into its domain;
    /// `None` for an obstacle, which is not a height field.
    pub fn height_jet(&self, x: f64, y: f64) -> Option<HeightJet> {
        use crate::surface::HeightField;
        match self {
            EnvironmentSurface::Plane(s) => Some(s.height_jet(x, y)),
            EnvironmentSurface::InclinedPlane(s) => Some(s.height_jet(x, y)),
            EnvironmentSurface::Sinusoid(s) => Some(s.height_jet(x, y)),
            EnvironmentSurface::GaussianHills(s) => Some(s.height_jet(x, y)),
            EnvironmentSurface::Formula(s) => Some(s.height_jet(x, y)),
            EnvironmentSurface::Dem(s) => Some(s.height_jet(x, y)),
            EnvironmentSurface::Obstacle(_) => None,
        }
    }

    /// The terrain's height h(x, y) \[m\] at a point of its domain: every terrain is a height
    /// field z = h(x, y), parametrised by (u, v) = (x, y). An obstacle is not a height field,
    /// and a point outside a DEM's extent has no height: both are errors.
    pub fn terrain_height_m(&self, x: f64, y: f64) -> Result<f64, GeometryError> {
        if let EnvironmentSurface::Obstacle(_) = self {
            return Err(GeometryError::Invalid {
                path: "terrain".into(),
                reason: "an obstacle surface is not a height field z = h(x, y)".into(),
            });
        }
        let name = Surface::name(self);
        let domain = Surface::domain(self);
        let (u, v) = (
            domain.u.normalize(x, name, "x")?,
            domain.v.normalize(y, name, "y")?,
        );
        Ok(self.point(u, v)[2])
    }
}

/// A wheel surface.
#[derive(Clone, Debug, PartialEq)]
pub enum WheelSurface {
    /// Sphere (seed B.8).
    Sphere(Sphere),
    /// Spheroid.
    Spheroid(Spheroid),
    /// Rounded cylinder.
    Rounded(RoundedWheel),
}

dispatch_surface!(WheelSurface {
    Sphere,
    Spheroid,
    Rounded
});

/// The seed's single-contact condition (§3.3, "the relative curvature of the objects in contact
/// has to be positive") checked from curvature bounds before simulating.
///
/// By Weyl's inequality `λ_min(K₁ + K̃₂) ≥ κ₁,min + κ₂,min` for every relative angle ψ, so the
/// closest pair is locally unique everywhere if the wheel's smallest principal curvature plus the
/// environment surface's smallest (most concave) one is positive. Returns that margin \[1/m\], or
/// `None` when a bound is unknown (formula terrains: checked at run time only).
pub fn single_contact_margin<S1: Surface + ?Sized, S2: Surface + ?Sized>(
    environment: &S1,
    wheel: &S2,
) -> Option<f64> {
    Some(environment.curvature_bounds()?.min + wheel.curvature_bounds()?.min)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dem::{ElevationMap, HeightGrid};

    #[test]
    fn a_terrain_s_height_is_its_height_field_and_an_obstacle_has_none() {
        let slope = 0.3f64;
        let ramp = EnvironmentSurface::InclinedPlane(InclinedPlane {
            slope_rad: slope,
            downhill_azimuth_rad: 0.0,
            height_m: 0.2,
        });
        // Descending towards +x: h = h₀ − x tan α.
        let h = ramp.terrain_height_m(1.5, -4.0).unwrap();
        assert!((h - (0.2 - 1.5 * slope.tan())).abs() < 1e-15, "{h}");
        let rock = EnvironmentSurface::Obstacle(Superellipsoid::sphere(0.1).unwrap());
        assert!(rock.terrain_height_m(0.0, 0.0).is_err());
    }

    /// A query past a surface's domain, or a non-finite one, names the surface, so a user can
    /// tell which of a scene's surfaces it was.
    #[test]
    fn a_failed_query_names_the_surface() {
        let rock = EnvironmentSurface::Obstacle(Superellipsoid::sphere(0.1).unwrap());
        let err = crate::LocalGeometry::outward(&rock, 2.0, 0.0).unwrap_err();
        assert!(err.to_string().starts_with("superellipsoid:"), "{err}");
        let plane = EnvironmentSurface::Plane(Plane { height_m: 0.0 });
        let ramp = EnvironmentSurface::InclinedPlane(InclinedPlane {
            slope_rad: 0.2,
            downhill_azimuth_rad: 0.0,
            height_m: 0.0,
        });
        for (surface, name) in [(plane, "plane"), (ramp, "inclined_plane")] {
            let err = surface.terrain_height_m(f64::NAN, 0.0).unwrap_err();
            assert!(err.to_string().starts_with(&format!("{name}:")), "{err}");
        }
    }

    #[test]
    fn an_elevation_map_has_a_height_inside_its_extent_only() {
        // 4 × 4 nodes of h = 0.5 at spacing 1 m from (0, 0): a constant is reproduced exactly.
        let grid = HeightGrid {
            nx: 4,
            ny: 4,
            x0_m: 0.0,
            y0_m: 0.0,
            dx_m: 1.0,
            dy_m: 1.0,
            heights_m: vec![0.5; 16],
        };
        let dem = EnvironmentSurface::Dem(ElevationMap::new(&grid, "test").unwrap());
        assert!((dem.terrain_height_m(1.3, 2.2).unwrap() - 0.5).abs() < 1e-15);
        let outside = dem.terrain_height_m(3.5, 1.0).unwrap_err();
        assert!(
            matches!(outside, GeometryError::OutsideDomain { param: "x", .. }),
            "{outside:?}"
        );
    }
}
