//! Robot files: a DH table with inertials in TOML.
//!
//! ```toml
//! name = "my-arm"
//! convention = "standard"            # or "modified"
//! gravity = [0.0, 0.0, -9.81]        # optional, m/s^2, base frame
//! link_radii = [0.06, 0.05, 0.04, 0.04, 0.04, 0.04]   # optional, m, one a joint: capsule
//!                                    # radii for the wall clearance check (default 0.04)
//! # home = [0.0, -1.57, 1.57, ...]   # optional posture, rad or m (or home_deg = [...]):
//! #                                  # where inverse kinematics starts without a guess;
//! #                                  # default: the middle of each joint's limits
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
//! max_velocity = 3.14                # optional, rad/s (m/s for prismatic)
//! max_acceleration = 15.0            # optional, rad/s^2 (m/s^2)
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

use super::dh::{Convention, DhJoint, DhRobot, DhTool};
use super::{JointKind, Model};
use crate::error::{Error, Result};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// A robot file: the DH description and what only the file carries (the home posture).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RobotFile {
    name: String,
    #[serde(default)]
    convention: Convention,
    #[serde(default = "default_gravity", deserialize_with = "crate::limits::exact::exact")]
    gravity: [f64; 3],
    joints: Vec<DhJoint>,
    #[serde(default)]
    tool: Option<DhTool>,
    home: Option<Vec<f64>>,
    home_deg: Option<Vec<f64>>,
    link_radii: Option<Vec<f64>>,
}

fn default_gravity() -> [f64; 3] {
    [0.0, 0.0, -9.81]
}

fn read(text: &str, source_name: &str) -> Result<RobotFile> {
    toml::from_str(text).map_err(|e| crate::toml_location::toml_error(text, source_name, &e))
}

impl RobotFile {
    fn split(self) -> (DhRobot, Option<Vec<f64>>, Option<Vec<f64>>) {
        let robot = DhRobot {
            name: self.name,
            convention: self.convention,
            gravity: self.gravity,
            joints: self.joints,
            tool: self.tool,
            link_radii: self.link_radii,
        };
        (robot, self.home, self.home_deg)
    }
}

/// Parses a robot file's text. `source_name` (a path or `built-in NAME`) prefixes errors.
/// The `home` posture, which is not part of a DH description, is checked for its syntax
/// only; [`model_from_str`] applies it.
///
/// # Errors
/// [`Error::Toml`] with the line and column of a syntax error, a missing or unknown key.
pub fn parse(text: &str, source_name: &str) -> Result<DhRobot> {
    Ok(read(text, source_name)?.split().0)
}

/// Parses and compiles a robot file's text into a [`Model`], with its `home` posture
/// (`home` in rad or m, or `home_deg` with revolute joints in degrees); model errors are
/// prefixed with `source_name`.
///
/// # Errors
/// [`Error::Toml`] for a file that is not a robot file, [`Error::RobotFile`] naming the source
/// for an invalid model (with the model's error as its source; for `home`, the joint).
pub fn model_from_str(text: &str, source_name: &str) -> Result<Model> {
    let (robot, home, home_deg) = read(text, source_name)?.split();
    let home = match (home, home_deg) {
        (Some(_), Some(_)) => {
            return Err(Error::Parse {
                source_name: source_name.to_string(),
                message: "give home (rad or m) or home_deg, not both".into(),
            })
        }
        (Some(home), None) => Some(home),
        (None, Some(degrees)) => Some(
            degrees
                .iter()
                .enumerate()
                .map(|(i, v)| match robot.joints.get(i).map(|j| j.kind) {
                    Some(JointKind::Prismatic) => *v,
                    _ => v.to_radians(),
                })
                .collect(),
        ),
        (None, None) => None,
    };
    let model = robot.to_model().and_then(|model| match home {
        Some(home) => model.with_home(home),
        None => Ok(model),
    });
    model.map_err(|e| match e {
        Error::Parse { .. } | Error::Toml(_) | Error::Read(_) => e,
        other => crate::toml_location::robot_file_error(text, source_name, other),
    })
}

/// Reads a robot file from disk and compiles it.
///
/// # Errors
/// [`Error::Read`] when it cannot be read, and the errors of [`model_from_str`].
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

/// Writes a model that came from a DH description as a robot file, with its `home` when
/// one was given: [`model_from_str`] reads it back to the same model. `None` for a model
/// without a DH description (a URDF).
pub fn model_to_toml(model: &Model) -> Option<String> {
    #[derive(Serialize)]
    struct Out<'a> {
        name: &'a str,
        convention: Convention,
        gravity: [f64; 3],
        #[serde(skip_serializing_if = "Option::is_none")]
        home: Option<&'a [f64]>,
        #[serde(skip_serializing_if = "Option::is_none")]
        link_radii: Option<&'a [f64]>,
        joints: &'a [DhJoint],
        #[serde(skip_serializing_if = "Option::is_none")]
        tool: Option<&'a DhTool>,
    }
    let robot = model.description()?;
    let out = Out {
        name: &robot.name,
        convention: robot.convention,
        gravity: robot.gravity,
        home: model.given_home(),
        link_radii: robot.link_radii.as_deref(),
        joints: &robot.joints,
        tool: robot.tool.as_ref(),
    };
    Some(toml::to_string(&out).expect("a robot file always serializes"))
}
