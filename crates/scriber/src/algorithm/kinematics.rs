use crate::math::{Mat3, Vec3};
use crate::model::{Data, FixedRotation, JointKind, LinkFrame, Model};
use crate::spatial::Transform;

/// Forward kinematics: the pose of every joint frame, every link frame and the TCP in the
/// base frame, for joint positions `q` (rad or m).
///
/// `base_from_joint[i] = base_from_joint[i-1] * parent_from_joint[i] * Rz(q_i)` (or
/// `Tz(q_i)` for a prismatic joint), `base_from_link[i] = base_from_joint[i] *
/// joint_from_link[i]`, `base_from_tcp = base_from_joint[n-1] * joint_from_tcp`.
///
/// Fills `data.base_from_joint`, `data.base_from_link`, `data.base_from_tcp` and returns the
/// TCP pose.
///
/// # Panics
/// If `q.len() != model.dof()`.
pub fn forward_kinematics<'a>(model: &Model, data: &'a mut Data, q: &[f64]) -> &'a Transform {
    placements::<true, false>(model, data, q);
    &data.base_from_tcp
}

/// Joint frames and TCP only (what the Jacobian and the dynamics need), leaving
/// `base_from_link` untouched.
pub(crate) fn joint_placements(model: &Model, data: &mut Data, q: &[f64]) {
    placements::<false, false>(model, data, q);
}

/// [`joint_placements`], and the local `parent_from_joint` at `q` (for the RNEA).
pub(crate) fn joint_placements_and_locals(model: &Model, data: &mut Data, q: &[f64]) {
    placements::<false, true>(model, data, q);
}

/// The chain, with link frames if `LINKS`, local placements if `LOCALS`.
///
/// Joint frame `i` is computed as `(base_from_joint[i-1] * parent_from_joint[i]) * Rz(q_i)`:
/// the bracket is one composition, and for standard DH it is also link frame `i-1`, so
/// those link frames cost a copy instead of a second composition ([`LinkFrame`]). The
/// sines and cosines are computed a chunk of joints ahead ([`sin_cos_chunk`]).
#[inline(always)]
fn placements<const LINKS: bool, const LOCALS: bool>(model: &Model, data: &mut Data, q: &[f64]) {
    let n = model.dof();
    assert_eq!(q.len(), n, "q must have one value a joint");
    let joints = model.joints();
    let link_frames = model.link_frames();
    let rotations = model.parent_rotations();
    let frames = &mut data.base_from_joint[..n];
    let links = &mut data.base_from_link[..n];
    let locals = &mut data.parent_from_joint[..n];
    let mut sin_cos = [(0.0, 1.0); CHUNK];
    let mut frame = Transform::identity();
    for start in (0..n).step_by(CHUNK) {
        sin_cos_chunk(&mut sin_cos, q, start);
        for (i, &(s, c)) in (start..n).zip(&sin_cos) {
            let joint = &joints[i];
            // For the first joint `frame` is the identity, which this multiplies exactly.
            let placed = then_fixed(&frame, &joint.parent_from_joint, rotations[i]);
            if LINKS && i > 0 && link_frames[i - 1] == LinkFrame::NextJoint {
                links[i - 1] = placed;
            }
            frame = match joint.kind {
                JointKind::Revolute => placed.then_rot_z_sin_cos(s, c),
                JointKind::Prismatic => placed.then_translate_z(q[i]),
            };
            if LOCALS {
                locals[i] = match joint.kind {
                    JointKind::Revolute => joint.parent_from_joint.then_rot_z_sin_cos(s, c),
                    JointKind::Prismatic => joint.parent_from_joint.then_translate_z(q[i]),
                };
            }
            frames[i] = frame;
            if LINKS {
                match link_frames[i] {
                    LinkFrame::Joint => links[i] = frame,
                    LinkFrame::Compose => links[i] = frame.compose(&joint.joint_from_link),
                    LinkFrame::NextJoint | LinkFrame::Tcp => {}
                }
            }
        }
    }
    data.base_from_tcp = then_fixed(&frame, model.joint_from_tcp(), model.tcp_rotation());
    if LINKS && link_frames[n - 1] == LinkFrame::Tcp {
        links[n - 1] = data.base_from_tcp;
    }
}

/// Joints a chunk of sines and cosines covers (see [`sin_cos_chunk`]).
const CHUNK: usize = 8;

/// `chunk[k] = (sin q[i + k], cos q[i + k])` for the joints from `i` on, up to [`CHUNK`].
///
/// The kernels compute these a chunk ahead of the chain of frames: they do not depend on
/// it, so computing them together lets the CPU overlap them (and pack them in pairs)
/// instead of stalling the chain.
#[inline(always)]
fn sin_cos_chunk(chunk: &mut [(f64, f64); CHUNK], q: &[f64], i: usize) {
    let pairs = (q.len() - i).min(CHUNK).div_ceil(2);
    for (k, pair) in chunk.chunks_exact_mut(2).take(pairs).enumerate() {
        let at = |l: usize| q.get(i + 2 * k + l).copied().unwrap_or(0.0);
        pair.copy_from_slice(&Transform::sin_cos_2([at(0), at(1)]));
    }
}

/// `frame * fixed`, skipping the exact zeros and ones of `fixed`'s rotation (its `shape`).
/// Bit for bit what [`Transform::compose`] gives, up to the sign of zeros.
#[inline(always)]
fn then_fixed(frame: &Transform, fixed: &Transform, shape: FixedRotation) -> Transform {
    let [x, y, z] = frame.rotation.data.0;
    let (x, y, z) = (Vec3::from(x), Vec3::from(y), Vec3::from(z));
    let r = &fixed.rotation;
    let rotation = match shape {
        FixedRotation::Identity => frame.rotation,
        FixedRotation::AboutX => {
            let (c, s) = (r[(1, 1)], r[(2, 1)]);
            Mat3::from_columns(&[x, y * c + z * s, z * c - y * s])
        }
        FixedRotation::AboutZ => {
            let (c, s) = (r[(0, 0)], r[(1, 0)]);
            Mat3::from_columns(&[x * c + y * s, y * c - x * s, z])
        }
        FixedRotation::General => return frame.compose(fixed),
    };
    Transform {
        rotation,
        translation: frame.transform_point(&fixed.translation),
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::model::Joint;
    use crate::spatial::Inertial;

    /// A chain with no DH structure: general placements, a prismatic joint, general link
    /// frames and inertias, a tool. Exercises the paths DH models do not take.
    pub(crate) fn general_model() -> Model {
        let joint = |kind, xyz, rpy, link_xyz, link_rpy| Joint {
            name: "j".into(),
            kind,
            parent_from_joint: Transform::from_xyz_rpy(xyz, rpy),
            joint_from_link: Transform::from_xyz_rpy(link_xyz, link_rpy),
            limits: None,
            max_velocity: None,
            max_acceleration: None,
            max_torque: None,
        };
        let joints = vec![
            joint(
                JointKind::Revolute,
                [0.1, 0.0, 0.3],
                [0.2, -0.1, 0.4],
                [0.0; 3],
                [0.0; 3],
            ),
            joint(
                JointKind::Prismatic,
                [0.0, 0.2, 0.1],
                [-0.5, 0.3, 0.0],
                [0.1, 0.0, 0.0],
                [0.3, 0.0, 0.2],
            ),
            joint(
                JointKind::Revolute,
                [0.3, -0.1, 0.0],
                [0.0, 0.0, 0.7],
                [0.0; 3],
                [0.0; 3],
            ),
            joint(
                JointKind::Revolute,
                [0.0, 0.0, 0.2],
                [1.1, 0.0, 0.0],
                [0.0, 0.05, 0.0],
                [0.0, -0.4, 0.0],
            ),
        ];
        let body = |k: f64| {
            // Principal moments 0.02, 0.03, 0.04 kg m^2 about tilted axes.
            let r = Transform::from_xyz_rpy([0.0; 3], [0.3 * k, 0.5, -0.2 * k]).rotation;
            let principal = Mat3::from_diagonal(&Vec3::new(0.02, 0.03, 0.04));
            Inertial {
                mass: 1.0 + k,
                com: Vec3::new(0.05 * k, -0.02, 0.1),
                inertia: r * principal * r.transpose(),
            }
        };
        let bodies = (0..4).map(|k| body(k as f64)).collect();
        let tcp = Transform::from_xyz_rpy([0.0, 0.1, 0.05], [0.1, 0.2, 0.3]);
        Model::new("general", joints, bodies, tcp, Vec3::new(0.3, -0.2, -9.8)).unwrap()
    }

    #[test]
    fn kinematics_match_plain_composition() {
        let model = general_model();
        let mut data = Data::new(&model);
        let q = [0.4, 0.15, -1.3, 2.2];
        let tcp = *forward_kinematics(&model, &mut data, &q);
        let mut frame = Transform::identity();
        for (i, joint) in model.joints().iter().enumerate() {
            let motion = match joint.kind {
                JointKind::Revolute => Transform::rot_z(q[i]),
                JointKind::Prismatic => Transform::translation(0.0, 0.0, q[i]),
            };
            frame = frame.compose(&joint.parent_from_joint).compose(&motion);
            let link = frame.compose(&joint.joint_from_link);
            for (got, want) in [
                (&data.base_from_joint[i], &frame),
                (&data.base_from_link[i], &link),
            ] {
                assert!((got.rotation - want.rotation).norm() < 1e-14, "rotation {i}");
                assert!((got.translation - want.translation).norm() < 1e-14, "origin {i}");
            }
        }
        let want = frame.compose(model.joint_from_tcp());
        assert!((tcp.rotation - want.rotation).norm() < 1e-14);
        assert!((tcp.translation - want.translation).norm() < 1e-14);
    }
}
