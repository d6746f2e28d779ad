//! What the shape figure keeps while a run streams its samples (the pen's trace on the
//! wall, at every torque bucket's ends and every change of the pen), and the figures of the
//! finished run.

use super::{write_shape, write_speed, write_torques, Series, ShapePlot, SpeedPlot, TorquePlot};
use crate::output::decimate::TorqueEnvelope;
use crate::output::names;
use anyhow::Result;
use scriber::task::scenario::Scenario;
use scriber::task::simulate::Dynamics;
use std::path::Path;

/// The pen tip on the wall kept while streaming: at every torque bucket's ends and every
/// change of the pen (the buckets come from the run's one torque envelope).
#[derive(Default)]
pub struct FigureRecorder {
    /// The pen tip on the wall while the pen is down, mm; strokes separated by NaN.
    drawn: Vec<[f64; 2]>,
    /// Whether the previous sample had the pen down.
    pen_down: Option<bool>,
}

impl FigureRecorder {
    /// An empty trace.
    pub fn new() -> Self {
        FigureRecorder::default()
    }

    /// Feeds one sample: whether its pen is down, the pen tip at `wall_mm` on the wall (mm),
    /// whether the sample `opens` a torque bucket and whether it `closes` one.
    pub fn add(&mut self, pen_down: bool, wall_mm: [f64; 2], opens: bool, closes: bool) {
        // Every change of the pen is kept, so strokes start and end where they do.
        match (self.pen_down, pen_down) {
            (Some(false), true) | (None, true) => self.drawn.push(wall_mm),
            (Some(true), false) => self.drawn.extend([wall_mm, [f64::NAN, f64::NAN]]),
            _ => {}
        }
        self.pen_down = Some(pen_down);
        if opens && pen_down {
            self.drawn.push(wall_mm);
        }
        if closes {
            self.bucket_closed(wall_mm);
        }
    }

    /// Ends the trace; `closes`: the end of the run closed a torque bucket.
    pub fn finish(&mut self, closes: bool) {
        let wall_mm = self.drawn.last().copied().unwrap_or([0.0, 0.0]);
        if closes {
            self.bucket_closed(wall_mm);
        }
    }

    fn bucket_closed(&mut self, wall_mm: [f64; 2]) {
        if self.pen_down != Some(false) {
            self.drawn.push(wall_mm);
        }
    }

    /// Writes `shape.svg/png` and `torques.svg/png` of `scenario`'s finished run, whose torque
    /// envelope is `torques`, into `out`.
    pub fn write(&self, torques: &TorqueEnvelope, scenario: &Scenario, out: &Path) -> Result<()> {
        let plots = self;
        let task = &scenario.task;
        let mm = |p: &[f64; 2]| [p[0] * 1e3, p[1] * 1e3];
        let gap = [f64::NAN, f64::NAN];
        let strokes = task.path.stroke_polylines(96);
        let ideal: Vec<[f64; 2]> = strokes
            .iter()
            .flat_map(|stroke| stroke.iter().map(mm).chain(std::iter::once(gap)))
            .collect();
        let travel: Vec<[f64; 2]> = task
            .path
            .travel_moves()
            .iter()
            .flat_map(|[a, b]| [mm(a), mm(b), gap])
            .collect();
        let stroke_starts: Vec<[f64; 2]> = if strokes.len() > 1 {
            strokes.iter().map(|stroke| mm(&stroke[0])).collect()
        } else {
            Vec::new()
        };
        let start = mm(&task.path.segments[0].start());
        let title = format!("{}: drawn path on the wall", scenario.name);
        write_shape(
            &out.join(names::SHAPE_SVG),
            &out.join(names::SHAPE_PNG),
            &ShapePlot {
                title: &title,
                ideal: &ideal,
                drawn: &plots.drawn,
                start,
                travel: &travel,
                stroke_starts: &stroke_starts,
            },
        )?;
        let labels: Vec<String> = (1..=task.model.dof()).map(|i| format!("joint {i}")).collect();
        let units: Vec<&str> = task.model.joints().iter().map(|j| j.kind.effort_unit()).collect();
        let rated = task.model.rated_torques();
        let mut series = vec![Series {
            label: "total",
            per_joint: torques.part(0),
        }];
        let full = task.dynamics == Dynamics::Full;
        let parts = [("gravity", 1), ("contact", 2), ("inertial", 3)];
        for (label, s) in parts {
            if s == 3 && !full {
                continue;
            }
            series.push(Series {
                label,
                per_joint: torques.part(s),
            });
        }
        let segments = &task.path.segments;
        let stroke_start_times: Vec<f64> = if task.path.stroke_count() > 1 {
            (0..segments.len())
                .filter(|&k| segments[k].pen_down() && (k == 0 || !segments[k - 1].pen_down()))
                .map(|k| task.schedule.segments[k].start_time)
                .collect()
        } else {
            Vec::new()
        };
        let title = format!("{} on {}: joint torques", scenario.name, task.model.name());
        write_torques(
            &out.join(names::TORQUES_SVG),
            &out.join(names::TORQUES_PNG),
            &TorquePlot {
                title: &title,
                time: torques.time(),
                series: &series,
                joint_labels: &labels,
                units: &units,
                rated: &rated,
                segment_boundaries: &task.schedule.boundaries(),
                stroke_starts: &stroke_start_times,
            },
        )?;
        if let Some(fastest) = &scenario.fastest {
            let title = format!(
                "{} on {}: fastest timing, {:.3} s, pen speed by binding limit",
                scenario.name,
                task.model.name(),
                fastest.duration()
            );
            write_speed(
                &out.join(names::SPEED_SVG),
                &out.join(names::SPEED_PNG),
                &SpeedPlot {
                    title: &title,
                    profile: &fastest.profile,
                },
            )?;
        }
        Ok(())
    }
}
