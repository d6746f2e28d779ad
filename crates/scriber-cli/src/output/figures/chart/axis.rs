//! Axes: the bounds of the data, axis ranges (with margins, or with equal scales on both
//! axes), tick positions at round numbers, and how tick labels and other numbers are written.

use plotters::coord::ranged1d::{DefaultFormatting, KeyPointHint, Ranged};

/// Minimum and maximum of the values, `None` when there are none.
pub fn bounds(values: impl IntoIterator<Item = f64>) -> Option<(f64, f64)> {
    values.into_iter().fold(None, |acc, v| match acc {
        None => Some((v, v)),
        Some((lo, hi)) => Some((lo.min(v), hi.max(v))),
    })
}

/// Tick positions for an axis.
pub struct Ticks {
    pub major: Vec<f64>,
    pub minor: Vec<f64>,
    pub format: TickFormat,
}

/// How tick labels are written.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum TickFormat {
    /// Fixed point with this many decimals.
    Fixed(usize),
    /// Scientific, with this many decimals in the mantissa (for very small or
    /// very large numbers).
    Sci(usize),
}

impl TickFormat {
    pub fn label(self, v: f64) -> String {
        match self {
            TickFormat::Fixed(d) => fmt_fixed(v, d),
            TickFormat::Sci(_) if v == 0.0 => "0".to_string(),
            TickFormat::Sci(d) => format!("{v:.d$e}"),
        }
    }
}

/// A linear f64 axis from `lo` to `hi` with tick positions of our choosing
/// (plotters' own choice of ticks cannot be combined with fixed decimals).
#[derive(Clone)]
pub struct Axis {
    lo: f64,
    hi: f64,
    major: Vec<f64>,
    minor: Vec<f64>,
}

impl Axis {
    pub fn new(lo: f64, hi: f64, ticks: &Ticks) -> Self {
        Axis {
            lo,
            hi,
            major: ticks.major.clone(),
            minor: ticks.minor.clone(),
        }
    }
}

impl Ranged for Axis {
    type FormatOption = DefaultFormatting;
    type ValueType = f64;

    fn map(&self, value: &f64, limit: (i32, i32)) -> i32 {
        let f = (value - self.lo) / (self.hi - self.lo);
        let px = f64::from(limit.0) + f * f64::from(limit.1 - limit.0);
        // `as` saturates, so far-off values cannot overflow.
        px.round() as i32
    }

    fn key_points<H: KeyPointHint>(&self, hint: H) -> Vec<f64> {
        if hint.weight().allow_light_points() {
            self.minor.clone()
        } else {
            self.major.clone()
        }
    }

    fn range(&self) -> std::ops::Range<f64> {
        self.lo..self.hi
    }
}

/// Round ("nice") tick positions, about `target` of them, with a step of 1, 2
/// or 5 times a power of ten.
pub fn nice_ticks(lo: f64, hi: f64, target: usize) -> Ticks {
    let span = hi - lo;
    if !(span > 0.0 && span.is_finite()) {
        return Ticks {
            major: Vec::new(),
            minor: Vec::new(),
            format: TickFormat::Fixed(0),
        };
    }
    let raw = span / target.max(1) as f64;
    let mag = 10f64.powf(raw.log10().floor());
    // The candidate nearest to the raw step, on a log scale.
    let (mantissa, step) = [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|m| (*m, m * mag))
        .min_by(|a, b| {
            let da = (a.1 / raw).ln().abs();
            let db = (b.1 / raw).ln().abs();
            da.total_cmp(&db)
        })
        .unwrap_or((1.0, mag));
    let mantissa = if mantissa == 10.0 { 1.0 } else { mantissa };
    let minor_step = step / if mantissa == 2.0 { 4.0 } else { 5.0 };
    let step_exp = (step.log10() + 1e-9).floor();
    let max_abs = lo.abs().max(hi.abs());
    let format = if step < 1e-4 || max_abs >= 1e6 {
        let digits = (max_abs.log10().floor() - step_exp).clamp(0.0, 6.0);
        TickFormat::Sci(digits as usize)
    } else {
        TickFormat::Fixed((-step_exp).max(0.0) as usize)
    };
    let multiples = |step: f64| -> Vec<f64> {
        let first = (lo / step - 1e-9).ceil();
        let last = (hi / step + 1e-9).floor();
        if !(first.is_finite() && last.is_finite()) || last < first || last - first > 1000.0 {
            return Vec::new();
        }
        (first as i64..=last as i64).map(|k| k as f64 * step).collect()
    };
    Ticks {
        major: multiples(step),
        minor: multiples(minor_step),
        format,
    }
}

/// Formats a number with a fixed number of decimals, without a "-0".
pub fn fmt_fixed(v: f64, decimals: usize) -> String {
    let s = format!("{v:.decimals$}");
    if s.starts_with('-') && s[1..].chars().all(|c| c == '0' || c == '.') {
        s[1..].to_string()
    } else {
        s
    }
}

/// Formats a number with up to four significant digits, trailing zeros
/// removed ("56", "0.25", "1234").
pub fn fmt_short(v: f64) -> String {
    if v == 0.0 {
        return "0".to_string();
    }
    if !v.is_finite() {
        return format!("{v}");
    }
    let digits = (3 - v.abs().log10().floor() as i64).clamp(0, 12) as usize;
    let s = format!("{v:.digits$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

/// The data range with margins; a sensible range around a constant.
pub fn padded_range(lo: f64, hi: f64) -> (f64, f64) {
    let span = hi - lo;
    if span <= 1e-12 * lo.abs().max(hi.abs()).max(1e-300) || span == 0.0 {
        let half = if lo == 0.0 { 1.0 } else { 0.1 * lo.abs() };
        return (lo - half, hi + half);
    }
    let m = 0.08 * span;
    (lo - m, hi + m)
}

/// Ranges with margins and equal scales for a plotting area of `px` pixels.
pub fn equal_ranges(bounds: (f64, f64, f64, f64), px: (u32, u32)) -> ((f64, f64), (f64, f64)) {
    let (x0, x1, y0, y1) = bounds;
    // Halves first: the sum of two huge coordinates would overflow.
    let (cx, cy) = (x0 / 2.0 + x1 / 2.0, y0 / 2.0 + y1 / 2.0);
    let largest = f64::MAX / 8.0;
    let (mut w, mut h) = (((x1 - x0) * 1.16).min(largest), ((y1 - y0) * 1.16).min(largest));
    // The smallest span shown: 1 nm, or what f64 still resolves into pixels this far from the
    // origin. A subnormal span would make the pixel scale infinite and the dashes endless.
    let smallest = (1e-6f64).max(cx.abs().max(cy.abs()) * 1e-12).min(largest);
    if w <= 0.0 && h <= 0.0 {
        (w, h) = (10f64.max(smallest), 10f64.max(smallest));
    } else if w.max(h) < smallest {
        (w, h) = (smallest, smallest);
    }
    let (pw, ph) = (f64::from(px.0.max(1)), f64::from(px.1.max(1)));
    // mm per pixel: the larger requirement wins, the other axis is padded.
    let scale = (w / pw).max(h / ph);
    let (w, h) = (scale * pw, scale * ph);
    ((cx - w / 2.0, cx + w / 2.0), (cy - h / 2.0, cy + h / 2.0))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_and_formatting() {
        let t = nice_ticks(0.0, 200.0, 10);
        assert_eq!(t.major.first(), Some(&0.0));
        assert_eq!(t.major.last(), Some(&200.0));
        assert_eq!(t.format, TickFormat::Fixed(0));
        let t = nice_ticks(-2.2, -1.6, 6);
        assert_eq!(t.format, TickFormat::Fixed(1));
        let t = nice_ticks(-3e-7, 2e-7, 5);
        assert!(matches!(t.format, TickFormat::Sci(_)));
        assert_eq!(t.format.label(-2e-7), "-2e-7");
        assert_eq!(fmt_fixed(-0.0001, 2), "0.00");
        assert_eq!(fmt_short(56.0), "56");
        assert_eq!(fmt_short(0.25), "0.25");
        assert_eq!(fmt_short(-0.0), "0");
        assert_eq!(padded_range(0.0, 0.0), (-1.0, 1.0));
    }

    #[test]
    fn shape_scales_are_equal() {
        let ((x0, x1), (y0, y1)) = equal_ranges((0.0, 100.0, 0.0, 50.0), (800, 600));
        let (sx, sy) = ((x1 - x0) / 800.0, (y1 - y0) / 600.0);
        assert!((sx - sy).abs() < 1e-12, "{sx} mm/px against {sy} mm/px");
        assert!(x0 < 0.0 && x1 > 100.0 && y0 < 0.0 && y1 > 50.0);
    }
}
