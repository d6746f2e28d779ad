//! What a run warns the user about, as typed values: the terminal, `summary.json` and the
//! report print them with [`std::fmt::Display`] and tools read their fields.

use std::fmt;

use serde::Serialize;

use crate::task::summary::Violation;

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
        for kind in crate::task::summary::ViolationKind::ALL {
            assert_eq!(serde_json::to_value(kind).unwrap(), kind.key());
        }
    }
}
