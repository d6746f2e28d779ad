//! Fills: parallel passes (hatching) or concentric loops (a spiral) that cover the inside of
//! a closed outline, for shading with a pen or covering a panel with a polishing tool.
//!
//! ## What is filled
//!
//! A **region** is the inside of one or more closed rings (polygons) by the **even-odd
//! rule**: a point is inside when a ray from it crosses the rings an odd number of times, so
//! a ring inside another is a hole. A circle is filled exactly (its passes end on the true
//! circle, its loops are arcs).
//!
//! ## Inset
//!
//! The tool leaves a track `pen_width` wide, so its centre keeps at least `pen_width / 2`
//! (`r`) from every edge of the region: every point of every pass and link lies in the
//! **inset region** `{p inside : distance(p, every edge) >= r}`, and the ink stays inside the
//! outline. The inset is exact, for any polygon, convex or not, with holes: along a pass, the
//! points closer than `r` to an edge are those inside that edge's capsule (the segment
//! swept by a disk of radius `r`), whose intersection with a line is one interval in closed
//! form; a pass is what the rings' inside keeps of its line once every capsule's interval is
//! taken out. No offset polygon is built.
//!
//! ## Lines (hatching)
//!
//! Passes are straight, at `angle_deg` from `right` towards `up`, `spacing` apart, laid out
//! across the inset region's extent perpendicular to them (found by bisection to round-off):
//! `n = floor(E / spacing) + 1` passes for an extent `E`, centred, so that the first and last
//! are `(E - (n - 1) spacing) / 2` (less than `spacing / 2`) inside the inset region's edges
//! and every point of the inset region is within `spacing / 2` of a pass's line. A line
//! that crosses the region several times gives several passes. A part of the region
//! thinner than `spacing` across the passes may fall between two lines and get no pass.
//!
//! **Joined into strokes** (boustrophedon): from the lowest pass (across the passes) the
//! stroke goes along the pass, then links to a pass of the next line: to the end on its own
//! side, along the inset outline (the band's line along an edge, the arc of radius `r`
//! about a reflex vertex, through the corner where two of them meet), or straight when the
//! outline between them is not two such pieces; failing that, to the far end of a pass of
//! the next line (a diagonal across the band between the two lines, which holds no other
//! pass). A link is drawn only when every point of it keeps `r` from every edge; where none
//! does, the stroke ends and the next starts at the lowest pass left. A convex region is one
//! stroke; a U is two (the bottom is swept with one arm); a square with a square hole, two.
//!
//! **Coverage.** Every point of the inset region is within `spacing / 2` of a pass's line.
//! Each side gets a link every other band, so a corner of the inset outline on a side
//! without a link is farther from the drawn passes: up to `spacing / (sin a + sin b)`, with
//! `a` and `b` the angles of the corner's edges to the passes (0.73 spacing for a right
//! angle at 30 degrees to the passes, `spacing / 2` for a rectangle along them).

//! ## Spiral
//!
//! Concentric loops: the inset region's outlines at depths `r, r + spacing, r + 2 spacing,
//! ...` from the outline, and a last loop at depth `max(r, D - spacing / 2)` where `D` is the
//! deepest point's depth (the inradius), so the centre is within `spacing / 2` of it; each
//! loop is traced from the point nearest the previous loop's end and joined to the next by a
//! straight link (inside, since the region is convex). One stroke. A circle's loops are
//! arcs. Along the edges every point is within `spacing / 2` of a loop; at a corner of
//! interior angle `t` the loops' corners are `spacing / sin(t/2)` apart on its bisector, so
//! up to `spacing / (2 sin(t/2))` there (`spacing / sqrt(2)` for a rectangle). Spirals need a **convex
//! outline without holes** (a rectangle, regular polygon, circle, arch, or a convex closed
//! polyline or SVG path); another outline is refused with a message saying so (an inset of
//! a non-convex outline splits into pieces that one spiral cannot join).
//!
//! ## Bounds
//!
//! At most [`MAX_FILL_PASSES`] lines or loops, and at most [`MAX_FILL_WORK`] edge-line
//! tests (each edge is tested against the lines its capsule spans), both counted before any
//! pass is made; too fine a spacing is refused naming `spacing`.

use super::segment::Segment;
use crate::limits::{show, MAX_FILL_PASSES, MAX_FILL_WORK, MAX_SEGMENTS};
use crate::math::Point2;

/// What fills a region.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FillOptions {
    /// Distance between neighbouring passes (or loops), m.
    pub spacing: f64,
    /// Direction of the passes, degrees from `right` towards `up` (lines only).
    pub angle_deg: f64,
    /// Width of the tool's track, m: passes keep half of it from the outline.
    pub pen_width: f64,
    /// Lines or a spiral.
    pub pattern: Pattern,
}

/// Default pen width, m (a fine plotter pen).
pub const DEFAULT_PEN_WIDTH: f64 = 5e-4;

impl Default for FillOptions {
    /// Lines along `right`, a 0.5 mm pen, passes a pen width apart (a solid fill).
    fn default() -> Self {
        FillOptions {
            spacing: DEFAULT_PEN_WIDTH,
            angle_deg: 0.0,
            pen_width: DEFAULT_PEN_WIDTH,
            pattern: Pattern::Lines,
        }
    }
}

/// The fill pattern (`pattern = "lines"` or `"spiral"` in a scenario).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Pattern {
    /// Parallel passes joined boustrophedon.
    #[default]
    Lines,
    /// Concentric loops joined into one stroke.
    Spiral,
}

/// Why a fill cannot be made: the key at fault (`spacing`, `pen_width`, `pattern`) and the
/// problem.
#[derive(Debug, Clone, PartialEq)]
pub struct FillError {
    /// The key of the fill's options that is at fault.
    pub key: &'static str,
    /// What is wrong.
    pub problem: String,
}

type FillResult<T> = std::result::Result<T, FillError>;

fn fail<T>(key: &'static str, problem: String) -> FillResult<T> {
    Err(FillError { key, problem })
}

/// Checks the options' numbers: spacing and pen width finite and > 0, the angle finite.
pub fn check_options(options: &FillOptions) -> FillResult<()> {
    for (key, value) in [("pen_width", options.pen_width), ("spacing", options.spacing)] {
        if !(value.is_finite() && value > 0.0) {
            return fail(
                key,
                format!("must be a finite length > 0 in m, got {}", show(value)),
            );
        }
    }
    let high = crate::limits::MAX_ANGLE_DEG;
    if !(options.angle_deg.is_finite() && options.angle_deg.abs() <= high) {
        return fail(
            "angle_deg",
            format!(
                "must be a finite angle from -{} to {} degrees, got {}",
                show(high),
                show(high),
                show(options.angle_deg)
            ),
        );
    }
    Ok(())
}

fn no_room<T>(r: f64) -> FillResult<T> {
    fail(
        "pen_width",
        format!(
            "no point of the outline is {} m (half the pen width) from its edges: the pen does not fit inside",
            show(r)
        ),
    )
}

/// The strokes that fill the even-odd region of `rings` (each a closed polygon; a repeated
/// last point is ignored), in the options' pattern.
///
/// # Errors
/// A [`FillError`] for bad options, a spacing that would make too many passes, a region the
/// pen does not fit in, or a spiral of an outline that is not one convex ring.
pub fn fill_polygon(rings: &[Vec<Point2>], options: &FillOptions) -> FillResult<Vec<Vec<Segment>>> {
    check_options(options)?;
    let rings: Vec<Vec<Point2>> = rings
        .iter()
        .map(|r| open_ring(r))
        .filter(|r| r.len() >= 3)
        .collect();
    if rings.is_empty() {
        return no_room(options.pen_width / 2.0);
    }
    match options.pattern {
        Pattern::Lines => {
            let region = PolygonRegion::new(&rings, options)?;
            hatch(&region, options)
        }
        Pattern::Spiral => {
            if rings.len() != 1 {
                return fail(
                    "pattern",
                    format!(
                        "a spiral needs one convex outline without holes, this region has {} outlines: use \
                         pattern = \"lines\"",
                        rings.len()
                    ),
                );
            }
            spiral_polygon(&rings[0], options)
        }
    }
}

/// The strokes that fill the circle of `radius` about `center`; a spiral starts at
/// `start_angle` (rad) and turns clockwise when `clockwise`.
///
/// # Errors
/// As [`fill_polygon`].
pub fn fill_circle(
    center: Point2,
    radius: f64,
    start_angle: f64,
    clockwise: bool,
    options: &FillOptions,
) -> FillResult<Vec<Vec<Segment>>> {
    check_options(options)?;
    let r = options.pen_width / 2.0;
    if radius <= r {
        return no_room(r);
    }
    match options.pattern {
        Pattern::Lines => {
            let region = CircleRegion {
                center,
                radius: radius - r,
                angle: options.angle_deg.to_radians(),
            };
            hatch(&region, options)
        }
        Pattern::Spiral => {
            let levels = depth_levels(r, radius, options.spacing)?;
            let sign = if clockwise { -1.0 } else { 1.0 };
            let at = |rho: f64| {
                [
                    center[0] + rho * start_angle.cos(),
                    center[1] + rho * start_angle.sin(),
                ]
            };
            let mut stroke = Vec::new();
            for (k, depth) in levels.iter().enumerate() {
                let rho = radius - depth;
                if k > 0 {
                    let previous = radius - levels[k - 1];
                    stroke.push(Segment::Line {
                        start: at(previous),
                        end: at(rho),
                    });
                }
                stroke.push(Segment::Arc {
                    center,
                    radius: rho,
                    start_angle,
                    sweep: sign * std::f64::consts::TAU,
                });
            }
            Ok(vec![stroke])
        }
    }
}

/// A ring without a repeated closing point.
fn open_ring(ring: &[Point2]) -> Vec<Point2> {
    let mut out: Vec<Point2> = Vec::with_capacity(ring.len());
    for &p in ring {
        if out.last() != Some(&p) {
            out.push(p);
        }
    }
    while out.len() > 1 && out.first() == out.last() {
        out.pop();
    }
    out
}

/// The depths of a spiral's loops below the outline: `r, r + s, ...` below the last, which is
/// at `max(r, deepest - s / 2)`.
fn depth_levels(r: f64, deepest: f64, spacing: f64) -> FillResult<Vec<f64>> {
    let last = r.max(deepest - spacing / 2.0);
    let count = ((last - r) / spacing).ceil();
    if count + 1.0 > MAX_FILL_PASSES as f64 {
        return too_many(count + 1.0, spacing, "loops");
    }
    let mut levels: Vec<f64> = (0..count as usize)
        .map(|k| r + k as f64 * spacing)
        .filter(|d| *d < last - 1e-9 * spacing)
        .collect();
    levels.push(last);
    Ok(levels)
}

fn too_many<T>(count: f64, spacing: f64, what: &str) -> FillResult<T> {
    fail(
        "spacing",
        format!(
            "a spacing of {} m would make {count:.3e} {what}, more than the limit of {MAX_FILL_PASSES}: raise \
             `spacing`",
            show(spacing)
        ),
    )
}

// ---------------------------------------------------------------------------------------
// Lines.

/// Which piece of the inset outline an end of a pass lies on: the band along an edge (the
/// edge's line moved `r` inwards) or the circle of radius `r` about one of its ends.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Piece {
    Band(u32),
    /// Edge index and which end (0 the start, 1 the end).
    Disk(u32, u8),
}

/// A pass on a line: `along` from `from` to `to`, and the pieces of the inset outline its
/// ends lie on (when known).
#[derive(Debug, Clone, Copy)]
struct Pass {
    from: f64,
    to: f64,
    start: Option<Piece>,
    end: Option<Piece>,
}

/// A region as the hatching sees it, in the passes' frame: `(along, across)`, the passes
/// along `along` at constant `across`.
trait Region {
    /// The lowest and highest `across` of the inset region, if it has a point.
    fn extent(&self) -> Option<(f64, f64)>;
    /// The inset region's passes on the line `across = y`, sorted.
    fn intervals(&self, y: f64) -> Vec<Pass>;
    /// The link from `a` (an end of a pass, on piece `pa`) to `b` (on the next line), in
    /// wall coordinates: along the inset outline when both lie on it and it joins them
    /// between the two lines, else the straight line; `None` when neither stays inside.
    fn link(&self, a: Point2, pa: Option<Piece>, b: Point2, pb: Option<Piece>) -> Option<Vec<Segment>>;
    /// The wall point of a point of the passes' frame.
    fn to_wall(&self, p: Point2) -> Point2;
}

fn rotate(p: Point2, angle: f64) -> Point2 {
    let (s, c) = angle.sin_cos();
    [c * p[0] - s * p[1], s * p[0] + c * p[1]]
}

/// Passes laid out across the region and joined into strokes (see the module docs).
fn hatch(region: &dyn Region, options: &FillOptions) -> FillResult<Vec<Vec<Segment>>> {
    let spacing = options.spacing;
    let Some((low, high)) = region.extent() else {
        return no_room(options.pen_width / 2.0);
    };
    let extent = high - low;
    let margin = 1e-9 * extent.max(spacing);
    let count = ((extent - 2.0 * margin).max(0.0) / spacing).floor() + 1.0;
    if count > MAX_FILL_PASSES as f64 {
        return too_many(count, spacing, "passes");
    }
    let count = count as usize;
    let first = low + (extent - (count - 1) as f64 * spacing) / 2.0;
    let lines: Vec<f64> = (0..count).map(|k| first + k as f64 * spacing).collect();
    let mut passes: Vec<Vec<Pass>> = Vec::with_capacity(count);
    let mut total = 0usize;
    for &y in &lines {
        let intervals = region.intervals(y);
        total += intervals.len();
        if total > MAX_SEGMENTS {
            return fail(
                "spacing",
                format!(
                    "a spacing of {} m would make more than the limit of {MAX_SEGMENTS} passes: raise `spacing`",
                    show(spacing)
                ),
            );
        }
        passes.push(intervals);
    }
    let mut used: Vec<Vec<bool>> = passes.iter().map(|p| vec![false; p.len()]).collect();
    let mut strokes = Vec::new();
    let wall = |x: f64, k: usize| region.to_wall([x, lines[k]]);
    while let Some(start) = (0..count).find(|&k| used[k].iter().any(|u| !u)) {
        let mut k = start;
        let mut j = used[k].iter().position(|u| !u).expect("an unused pass");
        // `right`: the pass goes towards +along.
        let mut right = true;
        let mut stroke = Vec::new();
        loop {
            used[k][j] = true;
            let pass = passes[k][j];
            let (from, to, end_piece) = if right {
                (pass.from, pass.to, pass.end)
            } else {
                (pass.to, pass.from, pass.start)
            };
            stroke.push(Segment::Line {
                start: wall(from, k),
                end: wall(to, k),
            });
            if k + 1 == count {
                break;
            }
            let end = [to, lines[k]];
            // Candidates on the next line: the end on this pass's side first (nearest
            // first), then the far ends.
            let mut choices: Vec<(bool, f64, usize)> = Vec::new();
            for (i, next) in passes[k + 1].iter().enumerate() {
                if !used[k + 1][i] {
                    let own = if right { next.to } else { next.from };
                    let far = if right { next.from } else { next.to };
                    choices.push((true, (own - to).abs(), i));
                    choices.push((false, (far - to).abs(), i));
                }
            }
            choices.sort_by(|a, b| b.0.cmp(&a.0).then(a.1.total_cmp(&b.1)));
            let mut chosen = None;
            for (same, _, i) in choices {
                let next = passes[k + 1][i];
                // Same side: the next pass runs back; the far end: it runs the same way.
                let next_right = if same { !right } else { right };
                let (x, piece) = if next_right {
                    (next.from, next.start)
                } else {
                    (next.to, next.end)
                };
                if let Some(link) = region.link(end, end_piece, [x, lines[k + 1]], piece) {
                    chosen = Some((i, next_right, link));
                    break;
                }
            }
            let Some((i, next_right, link)) = chosen else {
                break;
            };
            stroke.extend(link);
            k += 1;
            j = i;
            right = next_right;
        }
        strokes.push(
            stroke
                .into_iter()
                .filter(|s| s.length() > 0.0)
                .collect::<Vec<_>>(),
        );
    }
    strokes.retain(|s| !s.is_empty());
    if strokes.is_empty() {
        return no_room(options.pen_width / 2.0);
    }
    Ok(strokes)
}

/// The short arc about `center` (passes' frame) from `a` to `b`, both at `radius` from it,
/// in wall coordinates (the frame turned by `angle`, then moved by `origin`).
fn arc_between(center: Point2, radius: f64, a: Point2, b: Point2, angle: f64, origin: Point2) -> Segment {
    let start = (a[1] - center[1]).atan2(a[0] - center[0]);
    let stop = (b[1] - center[1]).atan2(b[0] - center[0]);
    let mut sweep = stop - start;
    while sweep > std::f64::consts::PI {
        sweep -= std::f64::consts::TAU;
    }
    while sweep < -std::f64::consts::PI {
        sweep += std::f64::consts::TAU;
    }
    let c = rotate(center, angle);
    Segment::Arc {
        center: [origin[0] + c[0], origin[1] + c[1]],
        radius,
        start_angle: start + angle,
        sweep,
    }
}

/// A disk, in the passes' frame centred at the origin.
struct CircleRegion {
    center: Point2,
    /// The inset radius.
    radius: f64,
    angle: f64,
}

impl Region for CircleRegion {
    fn extent(&self) -> Option<(f64, f64)> {
        Some((-self.radius, self.radius))
    }
    fn intervals(&self, y: f64) -> Vec<Pass> {
        let half = (self.radius * self.radius - y * y).max(0.0).sqrt();
        if half > 0.0 {
            vec![Pass {
                from: -half,
                to: half,
                start: None,
                end: None,
            }]
        } else {
            Vec::new()
        }
    }
    fn link(&self, a: Point2, _: Option<Piece>, b: Point2, _: Option<Piece>) -> Option<Vec<Segment>> {
        // Along the inset circle when both ends are on one side, else straight (a disk is
        // convex).
        if a[0] * b[0] > 0.0 {
            Some(vec![arc_between(
                [0.0, 0.0],
                self.radius,
                a,
                b,
                self.angle,
                self.center,
            )])
        } else {
            Some(vec![Segment::Line {
                start: self.to_wall(a),
                end: self.to_wall(b),
            }])
        }
    }
    fn to_wall(&self, p: Point2) -> Point2 {
        let q = rotate(p, self.angle);
        [self.center[0] + q[0], self.center[1] + q[1]]
    }
}

/// An even-odd polygon region in the passes' frame, its edges bucketed by `across` so that a
/// line tests only the edges whose capsules reach it.
struct PolygonRegion {
    edges: Vec<[Point2; 2]>,
    /// Each edge's unit normal pointing into the region (the side of its band's line).
    normals: Vec<Point2>,
    /// Half the pen width.
    r: f64,
    angle: f64,
    /// `across` of bucket 0's lower edge, and the buckets' height.
    base: f64,
    step: f64,
    /// The edges whose `across` span, widened by `r`, meets each bucket.
    buckets: Vec<Vec<u32>>,
    low: f64,
    high: f64,
}

impl PolygonRegion {
    fn new(rings: &[Vec<Point2>], options: &FillOptions) -> FillResult<PolygonRegion> {
        let angle = options.angle_deg.to_radians();
        let r = options.pen_width / 2.0;
        let step = options.spacing;
        let mut edges = Vec::new();
        for ring in rings {
            for (k, &a) in ring.iter().enumerate() {
                let b = ring[(k + 1) % ring.len()];
                let (a, b) = (rotate(a, -angle), rotate(b, -angle));
                if a != b {
                    edges.push([a, b]);
                }
            }
        }
        let (low, high) = edges
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), [a, b]| {
                (lo.min(a[1]).min(b[1]), hi.max(a[1]).max(b[1]))
            });
        if high - low <= 2.0 * r || (high - low).is_nan() {
            return no_room(r);
        }
        let base = low - r;
        let bucket_count = ((high - low + 2.0 * r) / step).floor() + 1.0;
        if bucket_count > MAX_FILL_PASSES as f64 + 2.0 {
            return too_many(bucket_count, step, "passes");
        }
        let bucket = |y: f64| (((y - base) / step).floor().max(0.0) as usize).min(bucket_count as usize - 1);
        let work: f64 = edges
            .iter()
            .map(|[a, b]| ((a[1] - b[1]).abs() + 2.0 * r) / step + 2.0)
            .sum();
        if work > MAX_FILL_WORK as f64 {
            return fail(
                "spacing",
                format!(
                    "a spacing of {} m across an outline of {} edges would take about {work:.3e} edge tests, \
                     more than the limit of {MAX_FILL_WORK}: raise `spacing` (or the SVG's `tolerance`)",
                    show(step),
                    edges.len()
                ),
            );
        }
        let mut buckets = vec![Vec::new(); bucket_count as usize];
        for (i, [a, b]) in edges.iter().enumerate() {
            let (y0, y1) = (a[1].min(b[1]) - r, a[1].max(b[1]) + r);
            for list in &mut buckets[bucket(y0)..=bucket(y1)] {
                list.push(i as u32);
            }
        }
        let mut region = PolygonRegion {
            normals: Vec::new(),
            edges,
            r,
            angle,
            base,
            step,
            buckets,
            low,
            high,
        };
        // The inward normal: the side of the edge's midpoint, just off it, that is inside.
        let size = (high - low).max(1e-300);
        region.normals = region
            .edges
            .iter()
            .map(|&[a, b]| {
                let length = (b[0] - a[0]).hypot(b[1] - a[1]);
                let n = [-(b[1] - a[1]) / length, (b[0] - a[0]) / length];
                let mid = [(a[0] + b[0]) / 2.0, (a[1] + b[1]) / 2.0];
                let h = 1e-7 * size.min(length);
                if region.inside([mid[0] + h * n[0], mid[1] + h * n[1]]) {
                    n
                } else {
                    [-n[0], -n[1]]
                }
            })
            .collect();
        let (low, high) = region.find_extent().ok_or(()).or_else(|()| no_room(r))?;
        region.low = low;
        region.high = high;
        Ok(region)
    }

    /// Even-odd inside test (a ray towards +along), over the edges near `p`'s line.
    fn inside(&self, p: Point2) -> bool {
        self.candidates(p[1])
            .iter()
            .map(|&i| self.edges[i as usize])
            .filter(|[a, b]| (a[1] <= p[1]) != (b[1] <= p[1]))
            .filter(|[a, b]| a[0] + (p[1] - a[1]) * (b[0] - a[0]) / (b[1] - a[1]) > p[0])
            .count()
            % 2
            == 1
    }

    fn candidates(&self, y: f64) -> &[u32] {
        let k = ((y - self.base) / self.step).floor();
        if k < 0.0 || k >= self.buckets.len() as f64 {
            return &[];
        }
        &self.buckets[k as usize]
    }

    /// The inset region's lowest and highest `across`: probes half a spacing apart find
    /// the first and last lines with a pass, bisection the edges between them and their
    /// empty neighbours.
    fn find_extent(&self) -> Option<(f64, f64)> {
        let (lo, hi) = (self.low + self.r, self.high - self.r);
        let h = self.step / 2.0;
        let probes = ((hi - lo) / h).ceil().max(1.0) as usize;
        let at = |j: usize| (lo + j as f64 * h).min(hi);
        let full = |y: f64| !self.intervals(y).is_empty();
        let first = (0..=probes).find(|&j| full(at(j)))?;
        let last = (first..=probes).rev().find(|&j| full(at(j))).unwrap_or(first);
        let bisect = |mut empty: f64, mut inside: f64| {
            for _ in 0..100 {
                let mid = 0.5 * (empty + inside);
                if mid == empty || mid == inside {
                    break;
                }
                if full(mid) {
                    inside = mid;
                } else {
                    empty = mid;
                }
            }
            inside
        };
        let below = if first == 0 { lo - h } else { at(first - 1) };
        let above = if last == probes { hi + h } else { at(last + 1) };
        Some((bisect(below, at(first)), bisect(above, at(last))))
    }

    /// Whether the straight segment `ab` keeps `r` from every edge (to round-off).
    fn segment_inside(&self, a: Point2, b: Point2) -> bool {
        let limit = self.r * (1.0 - 1e-9);
        let (y0, y1) = (a[1].min(b[1]), a[1].max(b[1]));
        let mut seen: Vec<u32> = Vec::new();
        let mut y = y0;
        loop {
            seen.extend_from_slice(self.candidates(y));
            if y >= y1 {
                break;
            }
            y = (y + self.step).min(y1);
        }
        seen.sort_unstable();
        seen.dedup();
        seen.iter().all(|&i| {
            let [p, q] = self.edges[i as usize];
            segment_distance(a, b, p, q) >= limit
        })
    }

    /// Whether the point keeps `r` from every edge (to round-off).
    fn point_inside(&self, p: Point2) -> bool {
        let limit = self.r * (1.0 - 1e-9);
        self.candidates(p[1]).iter().all(|&i| {
            let [a, b] = self.edges[i as usize];
            point_segment_squared(p, a, b).sqrt() >= limit
        })
    }

    /// The band's line of edge `e`: a point on it and its direction.
    fn band_line(&self, e: u32) -> (Point2, Point2) {
        let [a, b] = self.edges[e as usize];
        let n = self.normals[e as usize];
        (
            [a[0] + self.r * n[0], a[1] + self.r * n[1]],
            [b[0] - a[0], b[1] - a[1]],
        )
    }

    fn disk_center(&self, e: u32, end: u8) -> Point2 {
        self.edges[e as usize][usize::from(end)]
    }

    /// Where two pieces of the inset outline meet: two bands' lines cross; a band and a
    /// disk at an end of the band's edge touch at that end moved `r` along the normal.
    /// `None` otherwise.
    fn junction(&self, pa: Piece, pb: Piece) -> Option<Point2> {
        match (pa, pb) {
            (Piece::Band(e), Piece::Band(f)) => {
                let ((p, u), (q, v)) = (self.band_line(e), self.band_line(f));
                let det = u[0] * v[1] - u[1] * v[0];
                if det.abs() < 1e-12 * u[0].hypot(u[1]) * v[0].hypot(v[1]) {
                    return None;
                }
                let t = ((q[0] - p[0]) * v[1] - (q[1] - p[1]) * v[0]) / det;
                Some([p[0] + t * u[0], p[1] + t * u[1]])
            }
            (Piece::Band(e), Piece::Disk(f, end)) | (Piece::Disk(f, end), Piece::Band(e)) => {
                let c = self.disk_center(f, end);
                let n = self.normals[e as usize];
                self.edges[e as usize]
                    .into_iter()
                    .find(|&v| v == c)
                    .map(|v| [v[0] + self.r * n[0], v[1] + self.r * n[1]])
            }
            _ => None,
        }
    }

    /// The piece's path from `a` to `b` (both on it), if it keeps inside.
    fn along(&self, piece: Piece, a: Point2, b: Point2) -> Option<Segment> {
        match piece {
            Piece::Band(_) => self.segment_inside(a, b).then(|| Segment::Line {
                start: self.to_wall(a),
                end: self.to_wall(b),
            }),
            Piece::Disk(e, end) => {
                let c = self.disk_center(e, end);
                let arc = arc_between(c, self.r, a, b, self.angle, [0.0, 0.0]);
                let inside = (1..8).all(|k| {
                    let p = arc.at(arc.length() * k as f64 / 8.0).position;
                    self.point_inside(rotate(p, -self.angle))
                });
                inside.then_some(arc)
            }
        }
    }
}

/// The `x` interval where `alpha x + beta` lies in `[lo, hi]` (all of it or none when
/// `alpha` is 0).
fn linear_interval(alpha: f64, beta: f64, lo: f64, hi: f64) -> Option<(f64, f64)> {
    if alpha.abs() < 1e-300 {
        return (lo..=hi)
            .contains(&beta)
            .then_some((f64::NEG_INFINITY, f64::INFINITY));
    }
    let (x0, x1) = ((lo - beta) / alpha, (hi - beta) / alpha);
    Some((x0.min(x1), x0.max(x1)))
}

/// The interval of `x` where `(x, y)` is closer than `r` to segment `ab`: the line `y`
/// through the segment's capsule (the hull of the two end disks and the band along it,
/// convex, so one interval), with the piece each end lies on (0: the disk about `a`, 1:
/// about `b`, 2: the band).
fn capsule_interval(a: Point2, b: Point2, r: f64, y: f64) -> Option<(f64, f64, u8, u8)> {
    let mut out: Option<(f64, f64, u8, u8)> = None;
    let mut add = |(lo, hi): (f64, f64), piece: u8| {
        out = Some(match out {
            None => (lo, hi, piece, piece),
            Some((l, h, pl, ph)) => {
                let (l, pl) = if lo < l { (lo, piece) } else { (l, pl) };
                let (h, ph) = if hi > h { (hi, piece) } else { (h, ph) };
                (l, h, pl, ph)
            }
        });
    };
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let length = dx.hypot(dy);
    let (ux, uy) = (dx / length, dy / length);
    // Along: (x - ax) ux + (y - ay) uy in [0, L]; across: (x - ax)(-uy) + (y - ay) ux in [-r, r].
    let along = linear_interval(ux, -a[0] * ux + (y - a[1]) * uy, 0.0, length);
    let across = linear_interval(-uy, a[0] * uy + (y - a[1]) * ux, -r, r);
    if let (Some(p), Some(q)) = (along, across) {
        let (lo, hi) = (p.0.max(q.0), p.1.min(q.1));
        if lo <= hi {
            add((lo, hi), 2);
        }
    }
    for (k, p) in [a, b].into_iter().enumerate() {
        let dy = y - p[1];
        if dy.abs() < r {
            let half = (r * r - dy * dy).sqrt();
            add((p[0] - half, p[0] + half), k as u8);
        }
    }
    out
}

/// Squared distance from `p` to segment `ab`.
fn point_segment_squared(p: Point2, a: Point2, b: Point2) -> f64 {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let l2 = dx * dx + dy * dy;
    let t = if l2 > 0.0 {
        (((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let (ex, ey) = (a[0] + t * dx - p[0], a[1] + t * dy - p[1]);
    ex * ex + ey * ey
}

fn cross(o: Point2, a: Point2, b: Point2) -> f64 {
    (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
}

/// Distance between segments `pq` and `ab`.
fn segment_distance(p: Point2, q: Point2, a: Point2, b: Point2) -> f64 {
    let (d1, d2) = (cross(p, q, a), cross(p, q, b));
    let (d3, d4) = (cross(a, b, p), cross(a, b, q));
    if d1 * d2 < 0.0 && d3 * d4 < 0.0 {
        return 0.0; // they cross
    }
    point_segment_squared(p, a, b)
        .min(point_segment_squared(q, a, b))
        .min(point_segment_squared(a, p, q))
        .min(point_segment_squared(b, p, q))
        .sqrt()
}

impl Region for PolygonRegion {
    fn extent(&self) -> Option<(f64, f64)> {
        Some((self.low, self.high))
    }

    fn intervals(&self, y: f64) -> Vec<Pass> {
        let candidates = self.candidates(y);
        let mut crossings: Vec<f64> = candidates
            .iter()
            .map(|&i| self.edges[i as usize])
            .filter(|[a, b]| (a[1] <= y) != (b[1] <= y))
            .map(|[a, b]| a[0] + (y - a[1]) * (b[0] - a[0]) / (b[1] - a[1]))
            .collect();
        crossings.sort_by(f64::total_cmp);
        let mut blocked: Vec<(f64, f64, Piece, Piece)> = candidates
            .iter()
            .filter_map(|&i| {
                let [a, b] = self.edges[i as usize];
                capsule_interval(a, b, self.r, y).map(|(lo, hi, plo, phi)| {
                    let piece = |p: u8| if p == 2 { Piece::Band(i) } else { Piece::Disk(i, p) };
                    (lo, hi, piece(plo), piece(phi))
                })
            })
            .collect();
        blocked.sort_by(|p, q| p.0.total_cmp(&q.0));
        let mut out = Vec::new();
        for pair in crossings.chunks_exact(2) {
            // What [pair[0], pair[1]] keeps once the blocked intervals are taken out.
            let (mut from, to) = (pair[0], pair[1]);
            let mut start = None;
            for &(lo, hi, plo, phi) in &blocked {
                if hi <= from {
                    continue;
                }
                if lo >= to {
                    break;
                }
                if lo > from {
                    out.push(Pass {
                        from,
                        to: lo,
                        start,
                        end: Some(plo),
                    });
                }
                from = hi;
                start = Some(phi);
                if from >= to {
                    break;
                }
            }
            if from < to {
                out.push(Pass {
                    from,
                    to,
                    start,
                    end: None,
                });
            }
        }
        out
    }

    fn link(&self, a: Point2, pa: Option<Piece>, b: Point2, pb: Option<Piece>) -> Option<Vec<Segment>> {
        if let (Some(pa), Some(pb)) = (pa, pb) {
            let (lo, hi) = (a[1].min(b[1]), a[1].max(b[1]));
            let tolerance = 1e-9 * (hi - lo);
            let path = if pa == pb {
                self.along(pa, a, b).map(|s| vec![s])
            } else {
                self.junction(pa, pb)
                    .filter(|x| x[1] >= lo - tolerance && x[1] <= hi + tolerance)
                    .and_then(|x| Some(vec![self.along(pa, a, x)?, self.along(pb, x, b)?]))
            };
            if let Some(path) = path {
                return Some(path);
            }
        }
        self.segment_inside(a, b).then(|| {
            vec![Segment::Line {
                start: self.to_wall(a),
                end: self.to_wall(b),
            }]
        })
    }

    fn to_wall(&self, p: Point2) -> Point2 {
        rotate(p, self.angle)
    }
}

// ---------------------------------------------------------------------------------------
// Spiral.

/// Twice the signed area of a ring (positive counter-clockwise).
fn twice_area(ring: &[Point2]) -> f64 {
    (0..ring.len())
        .map(|k| {
            let (a, b) = (ring[k], ring[(k + 1) % ring.len()]);
            a[0] * b[1] - a[1] * b[0]
        })
        .sum()
}

/// Whether a ring is convex (no turn against its orientation, collinear points allowed) and
/// simple (it turns once).
fn is_convex(ring: &[Point2]) -> bool {
    let n = ring.len();
    let sign = twice_area(ring).signum();
    let size = ring
        .iter()
        .fold(0.0f64, |m, p| m.max(p[0].abs()).max(p[1].abs()))
        .max(1e-300);
    let mut turning = 0.0;
    for k in 0..n {
        let (a, b, c) = (ring[k], ring[(k + 1) % n], ring[(k + 2) % n]);
        if sign * cross(a, b, c) < -1e-12 * size * size {
            return false;
        }
        let (u, v) = ([b[0] - a[0], b[1] - a[1]], [c[0] - b[0], c[1] - b[1]]);
        turning += (u[0] * v[1] - u[1] * v[0]).atan2(u[0] * v[0] + u[1] * v[1]);
    }
    (turning.abs() - std::f64::consts::TAU).abs() < 1e-6
}

/// The counter-clockwise convex ring `ring` inset by `depth`: clipped by every edge's line
/// moved `depth` inwards (Sutherland-Hodgman). Empty when nothing is that deep.
fn inset_convex(ring: &[Point2], depth: f64) -> Vec<Point2> {
    let mut poly = ring.to_vec();
    let n = ring.len();
    for k in 0..n {
        let (a, b) = (ring[k], ring[(k + 1) % n]);
        let length = (b[0] - a[0]).hypot(b[1] - a[1]);
        if length == 0.0 || poly.is_empty() {
            continue;
        }
        let normal = [-(b[1] - a[1]) / length, (b[0] - a[0]) / length];
        let side = |p: Point2| (p[0] - a[0]) * normal[0] + (p[1] - a[1]) * normal[1] - depth;
        let mut out = Vec::with_capacity(poly.len() + 1);
        for j in 0..poly.len() {
            let (p, q) = (poly[j], poly[(j + 1) % poly.len()]);
            let (sp, sq) = (side(p), side(q));
            if sp >= 0.0 {
                out.push(p);
            }
            if (sp >= 0.0) != (sq >= 0.0) {
                let t = sp / (sp - sq);
                out.push([p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1])]);
            }
        }
        poly = open_ring(&out);
    }
    if poly.len() < 3 {
        Vec::new()
    } else {
        poly
    }
}

/// The nearest point to `p` on the closed ring, as (edge index, point).
fn nearest_on_ring(ring: &[Point2], p: Point2) -> (usize, Point2) {
    let mut best = (0, ring[0], f64::INFINITY);
    for k in 0..ring.len() {
        let (a, b) = (ring[k], ring[(k + 1) % ring.len()]);
        let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
        let l2 = dx * dx + dy * dy;
        let t = if l2 > 0.0 {
            (((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / l2).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let q = [a[0] + t * dx, a[1] + t * dy];
        let d = (q[0] - p[0]).hypot(q[1] - p[1]);
        if d < best.2 {
            best = (k, q, d);
        }
    }
    (best.0, best.1)
}

fn spiral_polygon(ring: &[Point2], options: &FillOptions) -> FillResult<Vec<Vec<Segment>>> {
    if !is_convex(ring) {
        return fail(
            "pattern",
            "a spiral needs a convex outline, this one is not convex: use pattern = \"lines\"".into(),
        );
    }
    let clockwise = twice_area(ring) < 0.0;
    let ring: Vec<Point2> = if clockwise {
        ring.iter().rev().copied().collect()
    } else {
        ring.to_vec()
    };
    let r = options.pen_width / 2.0;
    if inset_convex(&ring, r).is_empty() {
        return no_room(r);
    }
    // The inradius, by bisection (the inset is empty beyond it).
    let size = ring.iter().fold(0.0f64, |m, p| {
        m.max((p[0] - ring[0][0]).abs()).max((p[1] - ring[0][1]).abs())
    });
    let (mut inside, mut empty) = (r, r + size);
    for _ in 0..100 {
        let mid = 0.5 * (inside + empty);
        if mid == inside || mid == empty {
            break;
        }
        if inset_convex(&ring, mid).is_empty() {
            empty = mid;
        } else {
            inside = mid;
        }
    }
    let levels = depth_levels(r, inside, options.spacing)?;
    let work = levels.len() as f64 * (ring.len() as f64).powi(2);
    if work > MAX_FILL_WORK as f64 {
        return fail(
            "spacing",
            format!(
                "a spiral of {} loops of an outline of {} edges would take about {work:.3e} edge tests, more \
                 than the limit of {MAX_FILL_WORK}: raise `spacing`",
                levels.len(),
                ring.len()
            ),
        );
    }
    let mut stroke: Vec<Segment> = Vec::new();
    // Where the pen is: the first loop starts nearest the outline's first point.
    let mut at: Option<Point2> = None;
    for depth in levels {
        let mut loop_ring = inset_convex(&ring, depth);
        if loop_ring.is_empty() {
            // Round-off at the deepest level: a sliver, drawn as its nearest point.
            loop_ring = inset_convex(&ring, depth * (1.0 - 1e-9));
            if loop_ring.is_empty() {
                continue;
            }
        }
        if clockwise {
            loop_ring.reverse();
        }
        let (edge, start) = nearest_on_ring(&loop_ring, at.unwrap_or(ring[0]));
        let n = loop_ring.len();
        let mut points = vec![start];
        points.extend((1..=n).map(|k| loop_ring[(edge + k) % n]));
        points.push(start);
        let mut previous = at.unwrap_or(start);
        for p in points {
            if p != previous {
                stroke.push(Segment::Line {
                    start: previous,
                    end: p,
                });
            }
            previous = p;
        }
        at = Some(start);
    }
    if stroke.is_empty() {
        return no_room(r);
    }
    Ok(vec![stroke])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn capsule_interval_of_a_horizontal_edge() {
        // Edge from (0,0) to (1,0), r = 0.1: at y = 0.05 the capsule spans x in
        // [-sqrt(0.01 - 0.0025), 1 + sqrt(0.0075)].
        let (lo, hi, plo, phi) = capsule_interval([0.0, 0.0], [1.0, 0.0], 0.1, 0.05).unwrap();
        let half = 0.0075f64.sqrt();
        assert!((lo + half).abs() < 1e-15 && (hi - 1.0 - half).abs() < 1e-15);
        assert_eq!((plo, phi), (0, 1), "the ends are on the end disks");
        assert!(capsule_interval([0.0, 0.0], [1.0, 0.0], 0.1, 0.2).is_none());
        // A vertical edge: the band is |x| <= r along the edge.
        let (lo, hi, plo, phi) = capsule_interval([0.0, 0.0], [0.0, 1.0], 0.1, 0.5).unwrap();
        assert!((lo + 0.1).abs() < 1e-15 && (hi - 0.1).abs() < 1e-15);
        assert_eq!((plo, phi), (2, 2), "the ends are on the band");
    }

    #[test]
    fn convexity() {
        let square = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
        assert!(is_convex(&square));
        let dent = [[0.0, 0.0], [1.0, 0.0], [0.5, 0.5], [1.0, 1.0], [0.0, 1.0]];
        assert!(!is_convex(&dent));
        let inset = inset_convex(&square, 0.25);
        assert!((twice_area(&inset) / 2.0 - 0.25).abs() < 1e-15);
    }
}
