//! Bad scenario files: `scriber draw` exits with status 2 naming the file and the field as
//! written, and writes nothing.

use crate::common::{assert_input_error, fixture, path_arg, read_folder, run, scriber, temp_dir};

#[test]
fn bad_scenario_files_fail_with_status_2_naming_file_and_field_and_write_nothing() {
    let missing = path_arg(&fixture("bad/does-not-exist.toml"));
    let cases: Vec<(String, Vec<&str>)> = [
        (
            "bad/unknown-key.toml",
            vec!["unknown-key.toml:4:1: contact.frcition", "line 4"],
        ),
        (
            "bad/misspelt-shape.toml",
            vec!["cirlce", "line 3", "circle", "drawing.shapes[0].shape"],
        ),
        (
            "bad/negative-radius.toml",
            vec!["drawing.shapes[0].radius", "-0.05"],
        ),
        ("bad/negative-force.toml", vec!["contact.force", "-5"]),
        (
            "bad/start-joints-count.toml",
            vec!["start.joints", "expected 6", "got 5"],
        ),
        (
            "bad/unknown-order.toml",
            vec!["drawing.order", "shortest", "random"],
        ),
        ("bad/unknown-robot.toml", vec!["robot", "no-such-arm"]),
        ("bad/syntax-error.toml", vec!["line 2"]),
    ]
    .into_iter()
    .map(|(file, needles)| (path_arg(&fixture(file)), needles))
    .chain([(missing, vec!["cannot read"])])
    .collect();
    for (scenario, needles) in &cases {
        let mut needles: Vec<&str> = needles.clone();
        needles.push(scenario);
        let dir = temp_dir();

        // A new out folder is not created.
        let fresh = dir.path().join("fresh");
        let output = run(scriber().arg("draw").arg(scenario).arg("--out").arg(&fresh));
        assert_input_error(&output, &needles);
        assert!(!fresh.exists(), "{scenario}: the out folder was created");

        // An existing one is left as it was.
        let used = dir.path().join("used");
        std::fs::create_dir(&used).expect("the out folder");
        let precious = b"{\"samples\": 42}\n";
        std::fs::write(used.join("summary.json"), precious).expect("an old summary");
        for extra in [&["--strict"][..], &["--json"], &["--no-plots", "--quiet"]] {
            let output = run(scriber()
                .arg("draw")
                .arg(scenario)
                .args(extra)
                .arg("--out")
                .arg(&used));
            assert_input_error(&output, &needles);
            let files = read_folder(&used);
            assert_eq!(files.keys().collect::<Vec<_>>(), ["summary.json"], "{scenario}");
            assert_eq!(
                files["summary.json"], precious,
                "{scenario}: summary.json was touched"
            );
        }
    }
}

#[test]
fn bad_drawing_scale_is_named_as_in_the_file() {
    let dir = temp_dir();
    let scenario = dir.path().join("scale.toml");
    std::fs::write(&scenario, "[drawing]\nscale = 0.0\n").expect("a scenario");
    let output = run(scriber()
        .arg("draw")
        .arg(scenario)
        .arg("--out")
        .arg(dir.path().join("out")));
    assert_input_error(&output, &["scale.toml", "drawing.scale"]);
}

#[test]
fn bad_timing_values_are_named_as_in_the_file() {
    let dir = temp_dir();
    for (text, field) in [
        (
            "[timing]\nsamples_per_segment = 0\n",
            "timing.samples_per_segment",
        ),
        ("[timing]\nsegment_duration = -1.0\n", "timing.segment_duration"),
    ] {
        let scenario = dir.path().join("timing.toml");
        std::fs::write(&scenario, text).expect("a scenario");
        let output = run(scriber()
            .arg("draw")
            .arg(scenario)
            .arg("--out")
            .arg(dir.path().join("out")));
        assert_input_error(&output, &["timing.toml", field]);
    }
}
