//! The error of joining a drivetrain to the mechanism: a field path and the reason.

/// A connection or output that does not fit the bond graph or the mechanism. `path` names the
/// field (`connect[1].joint`, `drivetrain.output[0].signal`).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{path}: {reason}")]
pub struct ComponentError {
    /// The field.
    pub path: String,
    /// What is wrong.
    pub reason: String,
}

impl ComponentError {
    pub(crate) fn new(path: impl Into<String>, reason: impl Into<String>) -> Self {
        Self {
            path: path.into(),
            reason: reason.into(),
        }
    }
}
