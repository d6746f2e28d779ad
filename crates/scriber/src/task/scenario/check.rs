//! The checks every section's reader shares: a key's value in range, joint values in
//! degrees, and the error that names the key.

use crate::error::{Error, Result};
use crate::limits;
use crate::model::{JointKind, Model};

pub(super) fn invalid(field: &str, problem: impl Into<String>) -> Error {
    Error::InvalidScenario {
        field: field.to_string(),
        problem: problem.into(),
    }
}

/// `value` if finite and within `[low, high]`, else an error naming `field` and the range.
pub(super) fn in_range(field: &str, value: f64, low: f64, high: f64, unit: &str) -> Result<f64> {
    if low == f64::MIN_POSITIVE {
        // "> 0" reads better than the smallest positive number.
        return positive_at_most(field, value, high, unit);
    }
    limits::check_range(value, low, high, unit).map_err(|problem| invalid(field, problem))
}

/// `value` if finite, > 0 and at most `high`, else an error naming `field` and the bound.
pub(super) fn positive_at_most(field: &str, value: f64, high: f64, unit: &str) -> Result<f64> {
    limits::check_positive(value, high, unit).map_err(|problem| invalid(field, problem))
}

pub(super) fn degrees_to_joints(model: &Model, field: &str, values: &[f64]) -> Result<Vec<f64>> {
    model.check_dimension(field, values)?;
    Ok(values
        .iter()
        .zip(model.joints())
        .map(|(v, joint)| {
            if joint.kind == JointKind::Revolute {
                v.to_radians()
            } else {
                *v
            }
        })
        .collect())
}

/// The value named `given` among `choices` (each with the name files write), `default` when the
/// key is not set; the error lists the names: `expected "a", "b" or "c", got "x"`.
pub(super) fn choice<T: Copy>(
    field: &str,
    given: Option<&str>,
    default: T,
    choices: &[(T, &'static str)],
) -> Result<T> {
    let Some(given) = given else {
        return Ok(default);
    };
    if let Some((value, _)) = choices.iter().find(|(_, name)| *name == given) {
        return Ok(*value);
    }
    let quoted: Vec<String> = choices.iter().map(|(_, name)| format!("\"{name}\"")).collect();
    let expected = match quoted.split_last() {
        Some((last, [])) => last.clone(),
        Some((last, rest)) => format!("{} or {last}", rest.join(", ")),
        None => String::new(),
    };
    Err(invalid(
        field,
        format!("expected {expected}, got \"{}\"", limits::echo(given)),
    ))
}
