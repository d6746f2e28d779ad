//! A cheap, sufficient test that a drawing is out of the arm's reach, run before simulating.
//!
//! **The reach sphere.** Forward kinematics places the TCP at the first joint's origin plus a
//! chain of fixed offsets, each rotated by the joints before it: `p = o_1 + sum R_k t_k`. The
//! norm of a sum is at most the sum of the norms, so no pose puts the TCP farther from `o_1`
//! than `sum |t_k|` (joint-to-joint offsets, then the last joint to the TCP; a prismatic
//! joint adds its largest travel). When the second joint's origin lies on the first
//! (revolute) joint's axis it does not move either, so the sphere is centred there (the
//! shoulder of a UR arm, `d1` above the base) and drops that offset. A point of the drawing
//! farther from the centre than the radius is out of reach by at least the difference; a
//! point inside may still be unreachable (this test only proves the negative).

use super::Wall;
use crate::error::{Error, Result};
use crate::math::Point2;
use crate::math::Vec3;
use crate::model::{JointKind, Model};
use crate::task::drawing::{Path, Segment};

/// The sphere no pose of an arm can put its TCP out of.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReachSphere {
    /// Centre, base frame, m: a joint origin that no joint moves.
    pub center: Vec3,
    /// Radius, m; `None` when a prismatic joint without limits makes it unbounded.
    pub radius: Option<f64>,
}

/// Points per arc when sampling the drawing (lines are checked at their ends, where their
/// distance from any centre is largest).
const POINTS_PER_ARC: usize = 64;

impl ReachSphere {
    /// The reach sphere of `model` (see the module docs).
    pub fn of(model: &Model) -> ReachSphere {
        let joints = model.joints();
        // The first joint's frame only rotates (or slides) along its own z; its origin at
        // q = 0 is the centre, and a slide adds its travel below.
        let first = &joints[0].parent_from_joint;
        let mut center = first.translation;
        let mut summed_from = 1;
        if let (Some(second), JointKind::Revolute) = (joints.get(1), joints[0].kind) {
            let t = second.parent_from_joint.translation;
            if t.x.abs() <= 1e-12 && t.y.abs() <= 1e-12 {
                // On joint 1's axis: joint 1's rotation leaves the next origin put.
                center += first.rotation * t;
                summed_from = 2;
            }
        }
        let mut radius = model.joint_from_tcp().translation.norm();
        for joint in &joints[summed_from.min(joints.len())..] {
            radius += joint.parent_from_joint.translation.norm();
        }
        for joint in joints {
            if joint.kind == JointKind::Prismatic {
                match joint.limits {
                    Some([lo, hi]) => radius += lo.abs().max(hi.abs()),
                    None => return ReachSphere { center, radius: None },
                }
            }
        }
        ReachSphere {
            center,
            radius: Some(radius),
        }
    }
}

/// The drawing point farthest out of reach: wall coordinates, the 1-based stroke and segment,
/// and by how much it lies beyond the reach sphere, m.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OutOfReach {
    /// The point, wall coordinates `(right, up)`, m.
    pub point: Point2,
    /// 1-based stroke.
    pub stroke: usize,
    /// 1-based segment of the path.
    pub segment: usize,
    /// Distance beyond the reach sphere, m.
    pub beyond: f64,
    /// The reach sphere's radius, m.
    pub reach: f64,
}

/// The point of `path` on `wall` farthest beyond `model`'s reach sphere, if any; strokes
/// are numbered in drawing order (pen-up moves, which leave the wall, are not checked).
pub fn farthest_out_of_reach(model: &Model, wall: &Wall, path: &Path) -> Option<OutOfReach> {
    let mut stroke = 1;
    let mut drawn_before = false;
    let numbered = path.segments.iter().enumerate().filter_map(|(k, segment)| {
        if matches!(segment, Segment::PenUp { .. }) {
            if drawn_before {
                stroke += 1;
                drawn_before = false;
            }
            return None;
        }
        drawn_before = true;
        Some((stroke, k + 1, segment))
    });
    farthest_of(model, wall, numbered.collect::<Vec<_>>().into_iter())
}

/// As [`farthest_out_of_reach`] for strokes not yet joined into a path, numbered in the
/// file's order, segments counted within each stroke.
pub fn farthest_out_of_reach_of_strokes(
    model: &Model,
    wall: &Wall,
    strokes: &[Vec<Segment>],
) -> Option<OutOfReach> {
    let numbered = strokes.iter().enumerate().flat_map(|(i, stroke)| {
        stroke
            .iter()
            .enumerate()
            .map(move |(k, segment)| (i + 1, k + 1, segment))
    });
    farthest_of(model, wall, numbered)
}

fn farthest_of<'a>(
    model: &Model,
    wall: &Wall,
    segments: impl Iterator<Item = (usize, usize, &'a Segment)>,
) -> Option<OutOfReach> {
    let sphere = ReachSphere::of(model);
    let reach = sphere.radius?;
    let mut worst: Option<OutOfReach> = None;
    for (stroke, segment_number, segment) in segments {
        let n = match segment {
            Segment::Arc { .. } => POINTS_PER_ARC,
            Segment::Line { .. } | Segment::PenUp { .. } => 1,
        };
        for j in 0..=n {
            let point = segment.at(segment.length() * j as f64 / n as f64).position;
            let beyond = (wall.to_base(point) - sphere.center).norm() - reach;
            if beyond > 0.0 && worst.is_none_or(|w| beyond > w.beyond) {
                worst = Some(OutOfReach {
                    point,
                    stroke,
                    segment: segment_number,
                    beyond,
                    reach,
                });
            }
        }
    }
    worst
}

/// Where the wall's point came from, which decides what an out-of-reach drawing blames.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum WallPlacement {
    /// Given (the scenario's `wall.point`): when it lies beyond the reach itself, it is what
    /// put the drawing out of reach.
    Given,
    /// Put through the start pose's pen tip, within reach: the drawing's own extent on the
    /// wall is to blame.
    ThroughStart,
}

/// Fails when part of the drawing is certainly out of reach, naming the stroke (in drawing
/// order), the segment, the point, how far out it is, and what put it there.
///
/// # Errors
/// [`Error::InvalidScenario`] for `wall.point` when a given wall point lies beyond the reach
/// itself, else for `drawing`.
pub fn check_reach(model: &Model, wall: &Wall, path: &Path, placement: WallPlacement) -> Result<()> {
    out_of_reach_error(
        model,
        wall,
        placement,
        farthest_out_of_reach(model, wall, path),
        "in drawing order",
    )
}

/// As [`check_reach`] for strokes not yet joined into a path (strokes numbered in the
/// file's order, segments within each stroke): the check before the inverse kinematics of
/// the start pose.
///
/// # Errors
/// As [`check_reach`].
pub fn check_reach_of_strokes(
    model: &Model,
    wall: &Wall,
    strokes: &[Vec<Segment>],
    placement: WallPlacement,
) -> Result<()> {
    out_of_reach_error(
        model,
        wall,
        placement,
        farthest_out_of_reach_of_strokes(model, wall, strokes),
        "in file order",
    )
}

/// A drawing this many reaches beyond the reach gets the hint that lengths are in metres:
/// a point given in millimetres lands a thousand times too far, an honest mistake of
/// placement some tenths of a reach.
const MILLIMETRE_HINT: f64 = 10.0;

fn out_of_reach_error(
    model: &Model,
    wall: &Wall,
    placement: WallPlacement,
    out: Option<OutOfReach>,
    order: &str,
) -> Result<()> {
    match out {
        None => Ok(()),
        Some(out) => {
            let sphere = ReachSphere::of(model);
            let wall_distance = (wall.point - sphere.center).norm();
            let (field, cause, remedy) = if placement == WallPlacement::Given && wall_distance > out.reach {
                let p = wall.point;
                (
                    "wall.point",
                    format!(
                        "; wall.point ({:.4}, {:.4}, {:.4}) m itself is {wall_distance:.4} m from there",
                        p.x, p.y, p.z
                    ),
                    "move the wall closer",
                )
            } else {
                let along = (out.point[0].powi(2) + out.point[1].powi(2)).sqrt();
                (
                    "drawing",
                    format!(", {along:.4} m along the wall from its point"),
                    "move the wall or the drawing closer, or make it smaller",
                )
            };
            Err(Error::InvalidScenario {
                field: field.into(),
                problem: format!(
                    "out of reach: stroke {} ({order}), segment {}, point ({:.4}, {:.4}) m on the wall is at least \
                     {:.1} mm beyond what {} can reach ({:.4} m from ({:.4}, {:.4}, {:.4}) m){cause}: {remedy}{}",
                    out.stroke,
                    out.segment,
                    out.point[0],
                    out.point[1],
                    out.beyond * 1e3,
                    model.name(),
                    out.reach,
                    sphere.center.x,
                    sphere.center.y,
                    sphere.center.z,
                    if out.beyond > MILLIMETRE_HINT * out.reach {
                        " (lengths are in metres: was one given in millimetres?)"
                    } else {
                        ""
                    }
                ),
            })
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::catalog;
    use crate::task::drawing::Shape;

    /// UR3: the shoulder sits d1 = 0.1519 m above the base on joint 1's axis; the rest of
    /// the chain adds |a2| + |a3| + d4 + d5 + d6 = 0.24365 + 0.21325 + 0.11235 + 0.08535 +
    /// 0.0819 m.
    #[test]
    fn ur3_reach_sphere_is_centred_on_the_shoulder() {
        let model = catalog::load("ur3").unwrap();
        let sphere = ReachSphere::of(&model);
        assert!((sphere.center - Vec3::new(0.0, 0.0, 0.1519)).norm() < 1e-12);
        let expected = 0.24365 + 0.21325 + 0.11235 + 0.08535 + 0.0819;
        assert!((sphere.radius.unwrap() - expected).abs() < 1e-12);
    }

    /// No pose of any built-in arm puts the TCP outside its sphere (forward kinematics at
    /// 2000 pseudo-random joint vectors each); the farthest of them come to 80 to 89% of the
    /// radius (UR3: 0.586 of 0.737 m), the rest is offsets that cannot all line up.
    #[test]
    fn forward_kinematics_never_leaves_the_reach_sphere() {
        let mut state: u64 = 0x9e37_79b9_7f4a_7c15;
        let mut uniform = move || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        for name in catalog::names() {
            let model = catalog::load(name).unwrap();
            let sphere = ReachSphere::of(&model);
            let radius = sphere.radius.unwrap();
            let mut data = crate::model::Data::new(&model);
            let mut farthest: f64 = 0.0;
            for _ in 0..2000 {
                let q: Vec<f64> = (0..model.dof())
                    .map(|_| (uniform() * 2.0 - 1.0) * std::f64::consts::PI)
                    .collect();
                let tcp = crate::algorithm::forward_kinematics(&model, &mut data, &q).translation;
                let distance = (tcp - sphere.center).norm();
                assert!(
                    distance <= radius + 1e-12,
                    "{name}: {distance} > {radius} at {q:?}"
                );
                farthest = farthest.max(distance);
            }
            assert!(
                farthest > 0.6 * radius,
                "{name}: the sphere is far too loose: {farthest} of {radius}"
            );
        }
    }

    /// A line on a wall 0.5 m in front of the UR3's shoulder, running out to 1.0 m sideways:
    /// its far end is sqrt(0.5^2 + 1.0^2) = 1.1180 m from the shoulder, 0.3815 m beyond the
    /// 0.7365 m reach.
    #[test]
    fn a_line_running_out_of_reach_is_named_with_its_overshoot() {
        let model = catalog::load("ur3").unwrap();
        let wall = Wall::new(Vec3::new(0.5, 0.0, 0.1519), -Vec3::x(), Vec3::z()).unwrap();
        let line = Shape::Line {
            from: [0.0, 0.0],
            to: [1.0, 0.0],
        };
        let path = Path::from_shapes(&[line], [0.0, 0.0], 1.0).unwrap();
        let out = farthest_out_of_reach(&model, &wall, &path).unwrap();
        let expected = (0.5f64.powi(2) + 1.0).sqrt() - 0.7365;
        assert!((out.beyond - expected).abs() < 1e-12, "{}", out.beyond);
        assert!((out.point[0].abs() - 1.0).abs() < 1e-12 && out.point[1].abs() < 1e-12);
        let message = check_reach(&model, &wall, &path, WallPlacement::Given)
            .unwrap_err()
            .to_string();
        assert!(
            message.contains("stroke 1") && message.contains("segment 1") && message.contains("381.5 mm"),
            "{message}"
        );
        // Within reach: no error.
        let short = Shape::Line {
            from: [0.0, 0.0],
            to: [0.1, 0.0],
        };
        let path = Path::from_shapes(&[short], [0.0, 0.0], 1.0).unwrap();
        assert!(check_reach(&model, &wall, &path, WallPlacement::Given).is_ok());
    }
}
