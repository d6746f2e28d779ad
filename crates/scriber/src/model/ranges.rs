//! Range checks of a model's numbers against [`crate::limits`]: finite is not enough, a
//! link of 1e308 kg or a joint 1e300 m away is refused as the mistake it is, whichever
//! reader (DH table, robot file, URDF) built the model.

use super::joint::Joint;
use crate::error::{Error, Result};
use crate::limits::{
    show, MAX_GRAVITY_M_S2, MAX_INERTIA_KG_M2, MAX_JOINT_ACCELERATION, MAX_JOINT_SPEED, MAX_JOINT_VALUE,
    MAX_MASS_KG, MAX_ROBOT_LENGTH_M, MAX_TORQUE_N_M,
};
use crate::math::Vec3;
use crate::spatial::{Inertial, Transform};

fn too_far(translation: &Vec3) -> Option<String> {
    let far = translation.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    (far > MAX_ROBOT_LENGTH_M).then(|| {
        format!(
            "places a frame {} m away, beyond the limit of {} m",
            show(far),
            show(MAX_ROBOT_LENGTH_M)
        )
    })
}

/// Checks the values [`super::Model::new`] has already found finite against their bounds.
///
/// # Errors
/// [`Error::InvalidJoint`] naming the joint and field, [`Error::InvalidModel`] for gravity,
/// [`Error::InvalidTool`] for the TCP placement.
pub(super) fn check(
    joints: &[Joint],
    bodies: &[Inertial],
    joint_from_tcp: &Transform,
    gravity: &Vec3,
) -> Result<()> {
    if gravity.norm() > MAX_GRAVITY_M_S2 {
        return Err(Error::InvalidModel {
            field: "gravity",
            problem: format!(
                "has magnitude {} m/s^2, beyond the limit of {} m/s^2 (Earth's is 9.81)",
                show(gravity.norm()),
                show(MAX_GRAVITY_M_S2)
            ),
        });
    }
    for (i, (joint, body)) in joints.iter().zip(bodies).enumerate() {
        let bad = |field: &'static str, problem: String| Error::InvalidJoint {
            joint: i + 1,
            field,
            problem,
        };
        for placement in [&joint.parent_from_joint, &joint.joint_from_link] {
            if let Some(problem) = too_far(&placement.translation) {
                return Err(bad("placement", problem));
            }
        }
        if body.mass > MAX_MASS_KG {
            return Err(bad(
                "mass",
                format!(
                    "must be at most {} kg, got {}",
                    show(MAX_MASS_KG),
                    show(body.mass)
                ),
            ));
        }
        // The body's frame is the joint's: its link frame may be up to the bound away, and
        // the centre of mass as far again from that.
        let com = body.com.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        if com > 2.0 * MAX_ROBOT_LENGTH_M {
            return Err(bad(
                "com",
                format!(
                    "must be within {} m of the joint, got {} m",
                    show(2.0 * MAX_ROBOT_LENGTH_M),
                    show(com)
                ),
            ));
        }
        let inertia = body.inertia.abs().max();
        if inertia > MAX_INERTIA_KG_M2 {
            return Err(bad(
                "inertia",
                format!(
                    "components must be at most {} kg m^2, got {}",
                    show(MAX_INERTIA_KG_M2),
                    show(inertia)
                ),
            ));
        }
        if let Some([lower, upper]) = joint.limits {
            if lower.abs().max(upper.abs()) > MAX_JOINT_VALUE {
                return Err(bad(
                    "limits",
                    format!(
                        "must be within +-{} {}, got [{}, {}]",
                        show(MAX_JOINT_VALUE),
                        joint.kind.position_unit(),
                        show(lower),
                        show(upper)
                    ),
                ));
            }
        }
        if let Some(v) = joint.max_acceleration.filter(|v| *v > MAX_JOINT_ACCELERATION) {
            return Err(bad(
                "max_acceleration",
                format!(
                    "must be at most {} {}/s^2, got {}",
                    show(MAX_JOINT_ACCELERATION),
                    joint.kind.position_unit(),
                    show(v)
                ),
            ));
        }
        if let Some(v) = joint.max_velocity.filter(|v| *v > MAX_JOINT_SPEED) {
            return Err(bad(
                "max_velocity",
                format!(
                    "must be at most {} {}/s, got {}",
                    show(MAX_JOINT_SPEED),
                    joint.kind.position_unit(),
                    show(v)
                ),
            ));
        }
        if let Some(t) = joint.max_torque.filter(|t| *t > MAX_TORQUE_N_M) {
            return Err(bad(
                "max_torque",
                format!(
                    "must be at most {} {}, got {}",
                    show(MAX_TORQUE_N_M),
                    joint.kind.effort_unit(),
                    show(t)
                ),
            ));
        }
    }
    if let Some(problem) = too_far(&joint_from_tcp.translation) {
        return Err(Error::InvalidTool {
            field: "xyz",
            problem: format!("the TCP {problem}"),
        });
    }
    Ok(())
}

/// The tool's offset `xyz`, its own mass, centre of mass and inertia against their bounds;
/// the field at fault and the problem.
pub(super) fn check_tool(tool: &Inertial, xyz: [f64; 3]) -> std::result::Result<(), (&'static str, String)> {
    // Before the tool's mass is moved onto the last body, where a far offset would overflow.
    if let Some(problem) = too_far(&Vec3::from(xyz)) {
        return Err(("xyz", format!("the TCP {problem}")));
    }
    if tool.mass > MAX_MASS_KG {
        return Err((
            "mass",
            format!(
                "must be at most {} kg, got {}",
                show(MAX_MASS_KG),
                show(tool.mass)
            ),
        ));
    }
    if let Some(problem) = too_far(&tool.com) {
        return Err(("com", problem));
    }
    let inertia = tool.inertia.abs().max();
    if inertia > MAX_INERTIA_KG_M2 {
        return Err((
            "inertia",
            format!(
                "components must be at most {} kg m^2, got {}",
                show(MAX_INERTIA_KG_M2),
                show(inertia)
            ),
        ));
    }
    Ok(())
}
