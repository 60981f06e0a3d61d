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
        let suffixes = joint_suffixes(&joint.kind);
        names.extend(suffixes.iter().map(|s| format!("{}.{s}", joint.name)));
    }
    names.extend(ENERGY_COLUMNS.iter().map(|s| s.to_string()));
    names.push("loops.position_error_m".to_string());
    names
}

/// Two sources that would write a column of the same name.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error(
    "two output columns would be named `{column}`: one from {first}, one from {second}; rename one of them"
)]
pub struct DuplicateColumn {
    /// The column name.
    pub column: String,
    /// What writes the first of them (`joint `hinge``, `the signals of component 2 `left``).
    pub first: String,
    /// What writes the second.
    pub second: String,
}

/// Every output column of `model` with `components`, in file order (`t`, joints, energies,
/// loop error, the components' signals, their audit columns), each with the source that writes
/// it; an error names both sources of the first column that appears twice.
pub fn unique_columns(
    model: &Model,
    components: &[Box<dyn Component + '_>],
) -> Result<Vec<String>, DuplicateColumn> {
    let mut labelled: Vec<(String, String)> = Vec::new();
    let run = "the run's own columns";
    labelled.push(("t".into(), run.into()));
    for joint in model.joints() {
        let source = format!("joint `{}`", joint.name);
        labelled.extend(
            joint_suffixes(&joint.kind)
                .iter()
                .map(|s| (format!("{}.{s}", joint.name), source.clone())),
        );
    }
    labelled.extend(ENERGY_COLUMNS.iter().map(|s| (s.to_string(), run.into())));
    labelled.push(("loops.position_error_m".into(), run.into()));
    // Numbered as `roverdyn check` lists them, since two components may share a name.
    for (k, c) in components.iter().enumerate() {
        let source = format!("the signals of component {} `{}`", k + 1, c.name());
        labelled.extend(
            c.signal_names()
                .into_iter()
                .map(|s| (format!("{}.{s}", c.name()), source.clone())),
        );
    }
    for (k, c) in components.iter().enumerate() {
        let source = format!("the audit of component {} `{}`", k + 1, c.name());
        labelled.extend(
            AUDIT_COLUMNS
                .iter()
                .map(|s| (format!("audit.{}.{s}", c.name()), source.clone())),
        );
    }
    let mut seen: std::collections::HashMap<&str, &str> = std::collections::HashMap::new();
    for (column, source) in &labelled {
        if let Some(first) = seen.insert(column, source) {
            return Err(DuplicateColumn {
                column: column.clone(),
                first: first.to_string(),
                second: source.clone(),
            });
        }
    }
    Ok(labelled.into_iter().map(|(c, _)| c).collect())
}

/// The suffixes of a joint's columns, after `<joint>.`.
fn joint_suffixes(kind: &JointKind) -> &'static [&'static str] {
    match kind {
        JointKind::Revolute { .. } | JointKind::Prismatic { .. } => &["q", "v"],
        JointKind::Free => &[
            "px", "py", "pz", "qw", "qx", "qy", "qz", "wx", "wy", "wz", "vx", "vy", "vz",
        ],
        JointKind::Fixed => &[],
    }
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
