//! Plots for the scriber report: joint torques over time and the shape drawn
//! on the wall.
//!
//! Every figure is written twice, as SVG and as PNG. Text comes from DejaVu
//! Sans, which is embedded in the binary (see `assets/`), so the plots look the
//! same on a machine without any system font. Files are written atomically
//! ([`crate::output::Staged`]): a figure is rendered into temporary files next
//! to its destinations and both are renamed over them once both are written, so
//! a failed run never leaves half a file behind.
//!
//! Large inputs are decimated before drawing (min/max per bucket, so peaks
//! survive) and non-finite values are skipped: the line is broken where they
//! are.

mod recorder;
pub use recorder::FigureRecorder;

use std::path::Path;
use std::sync::OnceLock;

use anyhow::{anyhow, bail, Context, Result};

use crate::output::Staged;
use plotters::chart::SeriesAnno;
use plotters::coord::cartesian::Cartesian2d;
use plotters::coord::ranged1d::{DefaultFormatting, KeyPointHint, Ranged};
use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters::style::{register_font, FontStyle, RGBColor};

/// Font family used for all text. plotters looks the embedded font up by this
/// name; the SVG backend copies it into `font-family`, where it reads as a CSS
/// font list, so an SVG viewer without DejaVu Sans falls back to its sans-serif.
const FONT_FAMILY: &str = "DejaVu Sans, sans-serif";
static FONT_REGULAR: &[u8] = include_bytes!("../../../assets/DejaVuSans.ttf");
static FONT_BOLD: &[u8] = include_bytes!("../../../assets/DejaVuSans-Bold.ttf");

/// At most this many points are drawn per line series and panel.
const MAX_POINTS_PER_SERIES: usize = 2400;
/// If a series is broken by non-finite values into more pieces than this, the
/// pieces are joined instead (hundreds of tiny fragments would draw nothing
/// useful and make the SVG huge).
const MAX_RUNS: usize = 200;

const TORQUE_WIDTH: u32 = 1600;
const TORQUE_ROW_HEIGHT: u32 = 440;
const SHAPE_SIZE: u32 = 1000;

const TITLE_SIZE: f64 = 34.0;
const NOTE_SIZE: f64 = 17.0;
const CAPTION_SIZE: f64 = 23.0;
const AXIS_DESC_SIZE: f64 = 20.0;
const TICK_SIZE: f64 = 17.0;
const LEGEND_SIZE: f64 = 17.0;

const TEXT_COLOR: RGBColor = RGBColor(25, 25, 25);
const NOTE_COLOR: RGBColor = RGBColor(90, 90, 90);
const MAJOR_GRID: RGBColor = RGBColor(222, 222, 222);
const MINOR_GRID: RGBColor = RGBColor(242, 242, 242);
const BOUNDARY_COLOR: RGBColor = RGBColor(150, 150, 150);
const RATED_COLOR: RGBColor = RGBColor(190, 30, 45);
/// Colour of `series[0]` (the total torque) and of the drawn path.
const MAIN_COLOR: RGBColor = RGBColor(31, 119, 180);
/// Colours of the other series, in order.
const OTHER_COLORS: [RGBColor; 7] = [
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(23, 190, 207),
];
const IDEAL_COLOR: RGBColor = RGBColor(110, 110, 110);
const IDEAL_BAND_COLOR: RGBColor = RGBColor(214, 214, 214);
const IDEAL_BAND_WIDTH: u32 = 10;
const START_COLOR: RGBColor = RGBColor(200, 30, 30);
/// Colour of pen-up travel and stroke numbers.
const TRAVEL_COLOR: RGBColor = RGBColor(230, 120, 20);

/// One line series drawn in every joint panel (e.g. "total", "gravity",
/// "contact", "inertial").
#[derive(Debug, Clone, Copy)]
pub struct Series<'a> {
    /// Name shown in the legend.
    pub label: &'a str,
    /// `per_joint[j][k]` is the value of joint `j` at sample `k`; one vector per
    /// joint, each as long as [`TorquePlot::time`].
    pub per_joint: &'a [Vec<f64>],
}

/// Joint torques over time: one panel per joint.
#[derive(Debug, Clone, Copy)]
pub struct TorquePlot<'a> {
    /// Figure title, e.g. "ur3-report: joint torques".
    pub title: &'a str,
    /// Sample times in s, one per sample.
    pub time: &'a [f64],
    /// The series to draw. `series[0]` is the total torque and is drawn
    /// boldest; the others are thinner. With more than one series every panel
    /// gets a legend.
    pub series: &'a [Series<'a>],
    /// Panel title per joint, e.g. "joint 1".
    pub joint_labels: &'a [String],
    /// Unit per joint: "N m" for a revolute joint, "N" for a prismatic one.
    pub units: &'a [&'a str],
    /// Rated torque per joint. When `Some(r)`, dashed lines labelled "rated"
    /// are drawn at `+r` and `-r` if they fit on a scale that still shows the
    /// signal (within 3x the data range); otherwise the rating is given in the
    /// panel title instead.
    pub rated: &'a [Option<f64>],
    /// Times in s where a drawing segment starts or ends: thin vertical grey
    /// lines.
    pub segment_boundaries: &'a [f64],
}

/// The shape drawn on the wall, ideal against actual.
#[derive(Debug, Clone, Copy)]
pub struct ShapePlot<'a> {
    /// Figure title.
    pub title: &'a str,
    /// Ideal path in mm, wall-plane coordinates (horizontal, up); drawn light
    /// and dashed.
    pub ideal: &'a [[f64; 2]],
    /// Path the pen tip actually traced, in mm; drawn solid over the ideal one.
    pub drawn: &'a [[f64; 2]],
    /// Start point in mm, marked with a dot and "start".
    pub start: [f64; 2],
    /// Pen-up travel in mm (in the wall plane), runs separated by non-finite points; drawn
    /// thin and dashed.
    pub travel: &'a [[f64; 2]],
    /// Where each stroke starts, mm, in drawing order: numbered 1, 2, ... (up to
    /// [`MAX_STROKE_LABELS`] strokes; more would only clutter).
    pub stroke_starts: &'a [[f64; 2]],
}

/// Most stroke numbers a shape figure shows.
pub const MAX_STROKE_LABELS: usize = 60;

/// Writes the joint-torque figure as SVG to `svg_path` and as PNG to
/// `png_path`.
///
/// One panel per joint (laid out in a grid, 3 rows x 2 columns for six
/// joints), every series of `plot` in each panel. Both files are written
/// atomically, and only after both have been rendered.
///
/// # Errors
/// When the input is empty or inconsistent (a series without a value per
/// joint and sample, labels, units or ratings not one per joint), or a file
/// cannot be written. The message names the paths.
pub fn write_torques(svg_path: &Path, png_path: &Path, plot: &TorquePlot) -> Result<()> {
    let run = || -> Result<()> {
        ensure_fonts()?;
        let fig = prepare_torques(plot)?;
        let (w, h) = fig.size;
        write_both(svg_path, png_path, (w, h), &fig)
    };
    run().with_context(|| {
        format!(
            "cannot write the torque plot \"{}\" to {} and {}",
            plot.title,
            crate::output::set::shown(svg_path).display(),
            crate::output::set::shown(png_path).display()
        )
    })
}

/// Writes the shape figure (ideal path, drawn path and start point, with
/// equal scales on both axes) as SVG to `svg_path` and as PNG to `png_path`.
///
/// Both files are written atomically, and only after both have been rendered.
///
/// # Errors
/// When neither path has a finite point, or a file cannot be written. The
/// message names the paths.
pub fn write_shape(svg_path: &Path, png_path: &Path, plot: &ShapePlot) -> Result<()> {
    let run = || -> Result<()> {
        ensure_fonts()?;
        let fig = prepare_shape(plot)?;
        write_both(svg_path, png_path, (SHAPE_SIZE, SHAPE_SIZE), &fig)
    };
    run().with_context(|| {
        format!(
            "cannot write the shape plot \"{}\" to {} and {}",
            plot.title,
            crate::output::set::shown(svg_path).display(),
            crate::output::set::shown(png_path).display()
        )
    })
}

// ---------------------------------------------------------------------------
// Fonts, files and backends

/// Registers the embedded font with plotters, once per process.
fn ensure_fonts() -> Result<()> {
    static REGISTERED: OnceLock<Result<(), String>> = OnceLock::new();
    REGISTERED
        .get_or_init(|| {
            register_font(FONT_FAMILY, FontStyle::Normal, FONT_REGULAR)
                .map_err(|_| "the embedded font DejaVuSans.ttf is not a valid font".to_string())?;
            register_font(FONT_FAMILY, FontStyle::Bold, FONT_BOLD)
                .map_err(|_| "the embedded font DejaVuSans-Bold.ttf is not a valid font".to_string())?;
            Ok(())
        })
        .clone()
        .map_err(|e| anyhow!(e))
}

type DrawResult<DB> = Result<(), DrawingAreaErrorKind<<DB as DrawingBackend>::ErrorType>>;

/// A figure that can be drawn on any backend, so SVG and PNG come from the
/// same code.
trait Figure {
    /// `raster` is true for the bitmap backend, which needs help with wide
    /// lines (see [`draw_polyline`]).
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>, raster: bool) -> DrawResult<DB>;
}

/// Renders a figure to SVG and PNG temporary files beside the destinations,
/// then renames both into place.
fn write_both(svg_path: &Path, png_path: &Path, size: (u32, u32), fig: &impl Figure) -> Result<()> {
    // SVG: render into memory, then write the temporary file ourselves.
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        fig.draw(&root, false)
            .map_err(|e| anyhow!("rendering the SVG failed: {e}"))?;
        root.present()
            .map_err(|e| anyhow!("rendering the SVG failed: {e}"))?;
    }
    let svg_tmp = Staged::beside(svg_path, ".svg")?;
    std::fs::write(svg_tmp.path(), svg.as_bytes())
        .with_context(|| format!("cannot write {}", crate::output::set::shown(svg_path).display()))?;

    // PNG: the bitmap backend encodes by file extension, so the temporary file
    // ends in ".png".
    let png_tmp = Staged::beside(png_path, ".png")?;
    {
        let root = BitMapBackend::new(png_tmp.path(), size).into_drawing_area();
        fig.draw(&root, true)
            .map_err(|e| anyhow!("rendering the PNG failed: {e}"))?;
        root.present().map_err(|e| {
            anyhow!(
                "cannot write {}: {e}",
                crate::output::set::shown(png_path).display()
            )
        })?;
    }

    svg_tmp.commit()?;
    png_tmp.commit()
}

fn font(size: f64) -> FontDesc<'static> {
    FontDesc::new(FontFamily::Name(FONT_FAMILY), size, FontStyle::Normal)
}

fn bold_font(size: f64) -> FontDesc<'static> {
    FontDesc::new(FontFamily::Name(FONT_FAMILY), size, FontStyle::Bold)
}

/// The size, at most `size`, at which `text` in bold fits into `width`
/// pixels (with a little room), but not below 14 px.
fn fitting_size(text: &str, size: f64, width: u32) -> f64 {
    let mut size = size;
    while size > 14.0 && bold_font(size).box_size(text).is_ok_and(|(w, _)| w + 20 > width) {
        size -= 1.0;
    }
    size
}

fn text_style(size: f64, color: RGBColor) -> TextStyle<'static> {
    font(size).color(&color)
}

// ---------------------------------------------------------------------------
// Data helpers

/// Splits `(time[k], values[k])` into runs of finite samples (a non-finite
/// time or value ends a run) and decimates each run so that all runs together
/// have at most about `max_points` points, keeping the minimum and the maximum
/// of every bucket so that peaks survive.
fn decimate_runs(time: &[f64], values: &[f64], max_points: usize) -> Vec<Vec<(f64, f64)>> {
    let n = time.len().min(values.len());
    let mut runs: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut current = Vec::new();
    for k in 0..n {
        let (t, v) = (time[k], values[k]);
        if t.is_finite() && v.is_finite() {
            current.push((t, v));
        } else if !current.is_empty() {
            runs.push(std::mem::take(&mut current));
        }
    }
    if !current.is_empty() {
        runs.push(current);
    }
    if runs.len() > MAX_RUNS {
        runs = vec![runs.concat()];
    }
    let total: usize = runs.iter().map(Vec::len).sum();
    if total <= max_points {
        return runs;
    }
    runs.iter()
        .map(|run| {
            let budget = (max_points * run.len() / total).max(2);
            decimate_min_max(run, budget)
        })
        .collect()
}

/// Reduces `points` to at most `max_points` points: the points are cut into
/// `max_points / 2` buckets of consecutive points, and of each bucket the
/// point with the smallest and the one with the largest value are kept, in
/// their original order.
fn decimate_min_max(points: &[(f64, f64)], max_points: usize) -> Vec<(f64, f64)> {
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
fn thin_path(points: &[[f64; 2]], min_step: f64) -> Vec<Vec<(f64, f64)>> {
    let mut runs: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut current: Vec<(f64, f64)> = Vec::new();
    let mut pending: Option<(f64, f64)> = None;
    let flush =
        |current: &mut Vec<(f64, f64)>, pending: &mut Option<(f64, f64)>, runs: &mut Vec<Vec<(f64, f64)>>| {
            if let Some(p) = pending.take() {
                current.push(p);
            }
            if !current.is_empty() {
                runs.push(std::mem::take(current));
            }
        };
    for &[x, y] in points {
        if !(x.is_finite() && y.is_finite()) {
            flush(&mut current, &mut pending, &mut runs);
            continue;
        }
        match current.last() {
            Some(&(lx, ly)) if (x - lx).hypot(y - ly) < min_step => pending = Some((x, y)),
            _ => {
                current.push((x, y));
                pending = None;
            }
        }
    }
    flush(&mut current, &mut pending, &mut runs);
    if runs.len() > MAX_RUNS {
        runs = vec![runs.concat()];
    }
    runs
}

/// Drops points of a polyline that are closer than `min_px` pixels to the
/// last kept point (the last point is always kept). `scale` is pixels per data
/// unit on x and y. Thick lines with many sub-pixel segments rasterise
/// raggedly, and the SVG gets smaller; spikes survive because their points
/// are far apart.
fn thin_run(run: &[(f64, f64)], scale: (f64, f64), min_px: f64) -> Vec<(f64, f64)> {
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

/// Most dashes cut from one polyline (a 2000-pixel figure shows a few hundred).
const MAX_DASHES: usize = 100_000;

/// Cuts a polyline into dashes `dash` pixels long with gaps of `gap` pixels,
/// measured along the line. `scale` is pixels per data unit on x and y.
fn dashes(run: &[(f64, f64)], scale: (f64, f64), dash: f64, gap: f64) -> Vec<Vec<(f64, f64)>> {
    let mut out = Vec::new();
    let Some(&first) = run.first() else {
        return out;
    };
    // On a degenerate scale (infinite, zero, NaN) the run is drawn solid; beyond MAX_DASHES
    // cuts the rest is too, so the work stays bounded whatever the pixel lengths.
    let usable = |x: f64| x.is_finite() && x > 0.0;
    if !(usable(scale.0) && usable(scale.1) && usable(dash) && usable(gap)) {
        return vec![run.to_vec()];
    }
    let mut cuts = 0usize;
    let mut current = vec![first];
    let mut drawing = true;
    let mut left = dash; // pixels left in the current dash or gap
    let mut prev = first;
    for (i, &p) in run.iter().enumerate().skip(1) {
        let mut from = prev;
        let mut len = ((p.0 - from.0) * scale.0).hypot((p.1 - from.1) * scale.1);
        if !len.is_finite() || cuts + (len / dash.min(gap)) as usize > MAX_DASHES {
            // Too many dashes to be seen as dashes: the rest is solid.
            current.push(p);
            current.extend_from_slice(&run[i + 1..]);
            out.push(current);
            return out;
        }
        while len > left {
            cuts += 1;
            let f = left / len;
            let cut = (from.0 + f * (p.0 - from.0), from.1 + f * (p.1 - from.1));
            if drawing {
                current.push(cut);
                out.push(std::mem::take(&mut current));
            } else {
                current = vec![cut];
            }
            drawing = !drawing;
            len -= left;
            left = if drawing { dash } else { gap };
            from = cut;
        }
        left -= len;
        if drawing {
            current.push(p);
        }
        prev = p;
    }
    if drawing && current.len() > 1 {
        out.push(current);
    }
    out
}

/// Minimum and maximum of the values, `None` when there are none.
fn bounds(values: impl IntoIterator<Item = f64>) -> Option<(f64, f64)> {
    values.into_iter().fold(None, |acc, v| match acc {
        None => Some((v, v)),
        Some((lo, hi)) => Some((lo.min(v), hi.max(v))),
    })
}

/// Tick positions for an axis.
struct Ticks {
    major: Vec<f64>,
    minor: Vec<f64>,
    format: TickFormat,
}

/// How tick labels are written.
#[derive(Debug, Clone, Copy, PartialEq)]
enum TickFormat {
    /// Fixed point with this many decimals.
    Fixed(usize),
    /// Scientific, with this many decimals in the mantissa (for very small or
    /// very large numbers).
    Sci(usize),
}

impl TickFormat {
    fn label(self, v: f64) -> String {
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
struct Axis {
    lo: f64,
    hi: f64,
    major: Vec<f64>,
    minor: Vec<f64>,
}

impl Axis {
    fn new(lo: f64, hi: f64, ticks: &Ticks) -> Self {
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
fn nice_ticks(lo: f64, hi: f64, target: usize) -> Ticks {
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
fn fmt_fixed(v: f64, decimals: usize) -> String {
    let s = format!("{v:.decimals$}");
    if s.starts_with('-') && s[1..].chars().all(|c| c == '0' || c == '.') {
        s[1..].to_string()
    } else {
        s
    }
}

/// Formats a number with up to four significant digits, trailing zeros
/// removed ("56", "0.25", "1234").
fn fmt_short(v: f64) -> String {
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

/// Does the segment `a`-`b` touch the axis-aligned rectangle `r`
/// (`[x0, y0, x1, y1]`)? Liang-Barsky clipping.
fn segment_hits_rect(a: (f64, f64), b: (f64, f64), r: [f64; 4]) -> bool {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let mut t0 = 0.0f64;
    let mut t1 = 1.0f64;
    for (p, q) in [
        (-dx, a.0 - r[0]),
        (dx, r[2] - a.0),
        (-dy, a.1 - r[1]),
        (dy, r[3] - a.1),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return false;
            }
        } else {
            let t = q / p;
            if p < 0.0 {
                t0 = t0.max(t);
            } else {
                t1 = t1.min(t);
            }
            if t0 > t1 {
                return false;
            }
        }
    }
    true
}

/// Normalised rectangle `[x0, y0, x1, y1]` (0..1, y up) that plotters'
/// legend box of `box_frac` (width, height as fractions of the plotting area)
/// covers at `pos`.
fn legend_rect(pos: &SeriesLabelPosition, (w, h): (f64, f64)) -> [f64; 4] {
    let (w, h) = (w.min(1.0), h.min(1.0));
    let (left, right) = ([0.0, w], [1.0 - w, 1.0]);
    let (x, y) = match pos {
        SeriesLabelPosition::UpperLeft => (left, [1.0 - h, 1.0]),
        SeriesLabelPosition::LowerRight => (right, [0.0, h]),
        SeriesLabelPosition::LowerLeft => (left, [0.0, h]),
        SeriesLabelPosition::MiddleRight => (right, [0.5 - h / 2.0, 0.5 + h / 2.0]),
        SeriesLabelPosition::MiddleLeft => (left, [0.5 - h / 2.0, 0.5 + h / 2.0]),
        _ => (right, [1.0 - h, 1.0]),
    };
    [x[0], y[0], x[1], y[1]]
}

/// How many segments of the polylines (normalised, 0..1 with y up) a legend
/// box at `pos` would cover.
fn legend_hits(lines: &[Vec<(f64, f64)>], pos: &SeriesLabelPosition, box_frac: (f64, f64)) -> usize {
    let rect = legend_rect(pos, box_frac);
    lines
        .iter()
        .map(|line| match line.len() {
            0 => 0,
            1 => usize::from(segment_hits_rect(line[0], line[0], rect)),
            _ => line
                .windows(2)
                .filter(|s| segment_hits_rect(s[0], s[1], rect))
                .count(),
        })
        .sum()
}

/// The y intervals (merged, sorted) that the polylines occupy within the
/// column `c0 <= x <= c1`. Coordinates are normalised (0..1, y up).
fn column_occupancy(lines: &[Vec<(f64, f64)>], c0: f64, c1: f64) -> Vec<(f64, f64)> {
    let mut spans = Vec::new();
    for line in lines {
        if line.len() == 1 && (c0..=c1).contains(&line[0].0) {
            spans.push((line[0].1, line[0].1));
        }
        for seg in line.windows(2) {
            let (a, b) = if seg[0].0 <= seg[1].0 {
                (seg[0], seg[1])
            } else {
                (seg[1], seg[0])
            };
            if b.0 < c0 || a.0 > c1 {
                continue;
            }
            let (ya, yb) = if b.0 > a.0 {
                let at = |x: f64| a.1 + (b.1 - a.1) * (x - a.0) / (b.0 - a.0);
                (at(a.0.max(c0)), at(b.0.min(c1)))
            } else {
                (a.1, b.1)
            };
            spans.push((ya.min(yb), ya.max(yb)));
        }
    }
    spans.sort_by(|p, q| p.0.total_cmp(&q.0));
    let mut merged: Vec<(f64, f64)> = Vec::new();
    for (lo, hi) in spans {
        match merged.last_mut() {
            Some(last) if lo <= last.1 => last.1 = last.1.max(hi),
            _ => merged.push((lo, hi)),
        }
    }
    merged
}

/// Where a legend goes in a panel.
#[derive(Debug, Clone, Copy, PartialEq)]
struct LegendSpot {
    /// Right side of the plotting area (else left).
    right: bool,
    /// Top edge of the box, normalised in the final y range (0..1, y up).
    top: f64,
    /// Final y range as fractions of the given one; `(0.0, 1.0)` when the
    /// range is unchanged, e.g. `(-0.4, 1.0)` when stretched downwards.
    range: (f64, f64),
}

/// Where the legend of a time-series panel goes, and the y range that makes
/// room for it.
///
/// `lines` are normalised to the current ranges (0..1, y up). `size` is the
/// legend box and `inset` its distance from the edges, `clear` the free space
/// kept around it, all as fractions of the plotting area (width, height).
/// Preferred are the top right, top left, bottom right and bottom left
/// corners, then the largest free gap on either side; when there is none,
/// the y range is stretched at the top or the bottom until a corner is free,
/// as little as possible.
fn place_legend(
    lines: &[Vec<(f64, f64)>],
    size: (f64, f64),
    inset: (f64, f64),
    clear: (f64, f64),
) -> LegendSpot {
    let column = |right: bool| {
        let w = inset.0 + size.0 + clear.0;
        let (c0, c1) = if right { (1.0 - w, 1.0) } else { (0.0, w) };
        column_occupancy(lines, c0, c1)
    };
    let occupied = [column(true), column(false)];
    let need = inset.1 + size.1 + clear.1; // from an edge
    let top_spot = 1.0 - inset.1;
    let bottom_spot = inset.1 + size.1;
    let free_top = |occ: &[(f64, f64)]| occ.last().is_none_or(|o| o.1 <= 1.0 - need);
    let free_bottom = |occ: &[(f64, f64)]| occ.first().is_none_or(|o| o.0 >= need);
    let unchanged = (0.0, 1.0);
    for (i, right) in [(0, true), (1, false)] {
        if free_top(&occupied[i]) {
            return LegendSpot {
                right,
                top: top_spot,
                range: unchanged,
            };
        }
    }
    for (i, right) in [(0, true), (1, false)] {
        if free_bottom(&occupied[i]) {
            return LegendSpot {
                right,
                top: bottom_spot,
                range: unchanged,
            };
        }
    }
    // The largest gap between data in either column.
    let mut best: Option<(f64, LegendSpot)> = None;
    for (i, right) in [(0, true), (1, false)] {
        for pair in occupied[i].windows(2) {
            let gap = pair[1].0 - pair[0].1;
            if gap >= size.1 + 2.0 * clear.1 && best.is_none_or(|b| gap > b.0) {
                let middle = (pair[0].1 + pair[1].0) / 2.0;
                let spot = LegendSpot {
                    right,
                    top: middle + size.1 / 2.0,
                    range: unchanged,
                };
                best = Some((gap, spot));
            }
        }
    }
    if let Some((_, spot)) = best {
        return spot;
    }
    // Stretch the range: data up to `hi` must end below the box at the top,
    // or data down to `lo` start above it at the bottom.
    let free = 1.0 - need;
    let mut best = LegendSpot {
        right: true,
        top: top_spot,
        range: unchanged,
    };
    if free < 0.3 {
        return best; // a legend this big just covers some data
    }
    let mut least = f64::INFINITY;
    for (i, right) in [(0, true), (1, false)] {
        let (Some(first), Some(last)) = (occupied[i].first(), occupied[i].last()) else {
            continue;
        };
        let up = (0.0, (last.1 / free).max(1.0));
        let down = ((1.0 - (1.0 - first.0) / free).min(0.0), 1.0);
        for (range, top) in [(up, top_spot), (down, bottom_spot)] {
            let stretch = range.1 - range.0;
            if stretch < least - 1e-9 {
                least = stretch;
                best = LegendSpot { right, top, range };
            }
        }
    }
    best
}

/// Size in pixels of the legend box plotters draws for these labels (it
/// measures the same way).
fn legend_box_px(labels: &[&str], legend_area: u32, margin: u32) -> (f64, f64) {
    let font = font(LEGEND_SIZE);
    let sizes: Vec<(u32, u32)> = labels
        .iter()
        .map(|l| font.box_size(l).unwrap_or((0, 0)))
        .collect();
    let text_w = sizes.iter().map(|s| s.0).max().unwrap_or(0);
    let last_h = sizes.last().map_or(0, |s| s.1);
    let lines = labels.len().max(1) as f64;
    let w = f64::from(text_w + legend_area + 2 * margin);
    let h = ((lines - 1.0) * 1.25 * LEGEND_SIZE).round() + f64::from(last_h + 2 * margin);
    (w, h)
}

// ---------------------------------------------------------------------------
// Torque figure

struct TorqueFigure {
    title: String,
    note: Option<String>,
    size: (u32, u32),
    grid: (usize, usize),
    x_range: (f64, f64),
    boundaries: Vec<f64>,
    series_labels: Vec<String>,
    panels: Vec<Panel>,
}

struct Panel {
    caption: String,
    y_desc: String,
    y_range: (f64, f64),
    /// `lines[s]`: the runs of series `s`.
    lines: Vec<Vec<Vec<(f64, f64)>>>,
    /// Rated lines that are drawn (values, e.g. `[56.0, -56.0]`).
    rated_lines: Vec<f64>,
}

fn prepare_torques(plot: &TorquePlot) -> Result<TorqueFigure> {
    if plot.time.is_empty() {
        bail!("no samples: the time vector is empty");
    }
    let Some(first) = plot.series.first() else {
        bail!("no series to plot");
    };
    let n = first.per_joint.len();
    if n == 0 {
        bail!("no joints: series \"{}\" has no values", first.label);
    }
    let samples = plot.time.len();
    for s in plot.series {
        if s.per_joint.len() != n {
            bail!(
                "series \"{}\" has {} joints but series \"{}\" has {n}",
                s.label,
                s.per_joint.len(),
                first.label
            );
        }
        for (j, v) in s.per_joint.iter().enumerate() {
            if v.len() != samples {
                bail!(
                    "series \"{}\", joint {}: {} values for {samples} sample times",
                    s.label,
                    j + 1,
                    v.len()
                );
            }
        }
    }
    for (what, len) in [
        ("joint labels", plot.joint_labels.len()),
        ("units", plot.units.len()),
        ("rated torques", plot.rated.len()),
    ] {
        if len != n {
            bail!("{len} {what} for {n} joints");
        }
    }

    let Some((t0, t1)) = bounds(plot.time.iter().copied().filter(|t| t.is_finite())) else {
        bail!("no finite sample time");
    };
    let x_range = if t1 > t0 { (t0, t1) } else { (t0 - 0.5, t0 + 0.5) };
    let boundaries: Vec<f64> = plot
        .segment_boundaries
        .iter()
        .copied()
        .filter(|t| t.is_finite() && *t >= x_range.0 && *t <= x_range.1)
        .collect();

    // Largest magnitude in the figure: a joint whose values are all smaller
    // than a billionth of it is zero up to rounding, and is drawn as zero
    // instead of magnifying the rounding noise.
    let figure_max = plot
        .series
        .iter()
        .flat_map(|s| s.per_joint.iter().flatten())
        .filter(|v| v.is_finite())
        .fold(0.0f64, |m, v| m.max(v.abs()));
    let negligible = (1e-9 * figure_max).max(1e-12);

    let mut panels = Vec::with_capacity(n);
    let mut any_rated_drawn = false;
    for j in 0..n {
        let lines: Vec<Vec<Vec<(f64, f64)>>> = plot
            .series
            .iter()
            .map(|s| decimate_runs(plot.time, &s.per_joint[j], MAX_POINTS_PER_SERIES))
            .collect();
        let data = bounds(lines.iter().flatten().flatten().map(|p| p.1));
        let unit = plot.units[j];
        let quantity = if unit.trim() == "N" { "force" } else { "torque" };
        // Remarks for the panel title.
        let mut remarks = Vec::new();
        let (mut lo, mut hi) = match data {
            Some((lo, hi)) if lo == hi => {
                remarks.push(format!("constant {} {unit}", fmt_short(lo)));
                padded_range(lo, hi)
            }
            Some((lo, hi)) if lo.abs().max(hi.abs()) <= negligible => {
                let max = lo.abs().max(hi.abs());
                remarks.push(format!("\u{2248} 0, max {max:.1e} {unit}"));
                (-1.0, 1.0)
            }
            Some((lo, hi)) => padded_range(lo, hi),
            None => {
                remarks.push("no finite data".to_string());
                (-1.0, 1.0)
            }
        };
        if !(hi - lo).is_finite() {
            bail!(
                "{}: values too large to plot ({lo:e} to {hi:e})",
                plot.joint_labels[j]
            );
        }
        let mut rated_lines = Vec::new();
        if let Some(r) = plot.rated[j].filter(|r| r.is_finite() && *r != 0.0) {
            let r = r.abs();
            let limit = 3.0 * (hi - lo);
            let (mut nlo, mut nhi) = (lo, hi);
            let mut missing = false;
            // The line nearer to the data first.
            let (near, far) = if hi.abs() >= lo.abs() { (r, -r) } else { (-r, r) };
            for v in [near, far] {
                let (clo, chi) = (nlo.min(v), nhi.max(v));
                if chi - clo <= limit {
                    rated_lines.push(v);
                    (nlo, nhi) = (clo, chi);
                } else {
                    missing = true;
                }
            }
            if !rated_lines.is_empty() {
                // Room for the line and its label.
                let pad = 0.06 * (nhi - nlo);
                if nlo < lo {
                    nlo -= pad;
                }
                if nhi > hi {
                    nhi += pad;
                }
                (lo, hi) = (nlo, nhi);
                any_rated_drawn = true;
            }
            if missing {
                remarks.push(format!("rated \u{b1}{} {unit}", fmt_short(r)));
            }
        }
        let mut caption = plot.joint_labels[j].clone();
        if !remarks.is_empty() {
            caption.push_str(&format!("   ({})", remarks.join("; ")));
        }
        panels.push(Panel {
            caption,
            y_desc: format!("{quantity} [{unit}]"),
            y_range: (lo, hi),
            lines,
            rated_lines,
        });
    }

    let mut notes = Vec::new();
    let rated_force_drawn = panels
        .iter()
        .any(|p| !p.rated_lines.is_empty() && p.y_desc.starts_with("force"));
    match (any_rated_drawn, rated_force_drawn) {
        (true, true) => notes.push("dashed red: rated torque or force"),
        (true, false) => notes.push("dashed red: rated torque"),
        _ => {}
    }
    if !boundaries.is_empty() {
        notes.push("grey verticals: segment boundaries");
    }
    let cols = match n {
        1..=3 => 1,
        4..=8 => 2,
        _ => 3,
    };
    let rows = n.div_ceil(cols);
    let height = (90 + rows as u32 * TORQUE_ROW_HEIGHT).max(600);
    Ok(TorqueFigure {
        title: plot.title.to_string(),
        note: (!notes.is_empty()).then(|| notes.join(",  ")),
        size: (TORQUE_WIDTH, height),
        grid: (rows, cols),
        x_range,
        boundaries,
        series_labels: plot.series.iter().map(|s| s.label.to_string()).collect(),
        panels,
    })
}

/// The data range with margins; a sensible range around a constant.
fn padded_range(lo: f64, hi: f64) -> (f64, f64) {
    let span = hi - lo;
    if span <= 1e-12 * lo.abs().max(hi.abs()).max(1e-300) || span == 0.0 {
        let half = if lo == 0.0 { 1.0 } else { 0.1 * lo.abs() };
        return (lo - half, hi + half);
    }
    let m = 0.08 * span;
    (lo - m, hi + m)
}

/// Colour and line width of series `s`.
fn series_style(s: usize) -> (RGBColor, u32) {
    if s == 0 {
        (MAIN_COLOR, 3)
    } else {
        (OTHER_COLORS[(s - 1) % OTHER_COLORS.len()], 2)
    }
}

/// Pixel offsets of the 1-pixel lines that make up a line `width` wide.
fn brush(width: u32) -> Vec<(i32, i32)> {
    match width {
        0 | 1 => vec![(0, 0)],
        2 => vec![(0, 0), (1, 0), (0, 1), (1, 1)],
        _ => {
            let r = f64::from(width) / 2.0;
            let reach = r.ceil() as i32;
            (-reach..=reach)
                .flat_map(|dx| (-reach..=reach).map(move |dy| (dx, dy)))
                .filter(|&(dx, dy)| f64::from(dx).hypot(f64::from(dy)) <= r)
                .collect()
        }
    }
}

type Chart<'a, DB> = ChartContext<'a, DB, Cartesian2d<Axis, Axis>>;

/// Draws a polyline `width` pixels wide and returns its series annotation
/// (for the legend).
///
/// The bitmap backend turns a wide polyline into one polygon with mitred
/// joins on integer vertices, which comes out ragged, with hair-like spikes
/// at sharp turns. On a raster backend a wide line is therefore drawn as
/// several anti-aliased 1-pixel lines offset by whole pixels (a round brush).
/// `scale` is pixels per data unit on x and y.
fn draw_polyline<'c, 'a: 'c, DB: DrawingBackend + 'a>(
    chart: &'c mut Chart<'a, DB>,
    points: &[(f64, f64)],
    color: RGBColor,
    width: u32,
    raster: bool,
    scale: (f64, f64),
) -> Result<&'c mut SeriesAnno<'a, DB>, DrawingAreaErrorKind<DB::ErrorType>> {
    if points.len() == 1 {
        // A lone point (e.g. between two non-finite values) as a dot.
        return chart.draw_series(std::iter::once(Circle::new(
            points[0],
            width.max(2),
            color.filled(),
        )));
    }
    if raster && width > 1 {
        for (dx, dy) in brush(width) {
            if (dx, dy) == (0, 0) {
                continue;
            }
            let (ox, oy) = (f64::from(dx) / scale.0, -f64::from(dy) / scale.1);
            chart.draw_series(LineSeries::new(
                points.iter().map(|p| (p.0 + ox, p.1 + oy)),
                color.stroke_width(1),
            ))?;
        }
        chart.draw_series(LineSeries::new(points.iter().copied(), color.stroke_width(1)))
    } else {
        chart.draw_series(LineSeries::new(points.iter().copied(), color.stroke_width(width)))
    }
}

impl Figure for TorqueFigure {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>, raster: bool) -> DrawResult<DB> {
        draw_torques(root, self, raster)
    }
}

fn draw_torques<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    fig: &TorqueFigure,
    raster: bool,
) -> DrawResult<DB> {
    root.fill(&WHITE)?;
    let root = root.margin(6, 6, 10, 10);
    let title_size = fitting_size(&fig.title, TITLE_SIZE, root.dim_in_pixel().0);
    let body = root.titled(&fig.title, bold_font(title_size).color(&TEXT_COLOR))?;
    let body = match &fig.note {
        Some(note) => {
            let (top, rest) = body.split_vertically(30);
            top.draw(&Text::new(
                note.as_str(),
                ((top.dim_in_pixel().0 / 2) as i32, 4),
                text_style(NOTE_SIZE, NOTE_COLOR).pos(Pos::new(HPos::Center, VPos::Top)),
            ))?;
            rest
        }
        None => body,
    };
    let areas = body.split_evenly(fig.grid);
    for (panel, area) in fig.panels.iter().zip(areas.iter()) {
        draw_panel(area, fig, panel, raster)?;
    }
    Ok(())
}

const PANEL_MARGIN: (u32, u32, u32, u32) = (6, 8, 10, 26); // top, bottom, left, right
const PANEL_X_LABEL_AREA: u32 = 58;
const LEGEND_GLYPH: u32 = 34;
const LEGEND_MARGIN: u32 = 8;
/// Distance of a legend box from the edges of the plotting area, px.
const LEGEND_INSET: f64 = 5.0;
/// Free space kept between a legend box and the data, px.
const LEGEND_CLEAR: f64 = 12.0;

fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    fig: &TorqueFigure,
    panel: &Panel,
    raster: bool,
) -> DrawResult<DB> {
    let (x0, x1) = fig.x_range;
    let (mut y0, mut y1) = panel.y_range;
    let tick_style = text_style(TICK_SIZE, TEXT_COLOR);
    let caption_size = fitting_size(&panel.caption, CAPTION_SIZE, area.dim_in_pixel().0);
    let caption_style = bold_font(caption_size).color(&TEXT_COLOR);
    let y_label_area = |yt: &Ticks| -> u32 {
        let w = yt
            .major
            .iter()
            .map(|v| {
                area.estimate_text_size(&yt.format.label(*v), &tick_style)
                    .map(|s| s.0)
                    .unwrap_or(40)
            })
            .max()
            .unwrap_or(40);
        w + 48
    };
    let (mt, mb, ml, mr) = PANEL_MARGIN;

    // Legend: find a free spot, stretching the y range if there is none.
    let with_legend = fig.series_labels.len() > 1;
    let labels: Vec<&str> = fig.series_labels.iter().map(String::as_str).collect();
    let (bw, bh) = legend_box_px(&labels, LEGEND_GLYPH, LEGEND_MARGIN);
    // The plotting area's size, as the chart below will lay it out.
    let (aw, ah) = area.dim_in_pixel();
    let (_, cap_h) = caption_style.font.box_size(&panel.caption).unwrap_or((0, 0));
    let cap_h = cap_h + 2 * (cap_h / 2).min(5);
    let ph = f64::from(ah.saturating_sub(mt + mb + PANEL_X_LABEL_AREA + cap_h).max(1));
    let pw = f64::from(
        aw.saturating_sub(ml + mr + y_label_area(&nice_ticks(y0, y1, 6)))
            .max(1),
    );

    // Room for the "rated" labels outside their lines.
    let (rated_w, rated_h) = font(LEGEND_SIZE).box_size("rated").unwrap_or((40, 14));
    let room = (f64::from(rated_h) + 12.0) / ph;
    if room < 0.3 {
        for _ in 0..2 {
            for &r in &panel.rated_lines {
                if r > 0.0 && (y1 - r) / (y1 - y0) < room {
                    y1 = (r - room * y0) / (1.0 - room);
                }
                if r < 0.0 && (r - y0) / (y1 - y0) < room {
                    y0 = (r - room * y1) / (1.0 - room);
                }
            }
        }
    }

    let mut legend_spot = None;
    if with_legend {
        let norm = |(t, v): (f64, f64)| ((t - x0) / (x1 - x0), (v - y0) / (y1 - y0));
        let mut shapes: Vec<Vec<(f64, f64)>> = panel
            .lines
            .iter()
            .flatten()
            .map(|run| run.iter().copied().map(norm).collect())
            .collect();
        for &r in &panel.rated_lines {
            shapes.push(vec![norm((x0, r)), norm((x1, r))]);
            // Its label, at the left end.
            let (_, ny) = norm((x0, r));
            let dy = f64::from(rated_h + 8) / ph * r.signum();
            shapes.push(vec![(0.0, ny), (f64::from(rated_w + 12) / pw, ny + dy)]);
        }
        let spot = place_legend(
            &shapes,
            (bw / pw, bh / ph),
            (LEGEND_INSET / pw, LEGEND_INSET / ph),
            (LEGEND_CLEAR / pw, LEGEND_CLEAR / ph),
        );
        let (flo, fhi) = spot.range;
        (y0, y1) = (y0 + flo * (y1 - y0), y0 + fhi * (y1 - y0));
        legend_spot = Some(spot);
    }

    let xt = nice_ticks(x0, x1, 10);
    let yt = nice_ticks(y0, y1, 6);
    let mut chart = ChartBuilder::on(area)
        .caption(&panel.caption, caption_style)
        .margin_top(mt)
        .margin_bottom(mb)
        .margin_left(ml)
        .margin_right(mr)
        .x_label_area_size(PANEL_X_LABEL_AREA)
        .y_label_area_size(y_label_area(&yt))
        .build_cartesian_2d(Axis::new(x0, x1, &xt), Axis::new(y0, y1, &yt))?;

    let (xf, yf) = (xt.format, yt.format);
    chart
        .configure_mesh()
        .x_desc("time [s]")
        .y_desc(panel.y_desc.as_str())
        .label_style(tick_style.clone())
        .axis_desc_style(text_style(AXIS_DESC_SIZE, TEXT_COLOR))
        .bold_line_style(MAJOR_GRID.stroke_width(1))
        .light_line_style(MINOR_GRID.stroke_width(1))
        .axis_style(RGBColor(60, 60, 60).stroke_width(1))
        .x_label_formatter(&|v| xf.label(*v))
        .y_label_formatter(&|v| yf.label(*v))
        .draw()?;

    chart.draw_series(
        fig.boundaries
            .iter()
            .map(|t| PathElement::new(vec![(*t, y0), (*t, y1)], BOUNDARY_COLOR.stroke_width(1))),
    )?;

    let rated_style = RATED_COLOR.stroke_width(2);
    for &r in &panel.rated_lines {
        chart.draw_series(DashedLineSeries::new(vec![(x0, r), (x1, r)], 12, 7, rated_style))?;
        // The label goes above +rated and below -rated, away from the data.
        let dy = if r > 0.0 { -6 } else { 6 };
        let vpos = if r > 0.0 { VPos::Bottom } else { VPos::Top };
        chart.draw_series(std::iter::once(
            EmptyElement::at((x0, r))
                + Text::new(
                    "rated",
                    (8, dy),
                    text_style(LEGEND_SIZE, RATED_COLOR).pos(Pos::new(HPos::Left, vpos)),
                ),
        ))?;
    }

    // series[0] first, so it heads the legend; the thinner ones go on top.
    let (pw, ph) = chart.plotting_area().dim_in_pixel();
    let scale = (f64::from(pw) / (x1 - x0), f64::from(ph) / (y1 - y0));
    for (s, runs) in panel.lines.iter().enumerate() {
        let (color, width) = series_style(s);
        let legend_style = color.stroke_width(width);
        let label = fig.series_labels[s].as_str();
        for (i, run) in runs.iter().enumerate() {
            let run = thin_run(run, scale, 2.0);
            let anno = draw_polyline(&mut chart, &run, color, width, raster, scale)?;
            if i == 0 && with_legend {
                anno.label(label)
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 26, y)], legend_style));
            }
        }
        if runs.is_empty() && with_legend {
            // Keep the legend complete even for a series without data.
            chart
                .draw_series(std::iter::empty::<PathElement<(f64, f64)>>())?
                .label(label)
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 26, y)], legend_style));
        }
    }

    if let Some(spot) = legend_spot {
        let x = if spot.right {
            f64::from(pw) - bw - LEGEND_INSET
        } else {
            LEGEND_INSET
        };
        let y = (1.0 - spot.top) * f64::from(ph);
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::Coordinate(
                x.round() as i32,
                y.round() as i32,
            ))
            .margin(LEGEND_MARGIN)
            .legend_area_size(LEGEND_GLYPH)
            .label_font(text_style(LEGEND_SIZE, TEXT_COLOR))
            .background_style(WHITE.mix(0.85))
            .border_style(RGBColor(170, 170, 170))
            .draw()?;
    }
    Ok(())
}

// ---------------------------------------------------------------------------
// Shape figure

struct ShapeFigure {
    title: String,
    ideal: Vec<[f64; 2]>,
    drawn: Vec<[f64; 2]>,
    travel: Vec<[f64; 2]>,
    stroke_starts: Vec<[f64; 2]>,
    start: Option<(f64, f64)>,
    /// Bounds of everything, without margins: `(x0, x1, y0, y1)`.
    bounds: (f64, f64, f64, f64),
}

fn prepare_shape(plot: &ShapePlot) -> Result<ShapeFigure> {
    if plot.ideal.is_empty() && plot.drawn.is_empty() {
        bail!("no points: both the ideal and the drawn path are empty");
    }
    let finite = |p: &&[f64; 2]| p[0].is_finite() && p[1].is_finite();
    let start = plot.start;
    let start_pt = (start[0].is_finite() && start[1].is_finite()).then_some(&start);
    let all = || {
        plot.ideal
            .iter()
            .chain(plot.drawn.iter())
            .chain(plot.travel.iter())
            .filter(finite)
            .chain(start_pt)
    };
    let (Some((x0, x1)), Some((y0, y1))) = (bounds(all().map(|p| p[0])), bounds(all().map(|p| p[1]))) else {
        bail!("no finite point in the ideal or the drawn path");
    };
    if !((x1 - x0).is_finite() && (y1 - y0).is_finite()) {
        bail!("coordinates too large to plot");
    }
    Ok(ShapeFigure {
        title: plot.title.to_string(),
        ideal: plot.ideal.to_vec(),
        drawn: plot.drawn.to_vec(),
        travel: plot.travel.to_vec(),
        stroke_starts: if plot.stroke_starts.len() <= MAX_STROKE_LABELS {
            plot.stroke_starts
                .iter()
                .copied()
                .filter(|p| finite(&p))
                .collect()
        } else {
            Vec::new()
        },
        start: start_pt.map(|p| (p[0], p[1])),
        bounds: (x0, x1, y0, y1),
    })
}

/// Ranges with margins and equal scales for a plotting area of `px` pixels.
fn equal_ranges(bounds: (f64, f64, f64, f64), px: (u32, u32)) -> ((f64, f64), (f64, f64)) {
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

impl Figure for ShapeFigure {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>, raster: bool) -> DrawResult<DB> {
        draw_shape(root, self, raster)
    }
}

fn draw_shape<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    fig: &ShapeFigure,
    raster: bool,
) -> DrawResult<DB> {
    root.fill(&WHITE)?;
    let root = root.margin(6, 6, 10, 10);
    let title_size = fitting_size(&fig.title, TITLE_SIZE, root.dim_in_pixel().0);
    let body = root.titled(&fig.title, bold_font(title_size).color(&TEXT_COLOR))?;

    let tick_style = text_style(TICK_SIZE, TEXT_COLOR);
    let builder = |x: (f64, f64), y: (f64, f64), yw: u32| {
        let mut b = ChartBuilder::on(&body);
        b.margin_top(10)
            .margin_bottom(8)
            .margin_left(10)
            .margin_right(30)
            .x_label_area_size(60)
            .y_label_area_size(yw);
        b.build_cartesian_2d(x.0..x.1, y.0..y.1)
    };
    // Measure the plotting area (nothing is drawn by a chart without caption),
    // then choose ranges with equal scales for it. The width of the y tick
    // labels depends on the range, so measure twice.
    let mut y_label_w = 90;
    let mut ranges = ((0.0, 1.0), (0.0, 1.0));
    for _ in 0..2 {
        let px = builder((0.0, 1.0), (0.0, 1.0), y_label_w)?
            .plotting_area()
            .dim_in_pixel();
        ranges = equal_ranges(fig.bounds, px);
        let span = (ranges.0 .1 - ranges.0 .0).max(ranges.1 .1 - ranges.1 .0);
        let t = nice_ticks(0.0, span, 8);
        let yt = nice_ticks(ranges.1 .0, ranges.1 .1, 8).major;
        let w = yt
            .iter()
            .map(|v| {
                body.estimate_text_size(&t.format.label(*v), &tick_style)
                    .map(|s| s.0)
                    .unwrap_or(40)
            })
            .max()
            .unwrap_or(40);
        y_label_w = w + 50;
    }
    let ((x0, x1), (y0, y1)) = ranges;
    // Same tick step on both axes: take it from the longer one.
    let span = (x1 - x0).max(y1 - y0);
    let step_ticks = nice_ticks(0.0, span, 8);
    let step = step_ticks.major.get(1).copied().unwrap_or(span);
    let ticks_for = |lo: f64, hi: f64| -> Ticks {
        let mut t = nice_ticks(lo, hi, ((hi - lo) / step).round().max(1.0) as usize);
        t.format = step_ticks.format;
        t
    };
    let xt = ticks_for(x0, x1);
    let yt = ticks_for(y0, y1);
    let format = xt.format;
    let mut chart = {
        let mut b = ChartBuilder::on(&body);
        b.margin_top(10)
            .margin_bottom(8)
            .margin_left(10)
            .margin_right(30)
            .x_label_area_size(60)
            .y_label_area_size(y_label_w);
        b.build_cartesian_2d(Axis::new(x0, x1, &xt), Axis::new(y0, y1, &yt))?
    };
    chart
        .configure_mesh()
        .x_desc("wall horizontal [mm]")
        .y_desc("wall up [mm]")
        .label_style(tick_style.clone())
        .axis_desc_style(text_style(AXIS_DESC_SIZE, TEXT_COLOR))
        .bold_line_style(MAJOR_GRID.stroke_width(1))
        .light_line_style(MINOR_GRID.stroke_width(1))
        .axis_style(RGBColor(60, 60, 60).stroke_width(1))
        .x_label_formatter(&|v| format.label(*v))
        .y_label_formatter(&|v| format.label(*v))
        .draw()?;

    let (pw, ph) = chart.plotting_area().dim_in_pixel();
    let mm_per_px = (x1 - x0) / f64::from(pw.max(1));
    let ideal = thin_path(&fig.ideal, 1.5 * mm_per_px);
    let drawn = thin_path(&fig.drawn, 1.5 * mm_per_px);

    // The ideal path: a light band with a dashed centre line, under the
    // drawn path, so that both show even where they coincide.
    let ideal_style = IDEAL_COLOR.stroke_width(2);
    let drawn_style = MAIN_COLOR.stroke_width(3);
    let scale = (1.0 / mm_per_px, 1.0 / mm_per_px);
    for run in &ideal {
        draw_polyline(&mut chart, run, IDEAL_BAND_COLOR, IDEAL_BAND_WIDTH, raster, scale)?;
    }
    for run in &ideal {
        for dash in dashes(run, scale, 10.0, 6.0) {
            draw_polyline(&mut chart, &dash, IDEAL_COLOR, 2, raster, scale)?;
        }
    }
    if !ideal.is_empty() {
        let half = (IDEAL_BAND_WIDTH / 2) as i32;
        chart
            .draw_series(std::iter::empty::<PathElement<(f64, f64)>>())?
            .label("ideal")
            .legend(move |(x, y)| {
                EmptyElement::at((x, y))
                    + Rectangle::new([(0, -half), (28, half)], IDEAL_BAND_COLOR.filled())
                    + DashedPathElement::new(vec![(0, 0), (28, 0)], 8, 5, ideal_style)
            });
    }
    // Pen-up travel: thin, dashed, in its own colour, under the drawn path.
    let travel = thin_path(&fig.travel, 1.5 * mm_per_px);
    for run in &travel {
        for dash in dashes(run, scale, 6.0, 5.0) {
            draw_polyline(&mut chart, &dash, TRAVEL_COLOR, 2, raster, scale)?;
        }
    }
    if !travel.is_empty() {
        let travel_style = TRAVEL_COLOR.stroke_width(2);
        chart
            .draw_series(std::iter::empty::<PathElement<(f64, f64)>>())?
            .label("pen up")
            .legend(move |(x, y)| DashedPathElement::new(vec![(x, y), (x + 28, y)], 6, 5, travel_style));
    }
    let mut labelled = false;
    for run in &drawn {
        let s = draw_polyline(&mut chart, run, MAIN_COLOR, 3, raster, scale)?;
        if !labelled {
            s.label("drawn")
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 28, y)], drawn_style));
            labelled = true;
        }
    }
    // Stroke order: the number of each stroke beside its start.
    let number_style = text_style(TICK_SIZE - 2.0, TRAVEL_COLOR).pos(Pos::new(HPos::Left, VPos::Bottom));
    chart.draw_series(fig.stroke_starts.iter().enumerate().map(|(k, p)| {
        EmptyElement::at((p[0], p[1]))
            + Circle::new((0, 0), 3, TRAVEL_COLOR.filled())
            + Text::new(format!("{}", k + 1), (4, -3), number_style.clone())
    }))?;
    let norm = |(x, y): (f64, f64)| ((x - x0) / (x1 - x0), (y - y0) / (y1 - y0));
    let mut shapes: Vec<Vec<(f64, f64)>> = ideal
        .iter()
        .chain(drawn.iter())
        .chain(travel.iter())
        .map(|run| run.iter().copied().map(norm).collect())
        .collect();
    if let Some(p) = fig.start {
        let label_style = text_style(LEGEND_SIZE + 1.0, START_COLOR);
        let (tw, th) = body.estimate_text_size("start", &label_style)?;
        let (nx, ny) = norm(p);
        // A rectangle given in pixels relative to the marker (y down), as a
        // closed normalised polyline.
        let px_rect = |x0: f64, y0: f64, x1: f64, y1: f64| -> Vec<(f64, f64)> {
            let (ax, bx) = (nx + x0 / f64::from(pw), nx + x1 / f64::from(pw));
            let (ay, by) = (ny - y1 / f64::from(ph), ny - y0 / f64::from(ph));
            vec![(ax, ay), (bx, ay), (bx, by), (ax, by), (ax, ay), (bx, by)]
        };
        // Put the label where it covers the least of the paths.
        let (tw, th) = (f64::from(tw), f64::from(th));
        struct Spot {
            hits: usize,
            offset: (i32, i32),
            pos: Pos,
            rect: Vec<(f64, f64)>,
        }
        let mut best: Option<Spot> = None;
        for ((ox, oy), h, v) in [
            ((12, 4), HPos::Left, VPos::Top),
            ((12, 0), HPos::Left, VPos::Center),
            ((-12, 0), HPos::Right, VPos::Center),
            ((-12, 4), HPos::Right, VPos::Top),
            ((0, 12), HPos::Center, VPos::Top),
            ((0, -12), HPos::Center, VPos::Bottom),
            ((12, -4), HPos::Left, VPos::Bottom),
            ((-12, -4), HPos::Right, VPos::Bottom),
        ] {
            let (fx, fy) = (f64::from(ox), f64::from(oy));
            let (lx, rx) = match h {
                HPos::Left => (fx, fx + tw),
                HPos::Right => (fx - tw, fx),
                HPos::Center => (fx - tw / 2.0, fx + tw / 2.0),
            };
            let (ty, by) = match v {
                VPos::Top => (fy, fy + th),
                VPos::Bottom => (fy - th, fy),
                VPos::Center => (fy - th / 2.0, fy + th / 2.0),
            };
            let rect = px_rect(lx - 3.0, ty - 3.0, rx + 3.0, by + 3.0);
            let inside = rect
                .iter()
                .all(|&(x, y)| (0.0..=1.0).contains(&x) && (0.0..=1.0).contains(&y));
            let r = [rect[0].0, rect[0].1, rect[2].0, rect[2].1];
            let hits = shapes
                .iter()
                .flat_map(|line| line.windows(2))
                .filter(|seg| segment_hits_rect(seg[0], seg[1], r))
                .count()
                + if inside { 0 } else { 1_000_000 };
            if best.as_ref().is_none_or(|b| hits < b.hits) {
                best = Some(Spot {
                    hits,
                    offset: (ox, oy),
                    pos: Pos::new(h, v),
                    rect,
                });
            }
        }
        let Spot {
            offset, pos, rect, ..
        } = best.expect("eight candidates");
        chart
            .draw_series(std::iter::once(
                EmptyElement::at(p)
                    + Circle::new((0, 0), 7, START_COLOR.filled())
                    + Circle::new((0, 0), 7, WHITE.stroke_width(1))
                    + Text::new("start", offset, label_style.pos(pos)),
            ))?
            .label("start")
            .legend(|(x, y)| Circle::new((x + 14, y), 6, START_COLOR.filled()));
        // The legend must not cover the marker or its label either.
        shapes.push(px_rect(-8.0, -8.0, 8.0, 8.0));
        shapes.push(rect);
    }

    // Legend where it covers the least.
    let labels: Vec<&str> = ["ideal", "pen up", "drawn", "start"]
        .into_iter()
        .zip([
            !ideal.is_empty(),
            !fig.travel.is_empty(),
            !drawn.is_empty(),
            fig.start.is_some(),
        ])
        .filter_map(|(l, present)| present.then_some(l))
        .collect();
    let (bw, bh) = legend_box_px(&labels, 36, 8);
    let (bw, bh) = (bw + LEGEND_INSET + LEGEND_CLEAR, bh + LEGEND_INSET + LEGEND_CLEAR);
    let box_frac = (bw / f64::from(pw), bh / f64::from(ph));
    let pos = {
        use SeriesLabelPosition::*;
        [
            UpperRight,
            UpperLeft,
            LowerRight,
            LowerLeft,
            MiddleRight,
            MiddleLeft,
        ]
        .into_iter()
        .min_by_key(|p| legend_hits(&shapes, p, box_frac))
        .unwrap_or(UpperRight)
    };
    chart
        .configure_series_labels()
        .position(pos)
        .margin(8)
        .legend_area_size(36)
        .label_font(text_style(LEGEND_SIZE, TEXT_COLOR))
        .background_style(WHITE.mix(0.85))
        .border_style(RGBColor(170, 170, 170))
        .draw()?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn torque_fixture(samples: usize) -> (Vec<f64>, Vec<Vec<f64>>, Vec<Vec<f64>>) {
        let time: Vec<f64> = (0..samples).map(|k| k as f64 * 0.04).collect();
        let total = (0..6)
            .map(|j| {
                time.iter()
                    .map(|t| {
                        if j == 5 {
                            0.0
                        } else {
                            -(j as f64 + 1.0) + (t * 0.3).sin()
                        }
                    })
                    .collect()
            })
            .collect();
        let gravity = (0..6)
            .map(|j| {
                time.iter()
                    .map(|_| if j == 5 { 0.0 } else { -(j as f64 + 1.0) })
                    .collect()
            })
            .collect();
        (time, total, gravity)
    }

    #[test]
    fn writes_torque_figure() {
        let dir = tempfile::tempdir().unwrap();
        let (time, total, gravity) = torque_fixture(1001);
        let series = [
            Series {
                label: "total",
                per_joint: &total,
            },
            Series {
                label: "gravity",
                per_joint: &gravity,
            },
        ];
        let labels: Vec<String> = (1..=6).map(|j| format!("joint {j}")).collect();
        let units = ["N m"; 6];
        let rated = [Some(56.0), Some(3.0), None, Some(12.0), Some(12.0), Some(12.0)];
        let plot = TorquePlot {
            title: "test-report: joint torques",
            time: &time,
            series: &series,
            joint_labels: &labels,
            units: &units,
            rated: &rated,
            segment_boundaries: &[0.0, 10.0, 20.0, 40.0],
        };
        let svg = dir.path().join("torques.svg");
        let png = dir.path().join("torques.png");
        write_torques(&svg, &png, &plot).unwrap();
        let png_bytes = std::fs::read(&png).unwrap();
        assert!(png_bytes.starts_with(b"\x89PNG\r\n\x1a\n"));
        let svg_text = std::fs::read_to_string(&svg).unwrap();
        assert!(svg_text.contains("test-report: joint torques"));
        assert!(svg_text.contains("joint 6"));
        assert!(svg_text.contains("time [s]"));
        assert!(svg_text.contains("torque [N m]"));
        assert!(svg_text.contains("DejaVu Sans"));
        // Only the two files, no temporary leftovers.
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 2);
    }

    #[test]
    fn writes_shape_figure() {
        let dir = tempfile::tempdir().unwrap();
        let ideal: Vec<[f64; 2]> = (0..=100)
            .map(|k| {
                let a = k as f64 / 100.0 * std::f64::consts::TAU;
                [30.0 * a.cos(), 30.0 * a.sin()]
            })
            .collect();
        let mut drawn: Vec<[f64; 2]> = ideal.iter().map(|p| [p[0] + 0.3, p[1] - 0.2]).collect();
        drawn[10] = [f64::NAN, 1.0];
        let plot = ShapePlot {
            title: "test shape",
            ideal: &ideal,
            drawn: &drawn,
            start: [30.0, 0.0],
            travel: &[],
            stroke_starts: &[],
        };
        let svg = dir.path().join("shape.svg");
        let png = dir.path().join("shape.png");
        write_shape(&svg, &png, &plot).unwrap();
        let png_bytes = std::fs::read(&png).unwrap();
        assert!(png_bytes.starts_with(b"\x89PNG\r\n\x1a\n"));
        let svg_text = std::fs::read_to_string(&svg).unwrap();
        assert!(svg_text.contains("test shape"));
        assert!(svg_text.contains("wall horizontal [mm]"));
        assert!(svg_text.contains("start"));
    }

    #[test]
    fn shape_figure_draws_pen_up_travel_and_numbers_strokes() {
        let dir = tempfile::tempdir().unwrap();
        let ideal = [
            [0.0, 0.0],
            [10.0, 0.0],
            [f64::NAN, f64::NAN],
            [20.0, 5.0],
            [30.0, 5.0],
        ];
        let travel = [[10.0, 0.0], [20.0, 5.0]];
        let plot = ShapePlot {
            title: "two strokes",
            ideal: &ideal,
            drawn: &ideal,
            start: [0.0, 0.0],
            travel: &travel,
            stroke_starts: &[[0.0, 0.0], [20.0, 5.0]],
        };
        let svg = dir.path().join("shape.svg");
        write_shape(&svg, &dir.path().join("shape.png"), &plot).unwrap();
        let text = std::fs::read_to_string(&svg).unwrap();
        assert!(text.contains("pen up"));
        // The numbers in the stroke colour (SVG text on its own line).
        let numbers: Vec<&str> = text
            .split("<text")
            .filter(|t| {
                let tag = t.split('>').next().unwrap_or("").to_ascii_uppercase();
                tag.contains("FILL=\"#E67814\"")
            })
            .filter_map(|t| t.split('>').nth(1))
            .map(|t| t.split('<').next().unwrap_or("").trim())
            .collect();
        assert_eq!(numbers, ["1", "2"], "stroke numbers");
    }

    #[test]
    fn rejects_empty_input_and_names_the_path() {
        let dir = tempfile::tempdir().unwrap();
        let svg = dir.path().join("empty.svg");
        let png = dir.path().join("empty.png");
        let plot = TorquePlot {
            title: "empty",
            time: &[],
            series: &[],
            joint_labels: &[],
            units: &[],
            rated: &[],
            segment_boundaries: &[],
        };
        let err = format!("{:#}", write_torques(&svg, &png, &plot).unwrap_err());
        assert!(err.contains("empty.svg"), "{err}");
        let shape = ShapePlot {
            title: "empty",
            ideal: &[],
            drawn: &[],
            start: [0.0, 0.0],
            travel: &[],
            stroke_starts: &[],
        };
        assert!(write_shape(&svg, &png, &shape).is_err());
        assert!(!svg.exists() && !png.exists());
    }

    #[test]
    fn survives_non_finite_and_constant_data() {
        let dir = tempfile::tempdir().unwrap();
        let time: Vec<f64> = (0..50).map(f64::from).collect();
        let nan = vec![vec![f64::NAN; 50]];
        let mut mixed = vec![vec![0.0; 50]];
        mixed[0][3] = f64::INFINITY;
        let series = [
            Series {
                label: "total",
                per_joint: &mixed,
            },
            Series {
                label: "nan",
                per_joint: &nan,
            },
        ];
        let plot = TorquePlot {
            title: "odd data",
            time: &time,
            series: &series,
            joint_labels: &["joint 1".to_string()],
            units: &["N"],
            rated: &[Some(f64::NAN)],
            segment_boundaries: &[f64::NAN, 10.0, 1e9],
        };
        let svg = dir.path().join("odd.svg");
        let png = dir.path().join("odd.png");
        write_torques(&svg, &png, &plot).unwrap();
        assert!(std::fs::read_to_string(&svg).unwrap().contains("force [N]"));

        let shape = ShapePlot {
            title: "single point",
            ideal: &[[5.0, 5.0]],
            drawn: &[[f64::NAN, f64::INFINITY]],
            start: [f64::NAN, 0.0],
            travel: &[],
            stroke_starts: &[],
        };
        write_shape(&svg, &png, &shape).unwrap();
        let all_nan = ShapePlot {
            title: "nan",
            ideal: &[[f64::NAN, 0.0]],
            drawn: &[],
            start: [f64::NAN, 0.0],
            travel: &[],
            stroke_starts: &[],
        };
        assert!(write_shape(&svg, &png, &all_nan).is_err());
    }

    #[test]
    fn rejects_inconsistent_lengths() {
        let dir = tempfile::tempdir().unwrap();
        let time = [0.0, 1.0, 2.0];
        let short = vec![vec![1.0, 2.0]];
        let series = [Series {
            label: "total",
            per_joint: &short,
        }];
        let plot = TorquePlot {
            title: "bad",
            time: &time,
            series: &series,
            joint_labels: &["joint 1".to_string()],
            units: &["N m"],
            rated: &[None],
            segment_boundaries: &[],
        };
        let err = format!(
            "{:#}",
            write_torques(&dir.path().join("a.svg"), &dir.path().join("a.png"), &plot).unwrap_err()
        );
        assert!(err.contains("2 values for 3 sample times"), "{err}");
    }

    #[test]
    fn failure_leaves_no_file_behind() {
        let dir = tempfile::tempdir().unwrap();
        let svg = dir.path().join("shape.svg");
        std::fs::write(&svg, "old").unwrap();
        let shape = ShapePlot {
            title: "x",
            ideal: &[[0.0, 0.0], [1.0, 1.0]],
            drawn: &[],
            start: [0.0, 0.0],
            travel: &[],
            stroke_starts: &[],
        };
        // The PNG cannot be written: the SVG must stay as it was, and no
        // temporary file may be left.
        let png = dir.path().join("missing").join("shape.png");
        assert!(write_shape(&svg, &png, &shape).is_err());
        assert_eq!(std::fs::read_to_string(&svg).unwrap(), "old");
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
        // Once it can, both are replaced.
        write_shape(&svg, &dir.path().join("shape.png"), &shape).unwrap();
        assert!(std::fs::read_to_string(&svg).unwrap().starts_with("<svg"));
    }

    #[test]
    fn missing_directory_is_an_error_naming_the_path() {
        let shape = ShapePlot {
            title: "x",
            ideal: &[[0.0, 0.0], [1.0, 1.0]],
            drawn: &[],
            start: [0.0, 0.0],
            travel: &[],
            stroke_starts: &[],
        };
        let svg = Path::new("/nonexistent-scriber-dir/shape.svg");
        let err = format!(
            "{:#}",
            write_shape(svg, &svg.with_extension("png"), &shape).unwrap_err()
        );
        assert!(err.contains("/nonexistent-scriber-dir"), "{err}");
    }

    #[test]
    fn decimation_keeps_global_extremes() {
        let n = 1_000_000;
        let time: Vec<f64> = (0..n).map(|k| k as f64 * 1e-3).collect();
        let mut values: Vec<f64> = (0..n).map(|k| (k as f64 * 1e-3).sin()).collect();
        values[123_457] = 42.0;
        values[876_543] = -17.0;
        values[500_000] = f64::NAN;
        let runs = decimate_runs(&time, &values, MAX_POINTS_PER_SERIES);
        let points: Vec<(f64, f64)> = runs.concat();
        assert!(points.len() <= MAX_POINTS_PER_SERIES, "{}", points.len());
        assert_eq!(runs.len(), 2, "the NaN splits the line");
        let (lo, hi) = bounds(points.iter().map(|p| p.1)).unwrap();
        assert_eq!(hi, 42.0);
        assert_eq!(lo, -17.0);
        assert!(points.contains(&(time[123_457], 42.0)));
        // Order in time is kept.
        assert!(points.windows(2).all(|w| w[0].0 < w[1].0));

        let small = decimate_min_max(&[(0.0, 1.0), (1.0, 2.0)], 10);
        assert_eq!(small.len(), 2);
    }

    #[test]
    fn big_inputs_are_quick() {
        let dir = tempfile::tempdir().unwrap();
        let n = 1_000_000;
        let time: Vec<f64> = (0..n).map(|k| k as f64 * 1e-4).collect();
        let v = vec![time.iter().map(|t| (t * 3.0).sin()).collect::<Vec<f64>>()];
        let series = [Series {
            label: "total",
            per_joint: &v,
        }];
        let plot = TorquePlot {
            title: "big",
            time: &time,
            series: &series,
            joint_labels: &["joint 1".to_string()],
            units: &["N m"],
            rated: &[Some(1.5)],
            segment_boundaries: &[],
        };
        let start = std::time::Instant::now();
        write_torques(&dir.path().join("b.svg"), &dir.path().join("b.png"), &plot).unwrap();
        let path: Vec<[f64; 2]> = time.iter().map(|t| [t.cos() * 50.0, t.sin() * 50.0]).collect();
        let shape = ShapePlot {
            title: "big",
            ideal: &path,
            drawn: &path,
            start: path[0],
            travel: &[],
            stroke_starts: &[],
        };
        write_shape(&dir.path().join("s.svg"), &dir.path().join("s.png"), &shape).unwrap();
        let svg_len = std::fs::metadata(dir.path().join("s.svg")).unwrap().len();
        assert!(svg_len < 5_000_000, "SVG of {svg_len} bytes");
        // Generous: debug builds are slow, but not this slow.
        assert!(start.elapsed().as_secs() < 60);
    }

    #[test]
    fn shape_scales_are_equal() {
        let ((x0, x1), (y0, y1)) = equal_ranges((0.0, 100.0, 0.0, 50.0), (800, 600));
        let (sx, sy) = ((x1 - x0) / 800.0, (y1 - y0) / 600.0);
        assert!((sx - sy).abs() < 1e-12, "{sx} mm/px against {sy} mm/px");
        assert!(x0 < 0.0 && x1 > 100.0 && y0 < 0.0 && y1 > 50.0);
    }

    #[test]
    fn legend_goes_where_the_data_is_not() {
        // Data only in the lower half: the top right corner is free.
        let low = vec![vec![(0.0, 0.1), (1.0, 0.4)]];
        let spot = place_legend(&low, (0.2, 0.3), (0.01, 0.01), (0.02, 0.02));
        assert!(spot.right && spot.range == (0.0, 1.0) && spot.top > 0.9);
        // Data everywhere: the range is stretched to make room.
        let full = vec![vec![(0.0, 0.0), (0.25, 1.0), (0.5, 0.0), (0.75, 1.0), (1.0, 0.0)]];
        let spot = place_legend(&full, (0.2, 0.3), (0.01, 0.01), (0.02, 0.02));
        assert!(spot.range.1 - spot.range.0 > 1.3, "{spot:?}");
    }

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

    /// Runs `work` on a thread and fails if it has not returned within `seconds`, so a
    /// figure that would loop fails this test instead of hanging the suite.
    fn returns_within(seconds: u64, what: &str, work: impl FnOnce() + Send + 'static) {
        let (done, finished) = std::sync::mpsc::channel();
        std::thread::spawn(move || {
            work();
            let _ = done.send(());
        });
        finished
            .recv_timeout(std::time::Duration::from_secs(seconds))
            .unwrap_or_else(|_| panic!("{what}: did not return within {seconds} s"));
    }

    /// A circle of `radius` mm about `center`, with a pen-up move across it.
    fn degenerate_shape(center: f64, radius: f64) -> (Vec<[f64; 2]>, Vec<[f64; 2]>) {
        let circle = (0..=64)
            .map(|k| {
                let a = k as f64 / 64.0 * std::f64::consts::TAU;
                [center + radius * a.cos(), center + radius * a.sin()]
            })
            .collect();
        let travel = vec![[center - radius, center], [center + radius, center]];
        (circle, travel)
    }

    #[test]
    fn shape_figures_return_on_any_finite_geometry() {
        // mm: a drawing scaled to 1e-310 (its points subnormal), a 5e-324 m line, a tiny drawing
        // far from the origin, a huge one, and a point.
        let cases: [(&str, f64, f64); 7] = [
            ("scaled to 1e-310", 0.0, 5e-309),
            ("a 5e-324 m line", 0.0, 5e-321),
            ("the smallest subnormal", 0.0, 5e-324),
            ("tiny far away", 1e6, 1e-12),
            ("huge", 0.0, 1e300),
            ("huge and far", 1e300, 1e290),
            ("a point", 3.0, 0.0),
        ];
        for (what, center, radius) in cases {
            returns_within(60, what, move || {
                let dir = tempfile::tempdir().unwrap();
                let (circle, travel) = degenerate_shape(center, radius);
                let shape = ShapePlot {
                    title: what,
                    ideal: &circle,
                    drawn: &circle,
                    start: circle[0],
                    travel: &travel,
                    stroke_starts: &[circle[0]],
                };
                let written = write_shape(&dir.path().join("s.svg"), &dir.path().join("s.png"), &shape);
                if let Ok(()) = written {
                    let svg = std::fs::read_to_string(dir.path().join("s.svg")).unwrap();
                    assert!(svg.len() < 5_000_000, "{what}: {} bytes of SVG", svg.len());
                }
            });
        }
    }

    #[test]
    fn torque_figures_return_on_degenerate_ranges() {
        let cases: [(&str, f64, f64); 5] = [
            ("subnormal time and values", 5e-324, 5e-324),
            ("zero span", 0.0, 0.0),
            ("huge values", 1.0, 1e300),
            ("tiny values", 1.0, 1e-310),
            ("huge time", 1e300, 1.0),
        ];
        for (what, dt, amplitude) in cases {
            returns_within(60, what, move || {
                let dir = tempfile::tempdir().unwrap();
                let time: Vec<f64> = (0..100).map(|k| k as f64 * dt).collect();
                let v = vec![time
                    .iter()
                    .enumerate()
                    .map(|(k, _)| amplitude * (k as f64 * 0.3).sin())
                    .collect::<Vec<f64>>()];
                let series = [Series {
                    label: "total",
                    per_joint: &v,
                }];
                let boundaries = [time[50]];
                let plot = TorquePlot {
                    title: what,
                    time: &time,
                    series: &series,
                    joint_labels: &["joint 1".to_string()],
                    units: &["N m"],
                    rated: &[Some(amplitude)],
                    segment_boundaries: &boundaries,
                };
                let _ = write_torques(&dir.path().join("t.svg"), &dir.path().join("t.png"), &plot);
            });
        }
    }

    #[test]
    fn dashes_and_ticks_are_bounded_on_degenerate_scales() {
        let run = [(0.0, 0.0), (1.0, 0.0)];
        for scale in [f64::INFINITY, 1e300, f64::MAX, 0.0, f64::NAN] {
            let dashed = dashes(&run, (scale, scale), 6.0, 5.0);
            let points: usize = dashed.iter().map(Vec::len).sum();
            assert!(points <= 2 * MAX_DASHES + 4, "scale {scale}: {points} points");
        }
        for (lo, hi) in [
            (0.0, 5e-324),
            (0.0, 1e-310),
            (-1e308, 1e308),
            (1e300, 1e300 + 1e285),
            (0.0, 0.0),
        ] {
            let t = nice_ticks(lo, hi, usize::MAX);
            assert!(t.major.len() <= 1001 && t.minor.len() <= 1001, "[{lo}, {hi}]");
            let ((x0, x1), (y0, y1)) = equal_ranges((lo, hi, lo, hi), (800, 600));
            assert!(x1 > x0 && y1 > y0, "[{lo}, {hi}]: {x0} {x1}");
            assert!(
                ((x1 - x0) / 800.0).is_normal(),
                "[{lo}, {hi}]: a normal scale, not {}",
                x1 - x0
            );
        }
    }
}
