//! The `[timing]` section: per-segment durations and samples, or a speed profile, which
//! may run through the corners of small turn (`corners = "blend"`); and the fastest timing
//! within the limits (`fastest = true`), found along the joint path of that timing.

use super::check::*;
use super::file::*;
use crate::error::{Error, Result};
use crate::limits;
use crate::task::drawing::blend::{blend_corners, CornerBlend};
use crate::task::drawing::Path;
use crate::task::fastest::FastestSettings;
use crate::task::timing::{Schedule, Timing, TravelTiming};

/// How the pen takes corners (`timing.corners`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Corners {
    /// Every segment starts and ends at rest (the default: old files keep their timing).
    Stop,
    /// Corners of small turn blended, the speed profile through them.
    Blend,
}

/// The corner blend `t` asks for, checked: `None` for `corners = "stop"` (or none given).
fn corner_blend(t: &TimingFile) -> Result<Option<CornerBlend>> {
    let corners = choice(
        "timing.corners",
        t.corners.as_deref(),
        Corners::Stop,
        &[(Corners::Stop, "stop"), (Corners::Blend, "blend")],
    )?;
    if corners == Corners::Stop {
        for (field, given) in [
            ("timing.corner_tolerance", t.corner_tolerance.is_some()),
            ("timing.corner_max_turn_deg", t.corner_max_turn_deg.is_some()),
        ] {
            if given {
                return Err(invalid(field, "applies to corners = \"blend\" only"));
            }
        }
        return Ok(None);
    }
    if t.speed.is_none() {
        return Err(invalid(
            "timing.corners",
            "\"blend\" needs speed timing (speed, acceleration, rate): per-segment durations time each segment on its own",
        ));
    }
    let mut blend = CornerBlend::default();
    if let Some(tolerance) = t.corner_tolerance {
        blend.tolerance = positive_at_most(
            "timing.corner_tolerance",
            tolerance,
            limits::MAX_CORNER_TOLERANCE_M,
            " m",
        )?;
    }
    if let Some(turn) = t.corner_max_turn_deg {
        blend.max_turn = positive_at_most("timing.corner_max_turn_deg", turn, 179.0, " deg")?.to_radians();
    }
    Ok(Some(blend))
}

/// The path as the timing traces it: with `corners = "blend"`, its corners of small turn
/// blended ([`blend_corners`]).
pub(super) fn traced_path(t: &TimingFile, path: Path) -> Result<Path> {
    Ok(match corner_blend(t)? {
        Some(blend) => blend_corners(&path, &blend),
        None => path,
    })
}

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
        let speed = t
            .speed
            .ok_or_else(|| invalid("timing.speed", "is needed with acceleration and rate"))?;
        let acceleration = t.acceleration.unwrap_or(f64::INFINITY).min(1e12);
        let rate = t.rate.unwrap_or(100.0);
        if corner_blend(t)?.is_some() {
            Timing::Blended {
                speed,
                acceleration,
                rate,
            }
        } else {
            Timing::Speed {
                speed,
                acceleration,
                rate,
            }
        }
    } else {
        corner_blend(t)?;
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

/// The fastest timing `t` asks for, checked: `None` without `fastest = true`.
pub(super) fn fastest(t: &TimingFile) -> Result<Option<FastestSettings>> {
    if t.fastest != Some(true) {
        for (field, given) in [
            ("timing.safety", t.safety.is_some()),
            ("timing.max_pen_speed", t.max_pen_speed.is_some()),
            ("timing.max_pen_acceleration", t.max_pen_acceleration.is_some()),
        ] {
            if given {
                return Err(invalid(field, "applies to fastest = true only"));
            }
        }
        return Ok(None);
    }
    let mut settings = FastestSettings::default();
    if let Some(safety) = t.safety {
        settings.safety = positive_at_most("timing.safety", safety, 1.0, "")?;
    }
    if let Some(speed) = t.max_pen_speed {
        settings.max_pen_speed = Some(positive_at_most(
            "timing.max_pen_speed",
            speed,
            limits::MAX_SPEED_M_S,
            " m/s",
        )?);
    }
    if let Some(acceleration) = t.max_pen_acceleration {
        settings.max_pen_acceleration = Some(positive_at_most(
            "timing.max_pen_acceleration",
            acceleration,
            limits::MAX_ACCELERATION_M_S2,
            " m/s^2",
        )?);
    }
    // Speed timing samples the fastest at its rate; per segment, each segment keeps its
    // step count.
    let by_speed = t.speed.is_some() || t.acceleration.is_some() || t.rate.is_some();
    settings.rate = by_speed.then(|| t.rate.unwrap_or(100.0));
    Ok(Some(settings))
}
