//! Numeric types used throughout scriber.
//!
//! Everything is `f64` in SI units. Fixed-size 3-vectors and 3x3 matrices come from
//! nalgebra; joint-space quantities are dynamically sized because the number of joints is
//! known only when a model is loaded.

/// A 3-vector (position in m, velocity, force in N, ...).
pub type Vec3 = nalgebra::Vector3<f64>;
/// A 3x3 matrix (rotation, rotational inertia in kg m^2).
pub type Mat3 = nalgebra::Matrix3<f64>;
/// A joint-space vector (positions, velocities, torques), one entry a joint.
pub type VecN = nalgebra::DVector<f64>;
/// A joint-space matrix such as the mass matrix.
pub type MatN = nalgebra::DMatrix<f64>;
/// A 6 x n Jacobian, rows `[v; w]`.
pub type Jacobian = nalgebra::Matrix6xX<f64>;
/// A wrench `[fx, fy, fz, mx, my, mz]` (N, N m).
pub type Wrench = [f64; 6];

/// A point or vector in wall coordinates `(right, up)`, m.
pub type Point2 = [f64; 2];
/// A point in wall coordinates with a height above the wall: `(right, up, height)`, m.
pub type Point3 = [f64; 3];
/// A run of points the pen draws without lifting, wall coordinates, m.
pub type Polyline = Vec<Point2>;

/// The skew-symmetric matrix of `v`: `skew(v) * u == v.cross(&u)`.
pub fn skew(v: &Vec3) -> Mat3 {
    Mat3::new(0.0, -v.z, v.y, v.z, 0.0, -v.x, -v.y, v.x, 0.0)
}
