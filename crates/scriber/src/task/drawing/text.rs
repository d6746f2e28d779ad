//! Text drawings: text written with a single-stroke font, as pen strokes on the wall.
//!
//! [`text_strokes`] lays text out in the Hershey *Roman Simplex* font (`futural`), the classic
//! single-stroke font of pen plotters: every glyph is a few polylines drawn with a pen, not
//! outlines to fill. The font data is bundled (`src/task/drawing/fonts/futural.jhf`, with the notice
//! that must accompany it in `src/task/drawing/fonts/LICENSE-Hershey.txt`).
//!
//! ## Conventions
//!
//! - Wall coordinates `(right, up)`, metres. [`TextOptions::height`] is the **cap height**,
//!   the height of a capital letter such as `H` (baseline to cap line); lowercase `x` is
//!   2/3 of it and descenders reach 1/3 of it below the baseline.
//! - Lines are separated by `\n` (`\r\n` works too); baselines are [`LINE_SPACING`] cap
//!   heights apart and each line is centred horizontally on the others. The bounding box of
//!   the ink of the whole block is centred at [`TextOptions::center`].
//! - **Every font stroke is a stroke**, in reading order (left to right, top line first);
//!   a space only advances the pen.
//! - The font has the printable ASCII characters, space to `~`. Any other character (a tab,
//!   an accented letter, ...) is an error naming the character, its line and its column.
//! - The glyphs are straight segments, so nothing is flattened; [`TextOptions::tolerance`]
//!   is checked and kept so text and curves are sized alike.
//!
//! ```
//! use scriber::task::text::{text_strokes, TextOptions};
//!
//! let options = TextOptions { height: 0.05, center: [0.0, 0.4], ..TextOptions::default() };
//! let strokes = text_strokes("H", &options).unwrap();
//! assert_eq!(strokes.len(), 3); // two uprights and the bar
//! let ys = strokes.iter().flatten().map(|p| p[1]);
//! let (low, high) = ys.fold((f64::MAX, f64::MIN), |(l, h), y| (l.min(y), h.max(y)));
//! assert!((high - low - 0.05).abs() < 1e-12 && ((high + low) / 2.0 - 0.4).abs() < 1e-12);
//! ```

use super::svg::{DEFAULT_TOLERANCE, MAX_POINTS};
use crate::error::{Error, Result};
use crate::math::{Point2, Polyline};
use std::sync::OnceLock;

/// Distance between the baselines of two lines of text, in cap heights.
pub const LINE_SPACING: f64 = 1.6;

/// The Hershey Roman Simplex font in ASCII order, James Hurt's format.
const FUTURAL: &str = include_str!("fonts/futural.jhf");

/// First character of the font (space).
const FIRST_CHAR: char = ' ';
/// Last character drawn (tilde); the font's extra glyph for DEL is not a character to write.
const LAST_CHAR: char = '~';

/// How text is sized and placed on the wall.
#[derive(Debug, Clone, PartialEq)]
pub struct TextOptions {
    /// Cap height (of a capital `H`), m.
    pub height: f64,
    /// Where the centre of the text block's bounding box goes, wall coordinates, m.
    pub center: Point2,
    /// Chord tolerance, m (the font is straight segments: checked, nothing to flatten).
    pub tolerance: f64,
}

impl Default for TextOptions {
    /// 5 cm capitals (large whiteboard writing), centred at the drawing origin.
    fn default() -> Self {
        TextOptions {
            height: 0.05,
            center: [0.0, 0.0],
            tolerance: DEFAULT_TOLERANCE,
        }
    }
}

/// The strokes that write `text` in the single-stroke font, sized and placed by `options`
/// (see the module docs). Errors are [`Error::InvalidScenario`] whose `field` is the option's
/// key (`text`, `height`, `center`, `tolerance`), for the caller to prefix with where the
/// text shape is.
pub fn text_strokes(text: &str, options: &TextOptions) -> Result<Vec<Polyline>> {
    let invalid = |field: &str, problem: String| Error::InvalidScenario {
        field: field.to_string(),
        problem,
    };
    if !(options.height.is_finite() && options.height > 0.0) {
        return Err(invalid(
            "height",
            format!(
                "the cap height must be a positive length in m, got {}",
                crate::limits::show(options.height)
            ),
        ));
    }
    if !(options.tolerance.is_finite() && options.tolerance > 0.0) {
        return Err(invalid(
            "tolerance",
            format!(
                "must be a positive length in m, got {}",
                crate::limits::show(options.tolerance)
            ),
        ));
    }
    if !options.center.iter().all(|c| c.is_finite()) {
        return Err(invalid(
            "center",
            format!("must be finite, got {:?}", options.center),
        ));
    }

    let font = font();
    let scale = options.height / font.cap_height;
    let mut strokes: Vec<Polyline> = Vec::new();
    let mut points = 0usize;
    for (line_index, line) in text.split('\n').enumerate() {
        let line = line.strip_suffix('\r').unwrap_or(line);
        let baseline = -(line_index as f64) * LINE_SPACING * options.height;
        let first_of_line = strokes.len();
        let mut pen = 0.0;
        for (column, character) in line.chars().enumerate() {
            let glyph = font.glyph(character).ok_or_else(|| {
                invalid(
                    "text",
                    format!(
                        "character {character:?} (U+{:04X}) at line {}, column {} is not in the font, \
                         which has the printable ASCII characters (space to `~`)",
                        u32::from(character),
                        line_index + 1,
                        column + 1
                    ),
                )
            })?;
            for stroke in &glyph.strokes {
                points += stroke.len();
                if points > MAX_POINTS {
                    return Err(invalid(
                        "text",
                        format!("more than the limit of {MAX_POINTS} points: write less text"),
                    ));
                }
                // Font y grows downwards from the cap line; wall y grows upwards.
                strokes.push(
                    stroke
                        .iter()
                        .map(|&[x, y]| {
                            [
                                (pen + x - glyph.left) * scale,
                                baseline + (font.baseline - y) * scale,
                            ]
                        })
                        .collect(),
                );
            }
            pen += glyph.right - glyph.left;
        }
        // Centre the line on x = 0 by its ink.
        if let Some((low, high)) = extent(&strokes[first_of_line..], 0) {
            let shift = (low + high) / 2.0;
            for point in strokes[first_of_line..].iter_mut().flatten() {
                point[0] -= shift;
            }
        }
    }

    let (Some((left, right)), Some((bottom, top))) = (extent(&strokes, 0), extent(&strokes, 1)) else {
        return Err(invalid(
            "text",
            format!(
                "nothing to draw in {:?}: only spaces and line breaks",
                crate::limits::echo(text)
            ),
        ));
    };
    let shift = [
        options.center[0] - (left + right) / 2.0,
        options.center[1] - (bottom + top) / 2.0,
    ];
    for point in strokes.iter_mut().flatten() {
        point[0] += shift[0];
        point[1] += shift[1];
    }
    Ok(strokes)
}

/// Smallest and largest coordinate `axis` of all points, `None` without points.
fn extent(strokes: &[Polyline], axis: usize) -> Option<(f64, f64)> {
    strokes
        .iter()
        .flatten()
        .map(|p| p[axis])
        .fold(None, |acc, v| match acc {
            None => Some((v, v)),
            Some((low, high)) => Some((low.min(v), high.max(v))),
        })
}

/// One glyph in font units (x right, y down, as in the font file).
#[derive(Debug)]
struct Glyph {
    /// Left and right side bearings: the pen advances by `right - left`.
    left: f64,
    right: f64,
    strokes: Vec<Vec<[f64; 2]>>,
}

#[derive(Debug)]
struct Font {
    /// Glyphs of `FIRST_CHAR..=LAST_CHAR`.
    glyphs: Vec<Glyph>,
    /// Baseline to cap line of `H`, font units (21 in Roman Simplex).
    cap_height: f64,
    /// y of the baseline (the bottom of `H`), font units.
    baseline: f64,
}

impl Font {
    fn glyph(&self, character: char) -> Option<&Glyph> {
        if !(FIRST_CHAR..=LAST_CHAR).contains(&character) {
            return None;
        }
        self.glyphs.get(character as usize - FIRST_CHAR as usize)
    }
}

/// The bundled font, parsed once.
fn font() -> &'static Font {
    static FONT: OnceLock<Font> = OnceLock::new();
    FONT.get_or_init(|| parse_font(FUTURAL).expect("the bundled Hershey font parses (tested)"))
}

/// Parses a font in James Hurt's format: a glyph a line, columns 1-5 the glyph number,
/// 6-8 the number of coordinate pairs, then pairs of characters each giving a coordinate
/// as its offset from `R`; the first pair is the left and right bearing, a pair ` R` lifts
/// the pen.
fn parse_font(data: &str) -> Result<Font, String> {
    let mut glyphs = Vec::new();
    for (index, line) in data.lines().enumerate() {
        let bad = |what: &str| format!("font line {}: {what}", index + 1);
        let bytes = line.as_bytes();
        if bytes.len() < 10 || !line.is_ascii() {
            return Err(bad("too short or not ASCII"));
        }
        let count: usize = line[5..8].trim().parse().map_err(|_| bad("bad pair count"))?;
        let pairs = &bytes[8..];
        if pairs.len() != 2 * count {
            return Err(bad("pair count does not match the data"));
        }
        let value = |c: u8| f64::from(c) - f64::from(b'R');
        let mut strokes = Vec::new();
        let mut stroke: Vec<[f64; 2]> = Vec::new();
        for pair in pairs[2..].chunks_exact(2) {
            if pair == b" R" {
                strokes.extend((stroke.len() > 1).then(|| std::mem::take(&mut stroke)));
                stroke.clear();
            } else {
                stroke.push([value(pair[0]), value(pair[1])]);
            }
        }
        strokes.extend((stroke.len() > 1).then_some(stroke));
        glyphs.push(Glyph {
            left: value(pairs[0]),
            right: value(pairs[1]),
            strokes,
        });
    }
    let wanted = LAST_CHAR as usize - FIRST_CHAR as usize + 1;
    if glyphs.len() < wanted {
        return Err(format!("{} glyphs, expected at least {wanted}", glyphs.len()));
    }
    glyphs.truncate(wanted);
    let h = &glyphs['H' as usize - FIRST_CHAR as usize];
    let ys = h.strokes.iter().flatten().map(|p| p[1]);
    let (top, bottom) = ys.fold((f64::MAX, f64::MIN), |(t, b), y| (t.min(y), b.max(y)));
    if bottom <= top {
        return Err("the glyph `H` has no height".into());
    }
    Ok(Font {
        glyphs,
        cap_height: bottom - top,
        baseline: bottom,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bundled_font_parses_with_the_documented_metrics() {
        let font = parse_font(FUTURAL).unwrap();
        assert_eq!(font.glyphs.len(), 95);
        // Roman Simplex: cap line -12, baseline 9 (the font's published metrics).
        assert_eq!((font.cap_height, font.baseline), (21.0, 9.0));
        // A space has no strokes but a width.
        let space = font.glyph(' ').unwrap();
        assert!(space.strokes.is_empty() && space.right > space.left);
    }

    #[test]
    fn malformed_font_lines_are_reported() {
        assert!(parse_font("12345  9MWRFRT").unwrap_err().contains("line 1"));
        assert!(parse_font("12345  3MWRFRTRR").is_err());
    }
}
