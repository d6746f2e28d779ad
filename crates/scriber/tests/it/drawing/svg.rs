//! SVG drawings against independent truth: points computed by hand or in closed form from
//! the SVG's geometry (a circle, a rounded rectangle, Béziers evaluated from their control
//! points, a transformed group worked out by hand, units, the y flip and the centring, `use`),
//! and points of the same drawings computed by a separate SVG library, Python's
//! `svgelements` (`scripts/svg-reference/`, output committed in `tests/data/svg/`).
//!
//! # Tolerances
//!
//! A drawing is compared with its true geometry to `tolerance + arc + round-off`:
//!
//! - `tolerance`, the chord tolerance asked for: the promise under test.
//! - `arc = ARC_AS_CUBICS * radius` for drawings with arcs, circles, ellipses or rounded
//!   corners: usvg represents them by cubic Béziers, at least four to a full turn, and a
//!   quarter circle as one cubic (control arms `4/3 tan(pi/8) r`) strays up to
//!   `2.725e-4 r` from the circle (the classical figure); we allow `2.8e-4`.
//! - round-off: usvg keeps coordinates in `f32` (relative `6e-8`); `F32 * size` with
//!   `F32 = 1e-6` is a 16x margin.
//!
//! A wrong scale, centre, flip, transform or a missing curve is off by millimetres or more.

use scriber::task::svg::{
    svg_strokes, svg_strokes_from_str, Polyline, SvgOptions, MAX_ARC_CUBICS, MAX_POINTS,
};
use scriber::Error;
use std::f64::consts::PI;
use std::path::PathBuf;

/// Largest radial error of usvg's cubic Bézier arcs, relative to the radius.
const ARC_AS_CUBICS: f64 = 2.8e-4;
/// Round-off of usvg's `f32` coordinates, relative to the drawing's size.
const F32: f64 = 1e-6;

fn svg(body: &str) -> String {
    format!(
        r#"<svg xmlns="http://www.w3.org/2000/svg" xmlns:xlink="http://www.w3.org/1999/xlink" width="200" height="200">{body}</svg>"#
    )
}

fn strokes(document: &str, options: &SvgOptions) -> Vec<Polyline> {
    svg_strokes_from_str(document, "test.svg", options).unwrap()
}

fn width(width: f64, center: [f64; 2]) -> SvgOptions {
    SvgOptions {
        width: Some(width),
        center,
        ..SvgOptions::default()
    }
}

fn distance(a: [f64; 2], b: [f64; 2]) -> f64 {
    (a[0] - b[0]).hypot(a[1] - b[1])
}

fn distance_to_segment(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let length2 = dx * dx + dy * dy;
    let t = if length2 > 0.0 {
        (((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / length2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    distance(p, [a[0] + t * dx, a[1] + t * dy])
}

fn distance_to_polyline(p: [f64; 2], line: &[[f64; 2]]) -> f64 {
    if line.len() == 1 {
        return distance(p, line[0]);
    }
    line.windows(2)
        .map(|w| distance_to_segment(p, w[0], w[1]))
        .fold(f64::INFINITY, f64::min)
}

/// Largest distance from a point of `a` to the polyline `b`.
fn farthest(a: &[[f64; 2]], b: &[[f64; 2]]) -> f64 {
    a.iter().map(|&p| distance_to_polyline(p, b)).fold(0.0, f64::max)
}

/// `[min x, min y, max x, max y]` of all points.
fn bounds(strokes: &[Polyline]) -> [f64; 4] {
    strokes
        .iter()
        .flatten()
        .fold([f64::MAX, f64::MAX, f64::MIN, f64::MIN], |[a, b, c, d], p| {
            [a.min(p[0]), b.min(p[1]), c.max(p[0]), d.max(p[1])]
        })
}

/// The documented placement: SVG point `p` (y down) of a drawing whose bounding box has
/// centre `bbox_center`, scaled by `scale`, with its centre at `center` (y up).
fn place(p: [f64; 2], bbox_center: [f64; 2], scale: f64, center: [f64; 2]) -> [f64; 2] {
    [
        center[0] + scale * (p[0] - bbox_center[0]),
        center[1] - scale * (p[1] - bbox_center[1]),
    ]
}

#[test]
fn circle_points_are_on_the_circle_and_chords_within_tolerance() {
    // r = 50 px drawn 0.1 m wide: r = 0.05 m, centre at the drawing centre.
    let document = svg(r#"<circle cx="100" cy="80" r="50" fill="red"/>"#);
    let center = [0.2, 0.3];
    let radius = 0.05;
    for tolerance in [1e-3, 1e-4, 1e-5] {
        let options = SvgOptions {
            tolerance,
            ..width(2.0 * radius, center)
        };
        let result = strokes(&document, &options);
        assert_eq!(result.len(), 1, "a circle is one stroke");
        let circle = &result[0];
        assert_eq!(circle.first(), circle.last(), "a circle is closed");
        let slack = ARC_AS_CUBICS * radius + F32 * radius;
        for &p in circle {
            let r = distance(p, center);
            assert!(
                (r - radius).abs() <= slack,
                "vertex at radius {r}, expected {radius}"
            );
        }
        // Chord error: a dense sample of the true circle stays within tolerance of the chords.
        let truth: Vec<[f64; 2]> = (0..20_000)
            .map(|i| {
                let a = 2.0 * PI * i as f64 / 20_000.0;
                [center[0] + radius * a.cos(), center[1] + radius * a.sin()]
            })
            .collect();
        let error = farthest(&truth, circle);
        assert!(
            error <= tolerance + slack,
            "tolerance {tolerance}: chord error {error}"
        );
        // Not wastefully fine: the fewest chords of sagitta `tolerance` a circle needs is
        // `pi / acos(1 - tolerance / r)`; Wang's bound stays within 1.5x of that.
        let fewest = PI / (1.0 - tolerance / radius).acos();
        let chords = (circle.len() - 1) as f64;
        assert!(
            chords >= fewest * 0.9 && chords <= 1.5 * fewest + 8.0,
            "{chords} chords, fewest {fewest}"
        );
    }
}

/// Dense samples of the boundary of a rounded rectangle with elliptical corners, SVG units.
fn rounded_rectangle(x: f64, y: f64, w: f64, h: f64, rx: f64, ry: f64) -> Vec<[f64; 2]> {
    let mut points = Vec::new();
    let n = 2000;
    let mut edge = |a: [f64; 2], b: [f64; 2]| {
        for i in 0..n {
            let t = i as f64 / n as f64;
            points.push([a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])]);
        }
    };
    edge([x + rx, y], [x + w - rx, y]);
    edge([x + w, y + ry], [x + w, y + h - ry]);
    edge([x + w - rx, y + h], [x + rx, y + h]);
    edge([x, y + h - ry], [x, y + ry]);
    // Corner centres and the angle ranges they sweep (y down).
    let corners = [
        ([x + w - rx, y + ry], -PI / 2.0),
        ([x + w - rx, y + h - ry], 0.0),
        ([x + rx, y + h - ry], PI / 2.0),
        ([x + rx, y + ry], PI),
    ];
    for (c, start) in corners {
        for i in 0..=n {
            let a = start + PI / 2.0 * i as f64 / n as f64;
            points.push([c[0] + rx * a.cos(), c[1] + ry * a.sin()]);
        }
    }
    points
}

#[test]
fn rounded_rectangle_matches_its_closed_form_outline() {
    let document =
        svg(r#"<rect x="10" y="20" width="120" height="60" rx="15" ry="10" stroke="black" fill="none"/>"#);
    let options = width(0.24, [0.0, 0.5]);
    let result = strokes(&document, &options);
    assert_eq!(result.len(), 1);
    let outline = &result[0];
    assert_eq!(outline.first(), outline.last());
    // Bounding box (10, 20)-(130, 80): scale 0.24 / 120, centre (70, 50).
    let scale = 0.24 / 120.0;
    let truth: Vec<[f64; 2]> = rounded_rectangle(10.0, 20.0, 120.0, 60.0, 15.0, 10.0)
        .into_iter()
        .map(|p| place(p, [70.0, 50.0], scale, [0.0, 0.5]))
        .collect();
    let allowed = options.tolerance + ARC_AS_CUBICS * 15.0 * scale + F32 * 0.24;
    // The two directions of the Hausdorff distance: every vertex on the outline, and every
    // point of the outline near a chord. The dense truth's own chords are 6e-5 px long.
    assert!(farthest(outline, &truth) <= allowed);
    assert!(farthest(&truth, outline) <= allowed);
    let [x0, y0, x1, y1] = bounds(&result);
    assert!((x1 - x0 - 0.24).abs() < 1e-9 && (y1 - y0 - 0.12).abs() < 1e-9);
}

fn cubic(p: [[f64; 2]; 4], t: f64) -> [f64; 2] {
    let s = 1.0 - t;
    let w = [s * s * s, 3.0 * s * s * t, 3.0 * s * t * t, t * t * t];
    [
        (0..4).map(|i| w[i] * p[i][0]).sum(),
        (0..4).map(|i| w[i] * p[i][1]).sum(),
    ]
}

fn quadratic(p: [[f64; 2]; 3], t: f64) -> [f64; 2] {
    let s = 1.0 - t;
    let w = [s * s, 2.0 * s * t, t * t];
    [
        (0..3).map(|i| w[i] * p[i][0]).sum(),
        (0..3).map(|i| w[i] * p[i][1]).sum(),
    ]
}

#[test]
fn beziers_stay_within_tolerance_of_their_analytic_curves() {
    let document = svg(
        r#"<path d="M 10 90 C 30 10 150 10 170 90" fill="none" stroke="black"/>
           <path d="M 10 120 Q 90 60 170 120" fill="none" stroke="black"/>"#,
    );
    let c = [[10.0, 90.0], [30.0, 10.0], [150.0, 10.0], [170.0, 90.0]];
    let q = [[10.0, 120.0], [90.0, 60.0], [170.0, 120.0]];
    // Bounding box of the curves, not of the control points: the cubic's top is at t = 1/2,
    // y = (90 + 3 * 10 + 3 * 10 + 90) / 8 = 30; the quadratic's bottom is y = 120. So the
    // box is (10, 30)-(170, 120), centre (90, 75); 0.16 m wide: scale 1 mm per px.
    let center = [-0.1, 0.25];
    for tolerance in [1e-4, 1e-6] {
        let options = SvgOptions {
            tolerance,
            ..width(0.16, center)
        };
        let result = strokes(&document, &options);
        assert_eq!(result.len(), 2);
        let to_wall = |p| place(p, [90.0, 75.0], 1e-3, center);
        let truth_c: Vec<_> = (0..=20_000)
            .map(|i| to_wall(cubic(c, i as f64 / 20_000.0)))
            .collect();
        let truth_q: Vec<_> = (0..=20_000)
            .map(|i| to_wall(quadratic(q, i as f64 / 20_000.0)))
            .collect();
        for (stroke, truth) in [(&result[0], &truth_c), (&result[1], &truth_q)] {
            // Endpoints exactly where the curve starts and ends.
            assert!(distance(stroke[0], truth[0]) < 1e-12);
            assert!(distance(*stroke.last().unwrap(), *truth.last().unwrap()) < 1e-12);
            // Every vertex on the curve (the truth's own chords sag under 2e-9 m).
            assert!(farthest(stroke, truth) <= 1e-8 + F32 * 0.16);
            // Every point of the curve within the tolerance of a chord.
            let error = farthest(truth, stroke);
            assert!(error <= tolerance + F32 * 0.16, "tolerance {tolerance}: {error}");
        }
        let [x0, y0, x1, y1] = bounds(&result);
        assert!((x1 - x0 - 0.16).abs() < 1e-9);
        assert!((y1 - y0 - 0.09).abs() <= tolerance + 1e-9, "height {}", y1 - y0);
    }
}

#[test]
fn transformed_groups_match_points_worked_out_by_hand() {
    // p -> translate(100, 50) rotate(30 deg) scale(2, 1) p, worked out by hand:
    //   (0, 0) -> (100, 50)
    //   (10, 0) -> (20, 0) -> (17.3205, 10) -> (117.3205, 60)
    //   (0, 10) -> (0, 10) -> (-5, 8.6603) -> (95, 58.6603)
    //   (10, 10) -> (20, 10) -> (12.3205, 18.6603) -> (112.3205, 68.6603)
    // and the nested group adds matrix(1 0 0 1 0 -40) (40 px up) before the outer one.
    let document = svg(r#"<g transform="translate(100 50) rotate(30) scale(2 1)">
             <line x1="0" y1="0" x2="10" y2="0" stroke="black"/>
             <g transform="matrix(1 0 0 1 0 -40)"><polyline points="0,40 0,50 10,50" stroke="black" fill="none"/></g>
           </g>"#);
    let (c, s) = (30f64.to_radians().cos(), 30f64.to_radians().sin());
    let by_hand = |x: f64, y: f64| [100.0 + 2.0 * x * c - y * s, 50.0 + 2.0 * x * s + y * c];
    let line = [by_hand(0.0, 0.0), by_hand(10.0, 0.0)];
    let polyline = [by_hand(0.0, 0.0), by_hand(0.0, 10.0), by_hand(10.0, 10.0)];
    assert!((line[1][0] - 117.3205).abs() < 1e-4 && (polyline[2][1] - 68.6603).abs() < 1e-4);
    let all: Vec<[f64; 2]> = line.iter().chain(&polyline).copied().collect();
    let (x0, x1) = all
        .iter()
        .fold((f64::MAX, f64::MIN), |(a, b), p| (a.min(p[0]), b.max(p[0])));
    let (y0, y1) = all
        .iter()
        .fold((f64::MAX, f64::MIN), |(a, b), p| (a.min(p[1]), b.max(p[1])));
    let bbox_center = [(x0 + x1) / 2.0, (y0 + y1) / 2.0];
    let scale = 0.1 / (x1 - x0);
    let center = [0.05, -0.02];
    let result = strokes(&document, &width(0.1, center));
    assert_eq!(result.len(), 2);
    for (stroke, expected) in [(&result[0], &line[..]), (&result[1], &polyline[..])] {
        assert_eq!(stroke.len(), expected.len());
        for (&got, &p) in stroke.iter().zip(expected) {
            let want = place(p, bbox_center, scale, center);
            assert!(distance(got, want) < F32 * 0.1, "{got:?} != {want:?}");
        }
    }
}

#[test]
fn absolute_units_keep_their_proportions() {
    // No viewBox: user units are px (96 per inch); 4 cm x 1 cm rectangle, a 5 mm circle at
    // x = 60 mm. Bounding box 0..65 mm by 0..10 mm: drawn 0.065 m wide, 1 mm is 1 mm.
    let document = r#"<svg xmlns="http://www.w3.org/2000/svg" width="100mm" height="20mm">
        <rect x="0" y="0" width="4cm" height="1cm" fill="black"/>
        <circle cx="60mm" cy="5mm" r="5mm" fill="black"/></svg>"#;
    let result = strokes(document, &width(0.065, [0.0, 0.0]));
    assert_eq!(result.len(), 2);
    // Centre (32.5 mm, 5 mm): the rectangle's corners, in the SVG's order, y flipped.
    let corners = [
        [-0.0325, 0.005],
        [0.0075, 0.005],
        [0.0075, -0.005],
        [-0.0325, -0.005],
        [-0.0325, 0.005],
    ];
    assert_eq!(result[0].len(), corners.len());
    for (&got, want) in result[0].iter().zip(corners) {
        assert!(distance(got, want) < F32 * 0.065, "{got:?} != {want:?}");
    }
    for &p in &result[1] {
        assert!((distance(p, [0.0275, 0.0]) - 0.005).abs() <= ARC_AS_CUBICS * 0.005 + F32 * 0.065);
    }
}

#[test]
fn view_box_and_preserve_aspect_ratio_none_stretch_as_the_svg_shows() {
    // viewBox 200 x 100 shown in a 10 cm x 10 cm viewport without keeping the aspect: y is
    // stretched 2x, so the 200 x 100 right angle is drawn as a square's two sides.
    let document = r#"<svg xmlns="http://www.w3.org/2000/svg" width="10cm" height="10cm" viewBox="0 0 200 100" preserveAspectRatio="none">
        <polyline points="0,0 200,0 200,100" fill="none" stroke="black"/></svg>"#;
    let result = strokes(document, &width(0.1, [0.0, 0.0]));
    let expected = [[-0.05, 0.05], [0.05, 0.05], [0.05, -0.05]];
    assert_eq!(result.len(), 1);
    for (&got, want) in result[0].iter().zip(expected) {
        assert!(distance(got, want) < F32 * 0.1, "{got:?} != {want:?}");
    }
    // The same with the default aspect handling stays 2:1.
    let kept = document.replace(r#" preserveAspectRatio="none""#, "");
    let [x0, y0, x1, y1] = bounds(&strokes(&kept, &width(0.1, [0.0, 0.0])));
    assert!((x1 - x0 - 0.1).abs() < 1e-9 && (y1 - y0 - 0.05).abs() < 1e-9);
}

#[test]
fn y_flips_and_the_bounding_box_centre_goes_to_center() {
    // Screen: (0, 0) top left, (10, 0) top right, (0, 20) bottom left. Height 0.1 m: 1 cm/px.
    let document = svg(r#"<polyline points="0,0 10,0 0,20" stroke="black" fill="none"/>"#);
    let options = SvgOptions {
        height: Some(0.1),
        center: [1.0, 2.0],
        ..SvgOptions::default()
    };
    let result = strokes(&document, &options);
    let expected = [[0.975, 2.05], [1.025, 2.05], [0.975, 1.95]];
    for (&got, want) in result[0].iter().zip(expected) {
        assert!(distance(got, want) < 1e-12, "{got:?} != {want:?}");
    }
}

#[test]
fn use_instantiates_definitions_which_alone_are_not_drawn() {
    let document = svg(r##"<defs><path id="dash" d="M 0 0 L 10 0" stroke="black"/></defs>
           <use href="#dash"/>
           <use xlink:href="#dash" x="20" y="5"/>"##);
    let result = strokes(&document, &width(0.3, [0.0, 0.0]));
    // Box (0, 0)-(30, 5), centre (15, 2.5), scale 0.01.
    let expected = [[[-0.15, 0.025], [-0.05, 0.025]], [[0.05, -0.025], [0.15, -0.025]]];
    assert_eq!(result.len(), 2);
    for (stroke, want) in result.iter().zip(expected) {
        assert_eq!(stroke.len(), 2);
        for (&got, w) in stroke.iter().zip(want) {
            assert!(distance(got, w) < 1e-12, "{got:?} != {w:?}");
        }
    }
}

#[test]
fn use_with_a_transform_is_transformed_once() {
    // (0, 0)-(10, 0) rotated 90 degrees (y down: towards the bottom) is (0, 0)-(0, 10), then
    // moved 10 down: (0, 10)-(0, 20). With the horizontal reference line (0, 0)-(20, 0) the
    // box is (0, 0)-(20, 20), centre (10, 10); 0.2 m wide: 1 cm per px.
    let document = svg(r##"<defs><path id="dash" d="M 0 0 L 10 0" stroke="black"/></defs>
           <line x1="0" y1="0" x2="20" y2="0" stroke="black"/>
           <use href="#dash" transform="translate(0 10) rotate(90)"/>"##);
    let result = strokes(&document, &width(0.2, [0.0, 0.0]));
    assert_eq!(result.len(), 2);
    let expected = [[-0.1, 0.0], [-0.1, -0.1]];
    for (&got, want) in result[1].iter().zip(expected) {
        assert!(distance(got, want) < F32 * 0.2, "{got:?} != {want:?}");
    }
}

#[test]
fn every_subpath_is_a_stroke_and_paint_does_not_matter() {
    let document = svg(
        r#"<path d="M 0 0 L 10 0 L 10 10 Z M 20 0 L 30 0 m 0 5 l 0 5" fill="blue"/>
           <path d="M 0 20 L 30 20" stroke="black" stroke-width="7" fill="none"/>
           <path d="M 0 30 L 30 30" fill="none"/>
           <path d="M 0 40 L 30 40" stroke="black" visibility="hidden"/>
           <g display="none"><path d="M 0 50 L 30 50" stroke="black"/></g>
           <path d="M 5 5 L 5 5" stroke="black"/>"#,
    );
    let result = strokes(&document, &width(0.3, [0.0, 0.0]));
    // Filled closed triangle, two open pieces, the stroked line; not the invisible ones nor
    // the lone point.
    assert_eq!(result.len(), 4, "{result:?}");
    assert_eq!(result[0].len(), 4);
    assert_eq!(result[0].first(), result[0].last());
    assert_eq!(result[1].len(), 2);
    assert_eq!(result[2].len(), 2);
    assert_ne!(result[1].first(), result[1].last());
    let [_, y0, _, y1] = bounds(&result);
    assert!((y1 - y0 - 0.2).abs() < 1e-12, "only y 0..20 px is drawn");
}

#[test]
fn markers_are_drawn_and_geometry_outside_the_view_box_is_not_clipped() {
    // An arrowhead marker at the end of a line, and a line beyond the 200 x 200 viewport.
    let document = svg(
        r##"<defs><marker id="head" markerWidth="10" markerHeight="10" refX="0" refY="5" orient="auto" markerUnits="userSpaceOnUse">
             <path d="M 0 0 L 10 5 L 0 10" fill="none" stroke="black"/></marker></defs>
           <line x1="0" y1="100" x2="100" y2="100" stroke="black" marker-end="url(#head)"/>
           <line x1="0" y1="300" x2="100" y2="300" stroke="black"/>"##,
    );
    let result = strokes(&document, &width(0.11, [0.0, 0.0]));
    assert_eq!(result.len(), 3, "{result:?}");
    // The head spans x = 100..110 px around y = 100, drawn after its line: box 0..110 wide.
    let head = &result[1];
    assert_eq!(head.len(), 3);
    let [x0, _, x1, _] = bounds(std::slice::from_ref(head));
    assert!((x0 - 0.045).abs() < 1e-9 && (x1 - 0.055).abs() < 1e-9, "{head:?}");
}

fn error(document: &str, options: &SvgOptions) -> String {
    match svg_strokes_from_str(document, "bad.svg", options) {
        Err(error @ Error::Parse { .. }) => {
            let message = error.to_string();
            assert!(message.starts_with("bad.svg: "), "{message}");
            message
        }
        other => panic!("expected a parse error, got {other:?}"),
    }
}

#[test]
fn bad_files_and_options_are_clear_errors() {
    let line = svg(r#"<line x1="0" y1="0" x2="10" y2="0" stroke="black"/>"#);
    let ok = width(0.1, [0.0, 0.0]);
    assert!(error("<html></html>", &ok).contains("root element is <html>, expected <svg>"));
    assert!(error("<svg", &ok).contains("not an SVG file"));
    assert!(error(&svg(""), &ok).contains("no drawable geometry"));
    let tall = SvgOptions {
        width: None,
        height: Some(0.1),
        ..ok.clone()
    };
    let message = error(&line, &tall);
    assert!(
        message.contains("zero-size") && message.contains("give `width`"),
        "{message}"
    );
    let dot = svg(r#"<path d="M 5 5 L 5 5" stroke="black"/>"#);
    assert!(error(&dot, &ok).contains("no drawable geometry") || error(&dot, &ok).contains("zero-size"));
    let both = SvgOptions {
        height: Some(0.1),
        ..ok.clone()
    };
    assert!(error(&line, &both).contains("exactly one of `width` and `height`"));
    assert!(error(&line, &SvgOptions::default()).contains("`width` or `height`"));
    for tolerance in [0.0, -1.0, f64::NAN] {
        let options = SvgOptions {
            tolerance,
            ..ok.clone()
        };
        assert!(error(&line, &options).contains("`tolerance` must be a positive length"));
    }
    assert!(error(&line, &width(-2.0, [0.0, 0.0])).contains("`width` must be a positive length"));
    let circle = svg(r#"<circle cx="50" cy="50" r="40" stroke="black"/>"#);
    let tiny = SvgOptions {
        tolerance: 1e-15,
        ..ok.clone()
    };
    assert!(error(&circle, &tiny).contains(&format!("limit of {MAX_POINTS}")));
    let text = svg(r#"<text x="0" y="10">Hi</text><line x1="0" y1="0" x2="10" y2="0" stroke="black"/>"#);
    assert!(error(&text, &ok).contains("<text> at line 1"));
    // Empty text elements are harmless.
    assert_eq!(
        strokes(&svg(r#"<text> </text><line x2="10" stroke="black"/>"#), &ok).len(),
        1
    );
}

#[test]
fn files_are_read_and_errors_name_them() {
    let missing = PathBuf::from("no/such/drawing.svg");
    let message = svg_strokes(&missing, &width(0.1, [0.0, 0.0]))
        .unwrap_err()
        .to_string();
    assert!(
        message.starts_with("no/such/drawing.svg: cannot read"),
        "{message}"
    );
    let binary = std::env::temp_dir().join(format!("scriber-svg-test-{}.svgz", std::process::id()));
    std::fs::write(&binary, [0x1f, 0x8b, 0x08, 0x00, 0xff, 0xfe]).unwrap();
    let message = svg_strokes(&binary, &width(0.1, [0.0, 0.0]))
        .unwrap_err()
        .to_string();
    std::fs::remove_file(&binary).unwrap();
    assert!(message.contains("gzip-compressed"), "{message}");
}

/// Arcs whose radius is far beyond the drawing would make the SVG parser build billions of
/// cubics (found by fuzzing: an endpoint at 6.7e61 took all memory), in a time that grows
/// with the square of one arc's count (1e33 took a minute). They are refused before parsing,
/// naming the element; sane arcs still draw.
#[test]
fn arcs_that_would_make_unbounded_work_are_refused_first() {
    let options = width(0.2, [0.0, 0.0]);
    let one_arc = format!("the limit of {MAX_ARC_CUBICS} an arc");
    let all = format!("the limit of {MAX_POINTS} for the whole drawing");
    // 400 circles of radius 1e6 (counted as 32 cubics each, at most 96 user units a unit):
    // far below both limits. 40,000 of them pass the total before anything is parsed.
    let circles = |n: usize| -> String {
        (0..n)
            .map(|i| format!(r#"<circle cx="{i}" cy="0" r="1e6"/>"#))
            .collect()
    };
    let (many, too_many) = (circles(400), circles(40_000));
    for (body, element, limit) in [
        // A far endpoint: the radius grows to half the chord.
        (
            r#"<path d="M 60 44 a 10 6 30 1 0 6e61 6"/>"#.to_string(),
            "<path> at line 1",
            &one_arc,
        ),
        // A thin ellipse across a long chord: the SVG rules scale both radii until it fits,
        // so the large radius grows by their ratio.
        (
            r#"<path d="M 0 0 A 1e-4 1 0 0 1 1e20 0"/>"#.to_string(),
            "<path> at line 1",
            &one_arc,
        ),
        (
            r#"<circle cx="0" cy="0" r="1e30"/>"#.to_string(),
            "<circle> at line 1",
            &one_arc,
        ),
        (
            r#"<rect width="1e30" height="10" rx="1e35"/>"#.to_string(),
            "<rect> at line 1",
            &one_arc,
        ),
        (too_many, "<circle> at line 1", &all),
    ] {
        let start = std::time::Instant::now();
        let message = svg_strokes_from_str(&svg(&body), "huge.svg", &options)
            .unwrap_err()
            .to_string();
        assert!(
            start.elapsed().as_secs_f64() < 2.0,
            "took {:?}: {message}",
            start.elapsed()
        );
        assert!(message.starts_with("huge.svg: "), "{message}");
        assert!(message.contains(element), "{message}");
        assert!(message.contains(limit.as_str()), "{message}");
    }
    // The committed fuzzing finds: each is now an error, at once.
    let found = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../fuzz/regressions/svg");
    let mut files = 0;
    for entry in std::fs::read_dir(&found).unwrap() {
        let path = entry.unwrap().path();
        let text = std::fs::read_to_string(&path).unwrap();
        let start = std::time::Instant::now();
        let message = svg_strokes_from_str(&text, "found.svg", &options)
            .unwrap_err()
            .to_string();
        assert!(
            start.elapsed().as_secs_f64() < 2.0,
            "{}: {message}",
            path.display()
        );
        // The arcs' finds name the path; the nesting find names the depth.
        let named = path.file_name().unwrap().to_string_lossy();
        let expected = if named.starts_with("stack-overflow-") {
            "nested more than"
        } else {
            "<path> at line"
        };
        assert!(message.contains(expected), "{}: {message}", path.display());
        files += 1;
    }
    assert!(files >= 3);
    // Sane arcs are untouched, and so is a rectangle's huge corner radius that usvg clamps.
    let ok = svg(&format!(
        r#"<path d="M 0 0 A 5 3 0 1 0 10 0 a 1 1 0 0 1 2 2"/><circle r="4"/><rect width="9" height="9" rx="1e30"/>{many}"#
    ));
    assert!(!strokes(&ok, &options).is_empty());
}

/// Nesting is refused past `MAX_SVG_DEPTH` before the SVG library recurses through it:
/// 20,000 nested groups overflowed the stack and aborted the process. At the bound a drawing
/// still reads; one level more names the depth, the element and where it is.
#[test]
fn deep_nesting_is_refused_before_it_overflows_the_stack() {
    use scriber::task::svg::MAX_SVG_DEPTH;
    let nested = |groups: usize| {
        svg(&format!(
            "{}<path d=\"M 0 0 L 10 0\"/>{}",
            "<g>".repeat(groups),
            "</g>".repeat(groups)
        ))
    };
    // The root <svg> and the groups are open around the (self-closed) path.
    let at_bound = nested(MAX_SVG_DEPTH - 1);
    assert_eq!(strokes(&at_bound, &width(0.1, [0.0, 0.0])).len(), 1);
    for groups in [MAX_SVG_DEPTH, 20_000] {
        let err = svg_strokes_from_str(&nested(groups), "deep.svg", &width(0.1, [0.0, 0.0]))
            .unwrap_err()
            .to_string();
        assert!(
            err.contains("deep.svg") && err.contains(&format!("nested more than {MAX_SVG_DEPTH} deep")),
            "{err}"
        );
    }
    // The fuzzing find itself, kept with the fuzz regressions.
    let found = std::fs::read_to_string(
        PathBuf::from(env!("CARGO_MANIFEST_DIR"))
            .join("../../fuzz/regressions/svg/stack-overflow-20000-nested-groups.svg"),
    )
    .unwrap();
    assert!(svg_strokes_from_str(&found, "found.svg", &width(0.1, [0.0, 0.0])).is_err());
}

/// An SVG with an XML declaration and a document type declaration (as Inkscape and older
/// editors write them) reads as the same drawing as without.
#[test]
fn an_svg_with_a_doctype_reads_as_without() {
    let body = r#"<path d="M 10 10 L 190 10 L 100 150 Z"/>"#;
    let plain = svg(body);
    let declared = format!(
        "<?xml version=\"1.0\" standalone=\"no\"?>\n<!DOCTYPE svg PUBLIC \"-//W3C//DTD SVG 1.1//EN\" \
         \"http://www.w3.org/Graphics/SVG/1.1/DTD/svg11.dtd\">\n{plain}"
    );
    let options = width(0.1, [0.0, 0.0]);
    assert_eq!(strokes(&declared, &options), strokes(&plain, &options));
}

/// A quadratic Bézier's second derivative is constant, `2 (p0 - 2 c + p)`, so a step `h` in
/// its parameter strays from its chord by exactly `h^2 |B''| / 8`: the fewest equal steps
/// within the tolerance is `ceil(sqrt(|B''| / (8 tol)))`, here 32 (|B''| = 800 SVG units,
/// 0.1 units of tolerance), and that is how many chords the curve gets, each within the
/// tolerance of the curve.
#[test]
fn a_quadratic_gets_the_fewest_equal_chords_within_tolerance() {
    let document = svg(r#"<path d="M -100 -100 Q 0 100 100 -100" fill="none" stroke="black"/>"#);
    // 200 units wide drawn 0.2 m wide: 1 mm a unit, so 0.1 mm is 0.1 units.
    let options = SvgOptions {
        tolerance: 1e-4,
        ..width(0.2, [0.0, 0.0])
    };
    let result = strokes(&document, &options);
    assert_eq!(result.len(), 1);
    let chords = result[0].len() - 1;
    let expected = (800.0f64 / (8.0 * 0.1)).sqrt().ceil() as usize;
    assert_eq!(chords, expected);
    // The curve, dense, in wall metres (y flipped, centred on its bounding box: x in
    // [-0.1, 0.1], y in [-0.1, 0] before the flip).
    let truth: Vec<[f64; 2]> = (0..=4000)
        .map(|i| {
            let t = i as f64 / 4000.0;
            let x = -100.0 * (1.0 - t) * (1.0 - t) + 100.0 * t * t;
            let y = -100.0 * (1.0 - t) * (1.0 - t) + 200.0 * t * (1.0 - t) - 100.0 * t * t;
            [x * 1e-3, -(y + 50.0) * 1e-3]
        })
        .collect();
    let error = farthest(&truth, &result[0]);
    assert!(error <= 1e-4 * (1.0 + 1e-6) + F32 * 0.2, "{error}");
}

/// A filled subpath of two points encloses nothing: it is a stroke, and no filled region.
#[test]
fn a_filled_line_is_no_region() {
    let document = svg(r#"<path d="M 10 10 L 100 10" fill="red" stroke="black"/>"#);
    let drawing =
        scriber::task::drawing::svg::svg_drawing_from_str(&document, "line.svg", &width(0.1, [0.0, 0.0]))
            .unwrap();
    assert_eq!(drawing.strokes.len(), 1);
    assert!(drawing.fills.is_empty(), "{:?}", drawing.fills);
}
