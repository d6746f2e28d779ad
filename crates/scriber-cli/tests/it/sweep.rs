//! `scriber sweep`: the grid's order and values, the rows against `scriber draw` of the same
//! cell, the same files for any number of jobs, failed runs as rows, bad `--vary` refused
//! before any run, the heatmap and the output folder replaced as a whole.

use crate::common::*;
use serde_json::Value;
use std::path::Path;

/// The columns after the varied keys', as the README documents them.
const COLUMNS: [&str; 14] = [
    "feasible",
    "first_violation",
    "limiting_joint",
    "limiting_share",
    "force_headroom_n",
    "headroom_joint",
    "min_link_wall_clearance_m",
    "max_tracking_error_m",
    "min_manipulability",
    "limiting_speed_share",
    "duration_s",
    "error",
    "build_seconds",
    "simulate_seconds",
];

/// `scriber sweep tiny.toml ARGS --out OUT --quiet`, which must succeed.
fn sweep(out: &Path, args: &[&str]) -> std::process::Output {
    let output = run(scriber()
        .arg("sweep")
        .arg(fixture("tiny.toml"))
        .args(args)
        .arg("--out")
        .arg(out));
    assert_success(&output);
    output
}

fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

fn jsonl(path: &Path) -> Vec<serde_json::Map<String, Value>> {
    read(path)
        .lines()
        .map(|l| match serde_json::from_str(l).expect("a JSON line") {
            Value::Object(m) => m,
            other => panic!("not an object: {other}"),
        })
        .collect()
}

/// The grid's rows are the cartesian product of the `--vary` values, the first varying
/// slowest; a range's values are START + (STOP - START) * i / (COUNT - 1), both ends
/// included; the header is the varied keys then the documented columns.
#[test]
fn rows_follow_the_grid_in_order() {
    let dir = temp_dir();
    let out = dir.path().join("grid");
    sweep(
        &out,
        &[
            "--vary",
            "contact.force=2:6:3",
            "--vary",
            "drawing.shapes[0].radius=0.04,0.05",
            "--jobs",
            "2",
            "--quiet",
        ],
    );
    let table = Table::parse(&read(&out.join("sweep.csv")));
    let mut header = vec![
        "contact.force".to_string(),
        "drawing.shapes[0].radius".to_string(),
    ];
    header.extend(COLUMNS.iter().map(|c| c.to_string()));
    assert_eq!(table.header, header);
    let forces: Vec<f64> = (0..3).map(|i| 2.0 + (6.0 - 2.0) * i as f64 / 2.0).collect();
    let radii = [0.04, 0.05];
    let mut expected = Vec::new();
    for f in &forces {
        for r in &radii {
            expected.push((*f, *r));
        }
    }
    let got: Vec<(f64, f64)> = (0..table.rows.len())
        .map(|i| {
            (
                table.value(i, "contact.force"),
                table.value(i, "drawing.shapes[0].radius"),
            )
        })
        .collect();
    assert_eq!(got, expected);
    assert_eq!(jsonl(&out.join("sweep.jsonl")).len(), expected.len());
}

/// Each row's numbers are those `scriber draw` gives for the same cell (the `--set` overrides
/// applied to every run, then the cell's, which win over a `--set` of the same key), to the last bit; its verdict lines are
/// summary.json's.
#[test]
fn rows_equal_draw_runs_of_their_cell() {
    let dir = temp_dir();
    let out = dir.path().join("sweep");
    let set = [
        "solver.method=closed-loop",
        // Set for every run, and varied: the --vary wins, as a later --set does in draw.
        "contact.force=99",
        "timing.samples_per_segment=40",
        "contact.friction=0.4",
    ];
    let mut args = vec![
        "--vary",
        "contact.force=2:300:3",
        "--vary",
        "drawing.shapes[0].radius=0.03,0.06",
    ];
    for s in &set {
        args.extend(["--set", s]);
    }
    args.push("--quiet");
    sweep(&out, &args);
    let table = Table::parse(&read(&out.join("sweep.csv")));
    let lines = jsonl(&out.join("sweep.jsonl"));
    assert_eq!(table.rows.len(), 6);
    let mut kinds = Vec::new();
    for row in [0, 3, 5] {
        let force = table.text(row, "contact.force");
        let radius = table.text(row, "drawing.shapes[0].radius");
        let draw_out = dir.path().join(format!("draw-{row}"));
        let mut command = scriber();
        command.arg("draw").arg(fixture("tiny.toml"));
        for s in &set {
            command.args(["--set", s]);
        }
        command
            .args(["--set", &format!("contact.force={force}")])
            .args(["--set", &format!("drawing.shapes[0].radius={radius}")])
            .args(["--no-plots", "--no-report", "--no-csv", "--quiet", "--out"])
            .arg(&draw_out);
        assert_success(&run(&mut command));
        let summary: Value = serde_json::from_str(&read(&draw_out.join("summary.json"))).unwrap();
        let verdict = &summary["verdict"];
        let at = |path: &[&str]| -> &Value { path.iter().fold(&summary, |v, k| &v[*k]) };
        let number = |v: &Value| v.as_f64().map(|x| x.to_string()).unwrap_or_default();
        let whole = |v: &Value| v.as_u64().map(|x| x.to_string()).unwrap_or_default();
        let first = verdict["first_violations"]
            .as_object()
            .unwrap()
            .keys()
            .next()
            .cloned()
            .unwrap_or_default();
        kinds.push(first.clone());
        let expected = [
            ("feasible", verdict["feasible"].as_bool().unwrap().to_string()),
            ("first_violation", first),
            ("limiting_joint", whole(&verdict["limiting_joint"]["joint"])),
            ("limiting_share", number(&verdict["limiting_joint"]["share"])),
            (
                "force_headroom_n",
                number(&verdict["force_headroom"]["max_force_n"]),
            ),
            ("headroom_joint", whole(&verdict["force_headroom"]["joint"])),
            (
                "min_link_wall_clearance_m",
                number(&verdict["link_wall_clearance"]["distance_m"]),
            ),
            ("max_tracking_error_m", number(at(&["tracking", "max_error"]))),
            (
                "min_manipulability",
                number(at(&["singularity", "min_manipulability"])),
            ),
            (
                "limiting_speed_share",
                number(&verdict["limiting_speed"]["share"]),
            ),
            ("duration_s", number(&summary["duration_s"])),
            ("error", String::new()),
        ];
        for (column, value) in expected {
            let text = table.text(row, column);
            // The same number to the last bit (the CSV's shortest round-trip text).
            match (text.parse::<f64>(), value.parse::<f64>()) {
                (Ok(a), Ok(b)) => assert_eq!(a.to_bits(), b.to_bits(), "row {row}, {column}: {a} vs {b}"),
                _ => assert_eq!(text, value, "row {row}, {column}"),
            }
        }
        assert_eq!(
            lines[row]["verdict_lines"], verdict["lines"],
            "row {row}: the verdict lines"
        );
    }
    // The cells cover a feasible run and one that breaks a rating.
    assert!(
        kinds.contains(&String::new()) && kinds.contains(&"rating".to_string()),
        "{kinds:?}"
    );
}

/// The files with only the `*_seconds` columns (and keys) dropped.
fn without_seconds(dir: &Path) -> (String, String) {
    let table = Table::parse(&read(&dir.join("sweep.csv")));
    let keep: Vec<usize> = (0..table.header.len())
        .filter(|&i| !table.header[i].ends_with("_seconds"))
        .collect();
    let csv: String = std::iter::once(&table.header)
        .chain(&table.rows)
        .map(|r| keep.iter().map(|&i| r[i].as_str()).collect::<Vec<_>>().join("|") + "\n")
        .collect();
    let json: String = jsonl(&dir.join("sweep.jsonl"))
        .into_iter()
        .map(|mut m| {
            m.retain(|k, _| !k.ends_with("_seconds"));
            serde_json::to_string(&m).unwrap() + "\n"
        })
        .collect();
    (csv, json)
}

/// One job or two, the files are the same apart from the timings, although with two jobs the
/// long first run finishes after the short ones.
#[test]
fn the_files_do_not_depend_on_the_number_of_jobs() {
    let dir = temp_dir();
    let vary = [
        "--vary",
        "timing.samples_per_segment=3000,10,11,12,13,14,15,16",
        "--quiet",
    ];
    let one = dir.path().join("one");
    let two = dir.path().join("two");
    sweep(&one, &[&vary[..], &["--jobs", "1"]].concat());
    sweep(&two, &[&vary[..], &["--jobs", "2"]].concat());
    let (a, b) = (without_seconds(&one), without_seconds(&two));
    assert_eq!(a.0, b.0, "sweep.csv");
    assert_eq!(a.1, b.1, "sweep.jsonl");
    // The raw bytes differ at most in the timings' columns: same length of lines.
    assert_eq!(
        read(&one.join("sweep.csv")).lines().count(),
        read(&two.join("sweep.csv")).lines().count()
    );
}

/// A run that cannot be built (its drawing out of reach) is a row with the reason and empty
/// numbers; the others run, and the sweep succeeds.
#[test]
fn a_run_that_cannot_be_built_is_a_row() {
    let dir = temp_dir();
    let out = dir.path().join("reach");
    let output = sweep(
        &out,
        &["--vary", "drawing.shapes[0].radius=0.05,3,0.04", "--jobs", "2"],
    );
    let table = Table::parse(&read(&out.join("sweep.csv")));
    assert_eq!(table.rows.len(), 3);
    assert!(
        table.text(1, "error").contains("out of reach"),
        "{:?}",
        table.rows[1]
    );
    for column in COLUMNS
        .iter()
        .filter(|c| !c.ends_with("_seconds") && **c != "error")
    {
        assert_eq!(table.text(1, column), "", "{column}");
    }
    for row in [0, 2] {
        assert_eq!(table.text(row, "error"), "");
        assert!(table.value(row, "duration_s") > 0.0);
    }
    let printed = stdout_of(&output);
    assert!(
        printed.contains("3 runs") && printed.contains("1 could not be built"),
        "{printed}"
    );
}

/// Bad `--vary` and `--jobs` are refused before any run: exit status 2, a message that names
/// the flag and what was expected, no output folder.
#[test]
fn bad_grids_are_refused_before_they_start() {
    let dir = temp_dir();
    for (args, needles) in [
        (
            vec!["--vary", "wall.point[0]=0.5:0.4:0"],
            vec!["--vary wall.point[0]=0.5:0.4:0", "COUNT must be at least 1"],
        ),
        (
            vec!["--vary", "contact.force=1:2"],
            vec![
                "--vary contact.force=1:2",
                "expected KEY=START:STOP:COUNT or KEY=v1,v2,...",
            ],
        ),
        (
            vec!["--vary", "contact.force"],
            vec!["expected KEY=START:STOP:COUNT or KEY=v1,v2,..."],
        ),
        (
            vec!["--vary", "contact.force=1:2:99999999999999999999"],
            vec!["COUNT must be a whole number from 1 to 10000"],
        ),
        (
            vec![
                "--vary",
                "contact.force=1:2:1000",
                "--vary",
                "contact.friction=0:1:1000",
                "--vary",
                "timing.samples_per_segment=10,20",
            ],
            vec!["2000000 runs (1000 x 1000 x 2)", "limit of 1000000"],
        ),
        (
            vec!["--vary", "contact.forse=1,2"],
            vec!["--vary contact.forse=1,2", "unknown field `forse`"],
        ),
        (
            vec!["--vary", "contact.force=1,2", "--vary", "contact.force=3"],
            vec!["varied twice"],
        ),
        (vec!["--vary", "contact.force=1,2", "--jobs", "0"], vec!["--jobs"]),
        (vec![], vec!["--vary"]),
    ] {
        let out = dir.path().join("never");
        let output = run(scriber()
            .arg("sweep")
            .arg(fixture("tiny.toml"))
            .args(&args)
            .arg("--out")
            .arg(&out));
        assert_no_panic(&output);
        assert_eq!(output.status.code(), Some(2), "{args:?}: {}", stderr_of(&output));
        let stderr = stderr_of(&output);
        assert!(stderr.starts_with("error: "), "{args:?}: {stderr}");
        for needle in needles {
            assert!(stderr.contains(needle), "{args:?}: {needle:?} in\n{stderr}");
        }
        assert!(!out.exists(), "{args:?}: wrote {}", out.display());
    }
}

/// Two varied keys draw a heatmap; one does not, and a heatmap of an earlier sweep into the
/// same folder goes with it, while a file of the user's stays.
#[test]
fn the_heatmap_comes_with_two_keys_and_the_folder_is_replaced_whole() {
    let dir = temp_dir();
    let out = dir.path().join("map");
    sweep(
        &out,
        &[
            "--vary",
            "contact.force=3,5",
            "--vary",
            "drawing.shapes[0].radius=0.04,3",
            "--color",
            "headroom",
            "--quiet",
        ],
    );
    let png = std::fs::read(out.join("heatmap.png")).unwrap();
    assert!(png.starts_with(b"\x89PNG\r\n\x1a\n"), "a PNG");
    let svg = read(&out.join("heatmap.svg"));
    assert!(svg.contains("Force headroom") && svg.contains("drawing.shapes[0].radius"));
    std::fs::write(out.join("notes.txt"), "mine").unwrap();
    sweep(&out, &["--vary", "contact.force=3,5", "--quiet"]);
    assert!(!out.join("heatmap.png").exists() && !out.join("heatmap.svg").exists());
    assert_eq!(read(&out.join("notes.txt")), "mine");
    assert_eq!(Table::parse(&read(&out.join("sweep.csv"))).rows.len(), 2);
}

/// The best run printed is the feasible row of the largest force headroom (ties: the smaller
/// limiting share), and its line reruns it with `scriber draw`.
#[test]
fn the_best_run_is_the_feasible_one_of_most_headroom() {
    let dir = temp_dir();
    let out = dir.path().join("best");
    let output = sweep(
        &out,
        &[
            "--set",
            "solver.method=closed-loop",
            "--set",
            "timing.samples_per_segment=40",
            "--vary",
            "contact.force=5,400",
            "--vary",
            "contact.friction=0.3",
            "--vary",
            "drawing.shapes[0].center[1]=-0.1,-0.05,0",
        ],
    );
    let table = Table::parse(&read(&out.join("sweep.csv")));
    let feasible: Vec<usize> = (0..table.rows.len())
        .filter(|&r| table.text(r, "feasible") == "true")
        .collect();
    assert!(!feasible.is_empty() && feasible.len() < table.rows.len());
    let best = *feasible
        .iter()
        .max_by(|&&a, &&b| {
            let key = |r: usize| {
                (
                    table.value(r, "force_headroom_n"),
                    -table.value(r, "limiting_share"),
                )
            };
            key(a).partial_cmp(&key(b)).unwrap().then(b.cmp(&a))
        })
        .unwrap();
    let printed = stdout_of(&output);
    let cell = format!(
        "--set contact.force={} --set contact.friction=0.3 --set 'drawing.shapes[0].center[1]={}'",
        table.text(best, "contact.force"),
        table.text(best, "drawing.shapes[0].center[1]")
    );
    assert!(printed.contains(&format!("best: run {} ", best + 1)), "{printed}");
    assert!(
        printed.contains("scriber draw ")
            && printed.contains("--set solver.method=closed-loop --set timing.samples_per_segment=40")
            && printed.contains(&cell),
        "{cell} in\n{printed}"
    );
    assert!(
        printed.contains(&format!("{} feasible", feasible.len())),
        "{printed}"
    );
}

/// The grid of the shard tests: feasible cells and cells that break a rating, two keys for a
/// heatmap with its best cell framed.
const SHARDED: [&str; 10] = [
    "--set",
    "solver.method=closed-loop",
    "--set",
    "timing.samples_per_segment=40",
    "--vary",
    "contact.force=5,400",
    "--vary",
    "drawing.shapes[0].center[1]=-0.1,-0.05,0",
    "--vary",
    "contact.friction=0,0.3",
];

/// Runs shard `i`/`n` of [`SHARDED`] into `out`.
fn shard(out: &Path, i: usize, n: usize, jobs: &str) {
    let s = format!("{i}/{n}");
    sweep(
        out,
        &[&SHARDED[..], &["--shard", &s, "--jobs", jobs, "--quiet"]].concat(),
    );
}

/// Three shards (of 4, 4 and 4 runs; one on two jobs) merged, in any order, are the whole
/// sweep: the same rows apart from the timings, the same heatmap to the byte, and the merged
/// CSV is the shards' rows one after the other to the byte (timings included).
#[test]
fn shards_merge_into_the_files_of_the_whole_sweep() {
    let dir = temp_dir();
    let whole = dir.path().join("whole");
    sweep(&whole, &[&SHARDED[..], &["--jobs", "1", "--quiet"]].concat());
    let parts: Vec<_> = (1..=3).map(|i| dir.path().join(format!("part{i}"))).collect();
    for (i, part) in parts.iter().enumerate() {
        shard(part, i + 1, 3, if i == 1 { "2" } else { "1" });
        assert!(part.join("shard.json").is_file() && !part.join("heatmap.png").exists());
        assert_eq!(Table::parse(&read(&part.join("sweep.csv"))).rows.len(), 4);
    }
    let merged = dir.path().join("merged");
    let output = run(scriber()
        .args(["sweep", "merge"])
        .args([&parts[2], &parts[0], &parts[1]])
        .arg("--out")
        .arg(&merged));
    assert_success(&output);
    let printed = stdout_of(&output);
    assert!(printed.starts_with("merged 3 shards: 12 runs, "), "{printed}");
    assert_eq!(without_seconds(&merged), without_seconds(&whole));
    for name in ["heatmap.svg", "heatmap.png"] {
        assert!(
            std::fs::read(merged.join(name)).unwrap() == std::fs::read(whole.join(name)).unwrap(),
            "{name} differs"
        );
    }
    assert!(!merged.join("shard.json").exists());
    let mut joined = read(&parts[0].join("sweep.csv"));
    for part in &parts[1..] {
        joined.extend(read(&part.join("sweep.csv")).split_inclusive('\n').skip(1));
    }
    assert_eq!(read(&merged.join("sweep.csv")), joined);
    // The whole sweep's best run, as merge prints it.
    let best_line = |text: &str| text.lines().find(|l| l.starts_with("best: ")).map(str::to_string);
    let whole_printed = stdout_of(&run(scriber()
        .arg("sweep")
        .arg(fixture("tiny.toml"))
        .args(SHARDED)
        .arg("--out")
        .arg(dir.path().join("again"))));
    assert!(best_line(&printed).is_some_and(|l| l.contains("force headroom")));
    assert_eq!(best_line(&printed), best_line(&whole_printed));
}

/// Merge refuses, naming the folder and what is wrong: a shard missing, one given twice,
/// shards of different sweeps, a folder that is no shard, a shard whose rows were cut or
/// are another grid's. Nothing is written.
#[test]
fn merge_refuses_shards_that_do_not_make_one_sweep() {
    let dir = temp_dir();
    let p = |name: &str| dir.path().join(name);
    shard(&p("a1"), 1, 3, "1");
    shard(&p("a2"), 2, 3, "1");
    shard(&p("a3"), 3, 3, "1");
    sweep(
        &p("other"),
        &[
            &SHARDED[..],
            &["--set", "contact.friction=0.1", "--shard", "3/3", "--quiet"],
        ]
        .concat(),
    );
    sweep(&p("plain"), &[&SHARDED[..], &["--quiet"]].concat());
    let copy = |from: &str, to: &str| {
        std::fs::create_dir(p(to)).unwrap();
        for f in ["sweep.csv", "sweep.jsonl", "shard.json"] {
            std::fs::copy(p(from).join(f), p(to).join(f)).unwrap();
        }
    };
    copy("a3", "cut");
    let csv = read(&p("cut").join("sweep.csv"));
    let kept: String = csv.split_inclusive('\n').take(3).collect();
    std::fs::write(p("cut").join("sweep.csv"), kept).unwrap();
    copy("a3", "moved");
    let csv = read(&p("moved").join("sweep.csv")).replacen("\n400,", "\n401,", 1);
    std::fs::write(p("moved").join("sweep.csv"), csv).unwrap();
    let out = p("merged");
    let cases: [(&[&str], &[&str]); 6] = [
        (&["a1", "a3"], &["1 of the 3 shards missing: 2"]),
        (&["a1", "a2", "a2", "a3"], &["a2", "are both shard 2/3"]),
        (
            &["a1", "a2", "other"],
            &["other", "shards of different sweeps", "set (the --set arguments)"],
        ),
        (&["a1", "a2", "plain"], &["plain", "no shard.json"]),
        (
            &["a1", "a2", "cut"],
            &["cut/sweep.csv", "2 rows, but its shard.json says 4"],
        ),
        (
            &["a1", "a2", "moved"],
            &["moved/sweep.csv, row 1 (run 9)", "contact.force is not 400"],
        ),
    ];
    for (dirs, needles) in cases {
        let output = run(scriber()
            .args(["sweep", "merge"])
            .args(dirs.iter().map(|d| p(d)))
            .arg("--out")
            .arg(&out));
        assert_input_error(&output, needles);
        assert!(!out.exists(), "{dirs:?}");
    }
    // A bad --shard is refused before any run.
    for (bad, says) in [
        ("0/3", "shards count from 1"),
        ("4/3", "at most N"),
        ("x", "expected I/N"),
    ] {
        let output = run(scriber()
            .arg("sweep")
            .arg(fixture("tiny.toml"))
            .args(SHARDED)
            .args(["--shard", bad, "--out"])
            .arg(&out));
        assert_input_error(&output, &[&format!("--shard {bad}"), says]);
        assert!(!out.exists());
    }
}
