//! Polylines: series split into runs at non-finite values and thinned for display, lines cut
//! into dashes, and wide lines drawn so that they come out smooth on the bitmap backend too.

use plotters::chart::SeriesAnno;
use plotters::coord::cartesian::Cartesian2d;
use plotters::prelude::*;
use plotters::style::RGBColor;

use super::axis::Axis;

/// If a series is broken by non-finite values into more pieces than this, the
/// pieces are joined instead (hundreds of tiny fragments would draw nothing
/// useful and make the SVG huge).
const MAX_RUNS: usize = 200;

/// Splits `(time[k], values[k])` into runs of finite samples (a non-finite
/// time or value ends a run) and decimates each run so that all runs together
/// have at most about `max_points` points, keeping the minimum and the maximum
/// of every bucket so that peaks survive.
pub fn decimate_runs(time: &[f64], values: &[f64], max_points: usize) -> Vec<Vec<(f64, f64)>> {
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
pub fn decimate_min_max(points: &[(f64, f64)], max_points: usize) -> Vec<(f64, f64)> {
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
pub fn thin_path(points: &[[f64; 2]], min_step: f64) -> Vec<Vec<(f64, f64)>> {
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
pub fn thin_run(run: &[(f64, f64)], scale: (f64, f64), min_px: f64) -> Vec<(f64, f64)> {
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
pub const MAX_DASHES: usize = 100_000;

/// Cuts a polyline into dashes `dash` pixels long with gaps of `gap` pixels,
/// measured along the line. `scale` is pixels per data unit on x and y.
pub fn dashes(run: &[(f64, f64)], scale: (f64, f64), dash: f64, gap: f64) -> Vec<Vec<(f64, f64)>> {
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

pub type Chart<'a, DB> = ChartContext<'a, DB, Cartesian2d<Axis, Axis>>;

/// Draws a polyline `width` pixels wide and returns its series annotation
/// (for the legend).
///
/// The bitmap backend turns a wide polyline into one polygon with mitred
/// joins on integer vertices, which comes out ragged, with hair-like spikes
/// at sharp turns. On a raster backend a wide line is therefore drawn as
/// several anti-aliased 1-pixel lines offset by whole pixels (a round brush).
/// `scale` is pixels per data unit on x and y.
pub fn draw_polyline<'c, 'a: 'c, DB: DrawingBackend + 'a>(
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
