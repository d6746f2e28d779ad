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
    /// A file could not be read or parsed. `source_name` is the path or the built-in name.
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
        /// Dotted path of the field, e.g. `drawing[2].radius`.
        field: String,
        /// What was expected.
        problem: String,
    },
    /// A numeric procedure did not converge (inverse kinematics, for example).
    #[error("{0}")]
    NoSolution(String),
}

/// `Result` with scriber's [`Error`].
pub type Result<T, E = Error> = std::result::Result<T, E>;
