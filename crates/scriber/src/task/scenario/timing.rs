//! The `[timing]` section: per-segment durations and samples, or a speed profile.

use super::check::*;
use super::file::*;
use crate::error::{Error, Result};
use crate::limits;
use crate::task::drawing::Path;
use crate::task::timing::{Schedule, Timing, TravelTiming};

pub(super) fn timing(t: &TimingFile, path: &Path) -> Result<Schedule> {
    let per_segment = t.segment_duration.is_some()
        || t.durations.is_some()
        || t.samples_per_segment.is_some()
        || t.samples.is_some();
    let by_speed = t.speed.is_some() || t.acceleration.is_some() || t.rate.is_some();
    if per_segment && by_speed {
        return Err(invalid(
            "timing",
            "give either per-segment durations and samples, or speed, acceleration and rate, not both",
        ));
    }
    if t.segment_duration.is_some() && t.durations.is_some() {
        return Err(invalid("timing", "give segment_duration or durations, not both"));
    }
    if t.samples_per_segment.is_some() && t.samples.is_some() {
        return Err(invalid("timing", "give samples_per_segment or samples, not both"));
    }
    if let Some(duration) = t.segment_duration {
        in_range(
            "timing.segment_duration",
            duration,
            f64::MIN_POSITIVE,
            limits::MAX_DURATION_S,
            " s (one day)",
        )?;
    }
    if let Some(samples) = t.samples_per_segment {
        if samples == 0 || samples as u64 > limits::MAX_TOTAL_SAMPLES {
            return Err(invalid(
                "timing.samples_per_segment",
                format!(
                    "must be from 1 to the limit of {} samples of a run, got {samples}",
                    limits::MAX_TOTAL_SAMPLES
                ),
            ));
        }
    }
    for (field, value) in [
        ("timing.acceleration", t.acceleration),
        ("timing.travel_acceleration", t.travel_acceleration),
    ] {
        if let Some(value) = value {
            positive_at_most(field, value, limits::MAX_ACCELERATION_M_S2, " m/s^2")?;
        }
    }
    if by_speed && t.travel_rate.is_some() {
        return Err(invalid(
            "timing.travel_rate",
            "applies to per-segment timing only: with speed timing, pen-up moves are sampled at `rate`",
        ));
    }
    if !by_speed && t.travel_acceleration.is_some() {
        return Err(invalid(
            "timing.travel_acceleration",
            "applies to speed timing only (with speed, acceleration and rate)",
        ));
    }
    let timing = if by_speed {
        Timing::Speed {
            speed: t
                .speed
                .ok_or_else(|| invalid("timing.speed", "is needed with acceleration and rate"))?,
            acceleration: t.acceleration.unwrap_or(f64::INFINITY).min(1e12),
            rate: t.rate.unwrap_or(100.0),
        }
    } else {
        Timing::PerSegment {
            durations: t
                .durations
                .clone()
                .unwrap_or_else(|| vec![t.segment_duration.unwrap_or(40.0)]),
            samples: t
                .samples
                .clone()
                .unwrap_or_else(|| vec![t.samples_per_segment.unwrap_or(1000)]),
        }
    };
    let travel = TravelTiming {
        speed: t.travel_speed,
        acceleration: t.travel_acceleration,
        rate: t.travel_rate,
    };
    // The timing names its lists; the file may have given one value for every segment.
    timing.schedule_with_travel(path, &travel).map_err(|e| {
        match e {
            Error::InvalidScenario { field, problem } => {
                let field = match field.as_str() {
                    "durations" if t.durations.is_none() => "segment_duration".to_string(),
                    "samples" if t.samples.is_none() => "samples_per_segment".to_string(),
                    _ => field,
                };
                Error::InvalidScenario { field, problem }
            }
            other => other,
        }
        .within("timing")
    })
}
