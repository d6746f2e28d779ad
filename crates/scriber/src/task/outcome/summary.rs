//! Statistics of a drawing run, accumulated sample by sample (no sample is stored).

pub use super::violation::{Violation, ViolationKind, When};
use super::warning::Warning;
use crate::model::Model;

/// The largest magnitude of a joint's torque (or speed) and when it happened.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Peak {
    /// The torque at the peak, signed, N m (N); or the speed, rad/s (m/s).
    pub value: f64,
    /// When.
    pub at: When,
}

/// The pressing forces at which one joint stays within its rating at every sample so far:
/// the interval `[lowest, highest]`, N, with the samples that set its ends (see
/// [`crate::task::verdict`] for the formula). `lowest > highest` means no force works.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HeadroomInterval {
    /// The smallest admissible force, N (`-inf`: no lower bound).
    pub lowest: f64,
    /// The largest admissible force, N (`+inf`: unbounded).
    pub highest: f64,
    /// The sample that set `lowest`.
    pub lowest_at: Option<When>,
    /// The sample that set `highest`.
    pub highest_at: Option<When>,
}

/// The share of a rating the force headroom keeps back: the headroom is the largest force
/// that keeps every joint within `(1 - RATING_ROUND_OFF) * rating`. A re-run at that force
/// adds the contact torque in another order of operations (and full dynamics evaluates all
/// parts at once), which moves a torque by some 1e-16 of its size; without the margin the
/// binding joint could land an ulp over its rating. It moves the headroom by
/// `1e-12 * rating / lever arm`, some 1e-10 N.
pub const RATING_ROUND_OFF: f64 = 1e-12;

/// A contact torque per newton (a lever arm, m) this small is round-off of a zero: the
/// rounding error of `J^T u` is about `1e-16` times the arm's size (~1 m), and no physical
/// lever arm is a picometre.
pub const PER_NEWTON_ZERO: f64 = 1e-12;

impl HeadroomInterval {
    /// Every force admissible.
    pub fn unbounded() -> Self {
        HeadroomInterval {
            lowest: f64::NEG_INFINITY,
            highest: f64::INFINITY,
            lowest_at: None,
            highest_at: None,
        }
    }

    /// Intersects with the forces `f` that keep `|other + f per_newton| <= rated` at one
    /// sample (`other`: the torque without the contact part; `per_newton`: the contact
    /// torque per newton of pressing force, zero below [`PER_NEWTON_ZERO`]).
    pub fn add(&mut self, other: f64, per_newton: f64, rated: f64, at: When) {
        if per_newton.abs() <= PER_NEWTON_ZERO {
            if other.abs() > rated {
                // No force helps: empty at this sample.
                if self.highest > f64::NEG_INFINITY {
                    self.highest = f64::NEG_INFINITY;
                    self.highest_at = Some(at);
                }
            }
            return;
        }
        let (a, b) = ((-rated - other) / per_newton, (rated - other) / per_newton);
        let (low, high) = if per_newton > 0.0 { (a, b) } else { (b, a) };
        if high < self.highest {
            self.highest = high;
            self.highest_at = Some(at);
        }
        if low > self.lowest {
            self.lowest = low;
            self.lowest_at = Some(at);
        }
    }

    /// The largest force `>= 0` in the interval, N: `None` if there is none, `+inf` if
    /// unbounded.
    pub fn largest_force(&self) -> Option<f64> {
        (self.highest >= self.lowest.max(0.0)).then_some(self.highest)
    }
}

/// The closest approach of a link's capsule to the wall plane.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinkClearance {
    /// 1-based link ([`crate::task::clearance`]).
    pub link: usize,
    /// Signed clearance, m: negative when the capsule reaches through the wall.
    pub distance: f64,
    /// When.
    pub at: When,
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
    /// Speed limit a joint, rad/s (m/s), where known.
    pub speed_limits: Vec<Option<f64>>,
    /// Acceleration limit a joint, rad/s^2 (m/s^2), where known.
    pub acceleration_limits: Vec<Option<f64>>,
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
    /// Warnings for the user, typed, printed in plain words by `Display`: every warning but
    /// the broken limits, which are [`Summary::violations`] (stored once);
    /// [`Summary::all_warnings`] gives both in the order they are printed.
    pub warnings: Vec<Warning>,
    /// The largest `|tau|` of each joint and when it happened.
    pub torque_peaks: Vec<Peak>,
    /// The largest `|qd|` of each joint and when it happened.
    pub speed_peaks: Vec<Peak>,
    /// The largest `|qdd|` of each joint and when it happened.
    pub acceleration_peaks: Vec<Peak>,
    /// The largest `|tau - tau_inertial|` of each joint (gravity and contact alone): what
    /// the peak would be without inertial torques, so the verdict can tell a peak the
    /// dynamics set from one the drawing sets.
    pub peaks_without_inertia: Vec<f64>,
    /// Per joint, the pressing forces that keep it within its rating along the whole run
    /// (`None` for a joint without a rating, or for all joints when the run presses with
    /// 0 N, which leaves the contact direction's torque unknown).
    pub headroom: Vec<Option<HeadroomInterval>>,
    /// The pressing force of the run, N (what the headroom is relative to).
    pub force: f64,
    /// The closest any link (the pen's excepted) came to the wall.
    pub link_clearance: Option<LinkClearance>,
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
            speed_limits: model.joints().iter().map(|j| j.max_velocity).collect(),
            acceleration_limits: model.joints().iter().map(|j| j.max_acceleration).collect(),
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
            torque_peaks: vec![Peak::default(); n],
            speed_peaks: vec![Peak::default(); n],
            acceleration_peaks: vec![Peak::default(); n],
            peaks_without_inertia: vec![0.0; n],
            headroom: model
                .rated_torques()
                .iter()
                .map(|r| r.map(|_| HeadroomInterval::unbounded()))
                .collect(),
            force: 0.0,
            link_clearance: None,
        }
    }

    /// The largest pressing force at which every rated joint stays within its rating along
    /// the whole run, the joint that binds there and when: `None` when no joint has a
    /// rating or the run pressed with 0 N; `Some((f, joint, at))` with `f = +inf` when the
    /// force never binds and `f = None` when no force >= 0 works (the rating is broken by
    /// gravity or motion alone).
    pub fn force_headroom(&self) -> Option<(Option<f64>, usize, Option<When>)> {
        let mut best: Option<(Option<f64>, usize, Option<When>)> = None;
        for (i, interval) in self.headroom.iter().enumerate() {
            let Some(interval) = interval else { continue };
            let force = interval.largest_force();
            let at = match force {
                Some(_) => interval.highest_at,
                None => interval.highest_at.or(interval.lowest_at),
            };
            let rank = |f: Option<f64>| f.unwrap_or(f64::NEG_INFINITY);
            if best.is_none_or(|(f, _, _)| rank(force) < rank(f)) {
                best = Some((force, i + 1, at));
            }
        }
        best
    }

    /// Every warning of the run in the order they are printed: the run's own (a singular
    /// Jacobian, the timing's acceleration spikes), then each broken limit as a
    /// [`Warning::Violation`], then the shape's and the spike episodes.
    pub fn all_warnings(&self) -> Vec<Warning> {
        let leading = self
            .warnings
            .iter()
            .take_while(|w| matches!(w, Warning::Singular { .. } | Warning::AccelerationSpike))
            .count();
        let (before, after) = self.warnings.split_at(leading);
        before
            .iter()
            .cloned()
            .chain(self.violations.iter().cloned().map(Warning::Violation))
            .chain(after.iter().cloned())
            .collect()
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

    /// Peak speed as a fraction of the speed limit.
    pub fn speed_utilisation(&self) -> Vec<Option<f64>> {
        self.speed_peaks
            .iter()
            .zip(&self.speed_limits)
            .map(|(p, limit)| limit.map(|limit| p.value.abs() / limit))
            .collect()
    }

    /// Peak acceleration as a fraction of the acceleration limit.
    pub fn acceleration_utilisation(&self) -> Vec<Option<f64>> {
        self.acceleration_peaks
            .iter()
            .zip(&self.acceleration_limits)
            .map(|(p, limit)| limit.map(|limit| p.value.abs() / limit))
            .collect()
    }

    /// Records a sample that broke a limit, `at` where it lies in the run; keeps the first
    /// occurrence and counts the rest.
    pub(crate) fn record(&mut self, kind: ViolationKind, joint: usize, at: When, value: f64, limit: f64) {
        if let Some(v) = self
            .violations
            .iter_mut()
            .find(|v| v.kind == kind && v.joint == joint)
        {
            v.samples += 1;
            // Against the limit this sample broke: a joint may leave its range on either side.
            let excess = kind.excess(value, limit);
            if excess > v.worst_excess {
                v.worst = value;
                v.worst_excess = excess;
            }
            return;
        }
        self.violations.push(Violation {
            kind,
            joint,
            time: at.time,
            segment: at.segment,
            value,
            limit,
            samples: 1,
            worst: value,
            stroke: at.stroke,
            worst_excess: kind.excess(value, limit),
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The worst value is the one furthest past the limit it broke: below a positive lower
    /// limit that is the smallest value (the Kinova run that reported 0.331593 beyond 0.331613
    /// while its joint went down to 0.2213), beyond a rating the largest magnitude, and for a
    /// joint that leaves its range on both sides the side it leaves further.
    #[test]
    fn the_worst_value_is_the_one_furthest_past_the_limit() {
        let model = crate::catalog::load("ur3").unwrap();
        let mut s = Summary::new(&model);
        let at = When {
            time: 0.0,
            segment: 1,
            stroke: 1,
        };
        for q in [0.331043, 0.2213, 0.331593] {
            s.record(ViolationKind::PositionLimit, 3, at, q, 0.331613);
        }
        for tau in [-30.0, 29.0, -31.5, 31.0] {
            s.record(ViolationKind::RatedTorque, 2, at, tau, 28.0);
        }
        // Below -1.0 by 0.1, then above 1.0 by 0.3, then below by 0.2.
        for (q, limit) in [(-1.1, -1.0), (1.3, 1.0), (-1.2, -1.0)] {
            s.record(ViolationKind::PositionLimit, 5, at, q, limit);
        }
        let worst = |kind, joint| {
            let v = s
                .violations
                .iter()
                .find(|v| v.kind == kind && v.joint == joint)
                .unwrap();
            (v.worst, v.samples)
        };
        assert_eq!(worst(ViolationKind::PositionLimit, 3), (0.2213, 3));
        assert_eq!(worst(ViolationKind::RatedTorque, 2), (-31.5, 4));
        assert_eq!(worst(ViolationKind::PositionLimit, 5), (1.3, 3));
    }

    /// Hand-solved intervals of `|a + f b| <= 20`: `(a, b) = (10, 2)` gives `[-15, 5]`,
    /// `(-30, 4)` gives `[2.5, 12.5]`, `(5, -1)` gives `[-15, 25]` (ends swapped); together
    /// `[2.5, 5]`. A sample with `b = 0` and `|a| > 20` empties it.
    #[test]
    fn headroom_intervals_intersect_as_solved_by_hand() {
        let at = |time| When {
            time,
            segment: 1,
            stroke: 1,
        };
        let mut h = HeadroomInterval::unbounded();
        assert_eq!(h.largest_force(), Some(f64::INFINITY));
        h.add(10.0, 2.0, 20.0, at(0.0));
        assert_eq!((h.lowest, h.highest), (-15.0, 5.0));
        h.add(-30.0, 4.0, 20.0, at(1.0));
        h.add(5.0, -1.0, 20.0, at(2.0));
        assert_eq!((h.lowest, h.highest), (2.5, 5.0));
        assert_eq!(h.largest_force(), Some(5.0));
        assert_eq!(h.highest_at.map(|w| w.time), Some(0.0));
        assert_eq!(h.lowest_at.map(|w| w.time), Some(1.0));
        // Round-off of a zero lever arm counts as zero: no bound from it.
        h.add(1.0, 1e-17, 20.0, at(3.0));
        assert_eq!((h.lowest, h.highest), (2.5, 5.0));
        h.add(25.0, 0.0, 20.0, at(4.0));
        assert_eq!(h.largest_force(), None);
        // An interval wholly below zero admits no pressing force either.
        let mut below = HeadroomInterval::unbounded();
        below.add(30.0, 1.0, 20.0, at(0.0));
        assert_eq!((below.lowest, below.highest), (-50.0, -10.0));
        assert_eq!(below.largest_force(), None);
    }
}
