//! The verdict of a run, what a person acts on: can the arm do it, what limits it, what
//! broke first, how hard could it press, and how close the arm came to the wall.
//!
//! **Force headroom.** The motion does not depend on the pressing force `f` (the rates
//! come from the kinematics alone), and the wall's wrench is `f (n - mu t)`: the pen pushed
//! back along the normal `n` and dragged against the travel `t`. So every joint torque is
//! affine in `f`: `tau_j = a_j + f b_j`, with `b_j` the contact torque per newton
//! (`-J^T (n - mu t)`, friction included) and `a_j` the rest (gravity, and in full dynamics
//! the inertial part, which `f` does not touch either). Joint `j` keeps its rating `R_j` at a
//! sample for the forces with `|a_j + f b_j| <= R_j`, an interval
//! `[(-R_j - a_j) / b_j, (R_j - a_j) / b_j]` (ends swapped for `b_j < 0`; every force or
//! none for `b_j = 0`, such as while the pen is off the wall). Intersecting the intervals
//! over the samples, as they stream, gives exactly the forces at which the joint stays within
//! its rating along the whole drawing; the **headroom** of the joint is the interval's
//! largest force `>= 0`, and the overall headroom the smallest of those, with the joint
//! that binds and the sample where it binds. No search, no re-run: re-running at that force
//! puts the binding joint's peak exactly on its rating.
//!
//! **Peaks inside spikes.** When the limiting joint's peak, or the first violation of a
//! kind, falls inside a listed joint speed or acceleration spike episode
//! ([`crate::task::spike`]; its first and last spiking samples, inclusive), the entry says
//! so ([`InSpike`]), with the episode's causes (a near-singular Jacobian, a velocity jump of
//! the timing ...). Inside is not yet caused by: the limiting peak is *set by the spike*
//! ([`LimitingJoint::set_by_spike`]) only when it is also above the joint's largest
//! `|tau - tau_inertial|` over the whole run, what gravity and contact alone give it; such a
//! peak moves with the drawing's placement and speed near the singularity, not with the
//! force. An acceleration episode is preferred over a speed one: torques follow the
//! accelerations. Episodes past the listed ones
//! ([`crate::task::spike::MAX_LISTED`]) are not checked.

use serde::Serialize;

use super::summary::{LinkClearance, Peak, Summary, Violation, ViolationKind, When};
use super::warning::{Singularity, SpikeCause, SpikeQuantity, Warning};

/// The spike episode a verdict entry falls inside (from its [`Warning::Spike`]).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct InSpike {
    /// Speed or acceleration.
    pub quantity: SpikeQuantity,
    /// 1-based joint of the episode's peak.
    pub joint: usize,
    /// First spiking sample, s.
    #[serde(rename = "start_time_s")]
    pub start_time: f64,
    /// Last spiking sample, s.
    #[serde(rename = "end_time_s")]
    pub end_time: f64,
    /// The episode's peak, s.
    #[serde(rename = "peak_time_s")]
    pub peak_time: f64,
    /// What was found at the episode (empty: no cause identified).
    pub causes: Vec<SpikeCause>,
}

impl InSpike {
    /// The listed spike episode of `summary` that contains `time`, an acceleration one
    /// first.
    pub fn containing(summary: &Summary, time: f64) -> Option<InSpike> {
        let mut found: Option<InSpike> = None;
        for w in &summary.warnings {
            if let Warning::Spike {
                quantity,
                joint,
                start_time,
                end_time,
                peak_time,
                causes,
                ..
            } = w
            {
                if *start_time <= time && time <= *end_time {
                    let better = found.as_ref().is_none_or(|f| {
                        f.quantity == SpikeQuantity::Speed && *quantity == SpikeQuantity::Acceleration
                    });
                    if better {
                        found = Some(InSpike {
                            quantity: *quantity,
                            joint: *joint,
                            start_time: *start_time,
                            end_time: *end_time,
                            peak_time: *peak_time,
                            causes: causes.clone(),
                        });
                    }
                }
            }
        }
        found
    }

    /// "inside an acceleration spike near a wrist singularity (t = 5.300 to 5.725 s)".
    pub fn clause(&self) -> String {
        let what = match self.quantity {
            SpikeQuantity::Speed => "a speed",
            SpikeQuantity::Acceleration => "an acceleration",
        };
        let causes: Vec<String> = self
            .causes
            .iter()
            .map(|c| match c {
                SpikeCause::NearSingular { singularity, .. } => match singularity {
                    Singularity::Wrist => "near a wrist singularity".to_string(),
                    Singularity::Elbow => "near an elbow singularity (the workspace edge)".to_string(),
                    Singularity::Shoulder => "near a shoulder singularity".to_string(),
                },
                SpikeCause::JointLimit { joint, .. } => {
                    format!("with joint {joint} beyond its position limit")
                }
                SpikeCause::SegmentBoundary { .. } => "at a velocity jump of the timing".to_string(),
                SpikeCause::PenTransition { .. } => "at a pen lift or landing".to_string(),
            })
            .collect();
        let causes = if causes.is_empty() {
            "of unidentified cause".to_string()
        } else {
            causes.join(" and ")
        };
        format!(
            "inside {what} spike {causes} (t = {:.3} to {:.3} s)",
            self.start_time, self.end_time
        )
    }
}

/// The joint with the largest peak torque as a share of its rating.
#[derive(Debug, Clone, PartialEq)]
pub struct LimitingJoint {
    /// 1-based joint.
    pub joint: usize,
    /// Its torque at the peak, signed, N m (N).
    pub peak: f64,
    /// Its rating, N m (N).
    pub rated: f64,
    /// `|peak| / rated`.
    pub share: f64,
    /// When the peak happened.
    pub at: When,
    /// The spike episode the peak falls inside, if any.
    pub in_spike: Option<InSpike>,
    /// The joint's largest `|tau - tau_inertial|` over the run, N m (N): its peak without
    /// inertial torques.
    pub peak_without_inertia: f64,
}

impl LimitingJoint {
    /// Whether a spike sets the peak: it falls inside a spike episode and is above anything
    /// gravity and contact alone give the joint along the drawing.
    pub fn set_by_spike(&self) -> bool {
        self.in_spike.is_some() && self.peak.abs() > self.peak_without_inertia
    }
}

/// The joint with the largest peak speed as a share of its speed limit. Joint speeds scale
/// with the timing: the same path timed `k = 1 / share` times faster (speeds times `k`,
/// accelerations times `k^2`, durations over `k`, as many samples) visits the same joint
/// positions with every joint speed `k` times larger, which brings this joint to its limit
/// and keeps the others within theirs (exactly for the open-loop solvers).
///
/// The verdict's `limiting_acceleration` is one too, of accelerations against acceleration
/// limits (rad/s^2, m/s^2): those scale with `k^2`, so the same path timed
/// `sqrt(1 / share)` times faster brings that joint to its limit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LimitingSpeed {
    /// 1-based joint.
    pub joint: usize,
    /// Its speed at the peak, signed, rad/s (m/s).
    pub peak: f64,
    /// Its speed limit, rad/s (m/s).
    pub limit: f64,
    /// `|peak| / limit`.
    pub share: f64,
    /// When the peak happened.
    pub at: When,
}

/// The largest pressing force within every rating.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Headroom {
    /// The force, N: `None` when even 0 N breaks a rating and no force mends it,
    /// `Some(inf)` when the force never binds.
    pub force: Option<f64>,
    /// 1-based joint that binds.
    pub joint: usize,
    /// The sample where it binds.
    pub at: Option<When>,
}

/// One item of a verdict: what it is about (`limiting joint`, `first rated torque`, `force
/// headroom`, ...) and what was found, in words. `Display` gives the terminal's line,
/// `topic: text`, or the text alone where it is a sentence of its own.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct VerdictDetail {
    /// What the item is about.
    pub topic: String,
    /// What was found.
    pub text: String,
    /// Whether the line reads `topic: text` (else the text alone).
    #[serde(skip)]
    pub labelled: bool,
}

impl std::fmt::Display for VerdictDetail {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if self.labelled {
            write!(f, "{}: {}", self.topic, self.text)
        } else {
            f.write_str(&self.text)
        }
    }
}

/// What a person needs to act on a run.
#[derive(Debug, Clone, PartialEq)]
pub struct Verdict {
    /// No limit broken: no joint limit, speed, rating, tracking, reach or wall crossing.
    pub feasible: bool,
    /// The joint closest to (or furthest past) its rating; `None` without ratings.
    pub limiting_joint: Option<LimitingJoint>,
    /// The joint closest to (or furthest past) its speed limit; `None` without limits or
    /// when no joint moved.
    pub limiting_speed: Option<LimitingSpeed>,
    /// The joint closest to (or furthest past) its acceleration limit; `None` without
    /// acceleration limits or when no joint accelerated.
    pub limiting_acceleration: Option<LimitingSpeed>,
    /// The earliest violation of each kind that occurred, in [`ViolationKind::ALL`]'s order.
    pub first_violations: Vec<Violation>,
    /// For each of `first_violations`, the spike episode it falls inside, if any.
    pub first_violations_in_spike: Vec<Option<InSpike>>,
    /// The largest pressing force within every rating; `None` without ratings or at 0 N.
    pub headroom: Option<Headroom>,
    /// The closest approach of any link (the pen's excepted) to the wall.
    pub link_clearance: Option<LinkClearance>,
}

impl LimitingSpeed {
    /// The verdict's line: the joint, its share of its `what` limit, when, and how much
    /// faster (or slower) the same path may be timed, `timing` being the share's factor in
    /// timing terms (the share for speeds, its square root for accelerations). Rounded so
    /// that the printed factor holds: down for "up to", up for "at least".
    fn detail(&self, what: &str, timing: f64) -> String {
        let faster = if self.share > 1.0 {
            format!(
                "; the path needs timing at least {:.2}x slower to stay within it",
                (timing * 100.0).ceil() / 100.0
            )
        } else {
            // A limiting rate has a share above zero.
            format!(
                "; the same path timed up to {:.2}x faster stays within it",
                (100.0 / timing).floor() / 100.0
            )
        };
        format!(
            "joint {} at {:.1}% of its {what} limit ({:.4} of {:.4}) at t = {:.3} s, segment {}, stroke {}{faster}",
            self.joint,
            self.share * 100.0,
            self.peak,
            self.limit,
            self.at.time,
            self.at.segment,
            self.at.stroke
        )
    }
}

/// The joint whose peak (speed or acceleration) is the largest share of its limit, the
/// earlier on ties; `None` without limits or when no joint moved (a summary with no sample).
fn limiting_rate(peaks: &[Peak], limits: &[Option<f64>]) -> Option<LimitingSpeed> {
    peaks
        .iter()
        .zip(limits)
        .enumerate()
        .filter_map(|(i, (peak, limit))| {
            limit.map(|limit| LimitingSpeed {
                joint: i + 1,
                peak: peak.value,
                limit,
                share: peak.value.abs() / limit,
                at: peak.at,
            })
        })
        .fold(None, |best, j| largest_share(best, j, |j| j.share))
        .filter(|j| j.share > 0.0)
}

/// The fold step that keeps the joint of the largest share, the earlier on ties.
fn largest_share<T>(best: Option<T>, next: T, share: fn(&T) -> f64) -> Option<T> {
    match best {
        Some(b) if share(&b) >= share(&next) => Some(b),
        _ => Some(next),
    }
}

impl Verdict {
    /// The verdict of a finished run.
    pub fn of(summary: &Summary) -> Verdict {
        let limiting_joint = summary
            .torque_peaks
            .iter()
            .zip(&summary.rated)
            .enumerate()
            .filter_map(|(i, (peak, rated))| {
                rated.map(|rated| LimitingJoint {
                    joint: i + 1,
                    peak: peak.value,
                    rated,
                    share: peak.value.abs() / rated,
                    at: peak.at,
                    in_spike: None,
                    peak_without_inertia: summary.peaks_without_inertia.get(i).copied().unwrap_or(0.0),
                })
            })
            .fold(None, |best, j| largest_share(best, j, |j| j.share))
            .map(|j| LimitingJoint {
                in_spike: InSpike::containing(summary, j.at.time),
                ..j
            });
        let limiting_speed = limiting_rate(&summary.speed_peaks, &summary.speed_limits);
        let limiting_acceleration = limiting_rate(&summary.acceleration_peaks, &summary.acceleration_limits);
        let first_violations: Vec<Violation> = ViolationKind::ALL
            .iter()
            .filter_map(|&kind| {
                summary
                    .violations
                    .iter()
                    .filter(|v| v.kind == kind)
                    .min_by(|a, b| a.time.total_cmp(&b.time))
                    .cloned()
            })
            .collect();
        let first_violations_in_spike = first_violations
            .iter()
            .map(|v| InSpike::containing(summary, v.time))
            .collect();
        let headroom = summary
            .force_headroom()
            .map(|(force, joint, at)| Headroom { force, joint, at });
        Verdict {
            feasible: summary.violations.is_empty(),
            limiting_joint,
            limiting_speed,
            limiting_acceleration,
            first_violations,
            first_violations_in_spike,
            headroom,
            link_clearance: summary.link_clearance,
        }
    }

    /// The headline: `FEASIBLE: ...` or `NOT FEASIBLE: n limit(s) broken`.
    pub fn headline(&self, summary: &Summary) -> String {
        if self.feasible {
            // Acceleration is named when some joint has an acceleration limit to break.
            let acceleration = if summary.acceleration_limits.iter().any(Option::is_some) {
                "acceleration, "
            } else {
                ""
            };
            format!(
                "FEASIBLE: no joint limit, speed, {acceleration}rating, tracking, reach or wall limit broken"
            )
        } else {
            format!("NOT FEASIBLE: {} limit(s) broken", summary.violations.len())
        }
    }

    /// What the verdict found, one [`VerdictDetail`] an item, in the order the terminal
    /// prints them: the limiting joint, the limiting speed and acceleration, the first violation of each kind, the force headroom,
    /// the pressing each joint needs, the closest link to the wall.
    pub fn details(&self, summary: &Summary) -> Vec<VerdictDetail> {
        let mut details = Vec::new();
        let mut push = |topic: String, text: String| {
            details.push(VerdictDetail {
                topic,
                text,
                labelled: true,
            })
        };
        if let Some(j) = &self.limiting_joint {
            let mut text = format!(
                "{} at {:.1}% of its rating ({:.4} of {:.1}) at t = {:.3} s, segment {}, stroke {}",
                j.joint,
                j.share * 100.0,
                j.peak,
                j.rated,
                j.at.time,
                j.at.segment,
                j.at.stroke
            );
            if let Some(spike) = &j.in_spike {
                let verdict = if j.set_by_spike() {
                    format!(
                        ": the peak is set by the spike, not the drawing (without inertial torques the joint peaks at {:.4})",
                        j.peak_without_inertia
                    )
                } else {
                    format!(
                        "; without inertial torques the joint peaks at least as high ({:.4}), so the drawing sets the peak, not the spike",
                        j.peak_without_inertia
                    )
                };
                text.push_str(&format!(", {}{verdict}", spike.clause()));
            }
            push("limiting joint".to_string(), text);
        }
        if let Some(j) = &self.limiting_speed {
            push("limiting speed".to_string(), j.detail("speed", j.share));
        }
        if let Some(j) = &self.limiting_acceleration {
            // Accelerations scale with the square of the timing's speed-up.
            push(
                "limiting acceleration".to_string(),
                j.detail("acceleration", j.share.sqrt()),
            );
        }
        for (k, v) in self.first_violations.iter().enumerate() {
            let who = match v.kind {
                ViolationKind::WallCrossing => format!("link {}", v.joint),
                _ if v.joint == 0 => "pen".to_string(),
                _ => format!("joint {}", v.joint),
            };
            let mut text = format!(
                "{} at t = {:.3} s, segment {}, stroke {} ({:.6} vs limit {:.6})",
                who, v.time, v.segment, v.stroke, v.value, v.limit
            );
            if let Some(spike) = self.first_violations_in_spike.get(k).and_then(Option::as_ref) {
                text.push_str(&format!(", {}", spike.clause()));
            }
            push(format!("first {}", v.kind.label()), text);
        }
        let headroom = match &self.headroom {
            Some(Headroom {
                force: Some(f),
                joint,
                at,
            }) if f.is_finite() => Some(format!(
                "up to {:.3} N pressing (now {:.3} N); joint {} binds{}",
                millinewtons_down(*f),
                summary.force,
                joint,
                at.map_or(String::new(), |a| format!(" at t = {:.3} s", a.time))
            )),
            Some(Headroom { force: Some(_), .. }) => {
                Some("unbounded (the pressing force loads no rated joint)".to_string())
            }
            Some(Headroom {
                force: None, joint, ..
            }) => Some(format!(
                "none: joint {joint} breaks its rating at every pressing force"
            )),
            None if summary.force <= 0.0 && summary.rated.iter().any(Option::is_some) => Some(
                "not computed: the run presses with 0 N, which leaves the contact torque's direction unknown"
                    .to_string(),
            ),
            None => None,
        };
        if let Some(text) = headroom {
            push("force headroom".to_string(), text);
        }
        for (i, interval) in summary.headroom.iter().enumerate() {
            if let Some(h) = interval.filter(|h| h.lowest > 0.0 && h.largest_force().is_some()) {
                details.push(VerdictDetail {
                    topic: "pressing needed".to_string(),
                    text: format!(
                        "joint {} needs at least {:.3} N of pressing to stay within its rating",
                        i + 1,
                        millinewtons_up(h.lowest)
                    ),
                    labelled: false,
                });
            }
        }
        if let Some(c) = &self.link_clearance {
            details.push(VerdictDetail {
                topic: "closest link to the wall".to_string(),
                text: format!(
                    "link {} at {:.1} mm{} (t = {:.3} s)",
                    c.link,
                    c.distance * 1e3,
                    if c.distance < 0.0 {
                        ", THROUGH the wall"
                    } else {
                        ""
                    },
                    c.at.time
                ),
                labelled: true,
            });
        }
        details
    }

    /// The verdict in a few plain lines: `verdict: ` and the [headline](Verdict::headline),
    /// then each [detail](Verdict::details) indented.
    pub fn lines(&self, summary: &Summary) -> Vec<String> {
        verdict_lines(&self.headline(summary), &self.details(summary))
    }
}

/// The lines of a verdict with `headline` and `details` (see [`Verdict::lines`]).
pub fn verdict_lines(headline: &str, details: &[VerdictDetail]) -> Vec<String> {
    std::iter::once(format!("verdict: {headline}"))
        .chain(details.iter().map(|d| format!("  {d}")))
        .collect()
}

/// `force` rounded down to a whole millinewton, N: "up to" the printed force holds, printed
/// to three decimals (rounding to nearest could print a force just past the headroom).
fn millinewtons_down(force: f64) -> f64 {
    (force * 1e3).floor() / 1e3
}

/// `force` rounded up to a whole millinewton, N: "at least" the printed force holds.
fn millinewtons_up(force: f64) -> f64 {
    (force * 1e3).ceil() / 1e3
}
