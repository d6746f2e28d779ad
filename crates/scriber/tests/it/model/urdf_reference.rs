//! scriber's URDF loader and kernels against Pinocchio on the URDF files of `examples/urdf/`:
//! `tests/data/urdf/NAME.ref.json`, written by `scripts/reference/generate.py` (Pinocchio
//! loads the same URDF itself, and locks the joints off the chain to the tip at zero).
//! Both compute in f64 with the same conventions, so agreement is to round-off: 1e-9.

use scriber::algorithm;
use scriber::model::urdf;
use scriber::Data;
use serde_json::Value;
use std::path::Path;

const TOLERANCE: f64 = 1e-9;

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

/// Checks every entry and returns the largest difference seen.
fn assert_close(what: &str, sample: usize, got: &[f64], want: &[f64]) -> f64 {
    assert_eq!(got.len(), want.len(), "{what} sample {sample}: length");
    let mut worst = 0.0f64;
    for (k, (g, w)) in got.iter().zip(want).enumerate() {
        assert!(
            (g - w).abs() <= TOLERANCE,
            "{what} sample {sample} entry {k}: got {g}, want {w}"
        );
        worst = worst.max((g - w).abs());
    }
    worst
}

fn check(name: &str, file: &str, tip: &str, locked: usize) {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/urdf");
    let model = urdf::load(&Path::new(dir).join(file), Some(tip)).unwrap();
    let text = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("tests/data/urdf/{name}.ref.json")),
    )
    .unwrap();
    let reference: Value = serde_json::from_str(&text).unwrap();
    assert_eq!(reference["tip"], tip);
    // The same joints, in the same order, and the same ones locked.
    let names: Vec<&str> = model.joints().iter().map(|j| j.name.as_str()).collect();
    let want: Vec<&str> = reference["joints"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_str().unwrap())
        .collect();
    assert_eq!(names, want);
    assert_eq!(reference["locked_joints"].as_array().unwrap().len(), locked);
    assert_eq!(model.notes().len(), locked, "{:?}", model.notes());
    let samples = reference["samples"].as_array().unwrap();
    assert!(samples.len() >= 40);
    let mut data = Data::new(&model);
    let n = model.dof();
    let mut worst = 0.0f64;
    for (s, sample) in samples.iter().enumerate() {
        let q = vector(&sample["q"]);
        let qd = vector(&sample["qd"]);
        let qdd = vector(&sample["qdd"]);
        let w = vector(&sample["wrench"]);
        let wrench = [w[0], w[1], w[2], w[3], w[4], w[5]];
        let pose = algorithm::forward_kinematics(&model, &mut data, &q).to_homogeneous_rows();
        let want = matrix(&sample["pose"]);
        for r in 0..4 {
            worst = worst.max(assert_close("pose", s, &pose[r], &want[r]));
        }
        let j = algorithm::jacobian(&model, &mut data, &q).clone();
        let want = matrix(&sample["jacobian"]);
        for r in 0..6 {
            let row: Vec<f64> = (0..n).map(|c| j[(r, c)]).collect();
            worst = worst.max(assert_close("jacobian", s, &row, &want[r]));
        }
        let g = algorithm::gravity(&model, &mut data, &q).as_slice().to_vec();
        worst = worst.max(assert_close("gravity", s, &g, &vector(&sample["gravity"])));
        let m = algorithm::mass_matrix(&model, &mut data, &q).clone();
        let want = matrix(&sample["mass_matrix"]);
        for r in 0..n {
            let row: Vec<f64> = (0..n).map(|c| m[(r, c)]).collect();
            worst = worst.max(assert_close("mass_matrix", s, &row, &want[r]));
        }
        let tau = algorithm::rnea(&model, &mut data, &q, &qd, &qdd, &wrench)
            .as_slice()
            .to_vec();
        worst = worst.max(assert_close("tau", s, &tau, &vector(&sample["tau"])));
    }
    println!("{name}: largest difference from Pinocchio {worst:.3e}");
}

#[test]
fn ur3_urdf_matches_pinocchio() {
    check("ur3", "ur3_robot.urdf", "tool0", 0);
}

#[test]
fn ur5_urdf_matches_pinocchio() {
    check("ur5", "ur5_robot.urdf", "tool0", 0);
}

#[test]
fn ur10_urdf_matches_pinocchio() {
    check("ur10", "ur10_robot.urdf", "tool0", 0);
}

#[test]
fn panda_urdf_with_locked_fingers_matches_pinocchio() {
    check("panda", "panda.urdf", "panda_hand_tcp", 2);
}
