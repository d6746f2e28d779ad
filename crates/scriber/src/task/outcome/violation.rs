//! Broken limits: what kind, where in the run it first happened, how often and how badly.
//! Stored once, in [`Summary::violations`](super::summary::Summary::violations); the
//! warnings and the verdict refer to them.

use serde::Serialize;

/// One kind of limit a sample can break. Serialises as its [`ViolationKind::key`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum ViolationKind {
    #[serde(rename = "joint_limit")]
    /// Joint position outside its range.
    PositionLimit,
    /// Joint speed above its limit.
    #[serde(rename = "speed")]
    VelocityLimit,
    /// Joint acceleration above its limit.
    #[serde(rename = "acceleration")]
    AccelerationLimit,
    /// Joint torque magnitude above its rating.
    #[serde(rename = "rating")]
    RatedTorque,
    /// The pen is farther from the ideal path than the tracking tolerance.
    #[serde(rename = "tracking")]
    Tracking,
    /// The path is not followed because the arm cannot get there: stretched out (tracking
    /// error beyond the tolerance at a singular Jacobian whose lost direction is mostly a
    /// translation of the pen, so the pen cannot move that way). Drawings certainly out of reach fail before the run
    /// ([`crate::task::reach`]).
    #[serde(rename = "reach")]
    Reach,
    /// A link's capsule reaches through the wall plane ([`crate::task::clearance`]); `joint`
    /// holds the link number.
    #[serde(rename = "wall_crossing")]
    WallCrossing,
}

impl ViolationKind {
    /// A short name for messages.
    pub fn label(self) -> &'static str {
        match self {
            ViolationKind::PositionLimit => "joint limit",
            ViolationKind::VelocityLimit => "velocity limit",
            ViolationKind::AccelerationLimit => "acceleration limit",
            ViolationKind::RatedTorque => "rated torque",
            ViolationKind::Tracking => "path not followed",
            ViolationKind::Reach => "out of reach",
            ViolationKind::WallCrossing => "link through the wall",
        }
    }

    /// A stable machine name (`summary.json`'s verdict keys).
    pub fn key(self) -> &'static str {
        match self {
            ViolationKind::PositionLimit => "joint_limit",
            ViolationKind::VelocityLimit => "speed",
            ViolationKind::AccelerationLimit => "acceleration",
            ViolationKind::RatedTorque => "rating",
            ViolationKind::Tracking => "tracking",
            ViolationKind::Reach => "reach",
            ViolationKind::WallCrossing => "wall_crossing",
        }
    }

    /// Every kind, in the order the verdict lists them.
    pub const ALL: [ViolationKind; 7] = [
        ViolationKind::PositionLimit,
        ViolationKind::VelocityLimit,
        ViolationKind::AccelerationLimit,
        ViolationKind::RatedTorque,
        ViolationKind::Tracking,
        ViolationKind::Reach,
        ViolationKind::WallCrossing,
    ];
}

/// Where in a run a sample lies.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct When {
    /// Time, s.
    pub time: f64,
    /// 1-based segment.
    pub segment: usize,
    /// 1-based stroke (a drawing is one stroke until pen-up moves exist).
    pub stroke: usize,
}

/// The first sample that broke a limit, and how often it was broken.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Violation {
    /// What was broken.
    pub kind: ViolationKind,
    /// 1-based joint (0 for tracking, which concerns the whole arm).
    pub joint: usize,
    /// Time of the first violation, s.
    pub time: f64,
    /// 1-based segment of the first violation.
    pub segment: usize,
    /// The value at the first violation (rad, rad/s, N m or m).
    pub value: f64,
    /// The limit it broke.
    pub limit: f64,
    /// Number of samples that broke it.
    pub samples: usize,
    /// The worst value over the run: the one furthest past its limit (for a joint position,
    /// the one furthest outside the joint's range, which for a lower limit above zero is the
    /// smallest, not the largest in magnitude).
    pub worst: f64,
    /// 1-based stroke of the first violation.
    pub stroke: usize,
    /// How far `worst` is past its limit ([`ViolationKind::excess`]).
    #[serde(skip)]
    pub worst_excess: f64,
}

impl ViolationKind {
    /// How far `value` is past `limit`, in the kind's unit: the distance outside the range
    /// for a joint position (`limit` the bound it crossed) and for a wall crossing (`limit`
    /// 0), the magnitude beyond the bound for speeds, torques and tracking errors (`limit`
    /// the bound on the magnitude).
    pub fn excess(self, value: f64, limit: f64) -> f64 {
        match self {
            ViolationKind::PositionLimit | ViolationKind::WallCrossing => (value - limit).abs(),
            ViolationKind::VelocityLimit
            | ViolationKind::AccelerationLimit
            | ViolationKind::RatedTorque
            | ViolationKind::Tracking
            | ViolationKind::Reach => value.abs() - limit,
        }
    }
}

impl Violation {
    /// A one-line human description.
    pub fn describe(&self) -> String {
        let who = if self.kind == ViolationKind::WallCrossing {
            format!("link {}", self.joint)
        } else if self.joint == 0 {
            "pen".to_string()
        } else {
            format!("joint {}", self.joint)
        };
        format!(
            "{}: {} first at t = {:.3} s (segment {}, stroke {}): {:.6} beyond {:.6}; {} samples, worst {:.6}",
            self.kind.label(),
            who,
            self.time,
            self.segment,
            self.stroke,
            self.value,
            self.limit,
            self.samples,
            self.worst
        )
    }
}
