//! What a run warns the user about, as typed values: the terminal, `summary.json` and the
//! report print them with [`std::fmt::Display`] and tools read their fields.

use std::fmt;

use serde::Serialize;

use super::violation::Violation;

/// One warning of a run. `Display` gives the sentence printed after `warning:`.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Warning {
    /// The Jacobian's smallest singular value fell below the solver's threshold.
    Singular {
        /// Smallest singular value met.
        sigma_min: f64,
        /// The solver's `singular_threshold`.
        threshold: f64,
        /// Smallest rank of the Jacobian met.
        rank: usize,
        /// The full rank it could have (`min(dof, 6)`).
        full_rank: usize,
        /// Samples below the threshold.
        samples: usize,
        /// All samples of the run.
        total_samples: usize,
        /// Time of the smallest singular value, s.
        #[serde(rename = "first_time_s")]
        first_time: f64,
    },
    /// Full dynamics with a constant speed per segment: the speed jumps at segment ends.
    AccelerationSpike,
    /// A limit was broken (the same value as in [`crate::task::summary::Summary::violations`]).
    Violation(Violation),
    /// A closed drawing whose drawn shape does not close.
    OpenShape {
        /// Gap between the pen's end and start, m.
        #[serde(rename = "gap_m")]
        gap: f64,
    },
    /// An episode of joint speed or acceleration far above the run's typical level (see
    /// [`crate::task::spike`]).
    Spike {
        /// Speed or acceleration.
        quantity: SpikeQuantity,
        /// 1-based joint of the peak.
        joint: usize,
        /// First spiking sample, s.
        #[serde(rename = "start_time_s")]
        start_time: f64,
        /// Last spiking sample, s.
        #[serde(rename = "end_time_s")]
        end_time: f64,
        /// Time of the peak, s.
        #[serde(rename = "peak_time_s")]
        peak_time: f64,
        /// The peak value (signed), in `unit`.
        peak: f64,
        /// The typical level it stands out from (largest over the joints, median over the
        /// samples before), in `unit`.
        typical: f64,
        /// `rad/s`, `m/s`, `rad/s^2` or `m/s^2`.
        unit: &'static str,
        /// What was found at the episode (empty: no cause identified).
        causes: Vec<SpikeCause>,
    },
    /// More spike episodes than are listed one by one.
    MoreSpikes {
        /// Episodes not listed.
        episodes: usize,
    },
}

/// What a [`Warning::Spike`] is about.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum SpikeQuantity {
    /// Joint speed `|qd|`.
    Speed,
    /// Joint acceleration `|qdd|` (full dynamics).
    Acceleration,
}

/// Which kind of singularity the Jacobian's least singular direction points to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Singularity {
    /// Mostly a rotation is lost: aligned wrist axes.
    Wrist,
    /// A translation along the line from the shoulder to the pen: the arm stretched out, the
    /// workspace edge.
    Elbow,
    /// Another translation: the wrist over the shoulder.
    Shoulder,
}

impl Singularity {
    fn describe(self) -> &'static str {
        match self {
            Singularity::Wrist => "wrist (aligned wrist axes)",
            Singularity::Elbow => "elbow stretched out (workspace edge)",
            Singularity::Shoulder => "shoulder",
        }
    }
}

/// One cause found at a spike episode.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "cause", rename_all = "snake_case")]
pub enum SpikeCause {
    /// The Jacobian nearly loses rank.
    NearSingular {
        /// Smallest singular value in the episode.
        sigma_min: f64,
        /// Its typical value before the episode.
        typical_sigma_min: f64,
        /// The kind of singularity.
        singularity: Singularity,
        /// 1-based joints of the motion along the lost direction.
        joints: Vec<usize>,
    },
    /// A joint is beyond its position limit (positions are not clamped).
    JointLimit {
        /// 1-based joint.
        joint: usize,
        /// When it was first found beyond, s.
        #[serde(rename = "time_s")]
        time: f64,
    },
    /// The timing's velocity jumps at a segment end.
    SegmentBoundary {
        /// The segment end, s.
        #[serde(rename = "time_s")]
        time: f64,
    },
    /// The pen lifts off or touches down.
    PenTransition {
        /// The transition, s.
        #[serde(rename = "time_s")]
        time: f64,
    },
}

impl fmt::Display for SpikeCause {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SpikeCause::NearSingular {
                sigma_min,
                typical_sigma_min,
                singularity,
                joints,
            } => {
                let joints: Vec<String> = joints.iter().map(ToString::to_string).collect();
                write!(
                    f,
                    "near-singular Jacobian, {} (smallest singular value {sigma_min:.3e}, typically {typical_sigma_min:.3e}; joints {})",
                    singularity.describe(),
                    joints.join(", ")
                )
            }
            SpikeCause::JointLimit { joint, time } => {
                write!(
                    f,
                    "joint {joint} beyond its position limit (from t = {time:.3} s)"
                )
            }
            SpikeCause::SegmentBoundary { time } => {
                write!(
                    f,
                    "the path's velocity jumps at the segment end at t = {time:.3} s"
                )
            }
            SpikeCause::PenTransition { time } => {
                write!(f, "the pen lifts or lands at t = {time:.3} s")
            }
        }
    }
}

impl fmt::Display for Warning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Warning::Singular {
                sigma_min,
                threshold,
                rank,
                full_rank,
                samples,
                total_samples,
                first_time,
            } => write!(
                f,
                "the Jacobian is singular or nearly so (smallest singular value {sigma_min:.3e} < {threshold:.1e}, \
                 rank {rank} of {full_rank}) at {samples} of {total_samples} samples, first minimum at t = {first_time:.3} s: the arm cannot move the pen \
                 in some direction there. The task never asks for that motion, and the joint rates are the minimum-norm \
                 solution, but how the motion is shared between aligned joint axes is then a choice of that \
                 rule, not of the task, and so are the torques of those joints."
            ),
            Warning::AccelerationSpike => f.write_str(
                "full dynamics with constant speed per segment: the speed jumps at segment ends, so the \
                 joint accelerations (and the inertial torques) spike over one step there. Use `speed` \
                 timing with an acceleration limit for physical accelerations.",
            ),
            Warning::Violation(v) => f.write_str(&v.describe()),
            Warning::Spike {
                quantity,
                joint,
                start_time,
                end_time,
                peak_time,
                peak,
                typical,
                unit,
                causes,
            } => {
                let what = match quantity {
                    SpikeQuantity::Speed => "speed",
                    SpikeQuantity::Acceleration => "acceleration",
                };
                write!(
                    f,
                    "joint {what} spike from t = {start_time:.3} s to {end_time:.3} s: joint {joint} reaches \
                     {peak:.4} {unit} at t = {peak_time:.3} s, typically {typical:.3e} {unit}; cause: "
                )?;
                if causes.is_empty() {
                    f.write_str("not identified")?;
                }
                for (k, cause) in causes.iter().enumerate() {
                    if k > 0 {
                        f.write_str("; ")?;
                    }
                    write!(f, "{cause}")?;
                }
                if *quantity == SpikeQuantity::Acceleration {
                    f.write_str(". The inertial torques there follow the spike")?;
                }
                Ok(())
            }
            Warning::MoreSpikes { episodes } => write!(
                f,
                "{episodes} more joint speed or acceleration spike episode(s), not listed"
            ),
            Warning::OpenShape { gap } => write!(
                f,
                "the drawn shape does not close: the pen ends {:.3} mm from where it started",
                gap * 1e3
            ),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_open_shape_reads_in_millimetres_and_serialises_its_gap_in_metres() {
        let w = Warning::OpenShape { gap: 0.0012345 };
        assert_eq!(
            w.to_string(),
            "the drawn shape does not close: the pen ends 1.234 mm from where it started"
        );
        let json = serde_json::to_value(&w).unwrap();
        assert_eq!(json["kind"], "open_shape");
        assert_eq!(json["gap_m"], 0.0012345);
    }

    #[test]
    fn a_violation_kind_serialises_as_its_summary_key() {
        for kind in super::super::violation::ViolationKind::ALL {
            assert_eq!(serde_json::to_value(kind).unwrap(), kind.key());
        }
    }
}
