//! The fastest timing (`timing.fastest = true`) in full runs: a 32-chord circle and a square
//! on a UR5e whiteboard, pressing 8 N with friction, full dynamics. The simulation judges
//! the timing: every sample within every limit (times the safety factor), some limit within
//! 1% of binding, and a copy 1% faster breaks one.

use scriber::task::fastest::Limit;
use scriber::task::scenario::{Override, Scenario};
use scriber::task::simulate::simulate;
use scriber::task::summary::Summary;
use std::ops::ControlFlow;
use std::path::Path;

const BOARD: &str = r#"
name = "fastest-board"
robot = "ur5e"
dynamics = "full"
[start]
on_wall = true
guess_deg = [0, -100, 100, -90, -90, 0]
[wall]
point = [-0.55, -0.13, 0.45]
normal = [1.0, 0.0, 0.0]
up = [0.0, 0.0, 1.0]
[[drawing.shapes]]
shape = "polygon"
radius = 0.06
sides = 32
[[drawing.shapes]]
shape = "rectangle"
corner = [-0.04, -0.19]
width = 0.08
height = 0.06
[timing]
speed = 0.05
acceleration = 0.2
rate = 200
corners = "blend"
fastest = true
[contact]
force = 8.0
friction = 0.3
[solver]
method = "closed-loop"
position_gain = 20.0
orientation_gain = 20.0
tracking_tolerance = 0.0005
"#;

fn board(set: &[&str]) -> scriber::error::Result<Scenario> {
    let set: Vec<Override> = set.iter().map(|s| Override::parse(s).unwrap()).collect();
    Scenario::from_str_with(BOARD, "board.toml", Path::new("."), "board", &set)
}

fn run(scenario: &Scenario) -> Summary {
    simulate(&scenario.task, |_| ControlFlow::Continue(())).unwrap()
}

/// The largest share of any speed limit, acceleration limit or rating in a run.
fn largest_share(summary: &Summary) -> f64 {
    [
        summary.speed_utilisation(),
        summary.acceleration_utilisation(),
        summary.torque_utilisation(),
    ]
    .iter()
    .flatten()
    .flatten()
    .copied()
    .fold(0.0, f64::max)
}

/// At safety 1 the run breaks no limit (it would pass `--strict`), some limit is within 1%
/// of binding, and the run is faster than the scenario's own timing; a copy of the profile
/// with every speed 1% higher breaks a limit: the timing is tight, not merely safe.
#[test]
fn the_fastest_timing_keeps_every_limit_and_is_tight() {
    let scenario = board(&[]).unwrap();
    let fastest = scenario.fastest.as_ref().expect("timing.fastest = true");
    let summary = run(&scenario);
    assert!(summary.violations.is_empty(), "{:?}", summary.violations);
    assert!(fastest.within);
    let share = largest_share(&summary);
    assert!((0.99..=1.0).contains(&share), "largest share {share}");
    assert!(
        fastest.duration() < 0.2 * fastest.reference_duration,
        "{} s against {} s",
        fastest.duration(),
        fastest.reference_duration
    );
    assert_eq!(summary.duration, fastest.duration());

    let mut faster = scenario.clone();
    faster.task.schedule = fastest.scaled(1.01).unwrap();
    let faster_run = run(&faster);
    assert!((faster_run.duration - fastest.duration() / 1.01).abs() < 1e-9);
    assert!(!faster_run.violations.is_empty(), "1% faster broke nothing");
}

/// A safety factor scales every limit: at 0.8 no share passes 0.8, one reaches 0.79, and
/// the drawing takes longer than at 1.
#[test]
fn the_safety_factor_scales_every_limit() {
    let full = board(&[]).unwrap();
    let safe = board(&["timing.safety=0.8"]).unwrap();
    let share = largest_share(&run(&safe));
    assert!((0.79..=0.8).contains(&share), "largest share {share}");
    let (t_full, t_safe) = (full.fastest.unwrap().duration(), safe.fastest.unwrap().duration());
    assert!(t_safe > t_full, "{t_safe} s at 0.8, {t_full} s at 1");
}

/// A pen speed cap holds at every sample of the run's own law and binds: the profile reaches
/// it, and the report names it.
#[test]
fn a_pen_speed_cap_holds_and_binds() {
    let scenario = board(&["timing.max_pen_speed=0.1"]).unwrap();
    let fastest = scenario.fastest.as_ref().unwrap();
    let schedule = &scenario.task.schedule;
    let mut top: f64 = 0.0;
    for (k, local) in schedule.sample_points() {
        let speed = schedule.segments[k].progress(local).1;
        assert!(speed <= 0.1 * (1.0 + 1e-12), "{speed} m/s in segment {k}");
        top = top.max(speed);
    }
    assert!(top > 0.099, "top speed {top}");
    assert!(
        fastest
            .binding_time
            .iter()
            .any(|(limit, _)| *limit == Limit::PenSpeed),
        "{:?}",
        fastest.binding_time
    );
}

/// A press the arm cannot hold even at rest has no timing: the error names the key, the time
/// in the scenario's own timing, the joint and the torques.
#[test]
fn a_press_too_hard_even_at_rest_has_no_fastest_timing() {
    let error = board(&["contact.force=900"]).unwrap_err().to_string();
    assert!(
        error.contains("timing.fastest")
            && error.contains("at rest")
            && error.contains("beyond")
            && error.contains("torque"),
        "{error}"
    );
}

/// Keys of the fastest timing without it are refused, naming the key.
#[test]
fn fastest_keys_need_fastest() {
    let error = board(&["timing.fastest=false", "timing.safety=0.9"])
        .unwrap_err()
        .to_string();
    assert!(
        error.contains("timing.safety") && error.contains("fastest = true"),
        "{error}"
    );
    let error = board(&["timing.safety=1.5"]).unwrap_err().to_string();
    assert!(error.contains("timing.safety"), "{error}");
}

/// The torques the profile was solved for (RNEA along the joint path, with the wall's press
/// and friction) are the run's: at the run's samples, the profile's torques interpolated in
/// time between its grid points are within 0.5% of the rating at half the samples (measured
/// 0.2%; the profile switches its path acceleration often, and a sample near a switch sees
/// it a step early or late). Without the contact term the median gap is 2.7%, without the
/// Coriolis term 3.0%.
#[test]
fn the_profile_predicts_the_run() {
    let scenario = board(&[]).unwrap();
    let fastest = scenario.fastest.as_ref().unwrap();
    let profile = &fastest.profile;
    let rated: Vec<f64> = scenario
        .task
        .model
        .rated_torques()
        .iter()
        .map(|r| r.unwrap())
        .collect();
    let mut gaps = Vec::new();
    simulate(&scenario.task, |sample| {
        let k = profile
            .partition_point(|p| p.time <= sample.time)
            .clamp(1, profile.len() - 1);
        let (p0, p1) = (&profile[k - 1], &profile[k]);
        if p1.time > p0.time {
            let w = ((sample.time - p0.time) / (p1.time - p0.time)).clamp(0.0, 1.0);
            let gap = (0..rated.len())
                .map(|j| {
                    (sample.tau[j] - (p0.torque[j] + w * (p1.torque[j] - p0.torque[j]))).abs() / rated[j]
                })
                .fold(0.0, f64::max);
            gaps.push(gap);
        }
        ControlFlow::Continue(())
    })
    .unwrap();
    gaps.sort_by(f64::total_cmp);
    let median = gaps[gaps.len() / 2];
    assert!(median < 0.005, "median gap {median} of the rating");
}

/// A pen acceleration cap holds along the run's own law at every sample, tangentially and
/// centripetally (`v^2 / R` on the 32-gon's blend arcs), and binds.
#[test]
fn a_pen_acceleration_cap_holds_and_binds() {
    let scenario = board(&["timing.max_pen_acceleration=2.0"]).unwrap();
    let fastest = scenario.fastest.as_ref().unwrap();
    let (schedule, path) = (&scenario.task.schedule, &scenario.task.path);
    let mut top: f64 = 0.0;
    for (k, local) in schedule.sample_points() {
        let (s, speed, along) = schedule.segments[k].progress(local);
        let curvature = path.segments[k].at(s).curvature;
        let across = curvature[0].hypot(curvature[1]) * speed * speed;
        assert!(
            along.abs() <= 2.0 * (1.0 + 1e-9),
            "{along} m/s^2 along segment {k}"
        );
        assert!(across <= 2.0 * (1.0 + 1e-6), "{across} m/s^2 across segment {k}");
        top = top.max(along.abs());
    }
    assert!(top > 1.99, "largest tangential acceleration {top}");
    assert!(
        fastest
            .binding_time
            .iter()
            .any(|(limit, _)| *limit == Limit::PenAcceleration),
        "{:?}",
        fastest.binding_time
    );
}

/// A scenario that asks for quasi-static torques gets the fastest timing with full dynamics
/// (inertia is what limits a fast motion), and a note saying so.
#[test]
fn the_fastest_timing_uses_full_dynamics() {
    let scenario = board(&["dynamics=quasi-static"]).unwrap();
    assert_eq!(scenario.task.dynamics, scriber::task::simulate::Dynamics::Full);
    assert!(
        scenario
            .notes
            .iter()
            .any(|n| n.contains("timing.fastest: torques with full dynamics")),
        "{:?}",
        scenario.notes
    );
    assert_eq!(
        board(&["dynamics=quasi-static", "timing.fastest=false"])
            .unwrap()
            .task
            .dynamics,
        scriber::task::simulate::Dynamics::QuasiStatic
    );
}
