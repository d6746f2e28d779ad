//! Are two models the same robot? ([`compare`], behind `scriber robot compare A B`.)
//!
//! A DH table and a URDF of the same arm rarely agree frame for frame: the URDF's base may be
//! turned half a turn about z, its flange frame may be rotated, a joint's zero may sit
//! elsewhere, an axis may point the other way, lengths may be in millimetres. The comparison
//! separates what is only a different choice of frames from what is a different robot:
//!
//! 1. **Raw difference**: the largest distance between the two TCPs and the largest angle
//!    between their orientations, over random joint positions inside both models' limits.
//! 2. **Alignment**: the fixed base transform `T_base` (B's base in A's base frame) and tool
//!    transform `T_tool` (A's TCP in B's TCP frame) that best satisfy
//!    `T_base FK_B(q) T_tool = FK_A(q)`, and the residual after them. A residual at
//!    round-off means the two chains are the same up to where their base and TCP frames sit.
//!    The fit is a closed-form guess (rotations from the relative motions between samples,
//!    in which the tool cancels; translations by linear least squares) refined by
//!    Levenberg-Marquardt on SE(3) x SE(3); it minimises the sum over samples of the squared
//!    position error (m) plus the squared orientation error (rad), one radian weighing as
//!    one metre.
//! 3. **Hints**: the same fit with one more unknown each: a constant offset on joint `i`
//!    (`q_B,i = q_i + offset`), a flipped axis on joint `i` (`q_B,i = offset - q_i`) and a
//!    uniform length scale of B (`p_B -> s p_B`, which a mm-vs-m mix-up makes 1000 or
//!    0.001). A hint is reported when its fit leaves less than a quarter of the aligned
//!    residual.
//! 4. **Inertials**: total and per-body mass, and each body's centre of mass and rotational
//!    inertia about it, in A's base frame at `q = 0` (B's mapped through `T_base`): body
//!    frames differ between descriptions, so their own numbers cannot be compared directly.
//!
//! 5. **Limits and ratings** of each joint side by side (position range, velocity limit,
//!    rated effort), which decide what a drawing may ask of the motors.
//!
//! Joint positions are sampled uniformly in the intersection of both models' limits
//! (`[-pi, pi]` rad for a revolute joint without limits, `[-0.2, 0.2]` m for a prismatic
//! one), from a seeded generator so that a run can be repeated.

use crate::algorithm::forward_kinematics;
use crate::error::{Error, Result};
use crate::model::{Data, JointKind, Model};
use crate::spatial::{Inertial, Transform};
use rand_core::RngCore;
use rand_xoshiro::SplitMix64;

mod fit;
mod report;

use fit::{difference, Fitter, Variant};
pub use report::{
    Alignment, BodyDifference, CompareOptions, Comparison, Hint, HintKind, InertialComparison, JointRatings,
    Placement, PoseDifference,
};

/// Compares model `a` with model `b` (see the [module docs](self)).
///
/// # Errors
/// [`Error::InvalidModel`] if the models have different numbers of joints, a joint of
/// different kinds, or fewer than 2 samples are asked for; [`Error::InvalidJoint`] if a
/// joint's limits in A and B do not overlap.
pub fn compare(a: &Model, b: &Model, options: &CompareOptions) -> Result<Comparison> {
    let n = a.dof();
    if b.dof() != n {
        return Err(Error::InvalidModel {
            field: "joints",
            problem: format!(
                "differ in number: `{}` has {n}, `{}` has {}; compare needs models with the same number of joints",
                a.name(),
                b.name(),
                b.dof()
            ),
        });
    }
    if options.samples < 2 {
        return Err(Error::InvalidModel {
            field: "samples",
            problem: format!("must be at least 2, got {}", options.samples),
        });
    }
    let ranges = sampled_ranges(a, b)?;
    let qs = sample_joints(&ranges, options.samples, options.seed);
    let mut data_a = Data::new(a);
    let targets: Vec<Transform> = qs
        .iter()
        .map(|q| *forward_kinematics(a, &mut data_a, q))
        .collect();
    let fitter = Fitter {
        model: b,
        qs: &qs,
        targets: &targets,
    };
    let plain = fitter.poses(&Variant::Plain, 0.0);
    let identity = Transform::identity();
    let raw = difference(&qs, &targets, &plain, &identity, &identity);
    let aligned = fitter.fit(&Variant::Plain, None);
    let hints = fitter.hints(&aligned);
    let inertials = compare_inertials(a, b, &aligned.base);
    let joint_ratings = a
        .joints()
        .iter()
        .zip(b.joints())
        .enumerate()
        .map(|(i, (ja, jb))| JointRatings {
            joint: i + 1,
            limits_a: ja.limits,
            limits_b: jb.limits,
            max_velocity_a: ja.max_velocity,
            max_velocity_b: jb.max_velocity,
            max_effort_a: ja.max_torque,
            max_effort_b: jb.max_torque,
        })
        .collect();
    Ok(Comparison {
        a: a.name().to_string(),
        b: b.name().to_string(),
        joints: n,
        samples: options.samples,
        seed: options.seed,
        sampled_ranges: ranges,
        raw,
        alignment: Alignment {
            base: Placement::of(&aligned.base),
            tool: Placement::of(&aligned.tool),
            residual: aligned.residual,
        },
        hints,
        inertials,
        joint_ratings,
    })
}

/// `samples` joint vectors drawn uniformly within `ranges` (one `[low, high]` a joint),
/// reproducibly from `seed`.
fn sample_joints(ranges: &[[f64; 2]], samples: usize, seed: u64) -> Vec<Vec<f64>> {
    let mut rng = <SplitMix64 as rand_core::SeedableRng>::seed_from_u64(seed);
    (0..samples)
        .map(|_| {
            ranges
                .iter()
                .map(|[lo, hi]| lo + (hi - lo) * unit(&mut rng))
                .collect()
        })
        .collect()
}

/// The intersection of both models' limits, joint by joint.
fn sampled_ranges(a: &Model, b: &Model) -> Result<Vec<[f64; 2]>> {
    a.joints()
        .iter()
        .zip(b.joints())
        .enumerate()
        .map(|(i, (ja, jb))| {
            if ja.kind != jb.kind {
                return Err(Error::InvalidModel {
                    field: "joints",
                    problem: format!(
                        "differ in kind: joint {} is {:?} in `{}` but {:?} in `{}`",
                        i + 1,
                        ja.kind,
                        a.name(),
                        jb.kind,
                        b.name()
                    ),
                });
            }
            let default = match ja.kind {
                JointKind::Revolute => [-std::f64::consts::PI, std::f64::consts::PI],
                JointKind::Prismatic => [-0.2, 0.2],
            };
            let [lo_a, hi_a] = ja.limits.unwrap_or(default);
            let [lo_b, hi_b] = jb.limits.unwrap_or(default);
            let (lo, hi) = (lo_a.max(lo_b), hi_a.min(hi_b));
            if lo > hi {
                return Err(Error::InvalidJoint {
                    joint: i + 1,
                    field: "limits",
                    problem: format!(
                        "do not overlap: [{lo_a}, {hi_a}] in `{}`, [{lo_b}, {hi_b}] in `{}`",
                        a.name(),
                        b.name()
                    ),
                });
            }
            Ok([lo, hi])
        })
        .collect()
}

/// Uniform in `[0, 1)` with 53 random bits, the same numbers for a seed on every platform
/// and every version of scriber, which a comparison that users repeat needs.
fn unit(rng: &mut SplitMix64) -> f64 {
    (rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
}

/// Masses, centres of mass and inertias at `q = 0` in A's base frame.
fn compare_inertials(a: &Model, b: &Model, base: &Transform) -> InertialComparison {
    let world = |model: &Model, base: &Transform| -> Vec<Inertial> {
        let mut data = Data::new(model);
        forward_kinematics(model, &mut data, &vec![0.0; model.dof()]);
        model
            .bodies()
            .iter()
            .zip(&data.base_from_joint)
            .map(|(body, frame)| body.transformed(&base.compose(frame)))
            .collect()
    };
    let bodies_a = world(a, &Transform::identity());
    let bodies_b = world(b, base);
    let bodies = bodies_a
        .iter()
        .zip(&bodies_b)
        .enumerate()
        .map(|(i, (ia, ib))| {
            let difference = (ia.inertia - ib.inertia).symmetric_eigenvalues();
            BodyDifference {
                body: i + 1,
                mass_a_kg: ia.mass,
                mass_b_kg: ib.mass,
                com_a_m: ia.com.into(),
                com_b_m: ib.com.into(),
                com_distance_m: (ia.com - ib.com).norm(),
                inertia_a_kg_m2: ia.inertia_components(),
                inertia_b_kg_m2: ib.inertia_components(),
                inertia_difference_kg_m2: difference.amax(),
            }
        })
        .collect();
    InertialComparison {
        total_mass_a_kg: a.total_mass(),
        total_mass_b_kg: b.total_mass(),
        gravity_a: a.gravity().into(),
        gravity_b: (base.rotation * b.gravity()).into(),
        bodies,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::catalog;
    use crate::math::{Mat3, Vec3};
    use crate::model::Joint;
    use crate::spatial::rotation::{rotation_exp, rotation_log};

    fn options() -> CompareOptions {
        CompareOptions { samples: 40, seed: 7 }
    }

    /// `model` with new joints, bodies or TCP (the rest kept).
    fn rebuilt(
        model: &Model,
        edit: impl FnOnce(&mut Vec<Joint>, &mut Vec<Inertial>, &mut Transform),
    ) -> Model {
        let (mut joints, mut bodies, mut tcp) = (
            model.joints().to_vec(),
            model.bodies().to_vec(),
            *model.joint_from_tcp(),
        );
        edit(&mut joints, &mut bodies, &mut tcp);
        Model::new("edited", joints, bodies, tcp, model.gravity()).unwrap()
    }

    fn close(a: &Transform, b: &Transform, tolerance: f64) -> bool {
        (a.rotation - b.rotation).norm() < tolerance && (a.translation - b.translation).norm() < tolerance
    }

    fn transform_of(p: &Placement) -> Transform {
        Transform::from_xyz_rpy(p.xyz, p.rpy)
    }

    /// Samples fill their ranges: every value within its joint's `[low, high]`, the smallest
    /// and largest of 2000 within 1% of the range's ends, the mean within 3% of its middle
    /// (a uniform draw's mean has a standard error of 0.0065 of the range at 2000); the same
    /// seed gives the same samples.
    #[test]
    fn joint_samples_fill_their_ranges_uniformly() {
        let ranges = [[-1.0, 2.0], [0.5, 0.6], [-3.0, -2.0]];
        let qs = sample_joints(&ranges, 2000, 11);
        assert_eq!(qs, sample_joints(&ranges, 2000, 11));
        for (j, [lo, hi]) in ranges.iter().enumerate() {
            let column: Vec<f64> = qs.iter().map(|q| q[j]).collect();
            let (min, max) = column
                .iter()
                .fold((f64::MAX, f64::MIN), |(a, b), &x| (a.min(x), b.max(x)));
            let mean = column.iter().sum::<f64>() / column.len() as f64;
            let span = hi - lo;
            assert!(
                min >= *lo && max <= *hi,
                "joint {j}: [{min}, {max}] outside [{lo}, {hi}]"
            );
            assert!(
                min - lo < 0.01 * span && hi - max < 0.01 * span,
                "joint {j}: [{min}, {max}]"
            );
            assert!(
                (mean - 0.5 * (lo + hi)).abs() < 0.03 * span,
                "joint {j}: mean {mean}"
            );
        }
    }

    /// The sampled ranges: the intersection of both models' limits; a half turn either way
    /// for a revolute joint with none, 0.2 m for a prismatic one; limits that only touch are
    /// one value, limits apart an error naming the 1-based joint.
    #[test]
    fn sampled_ranges_intersect_limits_and_name_the_joint_apart() {
        let a = catalog::load("ur5e").unwrap();
        let with = |limits: [Option<[f64; 2]>; 2]| {
            rebuilt(&a, |joints, _, _| {
                joints[0].limits = limits[0];
                joints[1].limits = limits[1];
            })
        };
        let b = with([None, Some([-1.0, 0.5])]);
        let c = with([Some([-2.0, 0.0]), Some([0.5, 3.0])]);
        let ranges = sampled_ranges(&b, &c).unwrap();
        assert_eq!(ranges[0], [-2.0, 0.0]);
        assert_eq!(ranges[1], [0.5, 0.5], "limits that touch");
        let none = with([None, None]);
        assert_eq!(
            sampled_ranges(&none, &none).unwrap()[0],
            [-std::f64::consts::PI, std::f64::consts::PI]
        );
        let slider = rebuilt(&a, |joints, _, _| {
            joints[2].kind = crate::model::JointKind::Prismatic;
            joints[2].limits = None;
        });
        assert_eq!(sampled_ranges(&slider, &slider).unwrap()[2], [-0.2, 0.2]);
        let apart = with([None, Some([0.6, 3.0])]);
        match sampled_ranges(&b, &apart) {
            Err(Error::InvalidJoint { joint, .. }) => assert_eq!(joint, 2),
            other => panic!("{other:?}"),
        }
    }

    /// Fewer than two samples are refused, two are enough; the ratings are listed by
    /// 1-based joint.
    #[test]
    fn two_samples_are_enough_and_ratings_name_their_joints() {
        let a = catalog::load("ur5e").unwrap();
        for samples in [0, 1] {
            assert!(
                compare(&a, &a, &CompareOptions { samples, seed: 1 }).is_err(),
                "{samples}"
            );
        }
        let comparison = compare(&a, &a, &CompareOptions { samples: 2, seed: 1 }).unwrap();
        let joints: Vec<usize> = comparison.joint_ratings.iter().map(|r| r.joint).collect();
        assert_eq!(joints, [1, 2, 3, 4, 5, 6]);
    }

    #[test]
    fn log_inverts_exp_up_to_a_half_turn() {
        let axis = Vec3::new(0.3, -0.5, 0.8).normalize();
        for angle in [0.0, 1e-9, 0.4, 2.0, 2.7, 3.1, std::f64::consts::PI - 1e-7] {
            let w = axis * angle;
            let back = rotation_log(&rotation_exp(&w));
            assert!((back - w).norm() < 1e-9, "angle {angle}: {back} vs {w}");
        }
        // A half turn: the axis up to its sign, the angle pi.
        let back = rotation_log(&rotation_exp(&(axis * std::f64::consts::PI)));
        assert!((back.norm() - std::f64::consts::PI).abs() < 1e-12);
        assert!((back.normalize().dot(&axis).abs() - 1.0).abs() < 1e-12);
    }

    #[test]
    fn a_model_equals_itself() {
        let ur3 = catalog::load("ur3").unwrap();
        let c = compare(&ur3, &ur3, &options()).unwrap();
        assert_eq!(c.raw.max_position_m, 0.0);
        assert_eq!(c.raw.max_orientation_rad, 0.0);
        assert!(c.alignment.residual.max_position_m < 1e-12);
        assert!(close(
            &transform_of(&c.alignment.base),
            &Transform::identity(),
            1e-12
        ));
        assert!(close(
            &transform_of(&c.alignment.tool),
            &Transform::identity(),
            1e-12
        ));
        assert!(c.hints.is_empty());
        assert_eq!(c.inertials.total_mass_a_kg, c.inertials.total_mass_b_kg);
        for body in &c.inertials.bodies {
            assert!(body.com_distance_m < 1e-15 && body.inertia_difference_kg_m2 < 1e-15);
        }
    }

    #[test]
    fn alignment_recovers_a_moved_base_and_tool() {
        let ur3 = catalog::load("ur3").unwrap();
        // B = X FK_A(q) Y, so FK_A = X^-1 FK_B Y^-1.
        let x = Transform::from_xyz_rpy([0.3, -0.1, 0.05], [0.2, -2.5, 3.0]);
        let y = Transform::from_xyz_rpy([0.0, 0.02, 0.11], [1.0, 0.4, -0.3]);
        let moved = rebuilt(&ur3, |joints, _, tcp| {
            joints[0].parent_from_joint = x.compose(&joints[0].parent_from_joint);
            *tcp = tcp.compose(&y);
        });
        let c = compare(&ur3, &moved, &options()).unwrap();
        assert!(c.raw.max_position_m > 0.1, "the raw difference is large");
        assert!(
            c.alignment.residual.max_position_m < 1e-10,
            "{:?}",
            c.alignment.residual
        );
        assert!(c.alignment.residual.max_orientation_rad < 1e-10);
        assert!(close(&transform_of(&c.alignment.base), &x.inverse(), 1e-9));
        assert!(close(&transform_of(&c.alignment.tool), &y.inverse(), 1e-9));
        assert!(c.hints.is_empty(), "{:?}", c.hints);
    }

    /// B is A with its base moved by `X` (and gravity turned with it): mapped through the
    /// fitted `T_base = X^-1`, every body's mass, centre of mass and inertia and the gravity
    /// are A's. The base is not the identity, so composing `T_base` after a body's frame
    /// instead of before it moves the centres (by the base's 0.3 m offset and turn).
    #[test]
    fn inertials_of_a_moved_base_map_onto_the_original() {
        let ur3 = catalog::load("ur3").unwrap();
        let x = Transform::from_xyz_rpy([0.3, -0.1, 0.05], [0.2, -2.5, 3.0]);
        let (joints, bodies, tcp) = (
            ur3.joints().to_vec(),
            ur3.bodies().to_vec(),
            *ur3.joint_from_tcp(),
        );
        let mut joints = joints;
        joints[0].parent_from_joint = x.compose(&joints[0].parent_from_joint);
        let gravity = x.rotation * ur3.gravity();
        let moved = Model::new("moved", joints, bodies, tcp, gravity).unwrap();
        let c = compare(&ur3, &moved, &options()).unwrap();
        assert!(close(&transform_of(&c.alignment.base), &x.inverse(), 1e-9));
        let i = &c.inertials;
        // The fitted base is X^-1 to 1e-9 (the fit's tolerance), lengths under a metre.
        for body in &i.bodies {
            assert_eq!(body.mass_a_kg, body.mass_b_kg);
            assert!(
                body.com_distance_m < 1e-8,
                "body {}: {}",
                body.body,
                body.com_distance_m
            );
            assert!(
                body.inertia_difference_kg_m2 < 1e-8,
                "body {}: {}",
                body.body,
                body.inertia_difference_kg_m2
            );
        }
        // A's own numbers are the bodies at q = 0 in A's base, recomputed here.
        let mut data = Data::new(&ur3);
        forward_kinematics(&ur3, &mut data, &[0.0; 6]);
        for (k, body) in i.bodies.iter().enumerate() {
            let com = data.base_from_joint[k].transform_point(&ur3.bodies()[k].com);
            assert!((Vec3::from(body.com_a_m) - com).norm() < 1e-15, "body {}", k + 1);
        }
        for (a, b) in i.gravity_a.iter().zip(&i.gravity_b) {
            assert!((a - b).abs() < 1e-8, "{:?} vs {:?}", i.gravity_a, i.gravity_b);
        }
    }

    #[test]
    fn a_joint_offset_is_found() {
        let ur3 = catalog::load("ur3").unwrap();
        let offset = 0.3;
        // B's joint 3 frame turned by -offset: q_B = q_A + offset gives A's pose.
        let shifted = rebuilt(&ur3, |joints, _, _| {
            let p = &mut joints[2].parent_from_joint;
            *p = p.compose(&Transform::rot_z(-offset));
        });
        let c = compare(&ur3, &shifted, &options()).unwrap();
        assert!(c.alignment.residual.max_position_m > 1e-3);
        // The best explanation comes first.
        let hint = &c.hints[0];
        assert_eq!(
            (hint.kind, hint.joint),
            (HintKind::JointOffset, Some(3)),
            "{:?}",
            c.hints
        );
        assert!((hint.value - offset).abs() < 1e-9, "{}", hint.value);
        assert!(hint.residual.max_position_m < 1e-10);
    }

    #[test]
    fn a_flipped_axis_is_found() {
        let ur3 = catalog::load("ur3").unwrap();
        // Rx(pi) Rz(q) Rx(pi) = Rz(-q): B's joint 4 turns the other way.
        let flip = Transform::rot_x(std::f64::consts::PI);
        let flipped = rebuilt(&ur3, |joints, _, _| {
            joints[3].parent_from_joint = joints[3].parent_from_joint.compose(&flip);
            joints[4].parent_from_joint = flip.compose(&joints[4].parent_from_joint);
        });
        let c = compare(&ur3, &flipped, &options()).unwrap();
        assert!(c.alignment.residual.max_position_m > 1e-3);
        let hint = &c.hints[0];
        assert_eq!(
            (hint.kind, hint.joint),
            (HintKind::FlippedAxis, Some(4)),
            "{:?}",
            c.hints
        );
        assert!(hint.value.abs() < 1e-9, "{}", hint.value);
        assert!(hint.residual.max_position_m < 1e-10);
    }

    #[test]
    fn millimetres_are_found() {
        let ur3 = catalog::load("ur3").unwrap();
        let in_mm = rebuilt(&ur3, |joints, bodies, tcp| {
            for joint in joints.iter_mut() {
                joint.parent_from_joint.translation *= 1000.0;
                joint.joint_from_link.translation *= 1000.0;
            }
            for body in bodies.iter_mut() {
                body.com *= 1000.0;
            }
            tcp.translation *= 1000.0;
        });
        let c = compare(&ur3, &in_mm, &options()).unwrap();
        let hint = &c.hints[0];
        assert_eq!(hint.kind, HintKind::LengthScale, "{:?}", c.hints);
        assert!((hint.value - 1e-3).abs() < 1e-12, "{}", hint.value);
        assert!(hint.message.contains("millimetres"), "{}", hint.message);
        assert!(hint.residual.max_position_m < 1e-10);
    }

    #[test]
    fn mass_differences_are_exact() {
        let ur3 = catalog::load("ur3").unwrap();
        let heavier = rebuilt(&ur3, |_, bodies, _| {
            bodies[1].mass += 0.5;
            bodies[1].inertia += Mat3::from_diagonal(&Vec3::new(0.0, 0.0, 0.002));
        });
        let c = compare(&ur3, &heavier, &options()).unwrap();
        let i = &c.inertials;
        assert_eq!(
            i.total_mass_b_kg - i.total_mass_a_kg,
            heavier.total_mass() - ur3.total_mass()
        );
        for body in &i.bodies {
            let extra_mass = if body.body == 2 { 0.5 } else { 0.0 };
            assert_eq!(body.mass_b_kg - body.mass_a_kg, extra_mass);
            assert!(body.com_distance_m < 1e-15);
            // The added 0.002 kg m^2 about body 2's z, whatever axis that is at q = 0.
            let extra_inertia = if body.body == 2 { 0.002 } else { 0.0 };
            assert!((body.inertia_difference_kg_m2 - extra_inertia).abs() < 1e-15);
        }
        assert!(c.alignment.residual.max_position_m < 1e-12 && c.hints.is_empty());
    }

    #[test]
    fn different_joint_counts_are_refused() {
        let ur3 = catalog::load("ur3").unwrap();
        let shorter = Model::new(
            "five",
            ur3.joints()[..5].to_vec(),
            ur3.bodies()[..5].to_vec(),
            Transform::identity(),
            ur3.gravity(),
        )
        .unwrap();
        let message = compare(&ur3, &shorter, &options()).unwrap_err().to_string();
        assert!(
            message.contains("has 6") && message.contains("has 5"),
            "{message}"
        );
    }
}
