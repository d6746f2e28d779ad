//! `scriber export`: the scenario's checked motion for a real robot.
//!
//! The run is `scriber draw`'s (the same simulation, any timing, the fastest too); a motion
//! the verdict finds infeasible is refused, with the verdict, unless `--allow-infeasible`.
//! The trajectory is written at the run's own samples, or resampled ([`resample`]) at
//! `--rate` (for `urscript`, the controller's rate by default), as one of:
//! [`urscript`] (a UR program), [`ros2`] (a JointTrajectory as YAML) or [`csv`]. The file is
//! replaced as a whole (written beside it, then renamed).
//!
//! **Joint angles on a UR controller.** scriber's catalog UR arms use Universal Robots' own
//! DH tables, whose joint angles are the controller's (and the ROS driver's): `urscript`
//! accepts a robot whose DH table is a catalog UR arm's (a `[tool]` may be added), and
//! refuses any other (a robot file, a URDF) unless `--assume-ur-angles` says its angles are
//! the controller's.

pub mod csv;
pub mod resample;
pub mod ros2;
pub mod urscript;

use crate::cli::{ExportArgs, ExportFormat, UrController};
use crate::output::run::DrawRun;
use crate::output::write_atomic;
use anyhow::{bail, Result};
use resample::{resample, State};
use scriber::algorithm;
use scriber::catalog;
use scriber::model::{Data, Model};
use scriber::task::ik::{settle_onto, SolveScratch};
use scriber::task::scenario::{Override, Scenario};
use scriber::task::simulate::{simulate, Task};
use std::ops::ControlFlow;
use std::process::ExitCode;
use std::time::Instant;

pub fn run(args: &ExportArgs) -> Result<ExitCode> {
    let overrides = args
        .set
        .iter()
        .map(|o| Override::parse(o))
        .collect::<scriber::error::Result<Vec<_>>>()?;
    if let Some(rate) = args.rate {
        if !(rate.is_finite() && rate > 0.0 && rate <= scriber::limits::MAX_RATE_HZ) {
            bail!(
                "--rate: must be > 0 and at most {} Hz, got {rate}",
                scriber::limits::MAX_RATE_HZ
            );
        }
    }
    let scenario = Scenario::load_with(&args.scenario, &overrides)?;
    let task = &scenario.task;
    if args.format == ExportFormat::Urscript {
        check_ur_angles(&task.model, args.assume_ur_angles)?;
    }
    let started = Instant::now();
    let mut samples = Vec::with_capacity(task.schedule.sample_count());
    let summary = simulate(task, |s| {
        samples.push(State {
            time: s.time,
            q: s.q.to_vec(),
            qd: s.qd.to_vec(),
            qdd: s.qdd.to_vec(),
            pen_down: s.pen_down,
        });
        ControlFlow::Continue(())
    })?;
    let run = DrawRun::new(&scenario, summary, started.elapsed().as_secs_f64());
    if !run.summary.violations.is_empty() && !args.allow_infeasible {
        for line in run.verdict_lines() {
            eprintln!("{line}");
        }
        eprintln!(
            "error: not exported: the motion breaks {} limit(s) (see the verdict above); --allow-infeasible writes it anyway",
            run.summary.violations.len()
        );
        return Ok(ExitCode::from(1));
    }
    let rate = match (args.format, args.rate) {
        (_, Some(rate)) => Some(rate),
        (ExportFormat::Urscript, None) => Some(controller_rate(args.controller)),
        _ => None,
    };
    let states = match rate {
        Some(rate) => {
            let count = run.summary.duration * rate;
            if count > scriber::limits::MAX_TOTAL_SAMPLES as f64 {
                bail!(
                    "--rate: {rate} Hz over the run's {:.3} s would be {count:.0} states, more than the limit of {}: \
                     give a lower rate",
                    run.summary.duration,
                    scriber::limits::MAX_TOTAL_SAMPLES
                );
            }
            resample(&samples, rate)
        }
        None => samples,
    };
    let comments = comments(&run, rate);
    let text = match args.format {
        ExportFormat::Csv => {
            let mut text: String = comments.iter().map(|c| format!("# {c}\n")).collect();
            text.push_str(&csv::trajectory(&task.model, &states));
            text
        }
        ExportFormat::Ros2Yaml => ros2::joint_trajectory(&comments, &joint_names(&task.model), &states),
        ExportFormat::Urscript => {
            let period = 1.0 / rate.expect("urscript has a rate");
            ur_program(task, &comments, &states, period)?
        }
    };
    write_atomic(&args.out, text.as_bytes())?;
    eprintln!(
        "wrote {} ({} states{}, {:.3} s; {})",
        args.out.display(),
        states.len(),
        rate.map(|r| format!(" at {r} Hz")).unwrap_or_default(),
        states.last().map_or(0.0, |s| s.time),
        run.headline
    );
    Ok(ExitCode::SUCCESS)
}

/// The control rate of a UR controller, Hz.
pub fn controller_rate(controller: UrController) -> f64 {
    match controller {
        UrController::ESeries => 500.0,
        UrController::Cb3 => 125.0,
    }
}

/// Refuses a robot whose joint angles are not known to be a UR controller's.
fn check_ur_angles(model: &Model, assumed: bool) -> Result<()> {
    if assumed || is_catalog_ur(model) {
        return Ok(());
    }
    let known = UR_ARMS;
    bail!(
        "--to urscript: the joint angles of {} are not known to be a UR controller's: scriber knows them for \
         its catalog UR arms ({}), whose DH tables are Universal Robots' own; if this robot's angles are the \
         controller's (its zero pose and joint directions the same), say so with --assume-ur-angles",
        model.name(),
        known.join(", ")
    )
}

/// The catalog arms with Universal Robots' own DH tables (`ur3-report` is the founding
/// report's table, with other offsets and lengths: not the controller's angles).
const UR_ARMS: [&str; 7] = ["ur3", "ur3e", "ur5", "ur5e", "ur10", "ur10e", "ur16e"];

/// Whether `model`'s DH table is a catalog UR arm's (its tool aside).
fn is_catalog_ur(model: &Model) -> bool {
    if !UR_ARMS.contains(&model.name()) {
        return false;
    }
    let (Some(ours), Ok(theirs)) = (model.description(), catalog::load(model.name())) else {
        return false;
    };
    let Some(theirs) = theirs.description().cloned() else {
        return false;
    };
    ours.joints.len() == theirs.joints.len()
        && ours
            .joints
            .iter()
            .zip(&theirs.joints)
            .all(|(a, b)| (a.a, a.alpha, a.d, a.theta) == (b.a, b.alpha, b.d, b.theta))
}

/// Joint names for ROS: a catalog UR arm's are the ROS driver's; otherwise the model's.
fn joint_names(model: &Model) -> Vec<String> {
    if is_catalog_ur(model) && model.dof() == 6 {
        return [
            "shoulder_pan_joint",
            "shoulder_lift_joint",
            "elbow_joint",
            "wrist_1_joint",
            "wrist_2_joint",
            "wrist_3_joint",
        ]
        .map(String::from)
        .to_vec();
    }
    model.joints().iter().map(|j| j.name.clone()).collect()
}

/// The header lines every format carries: what was run and what the verdict said.
fn comments(run: &DrawRun, rate: Option<f64>) -> Vec<String> {
    let (scenario, summary) = (run.scenario, &run.summary);
    let mut lines = vec![
        format!(
            "scriber {} export of scenario {} on {}",
            env!("CARGO_PKG_VERSION"),
            scenario.name,
            summary.robot
        ),
        format!(
            "{:.3} s, {}, pressing {} N",
            summary.duration,
            match rate {
                Some(rate) => format!("resampled at {rate} Hz (cubic Hermite between the run's samples)"),
                None => format!("the run's {} samples", summary.samples),
            },
            scenario.task.contact.force
        ),
        format!("verdict: {}", run.headline),
    ];
    let (torque, speed) = (summary.torque_utilisation(), summary.speed_utilisation());
    let percent = |x: Option<f64>| x.map_or("-".to_string(), |x| format!("{:.1}%", 100.0 * x));
    for j in 0..summary.rated.len() {
        lines.push(format!(
            "joint {}: peak torque {} of its rating, peak speed {} of its limit",
            j + 1,
            percent(torque[j]),
            percent(speed[j])
        ));
    }
    lines
}

/// The UR program of the trajectory `states` at the control `period`.
fn ur_program(task: &Task, comments: &[String], states: &[State], period: f64) -> Result<String> {
    let model = &task.model;
    let tool = model.description().and_then(|d| d.tool.clone());
    let (tcp, payload) = match &tool {
        Some(tool) => {
            let rotation = nalgebra::Rotation3::from_euler_angles(tool.rpy[0], tool.rpy[1], tool.rpy[2]);
            let axis = rotation.scaled_axis();
            let xyz = nalgebra::Vector3::from(tool.xyz);
            let com = xyz + rotation * nalgebra::Vector3::from(tool.com);
            (
                [xyz.x, xyz.y, xyz.z, axis.x, axis.y, axis.z],
                (tool.mass > 0.0).then_some((tool.mass, [com.x, com.y, com.z])),
            )
        }
        None => ([0.0; 6], None),
    };
    let clearance = task
        .path
        .segments
        .iter()
        .filter_map(|s| match s {
            scriber::task::drawing::Segment::PenUp { start, end } => Some(start[2].max(end[2])),
            _ => None,
        })
        .fold(0.0, f64::max);
    let clearance = if clearance > 0.0 { clearance } else { 0.01 };
    let first = &states[0].q;
    let last = &states[states.len() - 1].q;
    let approach = lifted(task, first, clearance)?;
    let retract = lifted(task, last, clearance)?;
    // The wall frame: x along the wall's right, z into the wall (-normal).
    let wall = &task.wall;
    let z = -wall.normal;
    let x = wall.right;
    let y = z.cross(&x);
    let rotation = nalgebra::Rotation3::from_matrix_unchecked(nalgebra::Matrix3::from_columns(&[x, y, z]));
    let axis = rotation.scaled_axis();
    let p = wall.point;
    Ok(urscript::program(&urscript::Program {
        name: "scriber_drawing",
        comments,
        tcp,
        payload,
        approach: &approach,
        retract: &retract,
        wall_frame: [p.x, p.y, p.z, axis.x, axis.y, axis.z],
        force: task.contact.force,
        period,
        states,
    }))
}

/// Joints that put the TCP `height` off the wall from where `q` puts it, with the same
/// orientation (Newton steps of the task's damped solve).
fn lifted(task: &Task, q: &[f64], height: f64) -> Result<Vec<f64>> {
    let model = &task.model;
    let mut data = Data::new(model);
    let mut scratch = SolveScratch::new(model.dof());
    let start = *algorithm::forward_kinematics(model, &mut data, q);
    let target = start.translation + task.wall.normal * height;
    let mut q = q.to_vec();
    if settle_onto(
        model,
        &task.solve,
        &mut q,
        &target,
        &start.rotation,
        50,
        1e-10,
        &mut data,
        &mut scratch,
    ) {
        return Ok(q);
    }
    bail!(
        "cannot find the joints {height} m above the wall from the drawing's end: the arm cannot lift the pen there"
    )
}
