//! How close the arm's links come to the wall: each link is a capsule (a segment with a
//! radius) between consecutive joint origins.
//!
//! **The capsule model.** Link `i` (1-based, `i < n`) is the segment from joint frame `i`'s
//! origin to joint frame `i+1`'s origin, both as the model places them (for standard DH,
//! DH frames `i-1` and `i`), swollen by the link's radius: a capsule rigid with body `i`.
//! Link 1 starts at the first joint's origin, so the column from the base mounting up to the
//! shoulder is link 1; the base itself, below the first joint, is not checked. The last
//! segment, from the last joint's origin to the TCP, carries the pen, which touches the wall
//! by design, and is not checked either. Link 1's base end, where the arm is bolted to its
//! mounting, counts without its radius: an arm mounted on the surface it draws on stands on
//! it there by design (its capsule's end cap would otherwise dip through the surface).
//!
//! **Clearance.** The signed distance of a segment from the wall plane is the smaller of its
//! end points' distances (distance is affine along a segment), so a capsule's clearance is
//! `min(d(a), d(b)) - radius` (link 1: `min(d(a), d(b) - radius)`), positive on the pen's side. A negative clearance means the
//! capsule reaches through the wall plane: the arm would go through the wall.

use super::Wall;
use crate::model::Model;
use crate::spatial::Transform;

/// The capsule radius of a link that neither the robot file nor the scenario gives, m
/// (about the outer radius of a mid-size arm's tubes and joint housings).
pub const DEFAULT_LINK_RADIUS: f64 = 0.04;

/// The capsule radius of link `link` (0-based), m.
pub fn link_radius(model: &Model, link: usize) -> f64 {
    model
        .link_radii()
        .get(link)
        .copied()
        .flatten()
        .unwrap_or(DEFAULT_LINK_RADIUS)
}

/// The link (1-based) closest to the wall and its signed clearance, m, given the base-frame
/// joint frames of one pose (`base_from_joint`, as forward kinematics fills them). `None` for
/// a one-joint arm (no link but the pen's).
pub fn closest_link(model: &Model, base_from_joint: &[Transform], wall: &Wall) -> Option<(usize, f64)> {
    let mut closest: Option<(usize, f64)> = None;
    for (i, pair) in base_from_joint.windows(2).enumerate() {
        let a = wall.distance(&pair[0].translation);
        let b = wall.distance(&pair[1].translation);
        let radius = link_radius(model, i);
        let clearance = if i == 0 {
            a.min(b - radius)
        } else {
            a.min(b) - radius
        };
        if closest.is_none_or(|(_, best)| clearance < best) {
            closest = Some((i + 1, clearance));
        }
    }
    closest
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::algorithm::forward_kinematics;
    use crate::catalog;
    use crate::math::Vec3;
    use crate::model::Data;

    /// UR3 (standard DH) at q = 0 lies stretched along base -x at shoulder height: joint
    /// frame 3's origin (DH frame 2, the elbow) is at (a2, 0, d1) = (-0.24365, 0, 0.1519) m,
    /// joint frame 4's (DH frame 3, the wrist) at x = a2 + a3 = -0.45690 m, and joint frames 5
    /// and 6 (the wrist offsets d4, d5 along y and z) share that x. A wall with normal +x
    /// through x = -0.35 cuts the forearm (link 3, elbow to wrist): its clearance is
    /// -0.45690 + 0.35 - r3; links 4 and 5 lie wholly at x = -0.45690 but are thinner here, so
    /// link 3 is the deepest.
    #[test]
    fn a_wall_through_the_forearm_is_crossed_by_the_hand_computed_amount() {
        let model = catalog::load("ur3")
            .unwrap()
            .with_link_radii(&[0.05, 0.05, 0.06, 0.03, 0.03, 0.03], "test")
            .unwrap();
        let mut data = Data::new(&model);
        forward_kinematics(&model, &mut data, &[0.0; 6]);
        let elbow = data.base_from_joint[2].translation;
        let wrist = data.base_from_joint[3].translation;
        assert!(
            (elbow - Vec3::new(-0.24365, 0.0, 0.1519)).norm() < 1e-12,
            "{elbow}"
        );
        assert!(
            (wrist.x - (-0.45690)).abs() < 1e-12 && (wrist.z - 0.1519).abs() < 1e-12,
            "{wrist}"
        );
        let wall = Wall::new(Vec3::new(-0.35, 0.0, 0.0), Vec3::x(), Vec3::z()).unwrap();
        let (link, clearance) = closest_link(&model, &data.base_from_joint, &wall).unwrap();
        assert_eq!(link, 3);
        assert!(
            (clearance - (-0.45690 + 0.35 - 0.06)).abs() < 1e-12,
            "{clearance}"
        );
        // A wall 0.6 m out along -x clears every link; the forearm's wrist end, 0.1431 m
        // from it, less its 0.06 m radius, is still the closest.
        let wall = Wall::new(Vec3::new(-0.6, 0.0, 0.0), Vec3::x(), Vec3::z()).unwrap();
        let (link, clearance) = closest_link(&model, &data.base_from_joint, &wall).unwrap();
        assert_eq!(link, 3);
        assert!((clearance - (0.6 - 0.45690 - 0.06)).abs() < 1e-12, "{clearance}");
    }
}
