//! The quasi-static prediction set beside the simulated angle (issue: "with the passive pivots
//! taken into account"): the stability variant's rover as `roverdyn-statics` sees it, at its
//! initial configuration, every wheel a point support on the plane at its centre less its
//! radius along the plane's normal, on the variant's stuck normal and tangential contact
//! springs (the statics' `compliance`: the simulation's wheels are locked and held by friction
//! μ = 4 on those springs, so their tangential forces are shared as the springs share them, not
//! along gravity). The variant's drive and steer joints are locked in the model itself, so the
//! statics holds them without being told.

use crate::variant::Rover;
use nalgebra::Vector3;
use roverdyn_statics::{ContactSprings, StandingRover, Support, tipover};
use roverdyn_units::{deg_from_rad, rad_from_deg};

/// The prediction at one heading.
#[derive(Clone, Debug, PartialEq)]
pub struct Prediction {
    /// θ_tip [deg].
    pub tipover_deg: f64,
    /// The wheels the statics lifts first.
    pub first_liftoff: Vec<String>,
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
            Ok(Support::sphere_on_plane(
                model,
                q,
                name.clone(),
                body,
                Vector3::from(w.center_m),
                w.radius_m,
                Vector3::z(),
            )
            .on_springs(springs))
        })
        .collect::<Result<Vec<_>, String>>()?;
    let standing = StandingRover {
        model,
        q,
        supports,
        locked: Vec::new(),
    };
    let p = tipover(&standing, rad_from_deg(heading_deg)).map_err(|e| e.to_string())?;
    Ok(Prediction {
        tipover_deg: deg_from_rad(p.tipover_rad),
        first_liftoff: p
            .liftoffs
            .first()
            .map(|l| l.names.clone())
            .unwrap_or_default(),
    })
}
