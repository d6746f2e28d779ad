//! scriber against values computed by Pinocchio 4.1 (cross-checked with Robotics Toolbox
//! for Python): `tests/data/*.ref.json`, for the models `tests/data/*.toml`.
//! Both libraries use f64 and the same conventions, so agreement is to round-off: 1e-9.

use scriber::algorithm;
use scriber::model::robot_file;
use scriber::Data;
use serde_json::Value;
use std::path::PathBuf;

const TOLERANCE: f64 = 1e-9;

fn data_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data")
}

fn vector(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

fn matrix(v: &Value) -> Vec<Vec<f64>> {
    v.as_array().unwrap().iter().map(vector).collect()
}

fn assert_close(what: &str, sample: usize, got: &[f64], want: &[f64]) {
    assert_eq!(got.len(), want.len(), "{what} sample {sample}: length");
    for (k, (g, w)) in got.iter().zip(want).enumerate() {
        assert!(
            (g - w).abs() <= TOLERANCE,
            "{what} sample {sample} entry {k}: got {g}, want {w}"
        );
    }
}

fn check(robot: &str) {
    let model = robot_file::load(&data_dir().join(format!("{robot}.toml"))).unwrap();
    let text = std::fs::read_to_string(data_dir().join(format!("{robot}.ref.json"))).unwrap();
    let reference: Value = serde_json::from_str(&text).unwrap();
    let samples = reference["samples"].as_array().unwrap();
    assert!(samples.len() >= 40);
    let mut data = Data::new(&model);
    let n = model.dof();
    for (s, sample) in samples.iter().enumerate() {
        let q = vector(&sample["q"]);
        let qd = vector(&sample["qd"]);
        let qdd = vector(&sample["qdd"]);
        let w = vector(&sample["wrench"]);
        let wrench = [w[0], w[1], w[2], w[3], w[4], w[5]];

        let pose = algorithm::forward_kinematics(&model, &mut data, &q).to_homogeneous_rows();
        let want = matrix(&sample["pose"]);
        for r in 0..4 {
            assert_close("pose", s, &pose[r], &want[r]);
        }
        let j = algorithm::jacobian(&model, &mut data, &q).clone();
        let want = matrix(&sample["jacobian"]);
        for r in 0..6 {
            let row: Vec<f64> = (0..n).map(|c| j[(r, c)]).collect();
            assert_close("jacobian", s, &row, &want[r]);
        }
        let g = algorithm::gravity(&model, &mut data, &q).as_slice().to_vec();
        assert_close("gravity", s, &g, &vector(&sample["gravity"]));
        let m = algorithm::mass_matrix(&model, &mut data, &q).clone();
        let want = matrix(&sample["mass_matrix"]);
        for r in 0..n {
            let row: Vec<f64> = (0..n).map(|c| m[(r, c)]).collect();
            assert_close("mass_matrix", s, &row, &want[r]);
        }
        let tau = algorithm::rnea(&model, &mut data, &q, &qd, &qdd, &wrench)
            .as_slice()
            .to_vec();
        assert_close("tau", s, &tau, &vector(&sample["tau"]));
    }
}

#[test]
fn ur3_standard_dh_matches_pinocchio() {
    check("ur3");
}

#[test]
fn puma_modified_dh_with_tool_matches_pinocchio() {
    check("puma_mdh");
}
