//! `report.html`: self-contained, with bounded display data, the scenario and the inertial
//! part embedded, each broken limit listed once; `--no-report` skips it.

use crate::common::{
    assert_outputs, assert_success, close, draw_run, fixture, key, matrix, numbers, path_arg, report_run,
    whiteboard_run, OUTPUTS,
};
use serde_json::Value;

/// The JSON embedded in a report page.
fn report_data(page: &str) -> Value {
    let open = r#"<script id="scriber-data" type="application/json">"#;
    let start = page.find(open).expect("the report embeds its data") + open.len();
    let end = start + page[start..].find("</script>").expect("the data element ends");
    serde_json::from_str(&page[start..end]).expect("the embedded data is JSON")
}

/// Resource loads from the network in a page: `src=`/`href=` attributes, CSS `url()` and
/// `@import`, and `fetch` of an absolute http(s) address.
fn network_loads(page: &str) -> Vec<String> {
    let lower = page.to_ascii_lowercase();
    let mut found = Vec::new();
    for lead in ["src=", "href=", "url(", "@import", "fetch("] {
        for (at, _) in lower.match_indices(lead) {
            let rest = lower[at + lead.len()..].trim_start_matches([' ', '"', '\'', '(']);
            if rest.starts_with("http://") || rest.starts_with("https://") || rest.starts_with("//") {
                found.push(page[at..(at + 80).min(page.len())].to_string());
            }
        }
    }
    found
}

#[test]
fn draw_writes_a_self_contained_report_with_bounded_display_data() {
    let run = report_run();
    assert_success(&run.output);
    let page = run.text("report.html");
    assert!(page.starts_with("<!DOCTYPE html>") && page.trim_end().ends_with("</html>"));
    // Everything is inlined: one <script> for the data and three for code, none loaded.
    assert_eq!(network_loads(page), Vec::<String>::new());
    assert!(
        !page.contains("<script src") && !page.contains("<link "),
        "nothing is loaded"
    );
    assert!(
        page.len() < 3_000_000,
        "the default report is {} bytes",
        page.len()
    );

    let data = report_data(page);
    let summary = run.summary();
    let samples = key(&summary, "samples").as_u64().expect("a count") as usize;
    let replay = &data["replay"];
    let times = numbers(&replay["time"]);
    let shown = times.len();
    assert!(
        shown > 100 && shown <= 2001,
        "{shown} replay samples of {samples}"
    );
    assert!(times.windows(2).all(|w| w[0] < w[1]), "replay times increase");
    assert_eq!(times[0], 0.0);
    assert_eq!(
        times[shown - 1],
        key(&summary, "duration_s").as_f64().expect("a time")
    );
    let k = replay["points_per_sample"].as_u64().expect("a count") as usize;
    assert_eq!(numbers(&replay["chain"]).len(), 3 * k * shown);
    assert_eq!(numbers(&replay["tcp_axes"]).len(), 9 * shown);
    assert_eq!(replay["pen_down"].as_array().expect("flags").len(), shown);
    let torques = &data["torques"];
    let plot_times = numbers(&torques["time"]);
    assert!(plot_times.len() <= 2000 && plot_times.len() > 100);
    // The display keeps each joint's extremes (min/max decimation): the same as the summary's
    // to the display's rounding (6 significant digits).
    let (max, min) = (
        numbers(&summary["torque"]["max"]),
        numbers(&summary["torque"]["min"]),
    );
    let joints = torques["joints"].as_array().expect("joints");
    assert_eq!(joints.len(), 6);
    for (j, curves) in joints.iter().enumerate() {
        let total = numbers(&curves["total"]);
        assert_eq!(total.len(), plot_times.len());
        let hi = total.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let lo = total.iter().copied().fold(f64::INFINITY, f64::min);
        let tol = 1e-5 * (1.0 + max[j].abs().max(min[j].abs()));
        assert!(
            close(hi, max[j], tol) && close(lo, min[j], tol),
            "joint {}: {lo}..{hi}",
            j + 1
        );
    }
    // The drawing on the wall: the pen's path starts where the ideal one does.
    let drawn = matrix(&data["wall_path"]["drawn_mm"]);
    let ideal = matrix(&data["wall_path"]["ideal_mm"]);
    assert_eq!(drawn.len(), shown);
    assert!(close(drawn[0][0], ideal[0][0], 1e-3) && close(drawn[0][1], ideal[0][1], 1e-3));
}

#[test]
fn no_report_skips_report_html() {
    let run = draw_run(&[&path_arg(&fixture("tiny.toml")), "--no-report", "--quiet"]);
    assert_success(&run.output);
    let expected: Vec<&str> = OUTPUTS.iter().copied().filter(|&n| n != "report.html").collect();
    assert_outputs(&run, &expected);
}

#[test]
fn an_example_report_embeds_its_scenario_and_the_inertial_part() {
    let run = whiteboard_run();
    let data = report_data(run.text("report.html"));
    assert_eq!(data["scenario_name"].as_str(), Some("whiteboard-ur5e"));
    assert_eq!(data["robot"].as_str(), Some("ur5e"));
    assert_eq!(data["torques"]["inertial"].as_bool(), Some(true));
    let words: Vec<&str> = data["scenario"]
        .as_array()
        .expect("rows")
        .iter()
        .map(|row| row[0].as_str().expect("a topic"))
        .collect();
    for topic in [
        "robot", "tool", "wall", "drawing", "force", "timing", "solver", "torques",
    ] {
        assert!(words.contains(&topic), "{topic} in {words:?}");
    }
    // Speed use beside torque use: the summary table's rows carry what summary.json says.
    let summary = run.summary();
    for (j, row) in data["summary"]["joints"]
        .as_array()
        .expect("rows")
        .iter()
        .enumerate()
    {
        let peak = &summary["speed_peak"][j];
        assert_eq!(row["peak_speed"].as_f64(), peak["value"].as_f64().map(f64::abs));
        assert_eq!(row["peak_speed_time_s"], peak["time_s"]);
        assert_eq!(row["speed_limit"], summary["speed_limit"][j]);
        assert_eq!(row["speed_utilisation"], summary["speed_utilisation"][j]);
        assert_eq!(row["speed_unit"].as_str(), Some("rad/s"));
    }
}

#[test]
fn a_report_lists_each_broken_limit_once_and_keeps_the_other_warnings() {
    let run = draw_run(&[&path_arg(&fixture("crushing-ur3.toml")), "--quiet"]);
    let summary = run.summary();
    let data = report_data(run.text("report.html"));
    let violations = data["summary"]["violations"].as_array().expect("a list");
    let warnings = data["summary"]["warnings"].as_array().expect("a list");
    let all = key(&summary, "warnings").as_array().expect("a list");
    assert_eq!(
        violations.len(),
        key(&summary, "violations").as_array().expect("a list").len()
    );
    assert!(!violations.is_empty(), "the crushing scenario breaks ratings");
    assert_eq!(warnings.len() + violations.len(), all.len());
    for v in violations {
        assert!(!warnings.contains(&v["text"]), "{} is listed twice", v["text"]);
        assert!(
            all.contains(&v["text"]),
            "{} is a warning of the summary",
            v["text"]
        );
    }
    // summary.json's typed warnings list each once too, with their kind, in the same order
    // as the page's.
    let typed = key(&summary, "warnings_typed").as_array().expect("a list");
    assert_eq!(typed.len(), warnings.len());
    for w in typed {
        let kind = w["kind"].as_str().expect("a kind");
        assert!(
            ["singular", "acceleration_spike", "open_shape"].contains(&kind),
            "{kind}"
        );
    }
}
