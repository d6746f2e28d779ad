//! The time-optimal parametrization against toppra (0.6.10, `scripts/topp-reference/`): a
//! six-joint analytic path `q_j(s) = A_j sin(w_j s + p_j)` under joint velocity and
//! acceleration limits, on uniform grids of 101 and 1001 points, at rest at both ends. Both
//! use the same collocation (constraints at each grid point, constant path acceleration on
//! each interval), so the squared path speeds agree point by point, not only the durations.

use scriber::algorithm::topp::{time_optimal, Linear};
use serde_json::Value;

fn list(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

#[test]
fn durations_and_speeds_equal_toppra() {
    let text = include_str!("../../data/topp_reference.json");
    let reference: Value = serde_json::from_str(text).unwrap();
    let (amplitude, frequency, phase) = (
        list(&reference["amplitude"]),
        list(&reference["frequency"]),
        list(&reference["phase"]),
    );
    let (velocity, acceleration) = (
        list(&reference["velocity_limit"]),
        list(&reference["acceleration_limit"]),
    );
    for case in reference["cases"].as_array().unwrap() {
        let points = case["points"].as_u64().unwrap() as usize;
        let grid: Vec<f64> = (0..points).map(|i| i as f64 / (points - 1) as f64).collect();
        let mut rows = Vec::with_capacity(points);
        let mut x_max = Vec::with_capacity(points);
        for &s in &grid {
            let mut here = Vec::new();
            let mut bound = f64::INFINITY;
            for j in 0..6 {
                let angle = frequency[j] * s + phase[j];
                let d1 = amplitude[j] * frequency[j] * angle.cos();
                let d2 = -amplitude[j] * frequency[j] * frequency[j] * angle.sin();
                // |q' s'| <= v, as a bound on s'^2; |q' u + q'' x| <= a.
                if d1 != 0.0 {
                    bound = bound.min((velocity[j] / d1).powi(2));
                }
                here.push(Linear {
                    a: d1,
                    b: d2,
                    c: 0.0,
                    lower: -acceleration[j],
                    upper: acceleration[j],
                });
            }
            rows.push(here);
            x_max.push(bound);
        }
        let profile = time_optimal(&grid, &rows, &x_max).unwrap();
        let expected = case["duration_s"].as_f64().unwrap();
        let relative = (profile.duration() - expected).abs() / expected;
        // toppra's solver keeps a little inside its sets (measured: 5e-8 of the duration at
        // 101 points, 4e-7 at 1001): never slower than it, and as fast to 1e-6.
        assert!(
            relative < 1e-6 && profile.duration() <= expected,
            "{points} points: {} s vs toppra's {expected} s",
            profile.duration()
        );
        let x_ref = list(&case["x"]);
        let scale = x_ref.iter().cloned().fold(0.0, f64::max);
        let worst = profile
            .x
            .iter()
            .zip(&x_ref)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        assert!(
            worst < 5e-6 * scale,
            "{points} points: s'^2 differs by {worst} (of {scale})"
        );
        // And the faster profile meets every constraint, at every grid point, to round-off.
        for i in 0..points - 1 {
            assert!(profile.x[i] <= x_max[i] * (1.0 + 1e-9), "speed at {i}");
            for r in &rows[i] {
                let value = r.a * profile.u[i] + r.b * profile.x[i];
                assert!(
                    value >= r.lower - 1e-9 && value <= r.upper + 1e-9,
                    "acceleration at {i}: {value}"
                );
            }
        }
    }
}
