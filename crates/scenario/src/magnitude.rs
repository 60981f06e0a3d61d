//! Numbers no physical quantity in SI units reaches are refused at the key the user wrote,
//! before any of them is used: a 1e308 would otherwise turn a derived quantity (an inertia, an
//! energy, a step count) infinite and fail far from its cause, at a key the user never set.
//!
//! Every finite float of the file, templates included, must be 0 or have a magnitude within
//! [`MIN_MAGNITUDE`, `MAX_MAGNITUDE`]. Products of a handful of such values stay finite (the
//! square of 1e30 is 1e60, far below f64's 1.8e308), while the largest values scenarios use
//! (contact stiffnesses of 1e12 N/m, soil moduli of 1e7) sit far inside. Non-finite values
//! (`nan`, `inf`) are left to the checks of each key, which say what the key needs.

use crate::error::ScenarioError;
use crate::toml_error::line_column;
use std::path::Path;
use toml::de::{DeTable, DeValue};

/// The largest magnitude a number in a scenario may have.
pub const MAX_MAGNITUDE: f64 = 1e30;
/// The smallest magnitude a non-zero number in a scenario may have.
pub const MIN_MAGNITUDE: f64 = 1e-30;

/// Checks every float of `doc` (parsed from `text` of `file`); the error names the first
/// offending key, as a path (`bodies[0].mass_kg`), and its line.
pub(crate) fn check(file: &Path, text: &str, doc: &DeTable<'_>) -> Result<(), ScenarioError> {
    let mut path = String::new();
    check_table(doc, &mut path).map_err(|(path, value, at)| ScenarioError {
        location: Some(line_column(text, at)),
        ..ScenarioError::new(
            file,
            path,
            format!(
                "{value:e} is outside the range of any physical quantity in SI units: a non-zero value must have a magnitude between {MIN_MAGNITUDE:e} and {MAX_MAGNITUDE:e}"
            ),
        )
    })
}

/// The key path, the value and its byte offset of the first number out of range.
type OutOfRange = (String, f64, usize);

fn check_table(table: &DeTable<'_>, path: &mut String) -> Result<(), OutOfRange> {
    for (key, value) in table.iter() {
        let len = path.len();
        if !path.is_empty() {
            path.push('.');
        }
        path.push_str(key.get_ref());
        check_value(value.get_ref(), value.span().start, path)?;
        path.truncate(len);
    }
    Ok(())
}

fn check_value(value: &DeValue<'_>, at: usize, path: &mut String) -> Result<(), OutOfRange> {
    match value {
        DeValue::Float(f) => {
            let x: f64 = f.as_str().replace('_', "").parse().unwrap_or(0.0);
            let m = x.abs();
            if x.is_finite() && m != 0.0 && !(MIN_MAGNITUDE..=MAX_MAGNITUDE).contains(&m) {
                return Err((path.clone(), x, at));
            }
            Ok(())
        }
        DeValue::Array(items) => {
            for (i, item) in items.iter().enumerate() {
                let len = path.len();
                path.push_str(&format!("[{i}]"));
                check_value(item.get_ref(), item.span().start, path)?;
                path.truncate(len);
            }
            Ok(())
        }
        DeValue::Table(t) => check_table(t, path),
        _ => Ok(()),
    }
}
