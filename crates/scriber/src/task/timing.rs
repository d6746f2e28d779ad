//! How fast the path is traced: a progress law `s(t)` along each segment, and where the
//! samples fall.
//!
//! Two ways, as a scenario chooses:
//! - **per segment** (the report's): each segment takes a given duration at constant speed
//!   `L / T`, split into a given number of equal steps. Speed jumps at segment ends.
//! - **speed** with an acceleration limit: each segment starts and ends at rest with a
//!   trapezoidal speed profile (triangular when too short to reach the speed), sampled at
//!   a given rate (the step is shortened so a whole number fits each segment).
//! - **speed through corners** ([`Timing::Blended`]): the same limits, but the speed
//!   profile spans each stroke. Where two segments of a stroke meet tangentially (the arcs
//!   [`crate::task::drawing::blend`] puts at the corners of small turn, or an arc and its
//!   tangent line) the pen passes at the largest speed both allow; it stops only at the
//!   stroke's ends and at corners left sharp. An arc of radius `R` caps the speed at
//!   `sqrt(acceleration * R)` (the centripetal acceleration within the limit). The profile
//!   is the standard planner's: junction speeds lowered in a forward and a backward pass
//!   until every segment can change speed between them within the acceleration limit, then
//!   on each segment speed up, cruise, slow down.
//!
//! Pen-up moves (lift, travel, lower) are segments too, timed by the same model at their own
//! speed ([`TravelTiming`]): per segment, each at constant speed, sampled at the drawing's
//! mean sample rate unless told otherwise; with a speed profile, each a trapezoid of its own
//! speed. Per-segment `durations` and `samples` lists count the drawn segments only.

use super::drawing::blend::{turn, TANGENT_TURN};
use super::drawing::{Path, Point2, Segment, CONNECT_TOLERANCE};
use crate::error::{Error, Result};
use crate::limits::{self, show, MAX_DURATION_S, MAX_RATE_HZ, MAX_SPEED_M_S, MAX_TOTAL_SAMPLES};

/// How the path is timed (see the module docs).
#[derive(Debug, Clone, PartialEq)]
pub enum Timing {
    /// Constant speed within each segment.
    PerSegment {
        /// Duration of each segment, s: one value for all, or one a segment.
        durations: Vec<f64>,
        /// Steps in each segment: one value for all, or one a segment.
        samples: Vec<usize>,
    },
    /// Trapezoidal speed profile on each segment.
    Speed {
        /// Cruise speed along the path, m/s.
        speed: f64,
        /// Acceleration limit along the path, m/s^2.
        acceleration: f64,
        /// Sample rate, Hz.
        rate: f64,
    },
    /// A speed profile that spans each stroke, through its tangent junctions (see the
    /// module docs); pen-up moves as with [`Timing::Speed`].
    Blended {
        /// Cruise speed along the path, m/s.
        speed: f64,
        /// Acceleration limit along the path, and of the centripetal acceleration on arcs,
        /// m/s^2.
        acceleration: f64,
        /// Sample rate, Hz.
        rate: f64,
    },
}

/// How pen-up moves are timed; fields left `None` take the defaults below.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TravelTiming {
    /// Speed of pen-up moves, m/s. Default: [`Timing::Speed`]'s `speed`; per segment, the
    /// drawing's mean speed (drawn length over drawing time).
    pub speed: Option<f64>,
    /// Acceleration limit of pen-up moves, m/s^2 ([`Timing::Speed`] only; default its
    /// `acceleration`).
    pub acceleration: Option<f64>,
    /// Sample rate of pen-up moves, Hz ([`Timing::PerSegment`] only; default the drawing's
    /// mean sample rate, steps over drawing time). [`Timing::Speed`] uses its `rate`.
    pub rate: Option<f64>,
}

#[derive(Debug, Clone, PartialEq)]
enum Law {
    Constant {
        speed: f64,
    },
    Trapezoid {
        peak: f64,
        acceleration: f64,
        ramp: f64,
        cruise: f64,
    },
    /// From speed `start` up (or straight on) to `peak` in time `up`, cruise for `cruise`,
    /// down to `end` in the rest of the segment.
    Profile {
        start: f64,
        end: f64,
        peak: f64,
        acceleration: f64,
        up: f64,
        cruise: f64,
    },
    /// Constant acceleration between knots: speed `v[i]` at arc length `s[i]`, reached at
    /// time `t[i]` (the fastest timing's, [`crate::task::fastest`]).
    Tabulated(std::sync::Arc<Knots>),
}

/// The knots of a tabulated law (see [`Law::Tabulated`]).
#[derive(Debug, Clone, PartialEq)]
struct Knots {
    s: Vec<f64>,
    v: Vec<f64>,
    t: Vec<f64>,
}

/// The timing of one segment.
#[derive(Debug, Clone, PartialEq)]
pub struct SegmentTiming {
    /// Time at which the segment starts, s.
    pub start_time: f64,
    /// Duration, s.
    pub duration: f64,
    /// Number of integration steps in the segment.
    pub steps: usize,
    /// Segment length, m.
    pub length: f64,
    law: Law,
}

impl SegmentTiming {
    /// Arc length `s` (m), speed `ds/dt` (m/s) and `d2s/dt2` (m/s^2) at local time `t`
    /// (clamped to the segment).
    pub fn progress(&self, t: f64) -> (f64, f64, f64) {
        let t = t.clamp(0.0, self.duration);
        match self.law {
            Law::Tabulated(ref knots) => {
                if t >= self.duration {
                    return (self.length, knots.v[knots.v.len() - 1], 0.0);
                }
                // The interval holding t: the last knot at or before it.
                let i = knots.t.partition_point(|&ti| ti <= t).clamp(1, knots.t.len() - 1) - 1;
                let span = knots.t[i + 1] - knots.t[i];
                let u = (knots.v[i + 1] - knots.v[i]) / span;
                let tau = t - knots.t[i];
                let s = (knots.s[i] + knots.v[i] * tau + 0.5 * u * tau * tau).min(self.length);
                (s, knots.v[i] + u * tau, u)
            }
            Law::Constant { speed } => (speed * t, speed, 0.0),
            Law::Trapezoid {
                peak,
                acceleration,
                ramp,
                cruise,
            } => {
                if t < ramp {
                    (0.5 * acceleration * t * t, acceleration * t, acceleration)
                } else if t <= ramp + cruise {
                    (0.5 * peak * ramp + peak * (t - ramp), peak, 0.0)
                } else {
                    let left = (self.duration - t).max(0.0);
                    (
                        self.length - 0.5 * acceleration * left * left,
                        acceleration * left,
                        -acceleration,
                    )
                }
            }
            Law::Profile {
                start,
                end,
                peak,
                acceleration,
                up,
                cruise,
            } => {
                if t < up {
                    (
                        start * t + 0.5 * acceleration * t * t,
                        start + acceleration * t,
                        acceleration,
                    )
                } else if t <= up + cruise {
                    let reached = start * up + 0.5 * acceleration * up * up;
                    (reached + peak * (t - up), peak, 0.0)
                } else {
                    let left = (self.duration - t).max(0.0);
                    (
                        self.length - (end * left + 0.5 * acceleration * left * left),
                        end + acceleration * left,
                        -acceleration,
                    )
                }
            }
        }
    }

    /// The pen's speed when the segment starts and when it ends, m/s.
    pub fn end_speeds(&self) -> (f64, f64) {
        (self.progress(0.0).1, self.progress(self.duration).1)
    }

    /// The step length, s.
    pub fn dt(&self) -> f64 {
        self.duration / self.steps as f64
    }

    /// A segment of `length` starting at `start_time`, timed by knots: the pen at speed
    /// `v[i]` (m/s) at arc length `s[i]` (m, from 0 to `length`, increasing), constant
    /// acceleration between knots, sampled in `steps` equal steps. The time between knots
    /// is `2 (s[i+1] - s[i]) / (v[i] + v[i+1])`, that of constant acceleration.
    ///
    /// # Errors
    /// [`Error::InvalidScenario`] (field `timing.fastest`) when the knots do not make a law:
    /// fewer than two, arc lengths that do not increase from 0 to `length`, a negative or
    /// non-finite speed, two neighbouring knots at rest, no steps, or a duration over the
    /// limit.
    pub fn tabulated(
        start_time: f64,
        length: f64,
        steps: usize,
        s: Vec<f64>,
        v: Vec<f64>,
    ) -> Result<SegmentTiming> {
        let fail = |problem: String| Err(bad("timing.fastest", problem));
        if s.len() < 2 || s.len() != v.len() {
            return fail(format!(
                "a tabulated law needs two knots or more with a speed each, got {} and {}",
                s.len(),
                v.len()
            ));
        }
        if s[0] != 0.0 || (s[s.len() - 1] - length).abs() > 1e-9 * length.max(1.0) {
            return fail(format!(
                "the knots must run from 0 to the segment's length {} m",
                show(length)
            ));
        }
        if steps == 0 {
            return fail("a segment needs one step or more".into());
        }
        let mut t = Vec::with_capacity(s.len());
        t.push(0.0);
        for i in 0..s.len() - 1 {
            let (ds, sum) = (s[i + 1] - s[i], v[i] + v[i + 1]);
            if !(ds > 0.0 && v[i] >= 0.0 && v[i + 1] >= 0.0 && sum > 0.0 && ds.is_finite() && sum.is_finite())
            {
                return fail(format!(
                    "knot {}: arc lengths must increase and speeds be finite, >= 0 and not both 0 (s {} to {} m, v {} and {} m/s)",
                    i + 1,
                    show(s[i]),
                    show(s[i + 1]),
                    show(v[i]),
                    show(v[i + 1])
                ));
            }
            t.push(t[i] + 2.0 * ds / sum);
        }
        let duration = t[t.len() - 1];
        if !(..=MAX_DURATION_S).contains(&duration) {
            return fail(format!(
                "a segment would take {} s, more than the limit of {} s",
                show(duration),
                show(MAX_DURATION_S)
            ));
        }
        Ok(SegmentTiming {
            start_time,
            duration,
            steps,
            length,
            law: Law::Tabulated(std::sync::Arc::new(Knots { s, v, t })),
        })
    }
}

/// The timing of a whole path.
#[derive(Debug, Clone, PartialEq)]
pub struct Schedule {
    /// One entry a segment.
    pub segments: Vec<SegmentTiming>,
}

fn bad(field: &str, problem: String) -> Error {
    Error::InvalidScenario {
        field: field.to_string(),
        problem,
    }
}

fn per_segment<T: Copy>(field: &str, values: &[T], count: usize) -> Result<Vec<T>> {
    match values.len() {
        1 => Ok(vec![values[0]; count]),
        n if n == count => Ok(values.to_vec()),
        n => Err(bad(
            field,
            format!("expected one value for every segment or one value a segment ({count}), got {n}"),
        )),
    }
}

impl Timing {
    /// The report's timing: 40 s and 1000 steps for every segment.
    pub fn report() -> Timing {
        Timing::PerSegment {
            durations: vec![40.0],
            samples: vec![1000],
        }
    }

    /// Times `path`.
    ///
    /// # Errors
    /// [`Error::InvalidScenario`] naming the `timing` field for non-positive durations,
    /// speeds, rates or zero steps, or a list whose length matches neither 1 nor the number
    /// of segments.
    pub fn schedule(&self, path: &Path) -> Result<Schedule> {
        self.schedule_with_travel(path, &TravelTiming::default())
    }

    /// Times `path`, its pen-up moves as `travel` says.
    ///
    /// # Errors
    /// As [`Timing::schedule`], and `travel_speed`, `travel_acceleration` or
    /// `travel_rate` when not a finite number > 0. Speeds, rates, durations and the
    /// number of samples are bounded ([`crate::limits`]): a run of more than
    /// [`MAX_TOTAL_SAMPLES`] samples or [`MAX_DURATION_S`] is refused before anything is
    /// sized from it.
    pub fn schedule_with_travel(&self, path: &Path, travel: &TravelTiming) -> Result<Schedule> {
        let drawn = path.segments.iter().filter(|s| s.pen_down()).count();
        let mut segments = Vec::with_capacity(path.segments.len());
        let mut start_time = 0.0;
        // Counted in f64 before any cast: a step count computed from absurd numbers is
        // refused here, never wrapped or allocated.
        let mut total_samples = 1.0;
        let mut push = |(field, samples_field): (&str, &str),
                        duration: f64,
                        steps: f64,
                        length: f64,
                        law: Law|
         -> Result<()> {
            if !(..=MAX_DURATION_S).contains(&duration) {
                return Err(bad(
                    field,
                    format!(
                        "segment {} would take {} s, more than the limit of {} s (one day) a segment",
                        segments.len() + 1,
                        show(duration),
                        show(MAX_DURATION_S)
                    ),
                ));
            }
            total_samples += steps;
            if !(..=MAX_TOTAL_SAMPLES as f64).contains(&total_samples) {
                return Err(bad(
                    samples_field,
                    format!(
                        "the run would take more than the limit of {MAX_TOTAL_SAMPLES} samples (at least {} by \
                         segment {} of {}): sample less densely or draw less",
                        show(total_samples.ceil()),
                        segments.len() + 1,
                        path.segments.len()
                    ),
                ));
            }
            segments.push(SegmentTiming {
                start_time,
                duration,
                steps: steps as usize,
                length,
                law,
            });
            start_time += duration;
            if !(..=MAX_DURATION_S).contains(&start_time) {
                return Err(bad(
                    field,
                    format!(
                        "the run would take more than the limit of {} s (one day): at least {} s by segment {}",
                        show(MAX_DURATION_S),
                        show(start_time),
                        segments.len()
                    ),
                ));
            }
            Ok(())
        };
        let checked = |field: &str, value: Option<f64>, default: f64, high: f64, unit: &str| -> Result<f64> {
            match value {
                Some(v) => limits::check_positive(v, high, unit).map_err(|problem| bad(field, problem)),
                None => Ok(default),
            }
        };
        match self {
            Timing::PerSegment { durations, samples } => {
                let durations = per_segment("durations", durations, drawn)?;
                let samples = per_segment("samples", samples, drawn)?;
                for (k, (&duration, &steps)) in durations.iter().zip(&samples).enumerate() {
                    if !(duration.is_finite() && duration > 0.0 && duration <= MAX_DURATION_S) {
                        return Err(bad(
                            "durations",
                            format!(
                                "segment {}: must be > 0 s and at most {} s (one day), got {}",
                                k + 1,
                                show(MAX_DURATION_S),
                                show(duration)
                            ),
                        ));
                    }
                    if steps == 0 || steps as u64 > MAX_TOTAL_SAMPLES {
                        return Err(bad(
                            "samples",
                            format!(
                                "segment {}: must be from 1 to the limit of {MAX_TOTAL_SAMPLES} samples of a run, got {steps}",
                                k + 1
                            ),
                        ));
                    }
                    // A step shorter than the fastest sampling scriber accepts turns any
                    // motion into absurd joint rates and accelerations.
                    let step = duration / steps as f64;
                    if step < 1.0 / MAX_RATE_HZ {
                        return Err(bad(
                            "durations",
                            format!(
                                "segment {}: {} s in {steps} samples is a step of {} s, shorter than the limit of {} s \
                                 ({} Hz): give the segment more time or fewer samples",
                                k + 1,
                                show(duration),
                                show(step),
                                show(1.0 / MAX_RATE_HZ),
                                show(MAX_RATE_HZ)
                            ),
                        ));
                    }
                }
                let drawing_time: f64 = durations.iter().sum();
                let steps_total: f64 = samples.iter().map(|&n| n as f64).sum();
                let travel_speed = checked(
                    "travel_speed",
                    travel.speed,
                    path.drawn_length() / drawing_time,
                    MAX_SPEED_M_S,
                    " m/s",
                )?;
                let travel_rate = checked(
                    "travel_rate",
                    travel.rate,
                    steps_total / drawing_time,
                    MAX_RATE_HZ,
                    " Hz",
                )?;
                let mut k = 0;
                for segment in &path.segments {
                    let length = segment.length();
                    if segment.pen_down() {
                        let (duration, steps) = (durations[k], samples[k]);
                        k += 1;
                        push(
                            ("durations", "samples"),
                            duration,
                            steps as f64,
                            length,
                            Law::Constant {
                                speed: length / duration,
                            },
                        )?;
                    } else {
                        let duration = length / travel_speed;
                        let steps = (duration * travel_rate).ceil().max(1.0);
                        push(
                            ("travel_speed", "travel_rate"),
                            duration,
                            steps,
                            length,
                            Law::Constant { speed: travel_speed },
                        )?;
                    }
                }
            }
            Timing::Speed {
                speed,
                acceleration,
                rate,
            }
            | Timing::Blended {
                speed,
                acceleration,
                rate,
            } => {
                // The acceleration's bound is the scenario's: a library caller may ask for an
                // (almost) instant ramp.
                for (field, value, high, unit) in [
                    ("speed", speed, MAX_SPEED_M_S, " m/s"),
                    ("acceleration", acceleration, f64::MAX, " m/s^2"),
                    ("rate", rate, MAX_RATE_HZ, " Hz"),
                ] {
                    limits::check_positive(*value, high, unit).map_err(|problem| bad(field, problem))?;
                }
                let travel_speed = checked("travel_speed", travel.speed, *speed, MAX_SPEED_M_S, " m/s")?;
                let travel_acceleration = checked(
                    "travel_acceleration",
                    travel.acceleration,
                    *acceleration,
                    f64::MAX,
                    " m/s^2",
                )?;
                let through = matches!(self, Timing::Blended { .. });
                let junctions = if through {
                    junction_speeds(path, *speed, *acceleration, travel_speed, travel_acceleration)
                } else {
                    vec![0.0; path.segments.len() + 1]
                };
                for (k, segment) in path.segments.iter().enumerate() {
                    let length = segment.length();
                    let (speed, acceleration) = if segment.pen_down() {
                        (*speed, *acceleration)
                    } else {
                        (travel_speed, travel_acceleration)
                    };
                    let (duration, law) = if through {
                        let cap = speed_cap(segment, speed, acceleration);
                        profile(length, junctions[k], junctions[k + 1], cap, acceleration)
                    } else {
                        trapezoid(length, speed, acceleration)
                    };
                    let steps = (duration * rate).ceil().max(1.0);
                    let field = if segment.pen_down() {
                        "speed"
                    } else {
                        "travel_speed"
                    };
                    push((field, "rate"), duration, steps, length, law)?;
                }
            }
        }
        Ok(Schedule { segments })
    }
}

/// The highest speed on `segment` (m/s) with cruise speed `speed`: on an arc, also the speed
/// whose centripetal acceleration is `acceleration`.
fn speed_cap(segment: &Segment, speed: f64, acceleration: f64) -> f64 {
    match *segment {
        Segment::Arc { radius, .. } => speed.min((acceleration * radius).sqrt()),
        _ => speed,
    }
}

/// The speed at each junction of `path` (one more than its segments: the start and the end
/// are at rest): the lower cap of the two segments where they meet tangentially with the pen
/// down, else zero; then lowered in a forward and a backward pass until each segment can
/// go from its start speed to its end speed within its acceleration limit.
fn junction_speeds(
    path: &Path,
    speed: f64,
    acceleration: f64,
    travel_speed: f64,
    travel_acceleration: f64,
) -> Vec<f64> {
    let segments = &path.segments;
    let limits = |s: &Segment| {
        if s.pen_down() {
            (speed_cap(s, speed, acceleration), acceleration)
        } else {
            (
                speed_cap(s, travel_speed, travel_acceleration),
                travel_acceleration,
            )
        }
    };
    let mut v = vec![0.0; segments.len() + 1];
    for k in 1..segments.len() {
        let (a, b) = (&segments[k - 1], &segments[k]);
        if passes_through(a, b) {
            v[k] = limits(a).0.min(limits(b).0);
        }
    }
    for k in 0..segments.len() {
        let reach = (v[k] * v[k] + 2.0 * limits(&segments[k]).1 * segments[k].length()).sqrt();
        v[k + 1] = v[k + 1].min(reach);
    }
    for k in (0..segments.len()).rev() {
        let reach = (v[k + 1] * v[k + 1] + 2.0 * limits(&segments[k]).1 * segments[k].length()).sqrt();
        v[k] = v[k].min(reach);
    }
    v
}

/// The duration and the law of a segment of `length` from rest to rest, at most `speed`,
/// with `acceleration`: a trapezoid, or a triangle when too short to reach the speed.
/// Whether the pen may pass from drawn segment `a` into drawn segment `b` without
/// stopping: they meet, and tangentially. A corner, a lift or a landing stops it.
pub(crate) fn passes_through(a: &Segment, b: &Segment) -> bool {
    if !(a.pen_down() && b.pen_down()) {
        return false;
    }
    let (end, start) = (a.at(a.length()), b.at(0.0));
    let gap = (end.position[0] - start.position[0]).hypot(end.position[1] - start.position[1]);
    gap <= CONNECT_TOLERANCE && turn(end.tangent, start.tangent).abs() <= TANGENT_TURN
}

fn trapezoid(length: f64, speed: f64, acceleration: f64) -> (f64, Law) {
    let (peak, ramp, cruise) = if length >= speed * speed / acceleration {
        (
            speed,
            speed / acceleration,
            (length - speed * speed / acceleration) / speed,
        )
    } else {
        let peak = (length * acceleration).sqrt();
        (peak, peak / acceleration, 0.0)
    };
    (
        2.0 * ramp + cruise,
        Law::Trapezoid {
            peak,
            acceleration,
            ramp,
            cruise,
        },
    )
}

/// The duration and the law of a segment of `length` from speed `start` to speed `end` (which
/// the junction passes made reachable), at most `cap`, with `acceleration`. From rest to rest
/// it is [`trapezoid`]'s, to the bit: a stroke whose every corner stops is timed as
/// [`Timing::Speed`] times it.
fn profile(length: f64, start: f64, end: f64, cap: f64, acceleration: f64) -> (f64, Law) {
    if start == 0.0 && end == 0.0 {
        return trapezoid(length, cap, acceleration);
    }
    let peak = cap
        .min((acceleration * length + 0.5 * (start * start + end * end)).sqrt())
        .max(start.max(end));
    let up = (peak - start) / acceleration;
    let down = (peak - end) / acceleration;
    let ramps = (peak * peak - start * start + peak * peak - end * end) / (2.0 * acceleration);
    let cruise = if peak > 0.0 {
        (length - ramps).max(0.0) / peak
    } else {
        0.0
    };
    (
        up + cruise + down,
        Law::Profile {
            start,
            end,
            peak,
            acceleration,
            up,
            cruise,
        },
    )
}

/// Ideal wall-coordinate position (m), velocity (m/s) and acceleration (m/s^2) of the pen.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PathState {
    /// Position, m.
    pub position: Point2,
    /// Velocity, m/s.
    pub velocity: Point2,
    /// Acceleration, m/s^2.
    pub acceleration: Point2,
    /// Height above the wall, m (0 with the pen down).
    pub height: f64,
    /// Rate of the height, m/s.
    pub height_velocity: f64,
    /// Second derivative of the height, m/s^2.
    pub height_acceleration: f64,
}

impl Schedule {
    /// Total duration, s.
    pub fn duration(&self) -> f64 {
        self.segments.last().map_or(0.0, |s| s.start_time + s.duration)
    }

    /// Total number of samples: the start plus one after every step.
    pub fn sample_count(&self) -> usize {
        1 + self.segments.iter().map(|s| s.steps).sum::<usize>()
    }

    /// Where each sample after the start lies, in order: its segment and the time from
    /// that segment's start, s. A segment's last sample lies exactly at its end (its
    /// duration), which is the next segment's start.
    pub fn sample_points(&self) -> impl Iterator<Item = (usize, f64)> + '_ {
        self.segments.iter().enumerate().flat_map(|(k, seg)| {
            (1..=seg.steps).map(move |j| {
                // d * n / n may be an ulp off the end: the end is exact, so sample times never
                // go back.
                let local = if j == seg.steps {
                    seg.duration
                } else {
                    seg.duration * j as f64 / seg.steps as f64
                };
                (k, local)
            })
        })
    }

    /// Times at which segments start, and the end time.
    pub fn boundaries(&self) -> Vec<f64> {
        let mut out: Vec<f64> = self.segments.iter().map(|s| s.start_time).collect();
        out.push(self.duration());
        out
    }

    /// The ideal state on segment `k` at local time `t`.
    pub fn state(&self, path: &Path, k: usize, t: f64) -> PathState {
        let (s, sd, sdd) = self.segments[k].progress(t);
        let point = path.segments[k].at(s);
        let [tx, ty] = point.tangent;
        let [cx, cy] = point.curvature;
        PathState {
            position: point.position,
            velocity: [tx * sd, ty * sd],
            acceleration: [tx * sdd + cx * sd * sd, ty * sdd + cy * sd * sd],
            height: point.height,
            height_velocity: point.height_tangent * sd,
            height_acceleration: point.height_tangent * sdd,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::task::drawing::Segment;

    fn line(length: f64) -> Path {
        Path {
            segments: vec![Segment::Line {
                start: [0.0, 0.0],
                end: [length, 0.0],
            }],
            file_order_travel: 0.0,
        }
    }

    /// A tabulated law (the fastest timing's) is constant acceleration between knots: it
    /// passes every knot at its speed at the time `2 ds / (v0 + v1)` gives, the speed is the
    /// derivative of the arc length and the acceleration that of the speed (central
    /// differences), and it ends exactly at the length. Knots that make no law are refused.
    #[test]
    fn a_tabulated_law_passes_its_knots_and_integrates() {
        let (s, v) = (vec![0.0, 0.01, 0.03, 0.04], vec![0.0, 0.2, 0.3, 0.0]);
        let seg = SegmentTiming::tabulated(1.5, 0.04, 50, s.clone(), v.clone()).unwrap();
        let times = [0.0, 0.1, 0.1 + 0.08, 0.1 + 0.08 + 0.2 / 3.0];
        assert!((seg.duration - times[3]).abs() < 1e-15, "{}", seg.duration);
        for k in 0..4 {
            let (at, speed, _) = seg.progress(times[k]);
            assert!(
                (at - s[k]).abs() < 1e-15 && (speed - v[k]).abs() < 1e-14,
                "knot {k}"
            );
        }
        for k in 1..200 {
            let t = seg.duration * k as f64 / 200.0;
            let h = 1e-7;
            let ds = (seg.progress(t + h).0 - seg.progress(t - h).0) / (2.0 * h);
            assert!((ds - seg.progress(t).1).abs() < 1e-7, "t = {t}");
            if times.iter().all(|&knot| (t - knot).abs() > 2.0 * h) {
                let dv = (seg.progress(t + h).1 - seg.progress(t - h).1) / (2.0 * h);
                assert!((dv - seg.progress(t).2).abs() < 1e-6, "t = {t}");
            }
        }
        assert_eq!(seg.progress(seg.duration).0, 0.04);
        assert_eq!(seg.end_speeds(), (0.0, 0.0));
        for (s, v) in [
            (vec![0.0], vec![0.0]),
            (vec![0.0, 0.02, 0.04], vec![0.0, 0.0, 0.0]),
            (vec![0.0, 0.03, 0.02, 0.04], vec![0.0, 0.1, 0.1, 0.0]),
            (vec![0.0, 0.04], vec![0.0, f64::NAN]),
            (vec![0.0, 0.05], vec![0.0, 0.1]),
        ] {
            assert!(
                SegmentTiming::tabulated(0.0, 0.04, 10, s.clone(), v.clone()).is_err(),
                "{s:?} {v:?}"
            );
        }
    }

    #[test]
    fn trapezoid_reaches_the_end_at_rest_and_integrates() {
        let timing = Timing::Speed {
            speed: 0.02,
            acceleration: 0.1,
            rate: 100.0,
        };
        let schedule = timing.schedule(&line(0.1)).unwrap();
        let seg = &schedule.segments[0];
        // 0.2 s ramps, 4.8 s cruise.
        assert!((seg.duration - 5.2).abs() < 1e-12);
        let (s, sd, _) = seg.progress(seg.duration);
        assert!((s - 0.1).abs() < 1e-15 && sd.abs() < 1e-15);
        // The speed is the derivative of s everywhere (central differences, h = 1e-6 s).
        for k in 1..100 {
            let t = seg.duration * k as f64 / 100.0;
            let h = 1e-6;
            let fd = (seg.progress(t + h).0 - seg.progress(t - h).0) / (2.0 * h);
            assert!((fd - seg.progress(t).1).abs() < 1e-9, "t = {t}");
        }
    }

    fn polygon(sides: usize, radius: f64) -> Path {
        let shape = crate::task::drawing::Shape::Polygon {
            center: [0.0, 0.0],
            radius,
            sides,
            start_deg: 0.0,
        };
        Path::from_shapes(&[shape], [0.0, 0.0], 1.0).unwrap()
    }

    fn blended(path: &Path) -> Path {
        crate::task::drawing::blend::blend_corners(path, &Default::default())
    }

    const THROUGH: Timing = Timing::Blended {
        speed: 0.05,
        acceleration: 0.5,
        rate: 500.0,
    };

    /// Checks a schedule's laws against their own definition: on every segment `s` runs from
    /// 0 to the length, the speed is the derivative of `s` and the acceleration that of the
    /// speed (central differences), the speed stays within the cruise speed and, on an arc,
    /// within `sqrt(acceleration * radius)`, `|s''|` within the acceleration; and the speed
    /// is continuous from one segment to the next.
    fn assert_consistent(schedule: &Schedule, path: &Path, speed: f64, acceleration: f64) {
        for (k, (seg, piece)) in schedule.segments.iter().zip(&path.segments).enumerate() {
            let (s0, _, _) = seg.progress(0.0);
            let (s1, _, _) = seg.progress(seg.duration);
            assert!(
                s0.abs() < 1e-15 && (s1 - seg.length).abs() < 1e-12 * seg.length.max(1e-3),
                "segment {k}"
            );
            let cap = match *piece {
                Segment::Arc { radius, .. } => speed.min((acceleration * radius).sqrt()),
                _ => speed,
            };
            let h = 1e-7 * seg.duration;
            for i in 1..50 {
                let t = seg.duration * i as f64 / 50.0;
                let (_, sd, sdd) = seg.progress(t);
                assert!(
                    sd <= cap * (1.0 + 1e-12) && sd >= -1e-15,
                    "segment {k} t {t}: {sd} > {cap}"
                );
                assert!(sdd.abs() <= acceleration * (1.0 + 1e-12), "segment {k}");
                let fd = (seg.progress(t + h).0 - seg.progress(t - h).0) / (2.0 * h);
                assert!((fd - sd).abs() < 1e-6 * speed, "segment {k} t {t}: {fd} vs {sd}");
            }
        }
        for (k, pair) in schedule.segments.windows(2).enumerate() {
            let (end, start) = (pair[0].end_speeds().1, pair[1].end_speeds().0);
            assert!((end - start).abs() < 1e-12, "junction {k}: {end} then {start}");
        }
    }

    /// A 64-chord circle of 5 cm blended: the pen never stops inside the stroke and runs at
    /// the cruise speed from its one ramp up to its one ramp down, so the stroke takes exactly
    /// length / speed + speed / acceleration (a single trapezoid over the whole length), within
    /// 5% of the polygon's own length / speed plus the ramps; with every segment stopping, it
    /// takes twice as long.
    #[test]
    fn a_64_gon_is_one_trapezoid_through_its_corners() {
        let polygon = polygon(64, 0.05);
        let path = blended(&polygon);
        let schedule = THROUGH.schedule(&path).unwrap();
        assert_consistent(&schedule, &path, 0.05, 0.5);
        let expected = path.length() / 0.05 + 0.05 / 0.5;
        assert!(
            (schedule.duration() - expected).abs() < 1e-9 * expected,
            "{} vs {expected}",
            schedule.duration()
        );
        let polygon_time = polygon.length() / 0.05 + 0.05 / 0.5;
        assert!((schedule.duration() / polygon_time - 1.0).abs() < 0.05);
        // The ramps (2.5 mm) are longer than the first and last half-sides (2.45 mm): the
        // first junction is passed at sqrt(2 a L), still speeding up, the others at the speed.
        let inside: Vec<f64> = schedule.segments[1..].iter().map(|s| s.end_speeds().0).collect();
        let ramp_end = (2.0 * 0.5 * path.segments[0].length()).sqrt();
        let n = inside.len();
        assert!((inside[0] - ramp_end).abs() < 1e-12 && (inside[n - 1] - ramp_end).abs() < 1e-12);
        assert!(
            inside[1..n - 1].iter().all(|&v| (v - 0.05).abs() < 1e-12),
            "{inside:?}"
        );
        let stopping = Timing::Speed {
            speed: 0.05,
            acceleration: 0.5,
            rate: 500.0,
        };
        let stopped = stopping.schedule(&polygon).unwrap().duration();
        assert!(stopped > 1.9 * schedule.duration(), "{stopped}");
    }

    /// A square's corners are sharp: the pen stops at each, and the timing through corners is
    /// the timing that stops at every segment, to the bit.
    #[test]
    fn a_square_stops_at_its_corners() {
        let square = polygon(4, 0.05);
        let path = blended(&square);
        assert_eq!(path, square);
        let schedule = THROUGH.schedule(&path).unwrap();
        assert_consistent(&schedule, &path, 0.05, 0.5);
        for seg in &schedule.segments {
            assert_eq!(seg.end_speeds(), (0.0, 0.0));
        }
        let stopping = Timing::Speed {
            speed: 0.05,
            acceleration: 0.5,
            rate: 500.0,
        };
        assert_eq!(stopping.schedule(&square).unwrap(), schedule);
    }

    /// Junction speeds come down where a segment is too short to reach them: a 64-gon of
    /// 2 mm radius (arcs of 0.2 mm radius cap the speed at 0.01 m/s) and the report's arch
    /// (tangent arcs and lines, two sharp corners, an arc's cap of 0.158 m/s), both with a
    /// gentle acceleration that leaves short pieces no room; the laws stay consistent, the
    /// arch stops at its two corners only, and no junction is faster than its pieces allow.
    #[test]
    fn junction_speeds_respect_caps_and_short_pieces() {
        let arch = crate::task::drawing::Shape::Arch {
            center: [0.0, -0.05],
            radius: 0.05,
            height: Some(0.05),
        };
        let arch = Path::from_shapes(&[arch], [0.0, 0.0], 1.0).unwrap();
        for (path, acceleration) in [
            (blended(&polygon(64, 0.002)), 0.5),
            (blended(&arch), 0.02),
            (arch.clone(), 0.02),
        ] {
            let timing = Timing::Blended {
                speed: 0.05,
                acceleration,
                rate: 500.0,
            };
            let schedule = timing.schedule(&path).unwrap();
            assert_consistent(&schedule, &path, 0.05, acceleration);
        }
        let schedule = Timing::Blended {
            speed: 0.05,
            acceleration: 0.02,
            rate: 500.0,
        }
        .schedule(&arch)
        .unwrap();
        let stops = schedule.segments[1..]
            .iter()
            .filter(|s| s.end_speeds().0 == 0.0)
            .count();
        assert_eq!(
            stops,
            2,
            "{:?}",
            schedule
                .segments
                .iter()
                .map(|s| s.end_speeds())
                .collect::<Vec<_>>()
        );
    }

    #[test]
    fn short_segment_gets_a_triangular_profile() {
        let timing = Timing::Speed {
            speed: 1.0,
            acceleration: 0.1,
            rate: 50.0,
        };
        let schedule = timing.schedule(&line(0.001)).unwrap();
        let seg = &schedule.segments[0];
        let peak = (0.001f64 * 0.1).sqrt();
        assert!((seg.progress(seg.duration / 2.0).1 - peak).abs() < 1e-12);
    }

    #[test]
    fn report_timing_has_5001_samples() {
        let arch = crate::task::drawing::Shape::Arch {
            center: [0.0, -0.05],
            radius: 0.05,
            height: Some(0.05),
        };
        let path = Path::from_shapes(&[arch], [0.0, 0.0], 1.0).unwrap();
        let schedule = Timing::report().schedule(&path).unwrap();
        assert_eq!(schedule.sample_count(), 5001);
        assert_eq!(schedule.duration(), 200.0);
        assert!((schedule.segments[0].dt() - 0.04).abs() < 1e-15);
    }

    #[test]
    fn mismatched_lists_are_errors() {
        let timing = Timing::PerSegment {
            durations: vec![1.0, 2.0],
            samples: vec![10],
        };
        let err = timing.schedule(&line(0.1)).unwrap_err().to_string();
        assert!(err.starts_with("durations: "), "{err}");
    }

    fn problem(timing: Timing, path: &Path) -> String {
        timing.schedule(path).unwrap_err().to_string()
    }

    #[test]
    fn absurd_speeds_and_rates_are_refused_before_any_allocation() {
        let speed = |speed: f64, rate: f64| Timing::Speed {
            speed,
            acceleration: 1e12,
            rate,
        };
        // 0.1 m at 1e-300 m/s would take 1e299 s: refused by the duration bound.
        let err = problem(speed(1e-300, 100.0), &line(0.1));
        assert!(err.starts_with("speed: ") && err.contains("86400 s"), "{err}");
        assert!(!err.contains("000000000000000"), "no 300-digit numbers: {err}");
        let err = problem(speed(0.01, 1e300), &line(0.1));
        assert!(err.starts_with("rate: ") && err.contains("100000 Hz"), "{err}");
        let err = problem(speed(11.0, 100.0), &line(0.1));
        assert!(
            err.starts_with("speed: ") && err.contains("at most 10 m/s"),
            "{err}"
        );
        // Just inside: 10 m/s, 100 kHz.
        assert!(speed(10.0, MAX_RATE_HZ).schedule(&line(0.1)).is_ok());
    }

    #[test]
    fn the_total_number_of_samples_is_bounded() {
        // 100 kHz for 100.5 s: 1.005e7 samples, just over the limit; 99.9 s is just under.
        let timing = |length: f64| {
            Timing::Speed {
                speed: 1.0,
                acceleration: 1e12,
                rate: MAX_RATE_HZ,
            }
            .schedule(&line(length))
        };
        let err = timing(100.5).unwrap_err().to_string();
        assert!(
            err.starts_with("rate: ") && err.contains("limit of 10000000 samples"),
            "{err}"
        );
        let inside = timing(99.9).unwrap();
        assert_eq!(
            inside.sample_count() as f64,
            1.0 + (inside.duration() * MAX_RATE_HZ).ceil()
        );
        assert!(inside.sample_count() < 10_000_000);
        // Per segment: the steps of a segment, and their sum, are bounded without overflow.
        // 100 s a segment keeps 10^7 - 1 steps above the 10 us step bound.
        let per_segment = |samples: Vec<usize>| Timing::PerSegment {
            durations: vec![100.0],
            samples,
        };
        let err = problem(per_segment(vec![usize::MAX]), &line(0.1));
        assert!(err.starts_with("samples: ") && err.contains("10000000"), "{err}");
        assert!(per_segment(vec![10_000_000 - 1]).schedule(&line(0.1)).is_ok());
        let two = crate::task::drawing::Path::from_shapes(
            &[
                crate::task::drawing::Shape::Line {
                    from: [0.0, 0.0],
                    to: [0.1, 0.0],
                },
                crate::task::drawing::Shape::Line {
                    from: [0.1, 0.0],
                    to: [0.1, 0.1],
                },
            ],
            [0.0, 0.0],
            1.0,
        )
        .unwrap();
        let err = problem(per_segment(vec![6_000_000]), &two);
        assert!(
            err.starts_with("samples: ") && err.contains("limit of 10000000"),
            "{err}"
        );
    }

    #[test]
    fn durations_are_bounded() {
        let timing = |duration: f64| Timing::PerSegment {
            durations: vec![duration],
            samples: vec![10],
        };
        let err = problem(timing(1e308), &line(0.1));
        assert!(err.starts_with("durations: ") && err.contains("86400 s"), "{err}");
        assert!(err.contains("1e308"), "{err}");
        assert!(timing(MAX_DURATION_S).schedule(&line(0.1)).is_ok());
        // A pen-up move at a crawl is refused by the same bound.
        let travel = TravelTiming {
            speed: Some(1e-9),
            ..TravelTiming::default()
        };
        let path = Path {
            segments: vec![
                Segment::Line {
                    start: [0.0, 0.0],
                    end: [0.1, 0.0],
                },
                Segment::PenUp {
                    start: [0.1, 0.0, 0.01],
                    end: [0.2, 0.0, 0.01],
                },
            ],
            file_order_travel: 0.0,
        };
        let err = timing(10.0)
            .schedule_with_travel(&path, &travel)
            .unwrap_err()
            .to_string();
        assert!(
            err.starts_with("travel_speed: ") && err.contains("one day"),
            "{err}"
        );
    }
}
