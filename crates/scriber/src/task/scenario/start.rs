//! The `[start]` and `[wall]` sections: the start pose (joints, or IK onto the drawing's
//! first point) and the wall, checked against each other and the joint limits.

use super::check::*;
use super::file::*;
use crate::algorithm;
use crate::error::{Error, Result};
use crate::limits;
use crate::math::Vec3;
use crate::model::{Data, JointKind, Model};
use crate::task::drawing::{Point2, Segment, CONNECT_TOLERANCE};
use crate::task::ik::{self, IkTarget};
use crate::task::order::PenStart;
use crate::task::report_replica::report_start;
use crate::task::wall::reach::WallPlacement;
use crate::task::Wall;

/// Start joints, the wall, and where the pen starts relative to the drawing (see the
/// module docs); `first_point` is the start of the file's first stroke.
pub(super) fn start_and_wall(
    model: &Model,
    start: &StartFile,
    wall: &WallFile,
    strokes: &[Vec<Segment>],
    notes: &mut Vec<String>,
) -> Result<(Vec<f64>, Wall, PenStart)> {
    let first_point = strokes[0][0].start();
    let placement = placement_key(wall);
    let wall = &placed_wall(wall)?;
    // A wall the placement keys turned away from the base or moved into it: their fault.
    let wall_faces_base = |model: &Model, w: &Wall, point_given: bool| {
        wall_faces_base(model, w, point_given).map_err(|e| match (e, placement) {
            (Error::InvalidScenario { problem, .. }, Some(key)) => {
                // The finding without its advice for a hand-written normal or point.
                let finding = problem.rsplit_once(": ").map_or(problem.as_str(), |(finding, _)| finding);
                invalid(
                    key,
                    format!(
                        "with the placement keys (wall.tilt_deg, wall.yaw_deg, wall.distance) applied, {finding}: \
                         turn or move the wall less"
                    ),
                )
            }
            (e, _) => e,
        })
    };
    if let Some(point) = wall.point {
        for x in point {
            in_range(
                "wall.point",
                x,
                -limits::MAX_COORDINATE_M,
                limits::MAX_COORDINATE_M,
                " m",
            )?;
        }
    }
    let normal = Vec3::from(wall.normal.unwrap_or([1.0, 0.0, 0.0]));
    let up = Vec3::from(wall.up.unwrap_or([0.0, 0.0, 1.0]));
    let on_wall = start.on_wall.unwrap_or(false);
    if on_wall && (start.joints.is_some() || start.joints_deg.is_some()) {
        return Err(invalid(
            "start",
            "give joints (or joints_deg) or on_wall = true, not both",
        ));
    }
    if start.joints.is_some() && start.joints_deg.is_some() {
        return Err(invalid("start", "give joints or joints_deg, not both"));
    }
    if on_wall {
        let point = wall
            .point
            .ok_or_else(|| invalid("wall.point", "is needed with start.on_wall = true"))?;
        let wall = Wall::new(Vec3::from(point), normal, up).map_err(|e| e.within("wall"))?;
        wall_faces_base(model, &wall, true)?;
        // Before the inverse kinematics, whose failure would say less.
        crate::task::wall::reach::check_reach_of_strokes(model, &wall, strokes, WallPlacement::Given)?;
        let q = start_on_wall(model, start, &wall, first_point, notes)?;
        Ok((q, wall, PenStart::FirstStroke))
    } else {
        let q = start_joints(model, start)?;
        let mut data = Data::new(model);
        let tip = algorithm::forward_kinematics(model, &mut data, &q).translation;
        match wall.point {
            // The wall through the start pen tip, drawing origin placed so the drawing starts there.
            None => {
                let probe = Wall::new(tip, normal, up).map_err(|e| e.within("wall"))?;
                let wall = Wall::new(tip - probe.direction_to_base(first_point), normal, up)
                    .map_err(|e| e.within("wall"))?;
                wall_faces_base(model, &wall, false)?;
                Ok((q, wall, PenStart::FirstStroke))
            }
            Some(point) => {
                let wall = Wall::new(Vec3::from(point), normal, up).map_err(|e| e.within("wall"))?;
                wall_faces_base(model, &wall, true)?;
                let pen_start = pen_start_on_wall(&wall, &tip, first_point, notes)?;
                Ok((q, wall, pen_start))
            }
        }
    }
}

/// The robot's base must stand in front of the wall: on the side its normal points to (the
/// pen's side), farther from the plane than the first link's radius unless the plane is the
/// surface it stands on (normal within 5 degrees of the first joint's axis), like a table the
/// arm is mounted on. `point_given`: the wall's point is the file's `wall.point` (else it
/// went through the start pen tip).
pub(super) fn wall_faces_base(model: &Model, wall: &Wall, point_given: bool) -> Result<()> {
    let base = wall.distance(&Vec3::zeros());
    let radius = crate::task::wall::clearance::link_radius(model, 0);
    let through = if point_given {
        "wall.point"
    } else {
        "wall.point (here the wall through the start pen tip)"
    };
    let n = wall.normal;
    // A micrometre of slack: a wall through a computed pen tip carries rounding.
    if base < -1e-6 {
        return Err(invalid(
            "wall.normal",
            format!(
                "the wall faces away from the robot: its normal ({:.4}, {:.4}, {:.4}) points away from the \
                 base, which is {:.1} mm behind the wall; the normal points out of the wall towards the pen \
                 and the robot: flip its sign",
                n.x,
                n.y,
                n.z,
                -base * 1e3
            ),
        ));
    }
    // The surface the robot stands on (normal along its first joint's axis, the base on the
    // plane) is a real work surface, not a wall through the base.
    let first_axis = model.joints()[0].parent_from_joint.rotation * Vec3::z();
    let mounting_surface = n.dot(&first_axis) > (5f64).to_radians().cos();
    if base <= radius && !mounting_surface {
        return Err(invalid(
            through,
            format!(
                "the wall passes through the robot's base: the base origin is {:.1} mm from the wall, \
                 within the first link's radius of {:.1} mm: move the wall away from the base",
                base * 1e3,
                radius * 1e3
            ),
        ));
    }
    Ok(())
}

/// Start joints solved by IK: the pen tip at the first point, along `-normal`.
pub(super) fn start_on_wall(
    model: &Model,
    start: &StartFile,
    wall: &Wall,
    first_point: Point2,
    notes: &mut Vec<String>,
) -> Result<Vec<f64>> {
    let guess = match (&start.guess, &start.guess_deg) {
        (Some(g), None) => {
            model.check_dimension("start.guess", g)?;
            joint_values("start.guess", g, 1.0)?;
            g.clone()
        }
        (None, Some(g)) => {
            let q = degrees_to_joints(model, "start.guess_deg", g)?;
            joint_values("start.guess_deg", g, 1.0f64.to_degrees())?;
            q
        }
        (None, None) => model.home(),
        _ => return Err(invalid("start", "give guess or guess_deg, not both")),
    };
    let target = IkTarget {
        position: wall.to_base(first_point),
        tool_axis: -wall.normal,
    };
    let q = ik::solve_position_and_axis(model, &target, &guess)
        .map_err(|e| Error::at_key("start.on_wall", e.within("start")))?;
    notes.push(format!(
        "start joints solved by inverse kinematics: [{}] deg",
        q.iter()
            .map(|v| format!("{:.3}", v.to_degrees()))
            .collect::<Vec<_>>()
            .join(", ")
    ));
    Ok(q)
}

/// Start joints given in the file (or the report's, for a 6-joint arm).
pub(super) fn start_joints(model: &Model, start: &StartFile) -> Result<Vec<f64>> {
    let q = match (&start.joints, &start.joints_deg) {
        (Some(q), None) => {
            model.check_dimension("start.joints", q)?;
            q.clone()
        }
        (None, Some(q)) => degrees_to_joints(model, "start.joints_deg", q)?,
        _ => {
            if model.dof() != 6 {
                return Err(invalid("start", "give joints, joints_deg or on_wall = true"));
            }
            report_start().to_vec()
        }
    };
    match (&start.joints, &start.joints_deg) {
        (Some(given), None) => joint_values("start.joints", given, 1.0)?,
        (None, Some(given)) => joint_values("start.joints_deg", given, 1.0f64.to_degrees())?,
        _ => {}
    }
    let field = if start.joints_deg.is_some() {
        "start.joints_deg"
    } else {
        "start.joints"
    };
    inside_joint_limits(model, field, &q)?;
    Ok(q)
}

/// Joint values as given (`per_unit` values a rad or m: 1, or 57.3 for `_deg` keys) must be
/// finite and at most [`limits::MAX_JOINT_VALUE`] in magnitude.
pub(super) fn joint_values(field: &str, given: &[f64], per_unit: f64) -> Result<()> {
    let high = limits::MAX_JOINT_VALUE * per_unit;
    for (k, &v) in given.iter().enumerate() {
        limits::check_range(v, -high, high, "")
            .map_err(|problem| invalid(field, format!("joint {}: {problem}", k + 1)))?;
    }
    Ok(())
}

/// A start pose outside the joint limits is an error: the run would start by breaking them.
pub(super) fn inside_joint_limits(model: &Model, field: &str, q: &[f64]) -> Result<()> {
    for (k, (joint, &v)) in model.joints().iter().zip(q).enumerate() {
        let Some([lower, upper]) = joint.limits else {
            continue;
        };
        if v >= lower && v <= upper {
            continue;
        }
        let problem = if joint.kind == JointKind::Revolute {
            format!(
                "joint {} is at {:.3} deg, outside its limits [{:.3}, {:.3}] deg",
                k + 1,
                v.to_degrees(),
                lower.to_degrees(),
                upper.to_degrees()
            )
        } else {
            format!(
                "joint {} is at {:.6} m, outside its limits [{:.6}, {:.6}] m",
                k + 1,
                v,
                lower,
                upper
            )
        };
        return Err(invalid(field, problem));
    }
    Ok(())
}

/// With given start joints and wall: the tip must be on the wall; if it is not on the first
/// stroke's start, a pen-up move takes it there.
pub(super) fn pen_start_on_wall(
    wall: &Wall,
    tip: &Vec3,
    first_point: Point2,
    notes: &mut Vec<String>,
) -> Result<PenStart> {
    let first = wall.to_base(first_point);
    let off_wall = wall.distance(tip);
    if off_wall.abs() > 1e-6 {
        return Err(invalid(
            "start",
            format!(
                "the pen tip starts at ({:.4}, {:.4}, {:.4}) m, {:.1} mm off the wall (the drawing starts at \
                 ({:.4}, {:.4}, {:.4}) m): move wall.point or drawing.origin, or set start.on_wall = true",
                tip.x,
                tip.y,
                tip.z,
                off_wall * 1e3,
                first.x,
                first.y,
                first.z
            ),
        ));
    }
    if (first - tip).norm() <= CONNECT_TOLERANCE {
        return Ok(PenStart::FirstStroke);
    }
    let at = wall.to_wall(tip);
    notes.push(format!(
        "the pen starts on the wall at ({:.4}, {:.4}) m, away from the drawing: a pen-up move takes it to the first stroke",
        at[0], at[1]
    ));
    Ok(PenStart::At(at))
}

/// The first placement key the file's wall sets, if any.
fn placement_key(wall: &WallFile) -> Option<&'static str> {
    if wall.distance.is_some() {
        Some("wall.distance")
    } else if wall.yaw_deg.is_some() {
        Some("wall.yaw_deg")
    } else if wall.tilt_deg.is_some() {
        Some("wall.tilt_deg")
    } else {
        None
    }
}

/// The wall of the file with its placement keys applied, about `wall.point`: `tilt_deg` leans
/// the top back, away from the arm, about the wall's horizontal axis (`up x normal`);
/// `yaw_deg` turns it about the base's vertical (z), counter-clockwise seen from above; then
/// `distance` moves it along its (turned) normal, which points out of the wall towards the
/// arm: a positive distance brings the wall closer. Tilt and yaw commute taken this way.
pub(super) fn placed_wall(wall: &WallFile) -> Result<WallFile> {
    let Some(key) = placement_key(wall) else {
        return Ok(wall.clone());
    };
    let point = wall.point.ok_or_else(|| {
        invalid(
            key,
            "moves the wall about wall.point: give wall.point (the wall's origin, base frame, m)",
        )
    })?;
    let distance = match wall.distance {
        Some(d) => in_range(
            "wall.distance",
            d,
            -limits::MAX_COORDINATE_M,
            limits::MAX_COORDINATE_M,
            " m",
        )?,
        None => 0.0,
    };
    let angle = |field: &str, value: Option<f64>| -> Result<f64> {
        value.map_or(Ok(0.0), |v| {
            in_range(field, v, -360.0, 360.0, " deg").map(f64::to_radians)
        })
    };
    let (yaw, tilt) = (
        angle("wall.yaw_deg", wall.yaw_deg)?,
        angle("wall.tilt_deg", wall.tilt_deg)?,
    );
    // The wall as given, to find its horizontal axis (Wall::new checks normal and up).
    let normal = Vec3::from(wall.normal.unwrap_or([1.0, 0.0, 0.0]));
    let up = Vec3::from(wall.up.unwrap_or([0.0, 0.0, 1.0]));
    let given = Wall::new(Vec3::from(point), normal, up).map_err(|e| e.within("wall"))?;
    let lean = nalgebra::Rotation3::from_axis_angle(&nalgebra::Unit::new_normalize(given.right), -tilt);
    let turn = nalgebra::Rotation3::from_axis_angle(&Vec3::z_axis(), yaw);
    let (normal, up) = (turn * lean * given.normal, turn * lean * given.up);
    let point = Vec3::from(point) + normal * distance;
    Ok(WallFile {
        point: Some(point.into()),
        normal: Some(normal.into()),
        up: Some(up.into()),
        link_radii: wall.link_radii.clone(),
        distance: None,
        yaw_deg: None,
        tilt_deg: None,
    })
}
