//! Drawings: shapes placed on a wall, compiled into a path of line and arc segments in wall
//! coordinates `(right, up)`, metres, made of strokes joined by pen-up moves.
//!
//! A **stroke** is a connected run of segments traced with the pen on the wall. Consecutive
//! shapes whose ends meet (within [`CONNECT_TOLERANCE`]) form one stroke; where they do not
//! meet, and between the strokes of a shape that has several, the pen lifts along the wall
//! normal by a clearance, travels at that height in a straight line, and comes back down:
//! three [`Segment::PenUp`] segments, which leave the wall plane. [`super::order`] chooses the
//! order and direction of the strokes.
//!
//! Where things are:
//! - [`segment`]: [`Segment`] (line, arc, pen-up move) and [`PathPoint`].
//! - [`shape`]: [`Shape`], the scenario's `[[drawing.shapes]]`, and its strokes.
//! - [`path`]: [`Path`], the placed strokes joined by [`PenUpMoves`].
//! - [`order`]: stroke order (nearest neighbour, 2-opt, Or-opt).
//! - [`blend`]: corners of small turn rounded by tangent arcs, for motion through them.
//! - [`fill`]: hatching and spiral passes that fill a closed outline, kept half a pen
//!   width inside it (the `fill` shape, and an `svg` shape's `fill`).
//! - [`svg`] and [`text`]: strokes from an SVG file and from text in a single-stroke font.
//!   `svg_work.rs` bounds the work an SVG would make (nesting, arcs) before it is parsed.
//!
//! Points are [`crate::math::Point2`] (wall coordinates, m), re-exported here.

pub mod blend;
pub mod fill;
pub mod order;
pub mod path;
pub mod segment;
pub mod shape;
pub mod svg;
mod svg_work;
pub mod text;

pub use crate::math::{Point2, Point3};
pub use path::{Path, PenUpMoves, DEFAULT_CLEARANCE};
pub use segment::{PathPoint, Segment, CONNECT_TOLERANCE};
pub use shape::{polyline_strokes, Shape};

#[cfg(test)]
mod tests {
    use super::order::{Order, PenStart};
    use super::*;
    use serde::Deserialize;
    use std::f64::consts::FRAC_PI_2;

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
                tolerance: 1e-4,
                fill: None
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
            fill: None,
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
