//! The catalogue of errors in `docs/errors.md` is what `scriber` prints: each example's
//! files are written to an empty folder, its command runs there, and its output and exit
//! status must be exactly those shown (`scripts/update-errors-doc.py` regenerates them).

use assert_cmd::Command;
use std::collections::BTreeMap;

const DOC: &str = include_str!("../../../../docs/errors.md");

/// One `console` block: the files its section set before it, the arguments, the expected
/// output and exit status.
struct Example {
    files: BTreeMap<String, String>,
    args: Vec<String>,
    printed: String,
    status: i32,
}

fn examples() -> Vec<Example> {
    let lines: Vec<&str> = DOC.lines().collect();
    let block_end = |from: usize| {
        from + lines[from..]
            .iter()
            .position(|l| *l == "```")
            .expect("a closed block")
    };
    let mut examples = Vec::new();
    let mut files = BTreeMap::new();
    let mut i = 0;
    while i < lines.len() {
        let line = lines[i];
        if line.starts_with("## ") {
            files.clear();
        }
        // ```toml file=NAME, ```xml file=NAME, ...
        let file_block = line
            .strip_prefix("```")
            .and_then(|info| info.split_once(" file="))
            .map(|(_, name)| name);
        if let Some(name) = file_block {
            let end = block_end(i + 1);
            files.insert(name.to_string(), lines[i + 1..end].join("\n") + "\n");
            i = end + 1;
            continue;
        }
        if line == "```console" {
            let end = block_end(i + 1);
            let block = &lines[i + 1..end];
            let args = block[0]
                .strip_prefix("$ scriber ")
                .expect("a `$ scriber` command");
            assert_eq!(block[block.len() - 2], "$ echo $?", "{block:?}");
            examples.push(Example {
                files: files.clone(),
                args: args.split_whitespace().map(str::to_string).collect(),
                printed: block[1..block.len() - 2].join("\n"),
                status: block[block.len() - 1].parse().expect("an exit status"),
            });
            i = end + 1;
            continue;
        }
        i += 1;
    }
    examples
}

#[test]
fn every_catalogued_error_prints_what_the_catalogue_shows() {
    let examples = examples();
    assert!(examples.len() >= 20, "only {} examples found", examples.len());
    for example in &examples {
        let folder = tempfile::tempdir().expect("a temporary folder");
        for (name, text) in &example.files {
            std::fs::write(folder.path().join(name), text).expect("an example file");
        }
        let output = Command::cargo_bin("scriber")
            .expect("the scriber binary")
            .args(&example.args)
            .current_dir(folder.path())
            .output()
            .expect("scriber runs");
        let stdout = String::from_utf8_lossy(&output.stdout);
        let stderr = String::from_utf8_lossy(&output.stderr);
        let printed = format!("{stdout}{stderr}");
        let command = example.args.join(" ");
        assert_eq!(
            printed.trim_end(),
            example.printed,
            "`scriber {command}` printed something else than docs/errors.md shows"
        );
        assert_eq!(output.status.code(), Some(example.status), "scriber {command}");
        if example.status == 2 {
            assert!(
                stdout.is_empty(),
                "scriber {command}: bad input prints nothing on stdout"
            );
            assert!(
                !folder.path().join("out").exists(),
                "scriber {command}: wrote an output folder"
            );
        }
    }
}

/// A message that quotes a pathological input is cut at the terminal: no line beyond 480
/// characters (its middle replaced by a note saying how much was cut), no report beyond
/// 4 KiB.
#[test]
fn pathological_inputs_give_short_messages() {
    let huge = "x".repeat(200_000);
    let cases = [
        // A semantic error quoting a 200 kB value.
        format!("[solver]\nmethod = \"{huge}\"\n"),
        // A syntax error on a 200 kB line: the snippet is a window around the culprit.
        format!("name = \"{huge}\n"),
        format!("name = [{}\"oops\" x]\n", "1, ".repeat(70_000)),
    ];
    for text in &cases {
        let folder = tempfile::tempdir().expect("a temporary folder");
        std::fs::write(folder.path().join("scenario.toml"), text).expect("the scenario");
        let output = Command::cargo_bin("scriber")
            .expect("the scriber binary")
            .args(["draw", "scenario.toml", "--out", "out"])
            .current_dir(folder.path())
            .output()
            .expect("scriber runs");
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert_eq!(output.status.code(), Some(2), "{stderr}");
        assert!(stderr.starts_with("error: scenario.toml:"), "{stderr}");
        assert!(stderr.len() <= 4096 + 64, "{} bytes", stderr.len());
        for line in stderr.lines() {
            assert!(
                line.chars().count() <= 480,
                "a line of {} characters",
                line.chars().count()
            );
        }
    }
}
