//! How the figures look: the embedded font and the text styles made from it, the text sizes,
//! and the colours both figures use.

use std::sync::OnceLock;

use anyhow::{anyhow, Result};
use plotters::prelude::*;
use plotters::style::{register_font, FontStyle, RGBColor};

/// Font family used for all text. plotters looks the embedded font up by this
/// name; the SVG backend copies it into `font-family`, where it reads as a CSS
/// font list, so an SVG viewer without DejaVu Sans falls back to its sans-serif.
const FONT_FAMILY: &str = "DejaVu Sans, sans-serif";
static FONT_REGULAR: &[u8] = include_bytes!("../../../../assets/DejaVuSans.ttf");
static FONT_BOLD: &[u8] = include_bytes!("../../../../assets/DejaVuSans-Bold.ttf");

// Text sizes, px.
pub const TITLE_SIZE: f64 = 34.0;
pub const NOTE_SIZE: f64 = 17.0;
pub const CAPTION_SIZE: f64 = 23.0;
pub const AXIS_DESC_SIZE: f64 = 20.0;
pub const TICK_SIZE: f64 = 17.0;
pub const LEGEND_SIZE: f64 = 17.0;

pub const TEXT_COLOR: RGBColor = RGBColor(25, 25, 25);
pub const NOTE_COLOR: RGBColor = RGBColor(90, 90, 90);
pub const MAJOR_GRID: RGBColor = RGBColor(222, 222, 222);
pub const MINOR_GRID: RGBColor = RGBColor(242, 242, 242);
/// Colour of `series[0]` (the total torque) and of the drawn path.
pub const MAIN_COLOR: RGBColor = RGBColor(31, 119, 180);
/// Colours of the other series, in order.
pub const OTHER_COLORS: [RGBColor; 7] = [
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(23, 190, 207),
];

/// Registers the embedded font with plotters, once per process.
pub fn ensure_fonts() -> Result<()> {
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

/// DejaVu Sans at `size` px.
pub fn font(size: f64) -> FontDesc<'static> {
    FontDesc::new(FontFamily::Name(FONT_FAMILY), size, FontStyle::Normal)
}

/// DejaVu Sans Bold at `size` px.
pub fn bold_font(size: f64) -> FontDesc<'static> {
    FontDesc::new(FontFamily::Name(FONT_FAMILY), size, FontStyle::Bold)
}

/// The size, at most `size`, at which `text` in bold fits into `width`
/// pixels (with a little room), but not below 14 px.
pub fn fitting_size(text: &str, size: f64, width: u32) -> f64 {
    let mut size = size;
    while size > 14.0 && bold_font(size).box_size(text).is_ok_and(|(w, _)| w + 20 > width) {
        size -= 1.0;
    }
    size
}

/// DejaVu Sans at `size` px in `color`.
pub fn text_style(size: f64, color: RGBColor) -> TextStyle<'static> {
    font(size).color(&color)
}
