//! Shared by the physics checks (`algorithm/`, and the DH conventions in `model/`): the
//! tolerances, small numeric helpers (approx is not a dev-dependency), the bounds on a
//! model's quantities the tolerances scale with, and the bodies and energies of a model.
//! # Tolerances
//!
//! Every tolerance is `factor * scale`, with `scale` a bound on the size of the quantity
//! compared, built from the model (see [`Scales`]), and `factor` chosen from the method:
//!
//! - Two exact algorithms compared in floating point (RNEA against CRBA, gravity against
//!   RNEA, standard against modified DH): both perform a few dozen dependent roundings of
//!   size `eps = 2.2e-16` per joint, so they agree to about `n * 10 * eps * scale < 1e-14
//!   scale`; we allow `ROUND_OFF = 1e-12` (100x margin, still far below any modelling error).
//! - Central differences with step `H = 1e-5` of a unit-scale function `f`: truncation
//!   `H^2 / 6 |f'''| ~ 2e-11 scale` plus cancellation `k eps |f| / H ~ k 2e-11 scale`
//!   (`k` a few roundings in evaluating `f`), so about `1e-10 scale`; we allow
//!   `FINITE_DIFFERENCE = 1e-8` (100x margin). A wrong term (a missing Coriolis term, a
//!   wrong sign, a lever arm about the wrong point) is of size `scale`, 1e8 times larger.
//!   `H = 1e-5 ~ eps^(1/3)` is the step that balances the two error terms.

use scriber::algorithm;
use scriber::math::{Mat3, MatN, Vec3, VecN};
use scriber::spatial::Transform;
use scriber::{Data, JointKind, Model};

/// Relative agreement of two exact algorithms in f64 (see the module docs).
pub const ROUND_OFF: f64 = 1e-12;
/// Relative agreement of a central difference with step [`H`] (see the module docs).
pub const FINITE_DIFFERENCE: f64 = 1e-8;
/// Central-difference step, in rad, m or s.
pub const H: f64 = 1e-5;
/// Standard gravity, m/s^2.
pub const G0: f64 = 9.81;

pub fn max_abs(v: impl IntoIterator<Item = f64>) -> f64 {
    v.into_iter().fold(0.0, |m, x| m.max(x.abs()))
}

pub fn assert_close(what: &str, got: &[f64], want: &[f64], tol: f64) {
    assert_eq!(got.len(), want.len(), "{what}: length");
    let err = max_abs(got.iter().zip(want).map(|(g, w)| g - w));
    assert!(
        err <= tol,
        "{what}: max error {err:.3e} > tolerance {tol:.3e}\n  got  {got:?}\n  want {want:?}"
    );
}

pub fn assert_close_matrix(what: &str, got: &MatN, want: &MatN, tol: f64) {
    assert_eq!(got.shape(), want.shape(), "{what}: shape");
    let err = (got - want).abs().max();
    assert!(
        err <= tol,
        "{what}: max error {err:.3e} > tolerance {tol:.3e}\n  got  {got}\n  want {want}"
    );
}

pub fn jacobian_as_matrix(model: &Model, data: &mut Data, q: &[f64]) -> MatN {
    let j = algorithm::jacobian(model, data, q);
    MatN::from_fn(6, model.dof(), |r, c| j[(r, c)])
}

pub fn unit(n: usize, i: usize) -> Vec<f64> {
    let mut e = vec![0.0; n];
    e[i] = 1.0;
    e
}

pub fn shifted(q: &[f64], direction: &[f64], step: f64) -> Vec<f64> {
    q.iter().zip(direction).map(|(x, d)| x + step * d).collect()
}

/// `w` with `skew(w) = (m - m^T) / 2`.
pub fn vee_of_antisymmetric_part(m: &Mat3) -> Vec3 {
    Vec3::new(
        m[(2, 1)] - m[(1, 2)],
        m[(0, 2)] - m[(2, 0)],
        m[(1, 0)] - m[(0, 1)],
    ) * 0.5
}

/// Central-difference angular velocity (base axes) of a rotation sampled at `t - h` and
/// `t + h`: `R(t+h) R(t-h)^T = exp(2 h skew(w) + O(h^3))` (the second-order terms cancel by
/// symmetry), and `vee` of its antisymmetric part is `sin(2 h |w|) w / |w| = 2 h w + O(h^3)`.
pub fn angular_rate(r_plus: &Mat3, r_minus: &Mat3, h: f64) -> Vec3 {
    vee_of_antisymmetric_part(&(r_plus * r_minus.transpose())) / (2.0 * h)
}

/// Bounds on the sizes of a model's quantities, for the tolerances.
pub struct Scales {
    /// m: bound on any distance from the base to a joint origin, centre of mass or the TCP.
    pub length: f64,
    /// kg m^2: bound on the entries of `M(q)`.
    pub inertia: f64,
    /// N m: bound on the entries of `g(q)`.
    pub gravity: f64,
}

impl Scales {
    pub fn of(model: &Model) -> Scales {
        let chain: f64 = model
            .joints()
            .iter()
            .map(|j| j.parent_from_joint.translation.norm() + j.joint_from_link.translation.norm())
            .sum();
        let stroke = 0.4
            * model
                .joints()
                .iter()
                .filter(|j| j.kind == JointKind::Prismatic)
                .count() as f64;
        let com = max_abs(model.bodies().iter().map(|b| b.com.norm()));
        let length = 1.0 + chain + stroke + model.joint_from_tcp().translation.norm() + com;
        let mass = model.total_mass();
        let rotational: f64 = model.bodies().iter().map(|b| b.inertia.trace()).sum();
        Scales {
            length,
            inertia: mass * length * length + rotational,
            gravity: mass * model.gravity().norm() * length,
        }
    }
}

/// One rigid body as a DH description gives it: `base_from_frame` of the frame its
/// inertial is given in, mass, centre of mass and inertia about it in that frame.
pub struct DescribedBody {
    pub base_from_frame: Transform,
    pub mass: f64,
    pub com: Vec3,
    pub inertia: Mat3,
}

pub fn inertia_matrix([ixx, iyy, izz, ixy, ixz, iyz]: [f64; 6]) -> Mat3 {
    Mat3::new(ixx, ixy, ixz, ixy, iyy, iyz, ixz, iyz, izz)
}

/// The bodies straight from the model's DH description, placed by forward kinematics at
/// `q`: link `i` in link frame `i` (`base_from_link[i]`), the tool in the TCP frame. This
/// does not use `Model::bodies()`, so it checks how the library moved the link inertials
/// into joint frames and merged the tool into the last body.
pub fn described_bodies(model: &Model, data: &mut Data, q: &[f64]) -> Vec<DescribedBody> {
    let robot = model
        .description()
        .expect("models built from DH tables keep them");
    algorithm::forward_kinematics(model, data, q);
    let mut bodies: Vec<DescribedBody> = robot
        .joints
        .iter()
        .zip(&data.base_from_link)
        .map(|(row, frame)| DescribedBody {
            base_from_frame: *frame,
            mass: row.mass,
            com: Vec3::from(row.com),
            inertia: inertia_matrix(row.inertia),
        })
        .collect();
    if let Some(tool) = &robot.tool {
        bodies.push(DescribedBody {
            base_from_frame: data.base_from_tcp,
            mass: tool.mass,
            com: Vec3::from(tool.com),
            inertia: inertia_matrix(tool.inertia),
        });
    }
    bodies
}

pub fn kinetic_energy(model: &Model, data: &mut Data, q: &[f64], qd: &[f64]) -> f64 {
    let m = algorithm::mass_matrix(model, data, q);
    let v = VecN::from_column_slice(qd);
    0.5 * v.dot(&(m * &v))
}
