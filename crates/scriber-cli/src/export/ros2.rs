//! `ros2-yaml`: a `trajectory_msgs/msg/JointTrajectory` as YAML, as `ros2 topic pub` and
//! rclpy's message conversion read it: `header`, `joint_names`, and `points` with
//! `positions`, `velocities`, `accelerations` and `time_from_start` (`sec`, `nanosec`).

use super::resample::State;
use std::fmt::Write;

/// The message for `states`, with `comments` (lines, `#` added) first.
pub fn joint_trajectory(comments: &[String], joint_names: &[String], states: &[State]) -> String {
    let mut out = String::new();
    for line in comments {
        let _ = writeln!(out, "# {line}");
    }
    out.push_str("header:\n  stamp: {sec: 0, nanosec: 0}\n  frame_id: ''\n");
    let names: Vec<String> = joint_names.iter().map(|n| quoted(n)).collect();
    let _ = writeln!(out, "joint_names: [{}]", names.join(", "));
    out.push_str("points:\n");
    let list = |v: &[f64]| v.iter().map(|x| number(*x)).collect::<Vec<_>>().join(", ");
    for s in states {
        let (sec, nanosec) = sec_nanosec(s.time);
        let _ = writeln!(out, "- positions: [{}]", list(&s.q));
        let _ = writeln!(out, "  velocities: [{}]", list(&s.qd));
        let _ = writeln!(out, "  accelerations: [{}]", list(&s.qdd));
        out.push_str("  effort: []\n");
        let _ = writeln!(out, "  time_from_start: {{sec: {sec}, nanosec: {nanosec}}}");
    }
    out
}

/// A time as whole seconds and nanoseconds, rounded to the nanosecond.
pub fn sec_nanosec(time: f64) -> (i64, u32) {
    let total = (time * 1e9).round() as i64;
    (
        total.div_euclid(1_000_000_000),
        total.rem_euclid(1_000_000_000) as u32,
    )
}

/// A float YAML reads back exactly (shortest round-trip form, always with a point or an
/// exponent so it stays a float).
fn number(x: f64) -> String {
    let mut buffer = ryu::Buffer::new();
    buffer.format(x).to_string()
}

/// A single-quoted YAML string.
fn quoted(s: &str) -> String {
    format!("'{}'", s.replace('\'', "''"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn times_split_into_seconds_and_nanoseconds() {
        assert_eq!(sec_nanosec(0.0), (0, 0));
        assert_eq!(sec_nanosec(1.5), (1, 500_000_000));
        assert_eq!(sec_nanosec(2.999_999_999_6), (3, 0));
        assert_eq!(sec_nanosec(0.002), (0, 2_000_000));
    }
}
