//! The sweep's heatmap: the first varied key down the rows, the second across the columns,
//! each cell coloured by the limiting joint's share of its rated torque (or the force
//! headroom); cells with no feasible run grey with the letter of their first violation, cells
//! whose runs could not be built or simulated marked `x`. With more than two varied keys a
//! cell shows the best run over the other keys' values (the title says so). The best run of
//! the sweep is framed.
//!
//! Built a row at a time as the rows arrive ([`Heatmap::add`]): one small cell per
//! combination of the first two keys' values, whatever the other keys.

use super::rows::Row;
use super::Grid;
use crate::cli::HeatmapColor;
use crate::output::figures::chart::axis::fmt_short;
use crate::output::figures::chart::style::{
    bold_font, ensure_fonts, font, text_style, AXIS_DESC_SIZE, NOTE_COLOR, NOTE_SIZE, TEXT_COLOR, TICK_SIZE,
};
use crate::output::figures::chart::{titled_page, write_both, DrawResult, Figure};
use anyhow::Result;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use scriber::task::summary::ViolationKind;
use std::path::Path;

/// The most cells a heatmap draws (a 200 x 200 grid); a larger grid of the first two keys is
/// left to the CSV.
pub const MAX_HEATMAP_CELLS: usize = 40_000;

/// A grid cell with no feasible run is not drawn with a colour but with this fill.
const INFEASIBLE_FILL: RGBColor = RGBColor(205, 205, 205);
/// A cell whose runs could not be built or simulated.
const FAILED_FILL: RGBColor = RGBColor(255, 255, 255);
/// The size of the picture, px.
const SIZE: (u32, u32) = (1000, 820);

/// What a cell shows: its best run so far.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Cell {
    /// No run yet.
    Empty,
    /// Every run so far failed to build or simulate.
    Failed,
    /// No feasible run; the first violation of the first infeasible one.
    Infeasible(Option<ViolationKind>),
    /// The best feasible run's coloured value (none: no rating, no headroom).
    Feasible(Option<f64>),
}

impl Cell {
    fn rank(&self) -> u8 {
        match self {
            Cell::Empty => 0,
            Cell::Failed => 1,
            Cell::Infeasible(_) => 2,
            Cell::Feasible(_) => 3,
        }
    }
}

/// The heatmap being filled.
pub struct Heatmap {
    row_key: String,
    row_values: Vec<String>,
    col_key: String,
    col_values: Vec<String>,
    /// The other varied keys, a cell's best is over.
    others: Vec<String>,
    color: HeatmapColor,
    cells: Vec<Cell>,
    /// The axes' lengths, to place a run.
    lengths: Vec<usize>,
}

impl Heatmap {
    /// An empty heatmap of `grid`'s first two axes (the grid has at least two).
    pub fn new(grid: &Grid, color: HeatmapColor) -> Self {
        let (rows, cols) = (&grid.axes[0], &grid.axes[1]);
        Heatmap {
            row_key: rows.key.clone(),
            row_values: rows.values.clone(),
            col_key: cols.key.clone(),
            col_values: cols.values.clone(),
            others: grid.axes[2..].iter().map(|a| a.key.clone()).collect(),
            color,
            cells: vec![Cell::Empty; rows.values.len() * cols.values.len()],
            lengths: grid.axes.iter().map(|a| a.values.len()).collect(),
        }
    }

    /// How many cells the heatmap of `grid` would have.
    pub fn cells_of(grid: &Grid) -> usize {
        grid.axes[0].values.len() * grid.axes[1].values.len()
    }

    /// The cell (row, column) of run `index`.
    fn place(&self, index: usize) -> (usize, usize) {
        let rest: usize = self.lengths[2..].iter().product();
        let i = index / rest;
        (i / self.lengths[1], i % self.lengths[1])
    }

    /// Takes a row into its cell: a feasible run beats an infeasible one, which beats a failed
    /// one; among feasible runs the smaller share (or the larger headroom) wins, the earlier
    /// on ties.
    pub fn add(&mut self, row: &Row) {
        let (r, c) = self.place(row.index);
        let new = match &row.outcome {
            Err(_) => Cell::Failed,
            Ok(m) if !m.feasible => Cell::Infeasible(
                m.first_violation
                    .and_then(|key| ViolationKind::ALL.into_iter().find(|k| k.key() == key)),
            ),
            Ok(m) => Cell::Feasible(match self.color {
                HeatmapColor::Share => m.limiting_share,
                HeatmapColor::Headroom => m.force_headroom_n,
            }),
        };
        let cell = &mut self.cells[r * self.col_values.len() + c];
        let better = match (&*cell, &new) {
            (old, new) if new.rank() != old.rank() => new.rank() > old.rank(),
            (Cell::Feasible(old), Cell::Feasible(new)) => match self.color {
                HeatmapColor::Share => new.unwrap_or(0.0) < old.unwrap_or(0.0),
                HeatmapColor::Headroom => new.unwrap_or(f64::NEG_INFINITY) > old.unwrap_or(f64::NEG_INFINITY),
            },
            _ => false,
        };
        if better {
            *cell = new;
        }
    }

    /// Draws the heatmap to `svg` and `png`; `best`, the sweep's best run, is framed.
    pub fn write(&self, svg: &Path, png: &Path, best: Option<usize>) -> Result<()> {
        ensure_fonts()?;
        let figure = HeatmapFigure {
            map: self,
            best: best.map(|i| self.place(i)),
        };
        write_both(svg, png, SIZE, &figure)
    }

    fn title(&self) -> String {
        let what = match self.color {
            HeatmapColor::Share => "Limiting joint's share of its rated torque",
            HeatmapColor::Headroom => "Force headroom, N",
        };
        let mut title = format!("{what}: {} x {}", self.row_key, self.col_key);
        if !self.others.is_empty() {
            title.push_str(&format!(" (best over {})", self.others.join(", ")));
        }
        title
    }

    /// The range of the feasible cells' finite values.
    fn range(&self) -> Option<(f64, f64)> {
        let values = self.cells.iter().filter_map(|c| match c {
            Cell::Feasible(Some(v)) if v.is_finite() => Some(*v),
            _ => None,
        });
        crate::output::figures::chart::axis::bounds(values)
    }
}

struct HeatmapFigure<'a> {
    map: &'a Heatmap,
    best: Option<(usize, usize)>,
}

impl Figure for HeatmapFigure<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>, _raster: bool) -> DrawResult<DB> {
        draw_heatmap(root, self.map, self.best)
    }
}

/// Viridis, in five stops: dark blue-purple for the low end, yellow for the high.
fn colour(t: f64) -> RGBColor {
    const STOPS: [(f64, f64, f64); 5] = [
        (68.0, 1.0, 84.0),
        (59.0, 82.0, 139.0),
        (33.0, 145.0, 140.0),
        (94.0, 201.0, 98.0),
        (253.0, 231.0, 37.0),
    ];
    let t = if t.is_finite() { t.clamp(0.0, 1.0) } else { 1.0 };
    let x = t * (STOPS.len() - 1) as f64;
    let i = (x.floor() as usize).min(STOPS.len() - 2);
    let f = x - i as f64;
    let (a, b) = (STOPS[i], STOPS[i + 1]);
    let mix = |p: f64, q: f64| (p + (q - p) * f).round() as u8;
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// One letter a violation kind, for the grey cells.
fn letter(kind: Option<ViolationKind>) -> &'static str {
    match kind {
        Some(ViolationKind::PositionLimit) => "L",
        Some(ViolationKind::VelocityLimit) => "V",
        Some(ViolationKind::AccelerationLimit) => "A",
        Some(ViolationKind::RatedTorque) => "T",
        Some(ViolationKind::Tracking) => "P",
        Some(ViolationKind::Reach) => "R",
        Some(ViolationKind::WallCrossing) => "W",
        None => "?",
    }
}

/// A cell's value as its label says it.
fn label(color: HeatmapColor, v: f64) -> String {
    match color {
        HeatmapColor::Share => format!("{:.0}%", v * 100.0),
        HeatmapColor::Headroom if v.is_infinite() => "inf".into(),
        HeatmapColor::Headroom => format!("{v:.0}"),
    }
}

/// A value as a tick label: a number to 4 significant digits (`31.67`, not `31.666666667`),
/// anything else as written (cut when long).
fn tick_text(value: &str) -> String {
    match value.parse::<f64>() {
        Ok(v) if v.is_finite() && v != 0.0 && v.abs() < 1e6 => {
            let decimals = (3 - v.abs().log10().floor() as i32).clamp(0, 12) as usize;
            let text = format!("{v:.decimals$}");
            let text = if text.contains('.') {
                text.trim_end_matches('0').trim_end_matches('.').to_string()
            } else {
                text
            };
            if text.len() < value.len() {
                text
            } else {
                value.to_string()
            }
        }
        _ if value.chars().count() > 16 => format!("{}...", value.chars().take(14).collect::<String>()),
        _ => value.to_string(),
    }
}

fn draw_heatmap<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    map: &Heatmap,
    best: Option<(usize, usize)>,
) -> DrawResult<DB> {
    let body = titled_page(root, &map.title())?;
    let (w, h) = body.dim_in_pixel();
    let (upper, legend) = body.split_vertically(h.saturating_sub(64));
    let (plot, bar) = upper.split_horizontally(w.saturating_sub(150));
    let (nr, nc) = (map.row_values.len(), map.col_values.len());
    let range = map.range();
    let tick = text_style(TICK_SIZE, TEXT_COLOR);

    // Tick labels are the cells' values, short; the row labels' width sizes their area.
    let col_text: Vec<String> = map.col_values.iter().map(|v| tick_text(v)).collect();
    let row_text: Vec<String> = map.row_values.iter().map(|v| tick_text(v)).collect();
    let width = |t: &String| font(TICK_SIZE).box_size(t).map_or(8 * t.len() as u32, |b| b.0);
    let row_w = row_text.iter().map(width).max().unwrap_or(40);
    let col_w = col_text.iter().map(width).max().unwrap_or(40);
    let mut chart = ChartBuilder::on(&plot)
        .margin(12)
        .x_label_area_size(64)
        .y_label_area_size(row_w + 52)
        .build_cartesian_2d(0..nc as i32, 0..nr as i32)?;
    chart
        .configure_mesh()
        .disable_mesh()
        // The labels are the cells' values, written below at the cells' centres.
        .x_labels(1)
        .y_labels(1)
        .x_label_formatter(&|_| String::new())
        .y_label_formatter(&|_| String::new())
        .x_desc(map.col_key.as_str())
        .y_desc(map.row_key.as_str())
        .axis_desc_style(font(AXIS_DESC_SIZE).color(&TEXT_COLOR))
        .label_style(tick.clone())
        .draw()?;
    // The tick labels at the cells' centres (a category each, not a number line), as many as
    // fit without overlapping.
    let (x0, y1) = chart.backend_coord(&(0, 0));
    let (x1, y0) = chart.backend_coord(&(nc as i32, nr as i32));
    let to_px = |col: f64, row: f64| -> (i32, i32) {
        let x = x0 as f64 + (x1 - x0) as f64 * col / nc as f64;
        let y = y1 as f64 + (y0 - y1) as f64 * row / nr as f64;
        (x.round() as i32, y.round() as i32)
    };
    let cell_w = f64::from((x1 - x0).max(1)) / nc as f64;
    let cell_h = f64::from((y1 - y0).max(1)) / nr as f64;
    let col_step = ((f64::from(col_w) + 14.0) / cell_w).ceil().max(1.0) as usize;
    let row_step = ((TICK_SIZE + 8.0) / cell_h).ceil().max(1.0) as usize;
    for (c, text) in col_text.into_iter().enumerate() {
        if c % col_step == 0 {
            let (x, y) = to_px(c as f64 + 0.5, 0.0);
            root.draw(&Text::new(
                text,
                (x, y + 8),
                tick.pos(Pos::new(HPos::Center, VPos::Top)),
            ))?;
        }
    }
    for (r, text) in row_text.into_iter().enumerate() {
        if r % row_step == 0 {
            let (x, y) = to_px(0.0, r as f64 + 0.5);
            root.draw(&Text::new(
                text,
                (x - 8, y),
                tick.pos(Pos::new(HPos::Right, VPos::Center)),
            ))?;
        }
    }

    let scale = |v: f64| match range {
        Some((lo, hi)) if hi > lo => (v - lo) / (hi - lo),
        _ => 0.5,
    };
    // Labels in the cells when they are large enough to read.
    let cell_px = {
        let (a, b) = (to_px(0.0, 0.0), to_px(1.0, 1.0));
        ((b.0 - a.0).abs()).min((a.1 - b.1).abs())
    };
    let in_cell = cell_px >= 44;
    let cell_font = (f64::from(cell_px.max(1)) * 0.28).clamp(9.0, 18.0);
    for r in 0..nr {
        for c in 0..nc {
            let cell = map.cells[r * nc + c];
            let (fill, text) = match cell {
                Cell::Empty | Cell::Failed => (FAILED_FILL, "x".to_string()),
                Cell::Infeasible(kind) => (INFEASIBLE_FILL, letter(kind).to_string()),
                Cell::Feasible(Some(v)) => (
                    colour(scale(v)),
                    if in_cell {
                        label(map.color, v)
                    } else {
                        String::new()
                    },
                ),
                Cell::Feasible(None) => (colour(0.0), if in_cell { "-".into() } else { String::new() }),
            };
            let (ci, ri) = (c as i32, r as i32);
            chart.draw_series(std::iter::once(Rectangle::new(
                [(ci, ri), (ci + 1, ri + 1)],
                fill.filled(),
            )))?;
            chart.draw_series(std::iter::once(Rectangle::new(
                [(ci, ri), (ci + 1, ri + 1)],
                WHITE.stroke_width(1),
            )))?;
            if !text.is_empty() {
                let dark = match cell {
                    Cell::Feasible(v) => scale(v.unwrap_or(0.0)) < 0.55,
                    _ => false,
                };
                let colour = if dark { WHITE } else { TEXT_COLOR };
                let size = if matches!(cell, Cell::Feasible(_)) {
                    cell_font
                } else {
                    cell_font.max(11.0)
                };
                let (x, y) = to_px(c as f64 + 0.5, r as f64 + 0.5);
                root.draw(&Text::new(
                    text,
                    (x, y),
                    bold_font(size)
                        .color(&colour)
                        .pos(Pos::new(HPos::Center, VPos::Center)),
                ))?;
            }
        }
    }
    if let Some((r, c)) = best {
        let (ci, ri) = (c as i32, r as i32);
        chart.draw_series(std::iter::once(Rectangle::new(
            [(ci, ri), (ci + 1, ri + 1)],
            BLACK.stroke_width(4),
        )))?;
    }

    // The colour bar.
    if let Some((lo, hi)) = range {
        let (bw, bh) = bar.dim_in_pixel();
        let (top, bottom) = (40i32, bh as i32 - 90);
        let (left, right) = (16i32, 44i32);
        let steps = 100;
        for k in 0..steps {
            let t0 = k as f64 / steps as f64;
            let y = |t: f64| bottom - ((bottom - top) as f64 * t).round() as i32;
            bar.draw(&Rectangle::new(
                [(left, y(t0 + 1.0 / steps as f64)), (right, y(t0))],
                colour(t0 + 0.5 / steps as f64).filled(),
            ))?;
        }
        bar.draw(&Rectangle::new(
            [(left, top), (right, bottom)],
            TEXT_COLOR.stroke_width(1),
        ))?;
        let name = |v: f64| match map.color {
            HeatmapColor::Share => format!("{:.1}%", v * 100.0),
            HeatmapColor::Headroom => format!("{} N", fmt_short(v)),
        };
        let _ = bw;
        bar.draw(&Text::new(
            name(hi),
            (right + 6, top),
            tick.pos(Pos::new(HPos::Left, VPos::Center)),
        ))?;
        bar.draw(&Text::new(
            name(lo),
            (right + 6, bottom),
            tick.pos(Pos::new(HPos::Left, VPos::Center)),
        ))?;
        if hi > lo {
            bar.draw(&Text::new(
                name((lo + hi) / 2.0),
                (right + 6, (top + bottom) / 2),
                tick.pos(Pos::new(HPos::Left, VPos::Center)),
            ))?;
        }
    }

    // What the marks mean.
    let mut kinds: Vec<Option<ViolationKind>> = Vec::new();
    let mut failed = false;
    for cell in &map.cells {
        match cell {
            Cell::Infeasible(k) if !kinds.contains(k) => kinds.push(*k),
            Cell::Failed | Cell::Empty => failed = true,
            _ => {}
        }
    }
    kinds.sort_by_key(|k| {
        k.map_or(99, |k| {
            ViolationKind::ALL.iter().position(|x| *x == k).unwrap_or(98)
        })
    });
    let mut lines = Vec::new();
    if !kinds.is_empty() {
        let each: Vec<String> = kinds
            .iter()
            .map(|k| format!("{} {}", letter(*k), k.map_or("unknown", |k| k.label())))
            .collect();
        lines.push(format!(
            "grey: not feasible, by first violation: {}",
            each.join(", ")
        ));
    }
    let mut second = Vec::new();
    if failed {
        second.push("x: could not be built or simulated (the CSV's error column)".to_string());
    }
    if best.is_some() {
        second.push("framed: the best run (largest force headroom)".to_string());
    }
    if !second.is_empty() {
        lines.push(second.join("; "));
    }
    let note = text_style(NOTE_SIZE, NOTE_COLOR);
    for (i, line) in lines.iter().enumerate() {
        legend.draw(&Text::new(line.as_str(), (12, 8 + 24 * i as i32), note.clone()))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn colours_run_from_the_first_stop_to_the_last() {
        assert_eq!(colour(0.0), RGBColor(68, 1, 84));
        assert_eq!(colour(1.0), RGBColor(253, 231, 37));
        assert_eq!(colour(f64::INFINITY), RGBColor(253, 231, 37));
        assert_eq!(colour(-3.0), RGBColor(68, 1, 84));
    }

    #[test]
    fn tick_labels_are_short() {
        assert_eq!(tick_text("31.666666666666668"), "31.67");
        assert_eq!(tick_text("1.4486206896551725"), "1.449");
        assert_eq!(tick_text("0.25"), "0.25");
        assert_eq!(tick_text("-0.1"), "-0.1");
        assert_eq!(tick_text("300"), "300");
        assert_eq!(tick_text("0.0001234567"), "0.0001235");
        assert_eq!(tick_text("ur5e"), "ur5e");
        assert_eq!(tick_text("[0.5, 0, 0.4]"), "[0.5, 0, 0.4]");
    }
}
