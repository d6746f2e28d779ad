//! SVG drawings: the geometry of an SVG file as pen strokes on the wall.
//!
//! [`svg_strokes`] reads an SVG file with [`usvg`], which resolves what an SVG editor writes:
//! transforms, units (`mm`, `cm`, `in`, `pt`, ... at 96 px per inch), the `viewBox`, basic
//! shapes (`rect` with rounded corners, `circle`, `ellipse`, `line`, `polyline`, `polygon`),
//! elliptical arcs, `use`, groups and CSS styles. What comes out is a list of strokes, each a
//! [`Polyline`] the pen draws without lifting, in wall coordinates `(right, up)`, metres.
//!
//! ## Conventions
//!
//! - **Every subpath is a stroke**, in the file's order; a closed subpath (`Z`, and every
//!   `rect`, `circle`, `ellipse`, `polygon`) ends exactly at its start point. Paint has no
//!   effect on the geometry: a filled shape is drawn as its outline, stroke widths and colours
//!   are ignored. [`svg_drawing`] also gives every filled path's region ([`FilledPath`]),
//!   which an `svg` shape with `fill` hatches ([`super::fill`]). What the SVG does not show is not drawn: elements with `visibility="hidden"`,
//!   `display="none"`, or neither fill nor stroke, and whatever sits in `<defs>` without being
//!   used. Markers (arrowheads) are drawn like any path. Raster images, clip paths and masks
//!   are ignored: nothing is clipped, not even geometry outside the `viewBox`.
//! - SVG `<text>` is **refused** with an error rather than silently dropped: convert text to
//!   paths in the editor (Inkscape: *Path > Object to Path*), or use a `text` shape
//!   ([`super::text`]).
//! - **Size and place**: the drawn geometry's bounding box (of the curves themselves, not of
//!   their control points) is scaled uniformly so that its width is
//!   [`SvgOptions::width`] or its height is [`SvgOptions::height`] (exactly one is given), and
//!   its centre goes to [`SvgOptions::center`].
//! - **y flips**: SVG's y axis points down the screen, the wall's `up` points up, so the
//!   picture appears on the wall the way it looks on screen (not mirrored, not upside down).
//! - **Chord tolerance**: curves (quadratic and cubic Béziers; usvg turns arcs, circles,
//!   ellipses and rounded corners into cubics) are split into chords so that no point of a
//!   curve is farther than [`SvgOptions::tolerance`] from its chord, measured on the wall
//!   in metres. The bound is proven, not estimated: a Bézier piece over a parameter interval
//!   `h` deviates from its chord by at most `h^2 / 8 * max |B''|`, so each curve is split into
//!   `n = ceil(sqrt(max |B''| / (8 tol)))` equal parameter steps (Wang's formula). Every point
//!   of a polyline lies on a curve.
//! - usvg represents arcs by cubic Béziers, at least four to a full turn and within 0.1 SVG
//!   user unit, so a circle as usvg delivers it is within `2.8e-4` of its radius of the true
//!   circle; the chord tolerance is measured against those cubics.
//! - Consecutive repeated points are merged; a subpath that has no length (a lone point) is
//!   not a stroke.
//! - **Bounded work**: a drawing that would flatten into more than [`MAX_POINTS`] points
//!   (a tolerance far too small for the drawing) is refused with an error saying so, before
//!   any point is made. Arcs (in paths, circles, ellipses, rounded rectangles) are turned
//!   into cubics by the SVG parser at a fixed 0.1 user units, so a radius far beyond the
//!   drawing (`a 10 6 0 1 0 1e60 6`, or a tiny radius across a long chord, which the SVG
//!   rules enlarge) would make billions of them, and the parser's time grows with the square
//!   of one arc's count: they are counted first and an arc of more than [`MAX_ARC_CUBICS`]
//!   (a radius beyond about 1e17 user units), or more than [`MAX_POINTS`] in all, is
//!   refused, naming the element.
//!
//! ```
//! use scriber::task::svg::{svg_strokes_from_str, SvgOptions};
//!
//! // A 40 x 20 px rectangle drawn 0.1 m wide, centred at (0.3, 0.2) m on the wall.
//! let svg = r#"<svg xmlns="http://www.w3.org/2000/svg" width="100" height="100">
//!                <rect x="10" y="10" width="40" height="20" fill="black"/></svg>"#;
//! let options = SvgOptions { width: Some(0.1), center: [0.3, 0.2], ..SvgOptions::default() };
//! let strokes = svg_strokes_from_str(svg, "inline.svg", &options).unwrap();
//! assert_eq!(strokes.len(), 1);
//! let rect = &strokes[0];
//! // Closed: ends at its start, the SVG's top-left corner (10, 10) is the wall's top left.
//! assert_eq!(rect.first(), rect.last());
//! assert!((rect[0][0] - 0.25).abs() < 1e-9 && (rect[0][1] - 0.225).abs() < 1e-9);
//! ```

use crate::error::{Error, Result};
use crate::math::Point2;
pub use crate::math::Polyline;
use kurbo::ParamCurveExtrema;
use std::path::Path;
use usvg::tiny_skia_path::PathSegment;

use super::svg_work::{check_arc_work, check_nesting};
pub use super::svg_work::{MAX_ARC_CUBICS, MAX_POINTS, MAX_SVG_DEPTH};

/// Default chord tolerance, m (0.1 mm).
pub const DEFAULT_TOLERANCE: f64 = 1e-4;

/// How an SVG drawing is sized and placed on the wall.
#[derive(Debug, Clone, PartialEq)]
pub struct SvgOptions {
    /// Width of the drawn geometry's bounding box on the wall, m. Exactly one of `width` and
    /// `height` is given.
    pub width: Option<f64>,
    /// Height of the drawn geometry's bounding box on the wall, m.
    pub height: Option<f64>,
    /// Where the centre of the bounding box goes, wall coordinates `(right, up)`, m.
    pub center: Point2,
    /// Chord tolerance: the largest distance between a curve and its chords, m.
    pub tolerance: f64,
}

impl Default for SvgOptions {
    /// No size (one must be set), centred at the drawing origin, 0.1 mm tolerance.
    fn default() -> Self {
        SvgOptions {
            width: None,
            height: None,
            center: [0.0, 0.0],
            tolerance: DEFAULT_TOLERANCE,
        }
    }
}

/// What an SVG draws: its strokes, and the regions of its filled paths.
#[derive(Debug, Clone, PartialEq)]
pub struct SvgDrawing {
    /// Every subpath as a stroke (see the module docs).
    pub strokes: Vec<Polyline>,
    /// Every visible path with a fill, in document order.
    pub fills: Vec<FilledPath>,
}

/// A filled path's region: its subpaths as rings (an open subpath is closed by a straight
/// line, as SVG fills it), filled by the even-odd rule.
#[derive(Debug, Clone, PartialEq)]
pub struct FilledPath {
    /// The path for messages: `path "id"` or `filled path 3` (1-based, document order).
    pub name: String,
    /// The rings, wall coordinates, m.
    pub rings: Vec<Polyline>,
}

/// The strokes of the SVG file at `path`, sized and placed by `options` (see the module
/// docs for the conventions). Errors name the file and what is wrong with it.
pub fn svg_strokes(path: &Path, options: &SvgOptions) -> Result<Vec<Polyline>> {
    svg_drawing(path, options).map(|d| d.strokes)
}

/// The strokes and filled regions of the SVG file at `path`, as [`svg_strokes`].
pub fn svg_drawing(path: &Path, options: &SvgOptions) -> Result<SvgDrawing> {
    let source_name = path.display().to_string();
    let bytes = crate::io::read_file_bytes(path, "SVG file", crate::io::MAX_SVG_BYTES)?;
    let text = std::str::from_utf8(&bytes).map_err(|_| {
        let hint = if bytes.starts_with(&[0x1f, 0x8b]) {
            " (it is gzip-compressed, an .svgz: decompress it first)"
        } else {
            ""
        };
        parse_error(&source_name, format!("not an SVG file: not UTF-8 text{hint}"))
    })?;
    svg_drawing_from_str(text, &source_name, options)
}

/// The strokes of SVG document `svg`, as [`svg_strokes`] does for a file; `source_name` (a
/// path or a label) names the document in errors. Relative references inside the document
/// (none are drawn) are not resolved.
pub fn svg_strokes_from_str(svg: &str, source_name: &str, options: &SvgOptions) -> Result<Vec<Polyline>> {
    svg_drawing_from_str(svg, source_name, options).map(|d| d.strokes)
}

/// The strokes and filled regions of SVG document `svg`, as [`svg_strokes_from_str`].
pub fn svg_drawing_from_str(svg: &str, source_name: &str, options: &SvgOptions) -> Result<SvgDrawing> {
    let fail = |message: String| parse_error(source_name, message);
    let target = check_options(options).map_err(fail)?;

    check_nesting(svg).map_err(fail)?;
    let xml_options = usvg::roxmltree::ParsingOptions {
        allow_dtd: true,
        ..Default::default()
    };
    let document = usvg::roxmltree::Document::parse_with_options(svg, xml_options)
        .map_err(|e| fail(format!("not an SVG file: {e}")))?;
    let root = document.root_element();
    if root.tag_name().name() != "svg" {
        return Err(fail(format!(
            "not an SVG file: the root element is <{}>, expected <svg>",
            crate::limits::echo(root.tag_name().name())
        )));
    }
    if let Some(text) = root.descendants().find(|n| {
        n.has_tag_name("text")
            && n.descendants()
                .any(|t| t.text().is_some_and(|s| !s.trim().is_empty()))
    }) {
        let position = document.text_pos_at(text.range().start);
        return Err(fail(format!(
            "<text> at line {}, column {}: SVG text is not drawn; convert it to paths in the \
             editor (Inkscape: Path > Object to Path) or use a `text` shape",
            position.row, position.col
        )));
    }
    check_arc_work(&document).map_err(fail)?;
    let tree = usvg::Tree::from_xmltree(&document, &usvg::Options::default())
        .map_err(|e| fail(format!("not a usable SVG: {e}")))?;

    let mut subpaths = Vec::new();
    let mut fill_names = Vec::new();
    collect_subpaths(
        tree.root(),
        kurbo::Affine::IDENTITY,
        &mut subpaths,
        &mut fill_names,
    );
    let Some(bounds) = bounding_box(&subpaths) else {
        return Err(fail(
            "no drawable geometry: no visible path, line or shape (SVG text and images are not drawn)".into(),
        ));
    };
    let (measured, size, key) = match target {
        Target::Width(width) => (bounds.width(), width, "width"),
        Target::Height(height) => (bounds.height(), height, "height"),
    };
    if measured <= 0.0 {
        let other = if key == "width" { "height" } else { "width" };
        return Err(fail(format!(
            "zero-size drawing: its {key} is zero, so `{key}` cannot scale it{}",
            if bounds.width().max(bounds.height()) > 0.0 {
                format!("; give `{other}` instead")
            } else {
                String::new()
            }
        )));
    }
    let scale = size / measured;
    // Flatten in SVG canvas units with the tolerance the wall's metres ask for.
    let tolerance = options.tolerance / scale;
    let center = bounds.center();
    let to_wall = |p: kurbo::Point| {
        [
            options.center[0] + scale * (p.x - center.x),
            options.center[1] - scale * (p.y - center.y),
        ]
    };

    let points: f64 = subpaths
        .iter()
        .map(|s| 1.0 + s.pieces.iter().map(|piece| piece.steps(tolerance)).sum::<f64>())
        .sum();
    if points > MAX_POINTS as f64 {
        return Err(fail(format!(
            "flattening with a chord tolerance of {} m would make about {points:.3e} points, more \
             than the limit of {MAX_POINTS}: raise `tolerance`",
            options.tolerance
        )));
    }

    let mut strokes = Vec::with_capacity(subpaths.len());
    let mut fills: Vec<FilledPath> = fill_names
        .into_iter()
        .map(|name| FilledPath {
            name,
            rings: Vec::new(),
        })
        .collect();
    for subpath in &subpaths {
        let mut stroke: Polyline = vec![to_wall(subpath.start)];
        for piece in &subpath.pieces {
            let steps = piece.steps(tolerance) as usize;
            for i in 1..=steps {
                let point = if i == steps {
                    piece.end()
                } else {
                    piece.eval(i as f64 / steps as f64)
                };
                let point = to_wall(point);
                if stroke.last() != Some(&point) {
                    stroke.push(point);
                }
            }
        }
        if let Some(k) = subpath.fill {
            if stroke.len() > 2 {
                fills[k].rings.push(stroke.clone());
            }
        }
        if stroke.len() > 1 {
            strokes.push(stroke);
        }
    }
    fills.retain(|f| !f.rings.is_empty());
    Ok(SvgDrawing { strokes, fills })
}

/// Which size was asked for.
enum Target {
    Width(f64),
    Height(f64),
}

fn check_options(options: &SvgOptions) -> Result<Target, String> {
    let positive = |key: &str, value: f64| {
        if value.is_finite() && value > 0.0 {
            Ok(value)
        } else {
            Err(format!(
                "`{key}` must be a positive length in m, got {}",
                crate::limits::show(value)
            ))
        }
    };
    if !options.center.iter().all(|c| c.is_finite()) {
        return Err(format!("`center` must be finite, got {:?}", options.center));
    }
    positive("tolerance", options.tolerance)?;
    match (options.width, options.height) {
        (Some(width), None) => Ok(Target::Width(positive("width", width)?)),
        (None, Some(height)) => Ok(Target::Height(positive("height", height)?)),
        (Some(_), Some(_)) => Err(
            "give exactly one of `width` and `height`, not both: the drawing keeps its proportions".into(),
        ),
        (None, None) => Err("give its size: `width` or `height` in m".into()),
    }
}

fn parse_error(source_name: &str, message: String) -> Error {
    Error::Parse {
        source_name: source_name.to_string(),
        message,
    }
}

/// One piece of a subpath after its start point, SVG canvas coordinates (y down).
#[derive(Debug, Clone, Copy)]
enum Piece {
    Line(kurbo::Point),
    Quad(kurbo::Point, kurbo::Point),
    Cubic(kurbo::Point, kurbo::Point, kurbo::Point),
}

impl Piece {
    fn end(&self) -> kurbo::Point {
        match *self {
            Piece::Line(p) | Piece::Quad(_, p) | Piece::Cubic(_, _, p) => p,
        }
    }

    fn eval(&self, from: kurbo::Point, t: f64) -> kurbo::Point {
        use kurbo::ParamCurve;
        match *self {
            Piece::Line(p) => from.lerp(p, t),
            Piece::Quad(c, p) => kurbo::QuadBez::new(from, c, p).eval(t),
            Piece::Cubic(c1, c2, p) => kurbo::CubicBez::new(from, c1, c2, p).eval(t),
        }
    }
}

/// A subpath: a start point and pieces, in SVG canvas coordinates.
#[derive(Debug, Clone)]
struct Subpath {
    start: kurbo::Point,
    /// A closed subpath's last piece ends exactly at `start` (a closing line is added when
    /// it does not), so its stroke ends on its first point.
    pieces: Vec<StepPiece>,
    /// The filled path it belongs to (an index of the fill names), if its path has a fill.
    fill: Option<usize>,
}

/// A piece with the point it starts from, so its curve is complete.
#[derive(Debug, Clone, Copy)]
struct StepPiece {
    from: kurbo::Point,
    piece: Piece,
}

impl StepPiece {
    fn end(&self) -> kurbo::Point {
        self.piece.end()
    }

    fn eval(&self, t: f64) -> kurbo::Point {
        self.piece.eval(self.from, t)
    }

    /// Equal parameter steps that keep every chord within `tolerance` of the curve (Wang's
    /// formula: the deviation over a step `h` is at most `h^2 / 8 * max |B''|`, and `|B''|`,
    /// linear in `t` for a cubic and constant for a quadratic, is largest at an end). A float,
    /// so that an absurd tolerance is refused before anything overflows.
    fn steps(&self, tolerance: f64) -> f64 {
        let p0 = self.from.to_vec2();
        let max_second_derivative = match self.piece {
            Piece::Line(_) => return 1.0,
            Piece::Quad(c, p) => 2.0 * (p0 - 2.0 * c.to_vec2() + p.to_vec2()).hypot(),
            Piece::Cubic(c1, c2, p) => {
                let (c1, c2, p) = (c1.to_vec2(), c2.to_vec2(), p.to_vec2());
                6.0 * (p0 - 2.0 * c1 + c2).hypot().max((c1 - 2.0 * c2 + p).hypot())
            }
        };
        (max_second_derivative / (8.0 * tolerance)).sqrt().ceil().max(1.0)
    }

    fn bounding_box(&self) -> kurbo::Rect {
        match self.piece {
            Piece::Line(p) => kurbo::Rect::from_points(self.from, p),
            Piece::Quad(c, p) => kurbo::QuadBez::new(self.from, c, p).bounding_box(),
            Piece::Cubic(c1, c2, p) => kurbo::CubicBez::new(self.from, c1, c2, p).bounding_box(),
        }
    }
}

/// Every subpath of every visible path under `group`, in document order, transformed to the
/// SVG canvas by `transform` (the transforms of the groups above `group`).
///
/// The transform is composed from each group's own transform rather than read from usvg's
/// `abs_transform`, which usvg 0.45 gets wrong for a `<use>` with a `transform` (it applies
/// that transform twice; usvg's renderer does not use `abs_transform`).
///
/// A path with a fill adds its name to `fills` (`path "id"`, or `filled path N` without an
/// id) and its subpaths carry the index.
fn collect_subpaths(
    group: &usvg::Group,
    transform: kurbo::Affine,
    subpaths: &mut Vec<Subpath>,
    fills: &mut Vec<String>,
) {
    let own = group.transform();
    let transform =
        transform * kurbo::Affine::new([own.sx, own.ky, own.kx, own.sy, own.tx, own.ty].map(f64::from));
    for node in group.children() {
        match node {
            usvg::Node::Group(child) => collect_subpaths(child, transform, subpaths, fills),
            usvg::Node::Path(path) if path.is_visible() => {
                let fill = path.fill().map(|_| {
                    fills.push(if path.id().is_empty() {
                        format!("filled path {}", fills.len() + 1)
                    } else {
                        format!("path {:?}", crate::limits::echo(path.id()))
                    });
                    fills.len() - 1
                });
                let map =
                    |p: usvg::tiny_skia_path::Point| transform * kurbo::Point::new(p.x.into(), p.y.into());
                let mut current: Option<Subpath> = None;
                let mut at = kurbo::Point::ZERO;
                for segment in path.data().segments() {
                    let piece = match segment {
                        PathSegment::MoveTo(p) => {
                            subpaths.extend(current.take());
                            at = map(p);
                            current = Some(Subpath {
                                start: at,
                                pieces: Vec::new(),
                                fill,
                            });
                            continue;
                        }
                        PathSegment::LineTo(p) => Piece::Line(map(p)),
                        PathSegment::QuadTo(c, p) => Piece::Quad(map(c), map(p)),
                        PathSegment::CubicTo(c1, c2, p) => Piece::Cubic(map(c1), map(c2), map(p)),
                        PathSegment::Close => {
                            if let Some(subpath) = current.as_mut() {
                                if at != subpath.start {
                                    subpath.pieces.push(StepPiece {
                                        from: at,
                                        piece: Piece::Line(subpath.start),
                                    });
                                }
                                at = subpath.start;
                            }
                            continue;
                        }
                    };
                    // usvg always starts a subpath with a move; be safe if it ever does not.
                    let subpath = current.get_or_insert_with(|| Subpath {
                        start: at,
                        pieces: Vec::new(),
                        fill,
                    });
                    subpath.pieces.push(StepPiece { from: at, piece });
                    at = piece.end();
                }
                subpaths.extend(current);
            }
            _ => {}
        }
    }
}

/// Bounding box of the curves themselves (Bézier extrema, not control points), `None` when
/// nothing has a piece.
fn bounding_box(subpaths: &[Subpath]) -> Option<kurbo::Rect> {
    subpaths
        .iter()
        .flat_map(|s| s.pieces.iter())
        .map(StepPiece::bounding_box)
        .reduce(|a, b| a.union(b))
}
