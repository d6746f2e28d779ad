use super::sincos as trig;
use crate::math::{Mat3, Vec3};

/// A rigid transform `parent_from_child`: a point with coordinates `x` in the child frame
/// has coordinates `rotation * x + translation` in the parent frame.
///
/// The rotation is stored as a 3x3 matrix (not a quaternion) because the kernels apply
/// transforms to vectors far more often than they compose them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Transform {
    /// Orientation of the child axes in the parent frame (columns are the child axes).
    pub rotation: Mat3,
    /// Position of the child origin in the parent frame, m.
    pub translation: Vec3,
}

impl Default for Transform {
    fn default() -> Self {
        Self::identity()
    }
}

impl Transform {
    /// The identity transform.
    pub fn identity() -> Self {
        Self {
            rotation: Mat3::identity(),
            translation: Vec3::zeros(),
        }
    }

    /// A pure rotation about z by `angle` rad.
    pub fn rot_z(angle: f64) -> Self {
        let (s, c) = angle.sin_cos();
        Self {
            rotation: Mat3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0),
            translation: Vec3::zeros(),
        }
    }

    /// A pure rotation about x by `angle` rad.
    pub fn rot_x(angle: f64) -> Self {
        let (s, c) = angle.sin_cos();
        Self {
            rotation: Mat3::new(1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c),
            translation: Vec3::zeros(),
        }
    }

    /// `[(sin, cos)]` of two angles as the kinematics compute them ([`trig`]): below 1 ulp
    /// like `f64::sin_cos`, packed in one SSE2 register where possible.
    #[inline(always)]
    pub(crate) fn sin_cos_2(angles: [f64; 2]) -> [(f64, f64); 2] {
        trig::sin_cos_2(angles)
    }

    /// A pure translation.
    pub fn translation(x: f64, y: f64, z: f64) -> Self {
        Self {
            rotation: Mat3::identity(),
            translation: Vec3::new(x, y, z),
        }
    }

    /// Translation `xyz` then rotation `Rz(yaw) Ry(pitch) Rx(roll)` (URDF's `origin`).
    pub fn from_xyz_rpy(xyz: [f64; 3], rpy: [f64; 3]) -> Self {
        let rotation = *nalgebra::Rotation3::from_euler_angles(rpy[0], rpy[1], rpy[2]).matrix();
        Self {
            rotation,
            translation: Vec3::from(xyz),
        }
    }

    /// The composition `self * other` (`a_from_b * b_from_c = a_from_c`).
    #[inline]
    pub fn compose(&self, other: &Transform) -> Transform {
        // Column by column, each a combination of this rotation's columns: measured faster
        // than nalgebra's generic 3x3 product, which LLVM fills with shuffles.
        let [a, b, c] = other.rotation.data.0;
        Transform {
            rotation: Mat3::from_columns(&[
                self.rotate(&Vec3::from(a)),
                self.rotate(&Vec3::from(b)),
                self.rotate(&Vec3::from(c)),
            ]),
            translation: self.rotate(&other.translation) + self.translation,
        }
    }

    /// `rotation * v`, as a combination of the columns.
    #[inline(always)]
    pub(crate) fn rotate(&self, v: &Vec3) -> Vec3 {
        let [x, y, z] = self.rotation.data.0;
        Vec3::from(x) * v.x + Vec3::from(y) * v.y + Vec3::from(z) * v.z
    }

    /// `rotation^T * v` (parent axes to child axes), as dot products with the columns.
    #[inline(always)]
    pub(crate) fn rotate_back(&self, v: &Vec3) -> Vec3 {
        let [x, y, z] = self.rotation.data.0;
        let dot = |c: [f64; 3]| c[0] * v.x + c[1] * v.y + c[2] * v.z;
        Vec3::new(dot(x), dot(y), dot(z))
    }

    /// The z axis of the child frame (third column of the rotation), in parent axes.
    #[inline(always)]
    pub(crate) fn z_axis(&self) -> Vec3 {
        Vec3::from(self.rotation.data.0[2])
    }

    /// `self * Rz(angle)` computed column-wise, the hot operation of a revolute joint.
    #[inline]
    pub fn then_rot_z(&self, angle: f64) -> Transform {
        let (s, c) = trig::sin_cos(angle);
        self.then_rot_z_sin_cos(s, c)
    }

    /// `self * Rz(angle)` from `(sin angle, cos angle)`.
    #[inline(always)]
    pub(crate) fn then_rot_z_sin_cos(&self, s: f64, c: f64) -> Transform {
        let [x, y, z] = self.rotation.data.0;
        let (x, y) = (Vec3::from(x), Vec3::from(y));
        Transform {
            rotation: Mat3::from_columns(&[x * c + y * s, y * c - x * s, Vec3::from(z)]),
            translation: self.translation,
        }
    }

    /// `self * Tz(distance)`, the hot operation of a prismatic joint.
    #[inline]
    pub fn then_translate_z(&self, distance: f64) -> Transform {
        Transform {
            rotation: self.rotation,
            translation: self.translation + self.z_axis() * distance,
        }
    }

    /// The inverse transform (`child_from_parent`).
    pub fn inverse(&self) -> Transform {
        let rt = self.rotation.transpose();
        Transform {
            rotation: rt,
            translation: -(rt * self.translation),
        }
    }

    /// Maps a point from child to parent coordinates.
    #[inline]
    pub fn transform_point(&self, p: &Vec3) -> Vec3 {
        self.rotate(p) + self.translation
    }

    /// The 4x4 homogeneous matrix, row-major nested.
    pub fn to_homogeneous_rows(&self) -> [[f64; 4]; 4] {
        let r = &self.rotation;
        let t = &self.translation;
        [
            [r[(0, 0)], r[(0, 1)], r[(0, 2)], t.x],
            [r[(1, 0)], r[(1, 1)], r[(1, 2)], t.y],
            [r[(2, 0)], r[(2, 1)], r[(2, 2)], t.z],
            [0.0, 0.0, 0.0, 1.0],
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fast_joint_motions_match_composition() {
        let base = Transform::from_xyz_rpy([0.1, -0.2, 0.3], [0.4, -0.5, 0.6]);
        let a = base.then_rot_z(0.7);
        let b = base.compose(&Transform::rot_z(0.7));
        assert!((a.rotation - b.rotation).norm() < 1e-15);
        let c = base.then_translate_z(0.25);
        let d = base.compose(&Transform::translation(0.0, 0.0, 0.25));
        assert!((c.translation - d.translation).norm() < 1e-15);
    }

    #[test]
    fn rpy_is_rz_ry_rx() {
        let t = Transform::from_xyz_rpy([0.0; 3], [0.3, 0.0, 0.0]);
        assert!((t.rotation - Transform::rot_x(0.3).rotation).norm() < 1e-15);
        let t = Transform::from_xyz_rpy([0.0; 3], [0.0, 0.0, 0.3]);
        assert!((t.rotation - Transform::rot_z(0.3).rotation).norm() < 1e-15);
        // Pitch about y: x axis tilts towards -z.
        let t = Transform::from_xyz_rpy([0.0; 3], [0.0, 0.3, 0.0]);
        assert!((t.rotation[(2, 0)] + 0.3f64.sin()).abs() < 1e-15);
    }

    #[test]
    fn inverse_undoes() {
        let t = Transform::from_xyz_rpy([0.1, -0.2, 0.3], [0.4, -0.5, 0.6]);
        let i = t.compose(&t.inverse());
        assert!((i.rotation - Mat3::identity()).norm() < 1e-15);
        assert!(i.translation.norm() < 1e-15);
    }
}
