//! The joints of a [`Model`](super::Model): how each moves, its limits and its rating.

use crate::spatial::Transform;
use serde::{Deserialize, Serialize};

/// How a joint moves along its axis (the z axis of its joint frame).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum JointKind {
    /// Rotation about z by `q` rad; its effort is a torque in N m.
    #[default]
    Revolute,
    /// Translation along z by `q` m; its effort is a force in N.
    Prismatic,
}

impl JointKind {
    /// The unit of the joint's position (`rad` or `m`).
    pub fn position_unit(self) -> &'static str {
        match self {
            JointKind::Revolute => "rad",
            JointKind::Prismatic => "m",
        }
    }
    /// The unit of the joint's speed (`rad/s` or `m/s`).
    pub fn speed_unit(self) -> &'static str {
        match self {
            JointKind::Revolute => "rad/s",
            JointKind::Prismatic => "m/s",
        }
    }
    /// The unit of the joint's effort (`N m` or `N`).
    pub fn effort_unit(self) -> &'static str {
        match self {
            JointKind::Revolute => "N m",
            JointKind::Prismatic => "N",
        }
    }
}

/// One joint of a [`Model`](super::Model).
#[derive(Debug, Clone, PartialEq)]
pub struct Joint {
    /// A name for messages and tables (`joint 1`, or the URDF joint name).
    pub name: String,
    /// Revolute or prismatic, along z of the joint frame.
    pub kind: JointKind,
    /// Placement of this joint's frame in the previous joint's frame (the base frame for the
    /// first joint), at `q = 0`.
    pub parent_from_joint: Transform,
    /// Placement of the link frame in the joint frame: the frame in which the user gave this
    /// link's centre of mass and inertia, and the frame forward kinematics reports
    /// (for standard DH it is DH frame `i`).
    pub joint_from_link: Transform,
    /// Position limits `[lower, upper]`, rad or m.
    pub limits: Option<[f64; 2]>,
    /// Velocity limit, rad/s or m/s.
    pub max_velocity: Option<f64>,
    /// Acceleration limit, rad/s^2 or m/s^2 (robot files and scenarios give it; a URDF has
    /// none).
    pub max_acceleration: Option<f64>,
    /// Rated (maximum continuous) torque, N m (N for prismatic joints).
    pub max_torque: Option<f64>,
}
