//! Arms with more than six joints: the null-space term, joint limits along a drawing, and
//! the start pose's inverse kinematics, on a Franka Panda (`tests/data/panda_mdh.toml`).

use nalgebra::{DMatrix, DVector, Vector6};
use scriber::math::Jacobian;
use scriber::model::robot_file;
use scriber::task::ik::{self, DampedSolve, IkTarget, SolveScratch};
use scriber::task::redundancy::{joint_limit_margins, worst_joint_limit_margin, NullSpace};
use scriber::task::scenario::Scenario;
use scriber::task::simulate::simulate;
use scriber::task::summary::{Summary, ViolationKind};
use scriber::{algorithm, catalog, Data, Model};
use std::ops::ControlFlow;
use std::path::{Path, PathBuf};

fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(name)
}

fn panda() -> Model {
    robot_file::load(&data("panda_mdh.toml")).unwrap()
}

/// A Panda pose away from singularities, inside every limit.
const POSE: [f64; 7] = [0.3, -0.4, 0.2, -2.0, 0.4, 1.8, 0.6];

fn jacobian(model: &Model, q: &[f64]) -> Jacobian {
    let mut data = Data::new(model);
    algorithm::jacobian(model, &mut data, q).clone()
}

/// The orthogonal projector on the null space of `j`, from nalgebra's SVD (independent of
/// the Gram-matrix solve under test).
fn null_projector(j: &Jacobian) -> DMatrix<f64> {
    let n = j.ncols();
    let j = DMatrix::from_column_slice(6, n, j.as_slice());
    let pinv = j.clone().pseudo_inverse(1e-12).unwrap();
    DMatrix::identity(n, n) - pinv * j
}

#[test]
fn panda_file_loads_with_its_home_and_limits() {
    let model = panda();
    assert_eq!(model.dof(), 7);
    let home = model.home();
    assert_eq!(home[3], -3.0 * std::f64::consts::FRAC_PI_4);
    assert_eq!(model.joints()[5].limits, Some([-0.0175, 3.7525]));
    // Franka's published flange height at q = 0: 0.333 + 0.316 + 0.384 - 0.107 (the wrist
    // folds back down), 0.088 forward of the base axis, then the hand's 0.1034 downwards.
    let mut d = Data::new(&model);
    let tcp = algorithm::forward_kinematics(&model, &mut d, &[0.0; 7]).translation;
    let expected = [0.088, 0.0, 0.333 + 0.316 + 0.384 - 0.107 - 0.1034];
    for k in 0..3 {
        assert!((tcp[k] - expected[k]).abs() < 1e-12, "{tcp:?} vs {expected:?}");
    }
}

#[test]
fn home_in_degrees_equals_home_in_radians_and_outside_the_limits_is_an_error() {
    let text = std::fs::read_to_string(data("panda_mdh.toml")).unwrap();
    let start = text.find("home = [").unwrap();
    let end = start + text[start..].find('\n').unwrap();
    let with = |line: &str| format!("{}{line}{}", &text[..start], &text[end..]);
    let degrees =
        robot_file::model_from_str(&with("home_deg = [0, -45, 0, -135, 0, 90, 45]"), "p.toml").unwrap();
    for (a, b) in degrees.home().iter().zip(panda().home()) {
        assert!((a - b).abs() < 1e-15, "{a} vs {b}");
    }
    let err = robot_file::model_from_str(&with("home_deg = [0, -45, 0, 0, 0, 90, 45]"), "p.toml")
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("p.toml") && err.contains("joint 4") && err.contains("home"),
        "{err}"
    );
    let err = robot_file::model_from_str(&with("home = [0.0, 0.1]"), "p.toml")
        .unwrap_err()
        .to_string();
    assert!(err.contains("home") && err.contains("expected 7"), "{err}");
    // Without a home: the middle of the limits.
    let plain = robot_file::model_from_str(&with(""), "p.toml").unwrap();
    assert!((plain.home()[3] - 0.5 * (-3.0718 - 0.0698)).abs() < 1e-15);
    assert!((plain.home()[5] - 0.5 * (-0.0175 + 3.7525)).abs() < 1e-15);
    assert_eq!(catalog::load("ur5e").unwrap().home(), vec![0.0; 6]);
}

/// A null-space gain too high for the sampling rate is refused, naming the key.
#[test]
fn a_null_space_gain_that_would_overshoot_is_refused() {
    let text = std::fs::read_to_string(data("whiteboard_panda_mdh.toml")).unwrap();
    let panda = panda();
    let stiffness = NullSpace::default().stiffness(&panda);
    // Joint 4 has the narrowest range: limit_weight / h^2 + posture_weight.
    let h4 = 0.5 * (3.0718 - 0.0698);
    assert!((stiffness - (1.0 / (h4 * h4) + 0.1)).abs() < 1e-12, "{stiffness}");
    let gain = 1.01 / (stiffness * 0.01); // 100 Hz
    let bad = text.replace("[solver]\n", &format!("[solver]\nnull_space_gain = {gain}\n"));
    let err = Scenario::from_str(&bad, "fast.toml", &data(""), "fast")
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("fast.toml") && err.contains("solver.null_space_gain"),
        "{err}"
    );
    let fine = text.replace(
        "[solver]\n",
        &format!("[solver]\nnull_space_gain = {}\n", 0.9 * gain / 1.01),
    );
    assert!(Scenario::from_str(&fine, "fine.toml", &data(""), "fine").is_ok());
}

/// A robot file written back out keeps its home and reads back to the same model.
#[test]
fn a_written_robot_file_keeps_its_home() {
    let model = panda();
    let text = robot_file::model_to_toml(&model).unwrap();
    assert!(text.contains("home = ["), "{text}");
    let back = robot_file::model_from_str(&text, "written.toml").unwrap();
    assert_eq!(back, model);
    assert_eq!(back.given_home(), Some(model.home().as_slice()));
}

/// `qd = J^+ (xd - J z) + z` must still give `J qd = xd`, and differ from the minimum-norm
/// rates by exactly the null-space projection of `z`.
#[test]
fn null_space_motion_does_not_disturb_the_task() {
    let model = panda();
    let j = jacobian(&model, &POSE);
    let xd = Vector6::new(0.01, -0.02, 0.015, 0.05, -0.03, 0.02);
    let z = [0.4, -0.3, 0.25, 0.1, -0.5, 0.2, 0.35];
    let solve = DampedSolve::default();
    let (mut plain, mut with) = (vec![0.0; 7], vec![0.0; 7]);
    let info = solve.solve(&j, &xd, &mut plain, &mut SolveScratch::new(7));
    assert!(info.sigma_min > 0.05, "a regular pose: {info:?}");
    solve.solve_with_null_space(&j, &xd, &z, &mut with, &mut SolveScratch::new(7));
    let achieved = &j * DVector::from_column_slice(&with);
    for r in 0..6 {
        assert!(
            (achieved[r] - xd[r]).abs() < 1e-12,
            "row {r}: {} vs {}",
            achieved[r],
            xd[r]
        );
    }
    let projected = null_projector(&j) * DVector::from_column_slice(&z);
    let added = DVector::from_column_slice(&with) - DVector::from_column_slice(&plain);
    assert!(
        projected.norm() > 0.1,
        "the test needs a real null-space component"
    );
    assert!(
        (&added - &projected).norm() < 1e-10,
        "added {added:?} vs (I - J^+ J) z {projected:?}"
    );
}

/// The gradient matches central differences of `H`, and the null-space rates descend `H`
/// at the rate `-gain |P grad H|^2` (`P` the null-space projector) without moving the TCP.
#[test]
fn null_space_term_descends_its_objective() {
    let model = panda();
    let settings = NullSpace::default();
    let posture = model.home();
    let mut gradient = vec![0.0; 7];
    settings.gradient(&model, &posture, &POSE, &mut gradient);
    let h = 1e-6;
    for i in 0..7 {
        let (mut plus, mut minus) = (POSE, POSE);
        plus[i] += h;
        minus[i] -= h;
        let numeric = (settings.objective(&model, &posture, &plus)
            - settings.objective(&model, &posture, &minus))
            / (2.0 * h);
        // H is quadratic: central differences are exact but for round-off (~1e-16 / h).
        assert!(
            (numeric - gradient[i]).abs() < 1e-8,
            "joint {}: {numeric} vs {}",
            i + 1,
            gradient[i]
        );
    }
    let j = jacobian(&model, &POSE);
    let mut z = vec![0.0; 7];
    settings.motion(&model, &posture, &POSE, &mut z);
    let mut qd = vec![0.0; 7];
    DampedSolve::default().solve_with_null_space(
        &j,
        &Vector6::zeros(),
        &z,
        &mut qd,
        &mut SolveScratch::new(7),
    );
    let p_grad = null_projector(&j) * DVector::from_column_slice(&gradient);
    let rate: f64 = gradient.iter().zip(&qd).map(|(g, v)| g * v).sum();
    let expected = -settings.gain * p_grad.norm_squared();
    assert!(
        expected < -1e-4,
        "the pose must leave something to descend: {expected}"
    );
    assert!(
        (rate - expected).abs() < 1e-10 * expected.abs(),
        "dH/dt {rate} vs {expected}"
    );
    // A small step along the rates lowers H by about that rate times the step.
    let dt = 1e-4;
    let moved: Vec<f64> = POSE.iter().zip(&qd).map(|(q, v)| q + v * dt).collect();
    let drop = settings.objective(&model, &posture, &moved) - settings.objective(&model, &posture, &POSE);
    assert!(
        drop < 0.0 && (drop - expected * dt).abs() < 1e-3 * (expected * dt).abs(),
        "{drop} vs {}",
        expected * dt
    );
    let tcp_rate = &j * DVector::from_column_slice(&qd);
    assert!(tcp_rate.norm() < 1e-12, "the TCP moved: {tcp_rate:?}");
}

fn whiteboard(guess: Option<&str>) -> Scenario {
    let mut text = std::fs::read_to_string(data("whiteboard_panda_mdh.toml")).unwrap();
    if let Some(guess) = guess {
        text = text.replace(
            "on_wall = true\n",
            &format!("on_wall = true\nguess_deg = {guess}\n"),
        );
    }
    Scenario::from_str(&text, "whiteboard_panda_mdh.toml", &data(""), "whiteboard").unwrap()
}

fn run(scenario: &Scenario) -> Summary {
    simulate(&scenario.task, |_| ControlFlow::Continue(())).unwrap()
}

fn report(label: &str, model: &Model, summary: &Summary) {
    let margins: Vec<String> = joint_limit_margins(model, summary)
        .iter()
        .map(|m| format!("{:.4}", m.unwrap()))
        .collect();
    println!(
        "{label}: joint-limit margins [{}] rad, worst {:?}",
        margins.join(", "),
        worst_joint_limit_margin(model, summary)
    );
}

/// A start with joint 7 at 150 deg, 0.28 rad from its limit (the guess holds the pen turned
/// about its axis): the minimum-norm rates carry joint 7 past the limit, which is reported
/// naming the joint, time and segment; the null-space term keeps every joint inside.
#[test]
fn panda_near_a_limit_stays_inside_with_the_null_space_term_only() {
    let scenario = whiteboard(Some("[0, -15, 0, -80, 0, 150, 150]"));
    let model = &scenario.task.model;
    assert!(scenario.task.null_space.is_some(), "on by default");
    let with = run(&scenario);
    report("near a limit, null space on", model, &with);
    assert!(with.violations.is_empty(), "{:?}", with.violations);
    let (_, worst_with) = worst_joint_limit_margin(model, &with).unwrap();
    assert!(worst_with > 0.05, "worst margin {worst_with}");

    let mut minimum_norm = scenario.clone();
    minimum_norm.task.null_space = None;
    let without = run(&minimum_norm);
    report("near a limit, null space off", model, &without);
    let limit = without
        .violations
        .iter()
        .find(|v| v.kind == ViolationKind::PositionLimit)
        .expect("joint 7 passes its limit");
    assert_eq!(limit.joint, 7);
    assert_eq!(limit.limit, 2.8973);
    assert!(limit.segment >= 1 && limit.time > 0.0);
    assert!(
        limit.describe().contains("joint 7 first at t = "),
        "{}",
        limit.describe()
    );
    let (joint, worst_without) = worst_joint_limit_margin(model, &without).unwrap();
    assert_eq!(joint, 7);
    assert!(worst_without < 0.0 && worst_without < worst_with);
    // The pen follows the board just as well either way: the extra motion is in the null space.
    assert!(with.max_tracking_error < 1e-4 && without.max_tracking_error < 1e-4);
}

/// From the robot's home posture: inside every limit with or without the term; the term
/// keeps the joints the task leaves free nearer mid-range (joints 1, 3, 5 and 7 swing less).
#[test]
fn panda_from_home_stays_inside_its_limits() {
    let scenario = whiteboard(None);
    let model = &scenario.task.model;
    let with = run(&scenario);
    let mut minimum_norm = scenario.clone();
    minimum_norm.task.null_space = None;
    let without = run(&minimum_norm);
    report("from home, null space on", model, &with);
    report("from home, null space off", model, &without);
    assert!(with.violations.is_empty() && without.violations.is_empty());
    let (a, b) = (
        joint_limit_margins(model, &with),
        joint_limit_margins(model, &without),
    );
    for i in [0, 4, 6] {
        assert!(
            a[i].unwrap() > b[i].unwrap() + 0.2,
            "joint {}: {:?} vs {:?}",
            i + 1,
            a[i],
            b[i]
        );
    }
}

/// Six joints have no null space: the term must change nothing, to the last bit.
#[test]
fn six_joint_runs_are_identical_with_and_without_the_term() {
    let mut with = Scenario::report();
    with.task.null_space = Some(NullSpace::default());
    let mut without = Scenario::report();
    without.task.null_space = None;
    assert_eq!(run(&with), run(&without));
}

/// Inverse kinematics returns the solution nearest the guess: from a guess near a known
/// solution it lands no farther from the guess than that solution is (the null-space pull
/// slides it along its family of solutions towards the guess), inside the limits, on target.
/// On the Panda (7 joints) and on a UR5e (6 joints, free to turn about the pen).
#[test]
fn ik_returns_the_solution_nearest_the_guess() {
    let ur5e_pose = [0.3, -1.2, 1.4, -1.7, -1.4, 0.2];
    for (model, pose) in [
        (panda(), POSE.to_vec()),
        (catalog::load("ur5e").unwrap(), ur5e_pose.to_vec()),
    ] {
        let name = model.name().to_string();
        let mut d = Data::new(&model);
        let tcp = *algorithm::forward_kinematics(&model, &mut d, &pose);
        let target = IkTarget {
            position: tcp.translation,
            tool_axis: tcp.rotation.column(2).into_owned(),
        };
        let guess: Vec<f64> = pose
            .iter()
            .zip([0.1, -0.08, 0.12, 0.05, -0.1, 0.07, 0.09])
            .map(|(q, e)| q + e)
            .collect();
        let q = ik::solve_position_and_axis(&model, &target, &guess).unwrap();
        let reached = algorithm::forward_kinematics(&model, &mut d, &q);
        assert!((reached.translation - target.position).norm() < 1e-8, "{name}");
        assert!(
            (reached.rotation.column(2) - target.tool_axis).norm() < 1e-8,
            "{name}"
        );
        for (i, joint) in model.joints().iter().enumerate() {
            let [lo, hi] = joint.limits.unwrap();
            assert!(q[i] >= lo && q[i] <= hi, "{name}: joint {} at {}", i + 1, q[i]);
        }
        let distance = |a: &[f64]| {
            a.iter()
                .zip(&guess)
                .map(|(x, y)| (x - y).powi(2))
                .sum::<f64>()
                .sqrt()
        };
        assert!(
            distance(&q) <= distance(&pose),
            "{name}: {} from the guess, the known solution {}",
            distance(&q),
            distance(&pose)
        );
    }
}

#[test]
fn ik_failure_says_which_start_came_closest_and_whether_limits_blocked_it() {
    let model = panda();
    let far = IkTarget {
        position: nalgebra::Vector3::new(2.0, 0.0, 0.5),
        tool_axis: nalgebra::Vector3::x(),
    };
    let err = ik::solve_position_and_axis(&model, &far, &model.home())
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("of 32 starts the closest was") && err.contains("residual"),
        "{err}"
    );
    assert!(err.contains("out of reach"), "{err}");
    // Every joint held within 0.05 rad of home: a point 0.2 m away is out of the limits'
    // reach, though the arm could get there.
    let text = std::fs::read_to_string(data("panda_mdh.toml")).unwrap();
    let home = model.home();
    let mut joint = 0;
    let tight: String = text
        .lines()
        .map(|line| {
            if line.starts_with("limits = ") {
                joint += 1;
                let h = home[joint - 1];
                format!("limits = [{}, {}]\n", h - 0.05, h + 0.05)
            } else {
                format!("{line}\n")
            }
        })
        .collect();
    let tight = robot_file::model_from_str(&tight, "tight.toml").unwrap();
    let mut d = Data::new(&tight);
    let tcp = *algorithm::forward_kinematics(&tight, &mut d, &home);
    let near = IkTarget {
        position: tcp.translation + nalgebra::Vector3::new(0.2, 0.0, 0.0),
        tool_axis: tcp.rotation.column(2).into_owned(),
    };
    let err = ik::solve_position_and_axis(&tight, &near, &home)
        .unwrap_err()
        .to_string();
    println!("{err}");
    assert!(
        err.contains("limits blocked it") && err.contains("were held at their limits"),
        "{err}"
    );
}

/// `H(q)` and its gradient by hand on a three-joint arm with an off-centre range ([0, 2]:
/// middle 1, half-width 1), a wide one ([-1, 3]: middle 1, half-width 2) and one of zero
/// width ([0.5, 0.5]), which is no range to stay in the middle of and adds only the posture
/// term; weights other than 1 so that each one's place in the sum shows.
#[test]
fn the_objective_and_its_gradient_equal_their_hand_computed_values() {
    let mut robot = crate::common::robots::rpr_description(scriber::model::dh::Convention::Standard);
    robot.joints[0].limits = Some([0.0, 2.0]);
    robot.joints[1].limits = Some([-1.0, 3.0]);
    robot.joints[2].limits = Some([0.5, 0.5]);
    let model = robot.to_model().unwrap();
    let settings = NullSpace {
        gain: 2.0,
        limit_weight: 3.0,
        posture_weight: 0.5,
    };
    let posture = [0.2, 0.1, 0.5];
    let q = [1.5, 2.0, 0.5];
    // Limits: 3/2 ((1.5 - 1) / 1)^2 + 3/2 ((2 - 1) / 2)^2 = 0.375 + 0.375; posture:
    // 0.25 (1.3^2 + 1.9^2 + 0).
    let expected = 0.375 + 0.375 + 0.25 * (1.3f64.powi(2) + 1.9f64.powi(2));
    let h = settings.objective(&model, &posture, &q);
    assert!((h - expected).abs() < 1e-15, "{h} vs {expected}");
    let mut g = [0.0; 3];
    settings.gradient(&model, &posture, &q, &mut g);
    // 0.5 (q - posture) + 3 (q - middle) / half^2.
    let expected = [0.5 * 1.3 + 3.0 * 0.5, 0.5 * 1.9 + 3.0 * 1.0 / 4.0, 0.0];
    for k in 0..3 {
        assert!(
            (g[k] - expected[k]).abs() < 1e-15,
            "joint {}: {} vs {}",
            k + 1,
            g[k],
            expected[k]
        );
    }
    let mut z = [0.0; 3];
    settings.motion(&model, &posture, &q, &mut z);
    assert_eq!(z, [-2.0 * g[0], -2.0 * g[1], -2.0 * g[2]]);
}
