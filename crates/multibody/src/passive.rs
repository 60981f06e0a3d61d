//! Passive joint forces: viscous damping and compliant stops.

use nalgebra::DVector;

use crate::{JointStop, Model};

/// Dissipated power of the passive elements [W], both ≥ 0.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PassivePower {
    /// Viscous joint damping.
    pub damping_w: f64,
    /// Dampers of compliant stops.
    pub stop_damping_w: f64,
}

/// Force of a compliant stop at coordinate `q`, rate `qd`: returns `(total, spring part)`.
///
/// Kelvin–Voigt penalty `k δ − c q̇` on the penetration δ beyond a limit, clamped so the stop only
/// pushes (Hunt & Crossley 1975, *J. Appl. Mech.* 42, discuss the pulling artefact this clamp
/// removes). The spring part `k δ` derives from the potential `½ k δ²`; the rest is dissipative.
pub fn stop_force(stop: &JointStop, q: f64, qd: f64) -> (f64, f64) {
    if q < stop.lower {
        let spring = stop.stiffness * (stop.lower - q);
        ((spring - stop.damping * qd).max(0.0), spring)
    } else if q > stop.upper {
        let spring = -stop.stiffness * (q - stop.upper);
        ((spring - stop.damping * qd).min(0.0), spring)
    } else {
        (0.0, 0.0)
    }
}

/// `−∂F/∂q̇` of the stop force of [`stop_force`]: the damping `c` while the stop is engaged and
/// its force not clamped, 0 otherwise [N·s/m or N·m·s/rad].
pub fn stop_damping_slope(stop: &JointStop, q: f64, qd: f64) -> f64 {
    let engaged = if q < stop.lower {
        stop.stiffness * (stop.lower - q) - stop.damping * qd > 0.0
    } else if q > stop.upper {
        -stop.stiffness * (q - stop.upper) - stop.damping * qd < 0.0
    } else {
        false
    };
    if engaged { stop.damping } else { 0.0 }
}

/// Potential energy `½ k δ²` stored in a compliant stop [J].
pub fn stop_energy(stop: &JointStop, q: f64) -> f64 {
    let delta = if q < stop.lower {
        stop.lower - q
    } else if q > stop.upper {
        q - stop.upper
    } else {
        0.0
    };
    0.5 * stop.stiffness * delta * delta
}

/// Writes the passive generalised forces (damping `−c q̇` plus stop forces) into `out`
/// (length nv) and returns the dissipated powers.
#[inline]
pub fn passive_forces(
    model: &Model,
    q: &DVector<f64>,
    v: &DVector<f64>,
    out: &mut DVector<f64>,
) -> PassivePower {
    out.as_mut_slice().fill(0.0);
    let mut power = PassivePower::default();
    for joint in model.joints.iter().filter(|j| j.nv() == 1) {
        let (qi, vi) = (q[joint.q_offset], v[joint.v_offset]);
        let damping = -joint.damping * vi;
        power.damping_w -= damping * vi;
        let mut total = damping;
        if let Some(stop) = &joint.stop {
            let (force, spring) = stop_force(stop, qi, vi);
            power.stop_damping_w -= (force - spring) * vi;
            total += force;
        }
        out[joint.v_offset] = total;
    }
    power
}

/// Total spring energy of all compliant stops [J].
pub fn stops_potential_energy(model: &Model, q: &DVector<f64>) -> f64 {
    model
        .joints
        .iter()
        .filter_map(|j| j.stop.as_ref().map(|s| stop_energy(s, q[j.q_offset])))
        .sum()
}
