//! The verdict in `summary.json` and the printed summary, the force headroom checked by
//! re-running at it, a link through the wall, and a drawing out of reach.

use crate::common::{
    assert_input_error, assert_no_panic, assert_success, close, draw_run, fixture, key, numbers, path_arg,
    report_run, stderr_of, stdout_of, temp_dir,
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
    assert!(
        stdout.contains(&format!("force headroom: up to {:.3} N", smallest.0)),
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
