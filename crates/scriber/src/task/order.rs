//! Stroke order: which stroke to draw next, and in which direction, to keep pen-up travel
//! short.
//!
//! The cost of an order is the in-plane pen-up travel: the sum of the distances from the end
//! of each stroke to the start of the next (vpype's `pen_up_length`), plus, when the pen
//! starts at a given point ([`PenStart::At`]), from there to the first stroke. Strokes are
//! only points here: their start and end.
//!
//! [`shortest`] builds an order by greedy nearest neighbour (the nearest free stroke end
//! next, the stroke reversed if that end is its end), then improves it by 2-opt with
//! reversal until no move shortens it: reversing a run of strokes `i..=j` (each stroke
//! reversed too) changes only the two pen-up moves at its ends, so a move is tested in
//! constant time; a run of one stroke is a plain reversal. Then Or-opt moves runs of up to
//! three strokes elsewhere (either direction), and 2-opt runs again, until neither helps.
//! The result is a local optimum of both neighbourhoods, never longer than the greedy order.

use super::drawing::Point2;

/// How strokes are ordered.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Order {
    /// Reorder and reverse strokes to shorten pen-up travel (see the module docs).
    Shortest,
    /// Keep the file's order and directions.
    File,
}

/// Where the pen is when the drawing starts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PenStart {
    /// On the start of the file's first stroke: that stroke stays first, in its direction
    /// (as vpype's `linesort`).
    FirstStroke,
    /// On the wall at this point (wall coordinates, m); the first stroke is free.
    At(Point2),
}

fn distance(a: Point2, b: Point2) -> f64 {
    (a[0] - b[0]).hypot(a[1] - b[1])
}

/// The point where stroke `(k, reversed)` starts.
fn entry(ends: &[[Point2; 2]], (k, reversed): (usize, bool)) -> Point2 {
    ends[k][usize::from(reversed)]
}

/// The point where stroke `(k, reversed)` ends.
fn exit(ends: &[[Point2; 2]], (k, reversed): (usize, bool)) -> Point2 {
    ends[k][usize::from(!reversed)]
}

/// Pen-up travel (m) of drawing the strokes with ends `ends[k] = [start, end]` in `order`
/// (stroke index, reversed), starting as `start` says.
pub fn pen_up_travel(ends: &[[Point2; 2]], order: &[(usize, bool)], start: PenStart) -> f64 {
    let mut total = match (start, order.first()) {
        (PenStart::At(p), Some(&first)) => distance(p, entry(ends, first)),
        _ => 0.0,
    };
    for pair in order.windows(2) {
        total += distance(exit(ends, pair[0]), entry(ends, pair[1]));
    }
    total
}

/// A short order of the strokes with ends `ends[k] = [start, end]`: every stroke once, as
/// `(index, reversed)` (see the module docs).
pub fn shortest(ends: &[[Point2; 2]], start: PenStart) -> Vec<(usize, bool)> {
    let mut tour = greedy(ends, start);
    let fixed = usize::from(start == PenStart::FirstStroke);
    let origin = match start {
        PenStart::At(p) => p,
        PenStart::FirstStroke => [f64::NAN, f64::NAN],
    };
    let mut tour_ends: Vec<[Point2; 2]> = tour.iter().map(|&s| [entry(ends, s), exit(ends, s)]).collect();
    // Each round can only shorten the tour; the cap guards against float ties cycling.
    for _ in 0..100 {
        let improved_2opt = two_opt(&mut tour, &mut tour_ends, fixed, origin);
        let improved_or = or_opt(&mut tour, &mut tour_ends, fixed, origin);
        if !improved_2opt && !improved_or {
            break;
        }
    }
    tour
}

/// Greedy nearest neighbour from the start.
fn greedy(ends: &[[Point2; 2]], start: PenStart) -> Vec<(usize, bool)> {
    let n = ends.len();
    let mut free: Vec<usize> = (0..n).collect();
    let mut tour = Vec::with_capacity(n);
    let mut pen = match start {
        PenStart::FirstStroke => {
            if n == 0 {
                return tour;
            }
            free.swap_remove(0);
            tour.push((0, false));
            ends[0][1]
        }
        PenStart::At(p) => p,
    };
    while !free.is_empty() {
        let mut best = (f64::INFINITY, 0, false);
        for (slot, &k) in free.iter().enumerate() {
            for reversed in [false, true] {
                let d = distance(pen, ends[k][usize::from(reversed)]);
                if d < best.0 {
                    best = (d, slot, reversed);
                }
            }
        }
        let k = free.swap_remove(best.1);
        tour.push((k, best.2));
        pen = ends[k][usize::from(!best.2)];
    }
    tour
}

/// Smallest gain that counts as an improvement, m (below it, float noise).
const GAIN: f64 = 1e-12;

/// The point before position `i`: the previous stroke's exit, or the pen's start.
fn before(tour_ends: &[[Point2; 2]], i: usize, origin: Point2) -> Point2 {
    if i == 0 {
        origin
    } else {
        tour_ends[i - 1][1]
    }
}

fn reverse_run(tour: &mut [(usize, bool)], tour_ends: &mut [[Point2; 2]], i: usize, j: usize) {
    tour[i..=j].reverse();
    tour_ends[i..=j].reverse();
    for k in i..=j {
        tour[k].1 = !tour[k].1;
        tour_ends[k].swap(0, 1);
    }
}

/// 2-opt with reversal, first improvement, until no move helps. Returns whether it
/// improved anything.
fn two_opt(tour: &mut [(usize, bool)], tour_ends: &mut [[Point2; 2]], fixed: usize, origin: Point2) -> bool {
    let n = tour.len();
    let mut any = false;
    loop {
        let mut improved = false;
        for i in fixed..n {
            let prev = before(tour_ends, i, origin);
            // With no pen start and i = 0 there is no edge before the run.
            let open_start = !prev[0].is_finite();
            for j in i..n {
                let a = tour_ends[i][0];
                let b = tour_ends[j][1];
                let (mut old, mut new) = if open_start {
                    (0.0, 0.0)
                } else {
                    (distance(prev, a), distance(prev, b))
                };
                if j + 1 < n {
                    let next = tour_ends[j + 1][0];
                    old += distance(b, next);
                    new += distance(a, next);
                }
                if new < old - GAIN {
                    reverse_run(tour, tour_ends, i, j);
                    improved = true;
                }
            }
        }
        if !improved {
            return any;
        }
        any = true;
    }
}

/// Or-opt: moves a run of 1 to 3 strokes to another place, either direction, first
/// improvement. Returns whether it improved anything.
fn or_opt(
    tour: &mut Vec<(usize, bool)>,
    tour_ends: &mut Vec<[Point2; 2]>,
    fixed: usize,
    origin: Point2,
) -> bool {
    let n = tour.len();
    let gap = |from: Option<Point2>, to: Option<Point2>| match (from, to) {
        (Some(a), Some(b)) if a[0].is_finite() => distance(a, b),
        _ => 0.0,
    };
    let mut any = false;
    let mut improved = true;
    while improved {
        improved = false;
        'runs: for len in 1..=3usize.min(n.saturating_sub(fixed)) {
            for i in fixed..=n - len {
                let j = i + len - 1;
                let prev = (i > 0 || origin[0].is_finite()).then(|| before(tour_ends, i, origin));
                let next = (j + 1 < n).then(|| tour_ends[j + 1][0]);
                let (a, b) = (tour_ends[i][0], tour_ends[j][1]);
                let removed = gap(prev, Some(a)) + gap(Some(b), next) - gap(prev, next);
                if removed <= GAIN {
                    continue;
                }
                // Insert between positions p-1 and p of the tour without the run.
                for p in fixed..=n {
                    if p >= i && p <= j + 1 {
                        continue;
                    }
                    let left = if p == 0 {
                        origin[0].is_finite().then_some(origin)
                    } else {
                        Some(tour_ends[p - 1][1])
                    };
                    let right = (p < n).then(|| tour_ends[p][0]);
                    let base = gap(left, right);
                    for reversed in [false, true] {
                        let (first, last) = if reversed { (b, a) } else { (a, b) };
                        let added = gap(left, Some(first)) + gap(Some(last), right) - base;
                        if added < removed - GAIN {
                            let mut run: Vec<(usize, bool)> = tour.drain(i..=j).collect();
                            let mut run_ends: Vec<[Point2; 2]> = tour_ends.drain(i..=j).collect();
                            if reversed {
                                run.reverse();
                                run_ends.reverse();
                                for (s, e) in run.iter_mut().zip(run_ends.iter_mut()) {
                                    s.1 = !s.1;
                                    e.swap(0, 1);
                                }
                            }
                            let at = if p > j { p - len } else { p };
                            tour.splice(at..at, run);
                            tour_ends.splice(at..at, run_ends);
                            improved = true;
                            any = true;
                            continue 'runs;
                        }
                    }
                }
            }
        }
    }
    any
}

#[cfg(test)]
mod tests {
    use super::*;

    fn line(a: Point2, b: Point2) -> [Point2; 2] {
        [a, b]
    }

    fn is_permutation(tour: &[(usize, bool)], n: usize) -> bool {
        let mut seen = vec![false; n];
        tour.iter().all(|&(k, _)| !std::mem::replace(&mut seen[k], true)) && tour.len() == n
    }

    /// Four unit strokes on a line, shuffled and some reversed: the optimum is to draw them
    /// left to right, pen-up travel = the three unit gaps = 3 (by hand).
    #[test]
    fn collinear_strokes_are_drawn_in_a_row() {
        let ends = [
            line([0.0, 0.0], [1.0, 0.0]),
            line([5.0, 0.0], [4.0, 0.0]),
            line([2.0, 0.0], [3.0, 0.0]),
            line([7.0, 0.0], [6.0, 0.0]),
        ];
        let tour = shortest(&ends, PenStart::FirstStroke);
        assert!(is_permutation(&tour, 4));
        assert_eq!(tour, vec![(0, false), (2, false), (1, true), (3, true)]);
        assert!((pen_up_travel(&ends, &tour, PenStart::FirstStroke) - 3.0).abs() < 1e-12);
        let file: Vec<_> = (0..4).map(|k| (k, false)).collect();
        // File order: |1-5| + |4-2| + |3-7| = 4 + 2 + 4 = 10.
        assert!((pen_up_travel(&ends, &file, PenStart::FirstStroke) - 10.0).abs() < 1e-12);
    }

    /// Random sets of 6 strokes: never longer than file order or greedy, never shorter than
    /// the optimum found by trying all 6! 2^6 orders and directions, and a local optimum: no
    /// reversal of a run and no move of one stroke elsewhere (either direction), each
    /// evaluated from scratch, shortens it. Most sets reach the optimum.
    #[test]
    fn matches_brute_force_on_small_sets() {
        // A deterministic pseudo-random generator (no dependency): 64-bit LCG.
        let mut state = 0x2545_f491_4f6c_dd1du64;
        let mut next = || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut optimal = 0;
        for _ in 0..30 {
            let n = 6;
            let ends: Vec<[Point2; 2]> = (0..n).map(|_| [[next(), next()], [next(), next()]]).collect();
            for start in [PenStart::FirstStroke, PenStart::At([0.5, 0.5])] {
                let tour = shortest(&ends, start);
                assert!(is_permutation(&tour, n));
                let found = pen_up_travel(&ends, &tour, start);
                let best = brute_force(&ends, start);
                let file: Vec<_> = (0..n).map(|k| (k, false)).collect();
                assert!(found <= pen_up_travel(&ends, &file, start) + 1e-12);
                assert!(found <= pen_up_travel(&ends, &greedy(&ends, start), start) + 1e-12);
                assert!(found >= best - 1e-12);
                optimal += usize::from(found <= best + 1e-12);
                let fixed = usize::from(start == PenStart::FirstStroke);
                for i in fixed..n {
                    for j in i..n {
                        let mut other = tour.clone();
                        other[i..=j].reverse();
                        other[i..=j].iter_mut().for_each(|s| s.1 = !s.1);
                        assert!(pen_up_travel(&ends, &other, start) >= found - 1e-12);
                    }
                    for p in fixed..n {
                        for reversed in [false, true] {
                            let mut other = tour.clone();
                            let mut s = other.remove(i);
                            s.1 ^= reversed;
                            other.insert(p, s);
                            assert!(pen_up_travel(&ends, &other, start) >= found - 1e-12);
                        }
                    }
                }
            }
        }
        assert!(optimal >= 40, "optimal in {optimal} of 60");
    }

    fn brute_force(ends: &[[Point2; 2]], start: PenStart) -> f64 {
        fn go(
            ends: &[[Point2; 2]],
            start: PenStart,
            tour: &mut Vec<(usize, bool)>,
            used: &mut Vec<bool>,
            best: &mut f64,
        ) {
            if tour.len() == ends.len() {
                *best = best.min(pen_up_travel(ends, tour, start));
                return;
            }
            for k in 0..ends.len() {
                if used[k] {
                    continue;
                }
                for reversed in [false, true] {
                    if tour.is_empty() && start == PenStart::FirstStroke && (k != 0 || reversed) {
                        continue;
                    }
                    used[k] = true;
                    tour.push((k, reversed));
                    go(ends, start, tour, used, best);
                    tour.pop();
                    used[k] = false;
                }
            }
        }
        let mut best = f64::INFINITY;
        go(
            ends,
            start,
            &mut Vec::new(),
            &mut vec![false; ends.len()],
            &mut best,
        );
        best
    }

    /// From a given pen position the first stroke is free: the pen goes to the nearest end.
    #[test]
    fn a_pen_start_picks_the_nearest_stroke_first() {
        let ends = [line([10.0, 0.0], [11.0, 0.0]), line([2.0, 0.0], [1.0, 0.0])];
        let tour = shortest(&ends, PenStart::At([0.0, 0.0]));
        assert_eq!(tour, vec![(1, true), (0, false)]);
        // 1 to reach (1, 0), then from (2, 0) to (10, 0).
        assert!((pen_up_travel(&ends, &tour, PenStart::At([0.0, 0.0])) - 9.0).abs() < 1e-12);
    }
}
