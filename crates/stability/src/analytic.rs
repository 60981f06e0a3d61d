//! The quasi-static prediction set beside the simulated angle (issue: "with the passive pivots
//! taken into account"): the stability variant's rover as `roverdyn-statics` sees it, at its
//! initial configuration, every wheel a sphere on the variant's plane with the variant's normal
//! and tangential contact springs and μ, its equilibrium followed as the slope rises
//! (`tipover_along_path`: the tangential springs carry their stretch from shape to shape as the
//! simulation's do). The variant's drive and steer joints are locked in the model itself, so the
//! statics holds them without being told.

use crate::variant::Rover;
use nalgebra::Vector3;
use roverdyn_statics::{ContactSprings, StandingRover, Support, tipover_along_path};
use roverdyn_units::{deg_from_rad, rad_from_deg};

/// The prediction at one heading.
#[derive(Clone, Debug, PartialEq)]
pub struct Prediction {
    /// θ_tip [deg].
    pub tipover_deg: f64,
    /// The wheels the statics lifts first.
    pub first_liftoff: Vec<String>,
    /// Where a snap could carry it over [deg] (`TipoverPrediction::snap_tipover_rad`).
    pub snap_tipover_deg: Option<f64>,
}

/// The quasi-static θ_tip of `rover` at `heading_deg`, or why it could not be made.
pub fn predict(rover: &Rover, heading_deg: f64) -> Result<Prediction, String> {
    let scenario = rover.spec.clone().build().map_err(|e| e.to_string())?;
    let model = &scenario.model;
    let q = &scenario.initial_state.q;
    let supports = rover
        .spec
        .contact
        .wheels
        .iter()
        .zip(&rover.wheels)
        .map(|(w, name)| {
            let body = model
                .body_by_name(&w.body)
                .ok_or_else(|| format!("wheel `{name}`: no body `{}`", w.body))?;
            let springs = match (
                w.normal_stiffness_n_per_m,
                w.tangential_stiffness_n_per_m,
                w.friction_coefficient,
            ) {
                (Some(normal_n_per_m), Some(tangential_n_per_m), Some(friction_coefficient)) => {
                    ContactSprings {
                        normal_n_per_m,
                        tangential_n_per_m,
                        friction_coefficient,
                    }
                }
                _ => return Err(format!("wheel `{name}`: the variant gave it no springs")),
            };
            let mut support = Support::sphere_on_plane(
                model,
                q,
                name.clone(),
                body,
                Vector3::from(w.center_m),
                w.radius_m,
                Vector3::z(),
            )
            .on_springs(springs);
            // The variant's plane, which it seats the lowest wheel into by its static deflection.
            support.point_w.z = rover.ground_z_m;
            Ok(support)
        })
        .collect::<Result<Vec<_>, String>>()?;
    let standing = StandingRover {
        model,
        q,
        supports,
        locked: Vec::new(),
    };
    let p = tipover_along_path(&standing, rad_from_deg(heading_deg)).map_err(|e| e.to_string())?;
    Ok(Prediction {
        tipover_deg: deg_from_rad(p.tipover_rad),
        first_liftoff: p
            .liftoffs
            .first()
            .map(|l| l.names.clone())
            .unwrap_or_default(),
        snap_tipover_deg: p.snap_tipover_rad.map(deg_from_rad),
    })
}
