//! `trajectory.csv`: its torques are `scriber eval`'s at the recorded joints (with the
//! recorded rates and the wall's wrench under full dynamics), `--csv-every`, `--no-csv`, the
//! size warning, and the stroke and pen-down columns of a drawing of several strokes.

use crate::common::{
    assert_all_close, assert_outputs, assert_success, close, draw_run, eval_json, fixture, key, list, matrix,
    numbers, path_arg, read_folder, report_run, run, scriber, single_json_object, stderr_of, stdout_of,
    temp_dir, whiteboard_run, OUTPUTS,
};
use serde_json::{Map, Value};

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

// ---------------------------------------------------------------------------------------------
// Torques against scriber eval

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
// --csv-every, --no-csv and the size warning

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
