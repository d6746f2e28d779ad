//! Integration tests of the `scriber` command: what it prints, what it writes, and how it
//! fails.
//!
//! Every test works in a fresh temporary folder. The two long runs (the default report
//! scenario, 5001 samples, and the whiteboard example with full dynamics) are made once per
//! test binary and shared: their outputs are read into memory and their folder is removed.

use assert_cmd::Command;
use serde_json::{Map, Value};
use std::collections::BTreeMap;
use std::ffi::OsStr;
use std::path::{Path, PathBuf};
use std::process::Output;
use std::sync::OnceLock;
use tempfile::TempDir;

/// The built-in robot models, in the order `scriber robots` lists them.
const BUILT_IN: [&str; 8] = [
    "ur3-report",
    "ur3",
    "ur3e",
    "ur5",
    "ur5e",
    "ur10",
    "ur10e",
    "ur16e",
];

/// Every file `scriber draw` writes.
const OUTPUTS: [&str; 7] = [
    "trajectory.csv",
    "report.html",
    "summary.json",
    "shape.svg",
    "shape.png",
    "torques.svg",
    "torques.png",
];

/// The files `scriber draw --no-plots` writes.
const DATA_OUTPUTS: [&str; 3] = ["trajectory.csv", "summary.json", "report.html"];

// ---------------------------------------------------------------------------------------------
// Helpers

fn scriber() -> Command {
    Command::cargo_bin("scriber").expect("the scriber binary is built")
}

/// A fresh temporary folder for one test.
fn temp_dir() -> TempDir {
    tempfile::Builder::new()
        .prefix("scriber-cli-test-")
        .tempdir()
        .expect("a temporary folder")
}

fn manifest_dir() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// A fixture of these tests (`crates/scriber-cli/tests/data`).
fn fixture(name: &str) -> PathBuf {
    manifest_dir().join("tests/data").join(name)
}

/// A reference file of the library (`crates/scriber/tests/data`).
fn reference(name: &str) -> PathBuf {
    manifest_dir().join("../scriber/tests/data").join(name)
}

fn examples_dir() -> PathBuf {
    manifest_dir().join("../../examples")
}

fn path_arg(path: &Path) -> String {
    path.to_str().expect("a UTF-8 path").to_string()
}

/// Comma-separated, with round-trip precision (`{:?}` of f64).
fn list(values: &[f64]) -> String {
    values
        .iter()
        .map(|v| format!("{v:?}"))
        .collect::<Vec<_>>()
        .join(",")
}

fn stdout_of(output: &Output) -> String {
    String::from_utf8(output.stdout.clone()).expect("stdout is UTF-8")
}

fn stderr_of(output: &Output) -> String {
    String::from_utf8(output.stderr.clone()).expect("stderr is UTF-8")
}

fn run(command: &mut Command) -> Output {
    command.output().expect("scriber starts")
}

fn assert_no_panic(output: &Output) {
    let stderr = stderr_of(output);
    assert!(!stderr.contains("panicked"), "scriber panicked:\n{stderr}");
}

fn assert_success(output: &Output) {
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
fn assert_input_error(output: &Output, needles: &[&str]) {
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
fn single_json_object(text: &str) -> Map<String, Value> {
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
fn eval_json<I, S>(args: I) -> Map<String, Value>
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

fn numbers(value: &Value) -> Vec<f64> {
    value
        .as_array()
        .unwrap_or_else(|| panic!("expected an array of numbers, got {value}"))
        .iter()
        .map(|v| v.as_f64().unwrap_or_else(|| panic!("expected a number, got {v}")))
        .collect()
}

fn matrix(value: &Value) -> Vec<Vec<f64>> {
    value
        .as_array()
        .unwrap_or_else(|| panic!("expected an array of rows, got {value}"))
        .iter()
        .map(numbers)
        .collect()
}

fn key<'a>(map: &'a Map<String, Value>, name: &str) -> &'a Value {
    map.get(name)
        .unwrap_or_else(|| panic!("no key `{name}` in {}", Value::Object(map.clone())))
}

/// `a` and `b` agree to `tol`, relative to their size but never tighter than `tol` absolute.
fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * a.abs().max(b.abs()).max(1.0)
}

fn assert_all_close(what: &str, actual: &[f64], expected: &[f64], tol: f64) {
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

/// Solves the square system `a x = b` by Gaussian elimination with partial pivoting.
fn solve(mut a: Vec<Vec<f64>>, mut b: Vec<f64>) -> Vec<f64> {
    let n = b.len();
    for col in 0..n {
        let pivot = (col..n)
            .max_by(|&i, &j| a[i][col].abs().total_cmp(&a[j][col].abs()))
            .expect("a non-empty system");
        a.swap(col, pivot);
        b.swap(col, pivot);
        let (done, rest) = a.split_at_mut(col + 1);
        let pivot_row = &done[col];
        for (offset, row) in rest.iter_mut().enumerate() {
            let factor = row[col] / pivot_row[col];
            for (x, p) in row.iter_mut().zip(pivot_row).skip(col) {
                *x -= factor * p;
            }
            b[col + 1 + offset] -= factor * b[col];
        }
    }
    let mut x = vec![0.0; n];
    for row in (0..n).rev() {
        let known: f64 = (row + 1..n).map(|k| a[row][k] * x[k]).sum();
        x[row] = (b[row] - known) / a[row][row];
    }
    x
}

/// A CSV file read into strings, with columns looked up by name.
struct Table {
    header: Vec<String>,
    rows: Vec<Vec<String>>,
}

impl Table {
    fn parse(text: &str) -> Table {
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

    fn column(&self, name: &str) -> usize {
        self.header
            .iter()
            .position(|h| h == name)
            .unwrap_or_else(|| panic!("no column `{name}` in {:?}", self.header))
    }

    fn text(&self, row: usize, name: &str) -> &str {
        &self.rows[row][self.column(name)]
    }

    fn value(&self, row: usize, name: &str) -> f64 {
        let text = self.text(row, name);
        text.parse()
            .unwrap_or_else(|e| panic!("row {row}, {name}: `{text}` is not a number ({e})"))
    }

    /// Number of joints (the `tau<i>_...` columns).
    fn dof(&self) -> usize {
        self.header.iter().filter(|h| h.starts_with("tau")).count()
    }

    /// The texts of `prefix1_unit`, `prefix2_unit`, ... joined by commas, exactly as printed.
    fn joint_list(&self, row: usize, prefix: &str, unit: &str) -> String {
        (1..=self.dof())
            .map(|j| self.text(row, &format!("{prefix}{j}_{unit}")).to_string())
            .collect::<Vec<_>>()
            .join(",")
    }

    fn joint_values(&self, row: usize, prefix: &str, unit: &str) -> Vec<f64> {
        (1..=self.dof())
            .map(|j| self.value(row, &format!("{prefix}{j}_{unit}")))
            .collect()
    }

    /// About `count` row indices spread evenly over the run, the first and last included.
    fn spread(&self, count: usize) -> Vec<usize> {
        let last = self.rows.len() - 1;
        let mut rows: Vec<usize> = (0..count).map(|k| k * last / (count - 1)).collect();
        rows.push(1);
        rows.sort_unstable();
        rows.dedup();
        rows
    }
}

/// One `scriber draw` run: its output and the content of every file in its out folder.
struct DrawRun {
    output: Output,
    files: BTreeMap<String, Vec<u8>>,
    table: OnceLock<Table>,
}

impl DrawRun {
    fn file(&self, name: &str) -> &[u8] {
        self.files
            .get(name)
            .unwrap_or_else(|| panic!("{name} was not written; files: {:?}", self.names()))
    }

    fn text(&self, name: &str) -> &str {
        std::str::from_utf8(self.file(name)).expect("a UTF-8 file")
    }

    fn names(&self) -> Vec<&str> {
        self.files.keys().map(String::as_str).collect()
    }

    fn summary(&self) -> Map<String, Value> {
        single_json_object(self.text("summary.json"))
    }

    fn table(&self) -> &Table {
        self.table
            .get_or_init(|| Table::parse(self.text("trajectory.csv")))
    }
}

/// Every file in `dir` (not recursive), by name, with its content.
fn read_folder(dir: &Path) -> BTreeMap<String, Vec<u8>> {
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
fn draw_run(args: &[&str]) -> DrawRun {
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
fn report_run() -> &'static DrawRun {
    static RUN: OnceLock<DrawRun> = OnceLock::new();
    RUN.get_or_init(|| draw_run(&[]))
}

/// `scriber draw examples/whiteboard-ur5e.toml`, with plots; made once.
fn whiteboard_run() -> &'static DrawRun {
    static RUN: OnceLock<DrawRun> = OnceLock::new();
    RUN.get_or_init(|| draw_run(&[&path_arg(&examples_dir().join("whiteboard-ur5e.toml"))]))
}

/// A run wrote exactly `expected` (so no temporary file either), each file well formed, and
/// a summary that agrees with the trajectory.
fn assert_outputs(run: &DrawRun, expected: &[&str]) {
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

// ---------------------------------------------------------------------------------------------
// 1. scriber eval --json

/// The samples of a Pinocchio reference file (`crates/scriber/tests/data/NAME.ref.json`).
fn reference_samples(name: &str) -> Vec<Map<String, Value>> {
    let path = reference(&format!("{name}.ref.json"));
    let text = std::fs::read_to_string(&path).expect("the reference file");
    let file: Value = serde_json::from_str(&text).expect("the reference is JSON");
    file["samples"]
        .as_array()
        .expect("a list of samples")
        .iter()
        .map(|s| s.as_object().expect("a sample object").clone())
        .collect()
}

/// `eval --json` at a reference sample of `NAME.toml`, passed by path.
fn eval_reference_sample(name: &str, sample: &Map<String, Value>) -> Map<String, Value> {
    let robot = path_arg(&reference(&format!("{name}.toml")));
    let mut args = vec!["--robot".to_string(), robot];
    for k in ["q", "qd", "qdd", "wrench"] {
        args.push(format!("--{k}={}", list(&numbers(key(sample, k)))));
    }
    eval_json(&args)
}

fn assert_eval_contract(out: &Map<String, Value>, n: usize) {
    let pose = matrix(key(out, "pose"));
    assert_eq!(pose.len(), 4, "pose has 4 rows");
    assert!(pose.iter().all(|r| r.len() == 4), "pose rows have 4 values");
    assert_eq!(pose[3], vec![0.0, 0.0, 0.0, 1.0], "pose is homogeneous");
    let jacobian = matrix(key(out, "jacobian"));
    assert_eq!(jacobian.len(), 6, "the Jacobian has 6 rows");
    assert!(
        jacobian.iter().all(|r| r.len() == n),
        "Jacobian rows have {n} values"
    );
    assert_eq!(numbers(key(out, "gravity")).len(), n, "gravity has {n} values");
    let mass = matrix(key(out, "mass_matrix"));
    assert_eq!(mass.len(), n, "the mass matrix has {n} rows");
    assert!(
        mass.iter().all(|r| r.len() == n),
        "mass matrix rows have {n} values"
    );
    assert_eq!(numbers(key(out, "tau")).len(), n, "tau has {n} values");
}

fn assert_matches_reference(name: &str) {
    let samples = reference_samples(name);
    assert!(samples.len() >= 5, "{name}: at least 5 reference samples");
    for (s, sample) in samples.iter().enumerate() {
        let n = numbers(key(sample, "q")).len();
        let out = eval_reference_sample(name, sample);
        assert_eval_contract(&out, n);
        for k in ["pose", "jacobian", "mass_matrix"] {
            let (actual, expected) = (matrix(key(&out, k)), matrix(key(sample, k)));
            assert_eq!(actual.len(), expected.len(), "{name} sample {s}: rows of {k}");
            for (r, (a, e)) in actual.iter().zip(&expected).enumerate() {
                assert_all_close(&format!("{name} sample {s}: {k}[{r}]"), a, e, 1e-9);
            }
        }
        for k in ["gravity", "tau"] {
            let (actual, expected) = (numbers(key(&out, k)), numbers(key(sample, k)));
            assert_all_close(&format!("{name} sample {s}: {k}"), &actual, &expected, 1e-9);
        }
    }
}

#[test]
fn eval_json_is_one_object_with_pose_jacobian_gravity_mass_matrix_and_tau() {
    let out = eval_json(["--robot", "ur3", "--q", "0.1,0.2,0.3,0.4,0.5,0.6"]);
    assert_eval_contract(&out, 6);
    let arm = path_arg(&fixture("rp-arm.toml"));
    let out = eval_json(["--robot", &arm, "--q", "0.3,0.1"]);
    assert_eval_contract(&out, 2);
}

#[test]
fn eval_json_matches_pinocchio_for_ur3_standard_dh() {
    assert_matches_reference("ur3");
}

#[test]
fn eval_json_matches_pinocchio_for_puma_modified_dh_with_tool() {
    assert_matches_reference("puma_mdh");
}

#[test]
fn eval_accepts_negative_values_after_equals_sign_and_space() {
    let q = [-1.57, -0.5, 1.2, -2.0, -0.25, 3.0];
    let qd = [-0.1, 0.2, -0.3, 0.4, -0.5, 0.6];
    let wrench = [-5.0, 1.0, -2.0, 0.5, -0.25, 0.125];
    let joined = eval_json([
        "--robot".to_string(),
        "ur3".to_string(),
        format!("--q={}", list(&q)),
        format!("--qd={}", list(&qd)),
        format!("--qdd={}", list(&qd)),
        format!("--wrench={}", list(&wrench)),
    ]);
    let spaced = eval_json([
        "--robot",
        "ur3",
        "--q",
        &list(&q),
        "--qd",
        &list(&qd),
        "--qdd",
        &list(&qd),
        "--wrench",
        &list(&wrench),
    ]);
    assert_eq!(joined, spaced);
    assert_eq!(numbers(key(&joined, "q")), q.to_vec());
    assert_eq!(numbers(key(&joined, "qd")), qd.to_vec());
    assert_eq!(numbers(key(&joined, "wrench")), wrench.to_vec());
}

#[test]
fn eval_deg_converts_revolute_joints_only() {
    // All revolute: q, qd and qdd are read in degrees; the wrench is not converted.
    let deg = [90.0, -45.0, 30.0, -120.0, 10.0, 180.0];
    let rad: Vec<f64> = deg.iter().map(|d: &f64| d.to_radians()).collect();
    let wrench = "1,2,3,0.1,0.2,0.3";
    let in_degrees = eval_json([
        "--robot",
        "ur5e",
        "--deg",
        "--q",
        &list(&deg),
        "--qd",
        &list(&deg),
        "--qdd",
        &list(&deg),
        "--wrench",
        wrench,
    ]);
    let in_radians = eval_json([
        "--robot",
        "ur5e",
        "--q",
        &list(&rad),
        "--qd",
        &list(&rad),
        "--qdd",
        &list(&rad),
        "--wrench",
        wrench,
    ]);
    assert_eq!(in_degrees, in_radians);
    assert_eq!(numbers(key(&in_degrees, "q")), rad);
    assert_eq!(
        numbers(key(&in_degrees, "wrench")),
        vec![1.0, 2.0, 3.0, 0.1, 0.2, 0.3]
    );

    // Revolute then prismatic: the prismatic joint stays in metres (m/s, m/s^2).
    let arm = path_arg(&fixture("rp-arm.toml"));
    let in_degrees = eval_json([
        "--robot", &arm, "--deg", "--q", "90,0.25", "--qd", "30,0.1", "--qdd", "-45,0.2",
    ]);
    let in_radians = eval_json([
        "--robot".to_string(),
        arm.clone(),
        "--q".to_string(),
        list(&[90f64.to_radians(), 0.25]),
        "--qd".to_string(),
        list(&[30f64.to_radians(), 0.1]),
        "--qdd".to_string(),
        list(&[(-45f64).to_radians(), 0.2]),
    ]);
    assert_eq!(in_degrees, in_radians);
    assert_eq!(numbers(key(&in_degrees, "q")), vec![90f64.to_radians(), 0.25]);
}

#[test]
fn eval_rejects_bad_values_with_status_2_and_a_one_line_message() {
    let q6 = "0,0,0,0,0,0";
    let cases: &[(&[&str], &[&str])] = &[
        (&["--robot", "ur3", "--q", "1,2"], &["--q", "expected 6", "got 2"]),
        (
            &["--robot", "ur3", "--q=-1,2,3,4,5,6,7"],
            &["--q", "expected 6", "got 7"],
        ),
        (
            &["--robot", "ur3", "--q", q6, "--qd", "1"],
            &["--qd", "expected 6", "got 1"],
        ),
        (
            &["--robot", "ur3", "--q", q6, "--qdd", "1,2,3,4,5"],
            &["--qdd", "expected 6"],
        ),
        (
            &["--robot", "ur3", "--q", q6, "--wrench", "1,2"],
            &["--wrench", "expected 6", "got 2"],
        ),
        (
            &["--robot", "ur3", "--q", "1,2,x,4,5,6"],
            &["--q", "value 3", "`x`"],
        ),
        (&["--robot", "ur3", "--q", "1,2,3,4,5,6,"], &["--q", "value 7"]),
        (
            &["--robot", "ur3", "--q", q6, "--qd", "nan,0,0,0,0,0"],
            &["--qd", "nan", "finite"],
        ),
        (
            &["--robot", "ur3", "--q", q6, "--wrench", "inf,0,0,0,0,0"],
            &["--wrench", "inf", "finite"],
        ),
        (
            &["--robot", "ur7", "--q", q6],
            &["unknown robot", "ur7", "ur3-report"],
        ),
        (&["--robot", "no/such/arm.toml", "--q", q6], &["no/such/arm.toml"]),
    ];
    for (args, needles) in cases {
        let output = run(scriber().arg("eval").args(*args).arg("--json"));
        assert_input_error(&output, needles);
        // The table form fails the same way.
        let output = run(scriber().arg("eval").args(*args));
        assert_input_error(&output, needles);
    }
}

#[test]
fn eval_rejects_bad_robot_files_naming_the_file_and_the_problem() {
    let dir = temp_dir();
    let good = std::fs::read_to_string(reference("ur3.toml")).expect("the reference UR3 file");
    let edit = |from: &str, to: &str| {
        assert!(good.contains(from), "the UR3 file has `{from}`");
        good.replacen(from, to, 1)
    };
    let cases = [
        (
            "unknown-key.toml",
            edit("mass = 2.0\n", "mass = 2.0\nmas = 1.0\n"),
            vec!["mas", "line"],
        ),
        (
            "negative-mass.toml",
            edit("mass = 2.0\n", "mass = -2.0\n"),
            vec!["joint 1", "mass", "-2"],
        ),
        (
            "syntax.toml",
            edit("convention = \"standard\"", "convention = standard"),
            vec!["line 5"],
        ),
        (
            "no-joints.toml",
            "name = \"empty\"\nconvention = \"standard\"\n".to_string(),
            vec!["joints"],
        ),
    ];
    for (name, text, needles) in cases {
        let path = dir.path().join(name);
        std::fs::write(&path, text).expect("a robot file");
        let mut needles = needles;
        needles.push(name);
        let path = path_arg(&path);
        let output = run(scriber().args(["eval", "--json", "--robot", &path, "--q", "0,0,0,0,0,0"]));
        assert_input_error(&output, &needles);
        for action in ["show", "export"] {
            let output = run(scriber().args(["robot", action, &path]));
            assert_input_error(&output, &needles);
        }
    }
}

// ---------------------------------------------------------------------------------------------
// 2. scriber robots, robot show, robot export

#[test]
fn robots_lists_every_built_in_model() {
    let output = run(scriber().arg("robots"));
    assert_success(&output);
    let stdout = stdout_of(&output);
    let mut lines = stdout.lines();
    let header = lines.next().expect("a header line");
    assert!(header.starts_with("name"), "header: {header}");
    let names: Vec<&str> = lines.filter_map(|l| l.split_whitespace().next()).collect();
    assert_eq!(names, BUILT_IN);
}

#[test]
fn robot_show_prints_the_report_dh_table() {
    let output = run(scriber().args(["robot", "show", "ur3-report"]));
    assert_success(&output);
    let stdout = stdout_of(&output);
    assert!(stdout.contains("robot: ur3-report"), "{stdout}");
    assert!(stdout.contains("DH table"), "{stdout}");
    let half_pi = std::f64::consts::FRAC_PI_2;
    // theta, d, a, alpha of the report's table.
    let expected = [
        [half_pi, 0.1833, 0.0, half_pi],
        [half_pi, 0.0, 0.73731, 0.0],
        [0.0, 0.0, 0.3878, 0.0],
        [half_pi, -0.0955, 0.0, half_pi],
        [0.0, 0.1155, 0.0, half_pi],
        [0.0, 0.1218, 0.0, 0.0],
    ];
    let lines: Vec<&str> = stdout.lines().collect();
    let header = lines
        .iter()
        .position(|l| {
            l.split_whitespace().collect::<Vec<_>>() == ["joint", "kind", "theta", "d", "a", "alpha"]
        })
        .unwrap_or_else(|| panic!("no DH header line:\n{stdout}"));
    for (i, row) in expected.iter().enumerate() {
        let fields: Vec<&str> = lines[header + 1 + i].split_whitespace().collect();
        assert_eq!(fields.len(), 6, "DH row {}: {fields:?}", i + 1);
        assert_eq!(fields[0], (i + 1).to_string());
        assert_eq!(fields[1], "revolute");
        for (k, want) in row.iter().enumerate() {
            let got: f64 = fields[2 + k].parse().expect("a number");
            assert!(
                (got - want).abs() <= 5e-7,
                "DH row {}, column {}: {got} against {want}",
                i + 1,
                k + 1
            );
        }
    }
    assert!(stdout.contains("rated effort"), "{stdout}");
}

#[test]
fn robot_export_of_every_built_in_and_robot_file_loads_back_to_the_same_numbers() {
    let dir = temp_dir();
    let state = [
        "--q=0.3,-1.1,1.4,-0.7,0.9,-2.2",
        "--qd=0.5,-0.4,0.3,-0.2,0.1,-0.6",
        "--qdd=-1.5,1.4,-1.3,1.2,-1.1,1.0",
        "--wrench=3,-4,5,-0.3,0.2,-0.1",
    ];
    // Every built-in, and the reference files (one in modified DH, with a tool).
    let references = ["ur3.toml", "puma_mdh.toml"].map(|f| path_arg(&reference(f)));
    let sources: Vec<&str> = BUILT_IN
        .iter()
        .copied()
        .chain(references.iter().map(String::as_str))
        .collect();
    for (k, name) in sources.into_iter().enumerate() {
        let output = run(scriber().args(["robot", "export", name]));
        assert_success(&output);
        let exported = stdout_of(&output);
        toml::from_str::<toml::Value>(&exported)
            .unwrap_or_else(|e| panic!("{name}: export is not TOML: {e}"));
        let file = dir.path().join(format!("export-{k}.toml"));
        std::fs::write(&file, &exported).expect("the exported file");
        let file = path_arg(&file);

        let built_in = eval_json(["--robot", name].iter().chain(&state));
        let from_file = eval_json(["--robot", &file].iter().chain(&state));
        assert_eq!(
            built_in, from_file,
            "{name}: eval of the built-in against its export"
        );

        // Exporting the exported file gives the same file, and `show` prints the same.
        let again = run(scriber().args(["robot", "export", &file]));
        assert_success(&again);
        assert_eq!(stdout_of(&again), exported, "{name}: export of the export");
        let show_built_in = run(scriber().args(["robot", "show", name]));
        let show_file = run(scriber().args(["robot", "show", &file]));
        assert_success(&show_built_in);
        assert_eq!(stdout_of(&show_built_in), stdout_of(&show_file), "{name}: show");
    }
}

#[test]
fn robot_show_and_export_reject_an_unknown_robot() {
    for action in ["show", "export"] {
        let output = run(scriber().args(["robot", action, "ur7"]));
        assert_input_error(&output, &["unknown robot", "ur7"]);
    }
}

// ---------------------------------------------------------------------------------------------
// 3. scriber draw (the report's scenario)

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
    let rows: Vec<Vec<&str>> = stdout
        .lines()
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
// 4. trajectory.csv against scriber eval

#[test]
fn report_csv_torques_equal_eval_at_the_recorded_joints() {
    let table = report_run().table();
    for row in table.spread(10) {
        let q = table.joint_list(row, "q", "rad");
        let out = eval_json([
            "--robot",
            "ur3-report",
            &format!("--q={q}"),
            "--wrench",
            "5,0,0,0,0,0",
        ]);
        let what = |k: &str| format!("row {row} (t = {} s): {k}", table.text(row, "time_s"));
        assert_all_close(
            &what("tau"),
            &table.joint_values(row, "tau", "Nm"),
            &numbers(key(&out, "tau")),
            1e-12,
        );
        assert_all_close(
            &what("static_torque"),
            &table.joint_values(row, "tau", "Nm"),
            &numbers(key(&out, "static_torque")),
            1e-12,
        );
        assert_all_close(
            &what("gravity"),
            &table.joint_values(row, "gravity", "Nm"),
            &numbers(key(&out, "gravity")),
            1e-12,
        );
        // The pen tip recorded is eval's TCP position.
        let pose = matrix(key(&out, "pose"));
        let tcp: Vec<f64> = ["tcp_x_m", "tcp_y_m", "tcp_z_m"]
            .iter()
            .map(|c| table.value(row, c))
            .collect();
        assert_all_close(&what("tcp"), &tcp, &[pose[0][3], pose[1][3], pose[2][3]], 1e-12);
    }
}

#[test]
fn full_dynamics_csv_torques_equal_eval_with_the_recorded_rates_and_wall_wrench() {
    let run = whiteboard_run();
    assert_success(&run.output);
    let table = run.table();
    let (force, friction) = (8.0, 0.3);
    let mut sliding = 0;
    for row in table.spread(12) {
        let what = |k: &str| format!("row {row} (t = {} s): {k}", table.text(row, "time_s"));
        let state = [
            "--robot".to_string(),
            "ur5e".to_string(),
            format!("--q={}", table.joint_list(row, "q", "rad")),
            format!("--qd={}", table.joint_list(row, "qd", "rad_s")),
            format!("--qdd={}", table.joint_list(row, "qdd", "rad_s2")),
        ];
        let free = eval_json(&state);
        let tau = table.joint_values(row, "tau", "Nm");
        let contact = table.joint_values(row, "contact", "Nm");
        assert_all_close(
            &what("gravity"),
            &table.joint_values(row, "gravity", "Nm"),
            &numbers(key(&free, "gravity")),
            1e-12,
        );
        // tau is linear in the wrench: without the contact part it is eval with no wrench.
        let without_contact: Vec<f64> = tau.iter().zip(&contact).map(|(t, c)| t - c).collect();
        assert_all_close(
            &what("tau - contact"),
            &without_contact,
            &numbers(key(&free, "tau")),
            1e-11,
        );

        // The wrench the run used, from contact = -J^T F.
        let jacobian = matrix(key(&free, "jacobian"));
        let jt: Vec<Vec<f64>> = (0..6).map(|c| jacobian.iter().map(|r| r[c]).collect()).collect();
        let wrench = solve(jt, contact.iter().map(|c| -c).collect());
        assert!(
            (wrench[0] - force).abs() < 1e-8,
            "{}: {wrench:?}",
            what("normal force")
        );
        assert!(
            wrench[3..].iter().all(|m| m.abs() < 1e-8),
            "{}: {wrench:?}",
            what("moment")
        );
        let drag = wrench[1].hypot(wrench[2]);
        if drag > 1e-8 {
            // Coulomb friction, against the pen's motion along the wall.
            sliding += 1;
            assert!(
                (drag - friction * force).abs() < 1e-8,
                "{}: {drag}",
                what("friction")
            );
            let qd = table.joint_values(row, "qd", "rad_s");
            let velocity: Vec<f64> = jacobian[1..3]
                .iter()
                .map(|r| r.iter().zip(&qd).map(|(j, v)| j * v).sum())
                .collect();
            let speed = velocity[0].hypot(velocity[1]);
            let cos = (wrench[1] * velocity[0] + wrench[2] * velocity[1]) / (drag * speed);
            assert!(cos < -0.99, "{}: cos = {cos}", what("friction direction"));
        }
        let loaded = eval_json(
            state
                .iter()
                .cloned()
                .chain([format!("--wrench={}", list(&wrench))]),
        );
        assert_all_close(&what("tau"), &tau, &numbers(key(&loaded, "tau")), 1e-9);
    }
    assert!(sliding >= 8, "the pen slides at most sampled rows ({sliding})");
}

// ---------------------------------------------------------------------------------------------
// 5. example scenarios and --strict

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
        assert_outputs(run, &OUTPUTS);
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
    assert!(stdout_of(&kept.output).contains("joint limits: worst margin"));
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
// 6. bad scenario files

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

#[test]
fn draw_into_a_path_that_is_a_file_fails_with_status_2() {
    let dir = temp_dir();
    let out = dir.path().join("not-a-folder");
    std::fs::write(&out, "keep").expect("a file");
    let output = run(scriber()
        .arg("draw")
        .arg(fixture("tiny.toml"))
        .arg("--no-plots")
        .arg("--out")
        .arg(&out));
    assert_input_error(&output, &["not-a-folder"]);
    assert_eq!(std::fs::read(&out).expect("the file"), b"keep");
}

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

// ---------------------------------------------------------------------------------------------
// 7. atomic outputs

#[test]
fn second_draw_replaces_every_output_and_leaves_no_temporary_files() {
    let dir = temp_dir();
    let out = dir.path().join("out");
    let draw = || {
        run(scriber()
            .arg("draw")
            .arg(fixture("tiny.toml"))
            .arg("--quiet")
            .arg("--out")
            .arg(&out))
    };
    assert_success(&draw());
    let first = read_folder(&out);
    let mut names: Vec<&str> = first.keys().map(String::as_str).collect();
    names.sort_unstable();
    let mut expected = OUTPUTS.to_vec();
    expected.sort_unstable();
    assert_eq!(names, expected);

    // Spoil every output, keep a hard link to each old file, and add a file of the user's.
    let old = dir.path().join("old");
    std::fs::create_dir(&old).expect("a folder");
    for name in OUTPUTS {
        std::fs::write(out.join(name), b"stale").expect("an output");
        std::fs::hard_link(out.join(name), old.join(name)).expect("a hard link");
    }
    std::fs::write(out.join("notes.txt"), b"mine").expect("a user file");
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        let mode = std::fs::Permissions::from_mode(0o640);
        std::fs::set_permissions(out.join("summary.json"), mode).expect("permissions");
    }

    assert_success(&draw());
    let second = read_folder(&out);
    let mut names: Vec<&str> = second.keys().map(String::as_str).collect();
    names.sort_unstable();
    let mut expected: Vec<&str> = OUTPUTS.iter().copied().chain(["notes.txt"]).collect();
    expected.sort_unstable();
    assert_eq!(names, expected, "no temporary file is left");
    assert_eq!(second["notes.txt"], b"mine");
    for name in OUTPUTS {
        assert_ne!(second[name], b"stale", "{name} was not rewritten");
        // Replaced by a new file (renamed over the old), not rewritten in place.
        assert_eq!(
            std::fs::read(old.join(name)).expect("the old file"),
            b"stale",
            "{name}"
        );
    }
    assert_eq!(second["trajectory.csv"], first["trajectory.csv"]);
    assert_eq!(second["shape.svg"], first["shape.svg"]);
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        let mode = |name: &str| {
            std::fs::metadata(out.join(name))
                .expect("metadata")
                .permissions()
                .mode()
                & 0o777
        };
        assert_eq!(
            mode("summary.json"),
            0o640,
            "an existing file keeps its permissions"
        );
        assert_eq!(mode("notes.txt") & 0o600, 0o600);
        // New outputs are ordinary files, not private temporary ones.
        let fresh = temp_dir();
        let fresh_out = fresh.path().join("out");
        let output = run(scriber()
            .arg("draw")
            .arg(fixture("tiny.toml"))
            .args(["--quiet", "--no-plots", "--out"])
            .arg(&fresh_out));
        assert_success(&output);
        for name in DATA_OUTPUTS {
            let mode = std::fs::metadata(fresh_out.join(name))
                .expect("metadata")
                .permissions()
                .mode();
            assert_eq!(mode & 0o777, 0o644, "{name}");
        }
    }
}

// ---------------------------------------------------------------------------------------------
// 8. --no-plots, --json, --quiet

#[test]
fn no_plots_writes_no_images_and_json_prints_the_written_summary() {
    let run = draw_run(&[&path_arg(&fixture("tiny.toml")), "--no-plots", "--json"]);
    assert_success(&run.output);
    assert_outputs(&run, &DATA_OUTPUTS);
    let printed = single_json_object(&stdout_of(&run.output));
    assert_eq!(printed, run.summary());
    assert_eq!(printed["scenario"].as_str(), Some("tiny"));
    assert_eq!(printed["samples"].as_u64(), Some(51));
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

#[test]
fn draw_writes_into_scriber_out_in_the_working_folder_by_default() {
    let dir = temp_dir();
    let output = run(scriber()
        .current_dir(dir.path())
        .arg("draw")
        .arg(fixture("tiny.toml"))
        .args(["--no-plots", "--quiet"]));
    assert_success(&output);
    let files = read_folder(&dir.path().join("scriber-out"));
    let mut expected = DATA_OUTPUTS.to_vec();
    expected.sort_unstable();
    assert_eq!(files.keys().collect::<Vec<_>>(), expected);
}

// ---------------------------------------------------------------------------------------------
// 9. The verdict, the force headroom, the wall clearance, reach, long runs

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

#[test]
fn csv_every_keeps_every_nth_row_and_the_last_and_the_summary_is_unchanged() {
    let tiny = path_arg(&fixture("tiny.toml"));
    let all = draw_run(&[&tiny, "--no-plots", "--quiet"]);
    let some = draw_run(&[&tiny, "--no-plots", "--quiet", "--csv-every", "7"]);
    assert_success(&some.output);
    let strip = |mut m: Map<String, Value>| {
        m.remove("compute_seconds");
        m
    };
    assert_eq!(strip(some.summary()), strip(all.summary()));
    // 51 samples: rows 0, 7, ..., 49 and the last, 50.
    let (full, kept) = (all.table(), some.table());
    assert_eq!(full.rows.len(), 51);
    let expected: Vec<usize> = (0..51).filter(|i| i % 7 == 0 || *i == 50).collect();
    assert_eq!(kept.rows.len(), expected.len());
    for (row, &i) in kept.rows.iter().zip(&expected) {
        assert_eq!(row, &full.rows[i]);
    }
    assert_eq!(kept.header, full.header);
    let bad = draw_run(&[&tiny, "--no-plots", "--csv-every", "0"]);
    assert_eq!(bad.output.status.code(), Some(2));
}

#[test]
fn no_csv_writes_none_and_removes_an_old_one() {
    let dir = temp_dir();
    let out = dir.path().join("out");
    let draw = |extra: &[&str]| {
        run(scriber()
            .arg("draw")
            .arg(fixture("tiny.toml"))
            .args(["--no-plots"])
            .args(extra)
            .arg("--out")
            .arg(&out))
    };
    assert_success(&draw(&["--quiet"]));
    let with_csv = read_folder(&out);
    assert!(with_csv.contains_key("trajectory.csv"));
    let output = draw(&["--no-csv"]);
    assert_success(&output);
    let files = read_folder(&out);
    assert_eq!(files.keys().collect::<Vec<_>>(), ["report.html", "summary.json"]);
    assert!(
        stderr_of(&output).contains("removed the old"),
        "{}",
        stderr_of(&output)
    );
    let strip = |bytes: &[u8]| {
        let mut m = single_json_object(std::str::from_utf8(bytes).unwrap());
        m.remove("compute_seconds");
        m
    };
    assert_eq!(strip(&files["summary.json"]), strip(&with_csv["summary.json"]));
}

/// The size warning estimates from the row and column counts: the report's 5001 rows of 54
/// columns are about 4.9 MB (4.6 MB written), above a 1 MB threshold, below 10 MB.
#[test]
fn a_csv_larger_than_the_threshold_is_announced_before_the_run() {
    let tiny = path_arg(&fixture("tiny.toml"));
    let warned = draw_run(&[&tiny, "--no-plots", "--quiet", "--csv-warn-gb", "0.00001"]);
    assert_success(&warned.output);
    let stderr = stderr_of(&warned.output);
    assert!(
        stderr.contains("trajectory.csv will be about") && stderr.contains("--csv-every"),
        "{stderr}"
    );
    let first_warning = stderr.lines().next().unwrap_or_default();
    assert!(first_warning.contains("trajectory.csv will be about"), "{stderr}");
    let quiet = draw_run(&[&tiny, "--no-plots", "--quiet"]);
    assert!(!stderr_of(&quiet.output).contains("will be about"));
    // Fewer rows, smaller estimate: 51 rows x 54 columns x 18 bytes = 49.6 kB.
    let fewer = draw_run(&[
        &tiny,
        "--no-plots",
        "--quiet",
        "--csv-warn-gb",
        "0.00004",
        "--csv-every",
        "2",
    ]);
    assert!(
        !stderr_of(&fewer.output).contains("will be about"),
        "{}",
        stderr_of(&fewer.output)
    );
}

// ---------------------------------------------------------------------------------------------
// URDF robots

/// `eval --json --robot X.urdf --tip TIP` at the first samples of the URDF Pinocchio
/// references (`crates/scriber/tests/data/urdf/NAME.ref.json`).
#[test]
fn eval_json_of_urdf_robots_matches_pinocchio() {
    for (name, file, tip) in [
        ("ur3", "ur3_robot.urdf", "tool0"),
        ("ur5", "ur5_robot.urdf", "tool0"),
        ("ur10", "ur10_robot.urdf", "tool0"),
        ("panda", "panda.urdf", "panda_hand_tcp"),
    ] {
        let samples = reference_samples(&format!("urdf/{name}"));
        let robot = path_arg(&examples_dir().join("urdf").join(file));
        for (s, sample) in samples.iter().take(2).enumerate() {
            let mut args = vec!["--robot".to_string(), robot.clone(), format!("--tip={tip}")];
            for k in ["q", "qd", "qdd", "wrench"] {
                args.push(format!("--{k}={}", list(&numbers(key(sample, k)))));
            }
            let out = eval_json(&args);
            let n = numbers(key(sample, "q")).len();
            assert_eval_contract(&out, n);
            for k in ["pose", "jacobian", "mass_matrix"] {
                for (r, (a, e)) in matrix(key(&out, k))
                    .iter()
                    .zip(&matrix(key(sample, k)))
                    .enumerate()
                {
                    assert_all_close(&format!("{name} sample {s}: {k}[{r}]"), a, e, 1e-9);
                }
            }
            for k in ["gravity", "tau"] {
                let (actual, expected) = (numbers(key(&out, k)), numbers(key(sample, k)));
                assert_all_close(&format!("{name} sample {s}: {k}"), &actual, &expected, 1e-9);
            }
        }
    }
}

#[test]
fn robot_show_of_a_urdf_lists_joints_axes_limits_and_notes() {
    let panda = path_arg(&examples_dir().join("urdf/panda.urdf"));
    let output = run(scriber().args(["robot", "show", &panda, "--tip", "panda_hand_tcp"]));
    assert_success(&output);
    let text = stdout_of(&output);
    for needle in [
        "joints: 7",
        "panda_joint7",
        "revolute",
        "[-2.8973, 2.8973] rad",
        "87.0 N m",
        "panda_finger_joint1",
        "locked at zero",
    ] {
        assert!(text.contains(needle), "`{needle}` missing from:\n{text}");
    }
    // Without a tip the longest chain of movable joints runs into a finger (8 joints).
    let output = run(scriber().args(["robot", "show", &panda]));
    assert_success(&output);
    assert!(stdout_of(&output).contains("joints: 8"), "{}", stdout_of(&output));
}

#[test]
fn urdf_input_errors_name_the_tip_file_and_key() {
    let ur5 = path_arg(&examples_dir().join("urdf/ur5_robot.urdf"));
    let output = run(scriber().args(["eval", "--robot", &ur5, "--tip", "nose", "--q", "0,0,0,0,0,0"]));
    assert_input_error(&output, &["ur5_robot.urdf", "tip `nose`", "not a link"]);
    let output = run(scriber().args(["eval", "--robot", "ur5e", "--tip", "tool0", "--q", "0,0,0,0,0,0"]));
    assert_input_error(&output, &["tip", "not a URDF"]);
    // A scenario: the URDF path is relative to the scenario file, the tool is checked.
    let dir = temp_dir();
    let urdf_dir = dir.path().join("urdf");
    std::fs::create_dir(&urdf_dir).unwrap();
    std::fs::copy(
        examples_dir().join("urdf/ur5_robot.urdf"),
        urdf_dir.join("ur5.urdf"),
    )
    .unwrap();
    let scenario = dir.path().join("bad-tool.toml");
    std::fs::write(
        &scenario,
        "robot = \"urdf/ur5.urdf\"\ntip = \"tool0\"\n[tool]\nxyz = [0.0, 0.0, 0.1]\nmass = -1.0\n",
    )
    .unwrap();
    let output = run(scriber()
        .arg("draw")
        .arg(&scenario)
        .args(["--no-plots", "--out"])
        .arg(dir.path().join("out")));
    assert_input_error(&output, &["bad-tool.toml", "tool", "mass"]);
}

// ---------------------------------------------------------------------------------------------
// report.html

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

// ---------------------------------------------------------------------------------------------
// robot compare

/// `scriber robot compare ARGS --json`, which must succeed and print one JSON object.
fn compare_json(args: &[&str]) -> Map<String, Value> {
    let output = run(scriber().args(["robot", "compare"]).args(args).arg("--json"));
    assert_success(&output);
    single_json_object(&stdout_of(&output))
}

#[test]
fn robot_compare_of_a_model_with_itself_finds_no_difference() {
    let c = compare_json(&["ur3", "ur3"]);
    assert_eq!(c["joints"], 6);
    assert_eq!(c["samples"], 200, "the default number of samples");
    assert_eq!(c["raw"]["max_position_m"].as_f64(), Some(0.0));
    assert_eq!(c["raw"]["max_orientation_rad"].as_f64(), Some(0.0));
    let residual = &c["alignment"]["residual"];
    assert!(residual["max_position_m"].as_f64().unwrap() < 1e-12, "{residual}");
    assert!(
        residual["max_orientation_rad"].as_f64().unwrap() < 1e-12,
        "{residual}"
    );
    for key in ["base", "tool"] {
        assert!(c["alignment"][key]["angle_rad"].as_f64().unwrap() < 1e-12);
        assert!(numbers(&c["alignment"][key]["xyz"])
            .iter()
            .all(|x| x.abs() < 1e-12));
    }
    assert_eq!(c["hints"], Value::Array(Vec::new()));
    let inertials = &c["inertials"];
    assert_eq!(inertials["total_mass_a_kg"], inertials["total_mass_b_kg"]);
    assert_eq!(inertials["bodies"].as_array().unwrap().len(), 6);
    // The same seed gives the same samples.
    assert_eq!(compare_json(&["ur3", "ur3"]), c);
}

#[test]
fn robot_compare_finds_the_half_turn_between_ur_dh_and_urdf_base_frames() {
    // ROS's UR descriptions put base_link half a turn about z from the DH base frame (the
    // controller's `base`); tool0 is the DH flange frame.
    let urdf = path_arg(&examples_dir().join("urdf/ur3_robot.urdf"));
    let c = compare_json(&["ur3", &urdf, "--tip-b", "tool0", "--samples", "50"]);
    assert_eq!(c["samples"], 50);
    assert!(c["raw"]["max_position_m"].as_f64().unwrap() > 0.1);
    let base = &c["alignment"]["base"];
    assert!(
        (base["angle_rad"].as_f64().unwrap() - std::f64::consts::PI).abs() < 1e-9,
        "{base}"
    );
    let rpy = numbers(&base["rpy"]);
    assert!(rpy[0].abs() < 1e-9 && rpy[1].abs() < 1e-9, "about z: {rpy:?}");
    assert!(c["alignment"]["tool"]["angle_rad"].as_f64().unwrap() < 1e-9);
    assert!(c["alignment"]["residual"]["max_position_m"].as_f64().unwrap() < 1e-9);
    assert_eq!(c["hints"], Value::Array(Vec::new()));
}

#[test]
fn robot_compare_input_errors_name_what_is_wrong() {
    let panda = path_arg(&examples_dir().join("urdf/panda.urdf"));
    let output = run(scriber().args(["robot", "compare", "ur3", &panda, "--tip-b", "panda_hand_tcp"]));
    assert_input_error(&output, &["joints", "has 6", "has 7"]);
    let output = run(scriber().args(["robot", "compare", "ur3", "ur5", "--tip-a", "tool0"]));
    assert_input_error(&output, &["model A", "tip", "not a URDF"]);
    let output = run(scriber().args(["robot", "compare", "ur3", "ur5", "--samples", "1"]));
    assert_input_error(&output, &["--samples", "at least 2"]);
}

// ---------------------------------------------------------------------------------------------
// Strokes

/// Several strokes: `stroke` and `pen_down` are the last columns, the contact torque is
/// exactly zero in every pen-up row and not in pen-down rows, `summary.json` gives the
/// pen-up travel (by hand: each square starts and ends at its lower-left corner, 6 cm
/// apart), and the shape plot draws the pen-up travel.
#[test]
fn draw_with_strokes_writes_stroke_and_pen_down_columns() {
    let run = draw_run(&[&path_arg(&fixture("strokes.toml"))]);
    assert_success(&run.output);
    assert_outputs(&run, &OUTPUTS);
    let table = run.table();
    let n = table.header.len();
    assert_eq!(table.header[n - 3..], ["sigma_min", "stroke", "pen_down"]);
    let (mut up, mut down) = (0, 0);
    for row in 0..table.rows.len() {
        let contact = table.joint_values(row, "contact", "Nm");
        match table.text(row, "pen_down") {
            "0" => {
                up += 1;
                assert!(contact.iter().all(|&c| c == 0.0), "row {row}: {contact:?}");
            }
            "1" => {
                down += 1;
                assert!(contact.iter().any(|&c| c.abs() > 1e-3), "row {row}: {contact:?}");
            }
            other => panic!("row {row}: pen_down `{other}`"),
        }
    }
    assert!(up > 10 && down > 100, "{up} up, {down} down");
    let strokes: Vec<&str> = table.rows.iter().map(|r| r[n - 2].as_str()).collect();
    assert_eq!((strokes[0], strokes[strokes.len() - 1]), ("1", "2"));
    let summary = run.summary();
    let s = key(&summary, "strokes");
    assert_eq!(s["count"].as_u64(), Some(2));
    assert!(close(s["pen_up_travel_m"].as_f64().unwrap(), 0.06, 1e-12), "{s}");
    assert!(
        close(s["file_order_pen_up_travel_m"].as_f64().unwrap(), 0.06, 1e-12),
        "{s}"
    );
    assert!(run.text("shape.svg").contains("pen up"));
    assert!(stdout_of(&run.output).contains("strokes: 2 drawn"));
}
