//! scriber's stroke order against vpype's `linesort` on the line sets of
//! `scripts/order-compare/` (see its README): prints a Markdown table of pen-up travel and
//! time.
//!
//! `cargo run --release -p scriber --example order_compare`

use scriber::task::drawing::Point2;
use scriber::task::order::{pen_up_travel, shortest, PenStart};
use std::path::{Path, PathBuf};
use std::time::Instant;

fn folder() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scripts/order-compare")
}

/// First and last point of every stroke of `sets/NAME.txt`.
fn read_set(name: &str) -> Vec<[Point2; 2]> {
    let path = folder().join("sets").join(format!("{name}.txt"));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    text.lines()
        .map(|line| {
            let v: Vec<f64> = line
                .split_whitespace()
                .map(|x| x.parse().expect("a number"))
                .collect();
            [[v[0], v[1]], [v[v.len() - 2], v[v.len() - 1]]]
        })
        .collect()
}

fn main() {
    let csv = std::fs::read_to_string(folder().join("vpype.csv")).expect("scripts/order-compare/vpype.csv");
    println!("| set | strokes | file order | vpype linesort | vpype --two-opt | scriber `shortest` | scriber time |");
    println!("| --- | ---: | ---: | ---: | ---: | ---: | ---: |");
    for row in csv.lines().skip(1) {
        let f: Vec<&str> = row.split(',').collect();
        let (name, strokes) = (f[0], f[1]);
        let number = |i: usize| f[i].parse::<f64>().expect("a number");
        let ends = read_set(name);
        let started = Instant::now();
        let order = shortest(&ends, PenStart::Free);
        let seconds = started.elapsed().as_secs_f64();
        let travel = pen_up_travel(&ends, &order, PenStart::Free);
        println!(
            "| {name} | {strokes} | {:.0} | {:.0} ({}s) | {:.0} ({}s) | {travel:.0} | {:.0} ms |",
            number(2),
            number(4),
            f[3],
            number(6),
            f[5],
            seconds * 1e3
        );
    }
}
