//! What the figures keep while a run streams its samples (the torque envelope and the pen's
//! trace on the wall), and the figures of the finished run.

use super::{write_shape, write_torques, Series, ShapePlot, TorquePlot};
use crate::output::decimate::TorqueEnvelope;
use anyhow::Result;
use scriber::task::scenario::Scenario;
use scriber::task::simulate::{Dynamics, Sample};
use std::path::Path;

/// How many plot buckets to keep; each keeps its minimum and maximum, so peaks survive.
const PLOT_BUCKETS: usize = 4000;

/// Plot data kept while streaming: the torque envelope, and the pen tip on the wall at every
/// bucket's ends and every change of the pen.
pub struct FigureRecorder {
    torques: TorqueEnvelope,
    /// The pen tip on the wall while the pen is down, mm; strokes separated by NaN.
    drawn: Vec<[f64; 2]>,
    /// Whether the previous sample had the pen down.
    pen_down: Option<bool>,
}

impl FigureRecorder {
    /// A recorder for a run of `samples` samples of a `dof`-joint arm.
    pub fn new(samples: usize, dof: usize) -> Self {
        FigureRecorder {
            torques: TorqueEnvelope::new(samples, PLOT_BUCKETS, dof),
            drawn: Vec::new(),
            pen_down: None,
        }
    }

    /// Feeds one sample, the pen tip at `wall_mm` on the wall (mm).
    pub fn add(&mut self, sample: &Sample, wall_mm: [f64; 2]) {
        // Every change of the pen is kept, so strokes start and end where they do.
        match (self.pen_down, sample.pen_down) {
            (Some(false), true) | (None, true) => self.drawn.push(wall_mm),
            (Some(true), false) => self.drawn.extend([wall_mm, [f64::NAN, f64::NAN]]),
            _ => {}
        }
        self.pen_down = Some(sample.pen_down);
        if self.torques.between_buckets() && sample.pen_down {
            self.drawn.push(wall_mm);
        }
        if self.torques.add(sample) {
            self.bucket_closed(wall_mm);
        }
    }

    /// Closes the last bucket at the end of the run.
    pub fn finish(&mut self) {
        let wall_mm = self.drawn.last().copied().unwrap_or([0.0, 0.0]);
        if self.torques.flush() {
            self.bucket_closed(wall_mm);
        }
    }

    fn bucket_closed(&mut self, wall_mm: [f64; 2]) {
        if self.pen_down != Some(false) {
            self.drawn.push(wall_mm);
        }
    }

    /// Writes `shape.svg/png` and `torques.svg/png` of `scenario`'s finished run into `out`.
    pub fn write(&self, scenario: &Scenario, out: &Path) -> Result<()> {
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
            &out.join("shape.svg"),
            &out.join("shape.png"),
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
            per_joint: plots.torques.part(0),
        }];
        let full = task.dynamics == Dynamics::Full;
        let parts = [("gravity", 1), ("contact", 2), ("inertial", 3)];
        for (label, s) in parts {
            if s == 3 && !full {
                continue;
            }
            series.push(Series {
                label,
                per_joint: plots.torques.part(s),
            });
        }
        let title = format!("{} on {}: joint torques", scenario.name, task.model.name());
        write_torques(
            &out.join("torques.svg"),
            &out.join("torques.png"),
            &TorquePlot {
                title: &title,
                time: plots.torques.time(),
                series: &series,
                joint_labels: &labels,
                units: &units,
                rated: &rated,
                segment_boundaries: &task.schedule.boundaries(),
            },
        )?;
        Ok(())
    }
}
