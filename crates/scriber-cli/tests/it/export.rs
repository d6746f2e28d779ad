//! `scriber export`: a UR program, a ROS 2 JointTrajectory and a CSV of the checked motion,
//! on two squares joined by a pen-up move (`tests/data/strokes.toml`, a UR5e).

use crate::common::{assert_success, draw_run, fixture, path_arg, scriber, stderr_of, stdout_of, temp_dir};
use std::collections::HashMap;

fn export(args: &[&str]) -> (std::process::Output, tempfile::TempDir) {
    let dir = temp_dir();
    let output = scriber()
        .arg("export")
        .args(args)
        .current_dir(dir.path())
        .output()
        .expect("scriber runs");
    (output, dir)
}

fn csv_rows(text: &str) -> (Vec<String>, Vec<Vec<f64>>) {
    let mut lines = text.lines().filter(|l| !l.starts_with('#'));
    let header: Vec<String> = lines.next().unwrap().split(',').map(String::from).collect();
    let rows = lines
        .map(|l| l.split(',').map(|x| x.parse::<f64>().unwrap()).collect())
        .collect();
    (header, rows)
}

/// The URScript program parsed statement by statement: `def`/`end` balanced, every call one
/// the exporter means to emit, every number finite; one `servoj` a control period (500 Hz,
/// as many as the CSV at 500 Hz has rows, with its joints); force mode on exactly while the
/// pen is down (toggled where the CSV's `pen_down` changes).
#[test]
fn the_ur_program_presses_exactly_while_the_pen_is_down() {
    let scenario = path_arg(&fixture("strokes.toml"));
    let (out, dir) = export(&[&scenario, "--to", "urscript", "--out", "drawing.script"]);
    assert_success(&out);
    let program = std::fs::read_to_string(dir.path().join("drawing.script")).unwrap();
    let (out, dir_csv) = export(&[&scenario, "--to", "csv", "--rate", "500", "--out", "t.csv"]);
    assert_success(&out);
    let (header, rows) = csv_rows(&std::fs::read_to_string(dir_csv.path().join("t.csv")).unwrap());
    let pen = header.iter().position(|c| c == "pen_down").unwrap();

    let known = [
        "set_tcp",
        "set_payload",
        "movej",
        "zero_ftsensor",
        "force_mode",
        "end_force_mode",
        "servoj",
        "stopj",
    ];
    let mut depth = 0;
    let mut pressing = false;
    let mut servoj = Vec::new();
    let mut counts: HashMap<String, usize> = HashMap::new();
    for line in program.lines() {
        let statement = line.trim();
        if statement.is_empty() || statement.starts_with('#') {
            continue;
        }
        if statement.starts_with("def ") {
            assert!(statement.ends_with("():"), "{statement}");
            depth += 1;
            continue;
        }
        if statement == "end" {
            depth -= 1;
            assert!(depth >= 0);
            continue;
        }
        let name = &statement[..statement.find('(').expect("a call")];
        if depth == 0 {
            assert_eq!(
                statement, "scriber_drawing()",
                "only the call of the program is outside it"
            );
            continue;
        }
        assert!(known.contains(&name), "unknown call {name}");
        *counts.entry(name.to_string()).or_default() += 1;
        // Every number in the statement is finite.
        for token in statement.split(|c: char| !(c.is_ascii_digit() || c == '.' || c == '-' || c == 'e')) {
            if token.chars().any(|c| c.is_ascii_digit()) && !token.starts_with('e') {
                let v: f64 = token.parse().unwrap_or_else(|_| panic!("{token} in {statement}"));
                assert!(v.is_finite());
            }
        }
        match name {
            "force_mode" => {
                assert!(!pressing, "force mode started twice");
                pressing = true;
            }
            "end_force_mode" => {
                assert!(pressing, "force mode ended while off");
                pressing = false;
            }
            "servoj" => {
                assert!(statement.contains("t=0.002000,"), "{statement}");
                let inner = &statement[statement.find('[').unwrap() + 1..statement.find(']').unwrap()];
                let q: Vec<f64> = inner.split(", ").map(|x| x.parse().unwrap()).collect();
                servoj.push((q, pressing));
            }
            _ => {}
        }
    }
    assert_eq!(depth, 0, "def and end balance");
    assert!(!pressing, "force mode is off at the end");
    assert_eq!(servoj.len(), rows.len(), "one servoj a control period");
    assert_eq!(counts["force_mode"], 2, "two strokes, pressed: {counts:?}");
    for (k, ((q, pressing), row)) in servoj.iter().zip(&rows).enumerate() {
        assert_eq!(
            *pressing,
            row[pen] == 1.0,
            "row {k}: force mode and the pen disagree"
        );
        for j in 0..6 {
            assert!(
                (q[j] - row[1 + j]).abs() <= 5e-7,
                "row {k} joint {j}: {} against {}",
                q[j],
                row[1 + j]
            );
        }
    }
}

/// The ROS 2 message reads back as YAML into the message's fields: six joint names, a
/// position, velocity and acceleration a joint at every point, times strictly increasing
/// from zero, the run's own samples (as many, the same joints as `scriber draw`'s CSV).
#[test]
fn the_ros2_trajectory_loads_as_yaml_with_increasing_times() {
    let scenario = path_arg(&fixture("strokes.toml"));
    let (out, dir) = export(&[&scenario, "--to", "ros2-yaml", "--out", "trajectory.yaml"]);
    assert_success(&out);
    let text = std::fs::read_to_string(dir.path().join("trajectory.yaml")).unwrap();
    let message: serde_yaml_ng::Value = serde_yaml_ng::from_str(&text).unwrap();
    let names = message["joint_names"].as_sequence().unwrap();
    assert_eq!(names.len(), 6);
    assert_eq!(names[0].as_str(), Some("shoulder_pan_joint"));
    let points = message["points"].as_sequence().unwrap();
    let draw = draw_run(&[&scenario, "--no-plots", "--no-report"]);
    let table = draw.table();
    assert_eq!(points.len(), table.rows.len());
    let mut last = -1.0;
    for (k, point) in points.iter().enumerate() {
        for field in ["positions", "velocities", "accelerations"] {
            assert_eq!(point[field].as_sequence().unwrap().len(), 6, "point {k} {field}");
        }
        let t = point["time_from_start"]["sec"].as_i64().unwrap() as f64
            + point["time_from_start"]["nanosec"].as_u64().unwrap() as f64 * 1e-9;
        assert!(t > last, "point {k}: {t} after {last}");
        last = t;
        let q0 = point["positions"][0].as_f64().unwrap();
        assert_eq!(
            q0,
            table.value(k, "q1_rad"),
            "point {k}: the run's joint, to the bit"
        );
    }
    assert_eq!(points[0]["time_from_start"]["sec"].as_i64(), Some(0));
}

/// A motion that breaks a rating is not exported: exit 1, the verdict on stderr, no file;
/// `--allow-infeasible` writes it.
#[test]
fn an_infeasible_motion_is_refused_unless_allowed() {
    let scenario = path_arg(&fixture("crushing-ur3.toml"));
    let (out, dir) = export(&[&scenario, "--to", "csv", "--out", "t.csv"]);
    assert_eq!(out.status.code(), Some(1), "{}", stderr_of(&out));
    let stderr = stderr_of(&out);
    assert!(
        stderr.contains("NOT FEASIBLE") && stderr.contains("--allow-infeasible"),
        "{stderr}"
    );
    assert!(!dir.path().join("t.csv").exists());
    let (out, dir) = export(&[&scenario, "--to", "csv", "--out", "t.csv", "--allow-infeasible"]);
    assert_success(&out);
    assert!(dir.path().join("t.csv").exists());
}

/// A URDF robot's angles are not known to be a UR controller's: refused naming the flag,
/// exit 2; with `--assume-ur-angles` it is written.
#[test]
fn urscript_needs_known_controller_angles() {
    let scenario = path_arg(&crate::common::examples_dir().join("ur5-urdf-pen.toml"));
    let (out, _dir) = export(&[&scenario, "--to", "urscript", "--out", "p.script"]);
    assert_eq!(out.status.code(), Some(2));
    let stderr = stderr_of(&out);
    assert!(
        stderr.contains("--assume-ur-angles") && stderr.contains("ur5e"),
        "{stderr}"
    );
    let (out, dir) = export(&[
        &scenario,
        "--to",
        "urscript",
        "--out",
        "p.script",
        "--assume-ur-angles",
    ]);
    assert_success(&out);
    assert!(dir.path().join("p.script").exists());
}

/// The founding report's UR3 has its own DH offsets: its angles are not the controller's.
#[test]
fn the_report_arm_is_not_taken_for_a_controller() {
    let (out, _dir) = export(&[
        "--to",
        "urscript",
        "--out",
        "p.script",
        &path_arg(&crate::common::examples_dir().join("report.toml")),
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr_of(&out).contains("ur3-report"), "{}", stderr_of(&out));
}

/// The UR program of `tests/data/strokes.toml` for a CB3 (125 Hz) is the committed one
/// (`tests/data/golden/strokes-cb3.script`), to the character: a change to the program's
/// form, or to the motion, shows here. Regenerate with
/// `scriber export crates/scriber-cli/tests/data/strokes.toml --to urscript --controller cb3 --out crates/scriber-cli/tests/data/golden/strokes-cb3.script`
/// after checking the difference.
#[test]
fn the_ur_program_is_the_golden_one() {
    let (out, dir) = export(&[
        &path_arg(&fixture("strokes.toml")),
        "--to",
        "urscript",
        "--controller",
        "cb3",
        "--out",
        "p.script",
    ]);
    assert_success(&out);
    let ours = std::fs::read_to_string(dir.path().join("p.script")).unwrap();
    let golden = include_str!("../data/golden/strokes-cb3.script");
    if ours != golden {
        let line = ours.lines().zip(golden.lines()).position(|(a, b)| a != b);
        panic!(
            "the program differs from the golden one, first at line {:?}",
            line.map(|l| l + 1)
        );
    }
    assert!(ours.contains("t=0.008000,"), "125 Hz: an 8 ms period");
}

/// Round trip: the CSV exported at the run's own samples, replayed with `draw --joints`,
/// gives the run's torques to the bit (the same joints, so the same rates, accelerations and
/// inverse dynamics), here with full dynamics. Resampled at 1000.7 Hz (a rate whose rows
/// miss the run's samples) and replayed, each sample's joints are interpolated linearly
/// between rows about 1 ms apart on the Hermite curve, an error of at most `h^2 |q''| / 8`
/// (measured 3.5e-7 rad); the quasi-static run's torques then stay within 1e-4 N m of the
/// run's (measured 5.9e-6 N m).
#[test]
fn an_exported_trajectory_replays_to_the_same_torques() {
    let scenario = path_arg(&crate::common::examples_dir().join("whiteboard-ur5e.toml"));
    let (out, dir) = export(&[&scenario, "--to", "csv", "--out", "t.csv"]);
    assert_success(&out);
    let exported = path_arg(&dir.path().join("t.csv"));
    let planned = draw_run(&[&scenario, "--no-plots", "--no-report"]);
    let replayed = draw_run(&[&scenario, "--no-plots", "--no-report", "--joints", &exported]);
    assert_success(&replayed.output);
    let (a, b) = (planned.table(), replayed.table());
    assert_eq!(a.rows.len(), b.rows.len());
    for name in ["tau1_Nm", "tau2_Nm", "tau3_Nm", "tau4_Nm", "tau5_Nm"] {
        for k in 0..a.rows.len() {
            assert_eq!(a.value(k, name), b.value(k, name), "{name} at row {k}");
        }
    }
    assert!(stdout_of(&replayed.output).contains("joints replayed from"));

    let strokes = path_arg(&fixture("strokes.toml"));
    let (out, dir) = export(&[&strokes, "--to", "csv", "--rate", "1000.7", "--out", "t.csv"]);
    assert_success(&out);
    let exported = path_arg(&dir.path().join("t.csv"));
    let planned = draw_run(&[&strokes, "--no-plots", "--no-report"]);
    let replayed = draw_run(&[&strokes, "--no-plots", "--no-report", "--joints", &exported]);
    assert_success(&replayed.output);
    let (a, b) = (planned.table(), replayed.table());
    let mut worst: f64 = 0.0;
    for j in 1..=6 {
        let name = format!("tau{j}_Nm");
        for k in 0..a.rows.len() {
            worst = worst.max((a.value(k, &name) - b.value(k, &name)).abs());
        }
    }
    assert!(worst < 1e-4, "largest torque difference {worst} N m");
}

/// A joints file that cannot be replayed is refused naming the file and what is wrong: no
/// column for a joint, times that go back, rows that do not span the run.
#[test]
fn a_bad_joints_file_is_refused_with_the_reason() {
    let scenario = path_arg(&fixture("strokes.toml"));
    let dir = temp_dir();
    let cases = [
        ("time_s,q1_rad,q2_rad\n0,0,0\n", "no column `q3_rad`"),
        ("time_s,q1_rad,q2_rad,q3_rad,q4_rad,q5_rad,q6_rad\n0,0,0,0,0,0,0\n1,0,0,0,0,0,0\n0.5,0,0,0,0,0,0\n", "does not increase"),
        ("time_s,q1_rad,q2_rad,q3_rad,q4_rad,q5_rad,q6_rad\n0,0,0,0,0,0,0\n1,0,0,0,0,0,0\n", "span"),
        ("time_s,q1_rad,q2_rad,q3_rad,q4_rad,q5_rad,q6_rad\n0,0,0,x,0,0,0\n", "row 1, column `q3_rad`"),
    ];
    for (k, (text, expected)) in cases.iter().enumerate() {
        let file = dir.path().join(format!("bad{k}.csv"));
        std::fs::write(&file, text).unwrap();
        let run = draw_run(&[&scenario, "--no-plots", "--joints", &path_arg(&file)]);
        assert_eq!(run.output.status.code(), Some(2), "case {k}");
        let stderr = stderr_of(&run.output);
        assert!(
            stderr.contains(expected) && stderr.contains(&format!("bad{k}.csv")),
            "case {k}: {stderr}"
        );
    }
}
