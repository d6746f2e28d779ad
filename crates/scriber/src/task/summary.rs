//! Statistics of a drawing run, accumulated sample by sample (no sample is stored).

use crate::model::Model;

/// One kind of limit a sample can break.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ViolationKind {
    /// Joint position outside its range.
    PositionLimit,
    /// Joint speed above its limit.
    VelocityLimit,
    /// Joint torque magnitude above its rating.
    RatedTorque,
    /// The pen is farther from the ideal path than the tracking tolerance.
    Tracking,
}

impl ViolationKind {
    /// A short name for messages.
    pub fn label(self) -> &'static str {
        match self {
            ViolationKind::PositionLimit => "joint limit",
            ViolationKind::VelocityLimit => "velocity limit",
            ViolationKind::RatedTorque => "rated torque",
            ViolationKind::Tracking => "path not followed",
        }
    }
}

/// The first sample that broke a limit, and how often it was broken.
#[derive(Debug, Clone, PartialEq)]
pub struct Violation {
    /// What was broken.
    pub kind: ViolationKind,
    /// 1-based joint (0 for tracking, which concerns the whole arm).
    pub joint: usize,
    /// Time of the first violation, s.
    pub time: f64,
    /// 1-based segment of the first violation.
    pub segment: usize,
    /// The value at the first violation (rad, rad/s, N m or m).
    pub value: f64,
    /// The limit it broke.
    pub limit: f64,
    /// Number of samples that broke it.
    pub samples: usize,
    /// The worst value over the run.
    pub worst: f64,
}

impl Violation {
    /// A one-line human description.
    pub fn describe(&self) -> String {
        let who = if self.joint == 0 {
            "pen".to_string()
        } else {
            format!("joint {}", self.joint)
        };
        format!(
            "{}: {} first at t = {:.3} s (segment {}): {:.6} beyond {:.6}; {} samples, worst {:.6}",
            self.kind.label(),
            who,
            self.time,
            self.segment,
            self.value,
            self.limit,
            self.samples,
            self.worst
        )
    }
}

/// Per-joint running statistics of one quantity.
#[derive(Debug, Clone, PartialEq)]
pub struct JointStats {
    /// Largest value, one a joint.
    pub max: Vec<f64>,
    /// Smallest value.
    pub min: Vec<f64>,
    sum: Vec<f64>,
    sum_squares: Vec<f64>,
    count: usize,
}

impl JointStats {
    /// Empty statistics for `n` joints.
    pub fn new(n: usize) -> Self {
        JointStats {
            max: vec![f64::NEG_INFINITY; n],
            min: vec![f64::INFINITY; n],
            sum: vec![0.0; n],
            sum_squares: vec![0.0; n],
            count: 0,
        }
    }

    /// Adds one sample.
    pub fn add(&mut self, values: &[f64]) {
        let columns = self
            .max
            .iter_mut()
            .zip(self.min.iter_mut())
            .zip(self.sum.iter_mut().zip(self.sum_squares.iter_mut()));
        for (((max, min), (sum, squares)), &v) in columns.zip(values) {
            *max = max.max(v);
            *min = min.min(v);
            *sum += v;
            *squares += v * v;
        }
        self.count += 1;
    }

    /// Mean over the samples.
    pub fn mean(&self) -> Vec<f64> {
        self.sum.iter().map(|s| s / self.count.max(1) as f64).collect()
    }

    /// Root mean square.
    pub fn rms(&self) -> Vec<f64> {
        self.sum_squares
            .iter()
            .map(|s| (s / self.count.max(1) as f64).sqrt())
            .collect()
    }

    /// Largest magnitude, `max(|max|, |min|)`.
    pub fn peak(&self) -> Vec<f64> {
        self.max
            .iter()
            .zip(&self.min)
            .map(|(a, b)| a.abs().max(b.abs()))
            .collect()
    }
}

/// Everything a run reports.
#[derive(Debug, Clone, PartialEq)]
pub struct Summary {
    /// Robot name.
    pub robot: String,
    /// Number of samples (the start plus one after every step).
    pub samples: usize,
    /// Duration, s.
    pub duration: f64,
    /// Total joint torque `tau`, N m.
    pub torque: JointStats,
    /// Gravity part `g(q)`.
    pub gravity: JointStats,
    /// Contact part `-J^T F`.
    pub contact: JointStats,
    /// Inertial and Coriolis part (zero in quasi-static runs).
    pub inertial: JointStats,
    /// Joint positions, rad or m.
    pub position: JointStats,
    /// Joint speeds, rad/s or m/s.
    pub velocity: JointStats,
    /// Rated torque a joint, where known.
    pub rated: Vec<Option<f64>>,
    /// Largest distance between the pen and the ideal path, m, and when.
    pub max_tracking_error: f64,
    /// Time of the largest tracking error, s.
    pub max_tracking_error_time: f64,
    /// Largest distance of the pen from the wall plane (either side) while the pen is down, m.
    pub max_wall_distance: f64,
    /// Largest orientation error from the start orientation, rad.
    pub max_orientation_error: f64,
    /// Distance between where the pen ended and where it started, m. For a closed drawing it
    /// is the gap left in the drawn shape. With several strokes or pen-up moves: the largest
    /// such gap over the closed strokes (0 if none is closed).
    pub closure_error: f64,
    /// Distance between the pen's end and the ideal end of the path, m.
    pub end_error: f64,
    /// Whether the ideal drawing is closed (with several strokes: whether any stroke is).
    pub closed_path: bool,
    /// Number of strokes.
    pub strokes: usize,
    /// In-plane pen-up travel in the order drawn, m (end of a stroke to start of the next).
    pub pen_up_travel: f64,
    /// What the pen-up travel would be in the file's order and directions, m.
    pub file_order_travel: f64,
    /// Smallest `sigma_min` of the Jacobian met, and at what time.
    pub min_singular_value: f64,
    /// Time of `min_singular_value`, s.
    pub min_singular_value_time: f64,
    /// Samples at which the smallest singular value was below the solver's threshold.
    pub singular_samples: usize,
    /// Smallest rank of the Jacobian met.
    pub min_rank: usize,
    /// Smallest manipulability met.
    pub min_manipulability: f64,
    /// Limits broken, first occurrence of each kind and joint.
    pub violations: Vec<Violation>,
    /// Warnings for the user, in plain words.
    pub warnings: Vec<String>,
}

impl Summary {
    /// An empty summary for `model`.
    pub fn new(model: &Model) -> Summary {
        let n = model.dof();
        Summary {
            robot: model.name().to_string(),
            samples: 0,
            duration: 0.0,
            torque: JointStats::new(n),
            gravity: JointStats::new(n),
            contact: JointStats::new(n),
            inertial: JointStats::new(n),
            position: JointStats::new(n),
            velocity: JointStats::new(n),
            rated: model.rated_torques(),
            max_tracking_error: 0.0,
            max_tracking_error_time: 0.0,
            max_wall_distance: 0.0,
            max_orientation_error: 0.0,
            closure_error: 0.0,
            end_error: 0.0,
            closed_path: false,
            strokes: 0,
            pen_up_travel: 0.0,
            file_order_travel: 0.0,
            min_singular_value: f64::INFINITY,
            min_singular_value_time: 0.0,
            singular_samples: 0,
            min_rank: usize::MAX,
            min_manipulability: f64::INFINITY,
            violations: Vec::new(),
            warnings: Vec::new(),
        }
    }

    /// Margin to the rated torque a joint: `rated - peak |tau|`, N m (negative: exceeded).
    pub fn torque_margin(&self) -> Vec<Option<f64>> {
        self.torque
            .peak()
            .iter()
            .zip(&self.rated)
            .map(|(p, r)| r.map(|r| r - p))
            .collect()
    }

    /// Peak torque as a fraction of the rated torque.
    pub fn torque_utilisation(&self) -> Vec<Option<f64>> {
        self.torque
            .peak()
            .iter()
            .zip(&self.rated)
            .map(|(p, r)| r.map(|r| p / r))
            .collect()
    }

    /// Records a violation sample; keeps the first occurrence and counts the rest.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn record(
        &mut self,
        kind: ViolationKind,
        joint: usize,
        time: f64,
        segment: usize,
        value: f64,
        limit: f64,
    ) {
        if let Some(v) = self
            .violations
            .iter_mut()
            .find(|v| v.kind == kind && v.joint == joint)
        {
            v.samples += 1;
            if value.abs() > v.worst.abs() {
                v.worst = value;
            }
            return;
        }
        self.violations.push(Violation {
            kind,
            joint,
            time,
            segment,
            value,
            limit,
            samples: 1,
            worst: value,
        });
    }
}
