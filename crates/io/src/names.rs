//! The rule for names a user gives (bodies, joints, loops, wheels, drives, soils, bond-graph
//! elements): they become output column names and appear in messages, so a name must not be
//! able to break either.
//!
//! A name is non-empty and has no control characters (line breaks, tabs, escape sequences),
//! no quotes (`"`, `'`, `` ` ``), no commas and no surrounding white space. The dot is the
//! separator of column names (`<joint>.q`, `<wheel>.terrain.in_contact`), so a name that
//! prefixes columns has none: otherwise joint `a.b` and wheel `a` with signal `b.q` could
//! collide. Bond-graph element names may contain dots, since the dot there already joins an
//! actuator's name to its generated elements (`drive.motor`); any collision that remains is
//! caught when the columns are assembled (`roverdyn_sim::columns::unique_columns`).

/// Whether a dot is allowed in the name (see the module doc).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Dots {
    /// The name prefixes output columns: no dot.
    Forbidden,
    /// The dot separates generated parts of the name.
    Allowed,
}

/// Checks `name` against the rule; the error says what is wrong, with the offending character
/// escaped so that the message itself is printable.
pub fn check_name(name: &str, dots: Dots) -> Result<(), String> {
    if name.trim().is_empty() {
        return Err("must not be empty".into());
    }
    if name.trim() != name {
        return Err(format!(
            "{}: must not begin or end with white space",
            quoted(name)
        ));
    }
    let bad = |c: char| {
        c.is_control()
            || matches!(c, '"' | '\'' | '`' | ',')
            || (c == '.' && dots == Dots::Forbidden)
    };
    match name.chars().find(|&c| bad(c)) {
        Some(c) => Err(format!(
            "{}: must not contain {} (names become output columns; no control characters, quotes, commas{})",
            quoted(name),
            quoted(&c.to_string()),
            if dots == Dots::Forbidden {
                " or dots"
            } else {
                ""
            }
        )),
        None => Ok(()),
    }
}

/// `text` between backticks with every control character escaped (`\n`, `\u{1b}`), safe to
/// print to a terminal on one line.
pub fn quoted(text: &str) -> String {
    format!("`{}`", escaped(text, false))
}

/// `text` with every control character except the line break escaped, so that printing it
/// cannot move the cursor, clear the screen or change colours.
pub fn printable(text: &str) -> String {
    escaped(text, true)
}

fn escaped(text: &str, keep_line_breaks: bool) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        if c.is_control() && !(keep_line_breaks && c == '\n') {
            out.extend(c.escape_default());
        } else {
            out.push(c);
        }
    }
    out
}

/// How many names a message lists before it says how many more there are.
pub const LISTED_NAMES: usize = 8;

/// `names` joined by commas for a message: all of them if there are at most [`LISTED_NAMES`],
/// else the first few and a count, so a model with thousands of parts keeps its errors short.
pub fn list<S: AsRef<str>>(names: &[S]) -> String {
    let shown: Vec<&str> = names
        .iter()
        .take(LISTED_NAMES)
        .map(|n| n.as_ref())
        .collect();
    let mut text = shown.join(", ");
    if names.len() > LISTED_NAMES {
        text.push_str(&format!(" and {} more", names.len() - LISTED_NAMES));
    }
    text
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn plain_names_pass_and_dots_only_where_allowed() {
        for name in ["hinge", "left_front wheel", "Rad-1", "ξ"] {
            assert_eq!(check_name(name, Dots::Forbidden), Ok(()), "{name}");
        }
        assert!(
            check_name("a.b", Dots::Forbidden)
                .unwrap_err()
                .contains("`.`")
        );
        assert_eq!(check_name("drive.motor", Dots::Allowed), Ok(()));
    }

    #[test]
    fn names_that_would_break_a_column_or_a_terminal_are_refused_printably() {
        for name in [
            "",
            "  ",
            " x",
            "a,b",
            "say \"hi\"",
            "it's",
            "two\nlines",
            "tab\there",
            "\u{1b}[2J",
        ] {
            for dots in [Dots::Forbidden, Dots::Allowed] {
                let err = check_name(name, dots).unwrap_err();
                assert!(!err.chars().any(|c| c.is_control()), "{err:?}");
            }
        }
        assert!(
            check_name("\u{1b}[2J", Dots::Allowed)
                .unwrap_err()
                .contains("\\u{1b}")
        );
    }

    #[test]
    fn long_lists_show_the_first_names_and_a_count() {
        let names: Vec<String> = (0..5000).map(|i| format!("body_{i}")).collect();
        let text = list(&names);
        assert!(text.starts_with("body_0, body_1,") && text.ends_with("body_7 and 4992 more"));
        assert_eq!(list(&["a", "b"]), "a, b");
    }
}
