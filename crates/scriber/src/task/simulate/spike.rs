//! Joint speed and acceleration spikes: samples where a joint moves much faster than the
//! run's own typical level, grouped into episodes and given a cause when one can be found.
//!
//! **What counts as a spike.** For every sample the level is the largest `|qd_i|` (speed)
//! or `|qdd_i|` (acceleration, with full dynamics only: that is where accelerations make
//! torques) over the joints. Its *typical level* is the median level of the run's samples so
//! far that were not themselves spiking (robust: one spike does not raise it; kept as a
//! histogram of 1/32 decade bins, so memory does not grow with the run), and likewise the
//! typical smallest singular value `sigma_typ`. A sample spikes when its level exceeds
//! - an absolute floor ([`SPEED_FLOOR`], [`ACCELERATION_FLOOR`]), so an arm that barely moves
//!   does not warn on round-off,
//! - [`FACTOR`] times the typical level, and
//! - [`EXPLAINED_FACTOR`] times what the path itself asks through a Jacobian as well
//!   conditioned as usual: `|v| / sigma_typ` for speeds, `(|a| + r |qd|^2) / sigma_typ` for
//!   accelerations (`v`, `a` the ideal path's largest velocity and acceleration over the
//!   samples the sample's difference quotients span: an acceleration ramp that ends at a
//!   sample is still in its second difference; `r |qd|^2` the size of `Jdot qd` with `r` the pen's distance from the
//!   base, `|qd|` capped at `|v| / sigma_typ` so that a speed spike does not explain its own
//!   accelerations away), so the accelerations a speed profile asks for at its corners are
//!   not spikes;
//!   this third test is waived within two samples of a velocity jump of the timing.
//!
//! The first [`MIN_REFERENCE`] samples only set the typical level. Spiking samples less
//! than [`QUIET_END`] quiet samples apart form one episode: its start and end time, its peak
//! (value, joint, time) and its causes are one [`Warning::Spike`]. The first [`MAX_LISTED`]
//! episodes are listed; [`Warning::MoreSpikes`] counts the rest.
//!
//! **Causes**, all that apply ([`SpikeCause`]):
//! - a near-singular Jacobian: the smallest singular value in the episode is below half its
//!   typical value (the rate amplification `1/sigma_min` at least doubled) or below the
//!   solver's threshold. With `u = [v; w]` the least singular direction of `J` and `J^T u`
//!   the joint motion that would give it (the right singular vector, scaled): more than
//!   half of `|J^T u|^2` on the joints after the first three (4 to 6 of six, 4 to 7 of
//!   seven): the wrist; else `v` along the line from
//!   the shoulder (joint 2's origin) to the pen (|cos| > 0.7): the elbow stretched out, the
//!   workspace edge; else the shoulder. The joints named are those with at least 30 % of
//!   `|J^T u|`;
//! - a joint beyond its position limit during the episode;
//! - a segment end where the timing's velocity jumps (per-segment timing), at the
//!   episode's first sample or the two before it;
//! - a pen-up or pen-down transition there.

use std::collections::VecDeque;

use super::task::{Dynamics, Sample, Task};
use crate::model::{Data, JointKind};
use crate::task::outcome::warning::{Singularity, SpikeCause, SpikeQuantity, Warning};

/// A sample spikes above this many times the typical level ...
pub const FACTOR: f64 = 5.0;
/// ... and this many times what the path asks through the typical Jacobian.
pub const EXPLAINED_FACTOR: f64 = 5.0;
/// Joint speeds below this never spike, rad/s (or m/s).
pub const SPEED_FLOOR: f64 = 0.05;
/// Joint accelerations below this never spike, rad/s^2 (or m/s^2).
pub const ACCELERATION_FLOOR: f64 = 0.5;
/// Samples needed before the typical level is trusted.
pub const MIN_REFERENCE: usize = 8;
/// Quiet samples that end an episode.
pub const QUIET_END: usize = 3;
/// Episodes listed one by one.
pub const MAX_LISTED: usize = 8;
/// The typical level is recomputed every this many quiet samples.
const REFRESH: usize = 16;

/// Finds the spike episodes of a run, one sample at a time, in fixed memory.
pub(crate) struct SpikeDetector {
    channels: Vec<Channel>,
    /// Whether each of the last two samples was a velocity jump or a pen transition, with
    /// its time: a difference quotient spikes at the sample after the jump.
    recent_jumps: VecDeque<(f64, bool, bool)>,
    listed: Vec<Warning>,
    more: usize,
    singular_threshold: f64,
}

struct Channel {
    quantity: SpikeQuantity,
    floor: f64,
    levels: LogHistogram,
    sigmas: LogHistogram,
    typical: Option<(f64, f64)>,
    since_refresh: usize,
    open: Option<Episode>,
}

/// Counts of positive values in bins of 1/32 decade from 1e-12 to 1e6 (values outside go to
/// the end bins): a median to 7 % in fixed memory, however long the run.
struct LogHistogram {
    counts: Vec<u64>,
    total: u64,
}

impl LogHistogram {
    const LOWEST: f64 = -12.0;
    const PER_DECADE: f64 = 32.0;
    const BINS: usize = 18 * 32;

    fn new() -> Self {
        LogHistogram {
            counts: vec![0; Self::BINS],
            total: 0,
        }
    }

    fn add(&mut self, value: f64) {
        let position = (value.log10() - Self::LOWEST) * Self::PER_DECADE;
        // NaN and values below the range (zero too) count in the first bin.
        let bin = if position >= 0.0 {
            (position as usize).min(Self::BINS - 1)
        } else {
            0
        };
        self.counts[bin] += 1;
        self.total += 1;
    }

    /// The median's bin, as its geometric centre (0 for the first bin).
    fn median(&self) -> f64 {
        let half = self.total.div_ceil(2);
        let mut seen = 0;
        for (bin, &count) in self.counts.iter().enumerate() {
            seen += count;
            if seen >= half {
                if bin == 0 {
                    return 0.0;
                }
                return 10f64.powf(Self::LOWEST + (bin as f64 + 0.5) / Self::PER_DECADE);
            }
        }
        0.0
    }
}

struct Episode {
    start_time: f64,
    end_time: f64,
    peak: f64,
    peak_joint: usize,
    peak_time: f64,
    typical: f64,
    typical_sigma: f64,
    samples: usize,
    quiet: usize,
    singular: Option<(f64, Singularity, Vec<usize>)>,
    joint_limit: Option<(usize, f64)>,
    boundary: Option<f64>,
    pen: Option<f64>,
}

/// The kind of the Jacobian's least singular direction and the joints that would move along
/// it (see the module docs).
fn classify(data: &Data) -> (Singularity, Vec<usize>) {
    let j = &data.jacobian;
    let gram = nalgebra::Matrix6::from_iterator((j * j.transpose()).iter().copied());
    let eigen = nalgebra::SymmetricEigen::new(gram);
    let k = eigen.eigenvalues.imin();
    let u = eigen.eigenvectors.column(k);
    let linear = u.fixed_rows::<3>(0).into_owned();
    // The joint motion that would move the TCP along u (J^T u = sigma times the right
    // singular vector).
    let motion: Vec<f64> = (0..j.ncols())
        .map(|i| (0..6).map(|r| j[(r, i)] * u[r]).sum::<f64>())
        .collect();
    let size2 = motion.iter().map(|x| x * x).sum::<f64>();
    // The wrist: the lost direction is mostly a rotation, or mostly the wrist joints'
    // motion; but a lost translation along the line from the shoulder to the pen is the
    // stretched or folded elbow even when the wrist joints make most of it (an arm whose
    // fourth joint is parallel to the second and third, as a UR's).
    let wrist_share = if motion.len() >= 6 {
        motion[3..].iter().map(|x| x * x).sum::<f64>() / size2
    } else {
        0.0
    };
    let angular_share = u.fixed_rows::<3>(3).norm_squared();
    let shoulder = data
        .base_from_joint
        .get(1)
        .or(data.base_from_joint.first())
        .map(|t| t.translation)
        .unwrap_or_default();
    let radial = (data.base_from_tcp.translation - shoulder).try_normalize(1e-12);
    let along_arm = match (radial, linear.try_normalize(1e-12)) {
        (Some(r), Some(l)) => l.dot(&r).abs() > 0.7,
        _ => false,
    };
    let kind = if angular_share > 0.5 || (wrist_share > 0.5 && !along_arm) {
        Singularity::Wrist
    } else if along_arm {
        Singularity::Elbow
    } else {
        Singularity::Shoulder
    };
    let size = size2.sqrt();
    let joints = motion
        .iter()
        .enumerate()
        .filter(|(_, x)| x.abs() >= 0.3 * size)
        .map(|(i, _)| i + 1)
        .collect();
    (kind, joints)
}

impl SpikeDetector {
    pub(crate) fn new(task: &Task) -> Self {
        let mut channels = vec![Channel::new(SpikeQuantity::Speed, SPEED_FLOOR)];
        if task.dynamics == Dynamics::Full {
            channels.push(Channel::new(SpikeQuantity::Acceleration, ACCELERATION_FLOOR));
        }
        SpikeDetector {
            channels,
            recent_jumps: VecDeque::with_capacity(3),
            listed: Vec::new(),
            more: 0,
            singular_threshold: task.solve.singular_threshold,
        }
    }

    /// Adds one finished sample; `data` holds its kinematics and Jacobian, `velocity_jump`
    /// and `pen_transition` say whether the timing's velocity jumps or the pen lifts or
    /// lands there.
    pub(crate) fn add(
        &mut self,
        task: &Task,
        sample: &Sample,
        data: &Data,
        demand: (f64, f64),
        velocity_jump: bool,
        pen_transition: bool,
    ) {
        if self.recent_jumps.len() == 3 {
            self.recent_jumps.pop_front();
        }
        self.recent_jumps
            .push_back((sample.time, velocity_jump, pen_transition));
        let joints = task.model.joints();
        let outside = |i: usize| {
            joints[i]
                .limits
                .is_some_and(|[lo, hi]| sample.q[i] < lo || sample.q[i] > hi)
        };
        let any_outside = (0..joints.len()).find(|&i| outside(i));
        let jump_nearby = self.recent_jumps.iter().any(|j| j.1);
        // What a well-conditioned Jacobian asks of the joints, times its typical 1/sigma_min:
        // |qd| <= |v| / sigma and |qdd| <= (|a| + |Jdot qd|) / sigma, |Jdot qd| ~ r |qd|^2.
        let lever = data
            .base_from_joint
            .first()
            .map_or(0.0, |t| (data.base_from_tcp.translation - t.translation).norm());
        let qd_size = sample.qd.iter().map(|x| x * x).sum::<f64>().sqrt();
        for c in 0..self.channels.len() {
            let (values, demand) = match self.channels[c].quantity {
                SpikeQuantity::Speed => (sample.qd, demand.0),
                SpikeQuantity::Acceleration => {
                    // The usual Jacobian's speeds, not a spiking sample's own: a speed spike
                    // would otherwise explain its own accelerations away.
                    let usual = self.channels[c]
                        .typical
                        .map_or(qd_size, |(_, sigma)| qd_size.min(demand.0 / sigma));
                    (sample.qdd, demand.1 + lever * usual * usual)
                }
            };
            let (joint, value) = values
                .iter()
                .copied()
                .enumerate()
                .max_by(|a, b| a.1.abs().total_cmp(&b.1.abs()))
                .unwrap_or((0, 0.0));
            let closed = self.channels[c].add(
                sample,
                data,
                joint,
                value,
                demand,
                jump_nearby,
                // The spiking joint's own limit first.
                if outside(joint) {
                    Some(joint + 1)
                } else {
                    any_outside.map(|i| i + 1)
                },
                &self.recent_jumps,
                self.singular_threshold,
            );
            if let Some(episode) = closed {
                self.list(task, self.channels[c].quantity, episode);
            }
        }
    }

    fn list(&mut self, task: &Task, quantity: SpikeQuantity, e: Episode) {
        if self.listed.len() >= MAX_LISTED {
            self.more += 1;
            return;
        }
        let kind = task.model.joints()[e.peak_joint].kind;
        let unit = match (quantity, kind) {
            (SpikeQuantity::Speed, JointKind::Revolute) => "rad/s",
            (SpikeQuantity::Speed, JointKind::Prismatic) => "m/s",
            (SpikeQuantity::Acceleration, JointKind::Revolute) => "rad/s^2",
            (SpikeQuantity::Acceleration, JointKind::Prismatic) => "m/s^2",
        };
        let mut causes = Vec::new();
        if let Some((sigma_min, singularity, joints)) = e.singular {
            causes.push(SpikeCause::NearSingular {
                sigma_min,
                typical_sigma_min: e.typical_sigma,
                singularity,
                joints,
            });
        }
        if let Some((joint, time)) = e.joint_limit {
            causes.push(SpikeCause::JointLimit { joint, time });
        }
        if let Some(time) = e.boundary {
            causes.push(SpikeCause::SegmentBoundary { time });
        }
        if let Some(time) = e.pen {
            causes.push(SpikeCause::PenTransition { time });
        }
        self.listed.push(Warning::Spike {
            quantity,
            joint: e.peak_joint + 1,
            start_time: e.start_time,
            end_time: e.end_time,
            peak_time: e.peak_time,
            peak: e.peak,
            typical: e.typical,
            unit,
            causes,
        });
    }

    /// Closes an episode still open at the end and adds the warnings.
    pub(crate) fn finish(mut self, task: &Task, warnings: &mut Vec<Warning>) {
        for c in 0..self.channels.len() {
            if let Some(episode) = self.channels[c].open.take() {
                self.list(task, self.channels[c].quantity, episode);
            }
        }
        warnings.append(&mut self.listed);
        if self.more > 0 {
            warnings.push(Warning::MoreSpikes { episodes: self.more });
        }
    }
}

impl Channel {
    fn new(quantity: SpikeQuantity, floor: f64) -> Self {
        Channel {
            quantity,
            floor,
            levels: LogHistogram::new(),
            sigmas: LogHistogram::new(),
            typical: None,
            since_refresh: 0,
            open: None,
        }
    }

    fn add_quiet(&mut self, level: f64, sigma: f64) {
        self.levels.add(level);
        self.sigmas.add(sigma);
        self.since_refresh += 1;
        if self.levels.total >= MIN_REFERENCE as u64
            && (self.typical.is_none() || self.since_refresh >= REFRESH)
        {
            self.typical = Some((self.levels.median(), self.sigmas.median()));
            self.since_refresh = 0;
        }
    }

    /// Adds one sample's peak `value` (at 0-based `joint`); returns an episode it closes.
    #[allow(clippy::too_many_arguments)]
    fn add(
        &mut self,
        sample: &Sample,
        data: &Data,
        joint: usize,
        value: f64,
        demand: f64,
        jump_nearby: bool,
        outside_limit: Option<usize>,
        recent_jumps: &VecDeque<(f64, bool, bool)>,
        singular_threshold: f64,
    ) -> Option<Episode> {
        let level = value.abs();
        let spiking = match self.typical {
            Some((typical, typical_sigma)) => {
                let explained = demand / typical_sigma;
                level > self.floor
                    && level > FACTOR * typical
                    && (level > EXPLAINED_FACTOR * explained || jump_nearby)
            }
            None => false,
        };
        let time = sample.time;
        if spiking {
            let (typical, typical_sigma) = self.typical.unwrap_or_default();
            let e = self.open.get_or_insert_with(|| Episode {
                start_time: time,
                end_time: time,
                peak: 0.0,
                peak_joint: joint,
                peak_time: time,
                typical,
                typical_sigma,
                samples: 0,
                quiet: 0,
                singular: None,
                joint_limit: None,
                // A jump at the episode's start or the two samples before it.
                boundary: recent_jumps.iter().find(|j| j.1).map(|j| j.0),
                pen: recent_jumps.iter().find(|j| j.2).map(|j| j.0),
            });
            e.end_time = time;
            e.samples += 1;
            e.quiet = 0;
            if level > e.peak.abs() {
                e.peak = value;
                e.peak_joint = joint;
                e.peak_time = time;
            }
            let near = sample.sigma_min < 0.5 * e.typical_sigma || sample.sigma_min < singular_threshold;
            if near && e.singular.as_ref().is_none_or(|s| sample.sigma_min < s.0) {
                let (kind, joints) = classify(data);
                e.singular = Some((sample.sigma_min, kind, joints));
            }
            // The first joint found beyond its limit, or later the spiking joint's own.
            let own = outside_limit == Some(joint + 1);
            if e.joint_limit.is_none() || (own && e.joint_limit.is_some_and(|(j, _)| j != joint + 1)) {
                if let Some(j) = outside_limit {
                    e.joint_limit = Some((j, time));
                }
            }
            return None;
        }
        self.add_quiet(level, sample.sigma_min);
        if let Some(e) = self.open.as_mut() {
            e.quiet += 1;
            if e.quiet >= QUIET_END {
                return self.open.take();
            }
        }
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::task::scenario::Scenario;

    /// The least singular direction's kind at the three singularities of a UR5e: the wrist
    /// (joints 4 and 6 aligned, `q5 = 0`: mostly a rotation is lost), the elbow stretched
    /// (`q3 = 0`) and folded (`q3 = pi`: a translation along the line from the shoulder to
    /// the pen is lost) and the shoulder (the wrist over the base axis, found by a search of
    /// `q2`, `q3`: a translation across that line). Each pose is singular (the least singular
    /// value below 1e-5).
    #[test]
    fn singularities_of_a_ur5e_are_told_apart() {
        let model = crate::catalog::load("ur5e").unwrap();
        let mut data = Data::new(&model);
        let pi = std::f64::consts::PI;
        for (q, kind) in [
            ([0.0, -0.5, 1.0, -1.0, 0.0, 0.3], Singularity::Wrist),
            ([0.0, -0.5, 0.0, -1.0, 1.2, 0.3], Singularity::Elbow),
            ([0.0, -0.5, pi, -1.0, 1.2, 0.3], Singularity::Elbow),
            (
                [0.0, -0.19634954084936207, 2.709623663721197, -1.0, 1.2, 0.3],
                Singularity::Shoulder,
            ),
        ] {
            crate::algorithm::jacobian(&model, &mut data, &q);
            let j = &data.jacobian;
            let gram = nalgebra::Matrix6::from_iterator((j * j.transpose()).iter().copied());
            let sigma = nalgebra::SymmetricEigen::new(gram)
                .eigenvalues
                .min()
                .max(0.0)
                .sqrt();
            assert!(sigma < 1e-5, "{q:?}: sigma {sigma}");
            assert_eq!(classify(&data).0, kind, "{q:?}");
        }
    }

    /// Values beyond the histogram's range land in its end bins: zero, NaN and 1e-15 in the
    /// first (the median of those is 0), 1e9 and infinity in the last, whose centre is the
    /// median of a run of them (10^(6 - 1/64)).
    #[test]
    fn the_histogram_keeps_values_outside_its_range_in_its_end_bins() {
        let mut low = LogHistogram::new();
        for v in [0.0, f64::NAN, 1e-15] {
            low.add(v);
        }
        assert_eq!(low.median(), 0.0);
        let mut high = LogHistogram::new();
        for v in [1e9, f64::INFINITY, 1e300] {
            high.add(v);
        }
        let last =
            10f64.powf(LogHistogram::LOWEST + (LogHistogram::BINS as f64 - 0.5) / LogHistogram::PER_DECADE);
        assert_eq!(high.median(), last);
        assert!((last.log10() - (6.0 - 1.0 / 64.0)).abs() < 1e-12);
    }

    /// Feeds the speed channel joint 1 speeds of 0.1 rad/s at 100 Hz (sigma_min 0.2), with
    /// the timing's velocity jumping at sample 40 and a 1 rad/s sample at `spike_at`: ten
    /// times the typical level but within 5x of what the path asks there (0.1 m/s through
    /// sigma 0.2 = 0.5 rad/s), so a spike only where the waiver near a jump applies.
    fn spikes_after_a_jump(spike_at: usize) -> Vec<Warning> {
        let task = Scenario::report().task;
        let data = Data::new(&task.model);
        let mut detector = SpikeDetector::new(&task);
        let n = task.model.dof();
        let zeros = vec![0.0; n];
        for k in 0..60 {
            let mut qd = vec![0.0; n];
            qd[0] = if k == spike_at { 1.0 } else { 0.1 };
            let demand = if k == spike_at { 0.1 } else { 0.02 };
            let sample = Sample {
                index: k,
                time: 0.01 * k as f64,
                segment: 1,
                stroke: 1,
                pen_down: true,
                q: &zeros,
                qd: &qd,
                qdd: &zeros,
                tcp: Default::default(),
                ideal: Default::default(),
                tracking_error: 0.0,
                orientation_error: 0.0,
                wrench: [0.0; 6],
                tau: &zeros,
                tau_gravity: &zeros,
                tau_contact: &zeros,
                tau_inertial: &zeros,
                manipulability: 0.1,
                sigma_min: 0.2,
                rank: 6,
            };
            detector.add(&task, &sample, &data, (demand, 0.0), k == 40, false);
        }
        let mut warnings = Vec::new();
        detector.finish(&task, &mut warnings);
        warnings
    }

    /// A difference quotient spikes up to two samples after the velocity jump it straddles:
    /// such a sample is a spike whose cause is the segment end, at the jump's time. Three
    /// samples after, it is judged as any other sample (and is explained by the path).
    #[test]
    fn the_waiver_near_a_velocity_jump_spans_the_jump_and_the_two_samples_after_it() {
        for spike_at in [40, 41, 42] {
            let warnings = spikes_after_a_jump(spike_at);
            let [Warning::Spike {
                peak_time, causes, ..
            }] = warnings.as_slice()
            else {
                panic!("spike at sample {spike_at}: {warnings:#?}")
            };
            assert!((peak_time - 0.01 * spike_at as f64).abs() < 1e-12);
            assert_eq!(causes, &[SpikeCause::SegmentBoundary { time: 0.4 }]);
        }
        assert!(spikes_after_a_jump(43).is_empty());
        assert!(spikes_after_a_jump(39).is_empty());
    }

    /// The histogram's median is the sample median to within its bin (1/32 decade), and
    /// zero when most values are zero.
    #[test]
    fn the_histogram_median_is_the_median_to_within_a_bin() {
        let mut h = LogHistogram::new();
        let values: Vec<f64> = (1..=1001).map(|k| 1e-3 * k as f64).collect();
        for &v in values.iter().rev() {
            h.add(v);
        }
        let median = h.median();
        let exact = values[500];
        let bin = 10f64.powf(1.0 / 32.0);
        assert!(
            median / exact < bin && exact / median < bin,
            "{median} vs {exact}"
        );
        let mut zeros = LogHistogram::new();
        for v in [0.0, 0.0, 0.0, 1.0, 2.0] {
            zeros.add(v);
        }
        assert_eq!(zeros.median(), 0.0);
    }
}
