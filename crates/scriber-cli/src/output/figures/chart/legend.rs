//! Legend placement: where a legend box, or a label, covers the least of the data, and the size
//! of the legend box plotters draws.

use plotters::prelude::*;

use super::style::{font, LEGEND_SIZE};

/// Distance of a legend box from the edges of the plotting area, px.
pub const LEGEND_INSET: f64 = 5.0;
/// Free space kept between a legend box and the data, px.
pub const LEGEND_CLEAR: f64 = 12.0;

/// Does the segment `a`-`b` touch the axis-aligned rectangle `r`
/// (`[x0, y0, x1, y1]`)? Liang-Barsky clipping.
pub fn segment_hits_rect(a: (f64, f64), b: (f64, f64), r: [f64; 4]) -> bool {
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
pub fn legend_hits(lines: &[Vec<(f64, f64)>], pos: &SeriesLabelPosition, box_frac: (f64, f64)) -> usize {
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
pub struct LegendSpot {
    /// Right side of the plotting area (else left).
    pub right: bool,
    /// Top edge of the box, normalised in the final y range (0..1, y up).
    pub top: f64,
    /// Final y range as fractions of the given one; `(0.0, 1.0)` when the
    /// range is unchanged, e.g. `(-0.4, 1.0)` when stretched downwards.
    pub range: (f64, f64),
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
pub fn place_legend(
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
pub fn legend_box_px(labels: &[&str], legend_area: u32, margin: u32) -> (f64, f64) {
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

#[cfg(test)]
mod tests {
    use super::*;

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
}
