//! The fastest timing's time-optimal profiles against toppra (0.6.10,
//! `scripts/topp-reference/drawings.py`) on three drawings' joint paths: the UR5e logo
//! (rated torques bind), the Panda whiteboard (joint accelerations) and the UR10e polishing
//! at 40 N (speeds and torques). toppra builds its own joint velocity and acceleration
//! constraints from the same `q'(s)`, `q''(s)` and limits and takes scriber's torque rows
//! (its inverse dynamics with the wall's press and friction) as given; both discretize by
//! collocation on the same grid. Measured: every piece within 7.2e-6 of toppra's duration
//! (toppra's seidel solver works to about 1e-6 of each bound); the test allows 1e-4.

use scriber::task::fastest::{first_pass, FastestSettings};
use scriber::task::scenario::Scenario;
use serde_json::Value;
use std::path::Path;

#[test]
fn the_fastest_profiles_of_three_drawings_equal_toppra() {
    let text = include_str!("../../data/topp_drawings.json");
    let reference: Value = serde_json::from_str(text).unwrap();
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let cases = reference["cases"].as_array().unwrap();
    assert_eq!(cases.len(), 3);
    for case in cases {
        let scenario = Scenario::load(&root.join(case["scenario"].as_str().unwrap())).unwrap();
        let pieces = first_pass(&scenario.task, &FastestSettings::default()).unwrap();
        let theirs: Vec<f64> = case["piece_durations_s"]
            .as_array()
            .unwrap()
            .iter()
            .map(|d| d.as_f64().unwrap())
            .collect();
        assert_eq!(pieces.len(), theirs.len(), "{}", case["scenario"]);
        for (k, (piece, their)) in pieces.iter().zip(&theirs).enumerate() {
            let ours = piece.profile.duration();
            assert!(
                (ours - their).abs() <= 1e-4 * their,
                "{} piece {k}: {ours} s, toppra {their} s",
                case["scenario"]
            );
        }
        let total: f64 = pieces.iter().map(|p| p.profile.duration()).sum();
        let their_total = case["duration_s"].as_f64().unwrap();
        assert!((total - their_total).abs() <= 1e-4 * their_total);
    }
}
