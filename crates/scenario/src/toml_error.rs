//! Turns the TOML parser's own errors (syntax, unknown key, wrong type, missing key) into a
//! [`ScenarioError`] with the field path, the line and column, and, for an unknown key, the key
//! that was probably meant (`mass_g` → `mass_kg`: the unit is part of the key name).

use crate::error::ScenarioError;
use std::ops::Range;
use std::path::Path;
use toml::de::{DeTable, DeValue};

/// Maps a deserialisation error of `text` (the contents of `file`).
pub(crate) fn map_toml_error(file: &Path, text: &str, err: &toml::de::Error) -> ScenarioError {
    let span = err.span();
    let path = span
        .as_ref()
        .and_then(|s| path_at(text, s))
        .unwrap_or_default();
    let message = err.message().trim_end().to_string();
    let reason = match unknown_key(&message) {
        Some((key, expected)) => unknown_key_reason(key, &expected),
        None => message,
    };
    ScenarioError {
        file: file.to_path_buf(),
        path,
        reason,
        location: span.map(|s| line_column(text, s.start)),
    }
}

/// 1-based line and column (in characters) of byte offset `at`.
pub(crate) fn line_column(text: &str, at: usize) -> (usize, usize) {
    let before = &text[..at.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, column)
}

/// The dotted path (`joints[2].stop.lower_mm`) of the smallest key, value or array item whose
/// span contains `span`. Table headers span only the header line, so the walk visits every
/// entry instead of descending by containment.
fn path_at(text: &str, span: &Range<usize>) -> Option<String> {
    let doc = DeTable::parse(text).ok()?;
    let mut best: Option<(usize, String)> = None;
    visit_table(doc.get_ref(), "", span, &mut best);
    best.map(|(_, p)| p)
}

fn consider(
    candidate: Range<usize>,
    path: &str,
    target: &Range<usize>,
    best: &mut Option<(usize, String)>,
) {
    let contains = candidate.start <= target.start && target.end <= candidate.end;
    let len = candidate.end - candidate.start;
    if contains && best.as_ref().is_none_or(|(l, _)| len <= *l) {
        *best = Some((len, path.to_string()));
    }
}

fn visit_table(
    table: &DeTable<'_>,
    prefix: &str,
    target: &Range<usize>,
    best: &mut Option<(usize, String)>,
) {
    for (key, value) in table.iter() {
        let path = if prefix.is_empty() {
            key.get_ref().to_string()
        } else {
            format!("{prefix}.{}", key.get_ref())
        };
        consider(key.span(), &path, target, best);
        consider(value.span(), &path, target, best);
        visit_value(value.get_ref(), &path, target, best);
    }
}

fn visit_value(
    value: &DeValue<'_>,
    path: &str,
    target: &Range<usize>,
    best: &mut Option<(usize, String)>,
) {
    match value {
        DeValue::Table(t) => visit_table(t, path, target, best),
        DeValue::Array(items) => {
            for (i, item) in items.iter().enumerate() {
                let item_path = format!("{path}[{i}]");
                consider(item.span(), &item_path, target, best);
                visit_value(item.get_ref(), &item_path, target, best);
            }
        }
        _ => {}
    }
}

/// Splits serde's "unknown field `k`, expected one of `a`, `b`" (or "expected `a`", or "there
/// are no fields") into the key and the expected keys.
fn unknown_key(message: &str) -> Option<(&str, Vec<&str>)> {
    let rest = message.strip_prefix("unknown field `")?;
    let (key, tail) = rest.split_once('`')?;
    let expected = tail.split('`').skip(1).step_by(2).collect();
    Some((key, expected))
}

/// "unknown key `mass_g` (the unit is part of the key name: expected `mass_kg`)".
fn unknown_key_reason(key: &str, expected: &[&str]) -> String {
    let stem = |k: &str| k.split('_').next().unwrap_or(k).to_string();
    let same_quantity: Vec<&str> = expected
        .iter()
        .copied()
        .filter(|e| stem(e) == stem(key))
        .collect();
    if !same_quantity.is_empty() {
        return format!(
            "unknown key `{key}`: wrong unit? The unit is part of the key name; expected {}",
            quoted(&same_quantity)
        );
    }
    let close: Vec<&str> = expected
        .iter()
        .copied()
        .filter(|e| edit_distance(e, key) <= 2)
        .collect();
    if !close.is_empty() {
        return format!("unknown key `{key}`; did you mean {}?", quoted(&close));
    }
    if expected.is_empty() {
        return format!("unknown key `{key}`; this table takes no keys");
    }
    format!("unknown key `{key}`; expected {}", quoted(expected))
}

fn quoted(keys: &[&str]) -> String {
    let q: Vec<String> = keys.iter().map(|k| format!("`{k}`")).collect();
    match q.len() {
        1 => q[0].clone(),
        _ => format!("one of {}", q.join(", ")),
    }
}

/// Levenshtein distance between two short keys.
fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut cur = vec![i + 1; b.len() + 1];
        for (j, &cb) in b.iter().enumerate() {
            cur[j + 1] = (prev[j] + usize::from(ca != cb))
                .min(prev[j + 1] + 1)
                .min(cur[j] + 1);
        }
        prev = cur;
    }
    prev[b.len()]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn line_and_column_are_one_based() {
        assert_eq!(line_column("ab\ncd", 0), (1, 1));
        assert_eq!(line_column("ab\ncd", 4), (2, 2));
    }

    #[test]
    fn unknown_key_message_is_split() {
        let (k, e) =
            unknown_key("unknown field `mass_g`, expected one of `name`, `mass_kg`").unwrap();
        assert_eq!((k, e), ("mass_g", vec!["name", "mass_kg"]));
        let (k, e) = unknown_key("unknown field `x`, there are no fields").unwrap();
        assert_eq!((k, e.len()), ("x", 0));
    }

    #[test]
    fn suggestions_prefer_the_same_quantity_then_typos() {
        let expected = ["name", "mass_kg", "com_m", "inertia_kg_m2"];
        assert!(unknown_key_reason("mass_g", &expected).contains("expected `mass_kg`"));
        assert!(unknown_key_reason("mas_kg", &expected).contains("did you mean `mass_kg`"));
        assert!(unknown_key_reason("colour", &expected).contains("expected one of `name`"));
        assert_eq!(edit_distance("kitten", "sitting"), 3);
    }
}
