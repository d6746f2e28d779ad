//! Property tests on random valid robots (see `common/strategies.rs`): the kernels give
//! finite results and keep the kinematic and dynamic identities on every one, not only on
//! the catalog's arms.
//!
//! # Tolerances
//!
//! As in `physics.rs`, each tolerance is `factor * scale` with `scale` a bound on the size
//! of the quantities compared, from the robot's own dimensions:
//!
//! - Identities between exact algorithms (`rnea = M qdd + nle - J^T F`, `g = rnea(q, 0, 0)`,
//!   `M = M^T`) hold to the round-off of a few dozen operations a joint, `~1e-14 scale`;
//!   we allow [`ROUND_OFF`]` = 1e-12` (100x).
//! - Forward kinematics along a unit joint direction `dq`, central difference with step
//!   [`H`]` = 1e-5`: truncation `H^2/6 |f'''| <= 2e-11 * 7^(3/2) * length` plus cancellation
//!   `~eps length / H = 2e-11 length`; we allow [`FINITE_DIFFERENCE`]` = 1e-8` (30x). A wrong
//!   axis, sign or lever arm is off by `~length`.

mod common;

use common::strategies::{robot_and_state, State};
use proptest::prelude::*;
use scriber::algorithm;
use scriber::math::{Mat3, VecN};
use scriber::model::dh::DhRobot;
use scriber::{Data, JointKind, Model};

const ROUND_OFF: f64 = 1e-12;
const FINITE_DIFFERENCE: f64 = 1e-8;
const H: f64 = 1e-5;

/// Bounds on lengths (m) and gravity torques (N m) of a drawn robot.
struct Scales {
    length: f64,
    gravity: f64,
}

fn scales(robot: &DhRobot, model: &Model) -> Scales {
    let chain: f64 = robot.joints.iter().map(|j| j.a.abs() + j.d.abs()).sum();
    let stroke = robot
        .joints
        .iter()
        .filter(|j| j.kind == JointKind::Prismatic)
        .count() as f64
        * common::strategies::PRISMATIC_RANGE;
    let com = robot
        .joints
        .iter()
        .map(|j| j.com)
        .chain(robot.tool.iter().map(|t| t.com))
        .map(|c| c.iter().map(|x| x * x).sum::<f64>().sqrt())
        .fold(0.0, f64::max);
    let tool = robot
        .tool
        .as_ref()
        .map_or(0.0, |t| t.xyz.iter().map(|x| x * x).sum::<f64>().sqrt());
    let length = 1.0 + chain + stroke + com + tool;
    Scales {
        length,
        gravity: model.total_mass() * model.gravity().norm() * length,
    }
}

fn max_abs<'a>(values: impl IntoIterator<Item = &'a f64>) -> f64 {
    values.into_iter().fold(0.0, |m, x| m.max(x.abs()))
}

fn assert_close(what: &str, got: &[f64], want: &[f64], tol: f64) -> Result<(), TestCaseError> {
    let worst = got
        .iter()
        .zip(want)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    prop_assert!(
        worst <= tol,
        "{what}: worst difference {worst:e} > {tol:e}\n got {got:?}\nwant {want:?}"
    );
    Ok(())
}

/// `w` with `[w]x = (R+ - R-) / (2h) R^T`, from the antisymmetric part.
fn angular_rate(plus: &Mat3, minus: &Mat3, at: &Mat3, h: f64) -> [f64; 3] {
    let d = (plus - minus) / (2.0 * h) * at.transpose();
    [
        (d[(2, 1)] - d[(1, 2)]) / 2.0,
        (d[(0, 2)] - d[(2, 0)]) / 2.0,
        (d[(1, 0)] - d[(0, 1)]) / 2.0,
    ]
}

fn model_of(robot: &DhRobot) -> Result<Model, TestCaseError> {
    robot
        .to_model()
        .map_err(|e| TestCaseError::fail(format!("a valid robot was refused: {e}")))
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 200, ..ProptestConfig::default() })]

    #[test]
    fn kernels_give_finite_results((robot, state) in robot_and_state()) {
        let model = model_of(&robot)?;
        let mut data = Data::new(&model);
        let State { q, qd, qdd, wrench } = &state;
        let pose = *algorithm::forward_kinematics(&model, &mut data, q);
        prop_assert!(pose.translation.iter().chain(pose.rotation.iter()).all(|x| x.is_finite()));
        prop_assert!(algorithm::jacobian(&model, &mut data, q).iter().all(|x| x.is_finite()));
        prop_assert!(algorithm::gravity(&model, &mut data, q).iter().all(|x| x.is_finite()));
        prop_assert!(algorithm::rnea(&model, &mut data, q, qd, qdd, wrench).iter().all(|x| x.is_finite()));
        prop_assert!(algorithm::mass_matrix(&model, &mut data, q).iter().all(|x| x.is_finite()));
        prop_assert!(algorithm::static_torque(&model, &mut data, q, wrench).iter().all(|x| x.is_finite()));
        let w = algorithm::manipulability(&model, &mut data, q);
        prop_assert!(w.is_finite() && w >= 0.0, "manipulability {w}");
    }

    /// `rnea(q, qd, qdd, F) = M(q) qdd + nle(q, qd) - J(q)^T F` and `g(q) = rnea(q, 0, 0, 0)`.
    #[test]
    fn inverse_dynamics_is_mass_matrix_plus_nonlinear_effects_minus_jt_f((robot, state) in robot_and_state()) {
        let model = model_of(&robot)?;
        let scale = scales(&robot, &model);
        let mut data = Data::new(&model);
        let State { q, qd, qdd, wrench } = &state;
        let n = model.dof();
        let m = algorithm::mass_matrix(&model, &mut data, q).clone();
        let nle = algorithm::nonlinear_effects(&model, &mut data, q, qd).clone();
        let j = algorithm::jacobian(&model, &mut data, q).clone();
        let want = &m * VecN::from_column_slice(qdd) + &nle - j.transpose() * VecN::from_column_slice(wrench);
        let tau = algorithm::rnea(&model, &mut data, q, qd, qdd, wrench).clone();
        let size = n as f64 * m.amax() * max_abs(qdd) + nle.amax() + 6.0 * j.amax() * max_abs(wrench) + scale.gravity;
        assert_close("rnea vs M qdd + nle - J^T F", tau.as_slice(), want.as_slice(), ROUND_OFF * size)?;

        let zeros = vec![0.0; n];
        let g = algorithm::gravity(&model, &mut data, q).clone();
        let at_rest = algorithm::rnea(&model, &mut data, q, &zeros, &zeros, &[0.0; 6]).clone();
        assert_close("gravity vs rnea at rest", g.as_slice(), at_rest.as_slice(), ROUND_OFF * scale.gravity)?;
    }

    /// `M(q)` is symmetric and positive definite (every link has mass and a full inertia).
    #[test]
    fn mass_matrix_is_symmetric_positive_definite((robot, state) in robot_and_state()) {
        let model = model_of(&robot)?;
        let mut data = Data::new(&model);
        let m = algorithm::mass_matrix(&model, &mut data, &state.q).clone();
        let asymmetry = (&m - m.transpose()).amax();
        prop_assert!(asymmetry <= ROUND_OFF * m.amax(), "asymmetry {asymmetry:e}");
        prop_assert!(m.clone().cholesky().is_some(), "not positive definite: {m}");
    }

    /// The forward kinematics of a small joint motion `dq` moves the TCP by `J dq`: linear
    /// velocity from the translation, angular velocity from the rotation.
    #[test]
    fn jacobian_is_the_derivative_of_forward_kinematics((robot, state) in robot_and_state()) {
        let model = model_of(&robot)?;
        let scale = scales(&robot, &model);
        let mut data = Data::new(&model);
        let q = &state.q;
        // A unit direction in joint space (the rates, normalised; skipped when all are ~0).
        let norm = state.qd.iter().map(|x| x * x).sum::<f64>().sqrt();
        prop_assume!(norm > 1e-3);
        let dq: Vec<f64> = state.qd.iter().map(|x| x / norm).collect();
        let at = |t: f64| q.iter().zip(&dq).map(|(q, d)| q + t * d).collect::<Vec<f64>>();
        let centre = *algorithm::forward_kinematics(&model, &mut data, q);
        let plus = *algorithm::forward_kinematics(&model, &mut data, &at(H));
        let minus = *algorithm::forward_kinematics(&model, &mut data, &at(-H));
        let v = (plus.translation - minus.translation) / (2.0 * H);
        let w = angular_rate(&plus.rotation, &minus.rotation, &centre.rotation, H);
        let j = algorithm::jacobian(&model, &mut data, q).clone();
        let twist = &j * VecN::from_column_slice(&dq);
        let fd = [v.x, v.y, v.z, w[0], w[1], w[2]];
        assert_close("J dq vs finite differences of FK", twist.as_slice(), &fd, FINITE_DIFFERENCE * scale.length)?;
    }
}
