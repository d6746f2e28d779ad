//! Compiling a DH table into a [`Model`]: each row's fixed transform in the order of its
//! convention, the joint's axis along z of its frame, the tool's body merged into the last.

use super::dh::{Convention, DhRobot};
use super::{Joint, Model};
use crate::error::{Error, Result};
use crate::math::Vec3;
use crate::spatial::{Inertial, Transform};

impl DhRobot {
    /// Compiles the table into a validated [`Model`].
    ///
    /// # Errors
    /// [`Error::InvalidJoint`] / [`Error::InvalidTool`] naming the joint (1-based) and the
    /// field of the first impossible value; [`Error::NoJoints`] for an empty table.
    pub fn to_model(&self) -> Result<Model> {
        if self.joints.is_empty() {
            return Err(Error::NoJoints);
        }
        for (i, row) in self.joints.iter().enumerate() {
            for (field, value) in [
                ("a", row.a),
                ("alpha", row.alpha),
                ("d", row.d),
                ("theta", row.theta),
            ] {
                if !value.is_finite() {
                    return Err(Error::InvalidJoint {
                        joint: i + 1,
                        field,
                        problem: format!("must be a finite number, got {value}"),
                    });
                }
            }
        }
        let n = self.joints.len();
        let fixed: Vec<Transform> = self
            .joints
            .iter()
            .map(|j| j.fixed_transform(self.convention))
            .collect();
        let mut joints = Vec::with_capacity(n);
        let mut bodies = Vec::with_capacity(n);
        for (i, row) in self.joints.iter().enumerate() {
            let (parent_from_joint, joint_from_link) = match self.convention {
                Convention::Standard => (
                    if i == 0 {
                        Transform::identity()
                    } else {
                        fixed[i - 1]
                    },
                    fixed[i],
                ),
                Convention::Modified => (fixed[i], Transform::identity()),
            };
            let in_link = Inertial {
                mass: row.mass,
                com: Vec3::from(row.com),
                inertia: Inertial::inertia_from_components(row.inertia),
            };
            // Validate the row on its own: merging a tool into the last body could hide an
            // impossible link.
            let bad = |field: &'static str, problem: String| Error::InvalidJoint {
                joint: i + 1,
                field,
                problem,
            };
            in_link.check().map_err(|(field, problem)| bad(field, problem))?;
            joints.push(Joint {
                name: format!("joint {}", i + 1),
                kind: row.kind,
                parent_from_joint,
                joint_from_link,
                limits: row.limits,
                max_velocity: row.max_velocity,
                max_acceleration: row.max_acceleration,
                max_torque: row.max_torque,
            });
            bodies.push(in_link.transformed(&joint_from_link));
        }
        let last_joint_from_link = joints[n - 1].joint_from_link;
        let mut joint_from_tcp = last_joint_from_link;
        if let Some(tool) = &self.tool {
            let bad = |field: &'static str, problem: String| Error::InvalidTool { field, problem };
            if tool.xyz.iter().chain(&tool.rpy).any(|x| !x.is_finite()) {
                return Err(bad("xyz", "xyz and rpy must be finite numbers".into()));
            }
            let in_tool = Inertial {
                mass: tool.mass,
                com: Vec3::from(tool.com),
                inertia: Inertial::inertia_from_components(tool.inertia),
            };
            in_tool.check().map_err(|(field, problem)| bad(field, problem))?;
            super::ranges::check_tool(&in_tool, tool.xyz).map_err(|(field, problem)| bad(field, problem))?;
            let link_from_tool = Transform::from_xyz_rpy(tool.xyz, tool.rpy);
            joint_from_tcp = last_joint_from_link.compose(&link_from_tool);
            let tool_body = in_tool.transformed(&joint_from_tcp);
            bodies[n - 1] = bodies[n - 1].combined(&tool_body);
        }
        let mut model = Model::new(
            self.name.clone(),
            joints,
            bodies,
            joint_from_tcp,
            Vec3::from(self.gravity),
        )?;
        if let Some(radii) = &self.link_radii {
            model = model.with_link_radii(radii, "link_radii")?;
        }
        Ok(model.with_description(self.clone()))
    }
}
