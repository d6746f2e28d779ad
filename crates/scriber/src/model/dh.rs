//! Denavit-Hartenberg descriptions and their compilation into a [`Model`](super::Model).
//!
//! Standard DH (`convention = "standard"`):
//! `A_i = Rz(theta_i + q_i) Tz(d_i) Tx(a_i) Rx(alpha_i)`; prismatic: `Tz(d_i + q_i)`.
//! Joint `i` moves about (along) z of DH frame `i-1`, so its joint frame is
//! `frame_{i-1} Rz(q_i)` and link frame `i` sits at `Rz(theta_i) Tz(d_i) Tx(a_i) Rx(alpha_i)`
//! in it.
//!
//! Modified (Craig) DH (`convention = "modified"`):
//! `A_i = Rx(alpha_i) Tx(a_i) Rz(theta_i + q_i) Tz(d_i)`, row `i` holding the twist and
//! length from axis `i-1` to axis `i`. Joint `i` moves about z of frame `i`, which is both its
//! joint frame and link frame `i`.
//!
//! In both, `com` and `inertia` of row `i` are in link frame `i`, and the optional tool is
//! placed in the last link frame by `xyz` then `rpy` (`Rz(yaw) Ry(pitch) Rx(roll)`).

use super::JointKind;
use crate::spatial::Transform;
use serde::{Deserialize, Serialize};

/// Which DH convention a table follows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum Convention {
    /// `A_i = Rz(theta_i + q_i) Tz(d_i) Tx(a_i) Rx(alpha_i)`.
    #[default]
    Standard,
    /// `A_i = Rx(alpha_i) Tx(a_i) Rz(theta_i + q_i) Tz(d_i)` (Craig).
    Modified,
}

fn default_gravity() -> [f64; 3] {
    [0.0, 0.0, -9.81]
}

/// One row of a DH table with the link's inertial and the joint's ratings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DhJoint {
    /// Revolute (default) or prismatic.
    #[serde(default)]
    pub kind: JointKind,
    /// Link length, m.
    pub a: f64,
    /// Link twist, rad.
    pub alpha: f64,
    /// Link offset, m (constant part for prismatic joints: `d + q`).
    pub d: f64,
    /// Joint angle offset, rad (constant part for revolute joints: `theta + q`).
    #[serde(default)]
    pub theta: f64,
    /// Link mass, kg.
    #[serde(default)]
    pub mass: f64,
    /// Centre of mass in link frame `i`, m.
    #[serde(default, deserialize_with = "crate::limits::exact::exact")]
    pub com: [f64; 3],
    /// Inertia about the centre of mass in link-frame axes, `[ixx, iyy, izz, ixy, ixz, iyz]`,
    /// kg m^2.
    #[serde(default, deserialize_with = "crate::limits::exact::exact")]
    pub inertia: [f64; 6],
    /// Position limits `[lower, upper]`, rad or m.
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "crate::limits::exact::exact_option"
    )]
    pub limits: Option<[f64; 2]>,
    /// Velocity limit, rad/s or m/s.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_velocity: Option<f64>,
    /// Acceleration limit, rad/s^2 or m/s^2.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_acceleration: Option<f64>,
    /// Rated (maximum continuous) torque, N m (N for prismatic).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_torque: Option<f64>,
}

/// A tool rigidly fixed to the last link: its TCP placement and its own inertial.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DhTool {
    /// TCP position in the last link frame, m.
    #[serde(default, deserialize_with = "crate::limits::exact::exact")]
    pub xyz: [f64; 3],
    /// TCP orientation, roll-pitch-yaw (`Rz(yaw) Ry(pitch) Rx(roll)`), rad.
    #[serde(default, deserialize_with = "crate::limits::exact::exact")]
    pub rpy: [f64; 3],
    /// Tool mass, kg.
    #[serde(default)]
    pub mass: f64,
    /// Tool centre of mass in the tool (TCP) frame, m.
    #[serde(default, deserialize_with = "crate::limits::exact::exact")]
    pub com: [f64; 3],
    /// Tool inertia about its centre of mass, tool-frame axes, `[ixx, iyy, izz, ixy, ixz, iyz]`.
    #[serde(default, deserialize_with = "crate::limits::exact::exact")]
    pub inertia: [f64; 6],
}

/// A robot described by a DH table: exactly the contents of a robot file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DhRobot {
    /// The robot's name.
    pub name: String,
    /// DH convention of the table.
    #[serde(default)]
    pub convention: Convention,
    /// Gravitational acceleration in the base frame, m/s^2.
    #[serde(default = "default_gravity", deserialize_with = "crate::limits::exact::exact")]
    pub gravity: [f64; 3],
    /// One row a joint, base to tip.
    pub joints: Vec<DhJoint>,
    /// Optional tool at the last link.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tool: Option<DhTool>,
    /// Radius of each link's capsule for the wall clearance check, m, one a joint (see
    /// [`Model::link_radii`](super::Model::link_radii)); missing: the default radius.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub link_radii: Option<Vec<f64>>,
}

impl DhJoint {
    /// The fixed part of `A_i` in the order of the convention (see the module docs).
    pub(super) fn fixed_transform(&self, convention: Convention) -> Transform {
        match convention {
            Convention::Standard => Transform::rot_z(self.theta)
                .compose(&Transform::translation(0.0, 0.0, self.d))
                .compose(&Transform::translation(self.a, 0.0, 0.0))
                .compose(&Transform::rot_x(self.alpha)),
            Convention::Modified => Transform::rot_x(self.alpha)
                .compose(&Transform::translation(self.a, 0.0, 0.0))
                .compose(&Transform::rot_z(self.theta))
                .compose(&Transform::translation(0.0, 0.0, self.d)),
        }
    }
}
