//! The chart toolkit both figures are drawn with, on top of plotters:
//!
//! - [`style`]: the embedded font, the text sizes and the colours the figures share.
//! - [`axis`]: the bounds of the data, axis ranges (with margins, or with equal scales),
//!   round tick positions, and how tick labels and other numbers are written.
//! - [`legend`]: where a legend box or a label covers the least of the data.
//! - [`lines`]: polylines cut into dashes, and drawn wide on any backend.
//!
//! Here: [`Figure`], a figure drawn on any plotters backend, and [`write_both`], which renders
//! one as SVG and as PNG and writes both files atomically.

pub mod axis;
pub mod legend;
pub mod lines;
pub mod style;

use std::path::Path;

use anyhow::{anyhow, Context, Result};
use plotters::coord::Shift;
use plotters::prelude::*;

use crate::output::Staged;

/// What drawing on the backend `DB` returns.
pub type DrawResult<DB> = Result<(), DrawingAreaErrorKind<<DB as DrawingBackend>::ErrorType>>;

/// A figure that can be drawn on any backend, so SVG and PNG come from the
/// same code.
pub trait Figure {
    /// `raster` is true for the bitmap backend, which needs help with wide
    /// lines (see [`lines::draw_polyline`]).
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>, raster: bool) -> DrawResult<DB>;
}

/// The page every figure starts from: white, inside the figures' margins, with `title` in
/// bold at the top (smaller when it would not fit the width); the area below the title.
pub fn titled_page<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
) -> Result<DrawingArea<DB, Shift>, DrawingAreaErrorKind<DB::ErrorType>> {
    root.fill(&WHITE)?;
    let root = root.margin(6, 6, 10, 10);
    let title_size = style::fitting_size(title, style::TITLE_SIZE, root.dim_in_pixel().0);
    root.titled(title, style::bold_font(title_size).color(&style::TEXT_COLOR))
}

/// Renders a figure to SVG and PNG temporary files beside the destinations,
/// then renames both into place.
pub fn write_both(svg_path: &Path, png_path: &Path, size: (u32, u32), fig: &impl Figure) -> Result<()> {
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

#[cfg(test)]
mod tests {
    use super::axis::{equal_ranges, nice_ticks};
    use super::lines::{dashes, MAX_DASHES};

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
