//! `scriber eval`: one JSON object with the pose, Jacobian, gravity, mass matrix and torques,
//! matching Pinocchio on the reference robots; its value parsing, `--deg`, and its refusals.

use crate::common::{
    assert_all_close, assert_input_error, eval_json, fixture, key, list, matrix, numbers, path_arg,
    reference, run, scriber, temp_dir,
};
use serde_json::{Map, Value};

/// The samples of a Pinocchio reference file (`crates/scriber/tests/data/NAME.ref.json`).
pub(crate) fn reference_samples(name: &str) -> Vec<Map<String, Value>> {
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

pub(crate) fn assert_eval_contract(out: &Map<String, Value>, n: usize) {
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
