//! URDF robots (ROS's robot description format) compiled into a [`Model`].
//!
//! The file is parsed by the `urdf-rs` crate; this module turns its tree of links and joints
//! into scriber's chain:
//!
//! - **Chain.** From the root link (the one link that is no joint's child) to the **tip**
//!   link. Without a tip, the tip is the child link of the last movable joint of the longest
//!   chain of movable joints (the first such chain in file order on a tie). The TCP is the
//!   tip link's frame.
//! - **Joints on the chain.** `revolute`, `continuous` (no position limits) and `prismatic`,
//!   with any `axis` direction. A joint's URDF frame is its child link's frame at `q = 0`;
//!   scriber's joint frame is that frame turned by a constant rotation `R` that maps z onto
//!   the axis, so the motion is about (along) z as every algorithm expects. `R` is folded
//!   into `parent_from_joint` and its inverse into `joint_from_link`, so link frames (and
//!   the TCP) are exactly the URDF link frames. `mimic`, `floating` and `planar` (and
//!   `spherical`) joints on the chain are refused.
//! - **Fixed joints** anywhere are folded: the child link's inertial joins the body of its
//!   parent (mass added, centre of mass mass-weighted, inertia rotated by the inertial's own
//!   `rpy` and the link placements, then moved by the parallel-axis theorem).
//! - **Movable joints off the chain** (fingers of a gripper, for instance) are locked at zero
//!   and their child links folded in the same way; each is listed in [`Model::notes`]. The
//!   same holds for movable joints beyond the tip.
//! - **Limits.** `limit lower/upper` become [`Joint::limits`] (none for `continuous`, or when
//!   both are zero or infinite), `velocity` becomes `max_velocity`, `effort` (the rated
//!   torque or force) becomes `max_torque`; zero means "not given".
//! - **Ignored:** meshes and other visual or collision geometry, materials, `dynamics`
//!   (damping, friction), `calibration`, `safety_controller`, and the root link's own
//!   inertial (the base does not move).
//! - Gravity is `[0, 0, -9.81]` m/s^2 in the root link's frame.
//!
//! Refused with an [`Error::InvalidUrdf`] naming the file, the joint or link and the
//! attribute: a file that is not a tree (a cycle, a link with two parents, several roots), a
//! joint whose parent or child link does not exist, a tip that does not exist, an
//! unsupported joint type on the chain, and non-finite or non-physical numbers (a negative
//! mass, an impossible inertia, `lower > upper`, a zero axis, ...).

use super::{ChainStep, Joint, JointKind, Model};
use crate::error::{Error, Result};
use crate::math::{Mat3, Vec3};
use crate::spatial::{Inertial, Transform};
use std::collections::HashMap;
use std::path::Path;

/// Reads a URDF file and compiles the chain from its root link to `tip` (a link name;
/// `None`: the end of the longest chain of movable joints).
///
/// # Errors
/// [`Error::Parse`] when the file cannot be read or is not valid URDF XML;
/// [`Error::InvalidUrdf`] naming the joint or link and attribute for anything scriber cannot
/// model (see the module docs).
pub fn load(path: &Path, tip: Option<&str>) -> Result<Model> {
    let name = path.display().to_string();
    let text = crate::io::read_text_file(path, "URDF file", crate::io::MAX_URDF_BYTES)?;
    model_from_str(&text, &name, tip)
}

/// Compiles URDF text; `source_name` (a path) prefixes errors. See [`load`].
///
/// # Errors
/// As [`load`].
pub fn model_from_str(text: &str, source_name: &str, tip: Option<&str>) -> Result<Model> {
    // urdf-rs's XML reader panics on some ill-formed XML (an unbound namespace prefix, found
    // by fuzzing): a strict XML parser checks the text first, and names line and column.
    let xml_options = usvg::roxmltree::ParsingOptions {
        allow_dtd: true,
        ..Default::default()
    };
    if let Err(e) = usvg::roxmltree::Document::parse_with_options(text, xml_options) {
        return Err(Error::Parse {
            source_name: source_name.to_string(),
            message: format!("not a valid URDF file: not well-formed XML: {e}"),
        });
    }
    let robot = urdf_rs::read_from_string(text).map_err(|e| Error::Parse {
        source_name: source_name.to_string(),
        message: format!("not a valid URDF file: {e}"),
    })?;
    Compiler {
        source_name,
        robot: &robot,
    }
    .compile(tip)
}

/// Whether a URDF text is meant: the file starts with an XML tag.
pub fn looks_like_urdf(text: &str) -> bool {
    text.trim_start().starts_with('<')
}

struct Compiler<'a> {
    source_name: &'a str,
    robot: &'a urdf_rs::Robot,
}

fn is_movable(kind: &urdf_rs::JointType) -> bool {
    !matches!(kind, urdf_rs::JointType::Fixed)
}

fn type_name(kind: &urdf_rs::JointType) -> &'static str {
    use urdf_rs::JointType::*;
    match kind {
        Revolute => "revolute",
        Continuous => "continuous",
        Prismatic => "prismatic",
        Fixed => "fixed",
        Floating => "floating",
        Planar => "planar",
        Spherical => "spherical",
    }
}

/// A rotation that maps z onto the unit vector `axis`, exact for the six principal
/// directions (so the fixed placements keep their exact zeros and ones).
fn z_onto(axis: &Vec3) -> Mat3 {
    let principal = [
        (Vec3::z(), Mat3::identity()),
        (
            -Vec3::z(),
            Mat3::new(1.0, 0.0, 0.0, 0.0, -1.0, 0.0, 0.0, 0.0, -1.0),
        ),
        // Ry(pi/2) maps z onto x; Ry(-pi/2) onto -x.
        (Vec3::x(), Mat3::new(0.0, 0.0, 1.0, 0.0, 1.0, 0.0, -1.0, 0.0, 0.0)),
        (
            -Vec3::x(),
            Mat3::new(0.0, 0.0, -1.0, 0.0, 1.0, 0.0, 1.0, 0.0, 0.0),
        ),
        // Rx(-pi/2) maps z onto y; Rx(pi/2) onto -y.
        (Vec3::y(), Mat3::new(1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, -1.0, 0.0)),
        (
            -Vec3::y(),
            Mat3::new(1.0, 0.0, 0.0, 0.0, 0.0, -1.0, 0.0, 1.0, 0.0),
        ),
    ];
    if let Some((_, r)) = principal.iter().find(|(d, _)| d == axis) {
        return *r;
    }
    match nalgebra::Rotation3::rotation_between(&Vec3::z(), axis) {
        Some(r) => *r.matrix(),
        // Anti-parallel to z within round-off: a half turn about x.
        None => principal[1].1,
    }
}

impl Compiler<'_> {
    fn error(&self, element: String, attribute: Option<&str>, problem: impl Into<String>) -> Error {
        Error::InvalidUrdf {
            source_name: self.source_name.to_string(),
            element,
            attribute: attribute.map(str::to_string),
            problem: problem.into(),
        }
    }

    fn tip_error(&self, tip: &str, problem: impl Into<String>) -> Error {
        Error::UrdfTip {
            source_name: self.source_name.to_string(),
            tip: tip.to_string(),
            problem: problem.into(),
        }
    }

    fn joint_error(&self, joint: &urdf_rs::Joint, attribute: &str, problem: impl Into<String>) -> Error {
        self.error(format!("joint `{}`", joint.name), Some(attribute), problem)
    }

    fn finite(&self, element: String, attribute: &str, values: &[f64]) -> Result<()> {
        if values.iter().all(|v| v.is_finite()) {
            Ok(())
        } else {
            Err(self.error(
                element,
                Some(attribute),
                format!("must be finite numbers, got {values:?}"),
            ))
        }
    }

    /// The joint's `origin` as a transform (parent link frame from the joint frame).
    fn origin(&self, joint: &urdf_rs::Joint) -> Result<Transform> {
        let element = || format!("joint `{}`", joint.name);
        self.finite(element(), "origin xyz", &joint.origin.xyz.0)?;
        self.finite(element(), "origin rpy", &joint.origin.rpy.0)?;
        Ok(Transform::from_xyz_rpy(joint.origin.xyz.0, joint.origin.rpy.0))
    }

    /// The link's inertial in the link frame, validated.
    fn inertial(&self, link: &urdf_rs::Link) -> Result<Inertial> {
        let element = || format!("link `{}`", link.name);
        let i = &link.inertial;
        self.finite(element(), "inertial origin xyz", &i.origin.xyz.0)?;
        self.finite(element(), "inertial origin rpy", &i.origin.rpy.0)?;
        let m = i.mass.value;
        if !(m.is_finite() && m >= 0.0) {
            return Err(self.error(
                element(),
                Some("inertial mass value"),
                format!("must be a finite number >= 0 kg, got {}", crate::limits::show(m)),
            ));
        }
        let t = &i.inertia;
        let components = [t.ixx, t.iyy, t.izz, t.ixy, t.ixz, t.iyz];
        self.finite(element(), "inertial inertia", &components)?;
        let inertia = Inertial::inertia_from_components(components);
        Inertial::check_inertia(&inertia)
            .map_err(|problem| self.error(element(), Some("inertial inertia"), problem))?;
        let in_inertial_frame = Inertial {
            mass: m,
            com: Vec3::zeros(),
            inertia,
        };
        Ok(in_inertial_frame.transformed(&Transform::from_xyz_rpy(i.origin.xyz.0, i.origin.rpy.0)))
    }

    fn compile(&self, tip: Option<&str>) -> Result<Model> {
        let robot = self.robot;
        let link_index: HashMap<&str, usize> = robot
            .links
            .iter()
            .enumerate()
            .map(|(i, l)| (l.name.as_str(), i))
            .collect();
        if link_index.len() != robot.links.len() {
            let mut seen = std::collections::HashSet::new();
            let twice = robot
                .links
                .iter()
                .find(|l| !seen.insert(l.name.as_str()))
                .unwrap();
            return Err(self.error(format!("link `{}`", twice.name), Some("name"), "is defined twice"));
        }
        // Tree structure: the joint above each link, the joints below it.
        let mut parent_joint: Vec<Option<usize>> = vec![None; robot.links.len()];
        let mut child_joints: Vec<Vec<usize>> = vec![Vec::new(); robot.links.len()];
        let mut child_of: Vec<usize> = Vec::with_capacity(robot.joints.len());
        for (j, joint) in robot.joints.iter().enumerate() {
            let find = |attribute: &str, link: &str| {
                link_index.get(link).copied().ok_or_else(|| {
                    self.joint_error(
                        joint,
                        attribute,
                        format!("names link `{link}`, which does not exist"),
                    )
                })
            };
            let parent = find("parent link", &joint.parent.link)?;
            let child = find("child link", &joint.child.link)?;
            if let Some(other) = parent_joint[child] {
                return Err(self.error(
                    format!("link `{}`", joint.child.link),
                    None,
                    format!(
                        "has two parents (joints `{}` and `{}`): a URDF must be a tree",
                        robot.joints[other].name, joint.name
                    ),
                ));
            }
            parent_joint[child] = Some(j);
            child_joints[parent].push(j);
            child_of.push(child);
        }
        let roots: Vec<usize> = (0..robot.links.len())
            .filter(|&l| parent_joint[l].is_none())
            .collect();
        let root = match roots.as_slice() {
            [root] => *root,
            [] => {
                return Err(self.error(
                    format!("robot `{}`", robot.name),
                    None,
                    if robot.links.is_empty() {
                        "has no links".to_string()
                    } else {
                        "has no root link (every link is some joint's child): the joints form a cycle"
                            .to_string()
                    },
                ))
            }
            several => {
                let names: Vec<String> = several
                    .iter()
                    .map(|&l| format!("`{}`", robot.links[l].name))
                    .collect();
                return Err(self.error(
                    format!("robot `{}`", robot.name),
                    None,
                    format!(
                        "has several root links ({}): a URDF must be one tree",
                        names.join(", ")
                    ),
                ));
            }
        };
        // Depth-first order from the root; a link not reached lies on a cycle.
        let mut order = Vec::with_capacity(robot.links.len());
        let mut stack = vec![root];
        while let Some(l) = stack.pop() {
            order.push(l);
            for &j in child_joints[l].iter().rev() {
                stack.push(child_of[j]);
            }
        }
        if order.len() != robot.links.len() {
            let mut reached = vec![false; robot.links.len()];
            order.iter().for_each(|&l| reached[l] = true);
            let lost = (0..robot.links.len()).find(|&l| !reached[l]).unwrap();
            return Err(self.error(
                format!("link `{}`", robot.links[lost].name),
                None,
                format!(
                    "cannot be reached from the root link `{}`: its joints form a cycle",
                    robot.links[root].name
                ),
            ));
        }
        let movable_depth = {
            let mut depth = vec![0usize; robot.links.len()];
            for &l in &order {
                if let Some(j) = parent_joint[l] {
                    let parent = link_index[robot.joints[j].parent.link.as_str()];
                    depth[l] = depth[parent] + usize::from(is_movable(&robot.joints[j].joint_type));
                }
            }
            depth
        };
        let tip_link = match tip {
            Some(name) => *link_index.get(name).ok_or_else(|| {
                let mut names: Vec<&str> = robot.links.iter().map(|l| l.name.as_str()).collect();
                names.sort_unstable();
                self.tip_error(
                    name,
                    format!("is not a link of the file (links: {})", names.join(", ")),
                )
            })?,
            None => {
                // The child link of a movable joint with the most movable joints above it.
                let best = (0..robot.links.len())
                    .filter(|&l| parent_joint[l].is_some_and(|j| is_movable(&robot.joints[j].joint_type)))
                    .max_by(|&a, &b| movable_depth[a].cmp(&movable_depth[b]).then(b.cmp(&a)));
                best.unwrap_or(root)
            }
        };
        // The chain: joints from the root to the tip.
        let mut chain = Vec::new();
        let mut l = tip_link;
        while let Some(j) = parent_joint[l] {
            chain.push(j);
            l = link_index[robot.joints[j].parent.link.as_str()];
        }
        chain.reverse();
        let mut on_chain = vec![false; robot.joints.len()];
        chain.iter().for_each(|&j| on_chain[j] = true);

        // Movable chain joints: type, axis rotation, limits.
        let mut body_of_joint: Vec<Option<usize>> = vec![None; robot.joints.len()];
        let mut axis_rotation: Vec<Mat3> = Vec::new();
        let mut joints: Vec<Joint> = Vec::new();
        for &j in &chain {
            let joint = &robot.joints[j];
            if !is_movable(&joint.joint_type) {
                continue;
            }
            let kind = match joint.joint_type {
                urdf_rs::JointType::Revolute | urdf_rs::JointType::Continuous => JointKind::Revolute,
                urdf_rs::JointType::Prismatic => JointKind::Prismatic,
                ref other => {
                    return Err(self.joint_error(
                        joint,
                        "type",
                        format!(
                            "`{}` joints are not supported on the chain to the tip \
                             (expected revolute, continuous, prismatic or fixed)",
                            type_name(other)
                        ),
                    ))
                }
            };
            if let Some(mimic) = &joint.mimic {
                return Err(self.joint_error(
                    joint,
                    "mimic",
                    format!(
                        "joints that follow another joint (`{}`) are not supported on the chain to the tip",
                        mimic.joint
                    ),
                ));
            }
            self.finite(format!("joint `{}`", joint.name), "axis xyz", &joint.axis.xyz.0)?;
            let axis = Vec3::from(joint.axis.xyz.0);
            let norm = axis.norm();
            if norm == 0.0 {
                return Err(self.joint_error(joint, "axis xyz", "must not be zero"));
            }
            let unit = if (norm - 1.0).abs() <= f64::EPSILON {
                axis
            } else {
                axis / norm
            };
            axis_rotation.push(z_onto(&unit));
            let limit = &joint.limit;
            let attr = |name: &str| format!("limit {name}");
            let limits = if joint.joint_type == urdf_rs::JointType::Continuous {
                None
            } else {
                let [lo, hi] = [limit.lower, limit.upper];
                if lo.is_nan() || hi.is_nan() {
                    return Err(self.joint_error(joint, &attr("lower/upper"), "must be numbers"));
                }
                if lo > hi {
                    return Err(self.joint_error(
                        joint,
                        &attr("lower/upper"),
                        format!("lower {lo} must not exceed upper {hi}"),
                    ));
                }
                if (lo == 0.0 && hi == 0.0) || (lo.is_infinite() && hi.is_infinite()) {
                    None
                } else if lo.is_infinite() || hi.is_infinite() {
                    return Err(self.joint_error(
                        joint,
                        &attr("lower/upper"),
                        format!("must both be finite or both be absent, got [{lo}, {hi}]"),
                    ));
                } else {
                    Some([lo, hi])
                }
            };
            let rating = |name: &str, value: f64| -> Result<Option<f64>> {
                if value.is_nan() || value < 0.0 {
                    return Err(self.joint_error(
                        joint,
                        &attr(name),
                        format!("must be >= 0, got {}", crate::limits::show(value)),
                    ));
                }
                Ok((value > 0.0 && value.is_finite()).then_some(value))
            };
            let max_velocity = rating("velocity", limit.velocity)?;
            let max_torque = rating("effort", limit.effort)?;
            body_of_joint[j] = Some(joints.len() + 1);
            joints.push(Joint {
                name: joint.name.clone(),
                kind,
                parent_from_joint: Transform::identity(),
                joint_from_link: Transform::identity(),
                limits,
                max_velocity,
                // A URDF's <limit> has no acceleration.
                max_acceleration: None,
                max_torque,
            });
        }
        if joints.is_empty() {
            return Err(self.tip_error(
                &robot.links[tip_link].name,
                "has no movable joint between it and the root link",
            ));
        }

        // Every link's body (0: the base) and its placement in that body's joint frame, in
        // tree order; off-chain joints are taken at q = 0.
        let n = joints.len();
        let mut notes = tip_notes(robot, tip, tip_link, &chain, movable_depth[tip_link]);
        let mut link_body = vec![0usize; robot.links.len()];
        let mut body_from_link = vec![Transform::identity(); robot.links.len()];
        let mut bodies = vec![Inertial::zero(); n + 1];
        for &l in &order {
            if let Some(j) = parent_joint[l] {
                let joint = &robot.joints[j];
                let parent = link_index[joint.parent.link.as_str()];
                let origin = self.origin(joint)?;
                match body_of_joint[j] {
                    Some(body) => {
                        let r = axis_rotation[body - 1];
                        let rotate = Transform {
                            rotation: r,
                            translation: Vec3::zeros(),
                        };
                        joints[body - 1].parent_from_joint =
                            body_from_link[parent].compose(&origin).compose(&rotate);
                        joints[body - 1].joint_from_link = rotate.inverse();
                        link_body[l] = body;
                        body_from_link[l] = rotate.inverse();
                    }
                    None => {
                        if is_movable(&joint.joint_type) {
                            notes.push(format!(
                                "{} joint `{}` (off the chain to the tip) is locked at zero; link `{}` \
                                 is folded into the body it hangs from",
                                type_name(&joint.joint_type),
                                joint.name,
                                joint.child.link
                            ));
                        }
                        link_body[l] = link_body[parent];
                        body_from_link[l] = body_from_link[parent].compose(&origin);
                    }
                }
            }
            let inertial = self.inertial(&robot.links[l])?;
            let body = link_body[l];
            bodies[body] = bodies[body].combined(&inertial.transformed(&body_from_link[l]));
        }
        if link_body[tip_link] != n {
            unreachable!("the tip hangs from the last chain joint");
        }
        let joint_from_tcp = body_from_link[tip_link];
        let model = Model::new(
            robot.name.clone(),
            joints,
            bodies.split_off(1),
            joint_from_tcp,
            Vec3::new(0.0, 0.0, -9.81),
        )
        .map_err(|e| match e {
            Error::InvalidJoint {
                joint,
                field,
                problem,
            } => self.error(
                format!(
                    "joint `{}`",
                    robot.joints[chain_movable(&chain, robot, joint)].name
                ),
                Some(field),
                problem,
            ),
            other => other,
        })?;
        let mut movable = 0;
        let steps = chain
            .iter()
            .map(|&j| {
                let joint = &robot.joints[j];
                let model_joint = is_movable(&joint.joint_type).then(|| {
                    movable += 1;
                    movable
                });
                ChainStep {
                    joint: joint.name.clone(),
                    kind: format!("{:?}", joint.joint_type).to_ascii_lowercase(),
                    model_joint,
                    link: joint.child.link.clone(),
                }
            })
            .collect();
        Ok(model
            .with_notes(notes)
            .with_chain(robot.links[root].name.clone(), steps))
    }
}

/// The index in `robot.joints` of the `k`-th (1-based) movable joint of the chain.
fn chain_movable(chain: &[usize], robot: &urdf_rs::Robot, k: usize) -> usize {
    chain
        .iter()
        .copied()
        .filter(|&j| is_movable(&robot.joints[j].joint_type))
        .nth(k - 1)
        .unwrap_or(chain[0])
}

/// Words in a joint's or link's name that say it moves a gripper, not the arm.
const GRIPPER_WORDS: [&str; 4] = ["finger", "gripper", "jaw", "claw"];

/// What a run should know of its tip: which link it is and why, when the file's chain was
/// followed by default; and when the chain's last movable joint is, by its name, a gripper's
/// or a finger's (a jaw taken for an arm joint), which link to give as `tip` instead.
fn tip_notes(
    robot: &urdf_rs::Robot,
    asked: Option<&str>,
    tip: usize,
    chain: &[usize],
    depth: usize,
) -> Vec<String> {
    let mut notes = Vec::new();
    let tip_name = &robot.links[tip].name;
    if asked.is_none() {
        notes.push(format!(
            "no tip given: the TCP is link `{tip_name}`, the end of the longest chain of movable \
             joints ({depth}); give `tip` (or --tip) to choose another link, such as a tool flange"
        ));
    }
    let last_movable = chain
        .iter()
        .rev()
        .find(|&&j| is_movable(&robot.joints[j].joint_type));
    if let Some(&j) = last_movable {
        let joint = &robot.joints[j];
        let named = |name: &str| {
            let name = name.to_ascii_lowercase();
            GRIPPER_WORDS.iter().any(|w| name.contains(w))
        };
        if named(&joint.name) || named(&joint.child.link) {
            notes.push(format!(
                "the chain to `{tip_name}` ends in joint `{}`, which by its name moves a gripper or a \
                 finger, not the arm: give tip = \"{}\" (the link it hangs from) for the arm alone",
                joint.name, joint.parent.link
            ));
        }
    }
    notes
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Each of the six principal axes gets its exact rotation: it maps z onto the axis to the
    /// bit, and every entry is -1, 0 or 1 (so the fixed placements keep exact zeros).
    #[test]
    fn principal_axes_rotate_exactly() {
        for axis in [
            Vec3::x(),
            -Vec3::x(),
            Vec3::y(),
            -Vec3::y(),
            Vec3::z(),
            -Vec3::z(),
        ] {
            let r = z_onto(&axis);
            assert_eq!(r * Vec3::z(), axis, "{axis:?}");
            assert!(
                r.iter().all(|&v| v == 0.0 || v == 1.0 || v == -1.0),
                "{axis:?}: {r}"
            );
            assert_eq!(r.transpose() * r, Mat3::identity(), "{axis:?}");
        }
    }
}
