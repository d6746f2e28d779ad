//! The fastest timing's figure (`speed.svg`, `speed.png`): the pen's speed along the path
//! against time, each stretch coloured by the limit that binds there.

use std::path::Path;

use anyhow::{bail, Context, Result};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::RGBColor;

use super::chart::axis::{nice_ticks, padded_range, Axis};
use super::chart::lines::draw_polyline;
use super::chart::style::{
    ensure_fonts, font, text_style, AXIS_DESC_SIZE, LEGEND_SIZE, MAIN_COLOR, MAJOR_GRID, MINOR_GRID,
    OTHER_COLORS, TEXT_COLOR, TICK_SIZE,
};
use super::chart::{titled_page, write_both, DrawResult, Figure};
use scriber::task::fastest::ProfilePoint;

/// The pen's speed over time by binding limit.
#[derive(Debug, Clone, Copy)]
pub struct SpeedPlot<'a> {
    /// Figure title.
    pub title: &'a str,
    /// The profile, in time order.
    pub profile: &'a [ProfilePoint],
}

const SIZE: (u32, u32) = (1600, 700);
/// Pixels right of the plot for the legend.
const LEGEND_COLUMN: u32 = 260;
const UNBOUND_COLOR: RGBColor = RGBColor(160, 160, 160);
/// At most this many points are drawn (the profile is thinned evenly, keeping every point
/// where the binding limit changes).
const MAX_POINTS: usize = 6000;

/// Runs of `(time, speed)` points drawn in one colour.
type Runs = Vec<Vec<(f64, f64)>>;

struct SpeedFigure {
    title: String,
    x_range: (f64, f64),
    y_range: (f64, f64),
    /// (label, colour, runs of points).
    classes: Vec<(String, RGBColor, Runs)>,
}

/// Writes the figure as SVG to `svg_path` and PNG to `png_path`, atomically.
///
/// # Errors
/// An empty profile, or a file that cannot be written; the message names the paths.
pub fn write_speed(svg_path: &Path, png_path: &Path, plot: &SpeedPlot) -> Result<()> {
    let run = || -> Result<()> {
        ensure_fonts()?;
        let fig = prepare(plot)?;
        write_both(svg_path, png_path, SIZE, &fig)
    };
    run().with_context(|| {
        format!(
            "cannot write the speed plot to {} and {}",
            crate::output::set::shown(svg_path).display(),
            crate::output::set::shown(png_path).display()
        )
    })
}

/// The figure as SVG text, for the report.
///
/// # Errors
/// An empty profile, or a drawing error.
pub fn speed_svg(plot: &SpeedPlot) -> Result<String> {
    ensure_fonts()?;
    let fig = prepare(plot)?;
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, SIZE).into_drawing_area();
        fig.draw(&root, false)
            .map_err(|e| anyhow::anyhow!("rendering the speed plot failed: {e}"))?;
        root.present()
            .map_err(|e| anyhow::anyhow!("rendering the speed plot failed: {e}"))?;
    }
    Ok(svg)
}

fn prepare(plot: &SpeedPlot) -> Result<SpeedFigure> {
    let profile = plot.profile;
    if profile.len() < 2 {
        bail!("the profile has {} points, fewer than two", profile.len());
    }
    let every = profile.len().div_ceil(MAX_POINTS).max(1);
    // Labels in order of first appearance; each stretch from a point to the next takes the
    // point's binding.
    let mut classes: Vec<(Option<scriber::task::fastest::Limit>, Runs)> = Vec::new();
    let mut current: Option<usize> = None;
    for (k, p) in profile.iter().enumerate() {
        let changes = k == 0 || profile[k - 1].binding != p.binding;
        let last = k + 1 == profile.len();
        if !(changes || last || k % every == 0) {
            continue;
        }
        let point = (p.time, p.speed);
        if let Some(c) = current {
            // Close the previous stretch at this point.
            classes[c].1.last_mut().expect("a run").push(point);
        }
        if changes {
            let c = match classes.iter().position(|(b, _)| *b == p.binding) {
                Some(c) => c,
                None => {
                    classes.push((p.binding, Vec::new()));
                    classes.len() - 1
                }
            };
            classes[c].1.push(vec![point]);
            current = Some(c);
        }
    }
    let end = profile.last().map_or(1.0, |p| p.time);
    // The legend lists the limits by how long each binds, longest first, with its share of
    // the time; "no limit binds" last.
    let seconds = |runs: &[Vec<(f64, f64)>]| -> f64 { runs.iter().map(|r| r[r.len() - 1].0 - r[0].0).sum() };
    classes.sort_by(|a, b| {
        (a.0.is_none(), -seconds(&a.1))
            .partial_cmp(&(b.0.is_none(), -seconds(&b.1)))
            .unwrap_or(std::cmp::Ordering::Equal)
    });
    let mut palette = std::iter::once(MAIN_COLOR)
        .chain(OTHER_COLORS.iter().copied())
        .cycle();
    let mut coloured = Vec::new();
    for (binding, runs) in classes {
        let share = if end > 0.0 {
            100.0 * seconds(&runs) / end
        } else {
            0.0
        };
        let (name, colour) = match binding {
            Some(limit) => (limit.describe(), palette.next().expect("a cycle")),
            None => ("no limit binds".to_string(), UNBOUND_COLOR),
        };
        coloured.push((format!("{name} ({share:.0}%)"), colour, runs));
    }
    let top = profile.iter().map(|p| p.speed).fold(0.0, f64::max);
    Ok(SpeedFigure {
        title: plot.title.to_string(),
        x_range: (0.0, if end > 0.0 { end } else { 1.0 }),
        y_range: (0.0, padded_range(0.0, if top > 0.0 { top } else { 1.0 }).1),
        classes: coloured,
    })
}

impl Figure for SpeedFigure {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>, raster: bool) -> DrawResult<DB> {
        let area = titled_page(root, &self.title)?;
        let (x0, x1) = self.x_range;
        let (y0, y1) = self.y_range;
        let (xt, yt) = (nice_ticks(x0, x1, 12), nice_ticks(y0, y1, 8));
        // The legend goes in a column right of the plot: the profile fills its whole area.
        let mut chart = ChartBuilder::on(&area)
            .margin(12)
            .margin_right(LEGEND_COLUMN)
            .x_label_area_size(56)
            .y_label_area_size(90)
            .build_cartesian_2d(Axis::new(x0, x1, &xt), Axis::new(y0, y1, &yt))?;
        let (xf, yf) = (xt.format, yt.format);
        chart
            .configure_mesh()
            .bold_line_style(MAJOR_GRID.stroke_width(1))
            .light_line_style(MINOR_GRID.stroke_width(1))
            .x_desc("time [s]")
            .y_desc("pen speed along the path [m/s]")
            .axis_desc_style(text_style(AXIS_DESC_SIZE, TEXT_COLOR))
            .label_style(font(TICK_SIZE).color(&TEXT_COLOR))
            .x_label_formatter(&|v| xf.label(*v))
            .y_label_formatter(&|v| yf.label(*v))
            .draw()?;
        let (w, h) = chart.plotting_area().dim_in_pixel();
        let scale = (
            f64::from(w) / (self.x_range.1 - self.x_range.0),
            f64::from(h) / (self.y_range.1 - self.y_range.0),
        );
        for (_, colour, runs) in &self.classes {
            for run in runs {
                draw_polyline(&mut chart, run, *colour, 3, raster, scale)?;
            }
        }
        // The legend, in its column: a swatch and the limit's name a class.
        let left = area.dim_in_pixel().0 as i32 - LEGEND_COLUMN as i32 + 14;
        area.draw(&Text::new(
            "binding limit",
            (left, 24),
            text_style(LEGEND_SIZE, TEXT_COLOR),
        ))?;
        for (k, (label, colour, _)) in self.classes.iter().enumerate() {
            let y = 56 + 28 * k as i32;
            area.draw(&Rectangle::new(
                [(left, y + 4), (left + 28, y + 10)],
                colour.filled(),
            ))?;
            area.draw(&Text::new(
                label.as_str(),
                (left + 38, y),
                text_style(LEGEND_SIZE, TEXT_COLOR),
            ))?;
        }
        Ok(())
    }
}
