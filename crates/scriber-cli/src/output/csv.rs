//! `trajectory.csv`: one row a kept sample. One table of columns writes both the header and
//! every row, so the two cannot drift apart.

use scriber::math::Vec3;
use scriber::task::simulate::Sample;
use scriber::{JointKind, Model};

/// Bytes a CSV field takes on average, comma included: shortest round-trip floats are up
/// to 24 characters; the example scenarios write 15 to 20 bytes a field, and a
/// 10^6-sample UR run with 54 columns wrote 0.93 GB, 17.2 bytes a field.
pub const CSV_BYTES_PER_FIELD: f64 = 18.0;

/// What a column, or a group of columns, holds.
enum Values {
    /// One float column; the name carries the unit.
    Float(fn(&Sample<'_>) -> f64),
    /// One integer column.
    Count(fn(&Sample<'_>) -> usize),
    /// One `0`/`1` column.
    Flag(fn(&Sample<'_>) -> bool),
    /// One column a joint, `{name}{joint}_{unit}`, the unit of revolute then prismatic joints.
    PerJoint(
        for<'s, 'a> fn(&'s Sample<'a>) -> &'a [f64],
        &'static str,
        &'static str,
    ),
    /// Three columns, `{name}_{x|y|z}_m`.
    Point(fn(&Sample<'_>) -> Vec3),
}

/// A column (or a group of them) of the table.
struct Column {
    name: &'static str,
    values: Values,
}

const fn column(name: &'static str, values: Values) -> Column {
    Column { name, values }
}

/// The columns in file order. Add at the end of a group or of the table; never rename
/// (other tools read these names).
const COLUMNS: &[Column] = &[
    column("time_s", Values::Float(|s| s.time)),
    column("segment", Values::Count(|s| s.segment)),
    column("q", Values::PerJoint(|s| s.q, "rad", "m")),
    column("qd", Values::PerJoint(|s| s.qd, "rad_s", "m_s")),
    column("qdd", Values::PerJoint(|s| s.qdd, "rad_s2", "m_s2")),
    column("tcp", Values::Point(|s| s.tcp)),
    column("ideal", Values::Point(|s| s.ideal)),
    column("tracking_error_m", Values::Float(|s| s.tracking_error)),
    column("orientation_error_rad", Values::Float(|s| s.orientation_error)),
    column("tau", Values::PerJoint(|s| s.tau, "Nm", "N")),
    column("gravity", Values::PerJoint(|s| s.tau_gravity, "Nm", "N")),
    column("contact", Values::PerJoint(|s| s.tau_contact, "Nm", "N")),
    column("inertial", Values::PerJoint(|s| s.tau_inertial, "Nm", "N")),
    column("manipulability", Values::Float(|s| s.manipulability)),
    column("sigma_min", Values::Float(|s| s.sigma_min)),
    column("stroke", Values::Count(|s| s.stroke)),
    column("pen_down", Values::Flag(|s| s.pen_down)),
];

/// The header of `model`'s trajectory: joint columns are named by joint and unit.
pub fn header(model: &Model) -> Vec<String> {
    let kinds: Vec<JointKind> = model.joints().iter().map(|j| j.kind).collect();
    let mut names = Vec::new();
    for c in COLUMNS {
        match c.values {
            Values::Float(_) | Values::Count(_) | Values::Flag(_) => names.push(c.name.to_string()),
            Values::PerJoint(_, revolute, prismatic) => {
                names.extend(kinds.iter().enumerate().map(|(i, kind)| {
                    let unit = if *kind == JointKind::Revolute {
                        revolute
                    } else {
                        prismatic
                    };
                    format!("{}{}_{unit}", c.name, i + 1)
                }))
            }
            Values::Point(_) => names.extend(["x", "y", "z"].iter().map(|a| format!("{}_{a}_m", c.name))),
        }
    }
    names
}

/// Fills `row` with `sample`'s fields; floats in their shortest round-trip form (ryu),
/// without allocating.
pub fn row(sample: &Sample, row: &mut csv::ByteRecord, number: &mut ryu::Buffer) {
    row.clear();
    let mut digits = [0u8; 20];
    for c in COLUMNS {
        match c.values {
            Values::Float(value) => row.push_field(number.format(value(sample)).as_bytes()),
            Values::Count(value) => row.push_field(integer_digits(value(sample), &mut digits)),
            Values::Flag(value) => row.push_field(if value(sample) { b"1" } else { b"0" }),
            Values::PerJoint(values, _, _) => values(sample)
                .iter()
                .for_each(|&v| row.push_field(number.format(v).as_bytes())),
            Values::Point(value) => value(sample)
                .iter()
                .for_each(|&v| row.push_field(number.format(v).as_bytes())),
        }
    }
}

/// The decimal digits of `value`, written into `buffer`.
fn integer_digits(mut value: usize, buffer: &mut [u8; 20]) -> &[u8] {
    let mut start = buffer.len();
    loop {
        start -= 1;
        buffer[start] = b'0' + (value % 10) as u8;
        value /= 10;
        if value == 0 {
            return &buffer[start..];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use scriber::task::scenario::Scenario;

    /// The founding report's six revolute joints, as trajectory.csv has named them since
    /// strokes were added (tools read these names).
    const REPORT_HEADER: &str = "time_s,segment,q1_rad,q2_rad,q3_rad,q4_rad,q5_rad,q6_rad,\
        qd1_rad_s,qd2_rad_s,qd3_rad_s,qd4_rad_s,qd5_rad_s,qd6_rad_s,\
        qdd1_rad_s2,qdd2_rad_s2,qdd3_rad_s2,qdd4_rad_s2,qdd5_rad_s2,qdd6_rad_s2,\
        tcp_x_m,tcp_y_m,tcp_z_m,ideal_x_m,ideal_y_m,ideal_z_m,tracking_error_m,orientation_error_rad,\
        tau1_Nm,tau2_Nm,tau3_Nm,tau4_Nm,tau5_Nm,tau6_Nm,\
        gravity1_Nm,gravity2_Nm,gravity3_Nm,gravity4_Nm,gravity5_Nm,gravity6_Nm,\
        contact1_Nm,contact2_Nm,contact3_Nm,contact4_Nm,contact5_Nm,contact6_Nm,\
        inertial1_Nm,inertial2_Nm,inertial3_Nm,inertial4_Nm,inertial5_Nm,inertial6_Nm,\
        manipulability,sigma_min,stroke,pen_down";

    #[test]
    fn the_header_keeps_the_names_tools_read() {
        let model = Scenario::report().task.model;
        assert_eq!(header(&model).join(","), REPORT_HEADER);
    }

    #[test]
    fn a_row_lists_each_field_under_its_own_header_name() {
        let model = Scenario::report().task.model;
        // Each quantity gets distinct values, so a field written under another's name shows.
        let joint = |base: f64| {
            [
                base + 0.1,
                base + 0.2,
                base + 0.3,
                base + 0.4,
                base + 0.5,
                base + 0.6,
            ]
        };
        let (q, qd, qdd) = (joint(1.0), joint(2.0), joint(3.0));
        let (tau, gravity, contact, inertial) = (joint(4.0), joint(5.0), joint(6.0), joint(7.0));
        let sample = Sample {
            index: 7,
            time: 0.25,
            segment: 3,
            stroke: 12,
            pen_down: false,
            q: &q,
            qd: &qd,
            qdd: &qdd,
            tcp: Vec3::new(8.1, 8.2, 8.3),
            ideal: Vec3::new(9.1, 9.2, 9.3),
            tracking_error: 0.5,
            orientation_error: 0.75,
            wrench: [0.0; 6],
            tau: &tau,
            tau_gravity: &gravity,
            tau_contact: &contact,
            tau_inertial: &inertial,
            manipulability: 1e-3,
            sigma_min: 2.5e-20,
            rank: 6,
        };
        let mut record = csv::ByteRecord::new();
        row(&sample, &mut record, &mut ryu::Buffer::new());
        let names = header(&model);
        let fields: Vec<&str> = record.iter().map(|f| std::str::from_utf8(f).unwrap()).collect();
        assert_eq!(fields.len(), names.len());
        let field = |name: &str| fields[names.iter().position(|n| n == name).unwrap()];
        assert_eq!(field("time_s"), "0.25");
        assert_eq!(field("segment"), "3");
        assert_eq!(field("q1_rad"), "1.1");
        assert_eq!(field("qd6_rad_s"), "2.6");
        assert_eq!(field("qdd3_rad_s2"), "3.3");
        assert_eq!(field("tcp_z_m"), "8.3");
        assert_eq!(field("ideal_x_m"), "9.1");
        assert_eq!(field("tracking_error_m"), "0.5");
        assert_eq!(field("orientation_error_rad"), "0.75");
        assert_eq!(field("tau2_Nm"), "4.2");
        assert_eq!(field("gravity4_Nm"), "5.4");
        assert_eq!(field("contact5_Nm"), "6.5");
        assert_eq!(field("inertial6_Nm"), "7.6");
        assert_eq!(field("manipulability"), "0.001");
        assert_eq!(field("sigma_min"), "2.5e-20");
        assert_eq!(field("stroke"), "12");
        assert_eq!(field("pen_down"), "0");
    }
}
