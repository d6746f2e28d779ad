//! The terminal's view of a run: the header, the verdict, the per-joint torque and speed tables, the
//! tracking, joint-limit and stroke lines, and the warnings (on standard error).

use super::run::DrawRun;
use scriber::task::redundancy::worst_joint_limit_margin;

/// Prints `run` as the tables `scriber draw` shows.
pub fn print_summary(run: &DrawRun) {
    let (scenario, summary) = (run.scenario, &run.summary);
    let task = &scenario.task;
    println!(
        "scriber draw: {} on {} | {} samples over {:.1} s | solver {} | {} torques | {:.1} N into the wall",
        scenario.name,
        summary.robot,
        summary.samples,
        summary.duration,
        task.integrator.name(),
        if task.dynamics == scriber::task::simulate::Dynamics::Full {
            "full-dynamics"
        } else {
            "quasi-static"
        },
        task.contact.force
    );
    for note in &scenario.notes {
        println!("note: {note}");
    }
    println!();
    for line in run.verdict_lines() {
        println!("{line}");
    }
    if let Some(fastest) = &scenario.fastest {
        for line in fastest_lines(fastest) {
            println!("{line}");
        }
    }
    println!();
    println!(
        "{:>5} {:>10} {:>10} {:>10} {:>10} {:>10} {:>8} {:>10} {:>6}",
        "joint", "max", "min", "mean", "rms", "peak |t|", "rated", "margin", "use"
    );
    let (mean, rms, peak) = (summary.torque.mean(), summary.torque.rms(), summary.torque.peak());
    let (margin, usage) = (summary.torque_margin(), summary.torque_utilisation());
    for (i, joint) in task.model.joints().iter().enumerate() {
        let unit = joint.kind.effort_unit();
        println!(
            "{:>5} {:>10.4} {:>10.4} {:>10.4} {:>10.4} {:>10.4} {:>8} {:>10} {:>6}  {unit}",
            i + 1,
            summary.torque.max[i],
            summary.torque.min[i],
            mean[i],
            rms[i],
            peak[i],
            summary.rated[i].map_or("-".into(), |r| format!("{r:.1}")),
            margin[i].map_or("-".into(), |m| format!("{m:.3}")),
            usage[i].map_or("-".into(), |u| format!("{:.1}%", u * 100.0)),
        );
    }
    println!();
    // Speed use beside torque use: where a joint's speed, not its torque, bounds the timing.
    let units: Vec<&str> = task.model.joints().iter().map(|j| j.kind.speed_unit()).collect();
    print_rate_table(
        "peak |qd|",
        &summary.speed_peaks,
        &summary.speed_limits,
        &summary.speed_utilisation(),
        &units,
        "",
    );
    if summary.acceleration_limits.iter().any(Option::is_some) {
        print_rate_table(
            "peak |qdd|",
            &summary.acceleration_peaks,
            &summary.acceleration_limits,
            &summary.acceleration_utilisation(),
            &units,
            "^2",
        );
    }
    let closure = if summary.closed_path {
        format!("shape closure {:.4} mm", summary.closure_error * 1e3)
    } else {
        "open drawing".to_string()
    };
    println!(
        "tracking: max error {:.4} mm (t = {:.2} s), {closure}, end error {:.4} mm, orientation drift {:.4} deg",
        summary.max_tracking_error * 1e3,
        summary.max_tracking_error_time,
        summary.end_error * 1e3,
        summary.max_orientation_error.to_degrees()
    );
    if let Some((joint, margin)) = worst_joint_limit_margin(&task.model, summary) {
        let unit = task.model.joints()[joint - 1].kind.position_unit();
        if margin < 0.0 {
            println!(
                "joint limits: CROSSED: joint {joint} goes {:.4} {unit} past its limit (see the violations)",
                -margin
            );
        } else {
            println!("joint limits: worst margin {margin:.4} {unit} (joint {joint}), none crossed");
        }
    }
    if summary.strokes > 1 || summary.pen_up_travel > 0.0 {
        println!(
            "strokes: {} drawn, pen-up travel {:.1} mm ({:.1} mm in file order)",
            summary.strokes,
            summary.pen_up_travel * 1e3,
            summary.file_order_travel * 1e3
        );
    }
    print_warnings(run);
}

/// Prints every warning of `run` on standard error, `warning: ` before each.
pub fn print_warnings(run: &DrawRun) {
    for w in &run.summary.all_warnings() {
        eprintln!("warning: {w}");
    }
}

/// A table of each joint's peak rate (speed or acceleration), when, its limit and its use;
/// `power` follows the speed unit (`^2` for accelerations).
fn print_rate_table(
    heading: &str,
    peaks: &[scriber::task::summary::Peak],
    limits: &[Option<f64>],
    usage: &[Option<f64>],
    units: &[&str],
    power: &str,
) {
    println!(
        "{:>5} {:>10} {:>10} {:>8} {:>6}",
        "joint", heading, "at t (s)", "limit", "use"
    );
    for (i, peak) in peaks.iter().enumerate() {
        println!(
            "{:>5} {:>10.4} {:>10.3} {:>8} {:>6}  {}{power}",
            i + 1,
            peak.value.abs(),
            peak.at.time,
            limits[i].map_or("-".into(), |l| format!("{l:.3}")),
            usage[i].map_or("-".into(), |u| format!("{:.1}%", u * 100.0)),
            units[i]
        );
    }
    println!();
}

/// What the fastest timing found: its duration against the scenario's own, and how long
/// each limit binds.
pub fn fastest_lines(fastest: &scriber::task::fastest::Fastest) -> Vec<String> {
    let duration = fastest.duration();
    let mut lines = vec![format!(
        "fastest timing: {duration:.3} s, {:.1}x the speed of the scenario's own timing ({:.3} s), every limit \
         times {} ({} pass{}{})",
        fastest.reference_duration / duration,
        fastest.reference_duration,
        fastest.safety,
        fastest.passes,
        if fastest.passes == 1 { "" } else { "es" },
        if fastest.within {
            String::new()
        } else {
            ": some samples still over a limit, see the warnings".to_string()
        }
    )];
    let share = |seconds: f64| 100.0 * seconds / duration;
    let mut parts: Vec<String> = fastest
        .binding_time
        .iter()
        .map(|(limit, seconds)| format!("{} {seconds:.3} s ({:.0}%)", limit.describe(), share(*seconds)))
        .collect();
    if share(fastest.unbound_time) >= 0.5 {
        parts.push(format!(
            "none {:.3} s ({:.0}%)",
            fastest.unbound_time,
            share(fastest.unbound_time)
        ));
    }
    lines.push(format!("  binding: {}", parts.join(", ")));
    lines
}
