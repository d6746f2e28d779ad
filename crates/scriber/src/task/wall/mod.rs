//! The wall a drawing lives on, and what the arm must keep from it.
//!
//! - [`Wall`]: a plane with in-plane axes; drawings live in wall coordinates `(right, up)`, m.
//! - [`clearance`]: the links' capsules against the wall plane.
//! - [`reach`]: the cheap early test that a drawing is out of the arm's reach.

pub mod clearance;
pub mod reach;

use crate::error::{Error, Result};
use crate::math::Vec3;

/// A flat wall: a point on it, its unit normal pointing **out of the wall towards the pen**
/// (the side the robot draws from), and in-plane unit axes `up` and `right = up x normal`.
///
/// Drawings are given in wall coordinates `(right, up)` in metres: the drawing as seen by
/// someone standing at the robot's side, looking at the wall. The pen presses along
/// `-normal`; the wall's reaction on the pen is along `+normal`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Wall {
    /// A point of the wall plane (the origin of wall coordinates), base frame, m.
    pub point: Vec3,
    /// Unit normal, out of the wall towards the pen.
    pub normal: Vec3,
    /// Unit in-plane "up" direction.
    pub up: Vec3,
    /// Unit in-plane "right" direction, `up x normal`.
    pub right: Vec3,
}

impl Wall {
    /// Builds a wall; `up` is projected onto the plane and normalised.
    ///
    /// # Errors
    /// [`Error::InvalidScenario`] when `normal` is zero or `up` is (nearly) parallel to it.
    pub fn new(point: Vec3, normal: Vec3, up: Vec3) -> Result<Wall> {
        let bad = |field: &str, problem: &str| Error::InvalidScenario {
            field: field.to_string(),
            problem: problem.into(),
        };
        for (field, vector) in [("point", &point), ("normal", &normal), ("up", &up)] {
            if vector.iter().any(|x| !x.is_finite()) {
                return Err(bad(field, "must be finite numbers"));
            }
        }
        let n = normal
            .try_normalize(1e-12)
            .ok_or_else(|| bad("normal", "must not be zero"))?;
        let in_plane = up - n * up.dot(&n);
        let up = in_plane
            .try_normalize(1e-6 * up.norm().max(1e-300))
            .ok_or_else(|| bad("up", "must not be parallel to the normal"))?;
        Ok(Wall {
            point,
            normal: n,
            up,
            right: up.cross(&n),
        })
    }

    /// The base-frame point of wall coordinates `(right, up)`.
    pub fn to_base(&self, p: [f64; 2]) -> Vec3 {
        self.point + self.right * p[0] + self.up * p[1]
    }

    /// The base-frame direction of an in-plane vector `(right, up)`.
    pub fn direction_to_base(&self, v: [f64; 2]) -> Vec3 {
        self.right * v[0] + self.up * v[1]
    }

    /// Wall coordinates `(right, up)` of the projection of a base-frame point.
    pub fn to_wall(&self, p: &Vec3) -> [f64; 2] {
        let d = p - self.point;
        [d.dot(&self.right), d.dot(&self.up)]
    }

    /// Signed distance of a base-frame point from the wall, positive on the pen's side.
    pub fn distance(&self, p: &Vec3) -> f64 {
        (p - self.point).dot(&self.normal)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn report_wall_has_right_along_base_y() {
        let wall = Wall::new(Vec3::new(-0.2, 0.0, 1.0), Vec3::x(), Vec3::z()).unwrap();
        assert!((wall.right - Vec3::y()).norm() < 1e-15);
        let p = wall.to_base([0.1, -0.05]);
        let back = wall.to_wall(&p);
        assert!((back[0] - 0.1).abs() < 1e-15 && (back[1] + 0.05).abs() < 1e-15);
        assert!(wall.distance(&p).abs() < 1e-15);
        assert!(Wall::new(Vec3::zeros(), Vec3::x(), Vec3::x()).is_err());
    }
}
