//! Corners rounded for motion through them: where two straight segments of a stroke meet at
//! a small turn (the chords of a flattened curve: SVG curves, text, polygons of many sides),
//! the vertex is replaced by the circular arc tangent to both, so the pen passes it without
//! stopping and without a jump in its velocity. Sharp corners stay sharp.
//!
//! This is a blend radius, as a UR controller's `movep` blends or an ABB zone rounds, sized
//! by a tolerance as grbl's and Klipper's junction deviation is: the arc of radius `R`
//! through a corner that turns the path by `phi` passes the vertex at a distance
//! `R (1 / cos(phi / 2) - 1)`, which is held at most `tolerance`. The arc is also held to
//! at most half of either line, so neighbouring blends never overlap. Unlike junction
//! deviation, which passes the vertex itself at the speed a virtual arc would allow, the arc
//! is the path: the velocity is continuous, and the centripetal acceleration the speed
//! profile keeps within the acceleration limit is the one the arm really makes.
//!
//! A corner turning more than `max_turn` (a letter's corner, a square's) is left as it is,
//! where the pen stops: the drawing keeps its sharp corners exactly.

use super::path::Path;
use super::segment::{Segment, CONNECT_TOLERANCE};
use crate::math::Point2;

/// How corners are blended (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CornerBlend {
    /// The largest distance of the blend arc from the vertex, m.
    pub tolerance: f64,
    /// The largest turn of the path at a blended corner, rad; sharper corners stop.
    pub max_turn: f64,
}

impl Default for CornerBlend {
    /// 0.1 mm from the vertex, corners up to 45 degrees.
    fn default() -> Self {
        CornerBlend {
            tolerance: 1e-4,
            max_turn: 45f64.to_radians(),
        }
    }
}

/// A turn (rad) at or below which segments meet tangentially: no corner to blend, and the
/// pen passes the junction without stopping ([`crate::task::timing::Timing::Blended`]). The
/// speed jump it makes, `speed * turn`, is below a micrometre a second at drawing speeds.
pub const TANGENT_TURN: f64 = 1e-6;

/// The turn of the path from direction `a` to direction `b` (unit vectors), signed:
/// positive counter-clockwise, in `[-pi, pi]`.
pub fn turn(a: Point2, b: Point2) -> f64 {
    let cross = a[0] * b[1] - a[1] * b[0];
    let dot = a[0] * b[0] + a[1] * b[1];
    cross.atan2(dot)
}

/// The blend at one corner: how far back along each line the arc starts, and the arc.
struct Corner {
    /// Distance from the vertex to where the arc meets each line, m.
    cut: f64,
    arc: Segment,
}

/// The blend of the corner where line `a` (ending at the vertex) meets line `b`, or `None`
/// when the corner is tangent, too sharp, or a line is degenerate.
fn corner(a: &Segment, b: &Segment, blend: &CornerBlend) -> Option<Corner> {
    let (
        Segment::Line {
            start: a0,
            end: vertex,
        },
        Segment::Line { start: b0, end: b1 },
    ) = (*a, *b)
    else {
        return None;
    };
    let (la, lb) = (a.length(), b.length());
    if la <= 0.0 || lb <= 0.0 || (vertex[0] - b0[0]).hypot(vertex[1] - b0[1]) > CONNECT_TOLERANCE {
        return None;
    }
    let ta = [(vertex[0] - a0[0]) / la, (vertex[1] - a0[1]) / la];
    let tb = [(b1[0] - b0[0]) / lb, (b1[1] - b0[1]) / lb];
    let phi = turn(ta, tb);
    if phi.abs() <= TANGENT_TURN || phi.abs() > blend.max_turn {
        return None;
    }
    let half = 0.5 * phi.abs();
    // The radius whose arc passes the vertex at the tolerance, then the cut it needs along
    // each line, held to half of either.
    let radius_at_tolerance = blend.tolerance / (1.0 / half.cos() - 1.0);
    let cut = (radius_at_tolerance * half.tan()).min(0.5 * la).min(0.5 * lb);
    let radius = cut / half.tan();
    if !(radius.is_finite() && radius > 0.0 && cut > 0.0) {
        return None;
    }
    // The centre lies a radius to the inside of the turn from where the arc leaves line a.
    let side = phi.signum();
    let from = [vertex[0] - ta[0] * cut, vertex[1] - ta[1] * cut];
    let inward = [-ta[1] * side, ta[0] * side];
    let center = [from[0] + inward[0] * radius, from[1] + inward[1] * radius];
    let start_angle = (from[1] - center[1]).atan2(from[0] - center[0]);
    Some(Corner {
        cut,
        arc: Segment::Arc {
            center,
            radius,
            start_angle,
            sweep: phi,
        },
    })
}

/// `path` with its corners blended: each blended vertex's lines shortened by the arc's cut
/// and the arc put between them. Pen-up moves, arcs and corners that are not blended are
/// kept as they are; a line the blends at its two ends use up whole is dropped.
pub fn blend_corners(path: &Path, blend: &CornerBlend) -> Path {
    let segments = &path.segments;
    let corners: Vec<Option<Corner>> = segments
        .windows(2)
        .map(|pair| corner(&pair[0], &pair[1], blend))
        .collect();
    let mut out = Vec::with_capacity(segments.len() + corners.iter().flatten().count());
    for (k, segment) in segments.iter().enumerate() {
        let before = if k > 0 { corners[k - 1].as_ref() } else { None };
        let after = corners.get(k).and_then(Option::as_ref);
        match *segment {
            Segment::Line { start, end } if before.is_some() || after.is_some() => {
                let length = segment.length();
                let (cut0, cut1) = (before.map_or(0.0, |c| c.cut), after.map_or(0.0, |c| c.cut));
                // The arcs' own end points, so the pieces meet exactly.
                let from = before.map_or(start, |c| c.arc.end());
                let to = after.map_or(end, |c| c.arc.start());
                if length - cut0 - cut1 > 1e-12 * length.max(1.0) {
                    out.push(Segment::Line { start: from, end: to });
                }
            }
            _ => out.push(*segment),
        }
        if let Some(c) = after {
            out.push(c.arc);
        }
    }
    Path {
        segments: out,
        file_order_travel: path.file_order_travel,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn polygon(sides: usize, radius: f64) -> Path {
        let vertex = |i: usize| {
            let a = std::f64::consts::TAU * i as f64 / sides as f64;
            [radius * a.cos(), radius * a.sin()]
        };
        Path {
            segments: (0..sides)
                .map(|i| Segment::Line {
                    start: vertex(i),
                    end: vertex(i + 1),
                })
                .collect(),
            file_order_travel: 0.0,
        }
    }

    /// Along a blended path every piece starts where the one before ends, in the direction it
    /// ended in: position and tangent are continuous (to rounding) except at corners left
    /// sharp.
    fn assert_tangent_continuous(path: &Path) {
        for pair in path.segments.windows(2) {
            let (a, b) = (pair[0].at(pair[0].length()), pair[1].at(0.0));
            let gap = (a.position[0] - b.position[0]).hypot(a.position[1] - b.position[1]);
            assert!(
                gap < 1e-12,
                "a gap of {gap} m between {:?} and {:?}",
                pair[0],
                pair[1]
            );
            let bend = turn(a.tangent, b.tangent).abs();
            assert!(
                bend < 1e-9,
                "a turn of {bend} rad between {:?} and {:?}",
                pair[0],
                pair[1]
            );
        }
    }

    /// A 64-gon's corners (5.6 degrees each) are all blended, tangent throughout; each arc
    /// passes its vertex within the tolerance (its midpoint's distance from the vertex,
    /// measured, not the formula), and the path is no longer than the polygon and no shorter
    /// than its inscribed circle. At 0.5 m radius the tolerance sizes the arcs and a line is
    /// left between them; at 5 cm each arc takes half of both its chords (the tolerance
    /// would allow more), leaving the first and last half-sides: the inscribed circle.
    #[test]
    fn a_64_gon_is_blended_at_every_corner_within_the_tolerance() {
        for (radius, segments) in [(0.5, 64 + 63), (0.05, 2 + 63)] {
            let polygon = polygon(64, radius);
            let blend = CornerBlend::default();
            let blended = blend_corners(&polygon, &blend);
            // The closing corner (last side to first) is not between consecutive segments.
            assert_eq!(blended.segments.len(), segments, "radius {radius}");
            assert_tangent_continuous(&blended);
            let vertices: Vec<Point2> = polygon.segments.iter().map(|s| s.end()).collect();
            let mut arcs = 0;
            for s in &blended.segments {
                if let Segment::Arc { .. } = s {
                    let vertex = vertices[arcs];
                    arcs += 1;
                    let middle = s.at(0.5 * s.length()).position;
                    let deviation = (middle[0] - vertex[0]).hypot(middle[1] - vertex[1]);
                    assert!(deviation <= blend.tolerance * (1.0 + 1e-9), "{deviation}");
                }
            }
            assert_eq!(arcs, 63);
            let (lp, lb) = (polygon.length(), blended.length());
            let inscribed = std::f64::consts::TAU * radius * (std::f64::consts::PI / 64.0).cos();
            assert!(lb < lp && lb > inscribed * (62.0 / 64.0), "{lb} {lp}");
        }
    }

    /// A square's corners turn 90 degrees, more than the 45 a blend takes: nothing changes.
    /// With `max_turn` above 90 degrees they are blended, each arc a quarter circle.
    #[test]
    fn a_square_keeps_its_corners_unless_told_otherwise() {
        let square = polygon(4, 0.05);
        assert_eq!(blend_corners(&square, &CornerBlend::default()), square);
        let wide = CornerBlend {
            max_turn: 100f64.to_radians(),
            ..CornerBlend::default()
        };
        let blended = blend_corners(&square, &wide);
        assert_eq!(blended.segments.len(), 4 + 3);
        assert_tangent_continuous(&blended);
        for s in &blended.segments {
            if let Segment::Arc { sweep, radius, .. } = *s {
                assert!((sweep - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
                // R (sqrt 2 - 1) = tolerance.
                assert!((radius - 1e-4 / (2f64.sqrt() - 1.0)).abs() < 1e-15, "{radius}");
            }
        }
    }

    /// Short chords give their arcs at most half their length: a 64-gon of 2 mm radius
    /// (chords of 0.2 mm) is blended into arcs that meet with no line left between them.
    #[test]
    fn blends_take_at_most_half_of_each_line() {
        let small = polygon(64, 0.002);
        let blended = blend_corners(&small, &CornerBlend::default());
        assert_tangent_continuous(&blended);
        let lines = blended
            .segments
            .iter()
            .filter(|s| matches!(s, Segment::Line { .. }))
            .count();
        // Only the first and last sides keep a half each.
        assert_eq!(lines, 2, "{:?}", blended.segments.len());
    }

    /// Clockwise and counter-clockwise turns blend to the inside of the turn.
    #[test]
    fn arcs_bend_the_way_the_path_turns() {
        for sign in [1.0, -1.0] {
            let path = Path {
                segments: vec![
                    Segment::Line {
                        start: [0.0, 0.0],
                        end: [1.0, 0.0],
                    },
                    Segment::Line {
                        start: [1.0, 0.0],
                        end: [2.0, sign * 0.2],
                    },
                ],
                file_order_travel: 0.0,
            };
            let blended = blend_corners(&path, &CornerBlend::default());
            assert_tangent_continuous(&blended);
            let Segment::Arc { center, sweep, .. } = blended.segments[1] else {
                panic!("{:?}", blended.segments)
            };
            assert_eq!(sweep.signum(), sign);
            assert_eq!(center[1].signum(), sign);
        }
    }
}
