//! The one decimation for display: torque curves kept as min/max buckets while a run streams
//! its samples, so peaks survive whatever the number of samples. The figures and the report
//! each keep one, sized to what they show; the CSV is never decimated.

use scriber::task::simulate::Sample;

/// Per bucket of `stride` consecutive samples, the minimum and the maximum of the four torque
/// parts of every joint, and the bucket's first and last time.
pub struct TorqueEnvelope {
    stride: usize,
    time: Vec<f64>,
    /// `series[part][joint]`, parts total, gravity, contact, inertial.
    series: Vec<Vec<Vec<f64>>>,
    /// Running `(min, max)` of the open bucket.
    open: Vec<Vec<(f64, f64)>>,
    open_start: f64,
    open_end: f64,
    open_len: usize,
}

impl TorqueEnvelope {
    /// An envelope of at most `buckets` buckets (two display points each) for a run of
    /// `samples` samples of a `dof`-joint arm.
    pub fn new(samples: usize, buckets: usize, dof: usize) -> Self {
        TorqueEnvelope {
            stride: samples.div_ceil(buckets.max(1)).max(1),
            time: Vec::new(),
            series: vec![vec![Vec::new(); dof]; 4],
            open: vec![vec![(f64::INFINITY, f64::NEG_INFINITY); dof]; 4],
            open_start: 0.0,
            open_end: 0.0,
            open_len: 0,
        }
    }

    /// Whether the next sample opens a new bucket.
    pub fn between_buckets(&self) -> bool {
        self.open_len == 0
    }

    /// Adds one sample; true if it closed a bucket.
    pub fn add(&mut self, sample: &Sample) -> bool {
        if self.open_len == 0 {
            self.open_start = sample.time;
        }
        self.open_end = sample.time;
        let parts = [
            sample.tau,
            sample.tau_gravity,
            sample.tau_contact,
            sample.tau_inertial,
        ];
        for (open, values) in self.open.iter_mut().zip(parts) {
            for (b, &v) in open.iter_mut().zip(values) {
                *b = (b.0.min(v), b.1.max(v));
            }
        }
        self.open_len += 1;
        self.open_len == self.stride && self.flush()
    }

    /// Closes the open bucket, if any (at the end of the run); true if there was one.
    pub fn flush(&mut self) -> bool {
        if self.open_len == 0 {
            return false;
        }
        let single = self.open_len == 1;
        if single {
            self.time.push(self.open_end);
        } else {
            // The minimum at the bucket's start and the maximum at its end: the curve's
            // envelope, which is what a plot of this width can show.
            self.time.push(self.open_start);
            self.time.push(self.open_end);
        }
        for (series, open) in self.series.iter_mut().zip(self.open.iter_mut()) {
            for (values, b) in series.iter_mut().zip(open.iter_mut()) {
                values.push(b.0);
                if !single {
                    values.push(b.1);
                }
                *b = (f64::INFINITY, f64::NEG_INFINITY);
            }
        }
        self.open_len = 0;
        true
    }

    /// The display times, s: one a single-sample bucket, two (start, end) otherwise.
    pub fn time(&self) -> &[f64] {
        &self.time
    }

    /// One torque part's values per joint, aligned with [`TorqueEnvelope::time`]: part 0 is
    /// the total, then gravity, contact and inertial.
    pub fn part(&self, part: usize) -> &[Vec<f64>] {
        &self.series[part]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A sample of a one-joint run with torque `tau` and every other value zero.
    fn one_joint_sample<'a>(index: usize, time: f64, tau: &'a [f64], zero: &'a [f64]) -> Sample<'a> {
        Sample {
            index,
            time,
            segment: 1,
            stroke: 1,
            pen_down: true,
            q: zero,
            qd: zero,
            qdd: zero,
            tcp: Default::default(),
            ideal: Default::default(),
            tracking_error: 0.0,
            orientation_error: 0.0,
            wrench: [0.0; 6],
            tau,
            tau_gravity: zero,
            tau_contact: zero,
            tau_inertial: zero,
            manipulability: 0.0,
            sigma_min: 0.0,
            rank: 1,
        }
    }

    #[test]
    fn buckets_keep_every_extreme_and_the_last_sample() {
        // 10 samples in buckets of 3: [0,1,2] [3,4,5] [6,7,8] [9]; joint 1's torque is a
        // zigzag whose extremes sit inside the buckets.
        let tau_of = |i: usize| [if i % 3 == 1 { 10.0 + i as f64 } else { -(i as f64) }];
        let zero = [0.0];
        let mut envelope = TorqueEnvelope::new(10, 4, 1);
        let mut closed = 0;
        for i in 0..10 {
            let tau = tau_of(i);
            let sample = one_joint_sample(i, i as f64 * 0.5, &tau, &zero);
            closed += usize::from(envelope.add(&sample));
        }
        assert_eq!(closed, 3);
        assert!(envelope.flush());
        assert!(!envelope.flush(), "nothing is left open");
        assert_eq!(envelope.time(), [0.0, 1.0, 1.5, 2.5, 3.0, 4.0, 4.5]);
        assert_eq!(envelope.part(0)[0], [-2.0, 11.0, -5.0, 14.0, -8.0, 17.0, -9.0]);
        assert_eq!(envelope.part(1)[0], [0.0; 7]);
    }

    #[test]
    fn memory_is_bounded_by_the_buckets_on_degenerate_values() {
        // A million samples of subnormal, huge, infinite and NaN torques at subnormal times:
        // the envelope keeps at most two points a bucket and returns.
        let zero = [0.0];
        let values = [5e-324, -1e308, f64::INFINITY, f64::NAN, 0.0, -5e-324];
        let samples = 1_000_000;
        let mut envelope = TorqueEnvelope::new(samples, 1000, 1);
        for i in 0..samples {
            let tau = [values[i % values.len()]];
            let sample = one_joint_sample(i, i as f64 * 5e-324, &tau, &zero);
            envelope.add(&sample);
        }
        envelope.flush();
        assert!(envelope.time().len() <= 2 * 1000, "{}", envelope.time().len());
        assert_eq!(envelope.part(0)[0].len(), envelope.time().len());
        // Zero samples or zero buckets announced: still a bucket of at least one sample.
        assert!(!TorqueEnvelope::new(0, 0, 1).flush());
    }
}
