//! Small value checks shared by the section's validation and the wheel-model registry; each
//! names the field path it checks.

use crate::error::ContactError;

pub(crate) fn geometry_error(e: roverdyn_geometry::GeometryError) -> ContactError {
    match e {
        roverdyn_geometry::GeometryError::Invalid { path, reason } => {
            ContactError::Invalid { path, reason }
        }
        other => ContactError::Geometry {
            context: "contact".into(),
            source: other,
        },
    }
}

pub(crate) fn positive(path: &str, v: f64) -> Result<f64, ContactError> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(ContactError::invalid(path, format!("must be > 0, got {v}")))
    }
}

pub(crate) fn non_negative(path: &str, v: f64) -> Result<f64, ContactError> {
    if v.is_finite() && v >= 0.0 {
        Ok(v)
    } else {
        Err(ContactError::invalid(
            path,
            format!("must be >= 0, got {v}"),
        ))
    }
}

pub(crate) fn required(path: &str, v: Option<f64>, why: &str) -> Result<f64, ContactError> {
    v.ok_or_else(|| ContactError::invalid(path, format!("required {why}")))
}

/// Two keys that are given together or not at all, as `(key, value)` under `path`.
pub(crate) fn both_or_neither(
    path: &str,
    a: (&str, Option<f64>),
    b: (&str, Option<f64>),
) -> Result<Option<(f64, f64)>, ContactError> {
    let missing = |k: &str, with: &str| {
        ContactError::invalid(format!("{path}.{k}"), format!("required with {with}"))
    };
    match (a.1, b.1) {
        (Some(x), Some(y)) => Ok(Some((x, y))),
        (None, None) => Ok(None),
        (Some(_), None) => Err(missing(b.0, a.0)),
        (None, Some(_)) => Err(missing(a.0, b.0)),
    }
}
