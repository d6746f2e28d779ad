//! `--set KEY=VALUE`: a scenario with overrides is the scenario of the file edited by hand,
//! values are typed as the file types them, and errors name the override that caused them
//! (or, for any other key, its place in the file).

use scriber::task::scenario::{Override, Scenario};
use scriber::task::simulate::simulate;
use std::ops::ControlFlow;
use std::path::{Path, PathBuf};

fn examples() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples")
}

fn text(name: &str) -> String {
    std::fs::read_to_string(examples().join(name)).unwrap()
}

fn load(text: &str, sets: &[&str]) -> scriber::error::Result<Scenario> {
    let overrides: Vec<Override> = sets.iter().map(|s| Override::parse(s).unwrap()).collect();
    Scenario::from_str_with(text, "board.toml", &examples(), "board", &overrides)
}

fn error(text: &str, sets: &[&str]) -> String {
    load(text, sets).expect_err("an error").to_string()
}

/// The same overrides written into the file by hand give the same task and, run, the same
/// summary: a float set by an integer, an array element, a whole array, a bare-word string,
/// a key the file leaves out, a key of the second `[[drawing.shapes]]`.
#[test]
fn overrides_give_the_scenario_of_the_file_edited_by_hand() {
    let original = text("whiteboard-ur5e.toml");
    let sets = [
        "contact.force=20",
        "wall.point[2]=0.5",
        "wall.up=[0, 0, 1]",
        "robot=ur10e",
        "timing.rate=100",
        "drawing.shapes[1].sides=6",
        "solver.tracking_tolerance=0.001",
    ];
    let by_hand = original
        .replace("force = 8.0", "force = 20.0")
        .replace("point = [-0.55, -0.13, 0.45]", "point = [-0.55, -0.13, 0.5]")
        .replace("robot = \"ur5e\"", "robot = \"ur10e\"")
        .replace("rate = 200.0", "rate = 100.0")
        .replace("sides = 5", "sides = 6")
        .replace("tracking_tolerance = 0.0005", "tracking_tolerance = 0.001");
    for (changed, what) in [
        ("force = 20.0", "force"),
        ("0.13, 0.5]", "point"),
        ("\"ur10e\"", "robot"),
        ("rate = 100.0", "rate"),
        ("sides = 6", "sides"),
        ("tolerance = 0.001", "tolerance"),
    ] {
        assert!(by_hand.contains(changed), "{what} not edited");
    }
    let set = load(&original, &sets).unwrap();
    let edited = load(&by_hand, &[]).unwrap();
    assert_eq!(format!("{:?}", set.task), format!("{:?}", edited.task));
    let run = |s: &Scenario| simulate(&s.task, |_| ControlFlow::Continue(())).unwrap();
    assert_eq!(run(&set), run(&edited));
    // Later overrides win.
    let twice = load(&original, &["contact.force=3", "contact.force=4"]).unwrap();
    assert_eq!(twice.task.contact.force, 4.0);
}

/// An error about an overridden key names the override, not a place in the file; an error
/// about any other key keeps the file's line and column; a step that does not fit the file
/// says what the file has.
#[test]
fn override_errors_name_the_override_and_file_errors_keep_their_place() {
    let original = text("whiteboard-ur5e.toml");
    let message = error(&original, &["contact.force=-3"]);
    assert!(
        message.starts_with("--set contact.force=-3: contact.force: "),
        "{message}"
    );
    assert!(!message.contains("board.toml"), "{message}");
    let message = error(&original, &["contact.frce=3"]);
    assert!(message.starts_with("--set contact.frce=3: "), "{message}");
    assert!(message.contains("unknown field `frce`"), "{message}");
    let message = error(&original, &["contact.force=abc"]);
    assert!(
        message.starts_with("--set contact.force=abc: contact.force: invalid type"),
        "{message}"
    );
    let message = error(&original, &["wall.point[0]=-550"]);
    assert!(
        message.starts_with("--set wall.point[0]=-550: wall.point: out of reach"),
        "{message}"
    );
    let message = error(&original, &["wall.point[3]=1"]);
    assert!(
        message.contains("--set wall.point[3]=1: `wall.point` has 3 elements: indices 0 to 2"),
        "{message}"
    );
    let message = error(&original, &["drawing.shapes[2].radius=1"]);
    assert!(
        message.contains("`drawing.shapes` has 2 tables: indices 0 to 1"),
        "{message}"
    );
    let message = error(&original, &["start.guess_deg[0].x=1"]);
    assert!(
        message.contains("`start.guess_deg[0]` is not a table"),
        "{message}"
    );
    // A bad key the override does not touch: placed in the file, at the key's line.
    let bad = original.replace("radius = 0.08\nstart_deg = 90", "radius = -0.08\nstart_deg = 90");
    assert_ne!(bad, original);
    let line = 1 + bad.lines().position(|l| l.starts_with("radius = -0.08")).unwrap();
    let message = error(&bad, &["contact.force=20"]);
    assert!(
        message.starts_with(&format!("board.toml:{line}:10: drawing.shapes[0].radius")),
        "{message}"
    );
    // Not KEY=VALUE, or not a key path.
    for (arg, needle) in [
        ("contact.force", "expected KEY=VALUE"),
        ("contact..force=1", "is not a key path"),
        ("wall.point[x]=1", "is not a key path"),
    ] {
        let message = Override::parse(arg).unwrap_err().to_string();
        assert!(message.contains(needle), "{arg}: {message}");
    }
}

/// Values are typed as the file types the key: an integer where the file has a float, a
/// number or a bare word where it has a string.
#[test]
fn override_values_are_typed_as_the_file_types_them() {
    let original = text("whiteboard-ur5e.toml");
    let s = load(
        &original,
        &["contact.force=12", "name=2026", "timing.speed=\"0.04\""],
    );
    let message = s.err().map(|e| e.to_string()).unwrap_or_default();
    // A quoted number stays a string, which a float key refuses.
    assert!(message.contains("--set timing.speed=\"0.04\""), "{message}");
    let s = load(&original, &["contact.force=12", "name=2026"]).unwrap();
    assert_eq!(s.task.contact.force, 12.0);
    assert_eq!(s.name, "2026");
}

/// The placement keys move the whiteboard example's wall (point (-0.55, -0.13, 0.45), normal
/// +x towards the arm, up +z, so its horizontal axis `up x normal` is +y) as worked out by
/// hand: `distance` along the normal (positive: closer to the arm), `yaw_deg` about base z
/// (90 deg turns the normal to +y), `tilt_deg` leaning the top back, away from the arm (30
/// deg: normal (cos 30, 0, sin 30), up (-sin 30, 0, cos 30)); together, tilt then yaw then
/// distance along the turned normal (yaw 20 deg turns (x, y) by 20 deg). Without `wall.point` they are refused.
#[test]
fn placement_keys_move_the_wall_about_its_point() {
    let original = text("whiteboard-ur5e.toml");
    let wall = |sets: &[&str]| load(&original, sets).unwrap().task.wall;
    let close = |a: nalgebra::Vector3<f64>, b: [f64; 3], what: &str| {
        assert!(
            (a - nalgebra::Vector3::from(b)).norm() < 1e-12,
            "{what}: {a:?} vs {b:?}"
        );
    };
    let w = wall(&["wall.distance=0.05"]);
    close(w.point, [-0.50, -0.13, 0.45], "distance: point");
    close(w.normal, [1.0, 0.0, 0.0], "distance: normal");
    let w = wall(&["wall.yaw_deg=90"]);
    close(w.point, [-0.55, -0.13, 0.45], "yaw: point");
    close(w.normal, [0.0, 1.0, 0.0], "yaw: normal");
    close(w.up, [0.0, 0.0, 1.0], "yaw: up");
    let (c, s) = (30f64.to_radians().cos(), 30f64.to_radians().sin());
    let w = wall(&["wall.tilt_deg=30"]);
    close(w.normal, [c, 0.0, s], "tilt: normal");
    close(w.up, [-s, 0.0, c], "tilt: up");
    close(w.right, [0.0, 1.0, 0.0], "tilt: right");
    // Tilt 30, yaw 20 (turning x towards y), then 0.1 m along the turned normal.
    let (cy, sy) = (20f64.to_radians().cos(), 20f64.to_radians().sin());
    let w = wall(&["wall.tilt_deg=30", "wall.yaw_deg=20", "wall.distance=0.1"]);
    close(w.normal, [c * cy, c * sy, s], "all: normal");
    close(w.up, [-s * cy, -s * sy, c], "all: up");
    close(
        w.point,
        [-0.55 + 0.1 * c * cy, -0.13 + 0.1 * c * sy, 0.45 + 0.1 * s],
        "all: point",
    );
    // The same as giving the tilted wall's normal and up in the file.
    let by_hand = original.replace(
        "normal = [1.0, 0.0, 0.0]",
        &format!("normal = [{c:?}, 0.0, {s:?}]\nup = [{:?}, 0.0, {c:?}]", -s),
    );
    let by_hand = by_hand.replacen("up = [0.0, 0.0, 1.0]", "", 1);
    let tilted = load(&by_hand, &[]).unwrap().task.wall;
    let set = wall(&["wall.tilt_deg=30"]);
    assert!((tilted.normal - set.normal).norm() < 1e-15 && (tilted.up - set.up).norm() < 1e-15);

    let report = text("report.toml");
    let message = error(&report, &["wall.yaw_deg=5"]);
    assert!(
        message.contains("wall.yaw_deg: moves the wall about wall.point: give wall.point"),
        "{message}"
    );
    // Turned to face away from the base: the placement key is blamed, not wall.normal.
    let message = error(&original, &["wall.yaw_deg=180"]);
    assert!(
        message.starts_with("--set wall.yaw_deg=180: wall.yaw_deg: with the placement keys")
            && message.contains("the wall faces away from the robot"),
        "{message}"
    );
    let message = error(&original, &["wall.tilt_deg=400"]);
    assert!(
        message.contains("wall.tilt_deg: must be a finite number from -360 to 360 deg"),
        "{message}"
    );
}
