//! Drawings of several strokes: pen-up moves, contact only with the pen down, stroke order,
//! and the scenario keys that control them.

use scriber::task::drawing::{Path, PenUpMoves, Segment, Shape};
use scriber::task::order::{Order, PenStart};
use scriber::task::scenario::Scenario;
use scriber::task::simulate::simulate;
use scriber::task::summary::Summary;
use std::ops::ControlFlow;
use std::path::Path as FsPath;

fn parse(text: &str) -> Scenario {
    Scenario::from_str(text, "strokes.toml", FsPath::new("."), "strokes").unwrap()
}

fn parse_err(text: &str) -> String {
    Scenario::from_str(text, "strokes.toml", FsPath::new("."), "strokes")
        .unwrap_err()
        .to_string()
}

/// A UR5e drawing two squares 6 cm apart and a line, IK start, closed loop.
const TWO_SQUARES: &str = r#"
robot = "ur5e"
dynamics = "DYNAMICS"
[start]
on_wall = true
guess_deg = [0, -100, 100, -90, -90, 0]
[wall]
point = [-0.55, -0.13, 0.45]
[drawing]
clearance = 0.015
order = "ORDER"
[[drawing.shapes]]
shape = "rectangle"
corner = [0.0, 0.0]
width = 0.04
height = 0.04
[[drawing.shapes]]
shape = "line"
from = [0.2, 0.0]
to = [0.1, 0.0]
[[drawing.shapes]]
shape = "rectangle"
corner = [0.1, 0.0]
width = 0.04
height = 0.04
[timing]
speed = 0.05
acceleration = 0.25
rate = 250.0
travel_speed = 0.1
[contact]
force = 8.0
friction = 0.3
[solver]
position_gain = 20.0
orientation_gain = 20.0
"#;

fn two_squares(dynamics: &str, order: &str) -> Scenario {
    parse(&TWO_SQUARES.replace("DYNAMICS", dynamics).replace("ORDER", order))
}

struct Row {
    pen_down: bool,
    stroke: usize,
    wrench: [f64; 6],
    tau: Vec<f64>,
    gravity: Vec<f64>,
    contact: Vec<f64>,
    wall_distance: f64,
    ideal_wall_distance: f64,
    tracking_error: f64,
}

fn rows(scenario: &Scenario) -> (Vec<Row>, Summary) {
    let wall = &scenario.task.wall;
    let mut out = Vec::new();
    let summary = simulate(&scenario.task, |s| {
        out.push(Row {
            pen_down: s.pen_down,
            stroke: s.stroke,
            wrench: s.wrench,
            tau: s.tau.to_vec(),
            gravity: s.tau_gravity.to_vec(),
            contact: s.tau_contact.to_vec(),
            wall_distance: wall.distance(&s.tcp),
            ideal_wall_distance: wall.distance(&s.ideal),
            tracking_error: s.tracking_error,
        });
        ControlFlow::Continue(())
    })
    .unwrap();
    (out, summary)
}

/// With the pen up the wall applies nothing: the wrench and the contact torque are exactly
/// zero, and a quasi-static torque is exactly gravity. With the pen down it presses 8 N.
#[test]
fn no_contact_torque_while_the_pen_is_up() {
    let scenario = two_squares("quasi-static", "file");
    let (rows, summary) = rows(&scenario);
    let up: Vec<&Row> = rows.iter().filter(|r| !r.pen_down).collect();
    let down: Vec<&Row> = rows.iter().filter(|r| r.pen_down).collect();
    assert!(
        up.len() > 100 && down.len() > 100,
        "{} up, {} down",
        up.len(),
        down.len()
    );
    for r in &up {
        assert_eq!(r.wrench, [0.0; 6]);
        assert!(r.contact.iter().all(|&c| c == 0.0), "{:?}", r.contact);
        assert_eq!(r.tau, r.gravity);
    }
    for r in &down {
        // |F| = f sqrt(1 + mu^2) while moving (friction), f at rest.
        let f = r.wrench[..3].iter().map(|v| v * v).sum::<f64>().sqrt();
        assert!(
            f >= 8.0 - 1e-12 && f <= 8.0 * (1.0f64 + 0.09).sqrt() + 1e-12,
            "{f}"
        );
        assert!(r.contact.iter().any(|&c| c.abs() > 1e-3));
    }
    // Two strokes: square 1; the line and square 2, which starts where the line ends.
    assert_eq!(summary.strokes, 2);
    let strokes: Vec<usize> = rows.iter().map(|r| r.stroke).collect();
    assert_eq!(strokes.first(), Some(&1));
    assert_eq!(strokes.last(), Some(&2));
    assert!(strokes.windows(2).all(|w| w[1] == w[0] || w[1] == w[0] + 1));
}

/// Mid-travel the pen is at the clearance above the wall: the ideal path exactly (up to
/// round-off of the base-frame transform), the TCP within the tracking error; the tracking
/// error stays small over the lifts, so the TCP really leaves the wall. Full dynamics.
#[test]
fn the_pen_travels_at_the_clearance_height() {
    let scenario = two_squares("full", "file");
    let (rows, summary) = rows(&scenario);
    let max_height = rows
        .iter()
        .map(|r| r.ideal_wall_distance)
        .fold(f64::NEG_INFINITY, f64::max);
    assert!((max_height - 0.015).abs() < 1e-12, "{max_height}");
    let cruising: Vec<&Row> = rows
        .iter()
        .filter(|r| (r.ideal_wall_distance - 0.015).abs() < 1e-12)
        .collect();
    assert!(cruising.len() > 50);
    for r in &cruising {
        assert!(!r.pen_down);
        assert!((r.wall_distance - 0.015).abs() <= r.tracking_error + 1e-12);
    }
    assert!(
        summary.max_tracking_error < 2e-4,
        "{}",
        summary.max_tracking_error
    );
    // While drawing, the pen stays on the wall.
    assert!(summary.max_wall_distance < 2e-4, "{}", summary.max_wall_distance);
    // Both squares are closed strokes: the closure error is each square's own gap.
    assert!(summary.closed_path);
    assert!(summary.closure_error < 2e-4, "{}", summary.closure_error);
}

/// Pen-up travel by hand. Square 1 starts and ends at (0, 0); the line runs from (0.2, 0)
/// to (0.1, 0), where square 2 starts and ends: line and square 2 are one stroke. File
/// order: 0.2 m to reach the line. Shortest: that stroke reversed (square 2 backwards, then
/// the line out to (0.2, 0)), 0.1 m (square 1 stays first: the IK start puts the pen there).
#[test]
fn shortest_order_against_file_order() {
    let file = two_squares("quasi-static", "file");
    let shortest = two_squares("quasi-static", "shortest");
    let travel = |s: &Scenario| s.task.path.pen_up_travel();
    assert!((travel(&file) - 0.2).abs() < 1e-12, "{}", travel(&file));
    assert!((file.task.path.file_order_travel - 0.2).abs() < 1e-12);
    assert!((travel(&shortest) - 0.1).abs() < 1e-12, "{}", travel(&shortest));
    assert!((shortest.task.path.file_order_travel - 0.2).abs() < 1e-12);
    assert_eq!(shortest.task.path.stroke_count(), 2);
    let end = shortest.task.path.segments.last().unwrap().end();
    assert!((end[0] - 0.2).abs() < 1e-15 && end[1].abs() < 1e-15, "{end:?}");
    let (_, summary) = rows(&shortest);
    assert!((summary.pen_up_travel - 0.1).abs() < 1e-12);
    assert!((summary.file_order_travel - 0.2).abs() < 1e-12);
}

/// Per-segment timing: pen-up moves take their length over the drawing's mean speed and
/// are sampled at its mean rate, unless `travel_speed` / `travel_rate` say otherwise.
#[test]
fn per_segment_timing_of_pen_up_moves() {
    let lines = |extra: &str| {
        format!(
            "[[drawing.shapes]]\nshape = \"line\"\nfrom = [0.0, 0.0]\nto = [0.1, 0.0]\n\
             [[drawing.shapes]]\nshape = \"line\"\nfrom = [0.1, 0.05]\nto = [0.0, 0.05]\n\
             [drawing]\norder = \"file\"\nclearance = 0.01\n\
             [timing]\nsegment_duration = 10.0\nsamples_per_segment = 200\n{extra}"
        )
    };
    let s = parse(&lines(""));
    let segments = &s.task.schedule.segments;
    assert_eq!(segments.len(), 5);
    // Mean speed 0.2 m / 20 s = 0.01 m/s; mean rate 400 / 20 s = 20 Hz.
    let lift = &segments[1];
    assert!((lift.duration - 1.0).abs() < 1e-12);
    assert_eq!(lift.steps, 20);
    let travel = &segments[2];
    assert!((travel.duration - 5.0).abs() < 1e-12);
    assert_eq!(travel.steps, 100);
    let s = parse(&lines("travel_speed = 0.05\ntravel_rate = 100.0\n"));
    let travel = &s.task.schedule.segments[2];
    assert!((travel.duration - 1.0).abs() < 1e-12);
    assert_eq!(travel.steps, 100);
    // The drawn segments keep their per-segment timing.
    assert_eq!(s.task.schedule.segments[4].duration, 10.0);
    assert_eq!(s.task.schedule.segments[4].steps, 200);
}

#[test]
fn bad_drawing_and_travel_keys_name_the_field() {
    let err = parse_err("[drawing]\norder = \"random\"\n");
    assert!(err.contains("drawing.order") && err.contains("shortest"), "{err}");
    let err = parse_err("[drawing]\nclearance = 0.0\n");
    assert!(err.contains("drawing.clearance"), "{err}");
    let err = parse_err("[timing]\ntravel_speed = -1.0\n");
    assert!(err.contains("timing.travel_speed"), "{err}");
    let err = parse_err("[timing]\nspeed = 0.01\ntravel_rate = 10.0\n");
    assert!(err.contains("timing.travel_rate"), "{err}");
    let err = parse_err("[[drawing.shapes]]\nshape = \"circle\"\nradius = 0.01\nclosewise = true\n");
    assert!(err.contains("closewise"), "{err}");
}

/// Start joints with a wall point away from the drawing: the pen, on the wall, travels to
/// the nearest stroke first. Here the pen starts at the report's tip, on the wall, with
/// the drawing 5 cm to its right: two lines, the far one first in the file.
#[test]
fn a_pen_starting_away_from_the_drawing_travels_to_the_nearest_stroke() {
    let report = Scenario::report();
    let tip = report.task.wall.point;
    let text = format!(
        "robot = \"ur3-report\"\n[start]\njoints_deg = [0, 0, 90, -90, 0, 0]\n\
         [wall]\npoint = [{}, {}, {}]\n\
         [[drawing.shapes]]\nshape = \"line\"\nfrom = [0.10, 0.0]\nto = [0.12, 0.0]\n\
         [[drawing.shapes]]\nshape = \"line\"\nfrom = [0.07, 0.0]\nto = [0.05, 0.0]\n\
         [timing]\nsegment_duration = 4.0\nsamples_per_segment = 100\n",
        tip.x, tip.y, tip.z
    );
    let s = parse(&text);
    assert!(s.notes.iter().any(|n| n.contains("pen-up move")), "{:?}", s.notes);
    let path = &s.task.path;
    assert!(!path.segments[0].pen_down());
    // 0.05 to the near line (reversed: enter at 0.05), then 0.07 -> 0.10.
    assert!(
        (path.pen_up_travel() - 0.08).abs() < 1e-12,
        "{}",
        path.pen_up_travel()
    );
    // File order: 0.10 to the far line, then 0.12 -> 0.07.
    assert!((path.file_order_travel - 0.15).abs() < 1e-12);
    // A tip off the wall is an error naming the start.
    let off = text.replace(
        &format!("point = [{}", tip.x),
        &format!("point = [{}", tip.x - 0.01),
    );
    let err = parse_err(&off);
    assert!(err.contains("start") && err.contains("off the wall"), "{err}");
}

/// The library's Shape is the file format: old keys and defaults (circle and polygon start
/// at 90 degrees, an arch's height is its radius) read as before.
#[test]
fn shapes_read_with_their_defaults() {
    let text = "[[drawing.shapes]]\nshape = \"arch\"\nradius = 0.05\n";
    let s = parse(text);
    let expected = Path::from_shapes(
        &[Shape::Arch {
            center: [0.0, 0.0],
            radius: 0.05,
            height: Some(0.05),
        }],
        [0.0, 0.0],
        1.0,
    )
    .unwrap();
    assert_eq!(s.task.path, expected);
    let text = "[[drawing.shapes]]\nshape = \"polygon\"\nradius = 0.05\nsides = 4\n";
    let s = parse(text);
    let first = s.task.path.segments[0].start();
    assert!(
        first[0].abs() < 1e-15 && (first[1] - 0.05).abs() < 1e-15,
        "{first:?}"
    );
}

/// Strokes of a library caller: `Path::from_strokes` with a pen start point.
#[test]
fn from_strokes_starts_with_a_pen_up_move_from_the_pen() {
    let line = |a: [f64; 2], b: [f64; 2]| vec![Segment::Line { start: a, end: b }];
    let path = Path::from_strokes(
        vec![line([0.0, 0.0], [0.1, 0.0])],
        &PenUpMoves {
            clearance: 0.01,
            order: Order::Shortest,
            start: PenStart::At([0.3, 0.0]),
        },
    )
    .unwrap();
    // Lift, travel 0.2 to the line's end (it is nearer), lower, the line reversed.
    assert_eq!(path.segments.len(), 4);
    assert!((path.pen_up_travel() - 0.2).abs() < 1e-15);
    assert_eq!(path.segments[3].start(), [0.1, 0.0]);
}

/// `text` and `svg` shapes give one stroke a glyph stroke and a subpath: "HI" is 3 + 1
/// strokes in the Hershey font, `examples/logo.svg` has 6 subpaths; the file is found
/// relative to the scenario's folder, and the order is never longer than the file's.
#[test]
fn text_and_svg_shapes_give_their_strokes() {
    let examples = FsPath::new(env!("CARGO_MANIFEST_DIR")).join("../../examples");
    let text = "[[drawing.shapes]]\nshape = \"text\"\ntext = \"HI\"\nheight = 0.04\n\
                [[drawing.shapes]]\nshape = \"svg\"\nfile = \"logo.svg\"\nwidth = 0.1\ncenter = [0.15, 0.0]\n\
                [timing]\nsegment_duration = 1.0\nsamples_per_segment = 20\n";
    let s = Scenario::from_str(text, "shapes.toml", &examples, "shapes").unwrap();
    let path = &s.task.path;
    assert_eq!(path.stroke_count(), 10);
    assert!(path.pen_up_travel() <= path.file_order_travel + 1e-12);
    // A missing SVG names the shape and the file.
    let missing = text.replace("logo.svg", "no-such.svg");
    let err = Scenario::from_str(&missing, "shapes.toml", &examples, "shapes")
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("drawing.shapes[1].file") && err.contains("no-such.svg"),
        "{err}"
    );
}
