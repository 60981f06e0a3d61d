//! Closed sets of surface kinds for run-time configuration: [`EnvironmentSurface`] (terrains
//! and obstacles) and [`WheelSurface`], each dispatching [`Surface`] to its variant.

use crate::GeometryError;
use crate::dem::ElevationMap;
use crate::jet::SurfaceJet;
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
