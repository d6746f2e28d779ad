//! Every decimation for display, each keeping what a plot of its size can show, so peaks survive
//! whatever the number of samples; the CSV is never decimated.
//!
//! - [`TorqueEnvelope`]: the torque curves, kept as min/max buckets while a run streams its
//!   samples. The figures and the report each keep one, sized to what they show.
//! - [`min_max_runs`]: a curve already in memory, split at its non-finite values and cut to a
//!   number of points, again with min/max buckets, but keeping each bucket's extremes at their
//!   own times (the envelope puts a bucket's minimum at its start and its maximum at its end).
//!   The torque figure draws every series of every panel through it.
//! - [`thin_run`] and [`thin_path`]: a polyline without the points closer to the last one kept
//!   than the plot can tell apart: the torque figure's curves in pixels, the shape figure's
//!   paths on the wall.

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
    /// Display points of each closed bucket: 1 for a single sample, 2 otherwise.
    widths: Vec<u8>,
}

impl TorqueEnvelope {
    /// An envelope of at most `buckets` buckets (two display points each) for a run of
    /// `samples` samples of a `dof`-joint arm.
    pub fn new(samples: usize, buckets: usize, dof: usize) -> Self {
        TorqueEnvelope::with_stride(samples.div_ceil(buckets.max(1)).max(1), dof)
    }

    /// An envelope of buckets of `stride` samples.
    fn with_stride(stride: usize, dof: usize) -> Self {
        TorqueEnvelope {
            stride,
            time: Vec::new(),
            series: vec![vec![Vec::new(); dof]; 4],
            open: vec![vec![(f64::INFINITY, f64::NEG_INFINITY); dof]; 4],
            open_start: 0.0,
            open_end: 0.0,
            open_len: 0,
            widths: Vec::new(),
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
        self.widths.push(if single { 1 } else { 2 });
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

    /// Sets to exactly zero every part of every joint whose largest magnitude is at most
    /// `relative` times the largest total torque of any joint: a torque that is zero but for
    /// round-off (a wrist joint the task never loads, 1e-14 N m against tens) would otherwise
    /// fill its plot's height with noise. Returns how many series were zeroed.
    pub fn zero_round_off(&mut self, relative: f64) -> usize {
        let magnitude = |values: &[f64]| values.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let scale = self.series[0].iter().map(|v| magnitude(v)).fold(0.0f64, f64::max);
        let mut zeroed = 0;
        for part in &mut self.series {
            for values in part.iter_mut() {
                let largest = magnitude(values);
                if largest > 0.0 && largest <= relative * scale {
                    values.iter_mut().for_each(|v| *v = 0.0);
                    zeroed += 1;
                }
            }
        }
        zeroed
    }

    /// The same envelope with at most `buckets` buckets, each the union of consecutive closed
    /// ones: its minimum the smallest of their minima at the first one's start, its maximum
    /// the largest of their maxima at the last one's end, what an envelope with the coarser
    /// stride would have kept. A smaller plot (the report's) shows this one.
    pub fn coarsened(&self, buckets: usize) -> TorqueEnvelope {
        let group = self.widths.len().div_ceil(buckets.max(1)).max(1);
        let mut coarse = TorqueEnvelope::with_stride(self.stride * group, self.series[0].len());
        let mut first = 0;
        for widths in self.widths.chunks(group) {
            let points: usize = widths.iter().map(|&w| usize::from(w)).sum();
            let (start, end) = (self.time[first], self.time[first + points - 1]);
            let single = points == 1;
            coarse.widths.push(if single { 1 } else { 2 });
            coarse.time.push(start);
            if !single {
                coarse.time.push(end);
            }
            for (coarse_part, part) in coarse.series.iter_mut().zip(&self.series) {
                for (coarse_values, values) in coarse_part.iter_mut().zip(part) {
                    // A bucket's first point is its minimum and its last its maximum.
                    let (mut low, mut high) = (f64::INFINITY, f64::NEG_INFINITY);
                    let mut at = first;
                    for &w in widths {
                        low = low.min(values[at]);
                        high = high.max(values[at + usize::from(w) - 1]);
                        at += usize::from(w);
                    }
                    coarse_values.push(low);
                    if !single {
                        coarse_values.push(high);
                    }
                }
            }
            first += points;
        }
        coarse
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

/// If a series is broken by non-finite values into more pieces than this, the
/// pieces are joined instead (hundreds of tiny fragments would draw nothing
/// useful and make the SVG huge).
const MAX_RUNS: usize = 200;

/// Splits `points` into runs of finite points: a point with a non-finite coordinate ends a run.
fn finite_runs(points: impl IntoIterator<Item = (f64, f64)>) -> Vec<Vec<(f64, f64)>> {
    let mut runs: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut current = Vec::new();
    for (x, y) in points {
        if x.is_finite() && y.is_finite() {
            current.push((x, y));
        } else if !current.is_empty() {
            runs.push(std::mem::take(&mut current));
        }
    }
    if !current.is_empty() {
        runs.push(current);
    }
    runs
}

/// `runs`, or all of them joined into one when there are more than [`MAX_RUNS`].
fn join_fragments(runs: Vec<Vec<(f64, f64)>>) -> Vec<Vec<(f64, f64)>> {
    if runs.len() > MAX_RUNS {
        vec![runs.concat()]
    } else {
        runs
    }
}

/// Splits `(time[k], values[k])` into runs of finite samples (a non-finite
/// time or value ends a run) and decimates each run so that all runs together
/// have at most about `max_points` points, keeping the minimum and the maximum
/// of every bucket so that peaks survive.
pub fn min_max_runs(time: &[f64], values: &[f64], max_points: usize) -> Vec<Vec<(f64, f64)>> {
    let runs = join_fragments(finite_runs(time.iter().copied().zip(values.iter().copied())));
    let total: usize = runs.iter().map(Vec::len).sum();
    if total <= max_points {
        return runs;
    }
    runs.iter()
        .map(|run| {
            let budget = (max_points * run.len() / total).max(2);
            min_max_buckets(run, budget)
        })
        .collect()
}

/// Reduces `points` to at most `max_points` points: the points are cut into
/// `max_points / 2` buckets of consecutive points, and of each bucket the
/// point with the smallest and the one with the largest value are kept, in
/// their original order.
fn min_max_buckets(points: &[(f64, f64)], max_points: usize) -> Vec<(f64, f64)> {
    let buckets = (max_points / 2).max(1);
    if points.len() <= max_points || points.len() <= 2 {
        return points.to_vec();
    }
    let mut out = Vec::with_capacity(buckets * 2);
    for b in 0..buckets {
        let lo = b * points.len() / buckets;
        let hi = (b + 1) * points.len() / buckets;
        let bucket = &points[lo..hi];
        if bucket.is_empty() {
            continue;
        }
        let (mut imin, mut imax) = (0, 0);
        for (i, p) in bucket.iter().enumerate() {
            if p.1 < bucket[imin].1 {
                imin = i;
            }
            if p.1 > bucket[imax].1 {
                imax = i;
            }
        }
        let (first, second) = if imin <= imax { (imin, imax) } else { (imax, imin) };
        out.push(bucket[first]);
        if second != first {
            out.push(bucket[second]);
        }
    }
    out
}

/// Thins a 2-D path: consecutive points closer than `min_step` to the last
/// kept point are dropped (the last point of a run is always kept), and the
/// path is split into runs at non-finite points.
pub fn thin_path(points: &[[f64; 2]], min_step: f64) -> Vec<Vec<(f64, f64)>> {
    let runs = finite_runs(points.iter().map(|p| (p[0], p[1])));
    // Each run thinned on its own, before they are joined, so that each keeps its last point.
    join_fragments(
        runs.iter()
            .map(|run| thin_run(run, (1.0, 1.0), min_step))
            .collect(),
    )
}

/// Drops points of a polyline that are closer than `min_px` pixels to the
/// last kept point (the last point is always kept). `scale` is pixels per data
/// unit on x and y; at `(1.0, 1.0)`, `min_px` is a distance in data units.
/// Thick lines with many sub-pixel segments rasterise raggedly, and the SVG
/// gets smaller; spikes survive because their points are far apart.
pub fn thin_run(run: &[(f64, f64)], scale: (f64, f64), min_px: f64) -> Vec<(f64, f64)> {
    let mut out: Vec<(f64, f64)> = Vec::with_capacity(run.len().min(4096));
    let mut pending = None;
    for &p in run {
        match out.last() {
            Some(&(lx, ly)) if ((p.0 - lx) * scale.0).hypot((p.1 - ly) * scale.1) < min_px => {
                pending = Some(p);
            }
            _ => {
                out.push(p);
                pending = None;
            }
        }
    }
    out.extend(pending);
    out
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

    /// A series that is zero but for round-off (1e-14 against 10) is shown as exactly zero;
    /// a small but real one (1e-3 against 10), a zero one and the largest are kept.
    #[test]
    fn round_off_of_a_zero_torque_is_shown_as_zero() {
        let mut envelope = TorqueEnvelope::with_stride(1, 3);
        for (i, tau) in [[10.0, 1e-3, 2e-14], [-9.0, -1e-3, -1e-14]].iter().enumerate() {
            let zero = [0.0; 3];
            let mut sample = one_joint_sample(i, i as f64, tau, &zero);
            sample.q = &zero;
            sample.qd = &zero;
            sample.qdd = &zero;
            sample.tau_gravity = tau;
            envelope.add(&sample);
        }
        envelope.flush();
        // Joint 3's total and gravity parts.
        assert_eq!(envelope.zero_round_off(1e-9), 2);
        assert_eq!(envelope.part(0)[2], [0.0, 0.0]);
        assert_eq!(envelope.part(1)[2], [0.0, 0.0]);
        assert_eq!(envelope.part(0)[1], [1e-3, -1e-3]);
        assert_eq!(envelope.part(0)[0], [10.0, -9.0]);
    }

    /// Coarsening an envelope by whole buckets gives what an envelope with the coarser
    /// stride keeps, for runs that end on a bucket boundary and runs that end with a lone
    /// sample (its one-point bucket then joins the last group).
    #[test]
    fn a_coarsened_envelope_is_the_envelope_of_the_coarser_stride() {
        let tau_of = |i: usize| [((i * 7919) % 23) as f64 - 11.0 + 0.01 * i as f64];
        let zero = [0.0];
        for samples in [96, 97, 100, 1] {
            let fill = |envelope: &mut TorqueEnvelope| {
                for i in 0..samples {
                    let tau = tau_of(i);
                    envelope.add(&one_joint_sample(i, i as f64 * 0.25, &tau, &zero));
                }
                envelope.flush();
            };
            // Stride 4 coarsened to 8 buckets of 12 samples, against stride 12 directly.
            let mut fine = TorqueEnvelope::with_stride(4, 1);
            fill(&mut fine);
            let mut direct = TorqueEnvelope::with_stride(12, 1);
            fill(&mut direct);
            let coarse = fine.coarsened(fine.widths.len().div_ceil(3));
            assert_eq!(coarse.time(), direct.time(), "{samples} samples");
            assert_eq!(coarse.part(0), direct.part(0), "{samples} samples");
            assert!(coarse.widths.len() <= fine.widths.len().div_ceil(3));
        }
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

    #[test]
    fn decimation_keeps_global_extremes() {
        // As many points as the torque figure draws of a series in a panel.
        let max_points = 2400;
        let n = 1_000_000;
        let time: Vec<f64> = (0..n).map(|k| k as f64 * 1e-3).collect();
        let mut values: Vec<f64> = (0..n).map(|k| (k as f64 * 1e-3).sin()).collect();
        values[123_457] = 42.0;
        values[876_543] = -17.0;
        values[500_000] = f64::NAN;
        let runs = min_max_runs(&time, &values, max_points);
        let points: Vec<(f64, f64)> = runs.concat();
        assert!(points.len() <= max_points, "{}", points.len());
        assert_eq!(runs.len(), 2, "the NaN splits the line");
        let (lo, hi) = points
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
                (lo.min(p.1), hi.max(p.1))
            });
        assert_eq!(hi, 42.0);
        assert_eq!(lo, -17.0);
        assert!(points.contains(&(time[123_457], 42.0)));
        // Order in time is kept.
        assert!(points.windows(2).all(|w| w[0].0 < w[1].0));

        let small = min_max_buckets(&[(0.0, 1.0), (1.0, 2.0)], 10);
        assert_eq!(small.len(), 2);
    }

    #[test]
    fn thinning_keeps_the_ends_of_every_run() {
        // Steps of 0.1 thinned to 1: every 10th point, and each run's last one; the NaN splits.
        let mut path: Vec<[f64; 2]> = (0..=25).map(|k| [k as f64 * 0.1, 0.0]).collect();
        path.push([f64::NAN, 0.0]);
        path.extend([[5.0, 5.0], [5.0, 5.5]]);
        let runs = thin_path(&path, 0.95);
        assert_eq!(runs.len(), 2, "{runs:?}");
        let xs: Vec<f64> = runs[0].iter().map(|p| p.0).collect();
        assert_eq!(xs.len(), 4, "{xs:?}");
        assert_eq!((xs[0], xs[3]), (0.0, 2.5));
        assert_eq!(runs[1], [(5.0, 5.0), (5.0, 5.5)]);
        // In pixels: at 10 px per unit the two points are 5 px apart and stay; at 1 px per unit
        // they are closer than 2 px, but the last point is kept.
        assert_eq!(thin_run(&runs[1], (10.0, 10.0), 2.0), runs[1]);
        assert_eq!(
            thin_run(&runs[1], (1.0, 1.0), 2.0),
            runs[1],
            "the last point is kept"
        );
    }
}
