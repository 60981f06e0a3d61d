//! Templates: `[templates.KIND.NAME]` tables whose keys the entries of an array of tables
//! inherit, so that a rover's six wheels, drives or axles are written once and placed six times.
//!
//! Expansion works on the parsed TOML document, before serde sees it, so every array listed in
//! [`KINDS`] gets it the same way. An entry with `template = "NAME"` receives each key of the
//! template that it does not give itself; its own key replaces the template's whole value
//! (tables are not merged key by key, so a schedule or a shape is never half one, half the
//! other). A template may name a template of the same kind in turn; cycles are errors. A
//! template no entry uses is an error too: it would go unchecked, and it is most often a
//! misspelt name.
//!
//! Inherited values keep their spans, so the TOML parser's own errors (wrong type, unknown key)
//! point at the template where the value is written. [`Inherited`] remembers which field of
//! which entry came from which template, so that the checks after parsing report the entry
//! (`contact.wheels[2].radius_m`) and say where the value came from.

use crate::error::ScenarioError;
use crate::toml_error::line_column;
use std::borrow::Cow;
use std::collections::{BTreeMap, BTreeSet};
use std::ops::Range;
use std::path::Path;
use toml::Spanned;
use toml::de::{DeTable, DeValue};

/// The key of an entry, or of a template, that names the template it inherits from.
const TEMPLATE_KEY: &str = "template";

/// The top-level table that holds the templates.
const TEMPLATES: &str = "templates";

/// The kinds of template, `[templates.KIND.NAME]`, and the array of tables each one serves.
/// Adding a kind is one row: expansion does not depend on what the entries mean.
const KINDS: [(&str, &[&str]); 8] = [
    ("body", &["bodies"]),
    ("joint", &["joints"]),
    ("loop", &["loops"]),
    ("wheel", &["contact", "wheels"]),
    ("obstacle", &["contact", "obstacles"]),
    ("drive", &["drivetrain", "drive"]),
    ("steer", &["drivetrain", "steer"]),
    ("servo", &["servos"]),
];

type Key<'i> = Spanned<Cow<'i, str>>;
type Value<'i> = Spanned<DeValue<'i>>;
type Result<T> = std::result::Result<T, ScenarioError>;

/// Where each inherited field of a scenario came from, by the field path of the entry that
/// inherited it (`contact.wheels[2].radius_m`). Used only to explain errors.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Inherited {
    by_path: BTreeMap<String, Origin>,
}

/// The template an inherited value is written in.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Origin {
    /// The template's name (`rim`), the one in the chain that writes the key.
    pub template: String,
    /// The path of the key in the file (`templates.wheel.rim.radius_m`).
    pub path: String,
}

impl Inherited {
    /// The origin of the value at `path`, or of the inherited table that contains it.
    pub fn origin(&self, path: &str) -> Option<&Origin> {
        let mut p = path;
        loop {
            if let Some(origin) = self.by_path.get(p) {
                return Some(origin);
            }
            p = &p[..p.rfind(['.', '['])?];
        }
    }

    /// True when nothing was inherited (the file uses no templates).
    pub fn is_empty(&self) -> bool {
        self.by_path.is_empty()
    }

    /// `e` with its reason saying which template the offending value came from, if it was
    /// inherited; the path stays that of the entry.
    pub(crate) fn annotate(&self, mut e: ScenarioError) -> ScenarioError {
        if let Some(o) = self.origin(&e.path) {
            e.reason = format!(
                "{} (inherited from template `{}`, {})",
                e.reason, o.template, o.path
            );
        }
        e
    }
}

/// Removes `[templates]` from `doc` and fills every entry that names a template with the
/// template's keys. `text` is the file's contents, for the line and column of errors.
pub(crate) fn expand(file: &Path, text: &str, doc: &mut DeTable<'_>) -> Result<Inherited> {
    let cx = Cx { file, text };
    let library = library(&cx, doc.remove(TEMPLATES))?;
    let resolved = library
        .keys()
        .map(|id| Ok((id.clone(), resolve(&cx, &library, id, &mut Vec::new())?)))
        .collect::<Result<BTreeMap<_, _>>>()?;
    let mut used = BTreeSet::new();
    let mut inherited = Inherited::default();
    for (kind, path) in KINDS {
        if let Some(entries) = array_at(doc, path) {
            let array = Array { kind, path };
            fill_entries(&cx, &array, entries, &resolved, &mut used, &mut inherited)?;
        }
    }
    check_all_used(&cx, &library, &used)?;
    Ok(inherited)
}

/// Error context: the file and its text.
struct Cx<'a> {
    file: &'a Path,
    text: &'a str,
}

impl Cx<'_> {
    fn err(
        &self,
        path: impl Into<String>,
        reason: impl Into<String>,
        at: Range<usize>,
    ) -> ScenarioError {
        ScenarioError {
            location: Some(line_column(self.text, at.start)),
            ..ScenarioError::new(self.file, path, reason)
        }
    }
}

/// A template's kind and name.
type TemplateId = (&'static str, String);

/// One template as written: its table and the span of its header.
struct Template<'i> {
    table: DeTable<'i>,
    span: Range<usize>,
}

/// A template with the keys of the templates it names filled in.
struct Resolved<'i> {
    /// Each key with its value and the name of the template that writes it.
    keys: BTreeMap<String, (Key<'i>, Value<'i>, String)>,
    /// The template and every template it inherits from.
    chain: Vec<String>,
}

/// The array of tables a kind of template serves.
struct Array {
    kind: &'static str,
    path: &'static [&'static str],
}

/// The `[templates]` table, checked to be `KIND.NAME` tables of known kinds.
fn library<'i>(
    cx: &Cx<'_>,
    value: Option<Value<'i>>,
) -> Result<BTreeMap<TemplateId, Template<'i>>> {
    let mut library = BTreeMap::new();
    let Some(value) = value else {
        return Ok(library);
    };
    let span = value.span();
    let DeValue::Table(kinds) = value.into_inner() else {
        return Err(cx.err(
            TEMPLATES,
            "must be a table of templates, [templates.KIND.NAME]",
            span,
        ));
    };
    for (kind_key, kind_value) in kinds {
        let at = format!("{TEMPLATES}.{}", kind_key.get_ref());
        let Some(&(kind, _)) = KINDS.iter().find(|(k, _)| *k == kind_key.get_ref()) else {
            let known: Vec<String> = KINDS.iter().map(|(k, _)| format!("`{k}`")).collect();
            return Err(cx.err(
                at,
                format!(
                    "unknown template kind `{}`; expected one of {}",
                    kind_key.get_ref(),
                    roverdyn_io::names::list(&known)
                ),
                kind_key.span(),
            ));
        };
        let span = kind_value.span();
        let DeValue::Table(named) = kind_value.into_inner() else {
            return Err(cx.err(
                at,
                format!("must hold named templates, [templates.{kind}.NAME]"),
                span,
            ));
        };
        for (name, template) in named {
            let span = name.span();
            let DeValue::Table(table) = template.into_inner() else {
                return Err(cx.err(
                    format!("{at}.{}", name.get_ref()),
                    "a template must be a table of keys",
                    span,
                ));
            };
            library.insert(
                (kind, name.into_inner().into_owned()),
                Template { table, span },
            );
        }
    }
    Ok(library)
}

/// The keys of template `id` and of the templates it names, nearer ones first. `chain` holds the
/// templates being resolved, to catch a cycle.
fn resolve<'i>(
    cx: &Cx<'_>,
    library: &BTreeMap<TemplateId, Template<'i>>,
    id: &TemplateId,
    chain: &mut Vec<String>,
) -> Result<Resolved<'i>> {
    let (kind, name) = id;
    let template = &library[id];
    let mut resolved = match template.table.get(TEMPLATE_KEY) {
        None => Resolved {
            keys: BTreeMap::new(),
            chain: Vec::new(),
        },
        Some(parent) => {
            let at = format!("{TEMPLATES}.{kind}.{name}.{TEMPLATE_KEY}");
            let parent_id = (*kind, template_name(cx, &at, parent)?.to_string());
            if parent_id.1 == *name || chain.contains(&parent_id.1) {
                let mut cycle = chain.clone();
                cycle.extend([name.clone(), parent_id.1.clone()]);
                return Err(cx.err(
                    at,
                    format!(
                        "templates name each other in a cycle: {}",
                        cycle.join(" → ")
                    ),
                    parent.span(),
                ));
            }
            if !library.contains_key(&parent_id) {
                return Err(unknown_template(cx, at, library, &parent_id, parent.span()));
            }
            chain.push(name.clone());
            let r = resolve(cx, library, &parent_id, chain)?;
            chain.pop();
            r
        }
    };
    for (key, value) in template.table.iter() {
        if key.get_ref() != TEMPLATE_KEY {
            let entry = (key.clone(), value.clone(), name.clone());
            resolved.keys.insert(key.get_ref().to_string(), entry);
        }
    }
    resolved.chain.push(name.clone());
    Ok(resolved)
}

/// The template name in a `template = "NAME"` value.
fn template_name<'v>(cx: &Cx<'_>, at: &str, value: &'v Value<'_>) -> Result<&'v str> {
    value.get_ref().as_str().ok_or_else(|| {
        cx.err(
            at,
            format!(
                "must be the name of a template (a string), got a {}",
                value.get_ref().type_str()
            ),
            value.span(),
        )
    })
}

/// "no template `rimm` in [templates.wheel]; defined: `rim`, `rear`".
fn unknown_template<V>(
    cx: &Cx<'_>,
    at: String,
    defined: &BTreeMap<TemplateId, V>,
    (kind, name): &TemplateId,
    span: Range<usize>,
) -> ScenarioError {
    let names: Vec<String> = defined
        .keys()
        .filter(|(k, _)| k == kind)
        .map(|(_, n)| format!("`{n}`"))
        .collect();
    let known = if names.is_empty() {
        format!("the file has no [templates.{kind}.NAME] tables")
    } else {
        format!("defined: {}", roverdyn_io::names::list(&names))
    };
    cx.err(
        at,
        format!("no template `{name}` in [templates.{kind}]; {known}"),
        span,
    )
}

/// Every template must serve an entry, directly or through another template.
fn check_all_used(
    cx: &Cx<'_>,
    library: &BTreeMap<TemplateId, Template<'_>>,
    used: &BTreeSet<TemplateId>,
) -> Result<()> {
    let unused = library.iter().find(|(id, _)| !used.contains(*id));
    match unused {
        None => Ok(()),
        Some(((kind, name), template)) => {
            let array = KINDS
                .iter()
                .find(|(k, _)| k == kind)
                .map_or(String::new(), |(_, path)| path.join("."));
            Err(cx.err(
                format!("{TEMPLATES}.{kind}.{name}"),
                format!(
                    "no [[{array}]] entry uses this template (`template = \"{name}\"`); \
                     remove it or check the names"
                ),
                template.span.clone(),
            ))
        }
    }
}

/// The entries of the array of tables at `path`, if the file has it. Anything else at that path
/// is left for the parser to report.
fn array_at<'d, 'i>(doc: &'d mut DeTable<'i>, path: &[&str]) -> Option<&'d mut [Value<'i>]> {
    let (last, tables) = path.split_last()?;
    let mut table = doc;
    for key in tables {
        match table.get_mut(*key)?.get_mut() {
            DeValue::Table(t) => table = t,
            _ => return None,
        }
    }
    match table.get_mut(*last)?.get_mut() {
        DeValue::Array(items) => Some(items),
        _ => None,
    }
}

/// Fills each entry that names a template with the template's keys it does not give itself.
fn fill_entries<'i>(
    cx: &Cx<'_>,
    array: &Array,
    entries: &mut [Value<'i>],
    resolved: &BTreeMap<TemplateId, Resolved<'i>>,
    used: &mut BTreeSet<TemplateId>,
    inherited: &mut Inherited,
) -> Result<()> {
    for (i, item) in entries.iter_mut().enumerate() {
        let DeValue::Table(entry) = item.get_mut() else {
            continue;
        };
        let Some((_, name_value)) = entry.remove_entry(TEMPLATE_KEY) else {
            continue;
        };
        let at = format!("{}[{i}]", array.path.join("."));
        let id = (
            array.kind,
            template_name(cx, &format!("{at}.{TEMPLATE_KEY}"), &name_value)?.to_string(),
        );
        let Some(template) = resolved.get(&id) else {
            let path = format!("{at}.{TEMPLATE_KEY}");
            return Err(unknown_template(cx, path, resolved, &id, name_value.span()));
        };
        used.extend(template.chain.iter().map(|n| (array.kind, n.clone())));
        for (key, (k, v, origin)) in &template.keys {
            if entry.contains_key(key.as_str()) {
                continue;
            }
            entry.insert(k.clone(), v.clone());
            let path = format!("{TEMPLATES}.{}.{origin}.{key}", array.kind);
            let origin = Origin {
                template: origin.clone(),
                path,
            };
            inherited.by_path.insert(format!("{at}.{key}"), origin);
        }
    }
    Ok(())
}
