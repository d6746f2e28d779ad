//! The `robot`, `tip` and `tool` keys: the arm, from the catalog, a robot file or a URDF.

use super::check::*;
use super::file::*;
use crate::catalog;
use crate::error::{Error, Result};
use crate::limits;
use crate::model::Model;
use std::path::Path as FsPath;

pub(super) fn load_robot(name: &str, tip: Option<&str>, base: &FsPath) -> Result<Model> {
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
    Ok(model)
}
