//! The founding report's scenario, corrected: its max / min / mean joint torques pinned to
//! the four decimals `docs/report.md` and the README print (a change to the kinematics,
//! dynamics, path, timing or integrator that moves them fails here). The values themselves
//! rest on the Pinocchio-matched kernels (`model/reference.rs`) and on `tau_1 = 5 N y_tip`,
//! checked independently below.

use scriber::task::scenario::Scenario;
use scriber::task::simulate::simulate;
use std::ops::ControlFlow;

/// (max, min, mean) a joint, N m, as docs/report.md gives them.
const CORRECTED: [[f64; 3]; 6] = [
    [-1.6891, -2.1892, -1.9391],
    [-8.6247, -14.5192, -11.6225],
    [-11.5453, -11.8113, -11.6978],
    [0.0070, -0.1694, -0.0870],
    [0.0016, -0.0380, -0.0195],
    [0.0, 0.0, 0.0],
];

#[test]
fn the_reports_scenario_gives_the_corrected_table() {
    let task = Scenario::report().task;
    let mut joint1_lever = 0.0_f64;
    let summary = simulate(&task, |sample| {
        // Joint 1's axis is base z and gravity acts along it: only the wall's 5 N along x,
        // at the pen tip's y, loads it: tau_1 = -(p x F)_z = 5 N y_tip.
        let expected = 5.0 * sample.tcp.y;
        joint1_lever = joint1_lever.max((sample.tau[0] - expected).abs());
        ControlFlow::Continue(())
    })
    .expect("the report's scenario runs");
    assert!(
        joint1_lever < 1e-12,
        "joint 1 is off 5 N x y_tip by {joint1_lever}"
    );
    assert_eq!(summary.samples, 5001);
    let mean = summary.torque.mean();
    for (j, [max, min, average]) in CORRECTED.iter().enumerate() {
        let found = [summary.torque.max[j], summary.torque.min[j], mean[j]];
        for (what, (value, printed)) in ["max", "min", "mean"]
            .iter()
            .zip(found.iter().zip([max, min, average]))
        {
            // Printed to four decimals: within half a unit of the last one.
            assert!(
                (value - printed).abs() <= 0.5e-4 + 1e-12,
                "joint {} {what}: {value} is not {printed} to four decimals",
                j + 1
            );
        }
    }
}
