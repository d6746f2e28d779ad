//! Errors: one top-level [`Error`] that callers match on, wrapping one structured error per
//! area of the library: reading files ([`ReadError`]), TOML documents ([`TomlError`]), robot
//! files ([`RobotFileError`]), scenarios ([`ScenarioError`]) and inverse kinematics
//! ([`IkError`]).
//!
//! Two rules hold for every error here, so both ways of printing one work:
//! - its `Display` is complete: `to_string()` tells the whole story, from the scenario key
//!   down to the I/O cause, joined by `": "`;
//! - [`std::error::Error::source`] walks the same story as structured values (a scenario's
//!   `robot` key, then the robot file, then the joint and field), and a level that has a
//!   source ends its `Display` with `": "` and the source's `Display`, so a reporter that
//!   prints one cause a line can strip that suffix (the `scriber` command does).
//!
//! See `docs/errors.md` for the catalogue of messages.

use std::fmt;
use std::path::PathBuf;

/// Everything that can go wrong in scriber's library, with the data a caller needs to say
/// what and where.
///
/// Errors from building a model name the joint (1-based, as in DH tables) and the field;
/// errors from files name the file.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A joint's field has a value no physical arm can have.
    #[error("joint {joint}: `{field}` {problem}")]
    InvalidJoint {
        /// 1-based joint number.
        joint: usize,
        /// The field's name as in the robot file (`mass`, `inertia`, `limits`, ...).
        field: &'static str,
        /// What was expected.
        problem: String,
    },
    /// The tool's field has an impossible value.
    #[error("tool: `{field}` {problem}")]
    InvalidTool {
        /// The field's name as in the robot file.
        field: &'static str,
        /// What was expected.
        problem: String,
    },
    /// A model-wide field (gravity, name) is wrong.
    #[error("`{field}` {problem}")]
    InvalidModel {
        /// The field's name.
        field: &'static str,
        /// What was expected.
        problem: String,
    },
    /// A model needs at least one joint.
    #[error("the robot has no joints: at least one [[joints]] table is expected")]
    NoJoints,
    /// A file could not be parsed (URDF XML, SVG, a font); reading failures are
    /// [`Error::Read`] and TOML ones [`Error::Toml`]. `source_name` is the path or the
    /// built-in name.
    #[error("{source_name}: {message}")]
    Parse {
        /// Path of the file, or `built-in NAME`.
        source_name: String,
        /// What is wrong, with line and column when known.
        message: String,
    },
    /// A URDF file describes something scriber cannot model, or an impossible value.
    #[error("{source_name}: {element}{}: {problem}", .attribute.as_ref().map(|a| format!(", `{a}`")).unwrap_or_default())]
    InvalidUrdf {
        /// Path of the file.
        source_name: String,
        /// The element at fault: ``joint `elbow` ``, ``link `tool0` ``, ``robot `ur5` ``, ``tip `x` ``.
        element: String,
        /// Its attribute at fault (`limit lower/upper`, `inertial mass value`, `axis xyz`, ...).
        attribute: Option<String>,
        /// What is wrong or was expected.
        problem: String,
    },
    /// A URDF file's tip link (the `tip` a scenario or `--tip` asks for) is not a link of the
    /// file, or has no movable joint above it: the tip is at fault, not the file.
    #[error("{source_name}: tip `{tip}`: {problem}")]
    UrdfTip {
        /// Path of the file.
        source_name: String,
        /// The tip link asked for.
        tip: String,
        /// What is wrong.
        problem: String,
    },
    /// A name that is neither a built-in robot nor an existing file.
    #[error("unknown robot `{name}`: expected a built-in name ({known}) or the path of a robot file")]
    UnknownRobot {
        /// The name given.
        name: String,
        /// The built-in names, comma-separated.
        known: String,
    },
    /// A vector of the wrong length (joint values, wrench, ...).
    #[error("{what}: expected {expected} values, got {found}")]
    Dimension {
        /// What the vector is (`q`, `wrench`, ...).
        what: String,
        /// How many values were expected.
        expected: usize,
        /// How many were given.
        found: usize,
    },
    /// A scenario (drawing task) is invalid; `field` is the TOML path of the culprit.
    #[error("{field}: {problem}")]
    InvalidScenario {
        /// Dotted path of the field, e.g. `drawing.shapes[2].radius`.
        field: String,
        /// What was expected.
        problem: String,
    },
    /// A numeric procedure did not converge. scriber's own solvers report the structured
    /// [`Error::Ik`] and [`Error::Diverged`]; this variant stays for callers that build one.
    #[error("{0}")]
    NoSolution(String),
    /// Inverse kinematics found no joint angles within the limits for a target.
    #[error(transparent)]
    Ik(#[from] Box<IkError>),
    /// The simulation's joint state stopped being finite (the rate solve broke down).
    #[error("the joint state stopped being finite at sample {sample} (t = {time:.3} s)")]
    Diverged {
        /// 0-based sample index.
        sample: usize,
        /// Time of that sample, s.
        time: f64,
    },
    /// An input file could not be read: missing, not a regular file, too large, not text.
    #[error(transparent)]
    Read(#[from] ReadError),
    /// A TOML document (scenario or robot file) is not valid TOML, has a value of the wrong
    /// type, or an unknown or missing key.
    #[error(transparent)]
    Toml(#[from] Box<TomlError>),
    /// A robot file's content is invalid (a joint's mass, the tool, ...).
    #[error(transparent)]
    RobotFile(#[from] RobotFileError),
    /// A scenario file's key has a bad value, or a file it names is bad.
    #[error(transparent)]
    Scenario(#[from] Box<ScenarioError>),
}

/// A place in a text file: 1-based line and column (the column counts characters).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Location {
    /// 1-based line.
    pub line: usize,
    /// 1-based column, in characters.
    pub column: usize,
}

impl Location {
    /// The location of byte `offset` in `text` (clamped to the text).
    pub fn of_offset(text: &str, offset: usize) -> Location {
        let mut offset = offset.min(text.len());
        while !text.is_char_boundary(offset) {
            offset -= 1;
        }
        let before = &text[..offset];
        let line_start = before.rfind('\n').map_or(0, |i| i + 1);
        Location {
            line: before.matches('\n').count() + 1,
            column: before[line_start..].chars().count() + 1,
        }
    }
}

impl fmt::Display for Location {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:{}", self.line, self.column)
    }
}

/// Why a file could not be read.
#[derive(Debug, thiserror::Error)]
pub enum ReadFailure {
    /// The operating system refused (missing file, no permission, I/O error).
    #[error("{0}")]
    Io(#[source] std::io::Error),
    /// A directory, FIFO, device or socket.
    #[error("it is {0}, not a regular file")]
    NotRegularFile(&'static str),
    /// Larger than the bound for its kind of file.
    #[error("the file is larger than the limit for {what}s, {limit}", limit = describe_size(*.limit_bytes))]
    TooLarge {
        /// The kind of file, as in [`ReadError::what`].
        what: String,
        /// The bound, bytes.
        limit_bytes: u64,
    },
    /// Not UTF-8 text.
    #[error("not UTF-8 text (invalid byte at offset {offset})")]
    NotUtf8 {
        /// Byte offset of the first invalid byte.
        offset: usize,
    },
}

/// A file that could not be read, and why.
#[derive(Debug, thiserror::Error)]
#[error("{}: cannot read the {what}: {failure}", .path.display())]
pub struct ReadError {
    /// The path as given.
    pub path: PathBuf,
    /// The kind of file (`scenario`, `robot file`, `URDF file`, `SVG file`).
    pub what: String,
    /// Why.
    #[source]
    pub failure: ReadFailure,
}

/// A TOML document that does not parse into the expected structure: a syntax error, a value
/// of the wrong type, an unknown or missing key.
///
/// Its `Display` is `FILE:LINE:COL: KEY: MESSAGE` followed by the source line and a caret
/// line under the culprit.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct TomlError {
    /// Path of the file, or `built-in NAME`.
    pub source_name: String,
    /// Where, when known.
    pub location: Option<Location>,
    /// The dotted key path as written in the file (`contact.frcition`,
    /// `drawing.shapes[2].shape`), when the culprit is inside a key.
    pub key: Option<String>,
    /// The TOML parser's message, one line.
    pub message: String,
    /// The source line and a caret line under the culprit (no trailing newline), when known.
    pub snippet: Option<String>,
}

impl std::error::Error for TomlError {}

impl fmt::Display for TomlError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.source_name)?;
        if let Some(location) = self.location {
            write!(f, ":{location}")?;
        }
        if let Some(key) = &self.key {
            write!(f, ": {key}")?;
        }
        write!(f, ": {}", self.message)?;
        if let Some(snippet) = &self.snippet {
            write!(f, "\n{snippet}")?;
        }
        Ok(())
    }
}

/// A robot file whose content is invalid: the file's name, and the model's error as its
/// source (a joint's field, the tool, the gravity, ...).
///
/// Its `Display` is `FILE:LINE:COL: CAUSE`, the location being that of the culprit's value
/// (`joints[1].mass` for joint 2's mass), or of its table when the file does not set it.
#[derive(Debug)]
pub struct RobotFileError {
    /// Path of the file, or `built-in NAME`.
    pub source_name: String,
    /// The dotted key path of the culprit in the file (`joints[1].mass`, `tool.mass`,
    /// `gravity`), when the cause names one.
    pub key: Option<String>,
    /// Where the key is (or its table, for a key the file does not set), when found.
    pub location: Option<Location>,
    /// What is wrong in it.
    pub source: Box<Error>,
}

impl fmt::Display for RobotFileError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.source_name)?;
        if let Some(location) = self.location {
            write!(f, ":{location}")?;
        }
        write!(f, ": {}", self.source)
    }
}

impl std::error::Error for RobotFileError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        // The error itself, not its box, so that callers can downcast it to `Error`.
        Some(self.source.as_ref())
    }
}

/// A scenario key with a bad value, or a file named by a key that is bad.
///
/// Its `Display` is `FILE:LINE:COL: KEY: PROBLEM`, or `FILE:LINE:COL: KEY = VALUE: CAUSE`
/// when a file the key names is at fault (`robot = "arm.toml": arm.toml: joint 2: ...`).
/// For a key that the file does not set (its default is at fault), the location is that of
/// its table, and `(not set)` follows the key.
#[derive(Debug)]
pub struct ScenarioError {
    /// Path of the scenario file.
    pub source_name: String,
    /// The dotted key path as the file writes it (`drawing.shapes[2].radius`,
    /// `timing.segment_duration`); a table (`timing`) for a problem of several keys.
    pub key: String,
    /// Where the key is in the file; for a key the file does not set, its table (or none).
    pub location: Option<Location>,
    /// `false` when the file does not set the key, so the default value is at fault.
    pub key_in_file: bool,
    /// The key's value as written, when the cause is in the file it names.
    pub value: Option<String>,
    /// What is wrong or expected (empty when `source` says it all).
    pub problem: String,
    /// The error of a file the key names (robot file, URDF, SVG, ...).
    pub source: Option<Box<Error>>,
}

impl ScenarioError {
    /// A problem of `key`, not yet placed in a file ([`Scenario::from_str`] places it).
    ///
    /// [`Scenario::from_str`]: crate::task::scenario::Scenario::from_str
    pub fn new(key: impl Into<String>, problem: impl Into<String>) -> ScenarioError {
        ScenarioError {
            source_name: String::new(),
            key: key.into(),
            location: None,
            key_in_file: true,
            value: None,
            problem: problem.into(),
            source: None,
        }
    }
}

impl Error {
    /// This error with its key placed under the scenario section `section`. Library routines
    /// name the parameter they were given (`guess`, `durations`, `normal`, `shapes[2]`, or
    /// nothing for the whole input); the scenario reader says which section of the file it
    /// came from (`start.guess`, `timing.durations`, `wall.normal`, `drawing.shapes[2]`,
    /// `drawing`). Other errors are returned as they are.
    pub fn within(self, section: &str) -> Error {
        let place = |key: String| match key.as_str() {
            "" => section.to_string(),
            _ => format!("{section}.{key}"),
        };
        match self {
            Error::InvalidScenario { field, problem } => Error::InvalidScenario {
                field: place(field),
                problem,
            },
            Error::Dimension {
                what,
                expected,
                found,
            } => Error::Dimension {
                what: place(what),
                expected,
                found,
            },
            Error::Scenario(mut error) => {
                error.key = place(std::mem::take(&mut error.key));
                Error::Scenario(error)
            }
            other => other,
        }
    }

    /// The error `source` of a procedure run for the scenario key `key` (the inverse
    /// kinematics of `start.on_wall`, for example), kept as the source.
    pub fn at_key(key: impl Into<String>, source: Error) -> Error {
        Error::Scenario(Box::new(ScenarioError {
            source: Some(Box::new(source)),
            ..ScenarioError::new(key, "")
        }))
    }

    /// The error `source` of a file that the scenario key `key` names, `value` being the
    /// key's value as written (`robot`, `"arm.toml"`).
    pub fn in_named_file(key: impl Into<String>, value: impl Into<String>, source: Error) -> Error {
        Error::Scenario(Box::new(ScenarioError {
            value: Some(value.into()),
            source: Some(Box::new(source)),
            ..ScenarioError::new(key, "")
        }))
    }
}

impl std::error::Error for ScenarioError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        self.source
            .as_deref()
            .map(|e| e as &(dyn std::error::Error + 'static))
    }
}

impl fmt::Display for ScenarioError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        // Not yet placed in a file (outside `Scenario::from_str`): no leading ": ".
        let mut separator = "";
        if !self.source_name.is_empty() {
            write!(f, "{}", self.source_name)?;
            if let Some(location) = self.location {
                write!(f, ":{location}")?;
            }
            separator = ": ";
        }
        if !self.key.is_empty() {
            write!(f, "{separator}{}", self.key)?;
            if !self.key_in_file {
                write!(f, " (not set)")?;
            }
            separator = ": ";
        }
        if let Some(value) = &self.value {
            write!(f, " = {value}")?;
        }
        if !self.problem.is_empty() {
            write!(f, "{separator}{}", self.problem)?;
            separator = ": ";
        }
        if let Some(source) = &self.source {
            write!(f, "{separator}{source}")?;
        }
        Ok(())
    }
}

/// `Result` with scriber's [`Error`].
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// Inverse kinematics that found no joint angles within the limits putting the TCP at a
/// position with the pen along an axis: what was asked, and the closest it came.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error(
    "inverse kinematics found no joint angles within the limits that put the TCP at \
     ({:.4}, {:.4}, {:.4}) m with the pen along ({:.3}, {:.3}, {:.3}); of {starts} starts the closest \
     was {closest_start} (start {closest_index}), with a residual of {residual:.3e} (m or rad); {}",
    .position[0], .position[1], .position[2], .tool_axis[0], .tool_axis[1], .tool_axis[2],
    self.why()
)]
pub struct IkError {
    /// The TCP position asked for, m, base frame.
    pub position: [f64; 3],
    /// The pen direction asked for (unit vector, base frame).
    pub tool_axis: [f64; 3],
    /// How many starting guesses were tried.
    pub starts: usize,
    /// The start whose solve came closest (`the guess`, `home`, `mid-range`, ...).
    pub closest_start: String,
    /// Its 1-based number among the starts.
    pub closest_index: usize,
    /// Its residual (m or rad).
    pub residual: f64,
    /// The 1-based joints held at a limit at the closest solve.
    pub held_at_limits: Vec<usize>,
}

impl IkError {
    /// What probably stopped the solve.
    fn why(&self) -> String {
        let names: Vec<String> = self.held_at_limits.iter().map(|j| j.to_string()).collect();
        let who = match names.as_slice() {
            [] => return "no joint was at a limit there: the point is probably out of reach".to_string(),
            [one] => format!("joint {one} was held at a limit"),
            [rest @ .., last] => format!("joints {} and {last} were held at their limits", rest.join(", ")),
        };
        format!(
            "{who} there: the limits blocked it (the point may be reachable only outside them), \
             or the point is out of reach"
        )
    }
}

/// A file size as a person reads it: `16 MiB (16777216 bytes)`, or `1000 bytes`.
pub(crate) fn describe_size(bytes: u64) -> String {
    if bytes >= 1 << 20 && bytes % (1 << 20) == 0 {
        format!("{} MiB ({bytes} bytes)", bytes >> 20)
    } else {
        format!("{bytes} bytes")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_read_as_mebibytes() {
        assert_eq!(describe_size(16 << 20), "16 MiB (16777216 bytes)");
        assert_eq!(describe_size(1000), "1000 bytes");
    }
}
