//! Fills (hatching and spirals) against independent truth: pass counts and lengths worked
//! out by hand for rectangles, every drawn point checked inside the outline inset by half
//! the pen width by a point-in-polygon test and edge distances written here (not the fill's
//! own code), the coverage of the inset region sampled on a grid, the spacing of a spiral's
//! loops measured as depths below the outline, and the strokes a convex, a U-shaped and a
//! holed outline need.
//!
//! Tolerances: `1e-9` m (or relative `1e-9`) is round-off of metre-sized geometry; the fill
//! places passes to round-off, so any slip of the inset or the spacing (a pen radius, a pass
//! too many) is off by millimetres here.

use scriber::task::drawing::{Path, PenUpMoves, Segment, Shape};
use scriber::task::order::{Order, PenStart};
use serde::Deserialize;

const EPS: f64 = 1e-9;

#[derive(Deserialize)]
struct File {
    shapes: Vec<Shape>,
}

fn shape(toml_text: &str) -> Shape {
    let file: File = toml::from_str(&format!("[[shapes]]\n{toml_text}")).unwrap();
    file.shapes.into_iter().next().unwrap()
}

fn strokes(toml_text: &str) -> Vec<Vec<Segment>> {
    shape(toml_text).strokes("shapes[0]").unwrap()
}

fn error(toml_text: &str) -> String {
    match toml::from_str::<File>(&format!("[[shapes]]\n{toml_text}")) {
        Err(e) => e.to_string(),
        Ok(file) => file.shapes[0].strokes("shapes[0]").unwrap_err().to_string(),
    }
}

/// Points along every segment (ends included), `per` a segment.
fn points(strokes: &[Vec<Segment>], per: usize) -> Vec<[f64; 2]> {
    let mut out = Vec::new();
    for segment in strokes.iter().flatten() {
        for k in 0..=per {
            out.push(segment.at(segment.length() * k as f64 / per as f64).position);
        }
    }
    out
}

/// Even-odd inside test by a ray towards +x.
fn inside(rings: &[Vec<[f64; 2]>], p: [f64; 2]) -> bool {
    let mut odd = false;
    for ring in rings {
        for k in 0..ring.len() {
            let (a, b) = (ring[k], ring[(k + 1) % ring.len()]);
            if (a[1] > p[1]) != (b[1] > p[1]) {
                let x = a[0] + (p[1] - a[1]) * (b[0] - a[0]) / (b[1] - a[1]);
                if x > p[0] {
                    odd = !odd;
                }
            }
        }
    }
    odd
}

fn point_segment(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let t = (((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / (dx * dx + dy * dy)).clamp(0.0, 1.0);
    (a[0] + t * dx - p[0]).hypot(a[1] + t * dy - p[1])
}

/// Distance from `p` to the nearest edge of the rings.
fn edge_distance(rings: &[Vec<[f64; 2]>], p: [f64; 2]) -> f64 {
    rings
        .iter()
        .flat_map(|ring| (0..ring.len()).map(move |k| (ring[k], ring[(k + 1) % ring.len()])))
        .map(|(a, b)| point_segment(p, a, b))
        .fold(f64::INFINITY, f64::min)
}

/// Every point of every segment lies inside the rings, at least `r` from every edge.
fn assert_inset(strokes: &[Vec<Segment>], rings: &[Vec<[f64; 2]>], r: f64) {
    for p in points(strokes, 40) {
        assert!(inside(rings, p), "{p:?} is outside the outline");
        let d = edge_distance(rings, p);
        assert!(
            d >= r - EPS,
            "{p:?} is {d} m from an edge, less than the pen radius {r}"
        );
    }
}

/// The largest distance from a grid point of the inset region (inside, at least `r` from
/// the edges) to the nearest drawn segment.
fn coverage(strokes: &[Vec<Segment>], rings: &[Vec<[f64; 2]>], r: f64, box_: [f64; 4], n: usize) -> f64 {
    let drawn: Vec<[f64; 2]> = points(strokes, 1);
    let pieces: Vec<([f64; 2], [f64; 2])> = strokes
        .iter()
        .flatten()
        .flat_map(|s| {
            let per = if matches!(s, Segment::Arc { .. }) { 400 } else { 1 };
            (0..per).map(move |k| {
                let (l, m) = (
                    s.length() * k as f64 / per as f64,
                    s.length() * (k + 1) as f64 / per as f64,
                );
                (s.at(l).position, s.at(m).position)
            })
        })
        .collect();
    assert!(!drawn.is_empty());
    let mut worst: f64 = 0.0;
    for i in 0..=n {
        for j in 0..=n {
            let p = [
                box_[0] + (box_[2] - box_[0]) * i as f64 / n as f64,
                box_[1] + (box_[3] - box_[1]) * j as f64 / n as f64,
            ];
            if !inside(rings, p) || edge_distance(rings, p) < r {
                continue;
            }
            let d = pieces
                .iter()
                .map(|&(a, b)| {
                    if a == b {
                        (a[0] - p[0]).hypot(a[1] - p[1])
                    } else {
                        point_segment(p, a, b)
                    }
                })
                .fold(f64::INFINITY, f64::min);
            worst = worst.max(d);
        }
    }
    worst
}

fn rectangle_ring(x: f64, y: f64, w: f64, h: f64) -> Vec<[f64; 2]> {
    vec![[x, y], [x + w, y], [x + w, y + h], [x, y + h]]
}

fn total_length(strokes: &[Vec<Segment>]) -> f64 {
    strokes.iter().flatten().map(Segment::length).sum()
}

/// A rectangle W x H with a pen of width w and spacing s: the inset rectangle is
/// (W - w) x (H - w); n = floor((H - w) / s) + 1 passes, each W - w long, joined by n - 1
/// links of length s along its sides; one stroke. The passes are centred: the first is
/// ((H - w) - (n - 1) s) / 2 above the inset's bottom.
#[test]
fn a_rectangle_is_hatched_by_hand_counted_passes_in_one_stroke() {
    let (x, y, width, height, pen, s): (f64, f64, f64, f64, f64, f64) = (-0.2, -0.15, 0.4, 0.3, 0.01, 0.013);
    let got = strokes(&format!(
        "shape = \"fill\"\noutline = {{ shape = \"rectangle\", corner = [{x}, {y}], width = {width}, height = {height} }}\n\
         spacing = {s}\npen_width = {pen}"
    ));
    assert_eq!(got.len(), 1, "a convex outline is one stroke");
    let inner_h = height - pen;
    let n = (inner_h / s).floor() as usize + 1;
    assert_eq!(n, 23);
    let passes: Vec<&Segment> = got[0]
        .iter()
        .filter(|s| (s.start()[1] - s.end()[1]).abs() < EPS)
        .collect();
    let links: Vec<&Segment> = got[0]
        .iter()
        .filter(|s| (s.start()[0] - s.end()[0]).abs() < EPS)
        .collect();
    assert_eq!(passes.len(), n);
    assert_eq!(links.len(), n - 1);
    assert_eq!(got[0].len(), 2 * n - 1);
    let first = y + pen / 2.0 + (inner_h - (n - 1) as f64 * s) / 2.0;
    for (k, pass) in passes.iter().enumerate() {
        assert!(
            (pass.start()[1] - (first + k as f64 * s)).abs() < EPS,
            "pass {k} at {:?}",
            pass.start()
        );
        assert!((pass.length() - (width - pen)).abs() < EPS);
        let xs = [
            pass.start()[0].min(pass.end()[0]),
            pass.start()[0].max(pass.end()[0]),
        ];
        assert!((xs[0] - (x + pen / 2.0)).abs() < EPS && (xs[1] - (x + width - pen / 2.0)).abs() < EPS);
    }
    for link in &links {
        assert!((link.length() - s).abs() < EPS);
    }
    let by_hand = n as f64 * (width - pen) + (n - 1) as f64 * s;
    assert!(
        (total_length(&got) - by_hand).abs() < 1e-9,
        "{} vs {by_hand}",
        total_length(&got)
    );
    let ring = vec![rectangle_ring(x, y, width, height)];
    assert_inset(&got, &ring, pen / 2.0);
    // Every point of the inset rectangle is within s/2 of a pass (the centred layout
    // leaves less than s/2 at the top and bottom).
    let worst = coverage(&got, &ring, pen / 2.0, [x, y, x + width, y + height], 120);
    assert!(worst <= s / 2.0 + EPS, "coverage {worst} > {}", s / 2.0);
}

/// How far a point of the inset region can be from the drawn passes of a convex ring at
/// spacing `s`, passes at `angle`: half a spacing along the passes' lines, and at a corner on
/// the side where a band has no link (boustrophedon links every other band on each side),
/// the corner's apex between a pass ending on one edge, `a` below it, and the next ending on
/// the other, `s - a` above: `min(a / sin phi1, (s - a) / sin phi2)`, at most
/// `s / (sin phi1 + sin phi2)`, with `phi` the edges' angles to the passes.
fn corner_bound(ring: &[[f64; 2]], s: f64, angle: f64) -> f64 {
    let n = ring.len();
    let phi = |a: [f64; 2], b: [f64; 2]| {
        let t = (b[1] - a[1]).atan2(b[0] - a[0]) - angle;
        t.sin().abs()
    };
    (0..n)
        .map(|k| {
            let (a, b, c) = (ring[(k + n - 1) % n], ring[k], ring[(k + 1) % n]);
            s / (phi(a, b) + phi(b, c))
        })
        .fold(s / 2.0, f64::max)
}

/// Angled passes over convex outlines: one stroke each, inside the inset, covering it to
/// half a spacing, or the corner bound above.
#[test]
fn convex_outlines_fill_in_one_stroke_at_any_angle() {
    let (pen, s) = (0.004, 0.01);
    // A rectangle turned by the passes' angle: its corners are the extremes across them.
    let rect = strokes(&format!(
        "shape = \"fill\"\noutline = {{ shape = \"rectangle\", width = 0.3, height = 0.2 }}\nspacing = {s}\npen_width = {pen}\nangle_deg = 30"
    ));
    let ring = vec![rectangle_ring(0.0, 0.0, 0.3, 0.2)];
    assert_eq!(rect.len(), 1);
    assert_inset(&rect, &ring, pen / 2.0);
    let worst = coverage(&rect, &ring, pen / 2.0, [0.0, 0.0, 0.3, 0.2], 100);
    let bound = corner_bound(&ring[0], s, 30f64.to_radians());
    assert!((bound - s / (0.5 + 0.75f64.sqrt())).abs() < 1e-15);
    assert!(
        worst <= bound + EPS,
        "rotated rectangle coverage {worst} > {bound}"
    );
    // The passes run at 30 degrees, n = floor(E / s) + 1 of them for the inset's extent
    // across them E = (W - w) sin 30 + (H - w) cos 30; the links follow the edges (0 or 90).
    let extent = (0.3 - pen) * 0.5 + (0.2 - pen) * 0.75f64.sqrt();
    let mut passes = 0;
    for seg in &rect[0] {
        let (a, b) = (seg.start(), seg.end());
        let angle = (b[1] - a[1]).atan2(b[0] - a[0]).to_degrees().rem_euclid(180.0);
        if (angle - 30.0).abs() < 1e-7 {
            passes += 1;
        } else {
            assert!(
                angle.abs() < 1e-7 || (angle - 90.0).abs() < 1e-7 || (angle - 180.0).abs() < 1e-7,
                "a link at {angle}"
            );
        }
    }
    assert_eq!(passes, (extent / s).floor() as usize + 1);

    // A hexagon at 17 degrees.
    let hexagon = strokes(&format!(
        "shape = \"fill\"\noutline = {{ shape = \"polygon\", center = [0.1, 0.2], radius = 0.1, sides = 6 }}\n\
         spacing = {s}\npen_width = {pen}\nangle_deg = 17"
    ));
    let ring: Vec<[f64; 2]> = (0..6)
        .map(|k| {
            let a = (90.0 + 60.0 * k as f64).to_radians();
            [0.1 + 0.1 * a.cos(), 0.2 + 0.1 * a.sin()]
        })
        .collect();
    assert_eq!(hexagon.len(), 1);
    assert_inset(&hexagon, std::slice::from_ref(&ring), pen / 2.0);
    let bound = corner_bound(&ring, s, 17f64.to_radians());
    let worst = coverage(&hexagon, &[ring], pen / 2.0, [0.0, 0.1, 0.2, 0.3], 100);
    assert!(worst <= bound + EPS, "hexagon coverage {worst} > {bound}");

    // A circle: passes end on the circle of radius R - w/2 (exactly: no polygon).
    let (radius, c) = (0.05, [0.3, -0.1]);
    let circle = strokes(&format!(
        "shape = \"fill\"\noutline = {{ shape = \"circle\", center = [{}, {}], radius = {radius} }}\n\
         spacing = {s}\npen_width = {pen}\nangle_deg = 40",
        c[0], c[1]
    ));
    assert_eq!(circle.len(), 1);
    let mut on_circle = 0;
    for p in points(&circle, 20) {
        let rho = (p[0] - c[0]).hypot(p[1] - c[1]);
        assert!(rho <= radius - pen / 2.0 + EPS, "{p:?} at {rho}");
        if (rho - (radius - pen / 2.0)).abs() < EPS {
            on_circle += 1;
        }
    }
    // n = floor(2 (R - w/2) / s) + 1 chords, every end on the inset circle.
    let n = (2.0 * (radius - pen / 2.0) / s).floor() as usize + 1;
    let at_40 = |seg: &&Segment| {
        let (a, b) = (seg.start(), seg.end());
        matches!(seg, Segment::Line { .. })
            && ((b[1] - a[1]).atan2(b[0] - a[0]).to_degrees().rem_euclid(180.0) - 40.0).abs() < 1e-7
    };
    let chords = circle[0].iter().filter(at_40).count();
    assert_eq!(chords, n, "{chords} chords of {n}");
    assert!(on_circle >= 2 * chords);
}

/// A U (opening upwards) with horizontal passes: the bottom and one arm are one stroke (the
/// links climb the arm's outer side), the other arm a second. Its arms' inner corners are
/// reflex: there the inset is rounded, and the checks of inside and edge distance hold
/// there too.
#[test]
fn a_u_shape_takes_two_strokes_and_stays_inside() {
    let (pen, s) = (0.006, 0.01);
    let u = vec![
        [0.0, 0.0],
        [0.3, 0.0],
        [0.3, 0.3],
        [0.2, 0.3],
        [0.2, 0.1],
        [0.1, 0.1],
        [0.1, 0.3],
        [0.0, 0.3],
    ];
    let points_text: Vec<String> = u.iter().map(|p| format!("[{}, {}]", p[0], p[1])).collect();
    let got = strokes(&format!(
        "shape = \"fill\"\noutline = {{ shape = \"polyline\", closed = true, points = [{}] }}\nspacing = {s}\npen_width = {pen}",
        points_text.join(", ")
    ));
    assert_eq!(got.len(), 2, "a U is two strokes");
    let rings = vec![u];
    assert_inset(&got, &rings, pen / 2.0);
    let worst = coverage(&got, &rings, pen / 2.0, [0.0, 0.0, 0.3, 0.3], 120);
    assert!(worst <= s / 2.0 + EPS, "U coverage {worst}");
}

/// A square with a square hole (an outline and a hole, even-odd): below and above the hole
/// the passes span the square; beside it they split in two columns. One sweep takes the
/// bottom, one column and the top; the other column is the second stroke.
#[test]
fn a_holed_square_takes_two_strokes_and_keeps_off_the_hole() {
    let (pen, s) = (0.008, 0.01);
    let got = strokes(&format!(
        "shape = \"fill\"\noutline = {{ shape = \"rectangle\", width = 0.3, height = 0.3 }}\n\
         holes = [{{ shape = \"rectangle\", corner = [0.1, 0.1], width = 0.1, height = 0.1 }}]\nspacing = {s}\npen_width = {pen}"
    ));
    assert_eq!(got.len(), 2);
    let rings = vec![
        rectangle_ring(0.0, 0.0, 0.3, 0.3),
        rectangle_ring(0.1, 0.1, 0.1, 0.1),
    ];
    assert_inset(&got, &rings, pen / 2.0);
    let worst = coverage(&got, &rings, pen / 2.0, [0.0, 0.0, 0.3, 0.3], 120);
    assert!(worst <= s / 2.0 + EPS, "holed coverage {worst}");
    // A circular hole is kept off by the pen radius from the true circle (its polygon
    // encloses the circle).
    let disk = strokes(&format!(
        "shape = \"fill\"\noutline = {{ shape = \"rectangle\", width = 0.3, height = 0.3 }}\n\
         holes = [{{ shape = \"circle\", center = [0.15, 0.15], radius = 0.05 }}]\nspacing = {s}\npen_width = {pen}\nangle_deg = 45"
    ));
    for p in points(&disk, 40) {
        assert!(
            (p[0] - 0.15).hypot(p[1] - 0.15) >= 0.05 + pen / 2.0 - EPS,
            "{p:?} in the hole's band"
        );
    }
}

/// Depth of `p` below the rectangle's edges (for points inside).
fn depth_in_rectangle(p: [f64; 2], x: f64, y: f64, w: f64, h: f64) -> f64 {
    (p[0] - x).min(x + w - p[0]).min(p[1] - y).min(y + h - p[1])
}

/// A spiral of a rectangle: loops at depths r, r + s, ... below the outline, the last at
/// max(r, H/2 - s/2); one stroke. It covers the inset to s/2 along the edges; at a corner
/// of interior angle theta the loops' corners lie on its bisector s / sin(theta/2) apart, so
/// the point midway is s / (2 sin(theta/2)) from both: s / sqrt(2) for a rectangle.
#[test]
fn a_spiral_has_loops_a_spacing_apart() {
    let (x, y, w, h, pen, s) = (0.0, 0.0, 0.4, 0.3, 0.01, 0.02);
    let got = strokes(&format!(
        "shape = \"fill\"\npattern = \"spiral\"\noutline = {{ shape = \"rectangle\", width = {w}, height = {h} }}\n\
         spacing = {s}\npen_width = {pen}"
    ));
    assert_eq!(got.len(), 1);
    let ring = vec![rectangle_ring(x, y, w, h)];
    assert_inset(&got, &ring, pen / 2.0);
    // A loop's edges keep one depth along their length; links change depth.
    let mut depths: Vec<f64> = Vec::new();
    for seg in &got[0] {
        let d = |t: f64| depth_in_rectangle(seg.at(seg.length() * t).position, x, y, w, h);
        let level = (d(0.0) - d(0.5)).abs() < EPS && (d(1.0) - d(0.5)).abs() < EPS;
        if level && !depths.iter().any(|&e| (e - d(0.5)).abs() < 1e-7) {
            depths.push(d(0.5));
        }
    }
    depths.sort_by(f64::total_cmp);
    let r = pen / 2.0;
    let last = (h / 2.0 - s / 2.0).max(r);
    let regular = ((last - r) / s).ceil() as usize;
    assert_eq!(depths.len(), regular + 1, "{depths:?}");
    for (k, d) in depths[..regular].iter().enumerate() {
        assert!((d - (r + k as f64 * s)).abs() < EPS, "loop {k} at depth {d}");
    }
    assert!((depths[regular] - last).abs() < EPS);
    let worst = coverage(&got, &ring, r, [x, y, x + w, y + h], 120);
    assert!(worst <= s / 2f64.sqrt() + EPS, "spiral coverage {worst}");

    // A circle's spiral: arcs of radius R - r - k s, the last s/2, joined by radial links.
    let radius = 0.1;
    let circle = strokes(&format!(
        "shape = \"fill\"\npattern = \"spiral\"\noutline = {{ shape = \"circle\", radius = {radius} }}\nspacing = {s}\npen_width = {pen}"
    ));
    let radii: Vec<f64> = circle[0]
        .iter()
        .filter_map(|seg| match *seg {
            Segment::Arc { radius, .. } => Some(radius),
            _ => None,
        })
        .collect();
    let count = ((radius - r - s / 2.0) / s).ceil() as usize;
    assert_eq!(radii.len(), count + 1);
    for (k, rho) in radii[..count].iter().enumerate() {
        assert!((rho - (radius - r - k as f64 * s)).abs() < EPS);
    }
    assert!((radii[count] - s / 2.0).abs() < EPS);
    for seg in circle[0].iter().filter(|seg| matches!(seg, Segment::Line { .. })) {
        assert!(seg.length() <= s + EPS, "a link of {}", seg.length());
    }
}

/// Bad fills are refused with the key at fault.
#[test]
fn bad_fills_name_their_key() {
    let rect = "outline = { shape = \"rectangle\", width = 0.3, height = 0.2 }";
    let cases = [
        (format!("shape = \"fill\"\n{rect}\nspacing = 0"), vec!["shapes[0].spacing", "> 0"]),
        (format!("shape = \"fill\"\n{rect}\nspacing = 1e-9"), vec!["shapes[0].spacing", "100000"]),
        (format!("shape = \"fill\"\n{rect}\npen_width = -1"), vec!["shapes[0].pen_width", "> 0"]),
        (format!("shape = \"fill\"\n{rect}\npen_width = 0.25"), vec!["shapes[0].pen_width", "does not fit"]),
        (format!("shape = \"fill\"\n{rect}\npattern = \"zigzag\""), vec!["zigzag", "lines", "spiral"]),
        (format!("shape = \"fill\"\n{rect}\nspcing = 0.01"), vec!["spcing"]),
        ("shape = \"fill\"\noutline = { shape = \"rectangle\", widht = 0.3, height = 0.2 }".into(), vec!["outline", "widht"]),
        ("shape = \"fill\"\noutline = { shape = \"line\", to = [1, 0], from = [0, 0] }".into(), vec!["shapes[0].outline", "closed shape", "line"]),
        ("shape = \"fill\"\noutline = { shape = \"polyline\", points = [[0, 0], [1, 0], [1, 1]] }".into(), vec!["shapes[0].outline.closed", "closed = true"]),
        ("shape = \"fill\"\noutline = { shape = \"circle\", radius = -1 }".into(), vec!["shapes[0].outline.radius"]),
        (
            "shape = \"fill\"\npattern = \"spiral\"\noutline = { shape = \"polyline\", closed = true, points = [[0, 0], [0.3, 0], [0.3, 0.3], [0.2, 0.3], [0.2, 0.1], [0.1, 0.1], [0.1, 0.3], [0, 0.3]] }".into(),
            vec!["shapes[0].pattern", "convex", "lines"],
        ),
        (format!("shape = \"fill\"\n{rect}\npattern = \"spiral\"\nholes = [{{ shape = \"circle\", center = [0.15, 0.1], radius = 0.01 }}]"), vec!["shapes[0].pattern", "holes"]),
        ("shape = \"fill\"\nspacing = 0.01".into(), vec!["outline"]),
    ];
    for (text, words) in cases {
        let message = error(&text);
        for word in words {
            assert!(message.contains(word), "{text:?}: {message:?} lacks {word:?}");
        }
    }
}

/// Fill strokes go through stroke order and pen-up moves like any others: two fills apart
/// are two strokes joined by a pen-up move; the drawn length is the fills' own.
#[test]
fn fills_join_the_stroke_order_and_pen_up_moves() {
    let a = shape("shape = \"fill\"\noutline = { shape = \"rectangle\", width = 0.1, height = 0.1 }\nspacing = 0.01\npen_width = 0.01");
    let b = shape(
        "shape = \"fill\"\noutline = { shape = \"rectangle\", corner = [0.2, 0.0], width = 0.1, height = 0.1 }\nspacing = 0.01\npen_width = 0.01",
    );
    let own = total_length(&a.strokes("a").unwrap()) + total_length(&b.strokes("b").unwrap());
    for order in [Order::File, Order::Shortest] {
        let moves = PenUpMoves {
            order,
            start: PenStart::FirstStroke,
            ..PenUpMoves::default()
        };
        let path = Path::plan(&[a.clone(), b.clone()], [0.0, 0.0], 1.0, &moves).unwrap();
        assert_eq!(path.stroke_count(), 2);
        assert!((path.drawn_length() - own).abs() < 1e-12);
        assert!(path.pen_up_travel() > 0.1 - 0.01 - EPS);
    }
}

/// An SVG's filled paths are hatched inside (even-odd, a hole left out), its stroked-only
/// paths only drawn; the outlines stay as they were.
#[test]
fn svg_fill_hatches_filled_paths_only() {
    let dir = std::env::temp_dir().join(format!("scriber-fill-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("fills.svg");
    // 100 x 100 px drawn 0.1 m wide: 1 px = 1 mm, centred at the origin, y flipped.
    std::fs::write(
        &file,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="100" height="100">
             <path id="ring" fill-rule="evenodd" d="M0 0 H100 V60 H0 Z M20 20 H80 V40 H20 Z" fill="black"/>
             <path d="M0 100 H100" stroke="black" fill="none"/></svg>"#,
    )
    .unwrap();
    let svg = |fill: &str| {
        shape(&format!(
            "shape = \"svg\"\nfile = {:?}\nwidth = 0.1\n{fill}",
            file.display().to_string()
        ))
    };
    let plain = svg("").strokes("shapes[0]").unwrap();
    assert_eq!(plain.len(), 3, "two subpaths and a line");
    let filled = svg("fill = { spacing = 0.004, pen_width = 0.002 }")
        .strokes("shapes[0]")
        .unwrap();
    assert_eq!(&filled[..3], &plain[..], "the outlines come first, unchanged");
    let hatch = &filled[3..];
    assert_eq!(
        hatch.len(),
        2,
        "the ring is two strokes: below and above the hole"
    );
    // Wall coordinates: the ring spans x in [-0.05, 0.05], y in [-0.01, 0.05] (y up), the
    // hole x in [-0.03, 0.03], y in [0.01, 0.03].
    let rings = vec![
        rectangle_ring(-0.05, -0.01, 0.1, 0.06),
        rectangle_ring(-0.03, 0.01, 0.06, 0.02),
    ];
    assert_inset(hatch, &rings, 0.001 - 1e-6);
    let worst = coverage(hatch, &rings, 0.001 + 1e-6, [-0.05, -0.01, 0.05, 0.05], 100);
    assert!(worst <= 0.002 + 1e-6, "svg coverage {worst}");
    assert!(svg("fill = true").strokes("shapes[0]").unwrap().len() > 3);
    assert_eq!(svg("fill = false").strokes("shapes[0]").unwrap(), plain);
    let bad = svg("fill = { spacing = 0 }")
        .strokes("shapes[0]")
        .unwrap_err()
        .to_string();
    assert!(bad.contains("shapes[0].fill.spacing"), "{bad}");
    let spiral = svg("fill = { pattern = \"spiral\" }")
        .strokes("shapes[0]")
        .unwrap_err()
        .to_string();
    assert!(
        spiral.contains("shapes[0].fill.pattern") && spiral.contains("path \"ring\""),
        "{spiral}"
    );
    let unknown = error("shape = \"svg\"\nfile = \"x.svg\"\nwidth = 0.1\nfill = { spasing = 0.01 }");
    assert!(
        unknown.contains("fill") && unknown.contains("spasing"),
        "{unknown}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
