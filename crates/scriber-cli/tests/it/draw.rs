//! `scriber draw`: the founding report's scenario (the default), every example scenario,
//! `--strict`, `--quiet`, and a scenario's robot file found beside it.

use crate::common::{
    assert_no_panic, assert_outputs, assert_success, close, draw_run, examples_dir, fixture, key, numbers,
    path_arg, reference, report_run, single_json_object, stderr_of, stdout_of, temp_dir, whiteboard_run,
    DrawRun, DATA_OUTPUTS, OUTPUTS,
};
use serde_json::{Map, Value};
use std::ffi::OsStr;
use std::path::PathBuf;

// ---------------------------------------------------------------------------------------------
// The report's scenario

#[test]
fn draw_without_scenario_writes_every_output_and_the_report_summary() {
    let run = report_run();
    assert_success(&run.output);
    assert_outputs(run, &OUTPUTS);
    let summary = run.summary();
    assert_eq!(key(&summary, "samples").as_u64(), Some(5001));
    assert_eq!(key(&summary, "scenario").as_str(), Some("report"));
    assert_eq!(key(&summary, "robot").as_str(), Some("ur3-report"));
    let torque = key(&summary, "torque");
    for stat in ["max", "min", "mean", "rms"] {
        let values = numbers(&torque[stat]);
        assert_eq!(values.len(), 6, "torque.{stat}");
        assert!(values.iter().all(|v| v.is_finite()), "torque.{stat}: {values:?}");
    }
    let tracking = key(&summary, "tracking");
    for stat in ["max_error", "closure_error"] {
        let value = tracking[stat]
            .as_f64()
            .unwrap_or_else(|| panic!("tracking.{stat} is a number"));
        assert!(value.is_finite() && value >= 0.0, "tracking.{stat} = {value}");
    }
    // The report's arm starts at a singular pose (joints 2, 3, 4 aligned).
    let warnings = key(&summary, "warnings").as_array().expect("warnings is a list");
    assert!(
        warnings
            .iter()
            .filter_map(Value::as_str)
            .any(|w| w.contains("singular") && w.contains("t = 0.000 s")),
        "warnings should mention the singular start: {warnings:?}"
    );
    // The same warning on stderr.
    let stderr = stderr_of(&run.output);
    assert!(
        stderr.contains("warning: ") && stderr.contains("singular"),
        "{stderr}"
    );
}

#[test]
fn draw_prints_one_summary_line_per_joint_matching_summary_json() {
    let run = report_run();
    let stdout = stdout_of(&run.output);
    let summary = run.summary();
    // The torque table's rows (the speed table's end in rad/s).
    let rows: Vec<Vec<&str>> = stdout
        .lines()
        .filter(|l| l.ends_with("N m"))
        .map(|l| l.split_whitespace().collect::<Vec<_>>())
        .filter(|f| f.len() > 5 && f[0].parse::<usize>().is_ok() && f[1].parse::<f64>().is_ok())
        .collect();
    let joints: Vec<&str> = rows.iter().map(|f| f[0]).collect();
    assert_eq!(
        joints,
        ["1", "2", "3", "4", "5", "6"],
        "joint lines of:\n{stdout}"
    );
    for (column, stat) in ["max", "min", "mean", "rms"].iter().enumerate() {
        let expected = numbers(&summary["torque"][stat]);
        for (j, fields) in rows.iter().enumerate() {
            let printed: f64 = fields[1 + column].parse().expect("a number");
            // Printed with 4 decimals.
            assert!(
                (printed - expected[j]).abs() <= 0.5e-4 + 1e-12,
                "joint {} {stat}: printed {printed}, summary.json {}",
                j + 1,
                expected[j]
            );
        }
    }
}

#[test]
fn draw_report_joint_1_torque_is_the_wall_force_moment_and_joint_6_is_zero() {
    // The wall pushes the pen with F = +5 N along base x and gravity has no moment about the
    // vertical joint-1 axis, so tau1 = -(z0 x p) . F = 5 N * p_y: the force's moment arm is the
    // pen tip's distance from the base xz plane (|p_y|, p_y < 0 throughout). Joint 6's axis
    // is the pen's axis, parallel to F through the TCP, so tau6 = 0.
    let table = report_run().table();
    assert_eq!(table.rows.len(), 5001);
    for row in 0..table.rows.len() {
        let (x, y) = (table.value(row, "tcp_x_m"), table.value(row, "tcp_y_m"));
        assert!(y < 0.0, "row {row}: the pen tip stays on the -y side");
        let tau1 = table.value(row, "tau1_Nm");
        assert!(
            close(tau1, 5.0 * y, 1e-12),
            "row {row}: tau1 = {tau1}, 5 N * y = {}",
            5.0 * y
        );
        assert!(close(tau1, -5.0 * y.abs(), 1e-12));
        // Not the distance from the z axis: x is not zero.
        assert!(x < -0.2, "row {row}: x = {x}");
        let tau6 = table.value(row, "tau6_Nm");
        assert!(tau6.abs() < 1e-12, "row {row}: tau6 = {tau6}");
    }
}

// ---------------------------------------------------------------------------------------------
// Example scenarios and --strict

#[test]
fn every_example_scenario_runs_and_writes_all_outputs() {
    let mut examples: Vec<PathBuf> = std::fs::read_dir(examples_dir())
        .expect("the examples folder")
        .map(|e| e.expect("an entry").path())
        .filter(|p| p.extension() == Some(OsStr::new("toml")))
        .collect();
    examples.sort();
    let names: Vec<String> = examples
        .iter()
        .map(|p| p.file_stem().unwrap().to_string_lossy().into_owned())
        .collect();
    for known in ["polishing-ur10e", "report", "sketch-rk4-ur3", "whiteboard-ur5e"] {
        assert!(names.iter().any(|n| n == known), "examples/{known}.toml exists");
    }
    // The long ones run side by side; the whiteboard run is shared with another test.
    let runs: Vec<(String, DrawRun)> = std::thread::scope(|scope| {
        let handles: Vec<_> = examples
            .iter()
            .zip(&names)
            .filter(|(_, name)| name.as_str() != "whiteboard-ur5e")
            .map(|(path, name)| {
                let path = path_arg(path);
                scope.spawn(move || (name.clone(), draw_run(&[&path])))
            })
            .collect();
        scope.spawn(report_run);
        whiteboard_run();
        handles.into_iter().map(|h| h.join().expect("a run")).collect()
    });
    let whiteboard = ("whiteboard-ur5e".to_string(), whiteboard_run());
    for (name, run) in runs.iter().map(|(n, r)| (n.clone(), r)).chain([whiteboard]) {
        assert_no_panic(&run.output);
        assert!(
            run.output.status.success(),
            "examples/{name}.toml failed with {:?}:\n{}",
            run.output.status,
            stderr_of(&run.output)
        );
        if run.summary().contains_key("fastest") {
            // The fastest timing adds its speed figure.
            assert_outputs(run, &[&OUTPUTS[..], &["speed.svg", "speed.png"]].concat());
        } else {
            assert_outputs(run, &OUTPUTS);
        }
    }
    // examples/report.toml is the built-in report scenario, written out: same numbers.
    let (_, report_file) = runs
        .iter()
        .find(|(n, _)| n == "report")
        .expect("the report example");
    let report = report_run();
    assert!(
        report_file.file("trajectory.csv") == report.file("trajectory.csv"),
        "examples/report.toml and `scriber draw` give different trajectories"
    );
    // Only the timing and the built-in scenario's pointer to docs/report.md may differ.
    let strip = |mut summary: Map<String, Value>| {
        summary.remove("compute_seconds");
        summary.remove("notes");
        summary
    };
    assert_eq!(strip(report_file.summary()), strip(report.summary()));
}

/// The Panda example started with joint 7 at 150 deg (0.28 rad from its limit): with the
/// minimum-norm rates joint 7 passes its limit, which `--strict` fails naming the joint,
/// time and segment; with the null-space term (the default) the same start stays inside.
#[test]
fn strict_exits_1_on_a_joint_limit_and_the_null_space_term_avoids_it() {
    let dir = temp_dir();
    let urdf = examples_dir().join("urdf/panda.urdf");
    let text = std::fs::read_to_string(examples_dir().join("whiteboard-panda.toml"))
        .expect("the Panda example")
        .replace(
            "robot = \"urdf/panda.urdf\"",
            &format!("robot = {:?}", path_arg(&urdf)),
        )
        .replace(
            "on_wall = true",
            "on_wall = true\nguess_deg = [0, -15, 0, -80, 0, 150, 150]\n#",
        );
    let near_limit = dir.path().join("near-limit.toml");
    std::fs::write(&near_limit, &text).expect("a scenario");
    let minimum_norm = dir.path().join("minimum-norm.toml");
    std::fs::write(
        &minimum_norm,
        text.replace("# null_space = false", "null_space = false\n#"),
    )
    .expect("a scenario");

    let strict = draw_run(&[&path_arg(&minimum_norm), "--strict", "--no-plots"]);
    assert_no_panic(&strict.output);
    let stderr = stderr_of(&strict.output);
    assert_eq!(strict.output.status.code(), Some(1), "stderr:\n{stderr}");
    assert!(stderr.contains("joint limit: joint 7 first at t = "), "{stderr}");
    assert!(stderr.contains("(segment 1, stroke 1)"), "{stderr}");
    let summary = strict.summary();
    let violations = key(&summary, "violations").as_array().expect("a list");
    assert!(
        violations
            .iter()
            .any(|v| v["kind"] == "joint limit" && v["joint"] == 7),
        "{violations:?}"
    );
    let margins = key(&summary, "joint_limit_margin").as_array().expect("a list");
    assert!(margins[6].as_f64().expect("a margin") < 0.0, "{margins:?}");
    // The line says "crossed" when, and only when, a limit was.
    let crossed = stdout_of(&strict.output);
    assert!(
        crossed.contains("joint limits: CROSSED: joint 7 goes "),
        "{crossed}"
    );

    let kept = draw_run(&[&path_arg(&near_limit), "--strict", "--no-plots"]);
    assert_success(&kept.output);
    let margins = key(&kept.summary(), "joint_limit_margin")
        .as_array()
        .expect("a list")
        .clone();
    assert!(
        margins.iter().all(|m| m.as_f64().expect("a margin") > 0.0),
        "{margins:?}"
    );
    let kept_text = stdout_of(&kept.output);
    assert!(kept_text.contains("joint limits: worst margin"), "{kept_text}");
    assert!(
        kept_text.contains("none crossed") && !kept_text.contains("CROSSED"),
        "{kept_text}"
    );
}

#[test]
fn strict_exits_1_naming_the_joint_and_rated_torque() {
    let scenario = path_arg(&fixture("crushing-ur3.toml"));
    let strict = draw_run(&[&scenario, "--strict", "--no-plots"]);
    assert_no_panic(&strict.output);
    let stderr = stderr_of(&strict.output);
    assert_eq!(strict.output.status.code(), Some(1), "stderr:\n{stderr}");
    for joint in 1..=5 {
        assert!(
            stderr.contains(&format!("rated torque: joint {joint} ")),
            "stderr should name joint {joint}:\n{stderr}"
        );
    }
    assert!(
        !stderr.contains("joint 6 "),
        "joint 6 carries no torque:\n{stderr}"
    );
    assert!(stderr.contains("--strict"), "{stderr}");
    // The outputs are still written, with the violations in the summary.
    assert_outputs(&strict, &DATA_OUTPUTS);
    let summary = strict.summary();
    let violations = key(&summary, "violations").as_array().expect("a list");
    let rated: Vec<u64> = violations
        .iter()
        .filter(|v| v["kind"] == "rated torque")
        .map(|v| v["joint"].as_u64().expect("a joint number"))
        .collect();
    assert_eq!(rated, [1, 2, 3, 4, 5]);

    // --quiet keeps the warnings and the failure.
    let quiet = draw_run(&[&scenario, "--strict", "--no-plots", "--quiet"]);
    assert_eq!(quiet.output.status.code(), Some(1));
    assert!(quiet.output.stdout.is_empty());
    assert!(stderr_of(&quiet.output).contains("rated torque: joint 3 "));

    // Without --strict the same run succeeds, with the same warnings.
    let lenient = draw_run(&[&scenario, "--no-plots"]);
    assert_success(&lenient.output);
    assert!(stderr_of(&lenient.output).contains("rated torque: joint 1 "));
}

#[test]
fn strict_with_json_still_names_the_broken_rating_on_stderr() {
    let scenario = path_arg(&fixture("crushing-ur3.toml"));
    let run = draw_run(&[&scenario, "--strict", "--no-plots", "--json"]);
    assert_eq!(run.output.status.code(), Some(1));
    single_json_object(&stdout_of(&run.output));
    let stderr = stderr_of(&run.output);
    assert!(stderr.contains("rated torque: joint 1 "), "stderr:\n{stderr}");
}

// ---------------------------------------------------------------------------------------------
// Scenario files and --quiet

#[test]
fn scenario_robot_file_is_found_next_to_the_scenario() {
    let dir = temp_dir();
    let folder = dir.path().join("task");
    std::fs::create_dir(&folder).expect("a folder");
    std::fs::copy(reference("ur3.toml"), folder.join("arm.toml")).expect("a robot file");
    let tiny = std::fs::read_to_string(fixture("tiny.toml")).expect("the tiny scenario");
    let text = tiny.replace("robot = \"ur3-report\"", "robot = \"arm.toml\"");
    assert_ne!(text, tiny);
    std::fs::write(folder.join("scenario.toml"), text).expect("a scenario");
    // Run from elsewhere: the robot file is looked up beside the scenario, not in the cwd.
    let run = draw_run(&[&path_arg(&folder.join("scenario.toml")), "--no-plots"]);
    assert_success(&run.output);
    assert_eq!(run.summary()["robot"].as_str(), Some("ur3-reference"));
}

#[test]
fn quiet_prints_nothing_on_stdout_and_warnings_on_stderr() {
    let run = draw_run(&[&path_arg(&fixture("tiny.toml")), "--no-plots", "--quiet"]);
    assert_success(&run.output);
    assert_outputs(&run, &DATA_OUTPUTS);
    assert!(run.output.stdout.is_empty(), "{}", stdout_of(&run.output));
    let stderr = stderr_of(&run.output);
    let warnings = run.summary()["warnings"].as_array().expect("a list").len();
    assert!(warnings > 0);
    assert_eq!(
        stderr.lines().filter(|l| l.starts_with("warning: ")).count(),
        warnings,
        "{stderr}"
    );
}

/// `draw SCENARIO --set KEY=VALUE` writes what `draw` of the file edited by hand writes: the
/// same summary.json (but for the compute time and the note naming the overrides) and the
/// same trajectory.csv; without a scenario file `--set` is refused, exit status 2.
#[test]
fn draw_with_set_equals_draw_of_the_edited_file() {
    let dir = crate::common::temp_dir();
    let original = std::fs::read_to_string(crate::common::fixture("tiny.toml")).unwrap();
    let edited = original.replace("force = 5.0", "force = 7.5");
    assert_ne!(edited, original, "the fixture presses with 5.0 N");
    let path = dir.path().join("edited.toml");
    std::fs::write(&path, &edited).unwrap();
    let fixture = crate::common::path_arg(&crate::common::fixture("tiny.toml"));
    let set = draw_run(&[
        fixture.as_str(),
        "--set",
        "contact.force=7.5",
        "--no-plots",
        "--no-report",
    ]);
    let by_hand = draw_run(&[
        crate::common::path_arg(&path).as_str(),
        "--no-plots",
        "--no-report",
    ]);
    assert_success(&set.output);
    assert_success(&by_hand.output);
    assert_eq!(set.text("trajectory.csv"), by_hand.text("trajectory.csv"));
    let strip = |run: &crate::common::DrawRun| {
        let mut summary = run.summary();
        summary.remove("compute_seconds");
        let notes = summary.remove("notes").unwrap();
        (summary, notes)
    };
    let ((a, notes), (b, file_notes)) = (strip(&set), strip(&by_hand));
    assert_eq!(a, b);
    let notes: Vec<&str> = notes
        .as_array()
        .unwrap()
        .iter()
        .filter_map(Value::as_str)
        .collect();
    assert!(
        notes.contains(&"set from the command line: contact.force=7.5"),
        "{notes:?}"
    );
    assert_eq!(notes.len(), file_notes.as_array().unwrap().len() + 1);

    let refused = crate::common::run(crate::common::scriber().args(["draw", "--set", "contact.force=2"]));
    crate::common::assert_input_error(&refused, &["--set contact.force=2", "scenario file"]);
}

// ---------------------------------------------------------------------------------------------
// The fastest timing

/// `examples/fastest-whiteboard-ur5e.toml` passes `--strict`; `summary.json` says under
/// `fastest` what the terminal says (the duration, the scenario's own, each binding limit
/// with its 1-based joint), the binding times add up to the duration, every joint's use is at
/// most the safety factor with one within 1% of it, and the report carries the section and
/// the figure.
#[test]
fn the_fastest_example_reports_its_timing_and_what_binds() {
    let run = draw_run(&[
        &path_arg(&examples_dir().join("fastest-whiteboard-ur5e.toml")),
        "--strict",
    ]);
    assert_success(&run.output);
    let summary = run.summary();
    let fastest = summary["fastest"].as_object().expect("a fastest object");
    let (duration, own) = (
        fastest["duration_s"].as_f64().unwrap(),
        fastest["reference_duration_s"].as_f64().unwrap(),
    );
    assert_eq!(duration, summary["duration_s"].as_f64().unwrap());
    assert!(duration < own && (fastest["speed_up"].as_f64().unwrap() - own / duration).abs() < 1e-12);
    assert_eq!(fastest["safety"].as_f64(), Some(0.9));
    assert_eq!(fastest["within_limits"], Value::Bool(true));
    let binding = fastest["binding"].as_array().unwrap();
    let bound: f64 = binding
        .iter()
        .map(|b| b["seconds"].as_f64().unwrap())
        .sum::<f64>()
        + fastest["unbound_s"].as_f64().unwrap();
    assert!(
        (bound - duration).abs() < 1e-9 * duration,
        "{bound} of {duration} s"
    );
    for b in binding {
        let joint = b["joint"].as_u64().expect("a joint's limit");
        assert!((1..=6).contains(&joint), "{b}");
        assert!(["speed", "torque"].contains(&b["limit"].as_str().unwrap()), "{b}");
    }
    let shares: Vec<f64> = ["torque_utilisation", "speed_utilisation"]
        .iter()
        .flat_map(|k| summary[*k].as_array().unwrap().iter().filter_map(Value::as_f64))
        .collect();
    let largest = shares.iter().copied().fold(0.0, f64::max);
    assert!((0.891..=0.9).contains(&largest), "largest share {largest}");
    let stdout = stdout_of(&run.output);
    let first = &binding[0];
    let named = format!("joint {} {}", first["joint"], first["limit"].as_str().unwrap());
    assert!(
        stdout.contains(&format!("fastest timing: {duration:.3} s")) && stdout.contains(&named),
        "{stdout}"
    );
    let report = run.text("report.html");
    // The page data escapes `<` (no `</script>` can end it early).
    assert!(
        report.contains("\"fastest\":{\"rows\"") && report.contains("\\u003csvg width"),
        "no fastest section"
    );
    assert!(run.file("speed.png").starts_with(b"\x89PNG"));
}
