//! The joint-torque figure (`torques.svg`, `torques.png`): one panel per joint, with every
//! torque series of the run over time, the rated torques, the segment boundaries, and a legend
//! where it covers no data.

use std::path::Path;

use anyhow::{bail, Context, Result};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters::style::RGBColor;

use super::chart::axis::{bounds, fmt_short, nice_ticks, padded_range, Axis, Ticks};
use super::chart::legend::{legend_box_px, place_legend, LEGEND_CLEAR, LEGEND_INSET};
use super::chart::lines::draw_polyline;
use super::chart::style::{
    bold_font, ensure_fonts, fitting_size, font, text_style, AXIS_DESC_SIZE, CAPTION_SIZE, LEGEND_SIZE,
    MAIN_COLOR, MAJOR_GRID, MINOR_GRID, NOTE_COLOR, NOTE_SIZE, OTHER_COLORS, TEXT_COLOR, TICK_SIZE,
};
use super::chart::{titled_page, write_both, DrawResult, Figure};
use crate::output::decimate::{min_max_runs, thin_run};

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
    /// lines, when there are at most [`MAX_TIME_LINES`] of them.
    pub segment_boundaries: &'a [f64],
    /// Times in s where a stroke starts (empty for a single stroke): drawn
    /// instead of too many segment boundaries, as lines when few, else as
    /// ticks along each panel's top edge.
    pub stroke_starts: &'a [f64],
}

/// Vertical lines a panel takes before they hide the curves (a panel is some
/// 500 px wide: 48 lines leave about 10 px between them on average).
pub const MAX_TIME_LINES: usize = 48;

/// How the run's segments or strokes are marked along the time axis.
#[derive(Debug, Clone, PartialEq)]
enum TimeMarks {
    None,
    /// Full-height grey lines at these times.
    Lines(Vec<f64>),
    /// Short ticks at the top edge at these times.
    Ticks(Vec<f64>),
}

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

/// At most this many points are drawn per line series and panel.
const MAX_POINTS_PER_SERIES: usize = 2400;

const TORQUE_WIDTH: u32 = 1600;
const TORQUE_ROW_HEIGHT: u32 = 440;
const BOUNDARY_COLOR: RGBColor = RGBColor(150, 150, 150);
const RATED_COLOR: RGBColor = RGBColor(190, 30, 45);

struct TorqueFigure {
    title: String,
    note: Option<String>,
    size: (u32, u32),
    grid: (usize, usize),
    x_range: (f64, f64),
    marks: TimeMarks,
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
    let within = |times: &[f64]| -> Vec<f64> {
        times
            .iter()
            .copied()
            .filter(|t| t.is_finite() && *t >= x_range.0 && *t <= x_range.1)
            .collect()
    };
    let (boundaries, stroke_starts) = (within(plot.segment_boundaries), within(plot.stroke_starts));
    let (marks, marks_note) = if !boundaries.is_empty() && boundaries.len() <= MAX_TIME_LINES {
        (
            TimeMarks::Lines(boundaries),
            Some("grey verticals: segment boundaries"),
        )
    } else if !stroke_starts.is_empty() && stroke_starts.len() <= MAX_TIME_LINES {
        (
            TimeMarks::Lines(stroke_starts),
            Some("grey verticals: stroke starts"),
        )
    } else if !stroke_starts.is_empty() {
        (
            TimeMarks::Ticks(stroke_starts),
            Some("grey ticks at the top: stroke starts"),
        )
    } else {
        (TimeMarks::None, None)
    };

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
            .map(|s| min_max_runs(plot.time, &s.per_joint[j], MAX_POINTS_PER_SERIES))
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
    notes.extend(marks_note);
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
        marks,
        series_labels: plot.series.iter().map(|s| s.label.to_string()).collect(),
        panels,
    })
}

/// Colour and line width of series `s`.
fn series_style(s: usize) -> (RGBColor, u32) {
    if s == 0 {
        (MAIN_COLOR, 3)
    } else {
        (OTHER_COLORS[(s - 1) % OTHER_COLORS.len()], 2)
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
    let body = titled_page(root, &fig.title)?;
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

    let (times, bottom) = match &fig.marks {
        TimeMarks::None => (&[][..], y1),
        TimeMarks::Lines(times) => (&times[..], y0),
        // A rug along the top edge, 4% of the panel's height.
        TimeMarks::Ticks(times) => (&times[..], y1 - 0.04 * (y1 - y0)),
    };
    chart.draw_series(
        times
            .iter()
            .map(|t| PathElement::new(vec![(*t, bottom), (*t, y1)], BOUNDARY_COLOR.stroke_width(1))),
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
            stroke_starts: &[],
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

    /// Segment boundaries are drawn when at most [`MAX_TIME_LINES`]; past that the strokes'
    /// starts are marked instead: as lines when few enough, else as ticks along the top.
    #[test]
    fn many_segments_are_marked_by_their_strokes() {
        let (time, total, _) = torque_fixture(1001);
        let series = [Series {
            label: "total",
            per_joint: &total,
        }];
        let labels: Vec<String> = (1..=6).map(|j| format!("joint {j}")).collect();
        let marks = |boundaries: &[f64], strokes: &[f64]| {
            let plot = TorquePlot {
                title: "marks",
                time: &time,
                series: &series,
                joint_labels: &labels,
                units: &["N m"; 6],
                rated: &[None; 6],
                segment_boundaries: boundaries,
                stroke_starts: strokes,
            };
            let figure = prepare_torques(&plot).unwrap();
            (figure.marks, figure.note.unwrap_or_default())
        };
        let t1 = time[time.len() - 1];
        let spread =
            |count: usize| -> Vec<f64> { (0..count).map(|k| t1 * k as f64 / count as f64).collect() };
        let few = spread(MAX_TIME_LINES);
        let (many, strokes, lots) = (spread(MAX_TIME_LINES + 1), spread(10), spread(200));
        let (m, note) = marks(&few, &strokes);
        assert_eq!(m, TimeMarks::Lines(few.clone()));
        assert!(note.contains("grey verticals: segment boundaries"), "{note}");
        let (m, note) = marks(&many, &strokes);
        assert_eq!(m, TimeMarks::Lines(strokes.clone()));
        assert!(note.contains("grey verticals: stroke starts"), "{note}");
        let (m, note) = marks(&many, &lots);
        assert_eq!(m, TimeMarks::Ticks(lots.clone()));
        assert!(note.contains("grey ticks at the top: stroke starts"), "{note}");
        let (m, note) = marks(&many, &[]);
        assert_eq!(m, TimeMarks::None);
        assert!(!note.contains("grey"), "{note}");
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
            stroke_starts: &[],
        };
        let err = format!(
            "{:#}",
            write_torques(&dir.path().join("a.svg"), &dir.path().join("a.png"), &plot).unwrap_err()
        );
        assert!(err.contains("2 values for 3 sample times"), "{err}");
    }
}
