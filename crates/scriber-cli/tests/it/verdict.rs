//! The verdict in `summary.json` and the printed summary, the force headroom checked by
//! re-running at it, a link through the wall, and a drawing out of reach.

use crate::common::{
    assert_input_error, assert_no_panic, assert_success, close, draw_run, fixture, key, numbers, path_arg,
    report_run, run, scriber, stderr_of, stdout_of, temp_dir,
};
use serde_json::{Map, Value};
use tempfile::TempDir;

/// `text` written as `name` in a fresh folder (kept alive by the returned guard).
fn scenario_file(name: &str, text: &str) -> (TempDir, String) {
    let dir = temp_dir();
    let path = dir.path().join(name);
    std::fs::write(&path, text).expect("a scenario file");
    (dir, path_arg(&path))
}

#[test]
fn summary_json_and_the_printed_summary_open_with_the_verdict() {
    let report = report_run();
    assert_success(&report.output);
    // summary.json: `verdict` is the first key.
    let text = report.text("summary.json");
    assert!(text.starts_with("{\n  \"verdict\": {"), "{}", &text[..80]);
    let summary = report.summary();
    let verdict = key(&summary, "verdict").as_object().expect("an object");
    assert_eq!(verdict["feasible"], Value::Bool(true));
    // The limiting joint is the one using most of its rating (the table's `use` column).
    let usage = numbers(&summary["torque_utilisation"]);
    let most = (0..usage.len())
        .max_by(|&a, &b| usage[a].total_cmp(&usage[b]))
        .expect("joints");
    let limiting = verdict["limiting_joint"].as_object().expect("a limiting joint");
    assert_eq!(limiting["joint"].as_u64(), Some(most as u64 + 1));
    assert!(close(limiting["share"].as_f64().unwrap(), usage[most], 1e-15));
    let peak = numbers(&summary["torque"]["peak"])[most];
    assert!(close(limiting["peak"].as_f64().unwrap().abs(), peak, 1e-15));
    assert_eq!(limiting["stroke"].as_u64(), Some(1));
    // No spike in the report's quasi-static run: the peak is the drawing's.
    assert_eq!(limiting["in_spike"], Value::Bool(false));
    assert_eq!(limiting["set_by_spike"], Value::Bool(false));
    assert!(limiting["spike"].is_null());
    assert!(limiting["peak_without_inertia"].as_f64().unwrap() >= peak);
    // The overall headroom is the smallest of the joints' and names the joint that binds.
    let overall = verdict["force_headroom"].as_object().expect("a headroom");
    let per_joint = verdict["force_headroom_per_joint"].as_array().expect("a list");
    let smallest = per_joint
        .iter()
        .filter_map(|j| {
            j["max_force_n"]
                .as_f64()
                .map(|f| (f, j["joint"].as_u64().unwrap()))
        })
        .min_by(|a, b| a.0.total_cmp(&b.0))
        .expect("a bounded joint");
    assert_eq!(overall["max_force_n"].as_f64(), Some(smallest.0));
    assert_eq!(overall["joint"].as_u64(), Some(smallest.1));
    assert_eq!(overall["status"], "bounded");
    // Printed: the verdict comes before the torque table.
    let stdout = stdout_of(&report.output);
    let verdict_at = stdout.find("verdict: FEASIBLE").expect("a printed verdict");
    let table_at = stdout.find("joint        max").expect("the table");
    assert!(verdict_at < table_at, "{stdout}");
    // Printed rounded down to a millinewton, so that it holds as printed.
    let printed = (smallest.0 * 1e3).floor() / 1e3;
    assert!(
        stdout.contains(&format!("force headroom: up to {printed:.3} N")),
        "{stdout}"
    );
    assert!(stdout.contains("closest link to the wall: link "), "{stdout}");
}

/// `tiny` pressing at its own headroom force sits on the binding joint's rating; 0.1% more
/// breaks it.
#[test]
fn rerunning_at_the_printed_headroom_force_sits_on_the_rating() {
    let tiny = std::fs::read_to_string(fixture("tiny.toml")).expect("the fixture");
    let first = draw_run(&[&path_arg(&fixture("tiny.toml")), "--no-plots", "--quiet"]);
    assert_success(&first.output);
    let headroom = first.summary()["verdict"]["force_headroom"].clone();
    let force = headroom["max_force_n"].as_f64().expect("a bounded headroom");
    let joint = headroom["joint"].as_u64().unwrap() as usize;
    let at_force = |f: f64| {
        let text = tiny.replace("force = 5.0", &format!("force = {f:?}"));
        assert_ne!(text, tiny);
        let (_dir, path) = scenario_file("at-headroom.toml", &text);
        let run = draw_run(&[&path, "--no-plots", "--quiet"]);
        assert_success(&run.output);
        run.summary()
    };
    let breaks_rating = |summary: &Map<String, Value>| {
        summary["violations"]
            .as_array()
            .expect("a list")
            .iter()
            .any(|v| v["kind"] == "rated torque" && v["joint"].as_u64() == Some(joint as u64))
    };
    let on = at_force(force);
    let peak = numbers(&on["torque"]["peak"])[joint - 1];
    let rated = numbers(&on["rated_torque"])[joint - 1];
    assert!(close(peak, rated, 1e-9 * rated), "peak {peak} vs rating {rated}");
    assert!(!breaks_rating(&on) || peak > rated);
    let over = at_force(force * 1.001);
    assert!(breaks_rating(&over), "{:?}", over["violations"]);
    assert_eq!(over["verdict"]["feasible"], Value::Bool(false));
    assert!(over["verdict"]["first_violations"]["rating"].is_object());
}

#[test]
fn a_link_through_the_wall_is_a_violation_and_strict_fails_on_it() {
    let tiny = std::fs::read_to_string(fixture("tiny.toml")).expect("the fixture");
    // The report pose's links 4 and 5 stay 120 mm or more off the wall; a 0.2 m radius on
    // link 4 reaches through it.
    let text = tiny.replace(
        "up = [0.0, 0.0, 1.0]",
        "up = [0.0, 0.0, 1.0]\nlink_radii = [0.04, 0.04, 0.04, 0.2, 0.04, 0.04]",
    );
    let (_dir, path) = scenario_file("thick-wrist.toml", &text);
    let strict = draw_run(&[&path, "--no-plots", "--strict"]);
    assert_no_panic(&strict.output);
    let stderr = stderr_of(&strict.output);
    assert_eq!(strict.output.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("link through the wall: link 4 "), "{stderr}");
    let verdict = strict.summary()["verdict"].clone();
    assert_eq!(verdict["feasible"], Value::Bool(false));
    let crossing = &verdict["first_violations"]["wall_crossing"];
    assert_eq!(crossing["joint"].as_u64(), Some(4), "{verdict}");
    assert_eq!(crossing["time_s"].as_f64(), Some(0.0));
    let clearance = &verdict["link_wall_clearance"];
    assert_eq!(clearance["link"].as_u64(), Some(4));
    assert!(clearance["distance_m"].as_f64().unwrap() < 0.0);
    assert!(stdout_of(&strict.output).contains("verdict: NOT FEASIBLE"));
}

#[test]
fn a_drawing_out_of_reach_fails_before_the_run_naming_the_stroke_and_point() {
    let tiny = std::fs::read_to_string(fixture("tiny.toml")).expect("the fixture");
    let text = tiny.replace(
        "shape = \"arch\"\ncenter = [0.0, -0.05]\nradius = 0.05\nheight = 0.05",
        "shape = \"line\"\nfrom = [0.0, 0.0]\nto = [2.0, 0.0]",
    );
    assert_ne!(text, tiny);
    let (_dir, path) = scenario_file("far.toml", &text);
    let run = draw_run(&[&path, "--no-plots"]);
    assert_input_error(
        &run.output,
        &["far.toml", "out of reach", "stroke 1", "segment 1", "mm beyond"],
    );
    assert!(run.files.is_empty(), "{:?}", run.names());
}

/// Each broken limit's `worst` in `summary.json` (and its line) is the value furthest past
/// the limit, recomputed here from every row of `trajectory.csv`. The report's arm with joint
/// 3 held to `[1.562, 1.8]` rad leaves the range on both sides: below by at most 7.3 mrad
/// (where the worst value is the *smallest*, 1.5547, not the largest in magnitude, the bug
/// this pins) and above by up to 92 mrad; a UR3 crushing the wall breaks its ratings, where
/// the worst torque is the largest in magnitude.
#[test]
fn the_worst_value_of_each_broken_limit_is_the_one_furthest_past_it() {
    let dir = temp_dir();
    let export = run(scriber().args(["robot", "export", "ur3-report"]));
    assert_success(&export);
    let mut arm: toml::Table = toml::from_str(&stdout_of(&export)).expect("a robot file");
    let (lo, hi) = (1.562, 1.8);
    let joints = arm["joints"].as_array_mut().expect("joints");
    joints[2]["limits"] = toml::Value::from(vec![lo, hi]);
    std::fs::write(dir.path().join("arm.toml"), toml::to_string(&arm).unwrap()).unwrap();
    std::fs::write(dir.path().join("tight.toml"), "robot = \"arm.toml\"\n").unwrap();
    let tight = draw_run(&[&path_arg(&dir.path().join("tight.toml"))]);
    let crushing = draw_run(&[&path_arg(&fixture("crushing-ur3.toml"))]);
    let mut checked = 0;
    for (run, limits) in [(&tight, Some((lo, hi))), (&crushing, None)] {
        assert_no_panic(&run.output);
        let table = run.table();
        let summary = run.summary();
        for v in summary["violations"].as_array().expect("violations") {
            let (kind, joint) = (v["kind"].as_str().unwrap(), v["joint"].as_u64().unwrap());
            let worst = v["worst"].as_f64().unwrap();
            let column = match kind {
                "joint limit" => format!("q{joint}_rad"),
                "velocity limit" => format!("qd{joint}_rad_s"),
                "rated torque" => format!("tau{joint}_Nm"),
                _ => continue,
            };
            let limit = v["limit"].as_f64().unwrap();
            // How far a value is past the limit: outside [lo, hi] for a position, beyond
            // the bound on the magnitude otherwise.
            let past = |x: f64| match (kind, limits) {
                ("joint limit", Some((lo, hi))) => (lo - x).max(x - hi),
                _ => x.abs() - limit,
            };
            let values: Vec<f64> = (0..table.rows.len()).map(|r| table.value(r, &column)).collect();
            let expected = values
                .iter()
                .copied()
                .filter(|&x| past(x) > 0.0)
                .max_by(|a, b| past(*a).total_cmp(&past(*b)))
                .expect("a sample past the limit");
            // serde_json reads floats to within an ulp; the CSV is read exactly.
            assert!(
                close(worst, expected, 2.0 * f64::EPSILON * expected.abs()),
                "{kind} of joint {joint}: worst {worst} vs {expected}"
            );
            assert_eq!(
                v["samples"].as_u64().unwrap() as usize,
                values.iter().filter(|&&x| past(x) > 0.0).count(),
                "{kind} of joint {joint}: samples"
            );
            checked += 1;
        }
    }
    // The tight joint on both sides (one violation), and at least one rating.
    assert!(checked >= 2, "{checked} limits checked");
    let tight_q3 = tight.summary()["violations"]
        .as_array()
        .unwrap()
        .iter()
        .find(|v| v["kind"] == "joint limit" && v["joint"] == 3)
        .expect("joint 3 leaves its range")
        .clone();
    assert!(tight_q3["worst"].as_f64().unwrap() > hi, "{tight_q3}");
}

/// Copies `from` (files and folders) into `to`.
fn copy_tree(from: &std::path::Path, to: &std::path::Path) {
    std::fs::create_dir_all(to).unwrap();
    for entry in std::fs::read_dir(from).unwrap() {
        let entry = entry.unwrap();
        let target = to.join(entry.file_name());
        if entry.file_type().unwrap().is_dir() {
            copy_tree(&entry.path(), &target);
        } else {
            std::fs::copy(entry.path(), target).unwrap();
        }
    }
}

/// "Up to X N" holds at X: on every example with a bounded force headroom, a re-run pressing
/// with the force `summary.json` gives, and one with the force the verdict line prints,
/// breaks no rating; 0.1% more breaks the binding joint's.
#[test]
fn every_example_keeps_its_ratings_at_its_headroom_force() {
    let dir = temp_dir();
    let examples = dir.path().join("examples");
    copy_tree(&crate::common::examples_dir(), &examples);
    let mut checked = 0;
    for entry in std::fs::read_dir(&examples).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_none_or(|e| e != "toml") {
            continue;
        }
        let quick = ["--no-plots", "--no-report", "--no-csv", "--quiet"];
        let first = draw_run(&[&[path_arg(&path).as_str()][..], &quick].concat());
        assert_no_panic(&first.output);
        let summary = first.summary();
        let headroom = &summary["verdict"]["force_headroom"];
        let (Some(force), Some(joint)) = (headroom["max_force_n"].as_f64(), headroom["joint"].as_u64())
        else {
            continue;
        };
        let line = summary["verdict"]["lines"]
            .as_array()
            .unwrap()
            .iter()
            .filter_map(Value::as_str)
            .find_map(|l| l.trim().strip_prefix("force headroom: up to "))
            .expect("the headroom line")
            .to_string();
        let printed: f64 = line.split(' ').next().unwrap().parse().expect("a force");
        assert!(
            printed <= force,
            "{}: printed {printed} above {force}",
            path.display()
        );
        let text = std::fs::read_to_string(&path).unwrap();
        if summary.contains_key("fastest") {
            // A fastest timing is found again at every force (slower when pressing harder),
            // so its headroom is that of the motion at its own force only: no re-run checks it.
            continue;
        }
        let at_force = |f: f64| {
            let mut scenario: toml::Table = toml::from_str(&text).unwrap();
            let contact = scenario
                .entry("contact")
                .or_insert_with(|| toml::Value::Table(toml::Table::new()));
            contact
                .as_table_mut()
                .unwrap()
                .insert("force".into(), toml::Value::from(f));
            let copy = examples.join(format!("at-{f}-{}", path.file_name().unwrap().to_string_lossy()));
            std::fs::write(&copy, toml::to_string(&scenario).unwrap()).unwrap();
            let run = draw_run(&[&[path_arg(&copy).as_str(), "--strict"][..], &quick].concat());
            assert_no_panic(&run.output);
            run.summary()
        };
        let breaks =
            |s: &Map<String, Value>, joint: Option<u64>| {
                s["violations"].as_array().unwrap().iter().any(|v| {
                    v["kind"] == "rated torque" && joint.is_none_or(|j| v["joint"].as_u64() == Some(j))
                })
            };
        for f in [force, printed] {
            let s = at_force(f);
            assert!(
                !breaks(&s, None),
                "{} at {f} N: {:?}",
                path.display(),
                s["violations"]
            );
        }
        assert!(
            breaks(&at_force(force * 1.001), Some(joint)),
            "{}",
            path.display()
        );
        checked += 1;
    }
    assert!(checked >= 3, "{checked} examples with a bounded headroom");
}

/// Speed use: `summary.json`'s peak `|qd|` of each joint and its time are the CSV's, its
/// speed limits are the URDF's `velocity` attributes (read here from the file), the use is
/// their ratio, and the limiting speed (in the verdict and printed) is the joint that uses
/// most, with the factor the same path could be timed faster, rounded down.
#[test]
fn speed_use_is_the_csv_peak_speed_over_the_urdf_speed_limit() {
    let example = crate::common::examples_dir().join("ur5-urdf-pen.toml");
    let run = draw_run(&[path_arg(&example).as_str(), "--no-plots", "--no-report"]);
    assert_success(&run.output);
    let urdf = std::fs::read_to_string(crate::common::examples_dir().join("urdf/ur5_robot.urdf")).unwrap();
    let limits: Vec<f64> = urdf
        .split("velocity=\"")
        .skip(1)
        .map(|rest| rest.split('"').next().unwrap().parse().unwrap())
        .collect();
    assert_eq!(limits.len(), 6, "{limits:?}");
    let summary = run.summary();
    assert_eq!(numbers(&summary["speed_limit"]), limits);
    let table = run.table();
    let time = table.column("time_s");
    let mut shares = Vec::new();
    for (j, limit) in limits.iter().enumerate() {
        let column = format!("qd{}_rad_s", j + 1);
        let (row, peak) = (0..table.rows.len())
            .map(|r| (r, table.value(r, &column)))
            .max_by(|a, b| a.1.abs().total_cmp(&b.1.abs()))
            .unwrap();
        let json = &summary["speed_peak"][j];
        let value = json["value"].as_f64().unwrap();
        assert!(close(value, peak, 1e-15), "joint {}: {value} vs {peak}", j + 1);
        let at: f64 = table.rows[row][time].parse().unwrap();
        assert!(
            close(json["time_s"].as_f64().unwrap(), at, 1e-12),
            "joint {}",
            j + 1
        );
        let share = numbers(&summary["speed_utilisation"])[j];
        assert!(close(share, peak.abs() / limit, 1e-14), "joint {}", j + 1);
        shares.push(share);
    }
    let most = (0..6).max_by(|&a, &b| shares[a].total_cmp(&shares[b])).unwrap();
    let limiting = &summary["verdict"]["limiting_speed"];
    assert_eq!(limiting["joint"].as_u64(), Some(most as u64 + 1));
    assert_eq!(limiting["share"].as_f64(), Some(shares[most]));
    let stdout = stdout_of(&run.output);
    let faster = (100.0 / shares[most]).floor() / 100.0;
    let line = format!(
        "limiting speed: joint {} at {:.1}% of its speed limit ({:.4} of {:.4})",
        most + 1,
        shares[most] * 100.0,
        limiting["peak"].as_f64().unwrap(),
        limits[most]
    );
    assert!(stdout.contains(&line), "{line}\n{stdout}");
    assert!(
        stdout.contains(&format!(
            "the same path timed up to {faster:.2}x faster stays within it"
        )),
        "{stdout}"
    );
    assert!(
        stdout.contains("joint  peak |qd|   at t (s)    limit    use"),
        "{stdout}"
    );
}

/// An out-of-reach drawing names what put it there. A wall point given in millimetres lies
/// beyond the reach itself: the error is about `wall.point`, placed at its line, with the
/// point's distance and the hint that lengths are metres. A wall point within reach with a
/// drawing 100 m wide: the error is about `drawing`, with the point's distance along the wall.
#[test]
fn an_out_of_reach_drawing_names_the_key_that_put_it_there() {
    let example = std::fs::read_to_string(crate::common::examples_dir().join("ur5-urdf-pen.toml")).unwrap();
    let urdf = crate::common::examples_dir().join("urdf/ur5_robot.urdf");
    let example = example.replace("\"urdf/ur5_robot.urdf\"", &format!("{:?}", path_arg(&urdf)));
    let millimetres = example.replace("point = [0.55, 0.13, 0.45]", "point = [550, 130, 450]");
    assert_ne!(millimetres, example);
    let line = 1 + millimetres
        .lines()
        .position(|l| l.starts_with("point = "))
        .unwrap();
    let (_dir, path) = scenario_file("mm.toml", &millimetres);
    let run = draw_run(&[&path, "--no-plots"]);
    // |(550, 130, 450) - (0, 0, 0.0892)| by hand: sqrt(550^2 + 130^2 + 449.9108^2) m.
    let distance = (550f64.powi(2) + 130f64.powi(2) + 449.9108f64.powi(2)).sqrt();
    assert_input_error(
        &run.output,
        &[
            &format!("mm.toml:{line}:"),
            "wall.point: out of reach",
            &format!("wall.point (550.0000, 130.0000, 450.0000) m itself is {distance:.4} m from there"),
            "move the wall closer",
            "lengths are in metres",
        ],
    );
    let wide = example.replace("width = 0.1\n", "width = 100.0\n");
    assert_ne!(wide, example);
    let (_dir, path) = scenario_file("wide.toml", &wide);
    let run = draw_run(&[&path, "--no-plots"]);
    assert_input_error(
        &run.output,
        &[
            "drawing: out of reach",
            "(99.9500, 0.0500) m on the wall",
            "99.9500 m along the wall from its point: move the wall or the drawing closer",
        ],
    );
    assert!(
        !stderr_of(&run.output).contains("wall.point"),
        "{}",
        stderr_of(&run.output)
    );
}

/// The Panda example's acceleration limits (its `[limits]`, Franka's published values): each
/// joint's `acceleration_peak` in summary.json is the largest `|qdd|` of trajectory.csv, at
/// its time; the use is the peak over the limit; the verdict names the joint of the largest
/// use, the terminal prints it with the sqrt(1 / share) speed-up, and the headline says no
/// acceleration limit was broken.
#[test]
fn acceleration_use_is_the_csv_peak_over_the_scenario_limit() {
    let run = draw_run(&[
        &path_arg(&crate::common::examples_dir().join("whiteboard-panda.toml")),
        "--no-plots",
    ]);
    assert_success(&run.output);
    let limits = [15.0, 7.5, 10.0, 12.5, 15.0, 20.0, 20.0];
    let summary = run.summary();
    assert_eq!(numbers(&summary["acceleration_limit"]), limits);
    let table = run.table();
    let time = table.column("time_s");
    let mut shares = Vec::new();
    for (j, limit) in limits.iter().enumerate() {
        let column = format!("qdd{}_rad_s2", j + 1);
        // The first row of the largest |qdd| (the first two rows share the start's stencil).
        let (row, peak) =
            (0..table.rows.len())
                .map(|r| (r, table.value(r, &column)))
                .fold(
                    (0, 0.0f64),
                    |best, (r, v)| if v.abs() > best.1.abs() { (r, v) } else { best },
                );
        let json = &summary["acceleration_peak"][j];
        let value = json["value"].as_f64().unwrap();
        assert!(close(value, peak, 1e-15), "joint {}: {value} vs {peak}", j + 1);
        let at: f64 = table.rows[row][time].parse().unwrap();
        assert!(
            close(json["time_s"].as_f64().unwrap(), at, 1e-12),
            "joint {}",
            j + 1
        );
        let share = numbers(&summary["acceleration_utilisation"])[j];
        assert!(close(share, peak.abs() / limit, 1e-14), "joint {}", j + 1);
        shares.push(share);
    }
    let most = (0..7).max_by(|&a, &b| shares[a].total_cmp(&shares[b])).unwrap();
    let limiting = &summary["verdict"]["limiting_acceleration"];
    assert_eq!(limiting["joint"].as_u64(), Some(most as u64 + 1));
    assert_eq!(limiting["share"].as_f64(), Some(shares[most]));
    let stdout = stdout_of(&run.output);
    let faster = (100.0 / shares[most].sqrt()).floor() / 100.0;
    let line = format!(
        "limiting acceleration: joint {} at {:.1}% of its acceleration limit",
        most + 1,
        shares[most] * 100.0
    );
    assert!(stdout.contains(&line), "{line}\n{stdout}");
    assert!(
        stdout.contains(&format!("timed up to {faster:.2}x faster")),
        "{stdout}"
    );
    assert!(
        stdout.contains("no joint limit, speed, acceleration, rating"),
        "{stdout}"
    );
    assert!(
        stdout.contains("joint peak |qdd|   at t (s)    limit    use"),
        "{stdout}"
    );
}

/// An acceleration the arm cannot make, asked of the pen (8 m/s^2 on the Panda's drawing),
/// is caught by the joint acceleration limits it breaks: the run is not feasible, its first
/// violation is an acceleration, and `--strict` exits 1.
#[test]
fn an_unreasonable_pen_acceleration_breaks_joint_acceleration_limits() {
    let run = draw_run(&[
        &path_arg(&crate::common::examples_dir().join("whiteboard-panda.toml")),
        "--no-plots",
        "--no-csv",
        "--strict",
        "--set",
        "timing.acceleration=8",
        "--set",
        "timing.speed=0.5",
    ]);
    assert_eq!(run.output.status.code(), Some(1), "{}", stderr_of(&run.output));
    let summary = run.summary();
    assert_eq!(summary["verdict"]["feasible"], serde_json::Value::Bool(false));
    let first = &summary["verdict"]["first_violations"];
    assert!(first.get("acceleration").is_some(), "{first}");
    assert!(
        stdout_of(&run.output).contains("acceleration"),
        "{}",
        stdout_of(&run.output)
    );
}
