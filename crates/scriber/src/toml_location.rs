//! Where a key is in a TOML document, so that errors found after parsing (a negative radius,
//! a robot file that does not load) give the line and column of the key as the user wrote
//! it, as syntax errors do.
//!
//! Key paths are dotted, with 0-based indices for arrays and arrays of tables in file
//! order: `drawing.shapes[2].radius` is the `radius` of the third `[[drawing.shapes]]`
//! table (or of the third inline table of `shapes = [...]`), `wall.normal[1]` the second
//! number of `wall.normal`.
//!
//! ```
//! use scriber::toml_location::Document;
//!
//! let text = "[[drawing.shapes]]\nshape = \"line\"\n[[drawing.shapes]]\nradius = -1.0\n";
//! let document = Document::parse(text).unwrap();
//! let found = document.locate("drawing.shapes[1].radius").unwrap();
//! assert_eq!((found.location.line, found.location.column, found.in_file), (4, 10, true));
//! assert_eq!(document.path_at(text.find("-1.0").unwrap()).unwrap(), "drawing.shapes[1].radius");
//! ```

use crate::error::{Error, Location, RobotFileError, TomlError};
use std::ops::Range;
use toml_edit::{ImDocument, Item, Table, Value};

/// Lines of a snippet longer than this many characters are shown as a window around the
/// culprit.
const SNIPPET_WIDTH: usize = 120;

/// One step of a key path: a key, or an index into an array (of tables).
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Step {
    /// A key of a table.
    Key(String),
    /// A 0-based index into an array or an array of tables.
    Index(usize),
}

/// The steps of a dotted key path such as `drawing.shapes[2].radius`; `None` when `path` is
/// not one (it holds spaces, quotes or unbalanced brackets).
pub fn parse_path(path: &str) -> Option<Vec<Step>> {
    let mut steps = Vec::new();
    for part in path.split('.') {
        let (name, mut rest) = part.split_at(part.find('[').unwrap_or(part.len()));
        let bare = |c: char| c.is_ascii_alphanumeric() || c == '_' || c == '-';
        if name.is_empty() || !name.chars().all(bare) {
            return None;
        }
        steps.push(Step::Key(name.to_string()));
        while !rest.is_empty() {
            let close = rest.find(']')?;
            let index = rest.strip_prefix('[')?[..close - 1].parse().ok()?;
            steps.push(Step::Index(index));
            rest = &rest[close + 1..];
        }
    }
    Some(steps)
}

/// The dotted form of `steps`: `drawing.shapes[2].radius`.
pub fn format_path(steps: &[Step]) -> String {
    let mut path = String::new();
    for step in steps {
        match step {
            Step::Key(key) => {
                if !path.is_empty() {
                    path.push('.');
                }
                path.push_str(key);
            }
            Step::Index(index) => path.push_str(&format!("[{index}]")),
        }
    }
    path
}

/// Where a key path was found.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Found {
    /// The key's value when the file sets the key; else the deepest table of the path the
    /// file has (`[timing]` for an absent `timing.speed`).
    pub location: Location,
    /// Whether the file sets the key.
    pub in_file: bool,
}

/// A TOML document parsed with the spans of its keys and values.
pub struct Document<'a> {
    text: &'a str,
    document: ImDocument<&'a str>,
}

/// A node of the document while walking a key path.
#[derive(Clone, Copy)]
enum Node<'a> {
    Item(&'a Item),
    Table(&'a Table),
    Value(&'a Value),
}

impl<'a> Node<'a> {
    fn span(self) -> Option<Range<usize>> {
        match self {
            Node::Item(item) => item.span(),
            Node::Table(table) => table.span(),
            Node::Value(value) => value.span(),
        }
    }

    /// The value of `key` and the key's own span.
    fn key(self, key: &str) -> Option<(Node<'a>, Option<Range<usize>>)> {
        let (key, item) = match self {
            Node::Item(Item::Value(value)) | Node::Value(value) => {
                value.as_inline_table()?.get_key_value(key)?
            }
            Node::Item(item) => item.as_table_like()?.get_key_value(key)?,
            Node::Table(table) => table.get_key_value(key)?,
        };
        Some((Node::Item(item), key.span()))
    }

    fn index(self, index: usize) -> Option<Node<'a>> {
        match self {
            Node::Item(Item::ArrayOfTables(tables)) => tables.get(index).map(Node::Table),
            Node::Item(Item::Value(value)) | Node::Value(value) => {
                value.as_array()?.get(index).map(Node::Value)
            }
            _ => None,
        }
    }

    /// The children: keys with their spans, or indices.
    fn children(self) -> Vec<(Step, Option<Range<usize>>, Node<'a>)> {
        let keyed = |pairs: Vec<(&'a toml_edit::Key, &'a Item)>| {
            pairs
                .into_iter()
                .map(|(key, item)| (Step::Key(key.get().to_string()), key.span(), Node::Item(item)))
                .collect()
        };
        let keys_of = |table: &'a dyn toml_edit::TableLike| {
            table
                .iter()
                .filter_map(|(name, _)| table.get_key_value(name))
                .collect::<Vec<_>>()
        };
        match self {
            Node::Item(Item::ArrayOfTables(tables)) => tables
                .iter()
                .enumerate()
                .map(|(i, table)| (Step::Index(i), None, Node::Table(table)))
                .collect(),
            Node::Item(Item::Value(value)) | Node::Value(value) => match value {
                Value::Array(array) => array
                    .iter()
                    .enumerate()
                    .map(|(i, value)| (Step::Index(i), None, Node::Value(value)))
                    .collect(),
                Value::InlineTable(table) => keyed(keys_of(table)),
                _ => Vec::new(),
            },
            Node::Item(item) => item
                .as_table_like()
                .map(|t| keyed(keys_of(t)))
                .unwrap_or_default(),
            Node::Table(table) => keyed(keys_of(table)),
        }
    }
}

fn contains(span: &Option<Range<usize>>, offset: usize) -> bool {
    span.as_ref()
        .is_some_and(|s| s.contains(&offset) || (s.is_empty() && s.start == offset))
}

impl<'a> Document<'a> {
    /// Parses `text`; `None` when it is not valid TOML (its syntax error then says where).
    pub fn parse(text: &'a str) -> Option<Document<'a>> {
        Some(Document {
            text,
            document: ImDocument::parse(text).ok()?,
        })
    }

    /// Where `path` (as [`parse_path`] reads it) is: its value when the file sets it, else
    /// the deepest table on its way that the file has. `None` when the path is not a key
    /// path, or neither it nor any table on its way has a place in the file.
    pub fn locate(&self, path: &str) -> Option<Found> {
        let steps = parse_path(path)?;
        let mut node = Node::Table(self.document.as_table());
        let mut span = None;
        for step in &steps {
            let next = match step {
                Step::Key(key) => node
                    .key(key)
                    .map(|(value, key_span)| (value, value.span().or(key_span))),
                Step::Index(index) => node.index(*index).map(|value| (value, value.span())),
            };
            match next {
                Some((value, value_span)) => {
                    node = value;
                    span = value_span.or(span);
                }
                None => {
                    return span.map(|s| Found {
                        location: Location::of_offset(self.text, s.start),
                        in_file: false,
                    })
                }
            }
        }
        Some(Found {
            location: Location::of_offset(self.text, span?.start),
            in_file: true,
        })
    }

    /// The byte range of the value at `path`, when the file sets it.
    fn span_of(&self, path: &str) -> Option<Range<usize>> {
        let mut node = Node::Table(self.document.as_table());
        for step in parse_path(path)? {
            node = match step {
                Step::Key(key) => node.key(&key)?.0,
                Step::Index(index) => node.index(index)?,
            };
        }
        node.span()
    }

    /// The deepest key path whose key or value holds byte `offset` (where a TOML
    /// deserialisation error points), e.g. `contact.frcition` for an unknown key.
    pub fn path_at(&self, offset: usize) -> Option<String> {
        let mut prefix = Vec::new();
        let mut best = None;
        search(
            Node::Table(self.document.as_table()),
            offset,
            &mut prefix,
            &mut best,
        );
        best.map(|steps| format_path(&steps))
    }
}

/// The first key named `name` inside byte range `within`, by the span of the key.
fn first_key_named(node: Node<'_>, name: &str, within: &Range<usize>) -> Option<Range<usize>> {
    let mut first: Option<Range<usize>> = None;
    for (step, key_span, child) in node.children() {
        let own = key_span.filter(|s| {
            step == Step::Key(name.to_string()) && within.start <= s.start && s.end <= within.end
        });
        for candidate in [own, first_key_named(child, name, within)].into_iter().flatten() {
            if first.as_ref().is_none_or(|f| candidate.start < f.start) {
                first = Some(candidate);
            }
        }
    }
    first
}

fn search(node: Node<'_>, offset: usize, prefix: &mut Vec<Step>, best: &mut Option<Vec<Step>>) {
    for (step, key_span, child) in node.children() {
        prefix.push(step);
        if (contains(&key_span, offset) || contains(&child.span(), offset))
            && best.as_ref().is_none_or(|b| b.len() < prefix.len())
        {
            *best = Some(prefix.clone());
        }
        search(child, offset, prefix, best);
        prefix.pop();
    }
}

/// The line of `text` holding byte range `span`, and a caret line under the span, in the
/// style of the toml crate's own messages:
///
/// ```text
///   |
/// 4 | frcition = 0.2
///   | ^^^^^^^^
/// ```
pub fn snippet(text: &str, span: Range<usize>) -> String {
    let start = Location::of_offset(text, span.start);
    let line = text.lines().nth(start.line - 1).unwrap_or("");
    let chars: Vec<char> = line.chars().collect();
    let column = start.column - 1;
    let width = Location::of_offset(text, span.end)
        .column
        .saturating_sub(start.column);
    let same_line = Location::of_offset(text, span.end).line == start.line;
    let width = if same_line {
        width.max(1)
    } else {
        chars.len().saturating_sub(column).max(1)
    };
    // A window around the culprit for long lines (minified files, 200 kB lines).
    let (from, to) = if chars.len() <= SNIPPET_WIDTH {
        (0, chars.len())
    } else {
        let from = column.saturating_sub(SNIPPET_WIDTH / 2);
        (from, (from + SNIPPET_WIDTH).min(chars.len()))
    };
    let shown: String = chars[from..to].iter().collect();
    let (lead, tail) = (
        if from > 0 { "..." } else { "" },
        if to < chars.len() { "..." } else { "" },
    );
    let carets = width.min(to.saturating_sub(column).max(1));
    let gutter = " ".repeat(start.line.to_string().len());
    format!(
        "{gutter} --> line {}, column {}\n{gutter} |\n{} | {lead}{shown}{tail}\n{gutter} | {}{}",
        start.line,
        start.column,
        start.line,
        " ".repeat(lead.len() + column - from),
        "^".repeat(carets)
    )
}

/// A [`TomlError`] for `error` from reading `text` (the file `source_name`): its line and
/// column, the key path at the culprit (`contact.frcition` for an unknown key), the
/// parser's message on one line and the snippet under it.
pub fn toml_error(text: &str, source_name: &str, error: &toml::de::Error) -> Error {
    toml_error_within(text, source_name, error, None)
}

/// As [`toml_error`], the culprit being inside `element` (a key path such as
/// `drawing.shapes[1]`, found by the caller) when the parser blamed a whole array holding
/// it, as serde does for errors inside a tagged enum. Within the element (or the span the
/// parser gave), an unknown key is narrowed to that key, and a value of the wrong type to
/// the one value the message quotes, when only one matches.
pub fn toml_error_within(
    text: &str,
    source_name: &str,
    error: &toml::de::Error,
    element: Option<&str>,
) -> Error {
    let document = Document::parse(text);
    let mut span = error.span();
    if let (Some(document), Some(within), Some(element)) = (&document, &span, element) {
        if let Some(element_span) = document.span_of(element) {
            if within.start <= element_span.start && element_span.end <= within.end {
                span = Some(element_span);
            }
        }
    }
    let message = error.message();
    let unknown = message
        .strip_prefix("unknown field `")
        .and_then(|rest| rest.split('`').next());
    if let (Some(document), Some(within)) = (&document, span.clone()) {
        let root = Node::Table(document.document.as_table());
        let narrowed = match unknown {
            Some(name) => first_key_named(root, name, &within),
            None => message.strip_prefix("invalid type: ").and_then(|rest| {
                let mut matches = Vec::new();
                values_quoted_by(root, rest, &within, &mut matches);
                (matches.len() == 1).then(|| matches.remove(0))
            }),
        };
        if let Some(narrowed) = narrowed {
            span = Some(narrowed);
        }
    }
    let key = span
        .as_ref()
        .and_then(|s| document.as_ref().and_then(|document| document.path_at(s.start)));
    Error::Toml(Box::new(TomlError {
        source_name: source_name.to_string(),
        location: span.as_ref().map(|s| Location::of_offset(text, s.start)),
        key,
        message: message.trim().replace('\n', "; "),
        snippet: span.map(|s| snippet(text, s)),
    }))
}

/// The spans of the scalar values inside `within` that serde's message `invalid type: ...`
/// (without its prefix) quotes, as serde quotes them (`string "big"`, ``integer `5` ``).
fn values_quoted_by(node: Node<'_>, message: &str, within: &Range<usize>, matches: &mut Vec<Range<usize>>) {
    for (_, _, child) in node.children() {
        let value = match child {
            Node::Item(Item::Value(value)) | Node::Value(value) => Some(value),
            _ => None,
        };
        let quoted = value.and_then(|value| match value {
            Value::String(s) => Some(format!("string {:?},", s.value())),
            Value::Integer(i) => Some(format!("integer `{}`,", i.value())),
            Value::Boolean(b) => Some(format!("boolean `{}`,", b.value())),
            _ => None,
        });
        if let (Some(quoted), Some(span)) = (quoted, child.span()) {
            if message.starts_with(&quoted) && within.start <= span.start && span.end <= within.end {
                matches.push(span);
            }
        }
        values_quoted_by(child, message, within, matches);
    }
}

/// `error`, found when compiling the robot file `source_name` (whose text is `text`), as a
/// [`RobotFileError`] with the key path and location of the field it names.
pub fn robot_file_error(text: &str, source_name: &str, error: Error) -> Error {
    let key = match &error {
        Error::InvalidJoint { joint, field, .. } => {
            Some(format!("joints[{}].{field}", joint.saturating_sub(1)))
        }
        Error::InvalidTool { field, .. } => Some(format!("tool.{field}")),
        Error::InvalidModel { field, .. } => Some(field.to_string()),
        Error::Dimension { what, .. } => Some(what.clone()),
        Error::NoJoints => Some("joints".to_string()),
        _ => None,
    };
    let location = key
        .as_deref()
        .and_then(|key| Document::parse(text)?.locate(key))
        .map(|found| found.location);
    Error::RobotFile(RobotFileError {
        source_name: source_name.to_string(),
        key,
        location,
        source: Box::new(error),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paths_parse_and_print_back() {
        let steps = parse_path("drawing.shapes[2].points[0]").unwrap();
        assert_eq!(
            steps,
            [
                Step::Key("drawing".into()),
                Step::Key("shapes".into()),
                Step::Index(2),
                Step::Key("points".into()),
                Step::Index(0)
            ]
        );
        assert_eq!(format_path(&steps), "drawing.shapes[2].points[0]");
        for not_a_path in ["", "a..b", "a[", "a[x]", "the pen", "a]"] {
            assert_eq!(parse_path(not_a_path), None, "{not_a_path}");
        }
    }

    #[test]
    fn keys_are_found_in_tables_arrays_of_tables_inline_tables_and_arrays() {
        let text = "robot = \"arm.toml\"\n\
                    [wall]\nnormal = [1.0, 0.0, 0.0]\n\
                    [[drawing.shapes]]\nshape = \"circle\"\n\
                    [[drawing.shapes]]\nshape = \"line\"\nradius = 2.0\n\
                    [timing]\nsamples = [1, 2]\n\
                    [contact]\nforce = { a = 1 }\n";
        let document = Document::parse(text).unwrap();
        let at = |path: &str| {
            document
                .locate(path)
                .map(|f| (f.location.line, f.location.column, f.in_file))
        };
        assert_eq!(at("robot"), Some((1, 9, true)));
        assert_eq!(at("wall.normal"), Some((3, 10, true)));
        assert_eq!(at("wall.normal[2]"), Some((3, 21, true)));
        assert_eq!(at("drawing.shapes[1].radius"), Some((8, 10, true)));
        assert_eq!(at("timing.samples[1]"), Some((10, 15, true)));
        assert_eq!(at("contact.force.a"), Some((12, 15, true)));
        // Absent keys: the deepest table the file has.
        assert_eq!(at("timing.speed"), Some((9, 1, false)));
        assert_eq!(at("drawing.shapes[0].radius"), Some((4, 1, false)));
        assert_eq!(at("solver.method"), None);
        // Offsets back to paths.
        let offset = |needle: &str| text.find(needle).unwrap();
        assert_eq!(
            document.path_at(offset("2.0")).unwrap(),
            "drawing.shapes[1].radius"
        );
        assert_eq!(
            document.path_at(offset("radius")).unwrap(),
            "drawing.shapes[1].radius"
        );
        assert_eq!(document.path_at(offset("0.0, 0.0]")).unwrap(), "wall.normal[1]");
    }

    #[test]
    fn inline_arrays_of_tables_count_in_file_order() {
        let text = "[drawing]\nshapes = [{ shape = \"line\" }, { shape = \"circle\", radius = -1 }]\n";
        let document = Document::parse(text).unwrap();
        let found = document.locate("drawing.shapes[1].radius").unwrap();
        assert_eq!((found.location.line, found.location.column), (2, 60));
        assert_eq!(&text[text.find("-1").unwrap()..][..2], "-1");
        assert_eq!(
            Location::of_offset(text, text.find("-1").unwrap()),
            found.location
        );
    }

    #[test]
    fn snippets_keep_their_lines_and_point_at_the_culprit() {
        let text = "[contact]\nforce = 5\nfrcition = 0.2\n";
        let start = text.find("frcition").unwrap();
        let shown = snippet(text, start..start + "frcition".len());
        assert_eq!(
            shown,
            "  --> line 3, column 1\n  |\n3 | frcition = 0.2\n  | ^^^^^^^^"
        );
        // A long line is shown as a window around the culprit, caret under it.
        let long = format!("x = [{}\"oops\"]", "1, ".repeat(1000));
        let at = long.find("\"oops\"").unwrap();
        let shown = snippet(&long, at..at + 6);
        assert!(
            shown
                .lines()
                .all(|line| line.chars().count() < SNIPPET_WIDTH + 20),
            "{shown}"
        );
        let lines: Vec<&str> = shown.lines().collect();
        let caret = lines[3].find('^').unwrap();
        assert_eq!(&lines[2][caret..caret + 6], "\"oops\"", "{shown}");
    }
}
