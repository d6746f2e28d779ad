//! Rotation matrices as rotation vectors and angles: the one place scriber measures how far
//! one orientation is from another.
//!
//! Angles come from `atan2` of the skew part's size over the symmetric part, never from
//! `acos` of the trace alone, which loses small angles (about `3e-8` rad of noise near the
//! identity) and is undefined where round-off pushes the trace past 3.

use crate::math::{Mat3, Vec3};
use nalgebra::Rotation3;

/// `sin(angle) * axis` of a rotation matrix: the vee of its skew part `(R - R^T) / 2`.
fn sine_axis(r: &Mat3) -> Vec3 {
    Vec3::new(
        r[(2, 1)] - r[(1, 2)],
        r[(0, 2)] - r[(2, 0)],
        r[(1, 0)] - r[(0, 1)],
    ) * 0.5
}

/// The rotation angle of `r`, rad, in `[0, pi]`.
pub fn rotation_angle(r: &Mat3) -> f64 {
    sine_axis(r).norm().atan2(0.5 * (r.trace() - 1.0))
}

/// The angle of the rotation that takes orientation `a` to orientation `b`, rad, in `[0, pi]`.
pub fn angle_between(a: &Mat3, b: &Mat3) -> f64 {
    rotation_angle(&(a.transpose() * b))
}

/// The rotation vector (axis times angle, rad) of a rotation matrix, `log(R)`: the axis near a
/// half turn comes from the symmetric part, where the skew part vanishes.
pub fn rotation_log(r: &Mat3) -> Vec3 {
    let sine_axis = sine_axis(r);
    let cosine = ((r.trace() - 1.0) * 0.5).clamp(-1.0, 1.0);
    let sine = sine_axis.norm();
    let angle = sine.atan2(cosine);
    if cosine > -0.9 {
        return if sine > 0.0 {
            sine_axis * (angle / sine)
        } else {
            Vec3::zeros()
        };
    }
    // (R + R^T) / 2 - cos E = (1 - cos) a a^T: the axis from its largest column.
    let outer = (r + r.transpose()) * 0.5 - Mat3::identity() * cosine;
    let k = (0..3)
        .max_by(|&i, &j| outer[(i, i)].total_cmp(&outer[(j, j)]))
        .unwrap_or(0);
    let mut axis = outer.column(k) / outer[(k, k)].max(f64::MIN_POSITIVE).sqrt();
    axis /= axis.norm();
    if axis.dot(&sine_axis) < 0.0 {
        axis = -axis;
    }
    axis * angle
}

/// The rotation matrix of a rotation vector, `exp([w]x)`.
pub fn rotation_exp(w: &Vec3) -> Mat3 {
    *Rotation3::new(*w).matrix()
}

/// Orientation error `e` with `exp([e]x) R_current ~= R_target` for small errors (the vee of
/// the skew part of `R_target R_current^T`): `0.5 * sum_i current_i x target_i` over the
/// columns, rad, base axes. It is `sin(angle) * axis`, so it is the rotation vector only to
/// first order; feedback laws use it because it is smooth everywhere.
pub fn orientation_error(current: &Mat3, target: &Mat3) -> Vec3 {
    (0..3)
        .map(|i| current.column(i).cross(&target.column(i)))
        .fold(Vec3::zeros(), |a, b| a + b)
        * 0.5
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The angle between two orientations, against the angle that made them: tiny angles
    /// (where `acos` of the trace has a 3e-8 rad floor), a generic one and a half turn.
    #[test]
    fn rotation_angle_is_exact_from_tiny_angles_to_a_half_turn() {
        let base = nalgebra::Rotation3::from_euler_angles(0.3, -0.7, 1.1).into_inner();
        let axis = nalgebra::Unit::new_normalize(Vec3::new(1.0, -2.0, 0.5));
        for angle in [1e-12, 1e-9, 3e-8, 1e-4, 0.7, 2.5, std::f64::consts::PI] {
            let turned = base * nalgebra::Rotation3::from_axis_angle(&axis, angle).into_inner();
            let found = angle_between(&base, &turned);
            assert!((found - angle).abs() <= 1e-15 + 1e-12 * angle, "{angle}: {found}");
        }
    }

    /// `log` inverts `exp` from tiny angles to just below a half turn, where the axis comes
    /// from the symmetric part; the orientation error is `sin(angle) axis` of `target current^T`.
    #[test]
    fn log_inverts_exp_and_the_orientation_error_is_the_sine_vector() {
        let axis = Vec3::new(0.3, -0.8, 0.52).normalize();
        for angle in [1e-10, 0.2, 2.0, 3.0, std::f64::consts::PI - 1e-6] {
            let w = axis * angle;
            let back = rotation_log(&rotation_exp(&w));
            assert!((back - w).norm() < 1e-9, "{angle}: {back}");
            let current = rotation_exp(&Vec3::new(0.1, 0.2, -0.3));
            let target = rotation_exp(&w) * current;
            let e = orientation_error(&current, &target);
            assert!((e - axis * angle.sin()).norm() < 1e-12, "{angle}: {e}");
        }
    }
}
