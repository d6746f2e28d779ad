//! Full dynamics at one consistent state, and RK4 recording the rate that advanced it.
//!
//! With `dynamics = "full"` the torque of sample k is inverse dynamics at `q_k` with the
//! three-point derivatives through `q_{k-1}, q_k, q_{k+1}`: its error falls as `dt^2`.
//! The scheme used before (the rate leaving the sample, a backward difference of rates) is
//! rebuilt here from the same joint samples to show that it fell as `dt` only.

use scriber::algorithm::rnea;
use scriber::model::Data;
use scriber::task::scenario::Scenario;
use scriber::task::simulate::{simulate, Sample};
use std::ops::ControlFlow;
use std::path::Path;

struct Row {
    time: f64,
    q: Vec<f64>,
    qd: Vec<f64>,
    tau: Vec<f64>,
}

fn run(text: &str) -> (Scenario, Vec<Row>) {
    let base = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data");
    let scenario = Scenario::from_str(text, "test.toml", &base, "test").expect("the scenario loads");
    let mut rows = Vec::new();
    simulate(&scenario.task, |s: &Sample| {
        rows.push(Row {
            time: s.time,
            q: s.q.to_vec(),
            qd: s.qd.to_vec(),
            tau: s.tau.to_vec(),
        });
        ControlFlow::Continue(())
    })
    .expect("the run succeeds");
    (scenario, rows)
}

/// A UR3 far from singularities draws a circle of 0.2 m circumference in the air with a
/// trapezoidal speed profile (0.04 m/s, 0.04 m/s^2: accelerating over [0, 1] s, cruising,
/// braking over [5, 6] s), by RK4 (joint error O(dt^4), far below what is compared), with
/// full dynamics, at `rate` samples a second.
fn circle(rate: f64) -> String {
    format!(
        r#"robot = "ur3"
dynamics = "full"
[start]
joints_deg = [0, -60, 60, -60, 20, 0]
[wall]
normal = [1.0, 0.0, 0.0]
up = [0.0, 0.0, 1.0]
[[drawing.shapes]]
shape = "circle"
center = [0.0, 0.0]
radius = {radius}
[timing]
speed = 0.04
acceleration = 0.04
rate = {rate}
[contact]
force = 0.0
[solver]
method = "rk4"
"#,
        radius = 0.2 / (2.0 * std::f64::consts::PI)
    )
}

/// The torques the old scheme gave for the same joint samples: the forward difference
/// `(q_{k+1} - q_k) / dt` (the rate leaving sample k) and the backward difference of those
/// rates, half a step apart.
fn old_scheme_torques(scenario: &Scenario, rows: &[Row]) -> Vec<Vec<f64>> {
    let model = &scenario.task.model;
    let mut data = Data::new(model);
    let rate = |k: usize| -> Vec<f64> {
        let dt = rows[k + 1].time - rows[k].time;
        rows[k]
            .q
            .iter()
            .zip(&rows[k + 1].q)
            .map(|(a, b)| (b - a) / dt)
            .collect()
    };
    (1..rows.len() - 1)
        .map(|k| {
            let (qd, previous) = (rate(k), rate(k - 1));
            let dt = rows[k].time - rows[k - 1].time;
            let qdd: Vec<f64> = qd.iter().zip(&previous).map(|(a, b)| (a - b) / dt).collect();
            rnea(model, &mut data, &rows[k].q, &qd, &qdd, &[0.0; 6])
                .as_slice()
                .to_vec()
        })
        .collect()
}

/// Largest torque difference between a run and one with half its step, at the coarse run's
/// samples at least 0.1 s from where the speed profile's acceleration jumps (0, 1, 5 and
/// 6 s: there a three-point stencil straddles a kink and the error is O(dt) by design).
fn difference(coarse: &[(f64, Vec<f64>)], fine: &[(f64, Vec<f64>)]) -> f64 {
    let corners = [0.0, 1.0, 5.0, 6.0];
    let mut worst: f64 = 0.0;
    for (k, (t, tau)) in coarse.iter().enumerate() {
        if corners.iter().any(|c| (t - c).abs() < 0.1) {
            continue;
        }
        let (tf, tau_f) = &fine[2 * k];
        assert!((t - tf).abs() < 1e-12, "the samples line up: {t} {tf}");
        for (a, b) in tau.iter().zip(tau_f) {
            worst = worst.max((a - b).abs());
        }
    }
    worst
}

/// Halving the step divides the torque error by 4 (order 2) with the consistent scheme,
/// by 2 (order 1) with the old one. The observed order `log2(d1 / d2)` of three runs at
/// 50, 100 and 200 Hz is within 0.3 of the method's: the next term of the error expansion
/// is smaller by a factor of order `omega dt`, with `omega` ~1.3 rad/s the circle's rate.
#[test]
fn full_dynamics_torques_converge_at_second_order_and_the_old_scheme_at_first() {
    let runs: Vec<(Scenario, Vec<Row>)> = [50.0, 100.0, 200.0].iter().map(|&r| run(&circle(r))).collect();
    assert_eq!(runs[0].1.len(), 301, "6 s at 50 Hz");
    let new: Vec<Vec<(f64, Vec<f64>)>> = runs
        .iter()
        .map(|(_, rows)| rows.iter().map(|r| (r.time, r.tau.clone())).collect())
        .collect();
    let old: Vec<Vec<(f64, Vec<f64>)>> = runs
        .iter()
        .map(|(s, rows)| {
            // Old torques exist for the interior samples 1..n-1: shift so index 0 is sample 0.
            let mut v: Vec<(f64, Vec<f64>)> = vec![(rows[0].time, vec![f64::NAN; 6])];
            v.extend(
                rows[1..rows.len() - 1]
                    .iter()
                    .map(|r| r.time)
                    .zip(old_scheme_torques(s, rows)),
            );
            v.push((rows[rows.len() - 1].time, vec![f64::NAN; 6]));
            v
        })
        .collect();
    let order = |runs: &[Vec<(f64, Vec<f64>)>]| {
        let (d1, d2) = (difference(&runs[0], &runs[1]), difference(&runs[1], &runs[2]));
        assert!(d2 > 1e-12, "above round-off: {d2}");
        ((d1 / d2).log2(), d1, d2)
    };
    let (new_order, d1, d2) = order(&new);
    let (old_order, o1, o2) = order(&old);
    assert!(
        (new_order - 2.0).abs() < 0.3,
        "consistent scheme: order {new_order} ({d1:e}, {d2:e})"
    );
    assert!(
        (old_order - 1.0).abs() < 0.3,
        "old scheme: order {old_order} ({o1:e}, {o2:e})"
    );
    // And it is the more accurate one at every step tried.
    assert!(d2 < o2, "{d2:e} vs {o2:e}");
}

/// RK4's recorded rate is the one that advanced the joints: `q_{k+1} - q_k = dt qd_k` to
/// rounding (the first-stage rate differs from it by O(dt^2) relative, ~1e-6 rad here).
#[test]
fn rk4_records_the_rate_that_advanced_the_joints() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/sketch-rk4-ur3.toml");
    let text = std::fs::read_to_string(&path).unwrap();
    assert!(text.contains("method = \"rk4\"") && !text.contains("dynamics = \"full\""));
    let (_, rows) = run(&text);
    let mut worst: f64 = 0.0;
    for w in rows.windows(2) {
        let dt = w[1].time - w[0].time;
        for i in 0..w[0].q.len() {
            let step = w[1].q[i] - w[0].q[i];
            // Rounding: of q (|q| ~ 5 rad, 1e-15) and of the times (t ~ 16 s, 4e-15 s).
            let rounding = 4.0 * f64::EPSILON * (w[0].q[i].abs() + 1.0) + 1e-14 * w[0].qd[i].abs() * 16.0;
            worst = worst.max((step - dt * w[0].qd[i]).abs() / rounding);
        }
    }
    assert!(worst <= 1.0, "worst mismatch {worst} roundings");
}
