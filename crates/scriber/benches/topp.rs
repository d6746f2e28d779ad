//! The time-optimal path parametrization (`scriber::algorithm::topp`) on the six-joint sine
//! path of its toppra reference test, with joint velocity and acceleration limits, on grids
//! of 100 and 1000 intervals: `cargo bench -p scriber --bench topp`.

use criterion::{criterion_group, criterion_main, Criterion};
use scriber::algorithm::topp::{time_optimal, Linear};

const AMPLITUDE: [f64; 6] = [0.8, 0.5, 1.2, 0.3, 0.9, 0.6];
const FREQUENCY: [f64; 6] = [2.0, 3.0, 1.5, 5.0, 2.5, 4.0];
const PHASE: [f64; 6] = [0.1, 0.7, -0.4, 1.1, 0.0, -0.9];
const VELOCITY: [f64; 6] = [1.0, 0.8, 1.5, 2.0, 1.2, 2.5];
const ACCELERATION: [f64; 6] = [3.0, 2.0, 4.0, 6.0, 5.0, 8.0];

/// The grid, each point's acceleration rows and its bound on `s'^2`.
fn problem(intervals: usize) -> (Vec<f64>, Vec<Vec<Linear>>, Vec<f64>) {
    let grid: Vec<f64> = (0..=intervals).map(|i| i as f64 / intervals as f64).collect();
    let mut rows = Vec::new();
    let mut x_max = Vec::new();
    for &s in &grid {
        let mut bound = f64::INFINITY;
        let mut here = Vec::new();
        for j in 0..6 {
            let angle = FREQUENCY[j] * s + PHASE[j];
            let d1 = AMPLITUDE[j] * FREQUENCY[j] * angle.cos();
            let d2 = -AMPLITUDE[j] * FREQUENCY[j] * FREQUENCY[j] * angle.sin();
            bound = bound.min((VELOCITY[j] / d1).powi(2));
            here.push(Linear {
                a: d1,
                b: d2,
                c: 0.0,
                lower: -ACCELERATION[j],
                upper: ACCELERATION[j],
            });
        }
        rows.push(here);
        x_max.push(bound);
    }
    (grid, rows, x_max)
}

fn topp(c: &mut Criterion) {
    let mut group = c.benchmark_group("topp");
    for intervals in [100, 1000] {
        let (grid, rows, x_max) = problem(intervals);
        group.bench_function(format!("sine6_{intervals}"), |b| {
            b.iter(|| time_optimal(&grid, &rows, &x_max).expect("a feasible path"))
        });
    }
    group.finish();
}

criterion_group!(benches, topp);
criterion_main!(benches);
