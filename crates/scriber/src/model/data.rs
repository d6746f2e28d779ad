use super::Model;
use crate::math::{Jacobian, MatN, Vec3, VecN};
use crate::spatial::Transform;

/// Scratch buffers and results of the algorithms, sized once from a [`Model`].
///
/// The algorithms in [`crate::algorithm`] take `(&Model, &mut Data, ...)`, fill the buffers
/// and return a reference to their result; they never allocate. One model can be evaluated
/// from several threads, each with its own `Data`.
///
/// Which fields are valid depends on what ran last; each algorithm's docs say what it fills.
#[derive(Debug, Clone)]
pub struct Data {
    /// `base_from_joint[i]`: pose of joint frame `i` in the base frame (forward kinematics).
    pub base_from_joint: Vec<Transform>,
    /// `base_from_link[i]`: pose of link frame `i` (DH frame `i`) in the base frame.
    pub base_from_link: Vec<Transform>,
    /// Pose of the TCP in the base frame.
    pub base_from_tcp: Transform,
    /// Geometric Jacobian at the TCP, rows `[v; w]`, base-frame axes.
    pub jacobian: Jacobian,
    /// Geometric Jacobian at the TCP in TCP-frame axes, rows `[v; w]`.
    pub jacobian_tcp: Jacobian,
    /// Gravity torque `g(q)`, N m.
    pub gravity: VecN,
    /// Result of inverse dynamics or static torque, N m.
    pub tau: VecN,
    /// Joint-space mass matrix `M(q)`, kg m^2.
    pub mass_matrix: MatN,
    // Scratch for the recursive algorithms, one entry a joint.
    /// Local placements at `q` (RNEA).
    pub(crate) parent_from_joint: Vec<Transform>,
    /// Body forces (RNEA); `I^c_i S_i` (CRBA).
    pub(crate) force: Vec<(Vec3, Vec3)>,
    /// Unit joint motions `[lin; ang]` about the base origin (CRBA).
    pub(crate) motion: Vec<[f64; 6]>,
    /// `I^c_i S_i`, `[lin; ang]` (CRBA).
    pub(crate) force_six: Vec<[f64; 6]>,
    /// Each body's first moment and inertia `[xx, yy, zz, xy, xz, yz]` about the base
    /// origin (CRBA).
    pub(crate) body_moment: Vec<(Vec3, [f64; 6])>,
}

impl Data {
    /// Allocates every buffer for `model`.
    pub fn new(model: &Model) -> Data {
        let n = model.dof();
        let zero = (Vec3::zeros(), Vec3::zeros());
        Data {
            base_from_joint: vec![Transform::identity(); n],
            base_from_link: vec![Transform::identity(); n],
            base_from_tcp: Transform::identity(),
            jacobian: Jacobian::zeros(n),
            jacobian_tcp: Jacobian::zeros(n),
            gravity: VecN::zeros(n),
            tau: VecN::zeros(n),
            mass_matrix: MatN::zeros(n, n),
            parent_from_joint: vec![Transform::identity(); n],
            force: vec![zero; n],
            motion: vec![[0.0; 6]; n],
            force_six: vec![[0.0; 6]; n],
            body_moment: vec![(Vec3::zeros(), [0.0; 6]); n],
        }
    }
}
