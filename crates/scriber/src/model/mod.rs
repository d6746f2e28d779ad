//! Robot models: an immutable chain of joints and bodies ([`Model`]) and the scratch and
//! results of the algorithms ([`Data`]).
//!
//! A model is a chain of **joint frames**. Joint `i`'s frame is placed in joint `i-1`'s frame
//! (the base frame for the first joint) by the fixed transform `parent_from_joint`; the joint
//! then moves along or about the **z axis of its own frame** (`Rz(q)` or `Tz(q)`). Body `i`
//! is rigidly attached to joint frame `i` and its inertial is stored in that frame. The TCP is
//! a fixed transform from the last joint frame.
//!
//! DH tables ([`dh`]) compile into this form; other descriptions (URDF) align each joint axis
//! with z of its joint frame and compile into it too, so every algorithm serves them all.

pub mod catalog;
mod data;
pub mod dh;
mod from_dh;
mod joint;
mod ranges;
pub mod robot_file;
pub mod urdf;

pub use data::Data;
pub use joint::{Joint, JointKind};

use crate::error::{Error, Result};
use crate::math::Vec3;
use crate::spatial::{Inertial, Transform};

/// How forward kinematics obtains link frame `i` from the frames it computes anyway
/// (precomputed by [`Model::new`] by comparing the fixed placements exactly).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum LinkFrame {
    /// `joint_from_link` is the identity (modified DH): the link frame is the joint frame.
    Joint,
    /// `joint_from_link` equals the next joint's `parent_from_joint` (standard DH): the link
    /// frame is the next joint frame before its own motion, a step of the chain.
    NextJoint,
    /// The last joint's `joint_from_link` equals `joint_from_tcp` (DH without a tool).
    Tcp,
    /// Anything else: one composition.
    Compose,
}

/// The rotation of a fixed placement, classified by exact comparison so the kinematics can
/// skip products with exact zeros and ones: DH placements rotate about x or z or not at all.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum FixedRotation {
    /// The identity.
    Identity,
    /// `Rx`: `[[1, 0, 0], [0, c, -s], [0, s, c]]`.
    AboutX,
    /// `Rz`: `[[c, -s, 0], [s, c, 0], [0, 0, 1]]`.
    AboutZ,
    /// Anything else.
    General,
}

impl FixedRotation {
    fn of(t: &Transform) -> FixedRotation {
        let r = &t.rotation;
        let e = |i: usize, j: usize| r[(i, j)];
        if *r == crate::math::Mat3::identity() {
            FixedRotation::Identity
        } else if e(0, 0) == 1.0
            && [e(1, 0), e(2, 0), e(0, 1), e(0, 2)] == [0.0; 4]
            && e(1, 1) == e(2, 2)
            && e(2, 1) == -e(1, 2)
        {
            FixedRotation::AboutX
        } else if e(2, 2) == 1.0
            && [e(2, 0), e(2, 1), e(0, 2), e(1, 2)] == [0.0; 4]
            && e(0, 0) == e(1, 1)
            && e(1, 0) == -e(0, 1)
        {
            FixedRotation::AboutZ
        } else {
            FixedRotation::General
        }
    }
}

/// A body's rotational inertia `I` (about its centre of mass, joint-frame axes) split as
/// `iso E + a a^T + b b^T` (`iso` the smallest principal moment, `a` and `b` the other
/// principal axes scaled by the square roots of the excess moments; an eigendecomposition in
/// `Model::new`, exact to round-off): then `R I R^T` needs just two rotated vectors,
/// `iso E + (R a)(R a)^T + (R b)(R b)^T`, 30% fewer operations than the full product.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct SplitInertia {
    pub(crate) iso: f64,
    pub(crate) a: Vec3,
    pub(crate) b: Vec3,
}

impl SplitInertia {
    fn of(inertia: &crate::math::Mat3) -> SplitInertia {
        let (moments, axes) = symmetric_eigen_3(inertia);
        let mut order = [0, 1, 2];
        order.sort_by(|&i, &j| moments[i].total_cmp(&moments[j]));
        let iso = moments[order[0]];
        let part = |k: usize| axes.column(order[k]).into_owned() * (moments[order[k]] - iso).max(0.0).sqrt();
        SplitInertia {
            iso,
            a: part(1),
            b: part(2),
        }
    }
}

/// Eigenvalues and orthonormal eigenvectors (columns) of a symmetric 3x3 matrix by cyclic
/// Jacobi rotations, to round-off even for nearly equal eigenvalues (where nalgebra's
/// `symmetric_eigen` leaves errors of 1e-9 relative in the reconstructed matrix, as for
/// link 3 of the Panda's URDF).
fn symmetric_eigen_3(matrix: &crate::math::Mat3) -> ([f64; 3], crate::math::Mat3) {
    let mut a = *matrix;
    let mut v = crate::math::Mat3::identity();
    for _sweep in 0..50 {
        if a[(0, 1)] == 0.0 && a[(0, 2)] == 0.0 && a[(1, 2)] == 0.0 {
            break;
        }
        for (p, q) in [(0, 1), (0, 2), (1, 2)] {
            let apq = a[(p, q)];
            if apq == 0.0 {
                continue;
            }
            // Below round-off of both diagonal entries: drop it (Numerical Recipes' test).
            if a[(p, p)].abs() + 100.0 * apq.abs() == a[(p, p)].abs()
                && a[(q, q)].abs() + 100.0 * apq.abs() == a[(q, q)].abs()
            {
                a[(p, q)] = 0.0;
                a[(q, p)] = 0.0;
                continue;
            }
            let theta = (a[(q, q)] - a[(p, p)]) / (2.0 * apq);
            let t = if theta == 0.0 {
                1.0
            } else {
                theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt())
            };
            let c = 1.0 / (t * t + 1.0).sqrt();
            let s = t * c;
            let mut rotation = crate::math::Mat3::identity();
            rotation[(p, p)] = c;
            rotation[(q, q)] = c;
            rotation[(p, q)] = s;
            rotation[(q, p)] = -s;
            a = rotation.transpose() * a * rotation;
            a[(p, q)] = 0.0;
            a[(q, p)] = 0.0;
            v *= rotation;
        }
    }
    ([a[(0, 0)], a[(1, 1)], a[(2, 2)]], v)
}

/// An immutable serial robot: joints, body inertials, TCP and gravity.
///
/// Build it from a DH table ([`dh::DhRobot::to_model`]), a URDF file ([`urdf::load`]), a robot file
/// ([`robot_file::load`]) or the [`catalog`]; evaluate it with the functions of
/// [`crate::algorithm`] and a [`Data`].
#[derive(Debug, Clone, PartialEq)]
pub struct Model {
    name: String,
    joints: Vec<Joint>,
    bodies: Vec<Inertial>,
    joint_from_tcp: Transform,
    gravity: Vec3,
    description: Option<dh::DhRobot>,
    /// What the loader simplified (locked joints, folded links), for the user.
    notes: Vec<String>,
    /// One a joint, derived from `joints` and `joint_from_tcp`.
    link_frames: Vec<LinkFrame>,
    /// The shape of each `parent_from_joint` rotation.
    parent_rotations: Vec<FixedRotation>,
    /// The shape of the `joint_from_tcp` rotation.
    tcp_rotation: FixedRotation,
    /// `bodies[i].inertia`, split.
    split_inertias: Vec<SplitInertia>,
    /// Capsule radius of each link for the wall clearance check, m (`None`: the default).
    link_radii: Vec<Option<f64>>,
    /// A home posture given with the model (robot file `home`), if any.
    home: Option<Vec<f64>>,
    /// The links and joints from the root link to the tip, as the robot file names them
    /// (URDF models; empty for DH).
    chain: Vec<ChainStep>,
    chain_root: Option<String>,
}

/// One joint of a loaded robot's chain from its root link to the tip, with the link it
/// leads to: fixed joints included (they are folded into the links).
#[derive(Debug, Clone, PartialEq)]
pub struct ChainStep {
    /// The joint's name in the robot file.
    pub joint: String,
    /// Its kind as the file gives it (`revolute`, `continuous`, `prismatic`, `fixed`).
    pub kind: String,
    /// The 1-based joint of the model it became, for a movable joint.
    pub model_joint: Option<usize>,
    /// The link it leads to.
    pub link: String,
}

impl Model {
    /// Builds and validates a model.
    ///
    /// `bodies[i]` is body `i`'s inertial in joint frame `i` (any tool already merged into
    /// the last body); `joint_from_tcp` places the TCP in the last joint frame; `gravity` is
    /// the gravitational acceleration in the base frame, m/s^2.
    ///
    /// # Errors
    /// [`Error::NoJoints`] for an empty chain, [`Error::InvalidJoint`] or
    /// [`Error::InvalidModel`] naming the first non-finite or impossible value.
    pub fn new(
        name: impl Into<String>,
        joints: Vec<Joint>,
        bodies: Vec<Inertial>,
        joint_from_tcp: Transform,
        gravity: Vec3,
    ) -> Result<Model> {
        if joints.is_empty() {
            return Err(Error::NoJoints);
        }
        if joints.len() != bodies.len() {
            return Err(Error::InvalidModel {
                field: "bodies",
                problem: format!(
                    "expected one body a joint ({}), got {}",
                    joints.len(),
                    bodies.len()
                ),
            });
        }
        if gravity.iter().any(|g| !g.is_finite()) {
            return Err(Error::InvalidModel {
                field: "gravity",
                problem: "must be three finite numbers, m/s^2".into(),
            });
        }
        let finite = |t: &Transform| {
            t.rotation
                .iter()
                .chain(t.translation.iter())
                .all(|x| x.is_finite())
        };
        for (i, (joint, body)) in joints.iter().zip(&bodies).enumerate() {
            let bad = |field: &'static str, problem: String| Error::InvalidJoint {
                joint: i + 1,
                field,
                problem,
            };
            if !finite(&joint.parent_from_joint) || !finite(&joint.joint_from_link) {
                return Err(bad("placement", "must be finite".into()));
            }
            body.check().map_err(|(field, problem)| bad(field, problem))?;
            if let Some([lo, hi]) = joint.limits {
                if !(lo.is_finite() && hi.is_finite() && lo <= hi) {
                    return Err(bad(
                        "limits",
                        format!("must be [lower, upper] with lower <= upper, got [{lo}, {hi}]"),
                    ));
                }
            }
            if let Some(v) = joint.max_velocity {
                if !(v.is_finite() && v > 0.0) {
                    return Err(bad(
                        "max_velocity",
                        format!("must be a finite number > 0, got {}", crate::limits::show(v)),
                    ));
                }
            }
            if let Some(v) = joint.max_acceleration {
                if !(v.is_finite() && v > 0.0) {
                    return Err(bad(
                        "max_acceleration",
                        format!("must be a finite number > 0, got {}", crate::limits::show(v)),
                    ));
                }
            }
            if let Some(t) = joint.max_torque {
                if !(t.is_finite() && t > 0.0) {
                    return Err(bad(
                        "max_torque",
                        format!("must be a finite number > 0, got {}", crate::limits::show(t)),
                    ));
                }
            }
        }
        if !finite(&joint_from_tcp) {
            return Err(Error::InvalidTool {
                field: "xyz",
                problem: "the TCP placement must be finite".into(),
            });
        }
        ranges::check(&joints, &bodies, &joint_from_tcp, &gravity)?;
        let link_frames = (0..joints.len())
            .map(|i| {
                let link = &joints[i].joint_from_link;
                if *link == Transform::identity() {
                    LinkFrame::Joint
                } else if joints
                    .get(i + 1)
                    .is_some_and(|next| next.parent_from_joint == *link)
                {
                    LinkFrame::NextJoint
                } else if i + 1 == joints.len() && *link == joint_from_tcp {
                    LinkFrame::Tcp
                } else {
                    LinkFrame::Compose
                }
            })
            .collect();
        let parent_rotations = joints
            .iter()
            .map(|joint| FixedRotation::of(&joint.parent_from_joint))
            .collect();
        let tcp_rotation = FixedRotation::of(&joint_from_tcp);
        let split_inertias = bodies.iter().map(|b| SplitInertia::of(&b.inertia)).collect();
        let n_joints = joints.len();
        Ok(Model {
            name: name.into(),
            joints,
            bodies,
            joint_from_tcp,
            gravity,
            description: None,
            notes: Vec::new(),
            link_frames,
            parent_rotations,
            tcp_rotation,
            split_inertias,
            link_radii: vec![None; n_joints],
            home: None,
            chain: Vec::new(),
            chain_root: None,
        })
    }

    /// Sets the capsule radius of every link (one a joint, m) used by the wall clearance
    /// check ([`crate::task::clearance`]); `field` names the values in errors.
    ///
    /// # Errors
    /// [`Error::Dimension`] for the wrong count, [`Error::InvalidModel`] for a radius that is
    /// not a finite number >= 0.
    pub fn with_link_radii(mut self, radii: &[f64], field: &str) -> Result<Model> {
        self.check_dimension(field, radii)?;
        let largest = crate::limits::MAX_LINK_RADIUS_M;
        if let Some(bad) = radii
            .iter()
            .find(|r| !(r.is_finite() && (0.0..=largest).contains(*r)))
        {
            return Err(Error::InvalidModel {
                field: "link_radii",
                problem: format!(
                    "({field}) must be finite numbers from 0 to {largest} m, one a joint, got {}",
                    crate::limits::show(*bad)
                ),
            });
        }
        self.link_radii = radii.iter().map(|&r| Some(r)).collect();
        Ok(self)
    }

    /// Sets every joint's acceleration limit (one a joint, rad/s^2 or m/s^2), replacing the
    /// robot file's; `field` names the values in errors.
    ///
    /// # Errors
    /// [`Error::Dimension`] for the wrong count, [`Error::InvalidModel`] for a limit that is
    /// not a finite number > 0 and at most [`crate::limits::MAX_JOINT_ACCELERATION`].
    pub fn with_acceleration_limits(mut self, limits: &[f64], field: &str) -> Result<Model> {
        self.check_dimension(field, limits)?;
        let largest = crate::limits::MAX_JOINT_ACCELERATION;
        if let Some((k, bad)) = limits
            .iter()
            .enumerate()
            .find(|(_, a)| !(a.is_finite() && **a > 0.0 && **a <= largest))
        {
            return Err(Error::InvalidModel {
                field: "max_acceleration",
                problem: format!(
                    "({field}[{k}]) must be a finite number > 0 and at most {} rad/s^2 (m/s^2 for a \
                     prismatic joint), got {}",
                    crate::limits::show(largest),
                    crate::limits::show(*bad)
                ),
            });
        }
        for (joint, &limit) in self.joints.iter_mut().zip(limits) {
            joint.max_acceleration = Some(limit);
        }
        Ok(self)
    }

    /// Capsule radius of each link given by the robot file or scenario, m (`None`: the
    /// clearance check's default).
    pub fn link_radii(&self) -> &[Option<f64>] {
        &self.link_radii
    }

    /// Gives the model a home posture (one value a joint, rad or m, inside the limits),
    /// returned by [`Model::home`].
    ///
    /// # Errors
    /// [`Error::Dimension`] for the wrong number of values, [`Error::InvalidJoint`] naming
    /// the joint whose value is not finite or lies outside its limits.
    pub fn with_home(mut self, home: Vec<f64>) -> Result<Model> {
        self.check_dimension("home", &home)?;
        for (i, (value, joint)) in home.iter().zip(&self.joints).enumerate() {
            let inside = joint.limits.is_none_or(|[lo, hi]| *value >= lo && *value <= hi);
            if !value.is_finite() || !inside {
                return Err(Error::InvalidJoint {
                    joint: i + 1,
                    field: "home",
                    problem: format!(
                        "must be a finite value inside the joint's limits {:?}, got {}",
                        joint.limits,
                        crate::limits::show(*value)
                    ),
                });
            }
        }
        self.home = Some(home);
        Ok(self)
    }

    /// The arm's default posture, where inverse kinematics starts without a guess: the
    /// `home` given with the model, else the middle of each joint's limits (zero for a joint
    /// without limits).
    pub fn home(&self) -> Vec<f64> {
        match &self.home {
            Some(home) => home.clone(),
            None => self.mid_range(),
        }
    }

    /// The home posture given with the model (robot file `home`), if one was.
    pub fn given_home(&self) -> Option<&[f64]> {
        self.home.as_deref()
    }

    /// The middle of each joint's limits, zero for a joint without limits.
    pub fn mid_range(&self) -> Vec<f64> {
        self.joints
            .iter()
            .map(|j| j.limits.map_or(0.0, |[lo, hi]| 0.5 * (lo + hi)))
            .collect()
    }

    /// Attaches the DH description this model was compiled from (for display and export).
    pub(crate) fn with_description(mut self, description: dh::DhRobot) -> Model {
        self.description = Some(description);
        self
    }

    /// Attaches notes on what the loader simplified.
    pub(crate) fn with_notes(mut self, notes: Vec<String>) -> Model {
        self.notes = notes;
        self
    }

    /// Attaches the robot file's chain, its root link first.
    pub(crate) fn with_chain(mut self, root: String, chain: Vec<ChainStep>) -> Model {
        self.chain_root = Some(root);
        self.chain = chain;
        self
    }

    /// The robot file's root link and its chain of joints and links to the tip (URDF
    /// models; `None` for DH models).
    pub fn chain(&self) -> Option<(&str, &[ChainStep])> {
        self.chain_root.as_deref().map(|root| (root, &self.chain[..]))
    }

    /// What the loader simplified to build this model (for a URDF: movable joints off the
    /// chain locked at zero), one sentence each; empty for DH models.
    pub fn notes(&self) -> &[String] {
        &self.notes
    }

    /// This model with a tool fixed to its TCP: the new TCP is placed in the current TCP
    /// frame by `tool.xyz` then `tool.rpy` (`Rz(yaw) Ry(pitch) Rx(roll)`), and the tool's
    /// mass joins the last body. The tool's `com` and `inertia` (about its centre of mass)
    /// are in the **tool frame**, the new TCP frame.
    ///
    /// # Errors
    /// [`Error::InvalidTool`] naming the field of a non-finite or impossible value.
    pub fn with_tool(&self, tool: &dh::DhTool) -> Result<Model> {
        let bad = |field: &'static str, problem: String| Error::InvalidTool { field, problem };
        if tool.xyz.iter().any(|x| !x.is_finite()) {
            return Err(bad("xyz", "must be three finite numbers, m".into()));
        }
        if tool.rpy.iter().any(|x| !x.is_finite()) {
            return Err(bad("rpy", "must be three finite numbers, rad".into()));
        }
        let in_tool = Inertial {
            mass: tool.mass,
            com: Vec3::from(tool.com),
            inertia: Inertial::inertia_from_components(tool.inertia),
        };
        in_tool.check().map_err(|(field, problem)| bad(field, problem))?;
        ranges::check_tool(&in_tool, tool.xyz).map_err(|(field, problem)| bad(field, problem))?;
        let joint_from_tcp = self
            .joint_from_tcp
            .compose(&Transform::from_xyz_rpy(tool.xyz, tool.rpy));
        let mut bodies = self.bodies.clone();
        let last = bodies.len() - 1;
        bodies[last] = bodies[last].combined(&in_tool.transformed(&joint_from_tcp));
        let mut model = Model::new(
            self.name.clone(),
            self.joints.clone(),
            bodies,
            joint_from_tcp,
            self.gravity,
        )?
        .with_notes(self.notes.clone());
        model.chain = self.chain.clone();
        model.chain_root = self.chain_root.clone();
        // A DH description without a tool still describes the model with this one.
        if let Some(description) = &self.description {
            if description.tool.is_none() {
                let mut description = description.clone();
                description.tool = Some(tool.clone());
                model = model.with_description(description);
            }
        }
        Ok(model)
    }

    /// The model's name.
    pub fn name(&self) -> &str {
        &self.name
    }
    /// Number of joints (degrees of freedom).
    pub fn dof(&self) -> usize {
        self.joints.len()
    }
    /// The joints, base to tip.
    pub fn joints(&self) -> &[Joint] {
        &self.joints
    }
    /// Body `i`'s inertial in joint frame `i`, tool merged into the last body.
    pub fn bodies(&self) -> &[Inertial] {
        &self.bodies
    }
    /// Placement of the TCP in the last joint frame.
    pub fn joint_from_tcp(&self) -> &Transform {
        &self.joint_from_tcp
    }
    /// The angle between the TCP's z axis (the pen) and the last joint's axis (z of its
    /// frame), rad in `[0, pi]`: 0 for a pen along the flange, `pi / 2` for one sticking out
    /// sideways.
    pub fn pen_tilt(&self) -> f64 {
        let z = self.joint_from_tcp.rotation.column(2);
        z.xy().norm().atan2(z.z)
    }
    /// Gravitational acceleration in the base frame, m/s^2.
    pub fn gravity(&self) -> Vec3 {
        self.gravity
    }
    /// How forward kinematics gets each link frame.
    pub(crate) fn link_frames(&self) -> &[LinkFrame] {
        &self.link_frames
    }
    /// The shape of each joint's `parent_from_joint` rotation.
    pub(crate) fn parent_rotations(&self) -> &[FixedRotation] {
        &self.parent_rotations
    }
    /// The shape of the `joint_from_tcp` rotation.
    pub(crate) fn tcp_rotation(&self) -> FixedRotation {
        self.tcp_rotation
    }
    /// The body inertias, split for rotating.
    pub(crate) fn split_inertias(&self) -> &[SplitInertia] {
        &self.split_inertias
    }
    /// The DH description the model came from, if any.
    pub fn description(&self) -> Option<&dh::DhRobot> {
        self.description.as_ref()
    }
    /// Total mass of the arm (tool included), kg.
    pub fn total_mass(&self) -> f64 {
        self.bodies.iter().map(|b| b.mass).sum()
    }
    /// Rated torques, one a joint (`None` where unknown).
    pub fn rated_torques(&self) -> Vec<Option<f64>> {
        self.joints.iter().map(|j| j.max_torque).collect()
    }

    /// Checks that `values` has one entry a joint.
    ///
    /// # Errors
    /// [`Error::Dimension`] naming `what`.
    pub fn check_dimension(&self, what: &str, values: &[f64]) -> Result<()> {
        if values.len() != self.dof() {
            return Err(Error::Dimension {
                what: what.into(),
                expected: self.dof(),
                found: values.len(),
            });
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Mat3;

    #[test]
    fn split_inertias_rebuild_the_inertia_to_round_off() {
        // Nearly equal principal moments (the Panda's link 3 from its URDF, in its link
        // frame) and a general full matrix.
        let cases = [
            Inertial::inertia_from_components([0.037242, 0.036155, 0.01083, -0.004761, -0.011396, -0.012805]),
            Inertial::inertia_from_components([0.041_479, 0.041_501, 0.001_246, 1e-7, -2e-8, 3e-9]),
            Inertial::inertia_from_components([0.3, 0.2, 0.25, 0.01, -0.02, 0.03]),
            Mat3::from_diagonal(&Vec3::new(0.1, 0.1, 0.1)),
        ];
        for inertia in cases {
            let s = SplitInertia::of(&inertia);
            let rebuilt = Mat3::identity() * s.iso + s.a * s.a.transpose() + s.b * s.b.transpose();
            let error = (rebuilt - inertia).abs().max();
            assert!(
                error <= 4.0 * f64::EPSILON * inertia.abs().max(),
                "{error:e} for {inertia}"
            );
        }
    }
}
