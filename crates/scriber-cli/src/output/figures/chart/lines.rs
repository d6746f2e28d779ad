//! Polylines: cut into dashes, and drawn wide so that they come out smooth on the bitmap
//! backend too. Series are split at their non-finite values and thinned for display by
//! [`crate::output::decimate`].

use plotters::chart::SeriesAnno;
use plotters::coord::cartesian::Cartesian2d;
use plotters::prelude::*;
use plotters::style::RGBColor;

use super::axis::Axis;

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
