//! `report.html`: one self-contained page with the summary, the scenario in words,
//! interactive torque plots, the drawing on the wall and a 3D replay of the arm.
//!
//! The page is [`template.html`](template.html) with the run's [`ReportData`] embedded as JSON
//! and the vendored three.js and uPlot (`assets/js/`, refreshed by `scripts/vendor-js.sh`)
//! inlined, so it opens offline and makes no network request. [`ReportRecorder`] keeps the
//! bounded share of the samples the page displays while the run streams them.

mod data;
mod recorder;

pub use data::ReportData;
pub use recorder::ReportRecorder;

use crate::output::write_atomic;
use anyhow::Result;
use std::path::Path;

const TEMPLATE: &str = include_str!("template.html");
const THREE_JS: &str = include_str!("../../../assets/js/three.min.js");
const UPLOT_JS: &str = include_str!("../../../assets/js/uPlot.min.js");
const UPLOT_CSS: &str = include_str!("../../../assets/js/uPlot.min.css");

/// The page for `report`, as HTML text.
pub fn render(report: &ReportData) -> Result<String> {
    // `<` only occurs inside JSON strings, where `\u003c` means the same; so no `</script>`
    // or `<!--` in the data can end the element early.
    let json = serde_json::to_string(report)?.replace('<', "\\u003c");
    let title = html_escape(&format!("scriber: {} on {}", report.scenario_name, report.robot));
    let mut page = String::with_capacity(TEMPLATE.len() + THREE_JS.len() + UPLOT_JS.len() + json.len());
    // Each placeholder occurs once; splitting (not `replace`) keeps the vendored code from
    // being searched for the later placeholders.
    let mut rest = TEMPLATE;
    for (marker, value) in [
        ("{{TITLE}}", title.as_str()),
        ("/*{{UPLOT_CSS}}*/", UPLOT_CSS),
        ("{{DATA}}", json.as_str()),
        ("/*{{UPLOT_JS}}*/", UPLOT_JS),
        ("/*{{THREE_JS}}*/", THREE_JS),
    ] {
        let (before, after) = rest
            .split_once(marker)
            .unwrap_or_else(|| panic!("the report template has no {marker}"));
        page.push_str(before);
        page.push_str(value);
        rest = after;
    }
    page.push_str(rest);
    Ok(page)
}

/// Writes the page for `report` to `path`, atomically.
pub fn write_report(path: &Path, report: &ReportData) -> Result<()> {
    write_atomic(path, render(report)?.as_bytes())
}

fn html_escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every placeholder of the template is filled, in order, and nothing is left of them.
    #[test]
    fn template_placeholders_are_filled() {
        let markers = [
            "{{TITLE}}",
            "/*{{UPLOT_CSS}}*/",
            "{{DATA}}",
            "/*{{UPLOT_JS}}*/",
            "/*{{THREE_JS}}*/",
        ];
        let mut at = 0;
        for marker in markers {
            assert_eq!(TEMPLATE.matches(marker).count(), 1, "{marker}");
            let found = TEMPLATE.find(marker).expect("the marker");
            assert!(found > at, "{marker} comes after the previous marker");
            at = found;
        }
        for (name, code) in [("three", THREE_JS), ("uPlot", UPLOT_JS)] {
            assert!(
                !code.contains("</script"),
                "{name} would end its <script> element"
            );
        }
    }

    /// Text from a scenario cannot end the data element early, and the data reads back.
    #[test]
    fn data_cannot_break_out_of_its_script_element() {
        use scriber::task::scenario::Scenario;
        use scriber::task::simulate::simulate;
        let mut scenario = Scenario::report();
        scenario.name = "</script><script>alert(1)</script><!--".into();
        let mut recorder = crate::output::recorder::RunRecorder::new(&scenario, true);
        let summary = simulate(&scenario.task, |s| {
            recorder.add(s);
            std::ops::ControlFlow::Continue(())
        })
        .expect("the report scenario runs");
        let run = crate::output::run::DrawRun::new(&scenario, summary, 0.0);
        let data = recorder.finish().report_data(&run).expect("a report");
        let page = render(&data).expect("a page");
        assert!(!page.contains("alert(1)</script>") && !page.contains("<script><"));
        let open = r#"<script id="scriber-data" type="application/json">"#;
        let start = page.find(open).expect("the data element") + open.len();
        let end = start + page[start..].find("</script>").expect("its end");
        let data: serde_json::Value = serde_json::from_str(&page[start..end]).expect("JSON");
        assert_eq!(data["scenario_name"].as_str(), Some(scenario.name.as_str()));
        assert!(page.contains("<title>scriber: &lt;/script&gt;"));
    }
}
