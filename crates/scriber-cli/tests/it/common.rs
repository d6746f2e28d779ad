//! Helpers shared by the command's tests: the `scriber` command, a fresh temporary folder for
//! each test, the paths of the fixtures, checks of what a run printed, and `scriber draw` runs
//! with every file they wrote. The two long runs (the default report scenario, 5001 samples,
//! and the whiteboard example with full dynamics) are made once per test binary and shared:
//! their outputs are read into memory and their folder is removed.

use assert_cmd::Command;
use serde_json::{Map, Value};
use std::collections::BTreeMap;
use std::ffi::OsStr;
use std::path::{Path, PathBuf};
use std::process::Output;
use std::sync::OnceLock;
use tempfile::TempDir;

/// Every file `scriber draw` writes.
pub const OUTPUTS: [&str; 7] = [
    "trajectory.csv",
    "report.html",
    "summary.json",
    "shape.svg",
    "shape.png",
    "torques.svg",
    "torques.png",
];

/// The files `scriber draw --no-plots` writes.
pub const DATA_OUTPUTS: [&str; 3] = ["trajectory.csv", "summary.json", "report.html"];

// ---------------------------------------------------------------------------------------------
// The command and its output

pub fn scriber() -> Command {
    Command::cargo_bin("scriber").expect("the scriber binary is built")
}

/// A fresh temporary folder for one test.
pub fn temp_dir() -> TempDir {
    tempfile::Builder::new()
        .prefix("scriber-cli-test-")
        .tempdir()
        .expect("a temporary folder")
}

pub fn manifest_dir() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// A fixture of these tests (`crates/scriber-cli/tests/data`).
pub fn fixture(name: &str) -> PathBuf {
    manifest_dir().join("tests/data").join(name)
}

/// A reference file of the library (`crates/scriber/tests/data`).
pub fn reference(name: &str) -> PathBuf {
    manifest_dir().join("../scriber/tests/data").join(name)
}

pub fn examples_dir() -> PathBuf {
    manifest_dir().join("../../examples")
}

pub fn path_arg(path: &Path) -> String {
    path.to_str().expect("a UTF-8 path").to_string()
}

/// Comma-separated, with round-trip precision (`{:?}` of f64).
pub fn list(values: &[f64]) -> String {
    values
        .iter()
        .map(|v| format!("{v:?}"))
        .collect::<Vec<_>>()
        .join(",")
}

pub fn stdout_of(output: &Output) -> String {
    String::from_utf8(output.stdout.clone()).expect("stdout is UTF-8")
}

pub fn stderr_of(output: &Output) -> String {
    String::from_utf8(output.stderr.clone()).expect("stderr is UTF-8")
}

pub fn run(command: &mut Command) -> Output {
    command.output().expect("scriber starts")
}

pub fn assert_no_panic(output: &Output) {
    let stderr = stderr_of(output);
    assert!(!stderr.contains("panicked"), "scriber panicked:\n{stderr}");
}

pub fn assert_success(output: &Output) {
    assert_no_panic(output);
    assert!(
        output.status.success(),
        "scriber failed with {:?}:\n{}",
        output.status,
        stderr_of(output)
    );
}

/// Bad input: exit status 2, `error: ...` on stderr that contains every needle, nothing on
/// stdout, no panic. The message is one line, then a line per cause (`  caused by: ...`)
/// and, for a TOML error, the snippet under it (`  --> line L, column C`, `  |`, `L | ...`).
pub fn assert_input_error(output: &Output, needles: &[&str]) {
    let stderr = stderr_of(output);
    assert_no_panic(output);
    assert_eq!(
        output.status.code(),
        Some(2),
        "expected exit status 2, stderr:\n{stderr}"
    );
    assert!(
        output.stdout.is_empty(),
        "expected nothing on stdout, got:\n{}",
        stdout_of(output)
    );
    assert!(
        stderr.starts_with("error: "),
        "stderr should start with `error: `:\n{stderr}"
    );
    let snippet_line = |line: &str| {
        let gutter = line.trim_start();
        gutter.starts_with("--> line ")
            || gutter.starts_with('|')
            || gutter
                .split_once(" | ")
                .is_some_and(|(number, _)| number.parse::<usize>().is_ok())
    };
    for line in stderr.trim_end().lines().skip(1) {
        assert!(
            line.starts_with("  caused by: ") || snippet_line(line),
            "after the first, each line should be a cause or a snippet line, not {line:?}:\n{stderr}"
        );
    }
    for needle in needles {
        assert!(
            stderr.contains(needle),
            "the message should name {needle:?}:\n{stderr}"
        );
    }
}

/// The one JSON object that makes up `text` (anything more is an error).
pub fn single_json_object(text: &str) -> Map<String, Value> {
    let mut stream = serde_json::Deserializer::from_str(text).into_iter::<Value>();
    let first = stream
        .next()
        .expect("a JSON value on stdout")
        .unwrap_or_else(|e| panic!("stdout is not JSON ({e}):\n{text}"));
    assert!(
        stream.next().is_none(),
        "more than one JSON value on stdout:\n{text}"
    );
    match first {
        Value::Object(map) => map,
        other => panic!("expected a JSON object, got {other}"),
    }
}

/// `scriber eval ARGS --json`, which must succeed and print one JSON object.
pub fn eval_json<I, S>(args: I) -> Map<String, Value>
where
    I: IntoIterator<Item = S>,
    S: AsRef<OsStr>,
{
    let output = run(scriber().arg("eval").args(args).arg("--json"));
    assert_success(&output);
    assert!(
        output.stderr.is_empty(),
        "eval --json wrote to stderr:\n{}",
        stderr_of(&output)
    );
    let stdout = stdout_of(&output);
    assert_eq!(
        stdout.trim_end().lines().count(),
        1,
        "eval --json should print one line:\n{stdout}"
    );
    single_json_object(&stdout)
}

pub fn numbers(value: &Value) -> Vec<f64> {
    value
        .as_array()
        .unwrap_or_else(|| panic!("expected an array of numbers, got {value}"))
        .iter()
        .map(|v| v.as_f64().unwrap_or_else(|| panic!("expected a number, got {v}")))
        .collect()
}

pub fn matrix(value: &Value) -> Vec<Vec<f64>> {
    value
        .as_array()
        .unwrap_or_else(|| panic!("expected an array of rows, got {value}"))
        .iter()
        .map(numbers)
        .collect()
}

pub fn key<'a>(map: &'a Map<String, Value>, name: &str) -> &'a Value {
    map.get(name)
        .unwrap_or_else(|| panic!("no key `{name}` in {}", Value::Object(map.clone())))
}

/// `a` and `b` agree to `tol`, relative to their size but never tighter than `tol` absolute.
pub fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * a.abs().max(b.abs()).max(1.0)
}

pub fn assert_all_close(what: &str, actual: &[f64], expected: &[f64], tol: f64) {
    assert_eq!(
        actual.len(),
        expected.len(),
        "{what}: {} values, expected {}",
        actual.len(),
        expected.len()
    );
    for (i, (a, e)) in actual.iter().zip(expected).enumerate() {
        assert!(
            close(*a, *e, tol),
            "{what}[{i}]: {a:?} against {e:?} (tolerance {tol:e})"
        );
    }
}

// ---------------------------------------------------------------------------------------------
// Draw runs

/// A CSV file read into strings, with columns looked up by name.
pub struct Table {
    pub header: Vec<String>,
    pub rows: Vec<Vec<String>>,
}

impl Table {
    pub fn parse(text: &str) -> Table {
        let mut reader = csv::Reader::from_reader(text.as_bytes());
        let header = reader
            .headers()
            .expect("a CSV header")
            .iter()
            .map(str::to_string)
            .collect();
        let rows = reader
            .records()
            .map(|r| r.expect("a CSV record").iter().map(str::to_string).collect())
            .collect();
        Table { header, rows }
    }

    pub fn column(&self, name: &str) -> usize {
        self.header
            .iter()
            .position(|h| h == name)
            .unwrap_or_else(|| panic!("no column `{name}` in {:?}", self.header))
    }

    pub fn text(&self, row: usize, name: &str) -> &str {
        &self.rows[row][self.column(name)]
    }

    pub fn value(&self, row: usize, name: &str) -> f64 {
        let text = self.text(row, name);
        text.parse()
            .unwrap_or_else(|e| panic!("row {row}, {name}: `{text}` is not a number ({e})"))
    }

    /// Number of joints (the `tau<i>_...` columns).
    pub fn dof(&self) -> usize {
        self.header.iter().filter(|h| h.starts_with("tau")).count()
    }

    /// The texts of `prefix1_unit`, `prefix2_unit`, ... joined by commas, exactly as printed.
    pub fn joint_list(&self, row: usize, prefix: &str, unit: &str) -> String {
        (1..=self.dof())
            .map(|j| self.text(row, &format!("{prefix}{j}_{unit}")).to_string())
            .collect::<Vec<_>>()
            .join(",")
    }

    pub fn joint_values(&self, row: usize, prefix: &str, unit: &str) -> Vec<f64> {
        (1..=self.dof())
            .map(|j| self.value(row, &format!("{prefix}{j}_{unit}")))
            .collect()
    }

    /// About `count` row indices spread evenly over the run, the first and last included.
    pub fn spread(&self, count: usize) -> Vec<usize> {
        let last = self.rows.len() - 1;
        let mut rows: Vec<usize> = (0..count).map(|k| k * last / (count - 1)).collect();
        rows.push(1);
        rows.sort_unstable();
        rows.dedup();
        rows
    }
}

/// One `scriber draw` run: its output and the content of every file in its out folder.
pub struct DrawRun {
    pub output: Output,
    pub files: BTreeMap<String, Vec<u8>>,
    table: OnceLock<Table>,
}

impl DrawRun {
    pub fn file(&self, name: &str) -> &[u8] {
        self.files
            .get(name)
            .unwrap_or_else(|| panic!("{name} was not written; files: {:?}", self.names()))
    }

    pub fn text(&self, name: &str) -> &str {
        std::str::from_utf8(self.file(name)).expect("a UTF-8 file")
    }

    pub fn names(&self) -> Vec<&str> {
        self.files.keys().map(String::as_str).collect()
    }

    pub fn summary(&self) -> Map<String, Value> {
        single_json_object(self.text("summary.json"))
    }

    pub fn table(&self) -> &Table {
        self.table
            .get_or_init(|| Table::parse(self.text("trajectory.csv")))
    }
}

/// Every file in `dir` (not recursive), by name, with its content.
pub fn read_folder(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    let mut files = BTreeMap::new();
    if !dir.exists() {
        return files;
    }
    for entry in std::fs::read_dir(dir).expect("a readable folder") {
        let entry = entry.expect("a folder entry");
        let name = entry.file_name().to_string_lossy().into_owned();
        files.insert(name, std::fs::read(entry.path()).expect("a readable file"));
    }
    files
}

/// `scriber draw ARGS --out <fresh folder>`; collects the folder's files and removes it.
pub fn draw_run(args: &[&str]) -> DrawRun {
    let dir = temp_dir();
    let out = dir.path().join("out");
    let output = run(scriber()
        .current_dir(dir.path())
        .arg("draw")
        .args(args)
        .arg("--out")
        .arg(&out));
    DrawRun {
        output,
        files: read_folder(&out),
        table: OnceLock::new(),
    }
}

/// `scriber draw` with no scenario (the founding report's), with plots; made once.
pub fn report_run() -> &'static DrawRun {
    static RUN: OnceLock<DrawRun> = OnceLock::new();
    RUN.get_or_init(|| draw_run(&[]))
}

/// `scriber draw examples/whiteboard-ur5e.toml`, with plots; made once.
pub fn whiteboard_run() -> &'static DrawRun {
    static RUN: OnceLock<DrawRun> = OnceLock::new();
    RUN.get_or_init(|| draw_run(&[&path_arg(&examples_dir().join("whiteboard-ur5e.toml"))]))
}

/// A run wrote exactly `expected` (so no temporary file either), each file well formed, and
/// a summary that agrees with the trajectory.
pub fn assert_outputs(run: &DrawRun, expected: &[&str]) {
    let mut expected: Vec<&str> = expected.to_vec();
    expected.sort_unstable();
    assert_eq!(run.names(), expected, "the files in the out folder");
    for (name, content) in &run.files {
        assert!(!content.is_empty(), "{name} is empty");
        if name.ends_with(".png") {
            assert!(content.starts_with(b"\x89PNG\r\n\x1a\n"), "{name} is not a PNG");
        }
        if name.ends_with(".svg") {
            let text = std::str::from_utf8(content).expect("an SVG is text");
            assert!(
                text.contains("<svg") && text.trim_end().ends_with("</svg>"),
                "{name} is not an SVG"
            );
        }
    }
    let summary = run.summary();
    let samples = key(&summary, "samples").as_u64().expect("samples is a count");
    assert_eq!(
        samples as usize,
        run.table().rows.len(),
        "summary samples against CSV rows"
    );
}
