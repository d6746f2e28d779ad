//! The pieces a path is made of: lines and arcs on the wall, and pen-up moves off it, each
//! traced at constant curvature.

use crate::math::{Point2, Point3};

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

/// How close (m) the end of one shape must be to the start of the next for both to be one
/// stroke.
pub const CONNECT_TOLERANCE: f64 = 1e-6;
