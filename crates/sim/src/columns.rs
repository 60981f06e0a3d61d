//! The time-series layout: which columns a model's run writes, and how a state fills a row.

use nalgebra::{DVector, UnitQuaternion, Vector3};
use roverdyn_multibody::{JointKind, Model};
use roverdyn_system::Component;

/// Per-component audit columns, after `audit.<component>.`: the power it delivers into the
/// mechanism through its ports, what its sources supply, what its resistors dissipate, the
/// energy it stores, and the supplied and dissipated energy since the start.
pub const AUDIT_COLUMNS: [&str; 6] = [
    "port_w",
    "supplied_w",
    "dissipated_w",
    "stored_j",
    "supplied_j",
    "dissipated_j",
];

/// The audit columns of every component, `audit.<component>.<column>`, after all the
/// components' own signals.
pub fn audit_column_names(components: &[Box<dyn Component + '_>]) -> Vec<String> {
    components
        .iter()
        .flat_map(|c| {
            AUDIT_COLUMNS
                .iter()
                .map(move |s| format!("audit.{}.{s}", c.name()))
        })
        .collect()
}

/// The columns every run writes after the joint columns, in this order.
pub const ENERGY_COLUMNS: [&str; 6] = [
    "energy.kinetic",
    "energy.potential",
    "energy.residual",
    "energy.supplied",
    "energy.dissipated",
    "energy.constraint_work",
];

/// Column names for `model`: `t`, then per joint `<joint>.q`, `<joint>.v` (revolute, prismatic)
/// or the 13 free-joint columns, then the energy columns, then the loop violation.
pub fn column_names(model: &Model) -> Vec<String> {
    let mut names = vec!["t".to_string()];
    for joint in model.joints() {
        let suffixes: &[&str] = match joint.kind {
            JointKind::Revolute { .. } | JointKind::Prismatic { .. } => &["q", "v"],
            JointKind::Free => &[
                "px", "py", "pz", "qw", "qx", "qy", "qz", "wx", "wy", "wz", "vx", "vy", "vz",
            ],
            JointKind::Fixed => &[],
        };
        names.extend(suffixes.iter().map(|s| format!("{}.{s}", joint.name)));
    }
    names.extend(ENERGY_COLUMNS.iter().map(|s| s.to_string()));
    names.push("loops.position_error_m".to_string());
    names
}

/// Appends the joint columns of state `(q, v)` to `row`, in `column_names` order.
///
/// Free joints store the body twist; the file gives the angular velocity in the body frame and
/// the linear velocity of the body origin in the world frame (`R_WB v_B`), as documented.
pub fn push_joint_values(model: &Model, q: &DVector<f64>, v: &DVector<f64>, row: &mut Vec<f64>) {
    for joint in model.joints() {
        let (iq, iv) = (joint.q_offset, joint.v_offset);
        match joint.kind {
            JointKind::Revolute { .. } | JointKind::Prismatic { .. } => {
                row.push(q[iq]);
                row.push(v[iv]);
            }
            JointKind::Free => {
                row.extend(q.rows(iq, 7).iter());
                let r_wb = UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(
                    q[iq + 3],
                    q[iq + 4],
                    q[iq + 5],
                    q[iq + 6],
                ));
                let w_b = Vector3::new(v[iv], v[iv + 1], v[iv + 2]);
                let v_w = r_wb * Vector3::new(v[iv + 3], v[iv + 4], v[iv + 5]);
                row.extend(w_b.iter());
                row.extend(v_w.iter());
            }
            JointKind::Fixed => {}
        }
    }
}
