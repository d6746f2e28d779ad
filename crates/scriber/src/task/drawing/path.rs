//! A placed drawing: its strokes in tracing order, joined by pen-up moves.

use super::order::{self, Order, PenStart};
use super::segment::{Segment, CONNECT_TOLERANCE};
use super::shape::{check_placed_size, positive, Shape};
use crate::error::{Error, Result};
use crate::limits::{self, MAX_COORDINATE_M, MAX_SCALE, MAX_SEGMENTS, MAX_SHAPES, MAX_STROKES, MIN_SCALE};
use crate::math::Point2;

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
    /// [`Error::InvalidScenario`] naming `shapes[i]` for a bad shape, or nothing (the whole drawing) for a
    /// drawing with no shape or no length.
    pub fn strokes_from_shapes(shapes: &[Shape], origin: Point2, scale: f64) -> Result<Vec<Vec<Segment>>> {
        let invalid = |field: &str, problem: String| Error::InvalidScenario {
            field: field.into(),
            problem,
        };
        limits::check_range(scale, MIN_SCALE, MAX_SCALE, "").map_err(|p| invalid("scale", p))?;
        for x in origin {
            limits::check_range(x, -MAX_COORDINATE_M, MAX_COORDINATE_M, " m")
                .map_err(|p| invalid("origin", format!("each coordinate {p}")))?;
        }
        if shapes.is_empty() || shapes.len() > MAX_SHAPES {
            return Err(invalid(
                "shapes",
                format!(
                    "expected from 1 to the limit of {MAX_SHAPES} shapes, got {}",
                    shapes.len()
                ),
            ));
        }
        let mut strokes: Vec<Vec<Segment>> = Vec::new();
        let mut segment_count = 0usize;
        for (i, shape) in shapes.iter().enumerate() {
            let field = format!("shapes[{i}]");
            for stroke in shape.strokes(&field)? {
                segment_count += stroke.len();
                if segment_count > MAX_SEGMENTS {
                    return Err(invalid(
                        "",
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
                field: String::new(),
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
    /// As [`Path::strokes_from_shapes`]; `clearance` if the clearance is not a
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
    /// `clearance` if the clearance is not a finite number > 0; the whole drawing if there is
    /// no stroke.
    pub fn from_strokes(strokes: Vec<Vec<Segment>>, moves: &PenUpMoves) -> Result<Path> {
        positive("clearance".into(), moves.clearance, "the clearance")?;
        // Three pen-up segments join two strokes (and may lead to the first).
        let segment_count = strokes
            .iter()
            .map(|s| s.len().saturating_add(3))
            .fold(0usize, usize::saturating_add);
        if strokes.len() > MAX_STROKES || segment_count > MAX_SEGMENTS {
            return Err(Error::InvalidScenario {
                field: String::new(),
                problem: format!(
                    "has {} strokes and {segment_count} segments with its pen-up moves, more than the limit of \
                     {MAX_STROKES} strokes or {MAX_SEGMENTS} segments",
                    strokes.len()
                ),
            });
        }
        if strokes.iter().all(Vec::is_empty) {
            return Err(Error::InvalidScenario {
                field: String::new(),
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
