//! Stroke order: which stroke to draw next, and in which direction, to keep pen-up travel
//! short.
//!
//! The cost of an order is the in-plane pen-up travel: the sum of the distances from the end
//! of each stroke to the start of the next (vpype's `pen_up_length`), plus, when the pen
//! starts at a given point ([`PenStart::At`]), from there to the first stroke. Strokes are
//! only points here: their start and end.
//!
//! [`shortest`] builds an order by greedy nearest neighbour (the nearest free stroke end
//! next, the stroke reversed if that end is its end), then improves it by local search:
//! - 2-opt with reversal: reversing a run of strokes `i..=j` (each stroke reversed too)
//!   changes only the two pen-up moves at its ends, so a move is tested in constant time; a
//!   run of one stroke is a plain reversal;
//! - Or-opt: a run of up to 12 strokes moved elsewhere, either direction.
//!
//! Moves are first tried only towards each stroke end's 16 nearest other ends (a uniform
//! grid finds them), which makes a sweep linear in the number of strokes; then, for up to
//! 2000 strokes, 2-opt over every pair (as vpype's `--two-opt`, quadratic a sweep)
//! alternates with Or-opt until neither helps. Every move shortens the order, so the result
//! is never longer than the greedy one; it is a local optimum, not the optimum. About 0.1 s
//! for 3000 random strokes (`benches/order.rs`); the comparison with vpype is in
//! `scripts/order-compare/`.

use crate::math::Point2;

/// How strokes are ordered.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Order {
    /// Reorder and reverse strokes to shorten pen-up travel (see the module docs).
    Shortest,
    /// Keep the file's order and directions.
    File,
}

impl Order {
    /// Both orders, the default first.
    pub const ALL: [Order; 2] = [Order::Shortest, Order::File];

    /// The name scenario files use (`[drawing] order`).
    pub fn name(self) -> &'static str {
        match self {
            Order::Shortest => "shortest",
            Order::File => "file",
        }
    }
}

/// Where the pen is when the drawing starts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PenStart {
    /// On the start of the file's first stroke: that stroke stays first, in its direction.
    FirstStroke,
    /// Anywhere: no stroke is fixed and no travel to the first is counted (what vpype's
    /// `linesort --two-opt` optimises).
    Free,
    /// On the wall at this point (wall coordinates, m); the first stroke is free.
    At(Point2),
}

fn distance(a: Point2, b: Point2) -> f64 {
    squared_distance(a, b).sqrt()
}

fn squared_distance(a: Point2, b: Point2) -> f64 {
    let (dx, dy) = (a[0] - b[0], a[1] - b[1]);
    dx * dx + dy * dy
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
    if ends.is_empty() {
        return Vec::new();
    }
    let neighbours = neighbours(ends, NEIGHBOURS);
    let mut tour = Tour::new(ends, greedy(ends, start, &neighbours), start);
    // Each round only shortens the tour; the caps guard against float ties cycling. First
    // the fast candidate moves, then (up to a size where its quadratic sweeps stay quick)
    // 2-opt over every pair, with Or-opt between.
    for _ in 0..1000 {
        let improved_2opt = tour.two_opt(&neighbours);
        let improved_or = tour.or_opt(&neighbours);
        if !improved_2opt && !improved_or {
            break;
        }
    }
    let full_rounds = if ends.len() <= EVERY_PAIR_UP_TO { 1000 } else { 0 };
    for _ in 0..full_rounds {
        let improved_2opt = tour.two_opt_every_pair();
        let improved_or = improved_2opt && tour.or_opt(&neighbours);
        if !improved_2opt && !improved_or {
            break;
        }
    }
    tour.order
}

/// Greedy nearest neighbour from the start (for [`PenStart::Free`], from the first
/// stroke, as vpype): the nearest free end among the pen's candidate neighbours (sorted, so
/// the first free one is the nearest of all), else by a scan of the free strokes.
fn greedy(ends: &[[Point2; 2]], start: PenStart, neighbours: &[Vec<u32>]) -> Vec<(usize, bool)> {
    let n = ends.len();
    // Free strokes in a list with slots, for removal in constant time.
    let mut free: Vec<usize> = (0..n).collect();
    let mut slot: Vec<usize> = (0..n).collect();
    let mut tour = Vec::with_capacity(n);
    let take = |k: usize, free: &mut Vec<usize>, slot: &mut Vec<usize>| {
        let s = slot[k];
        let last = *free.last().expect("a free stroke");
        free.swap_remove(s);
        if last != k {
            slot[last] = s;
        }
    };
    // The pen's position and, when it is a stroke end, that end's id.
    let (mut pen, mut pen_id) = match start {
        PenStart::FirstStroke | PenStart::Free => {
            take(0, &mut free, &mut slot);
            tour.push((0, false));
            (ends[0][1], Some(1u32))
        }
        PenStart::At(p) => (p, None),
    };
    while !free.is_empty() {
        let near = pen_id.and_then(|id| {
            neighbours[id as usize]
                .iter()
                .find(|&&e| !used_at(&free, &slot, e as usize / 2))
                .map(|&e| (e as usize / 2, e % 2 == 1))
        });
        let (k, reversed) = near.unwrap_or_else(|| {
            let mut best = (f64::INFINITY, 0, false);
            for &k in free.iter() {
                for reversed in [false, true] {
                    let d = squared_distance(pen, ends[k][usize::from(reversed)]);
                    if d < best.0 {
                        best = (d, k, reversed);
                    }
                }
            }
            (best.1, best.2)
        });
        take(k, &mut free, &mut slot);
        tour.push((k, reversed));
        pen = ends[k][usize::from(!reversed)];
        pen_id = Some((2 * k + usize::from(!reversed)) as u32);
    }
    tour
}

/// Whether stroke `k` is no longer free.
fn used_at(free: &[usize], slot: &[usize], k: usize) -> bool {
    free.get(slot[k]) != Some(&k)
}

/// Candidate neighbours a stroke end: moves are only tried towards these.
const NEIGHBOURS: usize = 16;

/// Up to this many strokes, 2-opt also tries every pair (a sweep is quadratic: about 0.1 s
/// at this size).
const EVERY_PAIR_UP_TO: usize = 2000;

/// Longest run of strokes Or-opt moves (long enough to move a row of small shapes).
const OR_OPT_RUN: isize = 12;

/// Smallest gain that counts as an improvement, m (below it, float noise).
const GAIN: f64 = 1e-12;

/// For every stroke end `2 k + side` (`side` 0 the start, 1 the end of stroke `k`), the
/// ends of other strokes nearest to it, nearest first, at most `count`: a uniform grid of
/// about two ends a cell, searched ring by ring.
fn neighbours(ends: &[[Point2; 2]], count: usize) -> Vec<Vec<u32>> {
    let points: Vec<Point2> = ends.iter().flat_map(|e| [e[0], e[1]]).collect();
    let m = points.len();
    let (mut x0, mut x1, mut y0, mut y1) =
        (f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY);
    for p in &points {
        x0 = x0.min(p[0]);
        x1 = x1.max(p[0]);
        y0 = y0.min(p[1]);
        y1 = y1.max(p[1]);
    }
    let side = ((x1 - x0).max(y1 - y0)).max(1e-12);
    let cells_per_side = ((m as f64 / 2.0).sqrt().ceil() as usize).clamp(1, 2048);
    let cell = side / cells_per_side as f64;
    let index = |v: f64, lo: f64| (((v - lo) / cell) as usize).min(cells_per_side - 1);
    let mut grid: Vec<Vec<u32>> = vec![Vec::new(); cells_per_side * cells_per_side];
    for (id, p) in points.iter().enumerate() {
        grid[index(p[1], y0) * cells_per_side + index(p[0], x0)].push(id as u32);
    }
    let mut out = Vec::with_capacity(m);
    let mut found: Vec<(f64, u32)> = Vec::new();
    for (id, p) in points.iter().enumerate() {
        let (cx, cy) = (index(p[0], x0) as isize, index(p[1], y0) as isize);
        found.clear();
        for ring in 0..=cells_per_side as isize {
            // Every point outside the rings searched so far is at least this far.
            let reach = (ring - 1).max(0) as f64 * cell;
            if found.len() >= count && found[count - 1].0 < reach * reach {
                break;
            }
            for gy in cy - ring..=cy + ring {
                for gx in cx - ring..=cx + ring {
                    let on_ring = (gy - cy).abs() == ring || (gx - cx).abs() == ring;
                    let inside = (0..cells_per_side as isize).contains(&gx)
                        && (0..cells_per_side as isize).contains(&gy);
                    if !on_ring || !inside {
                        continue;
                    }
                    for &other in &grid[gy as usize * cells_per_side + gx as usize] {
                        if other as usize / 2 != id / 2 {
                            found.push((squared_distance(*p, points[other as usize]), other));
                        }
                    }
                }
            }
            found.sort_by(|a, b| a.0.total_cmp(&b.0));
        }
        out.push(found.iter().take(count).map(|&(_, other)| other).collect());
    }
    out
}

/// An order being improved: `order[i]` is the stroke at position `i`, `at[i]` its entry and
/// exit points, `position[k]` where stroke `k` is.
struct Tour {
    order: Vec<(usize, bool)>,
    at: Vec<[Point2; 2]>,
    position: Vec<usize>,
    ends: Vec<[Point2; 2]>,
    origin: Option<Point2>,
    /// Positions before this one stay (1 for [`PenStart::FirstStroke`]).
    fixed: usize,
}

fn gap(a: Option<Point2>, b: Option<Point2>) -> f64 {
    match (a, b) {
        (Some(a), Some(b)) => distance(a, b),
        _ => 0.0,
    }
}

impl Tour {
    fn new(ends: &[[Point2; 2]], order: Vec<(usize, bool)>, start: PenStart) -> Tour {
        let at = order.iter().map(|&s| [entry(ends, s), exit(ends, s)]).collect();
        let mut position = vec![0; ends.len()];
        for (i, &(k, _)) in order.iter().enumerate() {
            position[k] = i;
        }
        Tour {
            order,
            at,
            position,
            ends: ends.to_vec(),
            origin: match start {
                PenStart::At(p) => Some(p),
                _ => None,
            },
            fixed: usize::from(start == PenStart::FirstStroke),
        }
    }

    fn len(&self) -> isize {
        self.order.len() as isize
    }

    /// The exit of position `t`; for `t = -1` the pen's start, if given.
    fn exit(&self, t: isize) -> Option<Point2> {
        if t < 0 {
            self.origin
        } else {
            Some(self.at[t as usize][1])
        }
    }

    /// The entry of position `t`; none past the end.
    fn entry(&self, t: isize) -> Option<Point2> {
        (t < self.len()).then(|| self.at[t as usize][0])
    }

    /// Position of stroke end `id` and whether it is that position's entry.
    fn locate(&self, id: u32) -> (isize, bool) {
        let (k, side) = (id as usize / 2, id as usize % 2);
        let p = self.position[k];
        (p as isize, side == usize::from(self.order[p].1))
    }

    fn refresh_positions(&mut self, from: usize, to: usize) {
        for i in from..=to {
            self.position[self.order[i].0] = i;
        }
    }

    fn flip(&mut self, from: usize, to: usize) {
        self.order[from..=to].reverse();
        self.at[from..=to].reverse();
        for i in from..=to {
            self.order[i].1 = !self.order[i].1;
            self.at[i].swap(0, 1);
        }
        self.refresh_positions(from, to);
    }

    /// Gain of reversing positions `x + 1 ..= y`.
    fn two_opt_gain(&self, x: isize, y: isize) -> f64 {
        if x + 1 < self.fixed as isize || x >= y {
            return f64::NEG_INFINITY;
        }
        let (bx, ax1, by, ay1) = (self.exit(x), self.entry(x + 1), self.exit(y), self.entry(y + 1));
        gap(bx, ax1) + gap(by, ay1) - gap(bx, by) - gap(ax1, ay1)
    }

    /// One sweep of 2-opt moves towards candidate neighbours; whether any helped.
    fn two_opt(&mut self, neighbours: &[Vec<u32>]) -> bool {
        let n = self.len();
        let mut any = false;
        for i in 0..n {
            // Exit side: the move joins this exit to another exit.
            let old = gap(self.exit(i), self.entry(i + 1));
            let id = self.end_id(i as usize, 1);
            for &e in &neighbours[id] {
                let b = self.exit(i).expect("a position's exit");
                if distance(b, self.point(e)) >= old {
                    break;
                }
                let (p, is_entry) = self.locate(e);
                if !is_entry {
                    let (x, y) = (i.min(p), i.max(p));
                    if self.two_opt_gain(x, y) > GAIN {
                        self.flip((x + 1) as usize, y as usize);
                        any = true;
                        break;
                    }
                }
            }
            // Entry side: the move joins this entry to another entry.
            let old = gap(self.exit(i - 1), self.entry(i));
            let id = self.end_id(i as usize, 0);
            for &e in &neighbours[id] {
                let a = self.entry(i).expect("a position's entry");
                if self.exit(i - 1).is_some() && distance(a, self.point(e)) >= old {
                    break;
                }
                let (p, is_entry) = self.locate(e);
                if is_entry {
                    let (x, y) = ((i.min(p)) - 1, i.max(p) - 1);
                    if self.two_opt_gain(x, y) > GAIN {
                        self.flip((x + 1) as usize, y as usize);
                        any = true;
                        break;
                    }
                }
            }
        }
        // Reversals of a prefix when the pen starts at a given point: from the origin to an
        // exit (the origin has no neighbour list; one sweep).
        if self.origin.is_some() && self.fixed == 0 {
            for y in 0..n {
                if self.two_opt_gain(-1, y) > GAIN {
                    self.flip(0, y as usize);
                    any = true;
                }
            }
        }
        any
    }

    /// One sweep of 2-opt over every pair of pen-up moves; whether any move helped.
    fn two_opt_every_pair(&mut self) -> bool {
        let n = self.len();
        let mut any = false;
        for x in self.fixed as isize - 1..n - 1 {
            let (bx, ax1) = (self.exit(x), self.entry(x + 1));
            let old_x = gap(bx, ax1);
            let (mut best, mut best_y) = (GAIN, None);
            for y in x + 1..n {
                let (by, ay1) = (self.at[y as usize][1], self.entry(y + 1));
                let gain = old_x + gap(Some(by), ay1) - gap(bx, Some(by)) - gap(ax1, ay1);
                if gain > best {
                    (best, best_y) = (gain, Some(y));
                }
            }
            if let Some(y) = best_y {
                self.flip((x + 1) as usize, y as usize);
                any = true;
            }
        }
        any
    }

    /// The stroke end id of position `i`'s entry (`which` 0) or exit (1).
    fn end_id(&self, i: usize, which: usize) -> usize {
        let (k, reversed) = self.order[i];
        2 * k + (which ^ usize::from(reversed))
    }

    fn point(&self, id: u32) -> Point2 {
        self.ends[id as usize / 2][id as usize % 2]
    }

    /// One sweep of Or-opt: runs of 1 to 3 strokes moved next to a candidate neighbour,
    /// either direction; whether any helped.
    fn or_opt(&mut self, neighbours: &[Vec<u32>]) -> bool {
        let n = self.len();
        let mut any = false;
        for length in 1..=OR_OPT_RUN {
            let mut i = self.fixed as isize;
            while i + length <= n {
                let j = i + length - 1;
                let (before, after) = (self.exit(i - 1), self.entry(j + 1));
                let (a, b) = (self.at[i as usize][0], self.at[j as usize][1]);
                let removed = gap(before, Some(a)) + gap(Some(b), after) - gap(before, after);
                let mut best: Option<(f64, isize, bool)> = None;
                if removed > GAIN {
                    for (id, from_entry) in [
                        (self.end_id(i as usize, 0), true),
                        (self.end_id(j as usize, 1), false),
                    ] {
                        for &e in &neighbours[id] {
                            let (p, is_entry) = self.locate(e);
                            if (i..=j).contains(&p) {
                                continue;
                            }
                            // Insert after position q; reversed when the run's entry meets an
                            // entry or its exit meets an exit.
                            let q = if is_entry { p - 1 } else { p };
                            let reversed = from_entry == is_entry;
                            if q + 1 < self.fixed as isize || (i - 1..=j).contains(&q) {
                                continue;
                            }
                            let (first, last) = if reversed { (b, a) } else { (a, b) };
                            let (left, right) = (self.exit(q), self.entry(q + 1));
                            let added = gap(left, Some(first)) + gap(Some(last), right) - gap(left, right);
                            let gain = removed - added;
                            if gain > GAIN && best.is_none_or(|(g, _, _)| gain > g) {
                                best = Some((gain, q, reversed));
                            }
                        }
                    }
                }
                if let Some((_, q, reversed)) = best {
                    self.move_run(i as usize, j as usize, q, reversed);
                    any = true;
                }
                i += 1;
            }
        }
        any
    }

    /// Moves positions `i..=j` to after position `q` (outside the run), reversed if asked.
    fn move_run(&mut self, i: usize, j: usize, q: isize, reversed: bool) {
        let length = j - i + 1;
        let (from, to, run_start) = if q > j as isize {
            let q = q as usize;
            self.order[i..=q].rotate_left(length);
            self.at[i..=q].rotate_left(length);
            (i, q, q + 1 - length)
        } else {
            let first = (q + 1) as usize;
            self.order[first..=j].rotate_right(length);
            self.at[first..=j].rotate_right(length);
            (first, j, first)
        };
        self.refresh_positions(from, to);
        if reversed {
            self.flip(run_start, run_start + length - 1);
        }
    }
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
            for start in [PenStart::FirstStroke, PenStart::Free, PenStart::At([0.5, 0.5])] {
                let tour = shortest(&ends, start);
                assert!(is_permutation(&tour, n));
                let found = pen_up_travel(&ends, &tour, start);
                let best = brute_force(&ends, start);
                let file: Vec<_> = (0..n).map(|k| (k, false)).collect();
                assert!(found <= pen_up_travel(&ends, &file, start) + 1e-12);
                let greedy_order = greedy(&ends, start, &neighbours(&ends, NEIGHBOURS));
                assert!(found <= pen_up_travel(&ends, &greedy_order, start) + 1e-12);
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
        assert!(optimal >= 60, "optimal in {optimal} of 90");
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

    /// 2-opt alone, run until it finds nothing (no Or-opt to find the same moves), leaves no
    /// reversal of a run of free positions that shortens the order, each reversal evaluated
    /// from scratch: the every-pair sweep for every start, and the candidate sweep (with
    /// 7 strokes every other end is a candidate) from the file's order.
    #[test]
    fn two_opt_alone_leaves_no_shortening_reversal() {
        let mut state = 0x9e37_79b9_7f4a_7c15u64;
        let mut next = || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        let n = 7;
        for _ in 0..40 {
            let ends: Vec<[Point2; 2]> = (0..n).map(|_| [[next(), next()], [next(), next()]]).collect();
            let neighbours = neighbours(&ends, NEIGHBOURS);
            for start in [PenStart::FirstStroke, PenStart::Free, PenStart::At([0.5, 0.5])] {
                for every_pair in [true, false] {
                    let file: Vec<_> = (0..n).map(|k| (k, false)).collect();
                    let mut tour = Tour::new(&ends, file, start);
                    for _ in 0..1000 {
                        let improved = if every_pair {
                            tour.two_opt_every_pair()
                        } else {
                            tour.two_opt(&neighbours)
                        };
                        if !improved {
                            break;
                        }
                    }
                    let order = tour.order.clone();
                    assert!(is_permutation(&order, n));
                    assert!(start != PenStart::FirstStroke || order[0] == (0, false));
                    let found = pen_up_travel(&ends, &order, start);
                    let fixed = usize::from(start == PenStart::FirstStroke);
                    for i in fixed..n {
                        for j in i..n {
                            let mut other = order.clone();
                            other[i..=j].reverse();
                            other[i..=j].iter_mut().for_each(|s| s.1 = !s.1);
                            let shorter = pen_up_travel(&ends, &other, start);
                            assert!(
                                shorter >= found - 1e-12,
                                "{start:?}, every pair {every_pair}: reversing {i}..={j} gives {shorter} < {found}"
                            );
                        }
                    }
                }
            }
        }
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
