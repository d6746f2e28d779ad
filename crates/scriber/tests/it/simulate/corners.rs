//! Motion through corners (`timing.corners = "blend"`) in a full run: a 64-chord circle on a
//! UR5e whiteboard, pressing 5 N, with full dynamics.

use scriber::task::scenario::{Override, Scenario};
use scriber::task::simulate::simulate;
use std::ops::ControlFlow;
use std::path::Path;

const CIRCLE: &str = r#"
name = "circle-64"
robot = "ur5e"
dynamics = "full"
[start]
on_wall = true
guess_deg = [0, -100, 100, -90, -90, 0]
[wall]
point = [-0.55, -0.13, 0.45]
normal = [1.0, 0.0, 0.0]
up = [0.0, 0.0, 1.0]
[[drawing.shapes]]
shape = "polygon"
radius = 0.05
sides = 64
[timing]
speed = 0.05
acceleration = 0.5
rate = 500
corners = "blend"
[contact]
force = 5.0
[solver]
method = "closed-loop"
position_gain = 20.0
orientation_gain = 20.0
tracking_tolerance = 0.0005
"#;

fn scenario(corners: &str) -> Scenario {
    let set = [Override::parse(&format!("timing.corners={corners:?}")).unwrap()];
    Scenario::from_str_with(CIRCLE, "circle-64.toml", Path::new("."), "circle-64", &set).unwrap()
}

/// Distance from `p` to the segment from `a` to `b`.
fn to_segment(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let u = (((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / (dx * dx + dy * dy)).clamp(0.0, 1.0);
    (p[0] - a[0] - u * dx).hypot(p[1] - a[1] - u * dy)
}

/// Blended, the circle is drawn without stopping: one ramp up, one down, the run as long as
/// its length at the speed plus a ramp (half the time of stopping at every chord), within
/// 5% of the polygon's own length / speed plus the ramp; the traced path stays within the
/// 0.1 mm corner tolerance of the 64 chords (measured: every point's distance to the
/// nearest chord); the arm follows it within the tracking tolerance, with no warning and
/// every limit met.
#[test]
fn a_64_chord_circle_is_drawn_without_stopping() {
    let blend = scenario("blend");
    let stop = scenario("stop");
    let (run_blend, run_stop) = (
        simulate(&blend.task, |_| ControlFlow::Continue(())).unwrap(),
        simulate(&stop.task, |_| ControlFlow::Continue(())).unwrap(),
    );
    let length = blend.task.path.length();
    let expected = length / 0.05 + 0.05 / 0.5;
    let duration = blend.task.schedule.duration();
    assert!(
        (duration - expected).abs() < 1e-9 * expected,
        "{duration} vs {expected}"
    );
    let chords = stop.task.path.length();
    assert!((duration / (chords / 0.05 + 0.05 / 0.5) - 1.0).abs() < 0.05);
    assert!(
        run_stop.duration > 1.9 * run_blend.duration,
        "{} {}",
        run_stop.duration,
        run_blend.duration
    );

    let vertices: Vec<[f64; 2]> = stop.task.path.segments.iter().map(|s| s.start()).collect();
    let worst = blend
        .task
        .path
        .polyline(20)
        .into_iter()
        .map(|p| {
            (0..vertices.len())
                .map(|i| to_segment(p, vertices[i], vertices[(i + 1) % vertices.len()]))
                .fold(f64::INFINITY, f64::min)
        })
        .fold(0.0, f64::max);
    assert!(worst <= 1e-4 * (1.0 + 1e-9), "{worst}");

    assert!(
        run_blend.max_tracking_error < 0.0005,
        "{}",
        run_blend.max_tracking_error
    );
    assert!(run_blend.violations.is_empty(), "{:?}", run_blend.violations);
    assert!(
        run_blend.all_warnings().is_empty(),
        "{:?}",
        run_blend.all_warnings()
    );
}
