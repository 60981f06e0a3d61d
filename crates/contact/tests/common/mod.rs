//! Small mechanisms and contacts shared by the physics tests.

#![allow(dead_code)] // each test file uses its own subset

use nalgebra::Vector3;
use roverdyn_contact::{InteractionModel, WheelContact};
use roverdyn_geometry::shapes::{EnvironmentSurface, WheelSurface};
use roverdyn_geometry::terrain::Plane;
use roverdyn_geometry::wheel::Sphere;
use roverdyn_integrators::{IntegratorKind, IntegratorSettings};
use roverdyn_multibody::Model;
use roverdyn_sim::{RunOutcome, RunSettings, TimeSeries};
use roverdyn_spatial::Pose;
use roverdyn_terramechanics::models::tangential_spring::KelvinVoigt;

pub mod rig;

use roverdyn_test_support::free_body;
pub use roverdyn_test_support::free_state;

pub const G: f64 = 9.81;

pub fn rk4(duration_s: f64, dt_s: f64, sample_interval_s: f64) -> RunSettings {
    RunSettings::new(
        duration_s,
        dt_s,
        IntegratorSettings::new(IntegratorKind::Rk4),
    )
    .sampled_every(sample_interval_s)
}

/// A solid sphere (I = 2/5 m r²) on a free joint, gravity `g_w`.
pub fn ball(mass: f64, radius: f64, g_w: Vector3<f64>) -> Model {
    let i = 0.4 * mass * radius * radius;
    free_body("ball", mass, [i; 3], g_w)
}

pub fn kv(k: f64, d: f64) -> KelvinVoigt {
    KelvinVoigt {
        stiffness_n_per_m: k,
        damping_n_s_per_m: d,
    }
}

/// A spherical wheel on body `body`, axle along body y (surface frame z → body y).
pub fn sphere_wheel(model: &Model, body: &str, radius: f64) -> WheelContact {
    // R_BS maps S's z (the axle) onto body y: a rotation of −90° about x.
    let x_bs = Pose::from_axis_angle(&Vector3::x_axis(), -std::f64::consts::FRAC_PI_2);
    WheelContact::new(
        format!("{body}_contact"),
        model,
        body,
        x_bs,
        WheelSurface::Sphere(Sphere { radius_m: radius }),
        radius,
        0.5 * radius,
    )
    .unwrap()
}

pub fn plane(height_m: f64) -> EnvironmentSurface {
    EnvironmentSurface::Plane(Plane { height_m })
}

pub fn rigid(k_n: f64, d_n: f64, k_t: f64, d_t: f64, mu: f64) -> InteractionModel {
    InteractionModel::rigid(kv(k_n, d_n), kv(k_t, d_t), mu).unwrap()
}

/// The last value of column `name`.
pub fn last(series: &TimeSeries, name: &str) -> f64 {
    *series
        .column(name)
        .unwrap_or_else(|| panic!("no column {name}"))
        .last()
        .unwrap()
}

pub fn col(series: &TimeSeries, name: &str) -> Vec<f64> {
    series
        .column(name)
        .unwrap_or_else(|| panic!("no column {name}"))
}

/// Largest |audit residual| and the energy moved (|dissipated| + |ΔV_gravity| scale).
pub fn audit(out: &RunOutcome) -> (f64, f64) {
    let res = col(&out.series, "energy.residual");
    let diss = col(&out.series, "energy.dissipated");
    let max_res = res.iter().fold(0.0_f64, |a, r| a.max(r.abs()));
    (max_res, diss.last().copied().unwrap_or(0.0).abs())
}
