//! Scenario keys set from outside the file: `scriber draw SCENARIO --set KEY=VALUE`.
//!
//! A key is a dotted path as the file writes it (`contact.force`, `wall.point[0]`,
//! `drawing.shapes[1].radius`), the value a TOML value (`20`, `[0.5, 0, 0.4]`, `"ur10e"`;
//! a bare word that is not TOML is taken as a string, so `robot=ur10e` needs no quotes through
//! a shell). The value is typed as the file types the key: an integer where the file has a
//! float is that float, a number where the file has a string is that text. The overrides edit
//! the file's text (everything else stays as written) and the edited text is read with every
//! check of a scenario file; an error about an overridden key names the `--set` that set it,
//! any other error the key's place in the file.

use crate::error::{Error, Result};
use crate::toml_location::{format_path, parse_path, Document, Step};
use toml_edit::{DocumentMut, Item, Table, TableLike, Value};

/// One `KEY=VALUE` override.
#[derive(Debug, Clone, PartialEq)]
pub struct Override {
    /// The key's dotted path, as given.
    pub key: String,
    steps: Vec<Step>,
    /// The value as given, after the `=`.
    pub value: String,
}

impl Override {
    /// Reads `KEY=VALUE`.
    ///
    /// # Errors
    /// [`Error::InvalidScenario`] when there is no `=`, or the key is not a dotted path.
    pub fn parse(text: &str) -> Result<Override> {
        let bad = |problem: String| Error::InvalidScenario {
            field: format!("--set {text}"),
            problem,
        };
        let (key, value) = text
            .split_once('=')
            .ok_or_else(|| bad("expected KEY=VALUE, such as contact.force=20".into()))?;
        let key = key.trim();
        let steps = parse_path(key).ok_or_else(|| {
            bad(format!(
                "`{key}` is not a key path: dotted names with 0-based indices, such as wall.point[0] or \
                 drawing.shapes[1].radius"
            ))
        })?;
        Ok(Override {
            key: format_path(&steps),
            steps,
            value: value.trim().to_string(),
        })
    }

    /// `--set KEY=VALUE`, for messages.
    pub fn describe(&self) -> String {
        format!("--set {}={}", self.key, self.value)
    }

    /// Whether an error about `key` (a dotted path) is about this override: `key` is its
    /// key, lies inside its value, or holds it (`wall.point` for `wall.point[0]`).
    fn covers(&self, key: &str) -> bool {
        let inside = |outer: &str, inner: &str| {
            inner
                .strip_prefix(outer)
                .is_some_and(|rest| rest.is_empty() || rest.starts_with('.') || rest.starts_with('['))
        };
        !key.is_empty() && (inside(&self.key, key) || inside(key, &self.key))
    }
}

/// `text` with `overrides` applied in order (later ones win).
///
/// # Errors
/// [`Error::InvalidScenario`] naming the override when the text is not TOML, or a step of its
/// key does not fit the file (an index past an array's end, a key inside a number).
pub(super) fn apply(text: &str, overrides: &[Override]) -> Result<String> {
    let mut document: DocumentMut =
        text.parse()
            .map_err(|e: toml_edit::TomlError| Error::InvalidScenario {
                field: String::new(),
                problem: format!("not TOML: {}", e.message()),
            })?;
    for o in overrides {
        let value = typed_value(&o.value);
        set_in_table(document.as_table_mut(), &o.steps, value, 0).map_err(|problem| {
            Error::InvalidScenario {
                field: o.describe(),
                problem,
            }
        })?;
    }
    Ok(document.to_string())
}

/// The TOML value `text` reads as, or `text` as a string.
fn typed_value(text: &str) -> Value {
    format!("value = {text}")
        .parse::<DocumentMut>()
        .ok()
        .and_then(|d| d.get("value").and_then(Item::as_value).cloned())
        .unwrap_or_else(|| Value::from(text))
}

/// `value` as the type of the file's `old` value where the two differ only in spelling: an
/// integer for a float, any value for a string (as its text).
fn as_file_types(old: Option<&Value>, value: Value) -> Value {
    match (old, &value) {
        (Some(Value::Float(_)), Value::Integer(i)) => Value::from(*i.value() as f64),
        (Some(Value::String(_)), v) if !v.is_str() => Value::from(v.to_string().trim()),
        _ => value,
    }
}

fn path_text(steps: &[Step], upto: usize) -> String {
    format_path(&steps[..upto])
}

fn set_in_table(
    table: &mut dyn TableLike,
    steps: &[Step],
    value: Value,
    at: usize,
) -> std::result::Result<(), String> {
    let Step::Key(key) = &steps[at] else {
        return Err(format!("`{}` is a table, not an array", path_text(steps, at)));
    };
    if at + 1 == steps.len() {
        let old = table.get(key).and_then(Item::as_value);
        let decor = old.map(|v| v.decor().clone());
        let mut value = as_file_types(old, value);
        // The file's spacing and end-of-line comment stay.
        if let Some(decor) = decor {
            *value.decor_mut() = decor;
        }
        table.insert(key, Item::Value(value));
        return Ok(());
    }
    if table.get(key).is_none() {
        if let Step::Index(_) = steps[at + 1] {
            return Err(format!(
                "the file has no `{}` to index: give it whole, such as {}=[...]",
                path_text(steps, at + 1),
                path_text(steps, at + 1)
            ));
        }
        table.insert(key, Item::Table(Table::new()));
    }
    let here = path_text(steps, at + 1);
    match (table.get_mut(key).expect("present"), &steps[at + 1]) {
        (Item::Table(t), Step::Key(_)) => set_in_table(t, steps, value, at + 1),
        (Item::Value(Value::InlineTable(t)), Step::Key(_)) => set_in_table(t, steps, value, at + 1),
        (Item::ArrayOfTables(tables), Step::Index(i)) => {
            let count = tables.len();
            let t = tables.get_mut(*i).ok_or_else(|| {
                format!(
                    "`{here}` has {count} tables: indices 0 to {}",
                    count.saturating_sub(1)
                )
            })?;
            if at + 2 == steps.len() {
                return Err(format!(
                    "`{}` is a table: set its keys one by one",
                    path_text(steps, at + 2)
                ));
            }
            set_in_table(t, steps, value, at + 2)
        }
        (Item::Value(Value::Array(array)), Step::Index(_)) => set_in_array(array, steps, value, at + 1),
        (_, Step::Key(_)) => Err(format!("`{here}` is not a table")),
        (_, Step::Index(_)) => Err(format!("`{here}` is not an array")),
    }
}

fn set_in_array(
    array: &mut toml_edit::Array,
    steps: &[Step],
    value: Value,
    at: usize,
) -> std::result::Result<(), String> {
    let Step::Index(i) = steps[at] else {
        unreachable!("called at an index step")
    };
    let here = path_text(steps, at + 1);
    let count = array.len();
    let element = array.get_mut(i).ok_or_else(|| {
        format!(
            "`{}` has {count} elements: indices 0 to {}",
            path_text(steps, at),
            count.saturating_sub(1)
        )
    })?;
    if at + 1 == steps.len() {
        let decor = element.decor().clone();
        *element = as_file_types(Some(element), value);
        *element.decor_mut() = decor;
        return Ok(());
    }
    match (element, &steps[at + 1]) {
        (Value::InlineTable(t), Step::Key(_)) => set_in_table(t, steps, value, at + 1),
        (Value::Array(inner), Step::Index(_)) => set_in_array(inner, steps, value, at + 1),
        (_, Step::Key(_)) => Err(format!("`{here}` is not a table")),
        (_, Step::Index(_)) => Err(format!("`{here}` is not an array")),
    }
}

/// `error`, read from the overridden text, placed for the user: an error about an overridden
/// key names its `--set` (the last that covers it); any other is placed in the `original`
/// file's text by its key.
pub(super) fn placed(error: Error, original: &str, overrides: &[Override]) -> Error {
    let setter = |key: &str| overrides.iter().rev().find(|o| o.covers(key));
    match error {
        Error::Toml(mut e) => {
            match e.key.as_deref().and_then(setter) {
                Some(o) => {
                    e.source_name = o.describe();
                    e.location = None;
                    e.snippet = None;
                }
                None => {
                    let found = e
                        .key
                        .as_deref()
                        .and_then(|key| Document::parse(original).and_then(|d| d.locate(key)));
                    e.location = found.map(|f| f.location);
                    e.snippet = None;
                }
            }
            Error::Toml(e)
        }
        Error::Scenario(mut e) => {
            match setter(&e.key) {
                Some(o) => {
                    e.source_name = o.describe();
                    e.location = None;
                    e.key_in_file = true;
                }
                None if !e.key.is_empty() => {
                    let found = Document::parse(original).and_then(|d| d.locate(&e.key));
                    e.location = found.map(|f| f.location);
                    e.key_in_file = found.map_or(parse_path(&e.key).is_none(), |f| f.in_file);
                }
                None => {}
            }
            Error::Scenario(e)
        }
        other => other,
    }
}
