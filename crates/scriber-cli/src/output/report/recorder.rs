//! Keeps, while a run streams its samples, the bounded share of them the report displays.
//!
//! Torque curves are the run's one torque envelope ([`crate::output::recorder`]) coarsened
//! to [`TORQUE_BUCKETS`] buckets of the minimum and the maximum of every series, so peaks
//! survive decimation; the replay keeps every `stride`-th sample (and the last), with
//! the arm's frame origins from forward kinematics. Memory is bounded by the display size,
//! whatever the number of samples; the CSV is never decimated.

use super::data::{JointCurves, Replay, ReportData, TorqueSeries, WallPath, WallPlane};
use crate::output::decimate::TorqueEnvelope;
use crate::output::run::DrawRun;
use scriber::algorithm::forward_kinematics;
use scriber::math::Vec3;
use scriber::model::{Data, Model};
use scriber::task::scenario::Scenario;
use scriber::task::simulate::{Dynamics, Sample};

/// At most this many torque buckets (two display points each).
pub const TORQUE_BUCKETS: usize = 1000;
/// At most this many replay samples (plus the last one).
pub const REPLAY_SAMPLES: usize = 2000;

/// Whether the pen touches the wall at `sample`.
fn pen_down(sample: &Sample) -> bool {
    sample.pen_down
}

/// Collects what the report shows while the run streams its samples; see the module docs.
pub struct ReportRecorder {
    model: Model,
    data: Data,
    wall: scriber::task::Wall,
    stride: usize,
    time: Vec<f64>,
    chain: Vec<f64>,
    /// Which of `[base, joint 1, link 1, joint 2, link 2, ..., tcp]` the chain keeps
    /// (coinciding origins are dropped once, from the first sample: they are rigidly
    /// attached, so they coincide at every `q`).
    chain_points: Option<Vec<usize>>,
    joint_axes: Vec<f64>,
    tcp_axes: Vec<f64>,
    pen_down: Vec<bool>,
    drawn_mm: Vec<[f64; 2]>,
    /// The last sample's `q`, time and pen state, recorded at the end if the stride skipped it.
    last: Option<(Vec<f64>, f64, bool, usize)>,
}

/// Coordinates rounded to 10 µm: plenty for a picture, and short in JSON.
fn round_m(x: f64) -> f64 {
    (x * 1e5).round() / 1e5
}

/// Rounded to 6 significant digits: short in JSON, far below what a plot resolves.
fn round_sig(x: f64) -> f64 {
    if x == 0.0 || !x.is_finite() {
        return x;
    }
    format!("{x:.5e}").parse().unwrap_or(x)
}

impl ReportRecorder {
    /// A recorder for `scenario`'s run.
    pub fn new(scenario: &Scenario) -> Self {
        let task = &scenario.task;
        let samples = task.schedule.sample_count();
        let model = task.model.clone();
        ReportRecorder {
            data: Data::new(&model),
            model,
            wall: task.wall,
            stride: samples.div_ceil(REPLAY_SAMPLES).max(1),
            time: Vec::new(),
            chain: Vec::new(),
            chain_points: None,
            joint_axes: Vec::new(),
            tcp_axes: Vec::new(),
            pen_down: Vec::new(),
            drawn_mm: Vec::new(),
            last: None,
        }
    }

    /// Feeds one sample of the run.
    pub fn add(&mut self, sample: &Sample) {
        let down = pen_down(sample);
        if sample.index % self.stride == 0 {
            self.record_pose(sample.q, sample.time, down);
            self.last = None;
        } else {
            match &mut self.last {
                Some((q, time, pen, index)) => {
                    q.copy_from_slice(sample.q);
                    (*time, *pen, *index) = (sample.time, down, sample.index);
                }
                None => self.last = Some((sample.q.to_vec(), sample.time, down, sample.index)),
            }
        }
    }

    fn record_pose(&mut self, q: &[f64], time: f64, down: bool) {
        forward_kinematics(&self.model, &mut self.data, q);
        let mut points: Vec<Vec3> = vec![Vec3::zeros()];
        for (joint, link) in self.data.base_from_joint.iter().zip(&self.data.base_from_link) {
            points.push(joint.translation);
            points.push(link.translation);
        }
        let tcp = self.data.base_from_tcp;
        points.push(tcp.translation);
        let keep = self.chain_points.get_or_insert_with(|| {
            let mut keep = vec![0];
            for i in 1..points.len() {
                let previous = points[*keep.last().expect("the base is kept")];
                // The TCP is always kept: the tool is the chain's last segment.
                if (points[i] - previous).norm() > 1e-6 || i == points.len() - 1 {
                    keep.push(i);
                }
            }
            keep
        });
        for &i in keep.iter() {
            self.chain.extend(points[i].iter().map(|&x| round_m(x)));
        }
        for joint in &self.data.base_from_joint {
            let z = joint.rotation.column(2);
            self.joint_axes.extend(z.iter().map(|&x| round_m(x)));
        }
        for c in 0..3 {
            self.tcp_axes
                .extend(tcp.rotation.column(c).iter().map(|&x| round_m(x)));
        }
        self.time.push(time);
        self.pen_down.push(down);
        let w = self.wall.to_wall(&tcp.translation);
        self.drawn_mm.push([round_m(w[0] * 1e3), round_m(w[1] * 1e3)]);
    }

    /// Closes the recording and assembles the report of `run`, whose torque envelope is
    /// `torques`.
    pub fn finish(mut self, run: &DrawRun, torques: &TorqueEnvelope) -> ReportData {
        let (scenario, summary) = (run.scenario, &run.summary);
        let torques = torques.coarsened(TORQUE_BUCKETS);
        if let Some((q, time, down, _)) = self.last.take() {
            self.record_pose(&q, time, down);
        }
        let task = &scenario.task;
        let ideal_mm: Vec<[f64; 2]> = task
            .path
            .polyline(96)
            .iter()
            .map(|p| [round_m(p[0] * 1e3), round_m(p[1] * 1e3)])
            .collect();
        let ideal_strokes_mm: Vec<Vec<[f64; 2]>> = task
            .path
            .stroke_polylines(96)
            .iter()
            .map(|stroke| {
                stroke
                    .iter()
                    .map(|p| [round_m(p[0] * 1e3), round_m(p[1] * 1e3)])
                    .collect()
            })
            .collect();
        let rated = task.model.rated_torques();
        let parts: Vec<&[Vec<f64>]> = (0..4).map(|p| torques.part(p)).collect();
        let rounded = |v: &Vec<f64>| v.iter().map(|&x| round_sig(x)).collect::<Vec<_>>();
        let joints = task
            .model
            .joints()
            .iter()
            .enumerate()
            .map(|(j, joint)| JointCurves {
                name: format!("joint {}", j + 1),
                unit: joint.kind.effort_unit().to_string(),
                rated: rated[j],
                total: rounded(&parts[0][j]),
                gravity: rounded(&parts[1][j]),
                contact: rounded(&parts[2][j]),
                inertial: rounded(&parts[3][j]),
            })
            .collect();
        let keep = self.chain_points.clone().unwrap_or_default();
        let points_per_sample = keep.len();
        // Joint j's origin is point 1 + 2 j of the full chain; a dropped point coincides
        // with the kept one before it.
        let joint_points = (0..task.model.dof())
            .map(|j| keep.iter().rposition(|&k| k <= 1 + 2 * j).unwrap_or(0))
            .collect();
        ReportData {
            scriber_version: env!("CARGO_PKG_VERSION"),
            scenario_name: scenario.name.clone(),
            robot: task.model.name().to_string(),
            scenario: super::data::describe_scenario(scenario),
            summary: super::data::summary_table(scenario, summary),
            verdict: Some(run.headline.clone()),
            headroom: Some(
                run.details
                    .iter()
                    .map(|d| (d.topic.clone(), d.text.clone()))
                    .collect(),
            ),
            strokes: Some(summary.strokes),
            fastest: scenario
                .fastest
                .as_ref()
                .map(|fastest| fastest_section(scenario, fastest)),
            torques: TorqueSeries {
                time: torques.time().iter().map(|&t| round_sig(t)).collect(),
                segment_starts: task.schedule.segments.iter().map(|s| s.start_time).collect(),
                inertial: task.dynamics == Dynamics::Full,
                joints,
            },
            wall_path: WallPath {
                ideal_mm: ideal_mm.clone(),
                ideal_strokes_mm,
                drawn_mm: self.drawn_mm,
            },
            replay: Replay {
                scale: scene_scale(&self.chain),
                time: self.time,
                points_per_sample,
                chain: self.chain,
                joint_points,
                joint_axes: self.joint_axes,
                tcp_axes: self.tcp_axes,
                pen_down: self.pen_down,
                wall: wall_plane(&self.wall, &ideal_mm),
                up: {
                    let g = task.model.gravity();
                    let up = g.try_normalize(1e-12).map_or(Vec3::z(), |g| -g);
                    [up[0], up[1], up[2]]
                },
            },
        }
    }
}

/// The largest distance of any chain point from the base, m (at least 0.1 m).
fn scene_scale(chain: &[f64]) -> f64 {
    chain
        .chunks_exact(3)
        .map(|p| (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt())
        .fold(0.1, f64::max)
}

/// The piece of wall shown: the drawing's bounding box with a margin.
fn wall_plane(wall: &scriber::task::Wall, ideal_mm: &[[f64; 2]]) -> WallPlane {
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for p in ideal_mm {
        for a in 0..2 {
            lo[a] = lo[a].min(p[a] * 1e-3);
            hi[a] = hi[a].max(p[a] * 1e-3);
        }
    }
    if !lo[0].is_finite() {
        (lo, hi) = ([0.0; 2], [0.0; 2]);
    }
    let extent = (hi[0] - lo[0]).max(hi[1] - lo[1]);
    // A board around the drawing: large enough to read as a wall beside the arm.
    let margin = (0.3 * extent).max(0.15);
    let center = wall.to_base([(lo[0] + hi[0]) / 2.0, (lo[1] + hi[1]) / 2.0]);
    let array = |v: Vec3| [v[0], v[1], v[2]];
    WallPlane {
        origin: array(wall.point),
        center: array(center),
        normal: array(wall.normal),
        up: array(wall.up),
        right: array(wall.right),
        size: [hi[0] - lo[0] + 2.0 * margin, hi[1] - lo[1] + 2.0 * margin],
    }
}

/// The fastest timing's rows and figure for the report.
fn fastest_section(
    scenario: &Scenario,
    fastest: &scriber::task::fastest::Fastest,
) -> super::data::FastestSection {
    let duration = fastest.duration();
    let mut rows = vec![(
        "duration".to_string(),
        format!(
            "{duration:.3} s, {:.1}x the speed of the scenario's own timing ({:.3} s), every limit times {}",
            fastest.reference_duration / duration,
            fastest.reference_duration,
            fastest.safety
        ),
    )];
    for (limit, seconds) in &fastest.binding_time {
        rows.push((
            format!("{} binds", limit.describe()),
            format!("{seconds:.3} s ({:.0}% of the time)", 100.0 * seconds / duration),
        ));
    }
    if fastest.unbound_time >= 0.005 * duration {
        rows.push((
            "no limit binds".to_string(),
            format!(
                "{:.3} s ({:.0}% of the time)",
                fastest.unbound_time,
                100.0 * fastest.unbound_time / duration
            ),
        ));
    }
    rows.push((
        "found in".to_string(),
        format!(
            "{} pass{} of the time-optimal profile and the simulation{}",
            fastest.passes,
            if fastest.passes == 1 { "" } else { "es" },
            if fastest.within {
                String::new()
            } else {
                "; some samples are still over a limit (see the warnings)".to_string()
            }
        ),
    ));
    let title = format!("{}: pen speed by binding limit", scenario.name);
    // The page works without the figure: a rendering error leaves it out.
    let svg = crate::output::figures::speed_svg(&crate::output::figures::SpeedPlot {
        title: &title,
        profile: &fastest.profile,
    })
    .unwrap_or_default();
    super::data::FastestSection { rows, svg }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::output::recorder::RunRecorder;
    use scriber::task::simulate::simulate;
    use std::ops::ControlFlow;

    /// The bounded display keeps every torque extreme of the run and the run's end.
    #[test]
    fn decimation_is_bounded_and_keeps_extremes() {
        let scenario = Scenario::report();
        let mut recorder = RunRecorder::new(&scenario, true);
        let n = scenario.task.model.dof();
        let (mut lo, mut hi) = (vec![f64::INFINITY; n], vec![f64::NEG_INFINITY; n]);
        let mut last_time = 0.0;
        let summary = simulate(&scenario.task, |s| {
            recorder.add(s);
            for j in 0..n {
                lo[j] = lo[j].min(s.tau[j]);
                hi[j] = hi[j].max(s.tau[j]);
            }
            last_time = s.time;
            ControlFlow::Continue(())
        })
        .expect("the report scenario runs");
        let run = DrawRun::new(&scenario, summary, 0.0);
        let report = recorder.finish().report_data(&run).expect("a report");
        assert!(report.torques.time.len() <= 2 * TORQUE_BUCKETS);
        assert!(report.replay.time.len() <= REPLAY_SAMPLES + 1);
        assert_eq!(report.replay.time.last().copied(), Some(last_time));
        let k = report.replay.points_per_sample;
        assert_eq!(report.replay.chain.len(), 3 * k * report.replay.time.len());
        for (j, curves) in report.torques.joints.iter().enumerate() {
            assert_eq!(curves.total.len(), report.torques.time.len());
            let shown_min = curves.total.iter().copied().fold(f64::INFINITY, f64::min);
            let shown_max = curves.total.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            // Equal up to the display's rounding to 6 significant digits.
            let tol = 1e-5 * (1.0 + lo[j].abs().max(hi[j].abs()));
            assert!(
                (shown_min - lo[j]).abs() <= tol,
                "joint {j}: {shown_min} vs {}",
                lo[j]
            );
            assert!(
                (shown_max - hi[j]).abs() <= tol,
                "joint {j}: {shown_max} vs {}",
                hi[j]
            );
        }
    }

    /// The TCP axes of every replay sample, what the page draws at the pen tip: a
    /// right-handed orthonormal frame whose z runs along the pen (the chain's last segment of
    /// any length) to the tip, pressed into the wall while the pen is down, and turned from
    /// the first sample's frame by the orientation error the simulation reports.
    #[test]
    fn tcp_axes_are_the_pen_frame() {
        let urdf = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/ur5-urdf-pen.toml");
        let scenarios = [
            Scenario::report(),
            Scenario::load(std::path::Path::new(urdf)).expect("the URDF pen example loads"),
        ];
        for scenario in scenarios {
            let name = scenario.name.clone();
            let mut recorder = RunRecorder::new(&scenario, true);
            let mut drift = Vec::new();
            let summary = simulate(&scenario.task, |s| {
                recorder.add(s);
                drift.push((s.time, s.orientation_error));
                ControlFlow::Continue(())
            })
            .expect("the scenario runs");
            let run = DrawRun::new(&scenario, summary, 0.0);
            let report = recorder.finish().report_data(&run).expect("a report");
            let replay = &report.replay;
            let (k, n) = (replay.points_per_sample, replay.time.len());
            assert_eq!(replay.tcp_axes.len(), 9 * n, "{name}");
            let normal = scenario.task.wall.normal;
            let frame = |i: usize| {
                let a = &replay.tcp_axes[9 * i..9 * i + 9];
                scriber::math::Mat3::from_column_slice(a)
            };
            let first = frame(0);
            // Entries are rounded to 1e-5.
            let tol = 1e-4;
            for i in 0..n {
                let r = frame(i);
                let (x, y, z): (Vec3, Vec3, Vec3) =
                    (r.column(0).into(), r.column(1).into(), r.column(2).into());
                assert!(
                    (r.transpose() * r - scriber::math::Mat3::identity()).abs().max() < tol,
                    "{name} sample {i}: not orthonormal: {r}"
                );
                assert!(
                    (x.cross(&y) - z).norm() < tol,
                    "{name} sample {i}: not right-handed"
                );
                let point =
                    |j: usize| Vec3::from_column_slice(&replay.chain[3 * (k * i + j)..3 * (k * i + j + 1)]);
                let tip = point(k - 1);
                let pen = (0..k - 1)
                    .rev()
                    .map(|j| tip - point(j))
                    .find(|d| d.norm() > 1e-3)
                    .expect("a chain with some length");
                assert!(
                    (pen.normalize() - z).norm() < tol,
                    "{name} sample {i}: z {z:?} is not along the pen {pen:?}"
                );
                if replay.pen_down[i] {
                    assert!(
                        z.dot(&normal) < -0.99,
                        "{name} sample {i}: the pen is not pressed into the wall"
                    );
                }
                let error = drift
                    .iter()
                    .find(|(t, _)| *t == replay.time[i])
                    .expect("a sample at that time")
                    .1;
                // |R - R0| (Frobenius) is 2 sqrt(2) sin(angle / 2): well-conditioned near zero.
                let angle = 2.0 * ((r - first).norm() / (2.0 * 2f64.sqrt())).min(1.0).asin();
                assert!(
                    (angle - error).abs() < 1e-4,
                    "{name} sample {i}: turned {angle} rad from the start, the simulation says {error}"
                );
            }
        }
    }

    /// The chain ends at the TCP the simulation reports at the same time, and the drawn path
    /// is its projection on the wall.
    #[test]
    fn chain_ends_at_the_pen() {
        let scenario = Scenario::report();
        let mut recorder = RunRecorder::new(&scenario, true);
        let mut tcp = Vec::new();
        let summary = simulate(&scenario.task, |s| {
            recorder.add(s);
            tcp.push((s.time, s.tcp));
            ControlFlow::Continue(())
        })
        .expect("the report scenario runs");
        let run = DrawRun::new(&scenario, summary, 0.0);
        let report = recorder.finish().report_data(&run).expect("a report");
        let k = report.replay.points_per_sample;
        let wall = scenario.task.wall;
        for (i, &time) in report.replay.time.iter().enumerate() {
            let expected = tcp
                .iter()
                .find(|(t, _)| *t == time)
                .expect("a sample at that time")
                .1;
            let p = &report.replay.chain[3 * (k * i + k - 1)..3 * (k * i + k)];
            // Rounded to 10 µm.
            for a in 0..3 {
                assert!(
                    (p[a] - expected[a]).abs() <= 5.1e-6,
                    "sample {i}: {p:?} vs {expected}"
                );
            }
            let w = wall.to_wall(&expected);
            let drawn = report.wall_path.drawn_mm[i];
            assert!((w[0] * 1e3 - drawn[0]).abs() <= 5.1e-6 && (w[1] * 1e3 - drawn[1]).abs() <= 5.1e-6);
        }
        // The chain starts at the base.
        assert_eq!(&report.replay.chain[..3], &[0.0, 0.0, 0.0]);
    }
}
