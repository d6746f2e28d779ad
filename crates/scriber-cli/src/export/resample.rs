//! The checked run's joint trajectory, and the same trajectory at another rate.
//!
//! Between two samples the joints follow the cubic Hermite curve through both samples'
//! positions and rates (position and rate continuous; exact for a cubic, an error of
//! `h^4 |q''''| / 384` at most for steps of `h`), the acceleration the straight line between
//! the samples' accelerations. A resampled point is pen down when the sample that ends its
//! interval is.

/// One state of the trajectory.
#[derive(Debug, Clone, PartialEq)]
pub struct State {
    /// Time from the start, s.
    pub time: f64,
    /// Joint positions, rad or m.
    pub q: Vec<f64>,
    /// Joint rates.
    pub qd: Vec<f64>,
    /// Joint accelerations.
    pub qdd: Vec<f64>,
    /// Whether the pen presses on the wall.
    pub pen_down: bool,
}

/// The states at `rate` Hz from 0 to the last sample's time (which ends the list, however
/// the period divides the duration).
pub fn resample(samples: &[State], rate: f64) -> Vec<State> {
    let end = samples.last().map_or(0.0, |s| s.time);
    let period = 1.0 / rate;
    // Counted in floating point: the command line bounds the rate and the run its duration.
    let steps = (end / period).floor() as usize;
    let mut out = Vec::with_capacity(steps + 2);
    let mut k = 0;
    for i in 0..=steps {
        let t = i as f64 * period;
        if t > end {
            break;
        }
        while k + 2 < samples.len() && samples[k + 1].time < t {
            k += 1;
        }
        out.push(between(&samples[k], &samples[(k + 1).min(samples.len() - 1)], t));
    }
    if out.last().is_none_or(|s| s.time < end) {
        if let Some(last) = samples.last() {
            out.push(last.clone());
        }
    }
    out
}

/// The state at time `t` on the Hermite curve from `a` to `b`.
fn between(a: &State, b: &State, t: f64) -> State {
    let h = b.time - a.time;
    if h <= 0.0 {
        return State { time: t, ..a.clone() };
    }
    let u = ((t - a.time) / h).clamp(0.0, 1.0);
    let (u2, u3) = (u * u, u * u * u);
    // Hermite basis and its derivatives in u.
    let (h00, h10, h01, h11) = (
        2.0 * u3 - 3.0 * u2 + 1.0,
        u3 - 2.0 * u2 + u,
        -2.0 * u3 + 3.0 * u2,
        u3 - u2,
    );
    let (d00, d10, d01, d11) = (
        6.0 * u2 - 6.0 * u,
        3.0 * u2 - 4.0 * u + 1.0,
        -6.0 * u2 + 6.0 * u,
        3.0 * u2 - 2.0 * u,
    );
    let n = a.q.len();
    State {
        time: t,
        q: (0..n)
            .map(|j| h00 * a.q[j] + h10 * h * a.qd[j] + h01 * b.q[j] + h11 * h * b.qd[j])
            .collect(),
        qd: (0..n)
            .map(|j| (d00 * a.q[j] + d01 * b.q[j]) / h + d10 * a.qd[j] + d11 * b.qd[j])
            .collect(),
        qdd: (0..n).map(|j| a.qdd[j] + u * (b.qdd[j] - a.qdd[j])).collect(),
        pen_down: if u == 0.0 { a.pen_down } else { b.pen_down },
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cubic(t: f64) -> (f64, f64, f64) {
        (
            0.3 - 1.2 * t + 0.8 * t * t - 0.5 * t * t * t,
            -1.2 + 1.6 * t - 1.5 * t * t,
            1.6 - 3.0 * t,
        )
    }

    /// On a cubic the Hermite curve is exact in position and rate at any time, whatever the
    /// samples' spacing; the samples themselves come back unchanged; the rate's grid ends
    /// with the last sample.
    #[test]
    fn resampling_a_cubic_is_exact_and_keeps_the_ends() {
        let times = [0.0, 0.013, 0.05, 0.051, 0.09, 0.2, 0.3333];
        let samples: Vec<State> = times
            .iter()
            .map(|&t| {
                let (q, qd, qdd) = cubic(t);
                State {
                    time: t,
                    q: vec![q, 2.0 * q],
                    qd: vec![qd, 2.0 * qd],
                    qdd: vec![qdd, 2.0 * qdd],
                    pen_down: t > 0.06,
                }
            })
            .collect();
        let out = resample(&samples, 100.0);
        assert_eq!(out.len(), 35, "0, 0.01, ..., 0.33 and the end 0.3333");
        assert_eq!(out.last().unwrap(), samples.last().unwrap());
        for s in &out {
            let (q, qd, _) = cubic(s.time);
            assert!(
                (s.q[0] - q).abs() < 1e-14 && (s.q[1] - 2.0 * q).abs() < 1e-14,
                "t = {}",
                s.time
            );
            assert!(
                (s.qd[0] - qd).abs() < 1e-12,
                "t = {}: {} against {qd}",
                s.time,
                s.qd[0]
            );
        }
        assert!(
            !out[5].pen_down && out[6].pen_down,
            "0.05 s ends an interval in the air, 0.06 s lies in one ending pen down"
        );
        let same = resample(&samples[..2], 1.0 / 0.013);
        assert_eq!(same.len(), 2);
        assert!((same[1].q[0] - samples[1].q[0]).abs() < 1e-15);
    }
}
