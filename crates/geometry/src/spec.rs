//! Scenario-file specs for terrains, wheels and obstacles (raw file → validated spec → built
//! surface). Units are in the keys; angles are given in degrees in files and converted to
//! radians in [`TerrainSpec::build`] / [`ObstacleSpec::pose`] (the scenario loader calls these).
//! Unknown keys are errors (`deny_unknown_fields`); `validate` errors name the field path.

use crate::GeometryError;
use crate::dem::{ElevationMap, PngScaling, read_ascii_grid, read_geotiff, read_png16};
use crate::obstacle::Superellipsoid;
use crate::shapes::{EnvironmentSurface, WheelSurface};
use crate::terrain::{FormulaTerrain, GaussianHill, GaussianHills, InclinedPlane, Plane, Sinusoid};
use crate::wheel::{RoundedWheel, Sphere, Spheroid};
use nalgebra::{Rotation3, Vector3};
use roverdyn_spatial::Pose;
use roverdyn_units::rad_from_deg;
use serde::{Deserialize, Serialize};
use std::path::Path;

fn invalid(path: &str, field: &str, reason: impl Into<String>) -> GeometryError {
    GeometryError::Invalid {
        path: format!("{path}.{field}"),
        reason: reason.into(),
    }
}

fn positive(path: &str, field: &str, v: f64) -> Result<(), GeometryError> {
    if v > 0.0 && v.is_finite() {
        Ok(())
    } else {
        Err(invalid(path, field, format!("must be > 0, got {v}")))
    }
}

fn finite(path: &str, field: &str, v: f64) -> Result<(), GeometryError> {
    if v.is_finite() {
        Ok(())
    } else {
        Err(invalid(path, field, format!("must be finite, got {v}")))
    }
}

/// One Gaussian hill in a file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HillSpec {
    /// Centre (x, y) \[m\].
    pub centre_m: [f64; 2],
    /// Peak height \[m\] (negative: pit).
    pub height_m: f64,
    /// Standard deviation \[m\].
    pub sigma_m: f64,
}

/// Elevation-file formats.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DemFormat {
    /// 16-bit (or 8-bit) grayscale PNG; needs `spacing_m` and `height_scale_m`.
    Png16,
    /// GeoTIFF, georeferenced by its own tags.
    Geotiff,
    /// ESRI ASCII grid.
    AsciiGrid,
}

/// A terrain in a scenario file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum TerrainSpec {
    /// Horizontal plane.
    Plane {
        /// Height \[m\].
        #[serde(default)]
        height_m: f64,
    },
    /// Inclined plane descending towards `downhill_azimuth_deg`.
    InclinedPlane {
        /// Slope \[deg\], in [0, 90).
        slope_deg: f64,
        /// Azimuth of steepest descent, from +x towards +y \[deg\].
        #[serde(default)]
        downhill_azimuth_deg: f64,
        /// Height at the origin \[m\].
        #[serde(default)]
        height_m: f64,
    },
    /// Sinusoidal corrugation.
    Sinusoid {
        /// Amplitude \[m\].
        amplitude_m: f64,
        /// Wavelength \[m\].
        wavelength_m: f64,
        /// Direction of variation \[deg\].
        #[serde(default)]
        azimuth_deg: f64,
        /// Phase \[deg\].
        #[serde(default)]
        phase_deg: f64,
    },
    /// Sum of Gaussian hills on a base height.
    GaussianHills {
        /// Base height \[m\].
        #[serde(default)]
        base_m: f64,
        /// The hills.
        hills: Vec<HillSpec>,
    },
    /// z = formula(x, y) \[m\].
    Formula {
        /// The formula, e.g. `"0.1*sin(x)*cos(y)"`.
        height_m: String,
    },
    /// Elevation map file.
    Dem {
        /// File format.
        format: DemFormat,
        /// File path (relative to the scenario file).
        path: String,
        /// PNG only: pixel spacing \[m\].
        #[serde(default)]
        spacing_m: Option<f64>,
        /// PNG only: metres per count.
        #[serde(default)]
        height_scale_m: Option<f64>,
        /// PNG only: height of count 0 \[m\].
        #[serde(default)]
        height_offset_m: Option<f64>,
        /// PNG only: centre of the south-west pixel \[m\].
        #[serde(default)]
        origin_m: Option<[f64; 2]>,
    },
}

impl TerrainSpec {
    /// Checks values without touching files (`path` is this spec's field path).
    pub fn validate(&self, path: &str) -> Result<(), GeometryError> {
        match self {
            TerrainSpec::Plane { height_m } => finite(path, "height_m", *height_m),
            TerrainSpec::InclinedPlane {
                slope_deg,
                downhill_azimuth_deg,
                height_m,
            } => {
                if !(*slope_deg >= 0.0 && *slope_deg < 90.0) {
                    return Err(invalid(
                        path,
                        "slope_deg",
                        format!("must be in [0, 90), got {slope_deg}"),
                    ));
                }
                finite(path, "downhill_azimuth_deg", *downhill_azimuth_deg)?;
                finite(path, "height_m", *height_m)
            }
            TerrainSpec::Sinusoid {
                amplitude_m,
                wavelength_m,
                azimuth_deg,
                phase_deg,
            } => {
                finite(path, "amplitude_m", *amplitude_m)?;
                positive(path, "wavelength_m", *wavelength_m)?;
                finite(path, "azimuth_deg", *azimuth_deg)?;
                finite(path, "phase_deg", *phase_deg)
            }
            TerrainSpec::GaussianHills { base_m, hills } => {
                finite(path, "base_m", *base_m)?;
                for (i, h) in hills.iter().enumerate() {
                    let p = format!("{path}.hills[{i}]");
                    finite(&p, "centre_m[0]", h.centre_m[0])?;
                    finite(&p, "centre_m[1]", h.centre_m[1])?;
                    finite(&p, "height_m", h.height_m)?;
                    positive(&p, "sigma_m", h.sigma_m)?;
                }
                Ok(())
            }
            TerrainSpec::Formula { height_m } => FormulaTerrain::parse(height_m)
                .map(|_| ())
                .map_err(|e| invalid(path, "height_m", e.to_string())),
            TerrainSpec::Dem {
                format,
                spacing_m,
                height_scale_m,
                ..
            } => {
                if *format == DemFormat::Png16 {
                    let s = spacing_m
                        .ok_or_else(|| invalid(path, "spacing_m", "required for png16"))?;
                    positive(path, "spacing_m", s)?;
                    let k = height_scale_m
                        .ok_or_else(|| invalid(path, "height_scale_m", "required for png16"))?;
                    positive(path, "height_scale_m", k)?;
                } else if spacing_m.is_some() || height_scale_m.is_some() {
                    return Err(invalid(
                        path,
                        "spacing_m",
                        "only for png16 (GeoTIFF and ASCII grids carry their own spacing)",
                    ));
                }
                Ok(())
            }
        }
    }

    /// Validates, converts degrees to radians and builds the surface; DEM paths are resolved
    /// against `base_dir` (the scenario file's directory).
    pub fn build(&self, path: &str, base_dir: &Path) -> Result<EnvironmentSurface, GeometryError> {
        self.validate(path)?;
        Ok(match self {
            TerrainSpec::Plane { height_m } => EnvironmentSurface::Plane(Plane {
                height_m: *height_m,
            }),
            TerrainSpec::InclinedPlane {
                slope_deg,
                downhill_azimuth_deg,
                height_m,
            } => EnvironmentSurface::InclinedPlane(InclinedPlane {
                slope_rad: rad_from_deg(*slope_deg),
                downhill_azimuth_rad: rad_from_deg(*downhill_azimuth_deg),
                height_m: *height_m,
            }),
            TerrainSpec::Sinusoid {
                amplitude_m,
                wavelength_m,
                azimuth_deg,
                phase_deg,
            } => EnvironmentSurface::Sinusoid(Sinusoid {
                amplitude_m: *amplitude_m,
                wavelength_m: *wavelength_m,
                azimuth_rad: rad_from_deg(*azimuth_deg),
                phase_rad: rad_from_deg(*phase_deg),
            }),
            TerrainSpec::GaussianHills { base_m, hills } => {
                EnvironmentSurface::GaussianHills(GaussianHills {
                    base_m: *base_m,
                    hills: hills
                        .iter()
                        .map(|h| GaussianHill {
                            centre_m: h.centre_m,
                            height_m: h.height_m,
                            sigma_m: h.sigma_m,
                        })
                        .collect(),
                })
            }
            TerrainSpec::Formula { height_m } => EnvironmentSurface::Formula(
                FormulaTerrain::parse(height_m)
                    .map_err(|e| invalid(path, "height_m", e.to_string()))?,
            ),
            TerrainSpec::Dem {
                format,
                path: file,
                spacing_m,
                height_scale_m,
                height_offset_m,
                origin_m,
            } => {
                let full = base_dir.join(file);
                let grid = match format {
                    DemFormat::Png16 => read_png16(
                        &full,
                        &PngScaling {
                            spacing_m: spacing_m.unwrap_or(f64::NAN),
                            height_scale_m: height_scale_m.unwrap_or(f64::NAN),
                            height_offset_m: height_offset_m.unwrap_or(0.0),
                            origin_m: origin_m.unwrap_or([0.0, 0.0]),
                        },
                    ),
                    DemFormat::Geotiff => read_geotiff(&full),
                    DemFormat::AsciiGrid => read_ascii_grid(&full),
                }
                .map_err(|e| invalid(path, "path", e.to_string()))?;
                EnvironmentSurface::Dem(
                    ElevationMap::new(&grid, file)
                        .map_err(|e| invalid(path, "path", e.to_string()))?,
                )
            }
        })
    }
}

/// A wheel surface in a scenario file (surface frame: z = axle).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum WheelShapeSpec {
    /// Sphere (seed B.8).
    Sphere {
        /// Radius \[m\].
        radius_m: f64,
    },
    /// Spheroid.
    Spheroid {
        /// Tread radius \[m\].
        radius_m: f64,
        /// Semi-axis along the axle \[m\].
        half_width_m: f64,
    },
    /// Rounded cylinder with a crowned tread.
    RoundedCylinder {
        /// Outer radius \[m\].
        radius_m: f64,
        /// Total width \[m\].
        width_m: f64,
        /// Shoulder radius \[m\].
        shoulder_radius_m: f64,
        /// Crown radius of curvature of the tread \[m\].
        crown_radius_m: f64,
    },
}

impl WheelShapeSpec {
    /// Validates and builds the wheel surface (errors carry `path`).
    pub fn build(&self, path: &str) -> Result<WheelSurface, GeometryError> {
        Ok(match self {
            WheelShapeSpec::Sphere { radius_m } => {
                positive(path, "radius_m", *radius_m)?;
                WheelSurface::Sphere(Sphere {
                    radius_m: *radius_m,
                })
            }
            WheelShapeSpec::Spheroid {
                radius_m,
                half_width_m,
            } => {
                positive(path, "radius_m", *radius_m)?;
                positive(path, "half_width_m", *half_width_m)?;
                WheelSurface::Spheroid(Spheroid {
                    radius_m: *radius_m,
                    half_width_m: *half_width_m,
                })
            }
            WheelShapeSpec::RoundedCylinder {
                radius_m,
                width_m,
                shoulder_radius_m,
                crown_radius_m,
            } => WheelSurface::Rounded(
                RoundedWheel::new(*radius_m, *width_m, *shoulder_radius_m, *crown_radius_m)
                    .map_err(|e| match e {
                        GeometryError::Invalid { path: p, reason } => GeometryError::Invalid {
                            path: format!("{path}.{p}"),
                            reason,
                        },
                        other => other,
                    })?,
            ),
        })
    }

    /// Validates without keeping the result.
    pub fn validate(&self, path: &str) -> Result<(), GeometryError> {
        self.build(path).map(|_| ())
    }
}

/// Obstacle shapes in a scenario file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum ObstacleShapeSpec {
    /// Spherical rock.
    Sphere {
        /// Radius \[m\].
        radius_m: f64,
    },
    /// Ellipsoidal rock.
    Ellipsoid {
        /// Semi-axes (a, b, c) \[m\].
        semi_axes_m: [f64; 3],
    },
    /// Superellipsoid (even exponents, `exponent_z` a multiple of `exponent_xy`).
    Superellipsoid {
        /// Semi-axes \[m\].
        semi_axes_m: [f64; 3],
        /// Exponent p of the x–y pair.
        exponent_xy: i32,
        /// Exponent q towards z.
        exponent_z: i32,
    },
    /// Box with rounded edges (superellipsoid with equal exponents; 8 by default).
    RoundedBox {
        /// Half extents \[m\].
        half_extents_m: [f64; 3],
        /// Roundness exponent (even, larger = sharper).
        #[serde(default = "default_box_exponent")]
        exponent: i32,
    },
}

fn default_box_exponent() -> i32 {
    8
}

/// An obstacle placed in the world.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ObstacleSpec {
    /// The shape.
    pub shape: ObstacleShapeSpec,
    /// Position of the obstacle frame in the world \[m\].
    pub position_m: [f64; 3],
    /// Roll, pitch, yaw \[deg\]: `R_WO = Rz(yaw) Ry(pitch) Rx(roll)`.
    #[serde(default)]
    pub rpy_deg: [f64; 3],
}

impl ObstacleSpec {
    /// Validates and builds the surface and its world pose `X_WO`.
    pub fn build(&self, path: &str) -> Result<(EnvironmentSurface, Pose), GeometryError> {
        let shape_path = format!("{path}.shape");
        let prefix = |e: GeometryError| match e {
            GeometryError::Invalid { path: p, reason } => GeometryError::Invalid {
                path: format!("{shape_path}.{p}"),
                reason,
            },
            other => other,
        };
        let s = match &self.shape {
            ObstacleShapeSpec::Sphere { radius_m } => {
                positive(&shape_path, "radius_m", *radius_m)?;
                Superellipsoid::sphere(*radius_m)
            }
            ObstacleShapeSpec::Ellipsoid { semi_axes_m } => Superellipsoid::ellipsoid(*semi_axes_m),
            ObstacleShapeSpec::Superellipsoid {
                semi_axes_m,
                exponent_xy,
                exponent_z,
            } => Superellipsoid::new(*semi_axes_m, *exponent_xy, *exponent_z),
            ObstacleShapeSpec::RoundedBox {
                half_extents_m,
                exponent,
            } => Superellipsoid::new(*half_extents_m, *exponent, *exponent).map_err(|e| match e {
                GeometryError::Invalid { reason, .. } => GeometryError::Invalid {
                    path: "exponent".into(),
                    reason,
                },
                other => other,
            }),
        }
        .map_err(prefix)?;
        Ok((EnvironmentSurface::Obstacle(s), self.pose(path)?))
    }

    /// The world pose `X_WO` (degrees converted here).
    pub fn pose(&self, path: &str) -> Result<Pose, GeometryError> {
        for (i, v) in self.position_m.iter().enumerate() {
            finite(path, &format!("position_m[{i}]"), *v)?;
        }
        for (i, v) in self.rpy_deg.iter().enumerate() {
            finite(path, &format!("rpy_deg[{i}]"), *v)?;
        }
        let [r, p, y] = self.rpy_deg.map(rad_from_deg);
        Ok(Pose::new(
            Rotation3::from_euler_angles(r, p, y),
            Vector3::from(self.position_m),
        ))
    }

    /// Validates without keeping the result.
    pub fn validate(&self, path: &str) -> Result<(), GeometryError> {
        self.build(path).map(|_| ())
    }
}
