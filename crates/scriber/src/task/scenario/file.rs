//! The scenario file as written: one struct a section, every key optional (the readers
//! apply the defaults), unknown keys refused.

use crate::limits;
use crate::math::Point2;
use crate::task::drawing::Shape;
use serde::Deserialize;

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct ScenarioFile {
    pub(super) name: Option<String>,
    pub(super) robot: Option<String>,
    /// The tip link of a URDF robot.
    pub(super) tip: Option<String>,
    /// A tool fixed to the robot's TCP, as in robot files.
    pub(super) tool: Option<crate::model::dh::DhTool>,
    pub(super) dynamics: Option<String>,
    #[serde(default)]
    pub(super) start: StartFile,
    #[serde(default)]
    pub(super) wall: WallFile,
    #[serde(default)]
    pub(super) drawing: DrawingFile,
    #[serde(default)]
    pub(super) timing: TimingFile,
    #[serde(default)]
    pub(super) contact: ContactFile,
    #[serde(default)]
    pub(super) solver: SolverFile,
    #[serde(default)]
    pub(super) limits: LimitsFile,
}

/// `[limits]`: the robot's limits as this scenario sets them, over the robot file's.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct LimitsFile {
    /// One a joint, rad/s^2 (m/s^2 for a prismatic joint).
    pub(super) max_acceleration: Option<Vec<f64>>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct StartFile {
    pub(super) joints: Option<Vec<f64>>,
    pub(super) joints_deg: Option<Vec<f64>>,
    pub(super) on_wall: Option<bool>,
    pub(super) guess: Option<Vec<f64>>,
    pub(super) guess_deg: Option<Vec<f64>>,
}

#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct WallFile {
    #[serde(default, deserialize_with = "limits::exact::exact_option")]
    pub(super) point: Option<[f64; 3]>,
    #[serde(default, deserialize_with = "limits::exact::exact_option")]
    pub(super) normal: Option<[f64; 3]>,
    #[serde(default, deserialize_with = "limits::exact::exact_option")]
    pub(super) up: Option<[f64; 3]>,
    pub(super) link_radii: Option<Vec<f64>>,
    /// Moves the wall along its normal, m (see `start::placed_wall`).
    pub(super) distance: Option<f64>,
    /// Turns the wall about the vertical through `point`, deg.
    pub(super) yaw_deg: Option<f64>,
    /// Leans the wall's top back about its horizontal axis through `point`, deg.
    pub(super) tilt_deg: Option<f64>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct DrawingFile {
    #[serde(default, deserialize_with = "limits::exact::exact_option")]
    pub(super) origin: Option<Point2>,
    pub(super) scale: Option<f64>,
    pub(super) clearance: Option<f64>,
    pub(super) order: Option<String>,
    /// The library's own shape type: its serde attributes are the file format.
    pub(super) shapes: Option<Vec<Shape>>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct TimingFile {
    pub(super) segment_duration: Option<f64>,
    pub(super) durations: Option<Vec<f64>>,
    #[serde(default, deserialize_with = "limits::samples::option")]
    pub(super) samples_per_segment: Option<usize>,
    #[serde(default, deserialize_with = "limits::samples::list")]
    pub(super) samples: Option<Vec<usize>>,
    pub(super) speed: Option<f64>,
    pub(super) acceleration: Option<f64>,
    pub(super) rate: Option<f64>,
    pub(super) travel_speed: Option<f64>,
    pub(super) travel_acceleration: Option<f64>,
    pub(super) travel_rate: Option<f64>,
    pub(super) corners: Option<String>,
    pub(super) corner_tolerance: Option<f64>,
    pub(super) corner_max_turn_deg: Option<f64>,
    pub(super) fastest: Option<bool>,
    pub(super) safety: Option<f64>,
    pub(super) max_pen_speed: Option<f64>,
    pub(super) max_pen_acceleration: Option<f64>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct ContactFile {
    pub(super) force: Option<f64>,
    pub(super) friction: Option<f64>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct SolverFile {
    pub(super) method: Option<String>,
    pub(super) position_gain: Option<f64>,
    pub(super) orientation_gain: Option<f64>,
    pub(super) singular_threshold: Option<f64>,
    pub(super) damping: Option<f64>,
    pub(super) cutoff: Option<f64>,
    pub(super) tracking_tolerance: Option<f64>,
    pub(super) null_space: Option<bool>,
    pub(super) null_space_gain: Option<f64>,
    pub(super) null_space_limit_weight: Option<f64>,
    pub(super) null_space_posture_weight: Option<f64>,
}
