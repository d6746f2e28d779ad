//! `csv`: the joint trajectory, one row a state: `time_s`, then each joint's position, rate
//! and acceleration with its unit in the column name (`q1_rad`, `qd1_rad_s`, `qdd1_rad_s2`;
//! `_m`, `_m_s`, `_m_s2` for a prismatic joint), then `pen_down` (1 or 0).

use super::resample::State;
use scriber::model::{JointKind, Model};
use std::fmt::Write;

/// The header's columns for `model`.
pub fn header(model: &Model) -> Vec<String> {
    let mut columns = vec!["time_s".to_string()];
    let units = |kind: JointKind| match kind {
        JointKind::Prismatic => ("m", "m_s", "m_s2"),
        _ => ("rad", "rad_s", "rad_s2"),
    };
    for (prefix, which) in [("q", 0), ("qd", 1), ("qdd", 2)] {
        for (j, joint) in model.joints().iter().enumerate() {
            let (p, v, a) = units(joint.kind);
            let unit = [p, v, a][which];
            columns.push(format!("{prefix}{}_{unit}", j + 1));
        }
    }
    columns.push("pen_down".into());
    columns
}

/// The file: the header and one row a state, numbers in their shortest round-trip form.
pub fn trajectory(model: &Model, states: &[State]) -> String {
    let mut out = header(model).join(",");
    out.push('\n');
    let mut buffer = ryu::Buffer::new();
    for s in states {
        out.push_str(buffer.format(s.time));
        for v in s.q.iter().chain(&s.qd).chain(&s.qdd) {
            out.push(',');
            out.push_str(buffer.format(*v));
        }
        let _ = writeln!(out, ",{}", u8::from(s.pen_down));
    }
    out
}
