//! Drawings: shapes placed on a wall, compiled into a path of line and arc segments in wall
//! coordinates `(right, up)`, metres, made of strokes joined by pen-up moves.
//!
//! A **stroke** is a connected run of segments traced with the pen on the wall. Consecutive
//! shapes whose ends meet (within [`CONNECT_TOLERANCE`]) form one stroke; where they do not
//! meet, and between the strokes of a shape that has several, the pen lifts along the wall
//! normal by a clearance, travels at that height in a straight line, and comes back down:
//! three [`Segment::PenUp`] segments, which leave the wall plane. [`super::order`] chooses the
//! order and direction of the strokes.

use super::order::{self, Order, PenStart};
use super::svg::{svg_strokes, SvgOptions};
use super::text::{text_strokes, TextOptions};
use crate::error::{Error, Result};
use crate::limits::{
    self, show, MAX_COORDINATE_M, MAX_DRAWING_SIZE_M, MAX_POLYGON_SIDES, MAX_SCALE, MAX_SEGMENTS, MAX_SHAPES,
    MAX_STROKES, MAX_TEXT_CHARS, MIN_DRAWING_SIZE_M, MIN_SCALE,
};
use serde::Deserialize;
use std::f64::consts::{FRAC_PI_2, PI};
use std::path::PathBuf;

/// A point or vector in wall coordinates `(right, up)`, m.
pub type Point2 = [f64; 2];

/// A point in wall coordinates with a height above the wall: `(right, up, height)`, m.
pub type Point3 = [f64; 3];

/// One piece of a path, traced at constant curvature.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Segment {
    /// A straight line from `start` to `end`.
    Line {
        /// Start point, m.
        start: Point2,
        /// End point, m.
        end: Point2,
    },
    /// A circular arc: centre, radius (m), start angle (rad, from `right` towards `up`) and
    /// signed sweep (rad, positive counter-clockwise as seen from the pen's side).
    Arc {
        /// Centre, m.
        center: Point2,
        /// Radius, m.
        radius: f64,
        /// Angle of the start point, rad.
        start_angle: f64,
        /// Signed swept angle, rad.
        sweep: f64,
    },
    /// A pen-up move: a straight line off the wall, from `start` to `end`, each
    /// `(right, up, height above the wall)`. The pen does not touch the wall along it.
    PenUp {
        /// Start, m.
        start: Point3,
        /// End, m.
        end: Point3,
    },
}

/// Position, velocity direction and curvature of a segment at arc length `s`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PathPoint {
    /// Position, m.
    pub position: Point2,
    /// Unit tangent in the direction of travel.
    pub tangent: Point2,
    /// Curvature vector (towards the centre of curvature, magnitude 1/radius), 1/m.
    pub curvature: Point2,
    /// Height above the wall, m (0 with the pen down).
    pub height: f64,
    /// Rate of change of the height with arc length (the tangent's component along the
    /// wall normal).
    pub height_tangent: f64,
}

impl Segment {
    /// Length of the segment, m.
    pub fn length(&self) -> f64 {
        match *self {
            Segment::Line { start, end } => (end[0] - start[0]).hypot(end[1] - start[1]),
            Segment::Arc { radius, sweep, .. } => radius * sweep.abs(),
            Segment::PenUp { start, end } => (end[0] - start[0])
                .hypot(end[1] - start[1])
                .hypot(end[2] - start[2]),
        }
    }

    /// Whether the pen touches the wall along this segment.
    pub fn pen_down(&self) -> bool {
        !matches!(self, Segment::PenUp { .. })
    }

    /// The same segment traced backwards.
    pub fn reversed(&self) -> Segment {
        match *self {
            Segment::Line { start, end } => Segment::Line {
                start: end,
                end: start,
            },
            Segment::Arc {
                center,
                radius,
                start_angle,
                sweep,
            } => Segment::Arc {
                center,
                radius,
                start_angle: start_angle + sweep,
                sweep: -sweep,
            },
            Segment::PenUp { start, end } => Segment::PenUp {
                start: end,
                end: start,
            },
        }
    }

    /// The segment moved by `origin` and scaled by `scale` (in the wall plane; a pen-up
    /// move's height is kept).
    pub fn placed(&self, origin: Point2, scale: f64) -> Segment {
        let place = |p: Point2| [origin[0] + scale * p[0], origin[1] + scale * p[1]];
        match *self {
            Segment::Line { start, end } => Segment::Line {
                start: place(start),
                end: place(end),
            },
            Segment::Arc {
                center,
                radius,
                start_angle,
                sweep,
            } => Segment::Arc {
                center: place(center),
                radius: radius * scale,
                start_angle,
                sweep,
            },
            Segment::PenUp { start, end } => {
                let (a, b) = (place([start[0], start[1]]), place([end[0], end[1]]));
                Segment::PenUp {
                    start: [a[0], a[1], start[2]],
                    end: [b[0], b[1], end[2]],
                }
            }
        }
    }

    /// The start point.
    pub fn start(&self) -> Point2 {
        self.at(0.0).position
    }

    /// The end point.
    pub fn end(&self) -> Point2 {
        self.at(self.length()).position
    }

    /// Position, tangent and curvature at arc length `s` from the start (clamped to the
    /// segment).
    pub fn at(&self, s: f64) -> PathPoint {
        match *self {
            Segment::Line { start, end } => {
                let length = self.length();
                let u = if length > 0.0 {
                    (s / length).clamp(0.0, 1.0)
                } else {
                    0.0
                };
                let tangent = if length > 0.0 {
                    [(end[0] - start[0]) / length, (end[1] - start[1]) / length]
                } else {
                    [0.0, 0.0]
                };
                PathPoint {
                    position: [
                        start[0] + u * (end[0] - start[0]),
                        start[1] + u * (end[1] - start[1]),
                    ],
                    tangent,
                    curvature: [0.0, 0.0],
                    height: 0.0,
                    height_tangent: 0.0,
                }
            }
            Segment::PenUp { start, end } => {
                let length = self.length();
                let u = if length > 0.0 {
                    (s / length).clamp(0.0, 1.0)
                } else {
                    0.0
                };
                let d = [end[0] - start[0], end[1] - start[1], end[2] - start[2]];
                let t = |i: usize| if length > 0.0 { d[i] / length } else { 0.0 };
                PathPoint {
                    position: [start[0] + u * d[0], start[1] + u * d[1]],
                    tangent: [t(0), t(1)],
                    curvature: [0.0, 0.0],
                    height: start[2] + u * d[2],
                    height_tangent: t(2),
                }
            }
            Segment::Arc {
                center,
                radius,
                start_angle,
                sweep,
            } => {
                let direction = sweep.signum();
                let s = s.clamp(0.0, self.length());
                let angle = start_angle + direction * s / radius;
                let (sin, cos) = angle.sin_cos();
                PathPoint {
                    position: [center[0] + radius * cos, center[1] + radius * sin],
                    tangent: [-direction * sin, direction * cos],
                    curvature: [-cos / radius, -sin / radius],
                    height: 0.0,
                    height_tangent: 0.0,
                }
            }
        }
    }
}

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
    /// centre of its bounding box at `center`; every subpath is a stroke, fills are ignored.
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

fn positive(field: String, value: f64, what: &str) -> Result<()> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(Error::InvalidScenario {
            field,
            problem: format!("{what} must be a finite number > 0, got {}", show(value)),
        })
    }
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

impl Shape {
    /// The shape's strokes, in drawing coordinates: one for every kind but `svg` and
    /// `text`, which give one a subpath or pen stroke. `field` names the shape in errors.
    ///
    /// # Errors
    /// As [`Shape::segments`]; for `svg` and `text`, what their readers report.
    pub fn strokes(&self, field: &str) -> Result<Vec<Vec<Segment>>> {
        match self {
            Shape::Svg {
                file,
                width,
                height,
                center,
                tolerance,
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
                let polylines = svg_strokes(file, &options).map_err(|e| {
                    Error::in_named_file(
                        format!("{field}.file"),
                        format!("{:?}", file.display().to_string()),
                        e,
                    )
                })?;
                Ok(polyline_strokes(&polylines))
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
    /// (e.g. `drawing.shapes[2]`).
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
                positive(f("radius"), *radius, "the radius")?;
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
                positive(f("radius"), *radius, "the radius")?;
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
                positive(f("width"), *width, "the width")?;
                positive(f("height"), *height, "the height")?;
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
                positive(f("radius"), *radius, "the radius")?;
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
                positive(f("radius"), *radius, "the radius")?;
                let height = height.unwrap_or(*radius);
                positive(f("height"), height, "the height")?;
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
            Shape::Svg { .. } | Shape::Text { .. } => self.strokes(field)?.concat(),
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
fn check_placed_size(strokes: &[Vec<Segment>], scale: f64) -> Result<()> {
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
        field: "drawing".into(),
        problem,
    })
}

/// A drawing: its strokes and the pen-up moves between them, in tracing order, placed
/// (`origin` + `scale` * point) in wall coordinates, m.
#[derive(Debug, Clone, PartialEq)]
pub struct Path {
    /// The segments, in tracing order (pen-up moves are [`Segment::PenUp`]).
    pub segments: Vec<Segment>,
    /// The in-plane pen-up travel the strokes would need in the file's order and
    /// directions, m (equal to [`Path::pen_up_travel`] when the order is the file's).
    pub file_order_travel: f64,
}

/// How close (m) the end of one shape must be to the start of the next for both to be one
/// stroke.
pub const CONNECT_TOLERANCE: f64 = 1e-6;

/// Default pen-up clearance above the wall, m.
pub const DEFAULT_CLEARANCE: f64 = 0.01;

/// How strokes are joined: clearance, order and where the pen starts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PenUpMoves {
    /// Height of pen-up travel above the wall, m.
    pub clearance: f64,
    /// Stroke order.
    pub order: Order,
    /// Where the pen is when the drawing starts.
    pub start: PenStart,
}

impl Default for PenUpMoves {
    /// 1 cm clearance, the shortest order, starting on the file's first stroke.
    fn default() -> Self {
        PenUpMoves {
            clearance: DEFAULT_CLEARANCE,
            order: Order::Shortest,
            start: PenStart::FirstStroke,
        }
    }
}

fn distance(a: Point2, b: Point2) -> f64 {
    (a[0] - b[0]).hypot(a[1] - b[1])
}

/// Lift at `from`, travel at `clearance`, lower at `to`.
fn pen_up_move(from: Point2, to: Point2, clearance: f64) -> [Segment; 3] {
    let up = |p: Point2, h: f64| [p[0], p[1], h];
    [
        Segment::PenUp {
            start: up(from, 0.0),
            end: up(from, clearance),
        },
        Segment::PenUp {
            start: up(from, clearance),
            end: up(to, clearance),
        },
        Segment::PenUp {
            start: up(to, clearance),
            end: up(to, 0.0),
        },
    ]
}

impl Path {
    /// Compiles shapes into a path placed at `origin` with `scale`, with the default pen-up
    /// moves ([`PenUpMoves::default`]). Zero-length segments are dropped.
    ///
    /// # Errors
    /// As [`Path::plan`].
    pub fn from_shapes(shapes: &[Shape], origin: Point2, scale: f64) -> Result<Path> {
        Path::plan(shapes, origin, scale, &PenUpMoves::default())
    }

    /// The placed strokes of `shapes` in file order: consecutive shapes that meet (within
    /// [`CONNECT_TOLERANCE`]) continue a stroke, the others start a new one.
    ///
    /// # Errors
    /// [`Error::InvalidScenario`] naming `drawing.shapes[i]` for a bad shape, or `drawing` for a
    /// drawing with no shape or no length.
    pub fn strokes_from_shapes(shapes: &[Shape], origin: Point2, scale: f64) -> Result<Vec<Vec<Segment>>> {
        let invalid = |field: &str, problem: String| Error::InvalidScenario {
            field: field.into(),
            problem,
        };
        limits::check_range(scale, MIN_SCALE, MAX_SCALE, "").map_err(|p| invalid("drawing.scale", p))?;
        for x in origin {
            limits::check_range(x, -MAX_COORDINATE_M, MAX_COORDINATE_M, " m")
                .map_err(|p| invalid("drawing.origin", format!("each coordinate {p}")))?;
        }
        if shapes.is_empty() || shapes.len() > MAX_SHAPES {
            return Err(invalid(
                "drawing.shapes",
                format!(
                    "expected from 1 to the limit of {MAX_SHAPES} shapes, got {}",
                    shapes.len()
                ),
            ));
        }
        let mut strokes: Vec<Vec<Segment>> = Vec::new();
        let mut segment_count = 0usize;
        for (i, shape) in shapes.iter().enumerate() {
            let field = format!("drawing.shapes[{i}]");
            for stroke in shape.strokes(&field)? {
                segment_count += stroke.len();
                if segment_count > MAX_SEGMENTS {
                    return Err(invalid(
                        "drawing",
                        format!("has more than the limit of {MAX_SEGMENTS} segments (by {field})"),
                    ));
                }
                let placed: Vec<Segment> = stroke
                    .iter()
                    .map(|segment| segment.placed(origin, scale))
                    .filter(|s| s.length() > 0.0)
                    .collect();
                let Some(first) = placed.first() else { continue };
                let continues = strokes
                    .last()
                    .and_then(|last| last.last())
                    .is_some_and(|previous| distance(previous.end(), first.start()) <= CONNECT_TOLERANCE);
                if continues {
                    strokes.last_mut().expect("a stroke").extend(placed);
                } else {
                    strokes.push(placed);
                }
            }
        }
        if strokes.is_empty() {
            return Err(Error::InvalidScenario {
                field: "drawing".into(),
                problem: "the drawing has no length".into(),
            });
        }
        check_placed_size(&strokes, scale)?;
        Ok(strokes)
    }

    /// Compiles shapes into strokes ([`Path::strokes_from_shapes`]) joined by pen-up moves
    /// in the order `moves` asks for.
    ///
    /// # Errors
    /// As [`Path::strokes_from_shapes`]; `drawing.clearance` if the clearance is not a
    /// finite number > 0.
    pub fn plan(shapes: &[Shape], origin: Point2, scale: f64, moves: &PenUpMoves) -> Result<Path> {
        let strokes = Path::strokes_from_shapes(shapes, origin, scale)?;
        Path::from_strokes(strokes, moves)
    }

    /// Joins placed strokes by pen-up moves, in the order `moves` asks for (see
    /// [`super::order`]). With [`PenStart::At`] a point other than the first stroke's start,
    /// the path begins with a pen-up move from there.
    ///
    /// # Errors
    /// `drawing.clearance` if the clearance is not a finite number > 0; `drawing` if there is
    /// no stroke.
    pub fn from_strokes(strokes: Vec<Vec<Segment>>, moves: &PenUpMoves) -> Result<Path> {
        positive("drawing.clearance".into(), moves.clearance, "the clearance")?;
        // Three pen-up segments join two strokes (and may lead to the first).
        let segment_count = strokes
            .iter()
            .map(|s| s.len().saturating_add(3))
            .fold(0usize, usize::saturating_add);
        if strokes.len() > MAX_STROKES || segment_count > MAX_SEGMENTS {
            return Err(Error::InvalidScenario {
                field: "drawing".into(),
                problem: format!(
                    "has {} strokes and {segment_count} segments with its pen-up moves, more than the limit of \
                     {MAX_STROKES} strokes or {MAX_SEGMENTS} segments",
                    strokes.len()
                ),
            });
        }
        if strokes.iter().all(Vec::is_empty) {
            return Err(Error::InvalidScenario {
                field: "drawing".into(),
                problem: "the drawing has no length".into(),
            });
        }
        let strokes: Vec<Vec<Segment>> = strokes.into_iter().filter(|s| !s.is_empty()).collect();
        let ends: Vec<[Point2; 2]> = strokes
            .iter()
            .map(|s| [s[0].start(), s[s.len() - 1].end()])
            .collect();
        let file_order: Vec<(usize, bool)> = (0..strokes.len()).map(|k| (k, false)).collect();
        let file_order_travel = order::pen_up_travel(&ends, &file_order, moves.start);
        let tour = match moves.order {
            Order::File => file_order,
            Order::Shortest => order::shortest(&ends, moves.start),
        };
        let mut segments = Vec::new();
        let mut pen: Option<Point2> = match moves.start {
            PenStart::FirstStroke | PenStart::Free => None,
            PenStart::At(p) => Some(p),
        };
        for &(k, reversed) in &tour {
            let stroke: Vec<Segment> = if reversed {
                strokes[k].iter().rev().map(Segment::reversed).collect()
            } else {
                strokes[k].clone()
            };
            let start = stroke[0].start();
            if let Some(at) = pen {
                if distance(at, start) > CONNECT_TOLERANCE {
                    segments.extend(pen_up_move(at, start, moves.clearance));
                }
            }
            pen = Some(stroke[stroke.len() - 1].end());
            segments.extend(stroke);
        }
        Ok(Path {
            segments,
            file_order_travel,
        })
    }

    /// Total length, m (pen-up moves included).
    pub fn length(&self) -> f64 {
        self.segments.iter().map(Segment::length).sum()
    }

    /// Length drawn with the pen down, m.
    pub fn drawn_length(&self) -> f64 {
        self.segments
            .iter()
            .filter(|s| s.pen_down())
            .map(Segment::length)
            .sum()
    }

    /// In-plane pen-up travel, m: the distances from the end of each stroke to the start of
    /// the next (and from the pen's start position to the first), lifts not counted.
    pub fn pen_up_travel(&self) -> f64 {
        self.segments
            .iter()
            .filter(|s| !s.pen_down())
            .map(|s| distance(s.start(), s.end()))
            .sum()
    }

    /// Whether the path ends where it starts.
    pub fn is_closed(&self) -> bool {
        let a = self.segments[0].start();
        let b = self.segments[self.segments.len() - 1].end();
        distance(a, b) <= CONNECT_TOLERANCE
    }

    /// The 1-based stroke of every segment; a pen-up move counts to the stroke it leads to.
    pub fn stroke_numbers(&self) -> Vec<usize> {
        let mut stroke = 1;
        let mut drawn = false;
        self.segments
            .iter()
            .map(|s| {
                if s.pen_down() {
                    drawn = true;
                } else if drawn {
                    stroke += 1;
                    drawn = false;
                }
                stroke
            })
            .collect()
    }

    /// The strokes as `(first, last)` segment indices, inclusive, in tracing order.
    pub fn stroke_ranges(&self) -> Vec<(usize, usize)> {
        let mut out: Vec<(usize, usize)> = Vec::new();
        let mut open = false;
        for (k, s) in self.segments.iter().enumerate() {
            match (s.pen_down(), open) {
                (true, true) => out.last_mut().expect("an open stroke").1 = k,
                (true, false) => {
                    out.push((k, k));
                    open = true;
                }
                (false, _) => open = false,
            }
        }
        out
    }

    /// Number of strokes.
    pub fn stroke_count(&self) -> usize {
        self.stroke_ranges().len()
    }

    /// Whether each stroke ends where it starts, in tracing order.
    pub fn closed_strokes(&self) -> Vec<bool> {
        self.stroke_ranges()
            .iter()
            .map(|&(a, b)| distance(self.segments[a].start(), self.segments[b].end()) <= CONNECT_TOLERANCE)
            .collect()
    }

    /// `count` points along the ideal path (for plots), wall coordinates, m; pen-up moves
    /// as their projection on the wall.
    pub fn polyline(&self, points_per_segment: usize) -> Vec<Point2> {
        let mut out = vec![self.segments[0].start()];
        for segment in &self.segments {
            out.extend(segment_points(segment, points_per_segment));
        }
        out
    }

    /// Points along every stroke (pen down), one polyline a stroke, in tracing order.
    pub fn stroke_polylines(&self, points_per_segment: usize) -> Vec<Vec<Point2>> {
        self.stroke_ranges()
            .iter()
            .map(|&(a, b)| {
                let mut out = vec![self.segments[a].start()];
                for segment in &self.segments[a..=b] {
                    out.extend(segment_points(segment, points_per_segment));
                }
                out
            })
            .collect()
    }

    /// The in-plane travel of every pen-up move, `[from, to]`, in tracing order.
    pub fn travel_moves(&self) -> Vec<[Point2; 2]> {
        self.segments
            .iter()
            .filter(|s| !s.pen_down() && distance(s.start(), s.end()) > 0.0)
            .map(|s| [s.start(), s.end()])
            .collect()
    }
}

fn segment_points(segment: &Segment, points_per_segment: usize) -> impl Iterator<Item = Point2> + '_ {
    let n = match segment {
        Segment::Line { .. } | Segment::PenUp { .. } => 1,
        Segment::Arc { .. } => points_per_segment.max(2),
    };
    (1..=n).map(move |k| segment.at(segment.length() * k as f64 / n as f64).position)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: Point2, b: Point2) -> bool {
        (a[0] - b[0]).hypot(a[1] - b[1]) < 1e-12
    }

    #[test]
    fn arch_is_traced_as_the_report_does() {
        let arch = Shape::Arch {
            center: [0.0, -0.05],
            radius: 0.05,
            height: Some(0.05),
        };
        let path = Path::from_shapes(&[arch], [0.0, 0.0], 1.0).unwrap();
        let ends: Vec<Point2> = path.segments.iter().map(Segment::end).collect();
        assert!(close(path.segments[0].start(), [0.0, 0.0]));
        assert!(close(ends[0], [-0.05, -0.05]));
        assert!(close(ends[1], [-0.05, -0.10]));
        assert!(close(ends[2], [0.05, -0.10]));
        assert!(close(ends[3], [0.05, -0.05]));
        assert!(close(ends[4], [0.0, 0.0]));
        assert!(path.is_closed());
        let quarter = 0.05 * FRAC_PI_2;
        assert!((path.length() - (2.0 * quarter + 0.2)).abs() < 1e-15);
        // The first arc starts moving left (towards -right), as the report's y = Cy + R cos(wt + pi/2).
        let start = path.segments[0].at(0.0);
        assert!(close(start.tangent, [-1.0, 0.0]));
        assert!(close(start.curvature, [0.0, -20.0]));
    }

    #[test]
    fn arc_tangent_is_the_derivative_of_position() {
        let arc = Segment::Arc {
            center: [0.1, 0.2],
            radius: 0.3,
            start_angle: 0.4,
            sweep: -2.0,
        };
        let h = 1e-6;
        let (a, b) = (arc.at(0.2 - h).position, arc.at(0.2 + h).position);
        let t = arc.at(0.2).tangent;
        assert!(((b[0] - a[0]) / (2.0 * h) - t[0]).abs() < 1e-8);
        assert!(((b[1] - a[1]) / (2.0 * h) - t[1]).abs() < 1e-8);
    }

    /// Two lines 0.1 m apart: two strokes joined by lift, travel and lower at the
    /// clearance; the pen-up travel is the 0.1 m gap (lifts not counted).
    #[test]
    fn disconnected_shapes_become_strokes_joined_by_a_pen_up_move() {
        let a = Shape::Line {
            from: [0.0, 0.0],
            to: [0.1, 0.0],
        };
        let b = Shape::Line {
            from: [0.2, 0.0],
            to: [0.3, 0.0],
        };
        let moves = PenUpMoves {
            clearance: 0.02,
            order: Order::File,
            start: PenStart::FirstStroke,
        };
        let path = Path::plan(&[a, b], [0.0, 0.0], 1.0, &moves).unwrap();
        assert_eq!(path.segments.len(), 5);
        assert_eq!(path.stroke_count(), 2);
        assert_eq!(path.stroke_numbers(), vec![1, 2, 2, 2, 2]);
        let pen: Vec<bool> = path.segments.iter().map(Segment::pen_down).collect();
        assert_eq!(pen, vec![true, false, false, false, true]);
        assert_eq!(
            path.segments[2],
            Segment::PenUp {
                start: [0.1, 0.0, 0.02],
                end: [0.2, 0.0, 0.02]
            }
        );
        let mid = path.segments[2].at(0.05);
        assert!((mid.height - 0.02).abs() < 1e-15 && close(mid.position, [0.15, 0.0]));
        let lift = path.segments[1].at(0.01);
        assert!((lift.height - 0.01).abs() < 1e-15 && (lift.height_tangent - 1.0).abs() < 1e-15);
        assert!((path.pen_up_travel() - 0.1).abs() < 1e-15);
        assert!((path.file_order_travel - 0.1).abs() < 1e-15);
        assert!((path.drawn_length() - 0.2).abs() < 1e-15);
        assert!((path.length() - 0.34).abs() < 1e-15);
        // Connected shapes stay one stroke, as before.
        let c = Shape::Line {
            from: [0.1, 0.0],
            to: [0.1, 0.1],
        };
        let path = Path::from_shapes(&[a_line(), c], [0.0, 0.0], 1.0).unwrap();
        assert_eq!(path.stroke_count(), 1);
        assert!(path.segments.iter().all(Segment::pen_down));
    }

    fn a_line() -> Shape {
        Shape::Line {
            from: [0.0, 0.0],
            to: [0.1, 0.0],
        }
    }

    /// The shortest order reverses the second line (its end is nearer).
    #[test]
    fn shortest_order_reverses_strokes() {
        let b = Shape::Line {
            from: [0.5, 0.0],
            to: [0.15, 0.0],
        };
        let file = PenUpMoves {
            order: Order::File,
            ..PenUpMoves::default()
        };
        let path = Path::plan(&[a_line(), b.clone()], [0.0, 0.0], 1.0, &file).unwrap();
        assert!((path.pen_up_travel() - 0.4).abs() < 1e-15);
        let path = Path::from_shapes(&[a_line(), b], [0.0, 0.0], 1.0).unwrap();
        assert!((path.pen_up_travel() - 0.05).abs() < 1e-15);
        assert!((path.file_order_travel - 0.4).abs() < 1e-15);
        assert!(close(path.segments.last().unwrap().end(), [0.5, 0.0]));
    }

    /// `svg` and `text` shapes read with their defaults (centre the origin, 0.1 mm chord
    /// tolerance).
    #[test]
    fn svg_and_text_shapes_parse_with_defaults() {
        #[derive(Deserialize)]
        struct File {
            shapes: Vec<Shape>,
        }
        let text = "[[shapes]]\nshape = \"svg\"\nfile = \"logo.svg\"\nwidth = 0.1\n\
                    [[shapes]]\nshape = \"text\"\ntext = \"HI\"\nheight = 0.04\n";
        let file: File = toml::from_str(text).unwrap();
        assert_eq!(
            file.shapes[0],
            Shape::Svg {
                file: "logo.svg".into(),
                width: Some(0.1),
                height: None,
                center: [0.0, 0.0],
                tolerance: 1e-4
            }
        );
        assert_eq!(
            file.shapes[1],
            Shape::Text {
                text: "HI".into(),
                height: 0.04,
                center: [0.0, 0.0],
                tolerance: 1e-4
            }
        );
        let both = Shape::Svg {
            file: "logo.svg".into(),
            width: Some(0.1),
            height: Some(0.1),
            center: [0.0, 0.0],
            tolerance: 1e-4,
        };
        let err = both.strokes("drawing[3]").unwrap_err().to_string();
        assert!(err.contains("drawing[3]") && err.contains("not both"), "{err}");
    }

    /// Polylines (as SVG and text readers give them) become line strokes; repeated points
    /// and empty polylines are dropped.
    #[test]
    fn polylines_become_line_strokes() {
        let strokes = polyline_strokes(&[vec![[0.0, 0.0], [0.0, 0.0], [1.0, 0.0]], vec![[2.0, 2.0]], vec![]]);
        assert_eq!(
            strokes,
            vec![vec![Segment::Line {
                start: [0.0, 0.0],
                end: [1.0, 0.0]
            }]]
        );
    }

    #[test]
    fn reversed_arc_retraces_the_same_points() {
        let arc = Segment::Arc {
            center: [0.1, 0.2],
            radius: 0.3,
            start_angle: 0.4,
            sweep: -2.0,
        };
        let back = arc.reversed();
        for k in 0..=10 {
            let s = arc.length() * k as f64 / 10.0;
            assert!(close(arc.at(s).position, back.at(arc.length() - s).position));
        }
    }

    #[test]
    fn polygon_and_rectangle_close() {
        let p = Shape::Polygon {
            center: [0.0, 0.0],
            radius: 0.1,
            sides: 5,
            start_deg: 90.0,
        };
        assert!(Path::from_shapes(&[p], [0.0, 0.0], 1.0).unwrap().is_closed());
        let r = Shape::Rectangle {
            corner: [0.0, 0.0],
            width: 0.1,
            height: 0.05,
        };
        let path = Path::from_shapes(&[r], [0.0, 0.0], 2.0).unwrap();
        assert!(path.is_closed());
        assert!((path.length() - 0.6).abs() < 1e-15);
    }
}
