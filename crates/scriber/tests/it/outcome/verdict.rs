//! The verdict's claims checked by re-running: the force headroom is exact (re-running at it
//! puts the binding joint's peak on its rating), the summary does not depend on the force
//! except through the contact torques, and crossing the wall or leaving the reach is caught.

use scriber::task::scenario::Scenario;
use scriber::task::simulate::{simulate, Task};
use scriber::task::summary::{Summary, ViolationKind};
use scriber::task::verdict::Verdict;
use std::ops::ControlFlow;
use std::path::Path;

fn example(name: &str) -> Scenario {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../examples")
        .join(name);
    Scenario::load(&path).expect("the example loads")
}

fn run(task: &Task) -> Summary {
    simulate(task, |_| ControlFlow::Continue(())).expect("the run succeeds")
}

/// Re-running at the headroom force `f*` must put the binding joint's peak `|tau|` on its
/// rating (the intervals are exact; the tolerance is round-off of `a + f b` over a few
/// thousand samples, ~1e-15 relative, with margin), keep every other rated joint within its
/// rating, and 1e-6 above `f*` the binding joint must break its rating.
fn assert_headroom_is_exact(mut scenario: Scenario) {
    let first = run(&scenario.task);
    let verdict = Verdict::of(&first);
    let headroom = verdict.headroom.expect("rated joints and a pressing force");
    let force = headroom.force.expect("some force works");
    assert!(
        force.is_finite() && force > scenario.task.contact.force,
        "{force}"
    );
    let joint = headroom.joint - 1;
    let rated = first.rated[joint].expect("the binding joint is rated");

    scenario.task.contact.force = force;
    let at = run(&scenario.task);
    let peak = at.torque.peak()[joint];
    eprintln!(
        "{}: headroom {force} N, joint {} peak/rating - 1 = {:.2e}",
        scenario.name,
        joint + 1,
        peak / rated - 1.0
    );
    assert!(
        (peak - rated).abs() <= 1e-9 * rated,
        "joint {}: peak {peak} at the headroom force {force} N vs rating {rated}",
        joint + 1
    );
    for (i, (p, r)) in at.torque.peak().iter().zip(&at.rated).enumerate() {
        if let Some(r) = r {
            assert!(
                *p <= r * (1.0 + 1e-9),
                "joint {} over its rating at f*: {p} > {r}",
                i + 1
            );
        }
    }
    // Same motion: the kinematics do not depend on the force.
    assert_eq!(at.position, first.position);
    assert_eq!(at.max_tracking_error, first.max_tracking_error);
    let joint_breaks = |s: &Summary| {
        s.violations
            .iter()
            .any(|v| v.kind == ViolationKind::RatedTorque && v.joint == joint + 1)
    };
    assert!(!joint_breaks(&at) || peak > rated);

    scenario.task.contact.force = force * (1.0 + 1e-6);
    let above = run(&scenario.task);
    assert!(
        joint_breaks(&above),
        "1e-6 above the headroom joint {} should break its rating",
        joint + 1
    );
}

/// The report: quasi-static torques, open-loop Euler, no friction.
#[test]
fn report_headroom_rerun_sits_on_the_rating() {
    assert_headroom_is_exact(Scenario::report());
}

/// UR5e whiteboard: full dynamics (inertial torques that the force does not change),
/// closed-loop rates and Coulomb friction (the wrench f (n - mu t) stays linear in f).
#[test]
fn whiteboard_headroom_rerun_sits_on_the_rating_with_friction_and_full_dynamics() {
    let scenario = example("whiteboard-ur5e.toml");
    assert!(scenario.task.contact.friction > 0.0);
    assert_headroom_is_exact(scenario);
}

/// Joints whose contact torque is zero at every sample (report: joints 2 to 6, whose
/// axes the wall force along base x passes through or parallels) are unbounded; joint 1,
/// which carries the moment `f y_tip`, binds where `|y_tip|` is largest.
#[test]
fn report_headroom_per_joint_is_unbounded_where_the_force_has_no_lever() {
    let summary = run(&Scenario::report().task);
    let largest: Vec<Option<f64>> = summary
        .headroom
        .iter()
        .map(|h| h.expect("every joint is rated").largest_force())
        .collect();
    assert!(largest[0].is_some_and(f64::is_finite), "{largest:?}");
    // tau_1 = f y_tip exactly (no gravity on the vertical axis): f* = rating / max |y_tip|.
    let mut max_y: f64 = 0.0;
    simulate(&Scenario::report().task, |s| {
        max_y = max_y.max(s.tcp.y.abs());
        ControlFlow::Continue(())
    })
    .unwrap();
    let expected = 56.0 / max_y;
    assert!(
        (largest[0].unwrap() - expected).abs() < 1e-9 * expected,
        "{} vs {expected}",
        largest[0].unwrap()
    );
    for (i, f) in largest.iter().enumerate().skip(1) {
        if let Some(f) = f {
            assert!(f.is_infinite() || *f > 1e3 * expected, "joint {}: {f}", i + 1);
        }
    }
}

/// A link swollen to reach through the wall is a wall-crossing violation naming it; the
/// default radius clears the report's arm.
#[test]
fn a_link_reaching_through_the_wall_is_a_violation() {
    let base = Path::new(".");
    let plain = Scenario::from_str("", "plain.toml", base, "plain").unwrap();
    let clear = run(&plain.task);
    let closest = clear.link_clearance.expect("a six-joint arm has links");
    assert!(closest.distance > 0.0, "{closest:?}");
    assert!(!clear
        .violations
        .iter()
        .any(|v| v.kind == ViolationKind::WallCrossing));
    // Swell the closest link by 1 cm more than its clearance.
    let mut radii = vec![0.04; 6];
    radii[closest.link - 1] = 0.04 + closest.distance + 0.01;
    let text = format!("[wall]\nlink_radii = {radii:?}\n");
    let swollen = Scenario::from_str(&text, "swollen.toml", base, "swollen").unwrap();
    let crossed = run(&swollen.task);
    let c = crossed.link_clearance.unwrap();
    assert_eq!(c.link, closest.link);
    assert!((c.distance - (-0.01)).abs() < 1e-12, "{}", c.distance);
    let v = Verdict::of(&crossed);
    assert!(!v.feasible);
    let first = &v.first_violations[0];
    assert_eq!(first.kind, ViolationKind::WallCrossing);
    assert_eq!(first.joint, closest.link);
    assert!(first.describe().contains(&format!("link {}", closest.link)));
}

/// An arch far beyond the UR3-report arm fails before the simulation, naming the stroke.
#[test]
fn a_drawing_out_of_reach_fails_early_naming_the_stroke_and_the_overshoot() {
    let text = "[start]\njoints_deg = [0, 0, 90, -90, 0, 0]\n[[drawing.shapes]]\nshape = \"line\"\n\
                from = [0.0, 0.0]\nto = [2.0, 0.0]\n";
    let err = Scenario::from_str(text, "far.toml", Path::new("."), "far")
        .and_then(|s| run_checked(&s.task))
        .unwrap_err()
        .to_string();
    assert!(err.contains("out of reach") && err.contains("stroke 1"), "{err}");
}

fn run_checked(task: &Task) -> Result<Summary, scriber::Error> {
    simulate(task, |_| ControlFlow::Continue(()))
}

/// A UR3 drawing on a table at its base's height, along base x from 0.3 m out to 0.68 m:
/// the end is inside the (loose) reach sphere, 0.69 of 0.74 m from the shoulder, so the early
/// check passes, but holding the pen upright the arm runs out of reach at about 0.55 m
/// (upper arm + forearm + wrist offsets). The run reports it as an out-of-reach violation: a
/// tracking failure at a singular Jacobian whose lost direction is a pen translation. The
/// report's start pose is singular all along (a wrist singularity, which leaves the pen free
/// to move), and its tracking drift is never called a reach problem.
#[test]
fn running_out_of_reach_during_the_run_is_a_reach_violation_and_a_wrist_singularity_is_not() {
    let text = "robot = \"ur3\"\n[start]\non_wall = true\nguess_deg = [0, -60, 90, -120, -90, 0]\n\
                [wall]\npoint = [0.3, 0.0, 0.0]\nnormal = [0.0, 0.0, 1.0]\nup = [1.0, 0.0, 0.0]\n\
                [[drawing.shapes]]\nshape = \"line\"\nfrom = [0.0, 0.0]\nto = [0.0, 0.38]\n\
                [timing]\nspeed = 0.05\nacceleration = 0.2\nrate = 100.0\n";
    let scenario = Scenario::from_str(text, "table.toml", Path::new("."), "table").unwrap();
    let summary = run(&scenario.task);
    let reach = summary
        .violations
        .iter()
        .find(|v| v.kind == ViolationKind::Reach)
        .expect("an out-of-reach violation");
    let tracking = summary
        .violations
        .iter()
        .find(|v| v.kind == ViolationKind::Tracking)
        .expect("a tracking violation");
    // The pen falls behind where the arm straightens: after 0.2 m of the 0.38 m line.
    assert!(reach.time >= tracking.time && reach.time > 4.0, "{reach:?}");

    let mut report = Scenario::report();
    // Euler drifts 0.07 mm along the arch: past a 0.01 mm tolerance, at the singular wrist.
    report.task.tracking_tolerance = 1e-5;
    let drift = run(&report.task);
    assert!(drift.violations.iter().any(|v| v.kind == ViolationKind::Tracking));
    assert!(drift.min_singular_value < report.task.solve.singular_threshold);
    assert!(!drift.violations.iter().any(|v| v.kind == ViolationKind::Reach));
}

/// Link radii come from the robot file (`link_radii`, exported back) or the scenario
/// (`wall.link_radii`, which wins); bad ones name the file and the key.
#[test]
fn link_radii_from_robot_files_and_scenarios_and_their_errors() {
    use scriber::model::robot_file;
    let ur3 = scriber::catalog::load("ur3").unwrap();
    let exported = robot_file::to_toml(ur3.description().unwrap());
    assert!(!exported.contains("link_radii"));
    let with = format!("link_radii = [0.07, 0.06, 0.05, 0.04, 0.03, 0.02]\n{exported}");
    let model = robot_file::model_from_str(&with, "arm.toml").unwrap();
    let expected = [0.07, 0.06, 0.05, 0.04, 0.03, 0.02];
    assert_eq!(model.link_radii(), expected.map(Some));
    let again = robot_file::to_toml(model.description().unwrap());
    assert_eq!(robot_file::model_from_str(&again, "again.toml").unwrap(), model);
    assert_eq!(scriber::task::clearance::link_radius(&ur3, 2), 0.04);

    let short = format!("link_radii = [0.07]\n{exported}");
    let err = robot_file::model_from_str(&short, "arm.toml")
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("arm.toml") && err.contains("link_radii") && err.contains("expected 6"),
        "{err}"
    );
    let negative = format!("link_radii = [0.07, 0.06, -0.05, 0.04, 0.03, 0.02]\n{exported}");
    let err = robot_file::model_from_str(&negative, "arm.toml")
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("arm.toml") && err.contains("link_radii") && err.contains("-0.05"),
        "{err}"
    );

    let base = Path::new(".");
    let scenario = Scenario::from_str(
        "[wall]\nlink_radii = [0.1, 0.1, 0.1, 0.1, 0.1, 0.1]\n",
        "s.toml",
        base,
        "s",
    )
    .unwrap();
    assert_eq!(scenario.task.model.link_radii(), [Some(0.1); 6]);
    let err = Scenario::from_str("[wall]\nlink_radii = [0.1, 0.1]\n", "s.toml", base, "s")
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("s.toml") && err.contains("wall.link_radii") && err.contains("expected 6"),
        "{err}"
    );
}

/// Joint speeds scale with the timing: the report's arch timed `1 / share` times faster
/// (open-loop Euler visits the same joint positions, `q += dt J^+ v` with `dt v` unchanged)
/// brings the limiting-speed joint exactly to its limit (round-off of `dt v`, 1e-12
/// relative with margin), at the same sample scaled in time, and every joint's speed use
/// grows by the same factor.
#[test]
fn the_limiting_speed_is_reached_by_the_path_timed_one_over_its_share_faster() {
    let examples = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples");
    let text = std::fs::read_to_string(examples.join("report.toml")).unwrap();
    let load = |text: &str| Scenario::from_str(text, "report.toml", &examples, "report").unwrap();
    let slow = run(&load(&text).task);
    let speed = Verdict::of(&slow)
        .limiting_speed
        .expect("the UR3 has speed limits");
    // The largest share of every joint's peak |qd| (recomputed here) over its limit.
    let shares: Vec<f64> = slow
        .velocity
        .peak()
        .iter()
        .zip(&slow.speed_limits)
        .map(|(peak, limit)| peak / limit.unwrap())
        .collect();
    let best = (0..shares.len())
        .max_by(|&a, &b| shares[a].total_cmp(&shares[b]))
        .unwrap();
    assert_eq!(speed.joint, best + 1);
    assert_eq!(speed.share, shares[best]);
    assert!(speed.share > 0.0 && speed.share < 0.1, "{}", speed.share);

    let duration = 40.0 * speed.share;
    let fast = text.replace(
        "segment_duration = 40.0",
        &format!("segment_duration = {duration:?}"),
    );
    assert_ne!(fast, text);
    let fast = run(&load(&fast).task);
    let at_limit = Verdict::of(&fast).limiting_speed.unwrap();
    assert_eq!(at_limit.joint, speed.joint);
    assert!((at_limit.share - 1.0).abs() < 1e-12, "{}", at_limit.share);
    assert!(
        (at_limit.at.time - speed.at.time * speed.share).abs() < 1e-9,
        "{} vs {}",
        at_limit.at.time,
        speed.at.time * speed.share
    );
    for (k, (new, old)) in fast.speed_utilisation().iter().zip(&shares).enumerate() {
        let new = new.unwrap();
        assert!(
            (new - old / speed.share).abs() < 1e-12,
            "joint {}: {new} vs {}",
            k + 1,
            old / speed.share
        );
    }
}

/// Joint accelerations scale with the square of the timing: the report's arch (open-loop
/// Euler, the same joint positions whatever the timing) with made-up acceleration limits,
/// timed `sqrt(1 / share)` times faster, brings the limiting-acceleration joint to its limit
/// (round-off, 1e-9 relative), and the run then breaks no acceleration limit, while one
/// timed 1% faster still breaks exactly that joint's, first at that sample. The peaks are the
/// largest `|qdd|` of the samples (recomputed here from the sample stream).
#[test]
fn the_limiting_acceleration_is_reached_by_the_path_timed_sqrt_one_over_its_share_faster() {
    let examples = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples");
    let text = std::fs::read_to_string(examples.join("report.toml")).unwrap()
        + "\n[limits]\nmax_acceleration = [0.5, 0.4, 0.3, 0.2, 0.2, 0.1]\n";
    let load = |text: &str| Scenario::from_str(text, "report.toml", &examples, "report").unwrap();
    let scenario = load(&text);
    let mut peaks = [0.0f64; 6];
    let slow = simulate(&scenario.task, |s| {
        for (p, a) in peaks.iter_mut().zip(s.qdd) {
            *p = p.max(a.abs());
        }
        ControlFlow::Continue(())
    })
    .unwrap();
    for (k, peak) in slow.acceleration_peaks.iter().enumerate() {
        assert_eq!(peak.value.abs(), peaks[k], "joint {}", k + 1);
    }
    let limits = [0.5, 0.4, 0.3, 0.2, 0.2, 0.1];
    let shares: Vec<f64> = (0..6).map(|k| peaks[k] / limits[k]).collect();
    let best = (0..6).max_by(|&a, &b| shares[a].total_cmp(&shares[b])).unwrap();
    let verdict = Verdict::of(&slow);
    let limiting = verdict.limiting_acceleration.expect("limits were given");
    assert_eq!((limiting.joint, limiting.share), (best + 1, shares[best]));
    assert!(limiting.share < 1.0, "{}", limiting.share);
    assert!(verdict.feasible);

    let retimed = |factor: f64| {
        let duration = 40.0 / factor;
        let fast = text.replace(
            "segment_duration = 40.0",
            &format!("segment_duration = {duration:?}"),
        );
        run(&load(&fast).task)
    };
    let at_limit = retimed(1.0 / limiting.share.sqrt());
    let reached = Verdict::of(&at_limit).limiting_acceleration.unwrap();
    assert_eq!(reached.joint, limiting.joint);
    assert!((reached.share - 1.0).abs() < 1e-9, "{}", reached.share);
    let over = retimed(1.01 / limiting.share.sqrt());
    let broken: Vec<_> = over
        .violations
        .iter()
        .filter(|v| v.kind == ViolationKind::AccelerationLimit)
        .collect();
    assert_eq!(broken.len(), 1, "{broken:?}");
    assert_eq!(broken[0].joint, limiting.joint);
    assert!(!Verdict::of(&over).feasible);
}
