//! Stroke order against vpype 1.15's `linesort --two-opt` on the committed line sets of
//! `scripts/order-compare/` (values in its `vpype.csv`, made by `vpype_compare.py`): the
//! pen-up travel, end of a line to start of the next, first line free, as vpype measures
//! it, must be at least as short on every set.

use scriber::task::drawing::Point2;
use scriber::task::order::{pen_up_travel, shortest, PenStart};
use std::path::{Path, PathBuf};

fn folder() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scripts/order-compare")
}

fn read_set(name: &str) -> Vec<Vec<f64>> {
    let path = folder().join("sets").join(format!("{name}.txt"));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    text.lines()
        .map(|line| {
            line.split_whitespace()
                .map(|x| x.parse().expect("a number"))
                .collect()
        })
        .collect()
}

#[test]
fn at_least_as_short_as_vpype_two_opt() {
    let csv = std::fs::read_to_string(folder().join("vpype.csv")).expect("vpype.csv");
    let mut sets = 0;
    for row in csv.lines().skip(1) {
        let f: Vec<&str> = row.split(',').collect();
        let number = |i: usize| f[i].parse::<f64>().expect("a number");
        let strokes = read_set(f[0]);
        assert_eq!(strokes.len().to_string(), f[1], "{}: stroke count", f[0]);
        let ends: Vec<[Point2; 2]> = strokes
            .iter()
            .map(|v| [[v[0], v[1]], [v[v.len() - 2], v[v.len() - 1]]])
            .collect();
        // The same lines as vpype read: the file-order travel agrees.
        let file: Vec<(usize, bool)> = (0..ends.len()).map(|k| (k, false)).collect();
        let file_travel = pen_up_travel(&ends, &file, PenStart::Free);
        assert!(
            (file_travel - number(2)).abs() < 1e-6 * number(2),
            "{}: {file_travel}",
            f[0]
        );
        let order = shortest(&ends, PenStart::Free);
        let mut seen = vec![false; ends.len()];
        assert!(order.iter().all(|&(k, _)| !std::mem::replace(&mut seen[k], true)));
        assert_eq!(order.len(), ends.len());
        let travel = pen_up_travel(&ends, &order, PenStart::Free);
        let vpype_two_opt = number(6);
        assert!(
            travel <= vpype_two_opt,
            "{}: scriber {travel:.1} against vpype --two-opt {vpype_two_opt:.1}",
            f[0]
        );
        sets += 1;
    }
    assert_eq!(sets, 5);
}
