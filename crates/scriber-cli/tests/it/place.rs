//! `scriber place`: it beats (or equals) the best cell of a finer grid over the same ranges,
//! finds a feasible placement where the given one is not, writes a `best.toml` that `draw`
//! runs to the same verdict, and refuses bad ranges.

use crate::common::{assert_input_error, examples_dir, path_arg, run, scriber, temp_dir};
use scriber::task::scenario::{Override, Scenario};
use scriber::task::simulate::simulate;
use scriber::task::verdict::Verdict;
use std::ops::ControlFlow;

const FAST: &str = "timing.rate=20";

/// The whiteboard example's largest force headroom over a `count` x `count` grid of
/// `wall.point[1]` in [-0.3, 0.5] and `wall.point[2]` in [0.2, 0.7], computed here with the
/// library, feasible cells only.
fn best_of_grid(count: usize) -> f64 {
    let path = examples_dir().join("whiteboard-ur5e.toml");
    let mut best = f64::NEG_INFINITY;
    for i in 0..count {
        for j in 0..count {
            let y = -0.3 + 0.8 * i as f64 / (count - 1) as f64;
            let z = 0.2 + 0.5 * j as f64 / (count - 1) as f64;
            let sets = [
                FAST.to_string(),
                format!("wall.point[1]={y:?}"),
                format!("wall.point[2]={z:?}"),
            ];
            let overrides: Vec<Override> = sets.iter().map(|s| Override::parse(s).unwrap()).collect();
            let Ok(scenario) = Scenario::load_with(&path, &overrides) else {
                continue;
            };
            let summary = simulate(&scenario.task, |_| ControlFlow::Continue(())).unwrap();
            let verdict = Verdict::of(&summary);
            if verdict.feasible {
                best = best.max(verdict.headroom.unwrap().force.unwrap());
            }
        }
    }
    best
}

/// The force headroom `draw` reports for `scenario` with `sets`, and its exit status with
/// `--strict`.
fn draw_headroom(scenario: &std::path::Path, sets: &[&str]) -> (Option<f64>, i32) {
    let dir = temp_dir();
    let mut command = scriber();
    command.arg("draw").arg(path_arg(scenario));
    for s in sets {
        command.args(["--set", s]);
    }
    let output = run(command
        .args([
            "--strict",
            "--quiet",
            "--no-plots",
            "--no-report",
            "--no-csv",
            "--out",
        ])
        .arg(dir.path().join("o")));
    let text = std::fs::read_to_string(dir.path().join("o/summary.json")).unwrap();
    let summary: serde_json::Value = serde_json::from_str(&text).unwrap();
    (
        summary["verdict"]["force_headroom"]["max_force_n"].as_f64(),
        output.status.code().unwrap(),
    )
}

fn place(sets: &[&str], out: &std::path::Path) -> std::process::Output {
    let mut command = scriber();
    command
        .arg("place")
        .arg(path_arg(&examples_dir().join("whiteboard-ur5e.toml")))
        .args([
            "--search",
            "wall.point[1]=-0.3:0.5",
            "--search",
            "wall.point[2]=0.2:0.7",
        ]);
    for s in sets {
        command.args(["--set", s]);
    }
    run(command.arg("--out").arg(out))
}

/// A 3-point grid and Nelder-Mead from its best cells reach at least the headroom of the
/// best cell of a 5 x 5 grid (here they pass it: the best lies between the 5 x 5 cells, near
/// `wall.point[1] = 0.29`, and the 3 x 3 cells alone stay below it); `best.toml` runs under
/// `draw --strict` to that headroom.
#[test]
fn place_beats_the_best_cell_of_a_five_per_key_grid_and_best_toml_runs() {
    let dir = temp_dir();
    let out = dir.path().join("place");
    let output = place(&[FAST], &out);
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let (found, status) = draw_headroom(&out.join("best.toml"), &[]);
    assert_eq!(status, 0);
    let found = found.unwrap();
    let grid = best_of_grid(5);
    assert!(found >= grid - 1e-9, "place {found} N, 5x5 grid {grid} N");
    let stdout = String::from_utf8_lossy(&output.stdout);
    assert!(
        stdout.contains(&format!("feasible, headroom {found:.3} N")),
        "{stdout}"
    );
    // Every placement tried is a row; the grid's 9 first.
    let csv = std::fs::read_to_string(out.join("candidates.csv")).unwrap();
    let rows: Vec<&str> = csv.lines().skip(1).collect();
    assert!(
        rows.len() > 9 && rows[..9].iter().all(|r| r.starts_with("grid,")),
        "{csv}"
    );
}

/// Pressing with 226 N breaks a rating where the example puts the board (its headroom there
/// is 222.6 N); within the ranges there is room for more, and `place` finds a feasible
/// placement, which `draw --strict` confirms.
#[test]
fn place_finds_a_feasible_placement_when_the_given_one_is_not() {
    let example = examples_dir().join("whiteboard-ur5e.toml");
    let (_, status) = draw_headroom(&example, &[FAST, "contact.force=226"]);
    assert_eq!(status, 1, "the given placement breaks a rating at 226 N");
    let dir = temp_dir();
    let out = dir.path().join("place");
    let output = place(&[FAST, "contact.force=226"], &out);
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stdout)
    );
    let (headroom, status) = draw_headroom(&out.join("best.toml"), &[]);
    assert_eq!(status, 0);
    assert!(headroom.unwrap() >= 226.0, "{headroom:?}");
}

#[test]
fn place_refuses_bad_ranges_naming_them() {
    let example = path_arg(&examples_dir().join("whiteboard-ur5e.toml"));
    for (search, needle) in [
        ("wall.distance", "expected KEY=LOW:HIGH"),
        ("wall.distance=0.1:-0.1", "LOW must be below HIGH"),
        ("wall.distance=a:1", "`a` is not a finite number"),
        ("wall..x=0:1", "is not a key path"),
    ] {
        let output = run(scriber().args(["place", &example, "--search", search, "--out", "/nonexistent/x"]));
        assert_input_error(&output, &[&format!("--search {search}"), needle]);
    }
    let output = run(scriber().args(["place", &example, "--grid", "400", "--out", "/nonexistent/x"]));
    assert_input_error(&output, &["--grid 400 over 5 keys", "lower --grid"]);
}

/// `best.toml` is written away from the scenario: the files the scenario names beside it
/// (a URDF robot, an SVG shape) are written in with absolute paths, so it runs from there.
#[test]
fn best_toml_names_the_scenarios_files_by_absolute_paths() {
    for example in ["ur5-urdf-pen.toml", "whiteboard-ur5e-logo.toml"] {
        let dir = temp_dir();
        let out = dir.path().join("place");
        let output = run(scriber()
            .arg("place")
            .arg(path_arg(&examples_dir().join(example)))
            .args(["--grid", "1", "--starts", "0", "--quiet", "--out"])
            .arg(&out));
        assert!(
            output.status.success(),
            "{example}: {}",
            String::from_utf8_lossy(&output.stderr)
        );
        let best = std::fs::read_to_string(out.join("best.toml")).unwrap();
        let named = ["robot = \"", "file = \""]
            .iter()
            .filter_map(|key| best.lines().find(|l| l.starts_with(key)))
            .collect::<Vec<_>>();
        assert!(!named.is_empty(), "{best}");
        for line in named {
            let path = line.split('"').nth(1).unwrap();
            if path.contains('.') {
                assert!(
                    std::path::Path::new(path).is_absolute() && std::path::Path::new(path).exists(),
                    "{line}"
                );
            }
        }
        let (_, status) = draw_headroom(&out.join("best.toml"), &[]);
        assert!(status <= 1, "{example}: best.toml runs");
    }
}
