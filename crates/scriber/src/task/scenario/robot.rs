//! The `robot`, `tip` and `tool` keys: the arm, from the catalog, a robot file or a URDF.

use super::check::*;
use super::file::*;
use crate::catalog;
use crate::error::{Error, Result};
use crate::limits;
use crate::model::Model;
use std::path::Path as FsPath;

pub(super) fn load_robot(name: &str, tip: Option<&str>, base: &FsPath) -> Result<Model> {
    // An empty name would join to the scenario's own folder and read as "a directory".
    if name.trim().is_empty() {
        return Err(invalid(
            "robot",
            format!(
                "is empty: give a built-in robot ({}) or the path of a robot or URDF file",
                catalog::names().collect::<Vec<_>>().join(", ")
            ),
        ));
    }
    let path = base.join(name);
    if catalog::source(name).is_none() && !path.exists() {
        return Err(invalid(
            "robot",
            format!(
                "`{}` is neither a built-in robot ({}) nor a robot or URDF file ({} does not exist)",
                limits::echo(name),
                catalog::names().collect::<Vec<_>>().join(", "),
                limits::echo(&path.display().to_string())
            ),
        ));
    }
    catalog::resolve_with(name, tip, base)
}

/// The robot with the scenario's tool and link radii, and the notes its loading left.
pub(super) fn robot(file: &ScenarioFile, base: &FsPath) -> Result<Model> {
    let name = file.robot.as_deref().unwrap_or("ur3-report");
    let mut model = load_robot(name, file.tip.as_deref(), base).map_err(|e| match e {
        Error::InvalidScenario { .. } => e,
        Error::InvalidModel {
            field: "tip",
            problem,
        } => invalid("tip", problem),
        // A tip that is not a link of the URDF: the `tip` key is at fault.
        Error::UrdfTip { .. } => {
            Error::in_named_file("tip", format!("{:?}", file.tip.as_deref().unwrap_or_default()), e)
        }
        // The robot file's own error, under the key that names it.
        other => Error::in_named_file("robot", format!("{name:?}"), other),
    })?;
    if let Some(tool) = &file.tool {
        // Placed in the frame of the robot's TCP; com and inertia in the tool frame.
        model = model.with_tool(tool)?;
    }
    if let Some(radii) = &file.wall.link_radii {
        for &radius in radii {
            in_range("wall.link_radii", radius, 0.0, limits::MAX_LINK_RADIUS_M, " m")?;
        }
        model = model.with_link_radii(radii, "wall.link_radii")?;
    }
    if let Some(accelerations) = &file.limits.max_acceleration {
        for &a in accelerations {
            positive_at_most(
                "limits.max_acceleration",
                a,
                limits::MAX_JOINT_ACCELERATION,
                " rad/s^2 (m/s^2 for a prismatic joint)",
            )?;
        }
        model = model.with_acceleration_limits(accelerations, "limits.max_acceleration")?;
    }
    Ok(model)
}

/// A pen this far from the last joint's axis is noted: more likely a turned end-effector
/// frame than a pen held at an angle on purpose, rad (30 deg).
pub(super) const PEN_TILT_NOTE_RAD: f64 = std::f64::consts::FRAC_PI_6;

/// A note when the pen (the TCP's z axis) points far from the last joint's axis: a URDF
/// whose end-effector frame is turned makes `[tool] xyz = [0, 0, L]` stick the pen out
/// sideways, which runs and reads as feasible with the wrong numbers.
pub(super) fn pen_tilt_note(model: &Model) -> Option<String> {
    let tilt = model.pen_tilt();
    (tilt > PEN_TILT_NOTE_RAD).then(|| {
        let z = model.joint_from_tcp().rotation.column(2);
        format!(
            "the pen (the TCP's z axis) points {:.1} deg away from the last joint's axis (along ({:.3}, {:.3}, \
             {:.3}) in the last joint's frame): if it is meant to point along the flange, turn the tool with \
             `[tool] rpy` (the TCP frame's rotation in the frame the robot ends in; `scriber robot show` \
             prints that frame)",
            tilt.to_degrees(),
            z.x,
            z.y,
            z.z
        )
    })
}
