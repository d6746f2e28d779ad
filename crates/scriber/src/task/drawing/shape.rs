//! Shapes of a drawing (line, polyline, arc, circle, rectangle, polygon, the report's arch,
//! svg, text, fill), in drawing coordinates, and their strokes of [`Segment`]s.

use super::fill::{fill_circle, fill_polygon, FillError, FillOptions, Pattern, DEFAULT_PEN_WIDTH};
use super::segment::{Segment, CONNECT_TOLERANCE};
use super::svg::{svg_drawing, SvgOptions};
use super::text::{text_strokes, TextOptions};
use crate::error::{Error, Result};
use crate::limits::{
    self, show, MAX_COORDINATE_M, MAX_DRAWING_SIZE_M, MAX_POLYGON_SIDES, MAX_SEGMENTS, MAX_SHAPES,
    MAX_TEXT_CHARS, MIN_DRAWING_SIZE_M,
};
use crate::math::Point2;
use serde::Deserialize;
use std::f64::consts::{FRAC_PI_2, PI};
use std::path::PathBuf;

/// Points of shapes have exactly two numbers; the error names the key, which the tagged
/// shape table would otherwise lose.
mod key {
    use super::Point2;
    use crate::limits::exact::{exact, exact_list};
    use serde::de::{Deserializer, Error};

    fn named<T, E: Error>(key: &str, result: Result<T, E>) -> Result<T, E> {
        result.map_err(|e| E::custom(format!("`{key}`: {e}")))
    }
    pub fn center<'de, D: Deserializer<'de>>(d: D) -> Result<Point2, D::Error> {
        named("center", exact(d))
    }
    pub fn corner<'de, D: Deserializer<'de>>(d: D) -> Result<Point2, D::Error> {
        named("corner", exact(d))
    }
    pub fn from<'de, D: Deserializer<'de>>(d: D) -> Result<Point2, D::Error> {
        named("from", exact(d))
    }
    pub fn to<'de, D: Deserializer<'de>>(d: D) -> Result<Point2, D::Error> {
        named("to", exact(d))
    }
    pub fn points<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<Point2>, D::Error> {
        named("points", exact_list(d))
    }
    pub fn outline<'de, D: Deserializer<'de>>(d: D) -> Result<Box<super::Shape>, D::Error> {
        named(
            "outline",
            <super::Shape as serde::Deserialize>::deserialize(d).map(Box::new),
        )
    }
    pub fn holes<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<super::Shape>, D::Error> {
        named("holes", <Vec<super::Shape> as serde::Deserialize>::deserialize(d))
    }
    /// `fill = true`, `false` or a table of fill keys.
    pub fn fill<'de, D: Deserializer<'de>>(d: D) -> Result<Option<super::FillKeys>, D::Error> {
        struct Fill;
        impl<'de> serde::de::Visitor<'de> for Fill {
            type Value = Option<super::FillKeys>;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("true, false or a table of fill keys (spacing, angle_deg, pen_width, pattern)")
            }
            fn visit_bool<E: Error>(self, v: bool) -> Result<Self::Value, E> {
                Ok(v.then(super::FillKeys::default))
            }
            fn visit_map<A: serde::de::MapAccess<'de>>(self, map: A) -> Result<Self::Value, A::Error> {
                let keys = serde::de::value::MapAccessDeserializer::new(map);
                <super::FillKeys as serde::Deserialize>::deserialize(keys).map(Some)
            }
        }
        named("fill", d.deserialize_any(Fill))
    }
}

fn pen_width() -> f64 {
    DEFAULT_PEN_WIDTH
}

/// The keys of an `svg` shape's `fill` table (as the `fill` shape's own).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FillKeys {
    /// Distance between passes, m (default: the pen width).
    pub spacing: Option<f64>,
    /// Direction of the passes, degrees from `right` towards `up` (default 0).
    #[serde(default)]
    pub angle_deg: f64,
    /// Width of the tool's track, m (default 0.5 mm): passes keep half of it from the edge.
    #[serde(default = "pen_width")]
    pub pen_width: f64,
    /// `"lines"` (default) or `"spiral"`.
    #[serde(default)]
    pub pattern: Pattern,
}

impl Default for FillKeys {
    fn default() -> Self {
        FillKeys {
            spacing: None,
            angle_deg: 0.0,
            pen_width: DEFAULT_PEN_WIDTH,
            pattern: Pattern::Lines,
        }
    }
}

impl FillKeys {
    fn options(&self) -> FillOptions {
        FillOptions {
            spacing: self.spacing.unwrap_or(self.pen_width),
            angle_deg: self.angle_deg,
            pen_width: self.pen_width,
            pattern: self.pattern,
        }
    }
}

/// A fill's error placed at its key under `field`.
fn fill_error(field: &str, e: FillError) -> Error {
    Error::InvalidScenario {
        field: format!("{field}.{}", e.key),
        problem: e.problem,
    }
}

fn zero2() -> Point2 {
    [0.0, 0.0]
}
fn ninety() -> f64 {
    90.0
}
fn chord_tolerance() -> f64 {
    1e-4
}

/// One shape of a drawing, in drawing coordinates (m, before placement and scale).
/// Angles are in degrees here, at the edge, and named so.
///
/// This is also the scenario file's `[[drawing.shapes]]` table: `shape = "circle"` etc.
/// picks the variant, the other keys are its fields, and the defaults below apply to keys
/// left out (unknown keys are an error).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(tag = "shape", rename_all = "lowercase", deny_unknown_fields)]
pub enum Shape {
    /// A straight line.
    Line {
        /// Start, m.
        #[serde(deserialize_with = "key::from")]
        from: Point2,
        /// End, m.
        #[serde(deserialize_with = "key::to")]
        to: Point2,
    },
    /// Straight lines through `points`, back to the first when `closed`.
    Polyline {
        /// Vertices, m.
        #[serde(deserialize_with = "key::points")]
        points: Vec<Point2>,
        /// Whether to return to the first point (default false).
        #[serde(default)]
        closed: bool,
    },
    /// A circular arc from `start_deg` sweeping `sweep_deg` (positive counter-clockwise).
    Arc {
        /// Centre, m (default the origin).
        #[serde(default = "zero2", deserialize_with = "key::center")]
        center: Point2,
        /// Radius, m.
        radius: f64,
        /// Start angle, degrees from `right` towards `up` (default 0).
        #[serde(default)]
        start_deg: f64,
        /// Signed sweep, degrees.
        sweep_deg: f64,
    },
    /// A full circle starting at `start_deg`.
    Circle {
        /// Centre, m (default the origin).
        #[serde(default = "zero2", deserialize_with = "key::center")]
        center: Point2,
        /// Radius, m.
        radius: f64,
        /// Angle of the start point, degrees (default 90: the top).
        #[serde(default = "ninety")]
        start_deg: f64,
        /// Trace clockwise instead of counter-clockwise (default false).
        #[serde(default)]
        clockwise: bool,
    },
    /// An axis-aligned rectangle from its lower-left `corner`, counter-clockwise.
    Rectangle {
        /// Lower-left corner, m (default the origin).
        #[serde(default = "zero2", deserialize_with = "key::corner")]
        corner: Point2,
        /// Width along `right`, m.
        width: f64,
        /// Height along `up`, m.
        height: f64,
    },
    /// A regular polygon inscribed in a circle, from the vertex at `start_deg`,
    /// counter-clockwise.
    Polygon {
        /// Centre, m (default the origin).
        #[serde(default = "zero2", deserialize_with = "key::center")]
        center: Point2,
        /// Circumradius, m.
        radius: f64,
        /// Number of sides (>= 3).
        sides: usize,
        /// Angle of the first vertex, degrees (default 90: the top).
        #[serde(default = "ninety")]
        start_deg: f64,
    },
    /// The report's arch: a semicircle of `radius` about `center` on a rectangle `2 radius`
    /// wide and `height` tall below it, traced from the top: quarter arc to the left end,
    /// down, right, up, quarter arc back to the top (five segments).
    Arch {
        /// Centre of the semicircle, m (default the origin).
        #[serde(default = "zero2", deserialize_with = "key::center")]
        center: Point2,
        /// Radius, m.
        radius: f64,
        /// Height of the rectangle, m (default: the radius).
        height: Option<f64>,
    },
    /// The drawn geometry of an SVG file, scaled uniformly to `width` or `height`, the
    /// centre of its bounding box at `center`; every subpath is a stroke, and with `fill`
    /// the filled paths are also hatched inside (see [`super::fill`]).
    Svg {
        /// The SVG file (a scenario resolves it relative to the scenario's folder).
        file: PathBuf,
        /// Width of the drawing, m (give this or `height`).
        width: Option<f64>,
        /// Height of the drawing, m (give this or `width`).
        height: Option<f64>,
        /// Where the centre of the bounding box goes, m (default the origin).
        #[serde(default = "zero2", deserialize_with = "key::center")]
        center: Point2,
        /// Chord tolerance for flattening curves, m (default 0.1 mm).
        #[serde(default = "chord_tolerance")]
        tolerance: f64,
        /// Hatch the filled paths: `true` (the defaults of [`FillKeys`]) or a table of its
        /// keys (default: no fill).
        #[serde(default, deserialize_with = "key::fill")]
        fill: Option<FillKeys>,
    },
    /// The inside of a closed `outline` (a rectangle, polygon, circle, arch or closed
    /// polyline), less its `holes` (even-odd), filled with passes or a spiral kept half a
    /// pen width inside the edges (see [`super::fill`]).
    Fill {
        /// The closed shape to fill.
        #[serde(deserialize_with = "key::outline")]
        outline: Box<Shape>,
        /// Closed shapes inside it left unfilled (default none).
        #[serde(default, deserialize_with = "key::holes")]
        holes: Vec<Shape>,
        /// Distance between passes or loops, m (default: the pen width, a solid fill).
        spacing: Option<f64>,
        /// Direction of the passes, degrees from `right` towards `up` (default 0).
        #[serde(default)]
        angle_deg: f64,
        /// Width of the tool's track, m (default 0.5 mm).
        #[serde(default = "pen_width")]
        pen_width: f64,
        /// `"lines"` (default) or `"spiral"`.
        #[serde(default)]
        pattern: Pattern,
    },
    /// Text in a single-stroke font; lines separated by `\n`.
    Text {
        /// The text.
        text: String,
        /// Cap height, m.
        height: f64,
        /// Where the centre of the text's bounding box goes, m (default the origin).
        #[serde(default = "zero2", deserialize_with = "key::center")]
        center: Point2,
        /// Chord tolerance for flattening curved glyphs, m (default 0.1 mm).
        #[serde(default = "chord_tolerance")]
        tolerance: f64,
    },
}

/// Strokes of polylines (the form SVG and text readers give) as line segments; points
/// closer than the connect tolerance are merged.
pub fn polyline_strokes(polylines: &[Vec<Point2>]) -> Vec<Vec<Segment>> {
    polylines
        .iter()
        .map(|points| {
            points
                .windows(2)
                .map(|w| Segment::Line {
                    start: w[0],
                    end: w[1],
                })
                .filter(|s| s.length() > CONNECT_TOLERANCE)
                .collect::<Vec<_>>()
        })
        .filter(|stroke| !stroke.is_empty())
        .collect()
}

pub(super) fn positive(field: String, value: f64, what: &str) -> Result<()> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(Error::InvalidScenario {
            field,
            problem: format!("{what} must be a finite number > 0, got {}", show(value)),
        })
    }
}

/// A shape's length (a radius, a width, a height): finite, > 0 and at most
/// [`MAX_COORDINATE_M`], so that a huge one is named by its key, not by the placed drawing's
/// size it makes infinite.
fn length(field: String, value: f64, what: &str) -> Result<()> {
    positive(field.clone(), value, what)?;
    if value > MAX_COORDINATE_M {
        return Err(Error::InvalidScenario {
            field,
            problem: format!(
                "{what} must be at most {} m, got {} m (lengths are in metres)",
                show(MAX_COORDINATE_M),
                show(value)
            ),
        });
    }
    Ok(())
}

/// An SVG's or a text's size: > 0 and at most [`MAX_DRAWING_SIZE_M`], checked before the
/// reader flattens curves at a tolerance relative to it.
fn size_at_most(field: String, value: f64, what: &str) -> Result<()> {
    limits::check_positive(value, MAX_DRAWING_SIZE_M, " m")
        .map(|_| ())
        .map_err(|problem| Error::InvalidScenario {
            field,
            problem: format!("{what} {problem}"),
        })
}

/// Angles of shapes (start angles, sweeps) are bounded by [`limits::MAX_ANGLE_DEG`].
fn angle_deg(field: String, value: f64) -> Result<()> {
    let high = limits::MAX_ANGLE_DEG;
    limits::check_range(value, -high, high, " deg")
        .map(|_| ())
        .map_err(|problem| Error::InvalidScenario { field, problem })
}

/// The closed shape `shape` (an outline or a hole of a fill) as a ring of points, `field`
/// naming it in errors. Arcs become chords that change direction by at most
/// `2 acos(1 - 1e-4)` (a sagitta of 1e-4 of the radius): with their vertices on the arc
/// (`outside` false: the ring lies within the curve, as an outline's must, so the pen keeps
/// inside the true curve), or circumscribed (`outside`: its edges touch the arc and enclose
/// it, as a hole's must).
fn outline_ring(shape: &Shape, field: &str, outside: bool) -> Result<Vec<Point2>> {
    match shape {
        Shape::Rectangle { .. } | Shape::Polygon { .. } | Shape::Circle { .. } | Shape::Arch { .. } => {}
        Shape::Polyline { points, closed } => {
            if !closed && points.first() != points.last() {
                return Err(Error::InvalidScenario {
                    field: format!("{field}.closed"),
                    problem: "a polyline that bounds a fill must be closed: set closed = true".into(),
                });
            }
        }
        other => {
            return Err(Error::InvalidScenario {
                field: field.to_string(),
                problem: format!(
                "a fill's outline or hole is a closed shape (rectangle, polygon, circle, arch or a closed \
                     polyline), not a `{}`{}",
                other.kind(),
                if matches!(other, Shape::Svg { .. }) {
                    " (an svg shape hatches its filled paths itself: give it `fill`)"
                } else {
                    ""
                }
            ),
            })
        }
    }
    let mut ring = Vec::new();
    let step = 2.0 * (1.0 - 1e-4f64).acos();
    for segment in shape.segments(field)? {
        match segment {
            Segment::Line { start, .. } => ring.push(start),
            Segment::Arc {
                center,
                radius,
                start_angle,
                sweep,
            } => {
                let n = (sweep.abs() / step).ceil().max(1.0) as usize;
                let delta = sweep / n as f64;
                let at =
                    |angle: f64, rho: f64| [center[0] + rho * angle.cos(), center[1] + rho * angle.sin()];
                ring.push(at(start_angle, radius));
                if outside {
                    let rho = radius / (delta / 2.0).cos();
                    ring.extend((0..n).map(|k| at(start_angle + (k as f64 + 0.5) * delta, rho)));
                } else {
                    ring.extend((1..n).map(|k| at(start_angle + k as f64 * delta, radius)));
                }
            }
            Segment::PenUp { .. } => {}
        }
    }
    Ok(ring)
}

impl Shape {
    /// The name of the shape's kind, as `shape = "..."` writes it.
    pub fn kind(&self) -> &'static str {
        match self {
            Shape::Line { .. } => "line",
            Shape::Polyline { .. } => "polyline",
            Shape::Arc { .. } => "arc",
            Shape::Circle { .. } => "circle",
            Shape::Rectangle { .. } => "rectangle",
            Shape::Polygon { .. } => "polygon",
            Shape::Arch { .. } => "arch",
            Shape::Svg { .. } => "svg",
            Shape::Fill { .. } => "fill",
            Shape::Text { .. } => "text",
        }
    }

    /// The shape's strokes, in drawing coordinates: one for every kind but `svg` and
    /// `text`, which give one a subpath or pen stroke, and `fill` (and an `svg` with `fill`),
    /// which gives as many as its passes need. `field` names the shape in errors.
    ///
    /// # Errors
    /// As [`Shape::segments`]; for `svg` and `text`, what their readers report; for a fill,
    /// its keys (see [`super::fill`]).
    pub fn strokes(&self, field: &str) -> Result<Vec<Vec<Segment>>> {
        match self {
            Shape::Svg {
                file,
                width,
                height,
                center,
                tolerance,
                fill,
            } => {
                match (width, height) {
                    (Some(_), Some(_)) => {
                        return Err(Error::InvalidScenario {
                            field: field.to_string(),
                            problem: "give width or height, not both (the SVG is scaled uniformly)".into(),
                        })
                    }
                    (None, None) => {
                        return Err(Error::InvalidScenario {
                            field: field.to_string(),
                            problem: "needs width or height, m".into(),
                        })
                    }
                    (Some(size), None) => size_at_most(format!("{field}.width"), *size, "the width")?,
                    (None, Some(size)) => size_at_most(format!("{field}.height"), *size, "the height")?,
                }
                positive(format!("{field}.tolerance"), *tolerance, "the tolerance")?;
                let options = SvgOptions {
                    width: *width,
                    height: *height,
                    center: *center,
                    tolerance: *tolerance,
                };
                let drawing = svg_drawing(file, &options).map_err(|e| {
                    Error::in_named_file(
                        format!("{field}.file"),
                        format!("{:?}", file.display().to_string()),
                        e,
                    )
                })?;
                let mut strokes = polyline_strokes(&drawing.strokes);
                if let Some(keys) = fill {
                    let field = format!("{field}.fill");
                    let options = keys.options();
                    super::fill::check_options(&options).map_err(|e| fill_error(&field, e))?;
                    let mut count: usize = strokes.iter().map(Vec::len).sum();
                    for region in &drawing.fills {
                        let made = match fill_polygon(&region.rings, &options) {
                            Ok(made) => made,
                            // A filled path thinner than the pen keeps only its outline.
                            Err(e) if e.key == "pen_width" => continue,
                            Err(e) => {
                                return Err(fill_error(
                                    &field,
                                    FillError {
                                        problem: format!("{}: {}", region.name, e.problem),
                                        ..e
                                    },
                                ))
                            }
                        };
                        count += made.iter().map(Vec::len).sum::<usize>();
                        if count > MAX_SEGMENTS {
                            return Err(Error::InvalidScenario {
                                field: format!("{field}.spacing"),
                                problem: format!(
                                    "the fills would make more than the limit of {MAX_SEGMENTS} segments: raise \
                                     `spacing`"
                                ),
                            });
                        }
                        strokes.extend(made);
                    }
                }
                Ok(strokes)
            }
            Shape::Fill {
                outline,
                holes,
                spacing,
                angle_deg,
                pen_width,
                pattern,
            } => {
                let options = FillKeys {
                    spacing: *spacing,
                    angle_deg: *angle_deg,
                    pen_width: *pen_width,
                    pattern: *pattern,
                }
                .options();
                let outline_field = format!("{field}.outline");
                let strokes = match &**outline {
                    Shape::Circle {
                        center,
                        radius,
                        start_deg,
                        clockwise,
                    } if holes.is_empty() => {
                        outline.segments(&outline_field)?;
                        fill_circle(*center, *radius, start_deg.to_radians(), *clockwise, &options)
                    }
                    _ => {
                        let mut rings = vec![outline_ring(outline, &outline_field, false)?];
                        if holes.len() > MAX_SHAPES {
                            return Err(Error::InvalidScenario {
                                field: format!("{field}.holes"),
                                problem: format!(
                                    "has {} holes, more than the limit of {MAX_SHAPES}",
                                    holes.len()
                                ),
                            });
                        }
                        for (j, hole) in holes.iter().enumerate() {
                            rings.push(outline_ring(hole, &format!("{field}.holes[{j}]"), true)?);
                        }
                        fill_polygon(&rings, &options)
                    }
                };
                strokes.map_err(|e| fill_error(field, e))
            }
            Shape::Text {
                text,
                height,
                center,
                tolerance,
            } => {
                size_at_most(format!("{field}.height"), *height, "the height")?;
                positive(format!("{field}.tolerance"), *tolerance, "the tolerance")?;
                let length = text.chars().count();
                if length > MAX_TEXT_CHARS {
                    return Err(Error::InvalidScenario {
                        field: format!("{field}.text"),
                        problem: format!(
                            "has {length} characters, more than the limit of {MAX_TEXT_CHARS}: \"{}\"",
                            limits::echo(text)
                        ),
                    });
                }
                let options = TextOptions {
                    height: *height,
                    center: *center,
                    tolerance: *tolerance,
                };
                let polylines = text_strokes(text, &options).map_err(|e| Error::InvalidScenario {
                    field: field.to_string(),
                    problem: e.to_string(),
                })?;
                Ok(polyline_strokes(&polylines))
            }
            _ => Ok(vec![self.segments(field)?]),
        }
    }

    /// The shape's segments, in drawing coordinates, as one sequence (several strokes of an
    /// `svg` or `text` shape are concatenated). `field` names the shape in errors
    /// (e.g. `shapes[2]`; the scenario reader places it in the file, `drawing.shapes[2]`).
    ///
    /// # Errors
    /// [`Error::InvalidScenario`] for a non-positive radius or size, fewer than 2 points,
    /// fewer than 3 sides, or a non-finite number.
    pub fn segments(&self, field: &str) -> Result<Vec<Segment>> {
        let f = |name: &str| format!("{field}.{name}");
        let line = |start: Point2, end: Point2| Segment::Line { start, end };
        let segments = match self {
            Shape::Line { from, to } => vec![line(*from, *to)],
            Shape::Polyline { points, closed } => {
                if points.len() < 2 || points.len() > MAX_SEGMENTS {
                    return Err(Error::InvalidScenario {
                        field: f("points"),
                        problem: format!(
                            "a polyline needs from 2 to the limit of {MAX_SEGMENTS} points, got {}",
                            points.len()
                        ),
                    });
                }
                let mut segments: Vec<Segment> = points.windows(2).map(|w| line(w[0], w[1])).collect();
                if *closed {
                    segments.push(line(points[points.len() - 1], points[0]));
                }
                segments
            }
            Shape::Arc {
                center,
                radius,
                start_deg,
                sweep_deg,
            } => {
                length(f("radius"), *radius, "the radius")?;
                positive(f("sweep_deg"), sweep_deg.abs(), "the sweep's magnitude")?;
                angle_deg(f("sweep_deg"), *sweep_deg)?;
                angle_deg(f("start_deg"), *start_deg)?;
                vec![Segment::Arc {
                    center: *center,
                    radius: *radius,
                    start_angle: start_deg.to_radians(),
                    sweep: sweep_deg.to_radians(),
                }]
            }
            Shape::Circle {
                center,
                radius,
                start_deg,
                clockwise,
            } => {
                length(f("radius"), *radius, "the radius")?;
                angle_deg(f("start_deg"), *start_deg)?;
                vec![Segment::Arc {
                    center: *center,
                    radius: *radius,
                    start_angle: start_deg.to_radians(),
                    sweep: if *clockwise { -2.0 * PI } else { 2.0 * PI },
                }]
            }
            Shape::Rectangle {
                corner,
                width,
                height,
            } => {
                length(f("width"), *width, "the width")?;
                length(f("height"), *height, "the height")?;
                let [x, y] = *corner;
                let (w, h) = (*width, *height);
                vec![
                    line([x, y], [x + w, y]),
                    line([x + w, y], [x + w, y + h]),
                    line([x + w, y + h], [x, y + h]),
                    line([x, y + h], [x, y]),
                ]
            }
            Shape::Polygon {
                center,
                radius,
                sides,
                start_deg,
            } => {
                length(f("radius"), *radius, "the radius")?;
                if *sides < 3 || *sides > MAX_POLYGON_SIDES {
                    return Err(Error::InvalidScenario {
                        field: f("sides"),
                        problem: format!(
                            "a polygon needs from 3 to the limit of {MAX_POLYGON_SIDES} sides (draw a circle \
                             for more), got {sides}"
                        ),
                    });
                }
                angle_deg(f("start_deg"), *start_deg)?;
                let vertex = |k: usize| {
                    let angle = start_deg.to_radians() + 2.0 * PI * k as f64 / *sides as f64;
                    [center[0] + radius * angle.cos(), center[1] + radius * angle.sin()]
                };
                (0..*sides).map(|k| line(vertex(k), vertex(k + 1))).collect()
            }
            Shape::Arch {
                center,
                radius,
                height,
            } => {
                length(f("radius"), *radius, "the radius")?;
                let height = height.unwrap_or(*radius);
                length(f("height"), height, "the height")?;
                let [cx, cy] = *center;
                let (r, h) = (*radius, height);
                vec![
                    Segment::Arc {
                        center: *center,
                        radius: r,
                        start_angle: FRAC_PI_2,
                        sweep: FRAC_PI_2,
                    },
                    line([cx - r, cy], [cx - r, cy - h]),
                    line([cx - r, cy - h], [cx + r, cy - h]),
                    line([cx + r, cy - h], [cx + r, cy]),
                    Segment::Arc {
                        center: *center,
                        radius: r,
                        start_angle: 0.0,
                        sweep: FRAC_PI_2,
                    },
                ]
            }
            Shape::Svg { .. } | Shape::Text { .. } | Shape::Fill { .. } => self.strokes(field)?.concat(),
        };
        for (k, segment) in segments.iter().enumerate() {
            let numbers: Vec<f64> = match *segment {
                Segment::Line { start, end } => vec![start[0], start[1], end[0], end[1]],
                Segment::Arc {
                    center,
                    radius,
                    start_angle,
                    sweep,
                } => vec![center[0], center[1], radius, start_angle, sweep],
                Segment::PenUp { start, end } => start.iter().chain(&end).copied().collect(),
            };
            if numbers.iter().any(|x| !x.is_finite()) {
                return Err(Error::InvalidScenario {
                    field: field.to_string(),
                    problem: format!("segment {} has a non-finite coordinate", k + 1),
                });
            }
        }
        Ok(segments)
    }
}

/// The bounding box `[min_x, min_y, max_x, max_y]` of a segment's wall-plane trace (an
/// arc's includes the axis extremes its sweep passes).
fn segment_box(segment: &Segment) -> [f64; 4] {
    let mut points = vec![segment.start(), segment.end()];
    if let Segment::Arc {
        center,
        radius,
        start_angle,
        sweep,
    } = *segment
    {
        let (low, high) = if sweep >= 0.0 {
            (start_angle, start_angle + sweep)
        } else {
            (start_angle + sweep, start_angle)
        };
        // The extremes at multiples of 90 degrees within the sweep (at most 8 of them).
        let first = (low / FRAC_PI_2).ceil();
        let mut k = first;
        while k * FRAC_PI_2 <= high && k - first < 8.0 {
            let angle = k * FRAC_PI_2;
            points.push([center[0] + radius * angle.cos(), center[1] + radius * angle.sin()]);
            k += 1.0;
        }
    }
    points.iter().fold(
        [f64::INFINITY, f64::INFINITY, f64::NEG_INFINITY, f64::NEG_INFINITY],
        |[x0, y0, x1, y1], p| [x0.min(p[0]), y0.min(p[1]), x1.max(p[0]), y1.max(p[1])],
    )
}

/// The placed drawing's size (largest side of its bounding box) must be within
/// [`MIN_DRAWING_SIZE_M`] and [`MAX_DRAWING_SIZE_M`], and every point within
/// [`MAX_COORDINATE_M`] of the wall's origin.
pub(super) fn check_placed_size(strokes: &[Vec<Segment>], scale: f64) -> Result<()> {
    let [x0, y0, x1, y1] = strokes.iter().flatten().map(segment_box).fold(
        [f64::INFINITY, f64::INFINITY, f64::NEG_INFINITY, f64::NEG_INFINITY],
        |[a0, b0, a1, b1], [c0, d0, c1, d1]| [a0.min(c0), b0.min(d0), a1.max(c1), b1.max(d1)],
    );
    let size = (x1 - x0).max(y1 - y0);
    let far = [x0, y0, x1, y1].iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let problem = if !(MIN_DRAWING_SIZE_M..=MAX_DRAWING_SIZE_M).contains(&size) {
        format!(
            "the placed drawing is {} m across (with drawing.scale = {}), outside the bounds of {} m to {} m",
            show(size),
            show(scale),
            show(MIN_DRAWING_SIZE_M),
            show(MAX_DRAWING_SIZE_M)
        )
    } else if !(..=MAX_COORDINATE_M).contains(&far) {
        format!(
            "the placed drawing reaches {} m from the wall's origin, beyond the limit of {} m",
            show(far),
            show(MAX_COORDINATE_M)
        )
    } else {
        return Ok(());
    };
    Err(Error::InvalidScenario {
        field: String::new(),
        problem,
    })
}
