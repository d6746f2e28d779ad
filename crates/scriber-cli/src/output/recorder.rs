//! The one per-sample recorder of a draw run: it feeds one torque envelope (at the figures'
//! resolution; the report shows it coarsened), the pen's trace for the shape figure and,
//! when a report is written, the report's 3D replay. Memory is bounded by the display sizes,
//! whatever the number of samples.

use super::decimate::TorqueEnvelope;
use super::figures::FigureRecorder;
use super::report::{ReportData, ReportRecorder};
use super::run::DrawRun;
use scriber::task::scenario::Scenario;
use scriber::task::simulate::Sample;
use scriber::task::Wall;

/// How many torque buckets the run keeps (two display points each): the figures' width.
pub const TORQUE_BUCKETS: usize = 4000;

/// A displayed torque series this small against the run's largest total torque is round-off
/// of a zero: the torques are sums of products of unit-size numbers, exact to some 1e-16 of
/// their size, and no joint the task loads carries a billionth of another's torque.
pub const ROUND_OFF: f64 = 1e-9;

/// What a run keeps for display while it streams its samples.
pub struct RunRecorder {
    wall: Wall,
    torques: TorqueEnvelope,
    figures: FigureRecorder,
    report: Option<ReportRecorder>,
}

/// What a finished run kept for display.
pub struct Recording {
    /// The torque envelope of every part and joint.
    pub torques: TorqueEnvelope,
    /// The pen's trace on the wall.
    pub figures: FigureRecorder,
    /// The report's replay, when a report is written.
    pub report: Option<ReportRecorder>,
}

impl RunRecorder {
    /// A recorder for `scenario`'s run; `report`: keep the report's replay too.
    pub fn new(scenario: &Scenario, report: bool) -> Self {
        let task = &scenario.task;
        RunRecorder {
            wall: task.wall,
            torques: TorqueEnvelope::new(task.schedule.sample_count(), TORQUE_BUCKETS, task.model.dof()),
            figures: FigureRecorder::new(),
            report: report.then(|| ReportRecorder::new(scenario)),
        }
    }

    /// Feeds one sample.
    pub fn add(&mut self, sample: &Sample) {
        let w = self.wall.to_wall(&sample.tcp);
        let opens = self.torques.between_buckets();
        let closes = self.torques.add(sample);
        self.figures
            .add(sample.pen_down, [w[0] * 1e3, w[1] * 1e3], opens, closes);
        if let Some(report) = &mut self.report {
            report.add(sample);
        }
    }

    /// Closes the last bucket at the end of the run; torques that are zero but for round-off
    /// are shown as zero ([`ROUND_OFF`]).
    pub fn finish(mut self) -> Recording {
        let closes = self.torques.flush();
        self.torques.zero_round_off(ROUND_OFF);
        self.figures.finish(closes);
        Recording {
            torques: self.torques,
            figures: self.figures,
            report: self.report,
        }
    }
}

impl Recording {
    /// The report page's data for `run`, if the run kept a report's replay.
    pub fn report_data(&mut self, run: &DrawRun) -> Option<ReportData> {
        self.report.take().map(|report| report.finish(run, &self.torques))
    }

    /// Writes the figures of `scenario`'s run into `out`.
    pub fn write_figures(&self, scenario: &Scenario, out: &std::path::Path) -> anyhow::Result<()> {
        self.figures.write(&self.torques, scenario, out)
    }
}
