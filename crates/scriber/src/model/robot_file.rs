//! Robot files: a DH table with inertials in TOML.
//!
//! ```toml
//! name = "my-arm"
//! convention = "standard"            # or "modified"
//! gravity = [0.0, 0.0, -9.81]        # optional, m/s^2, base frame
//! link_radii = [0.06, 0.05, 0.04, 0.04, 0.04, 0.04]   # optional, m, one a joint: capsule
//!                                    # radii for the wall clearance check (default 0.04)
//! [[joints]]
//! kind = "revolute"                  # or "prismatic"
//! a = 0.0                            # m
//! alpha = 1.5707963267948966         # rad
//! d = 0.1519                         # m
//! theta = 0.0                        # rad, constant part (revolute: theta + q)
//! mass = 2.0                         # kg
//! com = [0.0, -0.02, 0.0]            # m, link frame i
//! inertia = [0.001, 0.001, 0.001, 0.0, 0.0, 0.0]   # kg m^2 [ixx, iyy, izz, ixy, ixz, iyz]
//! limits = [-6.283, 6.283]           # optional, rad or m
//! max_velocity = 3.14                # optional
//! max_torque = 56.0                  # optional, N m (N for prismatic)
//! [tool]                             # optional
//! xyz = [0.0, 0.0, 0.045]
//! rpy = [0.0, 0.0, 0.0]
//! mass = 0.05
//! com = [0.0, 0.0, -0.0225]
//! inertia = [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
//! ```
//!
//! Unknown keys are an error, so a misspelt field never silently falls back to a default.

use super::dh::DhRobot;
use super::Model;
use crate::error::{Error, Result};
use std::path::Path;

/// Parses a robot file's text. `source_name` (a path or `built-in NAME`) prefixes errors.
///
/// # Errors
/// [`Error::Parse`] with the line and column of a syntax error, a missing or unknown key.
pub fn parse(text: &str, source_name: &str) -> Result<DhRobot> {
    toml::from_str(text).map_err(|e| Error::Parse {
        source_name: source_name.to_string(),
        message: e.to_string().trim_end().replace('\n', " "),
    })
}

/// Parses and compiles a robot file's text into a [`Model`]; model errors are prefixed with
/// `source_name`.
///
/// # Errors
/// [`Error::Parse`] for a bad file, naming the source.
pub fn model_from_str(text: &str, source_name: &str) -> Result<Model> {
    parse(text, source_name)?.to_model().map_err(|e| match e {
        Error::Parse { .. } => e,
        other => Error::Parse {
            source_name: source_name.to_string(),
            message: other.to_string(),
        },
    })
}

/// Reads a robot file from disk and compiles it.
///
/// # Errors
/// [`Error::Parse`] naming the path when it cannot be read, parsed or validated.
pub fn load(path: &Path) -> Result<Model> {
    let name = path.display().to_string();
    let text = crate::io::read_text_file(path, "robot file", crate::io::MAX_ROBOT_FILE_BYTES)?;
    model_from_str(&text, &name)
}

/// Writes a DH description as a robot file that [`parse`] reads back to the same values
/// (floats are printed with round-trip precision).
pub fn to_toml(robot: &DhRobot) -> String {
    toml::to_string(robot).expect("a DhRobot always serializes")
}
