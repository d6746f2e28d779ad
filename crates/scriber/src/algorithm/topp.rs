//! Time-optimal path parametrization by reachability analysis (TOPP-RA: Pham and Pham,
//! "A New Approach to Time-Optimal Path Parameterization based on Reachability Analysis",
//! IEEE T-RO 2018): the fastest way to traverse a fixed path `q(s)`, `s` from 0 to `S`, at
//! rest at both ends, under constraints linear in the path acceleration `u = s''` and the
//! squared path speed `x = s'^2`.
//!
//! Joint speed, joint acceleration and torque limits all take this form along a path:
//! `q' = q'(s) s'`, `q'' = q'(s) u + q''(s) x`, and inverse dynamics
//! `tau = M q'' + C(q, q') q' x + g` is `a(s) u + b(s) x + c(s)` (a contact force that
//! depends on the path's point and direction adds to `c`). A speed limit bounds `x`
//! directly (`a = 0`).
//!
//! On a grid `s_0 < ... < s_N` the path acceleration is constant on each interval, so
//! `x_{i+1} = x_i + 2 (s_{i+1} - s_i) u_i`, and the constraints hold at each grid point
//! for `(u_i, x_i)`. A backward pass finds, from the end at rest, each grid point's
//! *controllable set* `K_i` (the squared speeds from which the end can still be reached);
//! a forward pass from rest then takes, at each point, the largest path acceleration that
//! stays within the constraints and lands in the next controllable set. Each step is a
//! linear programme in two variables, solved here exactly: for a fixed `x`, every
//! constraint with `a != 0` bounds `u` from one side by a linear function of `x`, so the
//! feasible `x` are those where every lower bound lies below every upper bound, an interval
//! found from the pairs.

/// One constraint at a grid point: `lower <= a u + b x + c <= upper`, with `u = s''` and
/// `x = s'^2`. Either side may be infinite.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Linear {
    /// Coefficient of the path acceleration `u`.
    pub a: f64,
    /// Coefficient of the squared path speed `x`.
    pub b: f64,
    /// The constant part (gravity and contact, for a torque).
    pub c: f64,
    /// Lower limit (may be `-inf`).
    pub lower: f64,
    /// Upper limit (may be `inf`).
    pub upper: f64,
}

/// The time-optimal parametrization on the grid.
#[derive(Debug, Clone, PartialEq)]
pub struct Profile {
    /// `s'^2` at each grid point (0 at both ends).
    pub x: Vec<f64>,
    /// `s''` on each interval.
    pub u: Vec<f64>,
    /// The time at each grid point, s (0 at the start).
    pub time: Vec<f64>,
}

impl Profile {
    /// The time to traverse the whole path, s.
    pub fn duration(&self) -> f64 {
        self.time.last().copied().unwrap_or(0.0)
    }
}

/// Why no parametrization exists.
#[derive(Debug, Clone, PartialEq)]
pub enum ToppError {
    /// Fewer than two grid points, a grid that does not increase, or lists of the wrong length.
    BadGrid(String),
    /// No squared speed at grid point `index` satisfies its constraints and still lets the
    /// path end at rest (for example, gravity alone exceeds a torque limit there).
    Infeasible {
        /// The grid point.
        index: usize,
    },
}

impl std::fmt::Display for ToppError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ToppError::BadGrid(why) => write!(f, "no path grid to time: {why}"),
            ToppError::Infeasible { index } => write!(
                f,
                "no timing meets every limit at grid point {index}: the path cannot be traversed there even at rest"
            ),
        }
    }
}

/// Relative slack of the feasibility tests, for round-off in the constraints' arithmetic.
const SLACK: f64 = 1e-12;

/// A bound `p + q x` on `u`.
#[derive(Debug, Clone, Copy)]
struct Bound {
    p: f64,
    q: f64,
}

impl Bound {
    fn at(&self, x: f64) -> f64 {
        self.p + self.q * x
    }
}

/// The constraints of one grid point on `u` as functions of `x`, and their direct bounds on
/// `x`.
struct Sides {
    lower: Vec<Bound>,
    upper: Vec<Bound>,
    x_low: f64,
    x_high: f64,
}

impl Sides {
    fn new(rows: &[Linear], x_max: f64) -> Option<Sides> {
        let mut sides = Sides {
            lower: Vec::with_capacity(rows.len() + 1),
            upper: Vec::with_capacity(rows.len() + 1),
            x_low: 0.0,
            x_high: x_max,
        };
        for r in rows {
            if r.a == 0.0 {
                // lower - c <= b x <= upper - c.
                let (lo, hi) = (r.lower - r.c, r.upper - r.c);
                if r.b == 0.0 {
                    if lo > SLACK * lo.abs().max(1.0) || hi < -SLACK * hi.abs().max(1.0) {
                        return None;
                    }
                } else if r.b > 0.0 {
                    sides.x_low = sides.x_low.max(lo / r.b);
                    sides.x_high = sides.x_high.min(hi / r.b);
                } else {
                    sides.x_low = sides.x_low.max(hi / r.b);
                    sides.x_high = sides.x_high.min(lo / r.b);
                }
                continue;
            }
            // (bound - c - b x) / a; dividing by a negative a swaps the sides.
            let from = |bound: f64| Bound {
                p: (bound - r.c) / r.a,
                q: -r.b / r.a,
            };
            let (low, high) = if r.a > 0.0 {
                (r.lower, r.upper)
            } else {
                (r.upper, r.lower)
            };
            if low.is_finite() {
                sides.lower.push(from(low));
            }
            if high.is_finite() {
                sides.upper.push(from(high));
            }
        }
        Some(sides)
    }

    /// Adds `lo <= x + 2 delta u <= hi`: the step lands in the next controllable set.
    fn land_in(&mut self, delta: f64, lo: f64, hi: f64) {
        let k = 0.5 / delta;
        self.lower.push(Bound { p: lo * k, q: -k });
        self.upper.push(Bound { p: hi * k, q: -k });
    }

    /// The interval of `x` for which some `u` meets every constraint, or `None`.
    fn x_interval(&self) -> Option<(f64, f64)> {
        let (mut lo, mut hi) = (self.x_low, self.x_high);
        for l in &self.lower {
            for u in &self.upper {
                // l.p + l.q x <= u.p + u.q x
                // Exact (no slack): the sets stay within what the forward pass can meet.
                let (d, r) = (l.q - u.q, u.p - l.p);
                if d > 0.0 {
                    hi = hi.min(r / d);
                } else if d < 0.0 {
                    lo = lo.max(r / d);
                } else if r < -SLACK * (l.p.abs() + u.p.abs()).max(1.0) {
                    return None;
                }
            }
        }
        (lo <= hi * (1.0 + SLACK) + SLACK).then_some((lo.max(0.0), hi.max(lo.max(0.0))))
    }

    /// The largest `u` at `x`, within every constraint (`None` if none).
    fn largest_u(&self, x: f64) -> Option<f64> {
        let low = self
            .lower
            .iter()
            .map(|b| b.at(x))
            .fold(f64::NEG_INFINITY, f64::max);
        let high = self.upper.iter().map(|b| b.at(x)).fold(f64::INFINITY, f64::min);
        // The speed came from the controllable set through rounded arithmetic: allow its
        // round-off, carried into `u` by the landing bound's 1 / (2 delta).
        let tol = 1e-9 * (low.abs() + high.abs()).max(1.0);
        (low <= high + tol && high.is_finite()).then_some(high.max(low))
    }
}

/// The time-optimal parametrization of a path on `grid` (increasing `s`), at rest at both
/// ends: `constraints[i]` hold at grid point `i` (one list a grid point), and `x_max[i]`
/// bounds `s'^2` there (infinite for no bound).
///
/// # Errors
/// [`ToppError::BadGrid`] for a grid of fewer than two points, not increasing, or lists of
/// another length; [`ToppError::Infeasible`] naming the first grid point (from the end) at
/// which no speed meets the constraints.
pub fn time_optimal(grid: &[f64], constraints: &[Vec<Linear>], x_max: &[f64]) -> Result<Profile, ToppError> {
    let n = grid.len();
    if n < 2 {
        return Err(ToppError::BadGrid(format!(
            "{n} grid points, expected at least 2"
        )));
    }
    if constraints.len() != n || x_max.len() != n {
        return Err(ToppError::BadGrid(format!(
            "{} constraint lists and {} speed bounds for {n} grid points",
            constraints.len(),
            x_max.len()
        )));
    }
    if let Some(i) = (1..n).find(|&i| grid[i].partial_cmp(&grid[i - 1]) != Some(std::cmp::Ordering::Greater))
    {
        return Err(ToppError::BadGrid(format!(
            "the grid does not increase at point {i}"
        )));
    }
    let sides = |i: usize| Sides::new(&constraints[i], x_max[i]).ok_or(ToppError::Infeasible { index: i });

    // Backward: the controllable sets, from the end at rest.
    let mut controllable = vec![(0.0, 0.0); n];
    let last = sides(n - 1)?;
    if last.x_interval().is_none_or(|(lo, _)| lo > SLACK) {
        return Err(ToppError::Infeasible { index: n - 1 });
    }
    for i in (0..n - 1).rev() {
        let mut s = sides(i)?;
        let (lo, hi) = controllable[i + 1];
        s.land_in(grid[i + 1] - grid[i], lo, hi);
        controllable[i] = s.x_interval().ok_or(ToppError::Infeasible { index: i })?;
    }
    if controllable[0].0 > SLACK {
        return Err(ToppError::Infeasible { index: 0 });
    }

    // Forward: from rest, the largest acceleration that stays controllable.
    let mut x = vec![0.0; n];
    let mut u = vec![0.0; n - 1];
    for i in 0..n - 1 {
        let mut s = sides(i)?;
        let delta = grid[i + 1] - grid[i];
        let (lo, hi) = controllable[i + 1];
        s.land_in(delta, lo, hi);
        u[i] = s.largest_u(x[i]).ok_or(ToppError::Infeasible { index: i })?;
        x[i + 1] = (x[i] + 2.0 * delta * u[i]).clamp(lo, hi).max(0.0);
        // Keep the step consistent with the speed it lands on.
        u[i] = (x[i + 1] - x[i]) / (2.0 * delta);
    }
    x[n - 1] = 0.0;
    u[n - 2] = -x[n - 2] / (2.0 * (grid[n - 1] - grid[n - 2]));

    let mut time = vec![0.0; n];
    for i in 0..n - 1 {
        let speeds = x[i].sqrt() + x[i + 1].sqrt();
        time[i + 1] = time[i] + 2.0 * (grid[i + 1] - grid[i]) / speeds;
    }
    Ok(Profile { x, u, time })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn uniform(length: f64, n: usize) -> Vec<f64> {
        (0..=n).map(|i| length * i as f64 / n as f64).collect()
    }

    /// A straight path with a speed and an acceleration limit: the optimum is the trapezoid
    /// (speed up at the limit, cruise, slow down), `L / v + v / a`, exact when the ramps end
    /// on grid points.
    #[test]
    fn speed_and_acceleration_limits_give_the_trapezoid() {
        let (length, v, a) = (1.0, 0.5, 1.25);
        let grid = uniform(length, 1000);
        let rows = vec![
            vec![Linear {
                a: 1.0,
                b: 0.0,
                c: 0.0,
                lower: -a,
                upper: a,
            }];
            grid.len()
        ];
        let profile = time_optimal(&grid, &rows, &vec![v * v; grid.len()]).unwrap();
        let expected = length / v + v / a;
        assert!(
            (profile.duration() - expected).abs() < 1e-9,
            "{} vs {expected}",
            profile.duration()
        );
        assert!(profile.u.iter().all(|&u| u.abs() <= a * (1.0 + 1e-9)));
        assert!(profile.x.iter().all(|&x| x <= v * v * (1.0 + 1e-9)));
    }

    /// Only an acceleration limit: the bang-bang triangle, `2 sqrt(L / a)`, to the grid's
    /// first order (the switch at mid-path falls on a grid point).
    #[test]
    fn an_acceleration_limit_alone_gives_the_triangle() {
        let (length, a) = (0.8, 2.0);
        let grid = uniform(length, 2000);
        let rows = vec![
            vec![Linear {
                a: 1.0,
                b: 0.0,
                c: 0.0,
                lower: -a,
                upper: a,
            }];
            grid.len()
        ];
        let profile = time_optimal(&grid, &rows, &vec![f64::INFINITY; grid.len()]).unwrap();
        let expected = 2.0 * (length / a).sqrt();
        assert!(
            (profile.duration() - expected).abs() < 1e-9,
            "{} vs {expected}",
            profile.duration()
        );
    }

    /// A constraint no speed can meet (`-1 <= x + 5 <= 1` asks for `s'^2 <= -4`, as a torque
    /// limit below what gravity alone takes would) is reported at its grid point.
    #[test]
    fn an_impossible_constraint_is_named_by_its_grid_point() {
        let grid = uniform(1.0, 10);
        let mut rows = vec![Vec::new(); grid.len()];
        rows[4].push(Linear {
            a: 0.0,
            b: 1.0,
            c: 5.0,
            lower: -1.0,
            upper: 1.0,
        });
        let e = time_optimal(&grid, &rows, &vec![1.0; grid.len()]).unwrap_err();
        assert_eq!(e, ToppError::Infeasible { index: 4 });
        assert!(matches!(
            time_optimal(&grid[..1], &rows[..1], &[1.0]),
            Err(ToppError::BadGrid(_))
        ));
    }
}
