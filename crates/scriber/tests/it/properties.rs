//! Property tests on random valid robots (see `common/strategies.rs`): the kernels give
//! finite results and keep the kinematic and dynamic identities on every one, not only on
//! the catalog's arms.
//!
//! # Tolerances
//!
//! As in the physics checks (`common/physics.rs`), each tolerance is `factor * scale` with
//! `scale` a bound on the size of the quantities compared, from the robot's own dimensions:
//!
//! - Identities between exact algorithms (`rnea = M qdd + nle - J^T F`, `g = rnea(q, 0, 0)`,
//!   `static_torque = g - J^T F = rnea(q, 0, 0, F)`, `M = M^T`) hold to the round-off of a few dozen operations a joint, `~1e-14 scale`;
//!   we allow [`ROUND_OFF`]` = 1e-12` (100x).
//! - Forward kinematics along a unit joint direction `dq`, central difference with step
//!   [`H`]` = 1e-5`: truncation `H^2/6 |f'''| <= 2e-11 * 7^(3/2) * length` plus cancellation
//!   `~eps length / H = 2e-11 length`; we allow [`FINITE_DIFFERENCE`]` = 1e-8` (30x). A wrong
//!   axis, sign or lever arm is off by `~length`. The same step and factor for `g = dP/dq`,
//!   relative to the potential's scale `mass |gravity| length`.
//! - The power balance `qd . (tau - g) = dT/dt` along a `Trajectory`, `dT/dt` by a central
//!   difference in time with step [`H`]: `T` is quadratic in the trajectory, each time
//!   derivative brings at most `2 w_max`, so the truncation is `H^2/6 (2 w)^3 T_max` and
//!   the cancellation `~eps T_max / H`; both below `FINITE_DIFFERENCE (1 + 2 w)^3 T_max`
//!   with `T_max = inertia speed^2 / 2` (as in `algorithm/rnea.rs`). A missing Coriolis or
//!   gyroscopic term is off by `~T_max w`.
//! - Random drawings: the tolerance is the run's own `tracking_tolerance` (the solver's
//!   default, 1 mm). Why it holds with margin: each step of length `dt` follows the path's
//!   velocity at the step's start, so under an acceleration `a` (along the path, or `v^2/r`
//!   around a curve) it falls `a dt^2 / 2` behind, and the feedback of gain `k` takes back
//!   `k dt` of the error a step: the lag settles at `a dt / (2 k)`. With `a <= 0.25 m/s^2`
//!   (0.2 m/s^2 along the path; 5 cm/s around 1 cm radii), `dt = 0.01 s` and the default
//!   `k = 5/s`, that is 0.25 mm, a quarter of the tolerance. A wrong rate, sign or frame
//!   leaves the path by centimetres.

use crate::common::strategies::{robot_and_state, robot_and_trajectory, small_shape, State};
use proptest::prelude::*;
use scriber::algorithm;
use scriber::math::{Mat3, VecN};
use scriber::model::dh::DhRobot;
use scriber::task::scenario::Scenario;
use scriber::task::simulate::simulate;
use scriber::{Data, JointKind, Model};
use std::ops::ControlFlow;
use std::path::Path;
use std::sync::OnceLock;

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
        * crate::common::strategies::PRISMATIC_RANGE;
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

/// Bound on the entries of `M(q)`, kg m^2, for joint positions within `stroke` m of zero
/// on prismatic joints: `mass length^2` plus the bodies' rotational inertia.
fn inertia_scale(model: &Model, stroke: f64) -> f64 {
    let chain: f64 = model
        .joints()
        .iter()
        .map(|j| j.parent_from_joint.translation.norm() + j.joint_from_link.translation.norm())
        .sum();
    let prismatic = model
        .joints()
        .iter()
        .filter(|j| j.kind == JointKind::Prismatic)
        .count() as f64;
    let com = max_abs(&model.bodies().iter().map(|b| b.com.norm()).collect::<Vec<_>>());
    let length = 1.0 + chain + prismatic * stroke + model.joint_from_tcp().translation.norm() + com;
    let rotational: f64 = model.bodies().iter().map(|b| b.inertia.trace()).sum();
    model.total_mass() * length * length + rotational
}

/// Potential energy `P(q) = -sum_k m_k gravity . c_k`, `c_k` from forward kinematics.
fn potential(model: &Model, data: &mut Data, q: &[f64]) -> f64 {
    algorithm::forward_kinematics(model, data, q);
    let gravity = model.gravity();
    model
        .bodies()
        .iter()
        .zip(&data.base_from_joint)
        .map(|(body, frame)| -body.mass * gravity.dot(&frame.transform_point(&body.com)))
        .sum()
}

fn kinetic_energy(model: &Model, data: &mut Data, q: &[f64], qd: &[f64]) -> f64 {
    let m = algorithm::mass_matrix(model, data, q);
    let v = VecN::from_column_slice(qd);
    0.5 * v.dot(&(m * &v))
}

/// A UR5e in front of a whiteboard, as in `examples/whiteboard-ur5e.toml`, with `start`
/// either `on_wall = true` (the pen put on the drawing's first point by IK from an elbow-up,
/// wrist-down guess) or the joint positions `joints` (rad), tracing `shapes` at 5 cm/s with
/// the closed-loop solver's default gains and tolerance, quasi-static torques.
fn whiteboard_scenario(start: &str, shapes: &str) -> String {
    format!(
        r#"name = "random-drawing"
robot = "ur5e"
dynamics = "quasi-static"

[start]
{start}

[wall]
point = [-0.55, -0.13, 0.45]
normal = [1.0, 0.0, 0.0]
up = [0.0, 0.0, 1.0]

{shapes}
[timing]
speed = 0.05
acceleration = 0.2
rate = 100.0

[contact]
force = 5.0

[solver]
method = "closed-loop"
"#
    )
}

fn parse(text: &str) -> Result<Scenario, TestCaseError> {
    Scenario::from_str(text, "random-drawing.toml", Path::new("."), "random")
        .map_err(|e| TestCaseError::fail(format!("scenario refused: {e}\n{text}")))
}

/// The joint positions with the pen on the whiteboard's origin, pointing into it: solved by
/// IK once (it takes most of a run's time in debug builds).
fn pen_on_the_origin() -> &'static [f64] {
    static START: OnceLock<Vec<f64>> = OnceLock::new();
    START.get_or_init(|| {
        let dot = "[[drawing.shapes]]\nshape = \"line\"\nfrom = [0.0, 0.0]\nto = [0.01, 0.0]\n";
        let text = whiteboard_scenario("on_wall = true\nguess_deg = [0, -100, 100, -90, -90, 0]", dot);
        parse(&text)
            .expect("the whiteboard's origin is reachable")
            .task
            .start
    })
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

    /// `static_torque(q, F) = g(q) - J(q)^T F = rnea(q, 0, 0, F)`: the torque that holds the
    /// arm still against gravity and the wrench.
    #[test]
    fn static_torque_is_gravity_minus_jt_f((robot, state) in robot_and_state()) {
        let model = model_of(&robot)?;
        let scale = scales(&robot, &model);
        let mut data = Data::new(&model);
        let State { q, wrench, .. } = &state;
        let zeros = vec![0.0; model.dof()];
        let g = algorithm::gravity(&model, &mut data, q).clone();
        let j = algorithm::jacobian(&model, &mut data, q).clone();
        let want = &g - j.transpose() * VecN::from_column_slice(wrench);
        let held = algorithm::static_torque(&model, &mut data, q, wrench).clone();
        let at_rest = algorithm::rnea(&model, &mut data, q, &zeros, &zeros, wrench).clone();
        let size = scale.gravity + 6.0 * j.amax() * max_abs(wrench);
        assert_close("static_torque vs g - J^T F", held.as_slice(), want.as_slice(), ROUND_OFF * size)?;
        assert_close("static_torque vs rnea at rest", held.as_slice(), at_rest.as_slice(), ROUND_OFF * size)?;
    }

    /// `g(q) = dP/dq` with `P(q) = -sum_k m_k gravity . c_k(q)`, by central differences along
    /// each joint: truncation and cancellation as for the Jacobian, relative to `P`'s scale
    /// `mass |gravity| length` (the bound on `g` used throughout).
    #[test]
    fn gravity_is_the_gradient_of_potential_energy((robot, state) in robot_and_state()) {
        let model = model_of(&robot)?;
        let scale = scales(&robot, &model);
        let mut data = Data::new(&model);
        let q = &state.q;
        let g = algorithm::gravity(&model, &mut data, q).clone();
        let gradient: Vec<f64> = (0..model.dof())
            .map(|i| {
                let mut at = q.clone();
                at[i] = q[i] + H;
                let plus = potential(&model, &mut data, &at);
                at[i] = q[i] - H;
                let minus = potential(&model, &mut data, &at);
                (plus - minus) / (2.0 * H)
            })
            .collect();
        assert_close("g vs dP/dq", g.as_slice(), &gradient, FINITE_DIFFERENCE * scale.gravity)?;
    }

    /// Power balance along a trajectory without wrench: `qd . (tau - g) = d/dt (qd^T M qd / 2)`.
    #[test]
    fn power_is_the_rate_of_kinetic_energy((robot, path) in robot_and_trajectory()) {
        let model = model_of(&robot)?;
        let mut data = Data::new(&model);
        // Prismatic positions stay within 0.55 m of zero (centre 0.4, amplitude 0.15).
        let energy = 0.5 * inertia_scale(&model, 0.55) * path.speed().powi(2);
        let tol = FINITE_DIFFERENCE * (1.0 + 2.0 * path.max_frequency()).powi(3) * energy;
        for step in 0..4 {
            let t = 0.53 * step as f64;
            let (q, qd, qdd) = (path.q(t), path.qd(t), path.qdd(t));
            let tau = algorithm::rnea(&model, &mut data, &q, &qd, &qdd, &[0.0; 6]).clone();
            let g = algorithm::gravity(&model, &mut data, &q).clone();
            let power = VecN::from_column_slice(&qd).dot(&(tau - g));
            let plus = kinetic_energy(&model, &mut data, &path.q(t + H), &path.qd(t + H));
            let minus = kinetic_energy(&model, &mut data, &path.q(t - H), &path.qd(t - H));
            let rate = (plus - minus) / (2.0 * H);
            assert_close(&format!("qd . (tau - g) vs dT/dt at t = {t} s"), &[power], &[rate], tol)?;
        }
    }
}

proptest! {
    // Each case simulates a few hundred samples: fewer cases than the kernel checks.
    #![proptest_config(ProptestConfig { cases: 32, ..ProptestConfig::default() })]

    /// Small reachable drawings (1 to 5 cm, within 12 cm of a good pose) keep the closed-loop
    /// pen within the run's tracking tolerance, every sample, and end where the path ends.
    #[test]
    fn reachable_drawings_stay_within_the_tracking_tolerance(shape in small_shape()) {
        let start = format!("joints = {:?}", pen_on_the_origin());
        let text = whiteboard_scenario(&start, &shape.to_toml());
        let scenario = parse(&text)?;
        let task = &scenario.task;
        let tolerance = task.tracking_tolerance;
        let mut worst = 0.0f64;
        let summary = simulate(task, |sample| {
            worst = worst.max(sample.tracking_error);
            ControlFlow::Continue(())
        })
        .map_err(|e| TestCaseError::fail(format!("run failed: {e}\n{text}")))?;
        prop_assert!(summary.samples >= 2 && summary.samples <= 2000, "{} samples", summary.samples);
        prop_assert!(worst < tolerance, "tracking error {worst:e} m >= {tolerance:e} m\n{text}");
        prop_assert_eq!(summary.max_tracking_error, worst);
        prop_assert!(summary.end_error < tolerance, "end error {:e} m\n{}", summary.end_error, text);
    }
}

/// The simulation's fuzzing finds (`fuzz/regressions/simulate/`, scenario files), read and
/// simulated as the fuzz target does (`fuzz/fuzz_targets/simulate.rs`, same checks): each is
/// refused with an error, or runs to a summary with finite statistics, every sample it hands
/// over finite and in time order; never a panic.
#[test]
fn simulation_fuzz_finds_are_refused_or_run() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let mut files = 0;
    for entry in std::fs::read_dir(root.join("fuzz/regressions/simulate")).unwrap() {
        let path = entry.unwrap().path();
        let what = path.display().to_string();
        let text = std::fs::read_to_string(&path).unwrap();
        files += 1;
        let Ok(scenario) = Scenario::from_str(&text, "found.toml", &root.join("examples"), "found") else {
            continue;
        };
        // As the fuzz target: only small runs are simulated.
        if scenario.task.schedule.sample_count() > 2000 {
            continue;
        }
        let finite = |values: &[f64]| values.iter().all(|x| x.is_finite());
        let mut last_time = f64::NEG_INFINITY;
        let result = simulate(&scenario.task, |sample| {
            assert!(
                sample.time >= last_time,
                "{what}: time went back at sample {}",
                sample.index
            );
            last_time = sample.time;
            assert!(
                finite(sample.q) && finite(sample.qd) && finite(sample.qdd) && finite(sample.tau),
                "{what}: sample {} not finite",
                sample.index
            );
            ControlFlow::Continue(())
        });
        if let Ok(summary) = result {
            for stats in [&summary.torque, &summary.velocity, &summary.position] {
                let all = [stats.max.clone(), stats.min.clone(), stats.mean(), stats.rms()].concat();
                assert!(finite(&all), "{what}: statistics not finite");
            }
            assert!(summary.max_tracking_error.is_finite(), "{what}");
        }
    }
    assert!(files >= 1);
}
