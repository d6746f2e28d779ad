//! What the HTML report shows, as one serialisable value: the page is a view of it.
//!
//! Units are SI except where a field's name says otherwise (`_mm` for the wall drawing, which
//! is read in millimetres). Positions are in the robot's base frame.

use scriber::task::scenario::Scenario;
use scriber::task::simulate::{Dynamics, Integrator};
use scriber::task::summary::{JointStats, Summary};
use serde::Serialize;

/// Everything the report page shows. Serialised to JSON and embedded in the page.
#[derive(Debug, Clone, Serialize)]
pub struct ReportData {
    /// The scriber version that wrote the report.
    pub scriber_version: &'static str,
    /// The scenario's name.
    pub scenario_name: String,
    /// The robot's name.
    pub robot: String,
    /// The scenario in words: `(topic, description)` rows (robot, tool, wall, drawing, force,
    /// timing, solver, ...).
    pub scenario: Vec<(String, String)>,
    /// The summary table and the checks.
    pub summary: SummaryTable,
    /// The verdict's headline ([`scriber::task::verdict::Verdict`]); without one the page
    /// derives its headline from the violations.
    pub verdict: Option<String>,
    /// The verdict's other lines as `(item, value)` rows: limiting joint, first violations,
    /// force headroom, closest link to the wall.
    pub headroom: Option<Vec<(String, String)>>,
    /// Number of strokes of the drawing, once drawings have several.
    pub strokes: Option<usize>,
    /// Decimated torque curves.
    pub torques: TorqueSeries,
    /// The drawing on the wall.
    pub wall_path: WallPath,
    /// The 3D replay.
    pub replay: Replay,
    /// With `timing.fastest = true`: what the fastest timing found.
    pub fastest: Option<FastestSection>,
}

/// The report's fastest-timing section.
#[derive(Debug, Clone, Serialize)]
pub struct FastestSection {
    /// `(item, value)` rows: the duration against the scenario's own, each limit's binding
    /// time.
    pub rows: Vec<(String, String)>,
    /// The pen speed by binding limit, as SVG ([`crate::output::figures::speed_svg`]).
    pub svg: String,
}

/// The per-joint statistics and the checks of a run.
#[derive(Debug, Clone, Serialize)]
pub struct SummaryTable {
    /// Number of samples of the run (not of the display).
    pub samples: usize,
    /// Duration of the run, s.
    pub duration_s: f64,
    /// One row a joint: total torque statistics against the rating.
    pub joints: Vec<JointRow>,
    /// Tracking and singularity figures: `(label, value in words)`.
    pub figures: Vec<(String, String)>,
    /// Broken limits.
    pub violations: Vec<ViolationRow>,
    /// Warnings of the run, in words.
    pub warnings: Vec<String>,
}

/// One joint's row of the summary table.
#[derive(Debug, Clone, Serialize)]
pub struct JointRow {
    /// `joint 1`, ...
    pub name: String,
    /// `N m` or `N`.
    pub unit: String,
    /// Largest total torque.
    pub max: f64,
    /// Smallest total torque.
    pub min: f64,
    /// Mean total torque.
    pub mean: f64,
    /// Root mean square.
    pub rms: f64,
    /// Largest magnitude.
    pub peak: f64,
    /// Rated torque, if the model has one.
    pub rated: Option<f64>,
    /// Rated minus peak.
    pub margin: Option<f64>,
    /// Peak over rated.
    pub utilisation: Option<f64>,
    /// Largest `|qd|`, rad/s or m/s.
    pub peak_speed: f64,
    /// When it happened, s.
    pub peak_speed_time_s: f64,
    /// The joint's speed limit, if the model has one.
    pub speed_limit: Option<f64>,
    /// Peak speed over the limit.
    pub speed_utilisation: Option<f64>,
    /// `rad/s` or `m/s`.
    pub speed_unit: String,
    /// Largest `|qdd|`, rad/s^2 or m/s^2.
    pub peak_acceleration: f64,
    /// When it happened, s.
    pub peak_acceleration_time_s: f64,
    /// The joint's acceleration limit, if the model has one.
    pub acceleration_limit: Option<f64>,
    /// Peak acceleration over the limit.
    pub acceleration_utilisation: Option<f64>,
}

/// One broken limit.
#[derive(Debug, Clone, Serialize)]
pub struct ViolationRow {
    /// What kind of limit (the `summary.json` label).
    pub kind: String,
    /// 1-based joint number.
    pub joint: usize,
    /// First time it was broken, s.
    pub time_s: f64,
    /// The limit broken.
    pub limit: f64,
    /// The worst value.
    pub worst: f64,
    /// How many samples broke it.
    pub samples: usize,
    /// The whole violation in words.
    pub text: String,
}

/// Min/max-decimated torque curves sharing one time axis.
#[derive(Debug, Clone, Serialize)]
pub struct TorqueSeries {
    /// Time of each display point, s.
    pub time: Vec<f64>,
    /// Segment start times, s (the first is 0).
    pub segment_starts: Vec<f64>,
    /// Whether the inertial part is computed (full dynamics).
    pub inertial: bool,
    /// One entry a joint.
    pub joints: Vec<JointCurves>,
}

/// One joint's torque curves.
#[derive(Debug, Clone, Serialize)]
pub struct JointCurves {
    /// `joint 1`, ...
    pub name: String,
    /// `N m` or `N`.
    pub unit: String,
    /// Rated torque, drawn as `+-` lines.
    pub rated: Option<f64>,
    /// Total torque.
    pub total: Vec<f64>,
    /// Gravity part `g(q)`.
    pub gravity: Vec<f64>,
    /// Contact part `-J^T F`.
    pub contact: Vec<f64>,
    /// Inertial and Coriolis part (zero in quasi-static runs).
    pub inertial: Vec<f64>,
}

/// The drawing in wall coordinates `(right, up)`, mm.
#[derive(Debug, Clone, Serialize)]
pub struct WallPath {
    /// The ideal path.
    pub ideal_mm: Vec<[f64; 2]>,
    /// The ideal path's strokes (pen down), one polyline a stroke, in tracing order.
    pub ideal_strokes_mm: Vec<Vec<[f64; 2]>>,
    /// Where the pen was, one point a display sample.
    pub drawn_mm: Vec<[f64; 2]>,
}

/// The arm and the wall over time, for the 3D view.
#[derive(Debug, Clone, Serialize)]
pub struct Replay {
    /// Time of each display sample, s.
    pub time: Vec<f64>,
    /// Points of the arm's chain a display sample: base origin, the joint and link frame
    /// origins that do not coincide, then the TCP. The last segment (to the TCP) is the tool.
    pub points_per_sample: usize,
    /// `points_per_sample * 3` coordinates a sample, base frame, m, all samples in a row.
    pub chain: Vec<f64>,
    /// `joint_points[j]`: the index of joint `j`'s origin among a sample's chain points.
    pub joint_points: Vec<usize>,
    /// Joint axes (z of every joint frame), 3 numbers a joint a sample, base frame.
    pub joint_axes: Vec<f64>,
    /// TCP axes (x, y, z columns), 9 numbers a sample, base frame.
    pub tcp_axes: Vec<f64>,
    /// Whether the pen touches the wall at each display sample (pen-up moves are drawn
    /// dashed).
    pub pen_down: Vec<bool>,
    /// The wall plane.
    pub wall: WallPlane,
    /// Direction opposite to gravity, base frame (the page's "up").
    pub up: [f64; 3],
    /// A length that sizes the scene: the arm's reach as seen in the run, m.
    pub scale: f64,
}

/// A finite piece of the wall, for display.
#[derive(Debug, Clone, Serialize)]
pub struct WallPlane {
    /// The origin of wall coordinates, base frame, m.
    pub origin: [f64; 3],
    /// Centre of the displayed piece, base frame, m.
    pub center: [f64; 3],
    /// Unit normal out of the wall, towards the pen.
    pub normal: [f64; 3],
    /// Unit in-plane up.
    pub up: [f64; 3],
    /// Unit in-plane right.
    pub right: [f64; 3],
    /// Width (along right) and height (along up) of the displayed piece, m.
    pub size: [f64; 2],
}

/// The scenario in words, one `(topic, description)` row a topic.
pub fn describe_scenario(scenario: &Scenario) -> Vec<(String, String)> {
    let task = &scenario.task;
    let model = &task.model;
    let joints = model.joints();
    let mut rows = Vec::new();
    let mut row = |topic: &str, text: String| rows.push((topic.to_string(), text));
    let prismatic = joints
        .iter()
        .filter(|j| j.kind == scriber::JointKind::Prismatic)
        .count();
    row(
        "robot",
        format!(
            "{}: {} joints ({} revolute, {} prismatic), {:.2} kg moving, gravity {:.2} m/s²",
            model.name(),
            model.dof(),
            model.dof() - prismatic,
            prismatic,
            model.total_mass(),
            model.gravity().norm()
        ),
    );
    let tool = model.joint_from_tcp().translation;
    row(
        "tool",
        format!(
            "TCP at ({:.1}, {:.1}, {:.1}) mm in the last joint frame",
            tool[0] * 1e3,
            tool[1] * 1e3,
            tool[2] * 1e3
        ),
    );
    let start: Vec<String> = task
        .start
        .iter()
        .zip(joints)
        .map(|(q, j)| match j.kind {
            scriber::JointKind::Revolute => format!("{:.2}°", q.to_degrees()),
            scriber::JointKind::Prismatic => format!("{:.1} mm", q * 1e3),
        })
        .collect();
    row("start pose", start.join(", "));
    let w = &task.wall;
    let v = |a: &scriber::math::Vec3| format!("({:.3}, {:.3}, {:.3})", a[0], a[1], a[2]);
    row(
        "wall",
        format!(
            "through {} m, normal {} towards the pen, up {} (base frame)",
            v(&w.point),
            v(&w.normal),
            v(&w.up)
        ),
    );
    let lines = task
        .path
        .segments
        .iter()
        .filter(|s| matches!(s, scriber::task::drawing::Segment::Line { .. }))
        .count();
    row(
        "drawing",
        format!(
            "{} segments ({} lines, {} arcs), {:.1} mm long, {}",
            task.path.segments.len(),
            lines,
            task.path.segments.len() - lines,
            task.path.length() * 1e3,
            if task.path.is_closed() { "closed" } else { "open" }
        ),
    );
    row(
        "force",
        format!(
            "{:.2} N pressed into the wall, Coulomb friction coefficient {}",
            task.contact.force, task.contact.friction
        ),
    );
    let samples = task.schedule.sample_count();
    let duration = task.schedule.duration();
    row(
        "timing",
        format!(
            "{samples} samples over {duration:.2} s, {:.3} ms apart at the first segment",
            task.schedule.segments.first().map_or(0.0, |s| s.dt()) * 1e3
        ),
    );
    let solver = match task.integrator {
        Integrator::Euler => "open-loop explicit Euler (the founding report's)".to_string(),
        Integrator::ClosedLoop {
            position_gain,
            orientation_gain,
        } => format!("closed-loop resolved rate, gains {position_gain} 1/s (position), {orientation_gain} 1/s (orientation)"),
        Integrator::Rk4 => "open-loop fourth-order Runge-Kutta".to_string(),
    };
    row(
        "solver",
        format!(
            "{solver}; minimum-norm damped rates below σ = {}",
            task.solve.singular_threshold
        ),
    );
    row(
        "torques",
        if task.dynamics == Dynamics::Full {
            "full dynamics: gravity + contact + inertial and Coriolis".to_string()
        } else {
            "quasi-static: gravity + contact".to_string()
        },
    );
    for note in &scenario.notes {
        row("note", note.clone());
    }
    rows
}

/// The summary table of a run.
pub fn summary_table(scenario: &Scenario, summary: &Summary) -> SummaryTable {
    let joints = scenario.task.model.joints();
    let stats: &JointStats = &summary.torque;
    let (mean, rms, peak) = (stats.mean(), stats.rms(), stats.peak());
    let (margin, usage) = (summary.torque_margin(), summary.torque_utilisation());
    let speed_usage = summary.speed_utilisation();
    let acceleration_usage = summary.acceleration_utilisation();
    let rows = joints
        .iter()
        .enumerate()
        .map(|(i, j)| JointRow {
            name: format!("joint {}", i + 1),
            unit: j.kind.effort_unit().to_string(),
            max: stats.max[i],
            min: stats.min[i],
            mean: mean[i],
            rms: rms[i],
            peak: peak[i],
            rated: summary.rated[i],
            margin: margin[i],
            utilisation: usage[i],
            peak_speed: summary.speed_peaks[i].value.abs(),
            peak_speed_time_s: summary.speed_peaks[i].at.time,
            speed_limit: summary.speed_limits[i],
            speed_utilisation: speed_usage[i],
            speed_unit: j.kind.speed_unit().to_string(),
            peak_acceleration: summary.acceleration_peaks[i].value.abs(),
            peak_acceleration_time_s: summary.acceleration_peaks[i].at.time,
            acceleration_limit: summary.acceleration_limits[i],
            acceleration_utilisation: acceleration_usage[i],
        })
        .collect();
    let mut figures = vec![(
        "max tracking error".to_string(),
        format!(
            "{:.4} mm at t = {:.2} s",
            summary.max_tracking_error * 1e3,
            summary.max_tracking_error_time
        ),
    )];
    if summary.closed_path {
        figures.push((
            "shape closure".into(),
            format!("{:.4} mm", summary.closure_error * 1e3),
        ));
    }
    figures.push(("end error".into(), format!("{:.4} mm", summary.end_error * 1e3)));
    figures.push((
        "orientation drift".into(),
        format!("{:.4}°", summary.max_orientation_error.to_degrees()),
    ));
    figures.push((
        "largest distance from the wall".into(),
        format!("{:.4} mm", summary.max_wall_distance * 1e3),
    ));
    figures.push((
        "smallest singular value".into(),
        format!(
            "{:.3e} at t = {:.2} s (rank {} at worst, {} samples below the threshold)",
            summary.min_singular_value,
            summary.min_singular_value_time,
            summary.min_rank,
            summary.singular_samples
        ),
    ));
    let violations: Vec<ViolationRow> = summary
        .violations
        .iter()
        .map(|v| ViolationRow {
            kind: v.kind.label().to_string(),
            joint: v.joint,
            time_s: v.time,
            limit: v.limit,
            worst: v.worst,
            samples: v.samples,
            text: v.describe(),
        })
        .collect();
    // Broken limits are listed above, from the violations; the warnings are the rest.
    let warnings = summary.warnings.iter().map(ToString::to_string).collect();
    SummaryTable {
        samples: summary.samples,
        duration_s: summary.duration,
        joints: rows,
        figures,
        violations,
        warnings,
    }
}
