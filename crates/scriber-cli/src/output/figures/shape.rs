//! The shape figure (`shape.svg`, `shape.png`): the ideal path against the one the pen drew on
//! the wall, on equal scales, with the pen-up travel, the stroke numbers and the start.

use std::path::Path;

use anyhow::{bail, Context, Result};
use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters::style::RGBColor;

use super::chart::axis::{bounds, equal_ranges, nice_ticks, Axis, Ticks};
use super::chart::legend::{legend_box_px, legend_hits, segment_hits_rect, LEGEND_CLEAR, LEGEND_INSET};
use super::chart::lines::{dashes, draw_polyline};
use super::chart::style::{
    ensure_fonts, text_style, AXIS_DESC_SIZE, LEGEND_SIZE, MAIN_COLOR, MAJOR_GRID, MINOR_GRID, TEXT_COLOR,
    TICK_SIZE,
};
use super::chart::{titled_page, write_both, DrawResult, Figure};
use crate::output::decimate::thin_path;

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

const SHAPE_SIZE: u32 = 1000;
const IDEAL_COLOR: RGBColor = RGBColor(110, 110, 110);
const IDEAL_BAND_COLOR: RGBColor = RGBColor(214, 214, 214);
const IDEAL_BAND_WIDTH: u32 = 10;
const START_COLOR: RGBColor = RGBColor(200, 30, 30);
/// Colour of pen-up travel and stroke numbers.
const TRAVEL_COLOR: RGBColor = RGBColor(230, 120, 20);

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
    let body = titled_page(root, &fig.title)?;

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
}
