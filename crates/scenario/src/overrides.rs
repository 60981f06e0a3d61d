//! Command-line overrides of scenario keys (`--set simulation.dt_s=5e-4 --set
//! contact.wheels[2].radius_m=0.15`), for sweeps and convergence checks.
//!
//! An override replaces (or adds) one key of the parsed file before templates are expanded, so
//! it wins over a template's value and is then validated exactly like a value written in the
//! file. Its value is a TOML value (`5e-4`, `true`, `"rigid"`, `[0, 1, 0]`); a bare word that
//! is not one (`rigid`) is taken as a string. Errors in an overridden value are reported at
//! the key, where the file's own value stood (or at its table, for a new key), and those found
//! while parsing and validating say which override gave it (the model builder's later checks
//! name the key only).

use crate::error::ScenarioError;
use std::borrow::Cow;
use std::path::Path;
use toml::Spanned;
use toml::de::{DeArray, DeTable, DeValue};

/// One `PATH=VALUE` override.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Override {
    /// The key path, `contact.wheels[2].radius_m`.
    pub path: String,
    /// The value as written, TOML syntax.
    pub value: String,
}

/// One step of a key path: a key, optionally indexed (`wheels[2]`).
#[derive(Clone, Debug, PartialEq, Eq)]
struct Step {
    key: String,
    index: Option<usize>,
}

impl Override {
    /// Parses `PATH=VALUE`.
    pub fn parse(arg: &str) -> Result<Self, String> {
        let (path, value) = arg
            .split_once('=')
            .ok_or_else(|| format!("`{arg}`: expected KEY.PATH=VALUE"))?;
        let o = Self {
            path: path.trim().to_string(),
            value: value.trim().to_string(),
        };
        o.steps()?;
        Ok(o)
    }

    /// The path's steps, checked: non-empty keys, indexes that are whole numbers.
    fn steps(&self) -> Result<Vec<Step>, String> {
        let bad = |why: &str| format!("`{}`: {why}", self.path);
        self.path
            .split('.')
            .map(|part| {
                let (key, index) = match part.split_once('[') {
                    Some((key, rest)) => {
                        let i = rest
                            .strip_suffix(']')
                            .and_then(|n| n.parse::<usize>().ok())
                            .ok_or_else(|| bad("an index is written [N], N a whole number"))?;
                        (key, Some(i))
                    }
                    None => (part, None),
                };
                if key.is_empty() {
                    return Err(bad("empty key"));
                }
                Ok(Step {
                    key: key.to_string(),
                    index,
                })
            })
            .collect()
    }

    /// The value as a TOML value, its spans all set to `span`; a bare word is a string.
    fn value_at(&self, span: std::ops::Range<usize>) -> Result<DeValue<'_>, String> {
        let v = match DeValue::parse(&self.value) {
            Ok(v) => v.into_inner(),
            Err(_) if is_bare_word(&self.value) => {
                DeValue::String(Cow::Borrowed(self.value.as_str()))
            }
            Err(e) => {
                return Err(format!(
                    "`{}` is not a TOML value: {}",
                    self.value,
                    e.message()
                ));
            }
        };
        respan(v, &span)
    }
}

/// A word a user would not quote: letters, digits, `-`, `_`, `.`.
fn is_bare_word(s: &str) -> bool {
    !s.is_empty()
        && s.chars()
            .all(|c| c.is_alphanumeric() || matches!(c, '-' | '_' | '.'))
}

/// `v` with every nested span replaced by `span`, so errors inside it point into the file.
/// Tables are refused: an override sets one key, its table is the path.
fn respan<'i>(v: DeValue<'i>, span: &std::ops::Range<usize>) -> Result<DeValue<'i>, String> {
    match v {
        DeValue::Array(items) => {
            let mut out = DeArray::new();
            for item in items {
                out.push(Spanned::new(span.clone(), respan(item.into_inner(), span)?));
            }
            Ok(DeValue::Array(out))
        }
        DeValue::Table(_) => Err("a table cannot be set at once; set its keys one by one".into()),
        scalar => Ok(scalar),
    }
}

/// Applies `overrides` to the parsed file `doc` (of `file`, spanning `len` bytes).
pub(crate) fn apply<'i>(
    file: &Path,
    doc: &mut DeTable<'i>,
    len: usize,
    overrides: &'i [Override],
) -> Result<(), ScenarioError> {
    for o in overrides {
        let err = |reason: String| {
            ScenarioError::new(
                file,
                o.path.clone(),
                format!("{reason} (from --set {}={})", o.path, o.value),
            )
        };
        let steps = o.steps().map_err(err)?;
        set(doc, 0..len, &steps, o).map_err(err)?;
    }
    Ok(())
}

/// Sets the key at `steps` below `table` (whose span is `span`), creating missing tables.
fn set<'i>(
    table: &mut DeTable<'i>,
    span: std::ops::Range<usize>,
    steps: &[Step],
    o: &'i Override,
) -> Result<(), String> {
    let Some((step, rest)) = steps.split_first() else {
        return Err("empty path".into());
    };
    if rest.is_empty() && step.index.is_none() {
        let at = table.get(step.key.as_str()).map_or(span, |v| v.span());
        let value = Spanned::new(at.clone(), o.value_at(at.clone())?);
        table.insert(Spanned::new(at, Cow::Owned(step.key.clone())), value);
        return Ok(());
    }
    if !table.contains_key(step.key.as_str()) {
        if step.index.is_some() {
            return Err(format!("`{}` has no entries to index", step.key));
        }
        let new = Spanned::new(span.clone(), DeValue::Table(DeTable::default()));
        table.insert(
            Spanned::new(span.clone(), Cow::Owned(step.key.clone())),
            new,
        );
    }
    let Some(value) = table.get_mut(step.key.as_str()) else {
        return Err(format!("`{}` is missing", step.key));
    };
    let value_span = value.span();
    let target = match (value.get_mut(), step.index) {
        (DeValue::Table(t), None) => (t, value_span),
        (DeValue::Array(items), Some(i)) => {
            let n = items.len();
            let item = items
                .as_mut()
                .get_mut(i)
                .ok_or_else(|| format!("`{}[{i}]`: there are {n} entries", step.key))?;
            let item_span = item.span();
            match item.get_mut() {
                DeValue::Table(t) => (t, item_span),
                _ => return Err(format!("`{}[{i}]` is not a table", step.key)),
            }
        }
        (DeValue::Array(_), None) => {
            return Err(format!(
                "`{}` is a list: give an index, `{}[N]`",
                step.key, step.key
            ));
        }
        _ => return Err(format!("`{}` is not a table", step.key)),
    };
    if rest.is_empty() {
        return Err(format!(
            "`{}[…]` is an entry; set one of its keys",
            step.key
        ));
    }
    set(target.0, target.1, rest, o)
}

/// `e` with a note naming the override that set its key, if one did.
pub(crate) fn annotate(overrides: &[Override], mut e: ScenarioError) -> ScenarioError {
    if let Some(o) = overrides.iter().find(|o| {
        // The key itself, a key inside it, or its table (an unknown key is reported there).
        e.path == o.path
            || e.path.starts_with(&format!("{}.", o.path))
            || (!e.path.is_empty() && o.path.starts_with(&format!("{}.", e.path)))
    }) {
        e.reason = format!("{} (from --set {}={})", e.reason, o.path, o.value);
    }
    e
}
