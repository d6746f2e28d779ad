//! Stroke order on many strokes.
//!
//! `cargo bench --bench order`: `order/shortest_3000` orders 3000 random strokes (short
//! lines scattered over a 1 m square, the first fixed) by greedy nearest neighbour, 2-opt
//! and Or-opt ([`scriber::task::order::shortest`]).

use criterion::{criterion_group, criterion_main, Criterion};
use scriber::task::drawing::Point2;
use scriber::task::order::{pen_up_travel, shortest, PenStart};

/// `count` random strokes: a start uniform in the unit square, an end up to 5 cm away.
fn random_strokes(count: usize) -> Vec<[Point2; 2]> {
    // A 64-bit LCG: deterministic, no dependency.
    let mut state = 0x9e37_79b9_7f4a_7c15u64;
    let mut next = || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    (0..count)
        .map(|_| {
            let a = [next(), next()];
            let (angle, length) = (next() * std::f64::consts::TAU, 0.05 * next());
            [a, [a[0] + length * angle.cos(), a[1] + length * angle.sin()]]
        })
        .collect()
}

fn order(c: &mut Criterion) {
    let ends = random_strokes(3000);
    let file: Vec<(usize, bool)> = (0..ends.len()).map(|k| (k, false)).collect();
    let tour = shortest(&ends, PenStart::FirstStroke);
    println!(
        "3000 random strokes: pen-up travel {:.3} m in file order, {:.3} m ordered",
        pen_up_travel(&ends, &file, PenStart::FirstStroke),
        pen_up_travel(&ends, &tour, PenStart::FirstStroke)
    );
    let mut group = c.benchmark_group("order");
    group.sample_size(10);
    group.bench_function("shortest_3000", |b| {
        b.iter(|| shortest(&ends, PenStart::FirstStroke))
    });
    group.finish();
}

criterion_group!(benches, order);
criterion_main!(benches);
