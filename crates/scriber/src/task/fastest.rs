//! The fastest timing of a drawing within the arm's limits (`timing.fastest = true`).
//!
//! 1. **The joint path.** The task runs once at its own timing, the *reference*; its
//!    samples give the joints `q` at known arc lengths `s` along the path. The path is cut
//!    into *pieces* where the pen must stop whatever the timing: at a corner, where it lifts
//!    and where it lands (a piece's segments meet tangentially, as
//!    [`Timing::Blended`](super::timing::Timing::Blended) passes them).
//! 2. **The constraints.** On each piece a grid of the reference's samples (neighbours at
//!    least [`MIN_GRID_STEP`] of the piece apart), with `q'(s)` and `q''(s)` from the
//!    three-point formulas the simulation uses for time. With `u = s''` and `x = s'^2`:
//!    - joint speed `|q'_j| sqrt(x) <= v_j`, a bound on `x`;
//!    - joint acceleration `|q'_j u + q''_j x| <= a_j`;
//!    - with full dynamics (a scenario asking for the fastest timing runs with it), the
//!      rated torque `|a_j u + b_j x + c_j| <= tau_j` where
//!      `a = M q'` and `b = M q'' + C(q, q') q'` (both from RNEA: `rnea(q, 0, q') - g` and
//!      `rnea(q, q', q'') - g`) and `c = g(q) - J^T F`, the wall's wrench `F` (the press and
//!      its friction against the direction of travel) while the pen is down; quasi-static,
//!      `c` alone (a torque that depends on the speed is not in that model);
//!    - optional pen caps: speed `sqrt(x) <= v_pen`; acceleration, the tangential `|u|` and
//!      the centripetal `kappa x` each within `a_pen`;
//!
//!    every limit times the safety factor.
//! 3. **The profile.** TOPP-RA ([`crate::algorithm::topp`]) gives the time-optimal `x` at
//!    the grid points from rest to rest on each piece, with constant `u` between them: a
//!    tabulated law a segment ([`SegmentTiming::tabulated`]).
//! 4. **The check.** The timing runs like any other, each segment sampled at least as
//!    finely as in the reference (as many samples, or the scenario's rate if that gives
//!    more), so the rate solve's step error stays what it was. The run's samples fall
//!    between grid points and its derivatives are the simulation's: where the path
//!    acceleration switches, and at a stop between steps of unequal length, a sample's
//!    three-point acceleration can exceed what the grid held (by up to `2a / (a + b) - 1`
//!    for steps `a` and `b` around the stop). Where a sample exceeds a limit, the limit is
//!    tightened at the grid points around it by the excess (for a torque, the part beside
//!    gravity and contact) and the profile solved again, at most [`MAX_PASSES`] times. The
//!    result is the last pass, which the run's verdict then judges as any other.
//!
//! The joint path is the reference's, put back on the ideal path by Newton steps at each
//! grid point (the reference's pen lags its ideal point by the rate solve's step error). An
//! arm with more than six joints moves in its null space with time, so a faster run's joint
//! path differs from the reference's; the checks then carry more of the work.

use crate::algorithm::{self, topp};
use crate::error::{Error, Result};
use crate::limits::show;
use crate::math::Wrench;
use crate::model::{Data, Model};
use crate::task::ik::{settle_onto, SolveScratch};
use crate::task::simulate::stencil::three_point_weights;
use crate::task::simulate::{simulate, Dynamics, Task};
use crate::task::timing::{passes_through, Schedule, SegmentTiming};
use std::collections::BTreeMap;
use std::ops::ControlFlow;

/// The smallest grid step as a share of its piece: at most about this many intervals a
/// piece (`1 / MIN_GRID_STEP`), whatever the reference's sample rate.
pub const MIN_GRID_STEP: f64 = 1.0 / 4000.0;

/// How many times the profile is solved at most (the first pass and the corrections).
pub const MAX_PASSES: usize = 10;

/// What the tightening of a limit aims below it, as a share: the excess is taken back and
/// this much more, so a pass lands within the limit and not an ulp over it.
const TIGHTEN_MARGIN: f64 = 1e-3;

/// Newton steps that put a grid point's joints onto its ideal point (quadratic
/// convergence from the reference's tenths of a millimetre: two reach round-off).
const NEWTON_STEPS: usize = 4;

/// A utilisation this close to 1 counts as binding (within 1%).
pub const BINDING: f64 = 0.99;

/// How the fastest timing is asked for (`[timing]` `fastest`, `safety`, `max_pen_speed`,
/// `max_pen_acceleration`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FastestSettings {
    /// Every limit is multiplied by this (0 < safety <= 1; say 0.9 for hardware).
    pub safety: f64,
    /// A cap on the pen's speed along the path, m/s.
    pub max_pen_speed: Option<f64>,
    /// A cap on the pen's acceleration, m/s^2, tangential and centripetal each.
    pub max_pen_acceleration: Option<f64>,
    /// The run's sample rate, Hz; `None`: each segment keeps the reference's step count.
    pub rate: Option<f64>,
}

impl Default for FastestSettings {
    fn default() -> Self {
        FastestSettings {
            safety: 1.0,
            max_pen_speed: None,
            max_pen_acceleration: None,
            rate: None,
        }
    }
}

/// A limit of the fastest timing.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Limit {
    /// A joint's speed limit (0-based joint).
    Speed(usize),
    /// A joint's acceleration limit.
    Acceleration(usize),
    /// A joint's rated torque.
    Torque(usize),
    /// The pen speed cap.
    PenSpeed,
    /// The pen acceleration cap.
    PenAcceleration,
}

impl Limit {
    /// The kind as `summary.json` spells it: `speed`, `acceleration`, `torque`,
    /// `pen-speed`, `pen-acceleration`.
    pub fn kind(&self) -> &'static str {
        match self {
            Limit::Speed(_) => "speed",
            Limit::Acceleration(_) => "acceleration",
            Limit::Torque(_) => "torque",
            Limit::PenSpeed => "pen-speed",
            Limit::PenAcceleration => "pen-acceleration",
        }
    }

    /// The 0-based joint, for a joint's limit.
    pub fn joint(&self) -> Option<usize> {
        match *self {
            Limit::Speed(j) | Limit::Acceleration(j) | Limit::Torque(j) => Some(j),
            Limit::PenSpeed | Limit::PenAcceleration => None,
        }
    }

    /// For people: "joint 2 torque", "pen speed".
    pub fn describe(&self) -> String {
        match self.joint() {
            Some(j) => format!("joint {} {}", j + 1, self.kind()),
            None => self.kind().replace('-', " "),
        }
    }
}

/// One grid point of the profile.
#[derive(Debug, Clone, PartialEq)]
pub struct ProfilePoint {
    /// Time, s.
    pub time: f64,
    /// The pen's speed along the path, m/s.
    pub speed: f64,
    /// The limit used most here, when within [`BINDING`] of it; `None` where none is.
    pub binding: Option<Limit>,
    /// The joint torques the profile was solved for here, `a u + b x + c` (N m; NaN for a
    /// joint with no rating, whose torque is not a constraint).
    pub torque: Vec<f64>,
}

/// The fastest timing and how it was found.
#[derive(Debug, Clone)]
pub struct Fastest {
    /// The timing.
    pub schedule: Schedule,
    /// The duration at the scenario's own timing, s.
    pub reference_duration: f64,
    /// The safety factor the limits were scaled by.
    pub safety: f64,
    /// How many times the profile was solved.
    pub passes: usize,
    /// Whether the last pass kept every limit at every sample (times `safety`); when not,
    /// after [`MAX_PASSES`], the run's verdict says where.
    pub within: bool,
    /// How many (grid point, limit) pairs the checks tightened beyond `safety`.
    pub tightened: usize,
    /// The smallest factor of those (1 when none).
    pub tightest: f64,
    /// The profile at the grid points of the last pass, in time order.
    pub profile: Vec<ProfilePoint>,
    /// How long each limit binds (the interval from each grid point to the next counts to
    /// the point's binding limit), s, longest first.
    pub binding_time: Vec<(Limit, f64)>,
    /// How long no limit binds, s (speeding up or slowing down between limits).
    pub unbound_time: f64,
    knots: Vec<Option<(Vec<f64>, Vec<f64>)>>,
}

impl Fastest {
    /// The duration, s.
    pub fn duration(&self) -> f64 {
        self.schedule.duration()
    }

    /// The same profile with every speed times `factor` (the path's time divided by it),
    /// sampled alike: a uniformly faster (`factor > 1`) or slower copy.
    ///
    /// # Errors
    /// As [`SegmentTiming::tabulated`], for a factor that is not positive and finite.
    pub fn scaled(&self, factor: f64) -> Result<Schedule> {
        // Segments of no length keep their law, which the schedule carries.
        build_schedule(&self.schedule, &self.knots, factor, |k, _| {
            self.schedule.segments[k].steps
        })
    }
}

/// One piece's time-optimal problem as the first pass poses it (before any check tightens
/// a limit): what an independent TOPP-RA code needs to solve the same problem.
#[derive(Debug, Clone, PartialEq)]
pub struct PieceProblem {
    /// Arc length from the piece's start at each grid point, m.
    pub grid: Vec<f64>,
    /// The joints at each grid point, and their first and second derivatives in the arc
    /// length (the three-point formulas).
    pub q: Vec<Vec<f64>>,
    /// `q'(s)`.
    pub dq: Vec<Vec<f64>>,
    /// `q''(s)`.
    pub ddq: Vec<Vec<f64>>,
    /// The torque rows at each grid point (joints with a rating), `a u + b x + c` within
    /// their limits, safety included.
    pub torque: Vec<Vec<topp::Linear>>,
    /// The squared speed each grid point allows (joint speed limits and pen caps).
    pub x_max: Vec<f64>,
    /// The profile the first pass found.
    pub profile: topp::Profile,
}

/// The first pass's problems and profiles, piece by piece (see [`PieceProblem`]); pieces of
/// no length are left out.
///
/// # Errors
/// As [`fastest`].
pub fn first_pass(task: &Task, settings: &FastestSettings) -> Result<Vec<PieceProblem>> {
    let fail = |problem: String| Error::InvalidScenario {
        field: "timing.fastest".into(),
        problem,
    };
    check_something_limits(task, settings).map_err(fail)?;
    let mut pieces = reference_pieces(task)?;
    let n = task.model.dof();
    let mut out = Vec::new();
    for piece in pieces.iter_mut().filter(|p| p.length > 0.0) {
        let profile = solve_piece(piece, task, settings).map_err(fail)?;
        let (dq, ddq) = path_derivatives(&piece.grid, n).into_iter().unzip();
        out.push(PieceProblem {
            grid: piece.grid.iter().map(|p| p.s).collect(),
            q: piece.grid.iter().map(|p| p.q.clone()).collect(),
            dq,
            ddq,
            torque: piece
                .grid
                .iter()
                .map(|p| {
                    p.rows
                        .iter()
                        .filter(|r| matches!(r.limit, Limit::Torque(_)))
                        .map(Row::linear)
                        .collect()
                })
                .collect(),
            x_max: piece
                .grid
                .iter()
                .map(|p| p.caps.iter().map(|c| c.1).fold(f64::INFINITY, f64::min))
                .collect(),
            profile,
        });
    }
    Ok(out)
}

/// One constraint row of a grid point: `lower <= a u + b x + c <= upper`, the limit
/// being `bound` (`-bound <= .. <= bound` unless tightened).
#[derive(Debug, Clone, Copy)]
struct Row {
    limit: Limit,
    a: f64,
    b: f64,
    c: f64,
    bound: f64,
    lower: f64,
    upper: f64,
}

impl Row {
    /// The row as the solver takes it.
    fn linear(&self) -> topp::Linear {
        topp::Linear {
            a: self.a,
            b: self.b,
            c: self.c,
            lower: self.lower,
            upper: self.upper,
        }
    }

    /// The row of `|a u + b x + c| <= bound` with the part that depends on the motion,
    /// `a u + b x`, kept within `factor` of its room beside `c`.
    fn new(limit: Limit, a: f64, b: f64, c: f64, bound: f64, factor: f64) -> Row {
        Row {
            limit,
            a,
            b,
            c,
            bound,
            lower: c + factor * (-bound - c),
            upper: c + factor * (bound - c),
        }
    }
}

/// A grid point: its place in the reference run and its constraints.
#[derive(Debug, Clone)]
struct GridPoint {
    /// Arc length from the piece's start, m.
    s: f64,
    /// The segment and the arc length from its start: the segment the point ends (its
    /// end), or lies in.
    segment: usize,
    local_s: f64,
    /// Reference time, s (for messages).
    time: f64,
    q: Vec<f64>,
    rows: Vec<Row>,
    /// Bounds on `x`: the limit, and the largest `x` it allows.
    caps: Vec<(Limit, f64)>,
}

/// A run of segments the pen passes through without stopping.
struct Piece {
    /// Its length, m (0: a segment of no length, which keeps the reference's law).
    length: f64,
    grid: Vec<GridPoint>,
    /// Limits tightened at grid points by the checks, with the factor (below 1).
    tighten: BTreeMap<(usize, Limit), f64>,
}

/// The fastest timing of `task` along its joint path (see the module docs).
///
/// # Errors
/// [`Error::InvalidScenario`] (field `timing.fastest`) when nothing limits the speed (no
/// joint speed, acceleration or torque limit that depends on it, and no pen cap), or when
/// no timing keeps the limits somewhere even at rest (naming the time in the reference run
/// and the limit); the simulation's errors.
pub fn fastest(task: &Task, settings: &FastestSettings) -> Result<Fastest> {
    let fail = |problem: String| Error::InvalidScenario {
        field: "timing.fastest".into(),
        problem,
    };
    if !(settings.safety > 0.0 && settings.safety <= 1.0) {
        return Err(fail(format!(
            "the safety factor must be > 0 and at most 1, got {}",
            show(settings.safety)
        )));
    }
    check_something_limits(task, settings).map_err(fail)?;
    let reference = &task.schedule;
    let mut pieces = reference_pieces(task)?;
    // Each segment keeps at least the reference's samples: as many a metre, so the rate
    // solve's step error stays what it was (the speed-up shortens the steps alike).
    let steps_of = |k: usize, duration: f64| {
        let own = reference.segments[k].steps;
        settings
            .rate
            .map_or(own, |rate| own.max((duration * rate).ceil() as usize))
    };
    let mut passes = 0;
    loop {
        passes += 1;
        let mut knots: Vec<Option<(Vec<f64>, Vec<f64>)>> = vec![None; reference.segments.len()];
        let mut profiles = Vec::with_capacity(pieces.len());
        for piece in pieces.iter_mut().filter(|p| p.length > 0.0) {
            let profile = solve_piece(piece, task, settings).map_err(fail)?;
            piece_knots(piece, &profile, &mut knots);
            profiles.push(profile);
        }
        let schedule = build_schedule(reference, &knots, 1.0, steps_of)?;
        let mut run = task.clone();
        run.schedule = schedule;
        let solved: Vec<usize> = (0..pieces.len()).filter(|&p| pieces[p].length > 0.0).collect();
        let clock = GridClock::new(&solved, &pieces, &profiles, &run.schedule);
        let mut over: BTreeMap<(usize, usize, Limit), f64> = BTreeMap::new();
        simulate(&run, |sample| {
            for (limit, share) in sample_excess(&task.model, sample, settings.safety) {
                for (piece, index) in clock.locate(sample.time) {
                    let worst = over.entry((piece, index, limit)).or_insert(1.0);
                    *worst = worst.max(share);
                }
            }
            ControlFlow::Continue(())
        })?;
        if over.is_empty() || passes == MAX_PASSES {
            let solved_pieces = solved.iter().map(|&p| &pieces[p]);
            let (profile, binding_time, unbound_time) =
                binding_profile(solved_pieces, &profiles, &run.schedule);
            let tightened = pieces.iter().map(|p| p.tighten.len()).sum();
            let tightest = pieces
                .iter()
                .flat_map(|p| p.tighten.values().copied())
                .fold(1.0, f64::min);
            return Ok(Fastest {
                schedule: run.schedule,
                reference_duration: reference.duration(),
                safety: settings.safety,
                passes,
                within: over.is_empty(),
                tightened,
                tightest,
                profile,
                binding_time,
                unbound_time,
                knots,
            });
        }
        // A sample over a limit lies between two grid points: the limit is tightened there
        // and at their neighbours by the excess.
        for ((piece, index, limit), share) in over {
            let piece = &mut pieces[piece];
            let last = piece.grid.len() - 1;
            for i in index.saturating_sub(1)..=(index + 2).min(last) {
                *piece.tighten.entry((i, limit)).or_insert(1.0) /= share * (1.0 + TIGHTEN_MARGIN);
            }
        }
    }
}

/// Where a time falls in the profile: the piece and the grid interval.
struct GridClock {
    /// (time of the grid point, piece, index), in time order.
    points: Vec<(f64, usize, usize)>,
}

impl GridClock {
    fn new(solved: &[usize], pieces: &[Piece], profiles: &[topp::Profile], schedule: &Schedule) -> GridClock {
        let mut points = Vec::new();
        for (&p, profile) in solved.iter().zip(profiles) {
            let start = schedule.segments[pieces[p].grid[0].segment].start_time;
            points.extend(profile.time.iter().enumerate().map(|(i, t)| (start + t, p, i)));
        }
        GridClock { points }
    }

    /// The piece and grid point that start the interval holding `time`, and the grid point
    /// before (at a piece's end, the one that arrives there: a sample at a stop sees both
    /// sides).
    fn locate(&self, time: f64) -> impl Iterator<Item = (usize, usize)> + '_ {
        let k = self.points.partition_point(|&(t, _, _)| t <= time).max(1) - 1;
        let end = (k + 1).min(self.points.len());
        self.points[k.saturating_sub(1).min(end)..end]
            .iter()
            .map(|&(_, p, i)| (p, i))
    }
}

/// The limits a sample exceeds (over `safety` times the limit), each with the share by which
/// the part of its value that the timing sets must shrink to keep it: the whole of a speed
/// or acceleration, and of a torque the part beyond gravity and contact (`tau - c`, which
/// must fit between `c` and the limit). A torque whose static part alone is over the limit
/// is not the timing's to fix, and left out.
fn sample_excess(model: &Model, sample: &crate::task::simulate::Sample, safety: f64) -> Vec<(Limit, f64)> {
    let mut over = Vec::new();
    for (j, joint) in model.joints().iter().enumerate() {
        for (limit, bound, value, fixed) in [
            (Limit::Speed(j), joint.max_velocity, sample.qd[j], 0.0),
            (Limit::Acceleration(j), joint.max_acceleration, sample.qdd[j], 0.0),
            (
                Limit::Torque(j),
                joint.max_torque,
                sample.tau[j],
                sample.tau_gravity[j] + sample.tau_contact[j],
            ),
        ] {
            if let Some(bound) = bound {
                let bound = safety * bound;
                if value.abs() > bound {
                    let room = bound.copysign(value) - fixed;
                    let share = (value - fixed) / room;
                    if room * value.signum() > 0.0 && share.is_finite() {
                        over.push((limit, share));
                    }
                }
            }
        }
    }
    over
}

/// Why no timing could be fastest: nothing bounds the speed.
fn check_something_limits(task: &Task, settings: &FastestSettings) -> std::result::Result<(), String> {
    let joints = task.model.joints();
    let joint_limit = joints
        .iter()
        .any(|j| j.max_velocity.is_some() || j.max_acceleration.is_some());
    let torque = task.dynamics == Dynamics::Full && joints.iter().any(|j| j.max_torque.is_some());
    if joint_limit || torque || settings.max_pen_speed.is_some() {
        return Ok(());
    }
    Err(format!(
        "nothing limits the speed: the robot has no joint speed or acceleration limits{}, and no \
         timing.max_pen_speed is given; give one, or [limits] max_acceleration",
        if task.dynamics == Dynamics::Full {
            " and no rated torques"
        } else {
            " (and torques depend on the speed only with dynamics = \"full\")"
        }
    ))
}

/// The reference run's samples at the grid points of each piece, with their constraints'
/// geometry (rows filled by [`solve_piece`]).
fn reference_pieces(task: &Task) -> Result<Vec<Piece>> {
    let schedule = &task.schedule;
    let segments = &task.path.segments;
    // Pieces: runs of segments passed through.
    let mut bounds = vec![0];
    for k in 1..segments.len() {
        let empty = segments[k - 1].length() == 0.0 || segments[k].length() == 0.0;
        if empty || !passes_through(&segments[k - 1], &segments[k]) {
            bounds.push(k);
        }
    }
    bounds.push(segments.len());
    let mut offset = vec![0.0; segments.len()];
    let mut piece_of = vec![0; segments.len()];
    let mut piece_length = vec![0.0; bounds.len() - 1];
    for (p, w) in bounds.windows(2).enumerate() {
        let mut s = 0.0;
        for k in w[0]..w[1] {
            offset[k] = s;
            piece_of[k] = p;
            s += segments[k].length();
        }
        piece_length[p] = s;
    }
    // Which samples are grid points: every segment's end, and inside segments those at
    // least MIN_GRID_STEP of the piece from the last one kept and half that from the end.
    struct Kept {
        index: usize,
        segment: usize,
        local_s: f64,
        time: f64,
    }
    let mut kept: Vec<Kept> = vec![Kept {
        index: 0,
        segment: 0,
        local_s: 0.0,
        time: 0.0,
    }];
    let mut last_s = 0.0;
    for (index, (k, local)) in schedule.sample_points().enumerate() {
        let seg = &schedule.segments[k];
        let length = segments[k].length();
        let at_end = local >= seg.duration;
        let local_s = if at_end { length } else { seg.progress(local).0 };
        let s = offset[k] + local_s;
        let step = MIN_GRID_STEP * piece_length[piece_of[k]];
        if at_end || (s - last_s >= step && length - local_s >= 0.5 * step) {
            kept.push(Kept {
                index: index + 1,
                segment: k,
                local_s,
                time: seg.start_time + local,
            });
            // A piece's arc length counts from its own start.
            let piece_ends = piece_of.get(k + 1).is_some_and(|&p| p != piece_of[k]);
            last_s = if at_end && piece_ends { 0.0 } else { s };
        }
    }
    // The joints at the kept samples.
    let n = task.model.dof();
    let mut q_at = vec![0.0; kept.len() * n];
    let mut next = 0;
    // `simulate` hands every sample; only the grid's are kept.
    simulate(task, |sample| {
        if next < kept.len() && kept[next].index == sample.index {
            q_at[next * n..(next + 1) * n].copy_from_slice(sample.q);
            next += 1;
        }
        ControlFlow::Continue(())
    })?;
    if next != kept.len() {
        return Err(Error::NoSolution(format!(
            "the fastest timing's reference run stopped after {next} of its {} grid samples",
            kept.len()
        )));
    }
    // The reference run's pen lags its ideal point by the rate solve's step error (tenths
    // of a millimetre in a speed ramp, which near a stop is much of the distance between
    // grid points): Newton steps put each point's joints onto its ideal point, with the
    // start orientation, so q(s) is the path's and not the reference timing's.
    let mut data = Data::new(&task.model);
    let mut scratch = SolveScratch::new(n);
    let target_rotation = algorithm::forward_kinematics(&task.model, &mut data, &task.start).rotation;
    for (i, point) in kept.iter().enumerate() {
        let at = segments[point.segment].at(point.local_s);
        let target = task.wall.to_base(at.position) + task.wall.normal * at.height;
        let q = &mut q_at[i * n..(i + 1) * n];
        // From the reference's tenths of a millimetre Newton converges to round-off in two
        // or three steps; a point it cannot settle keeps the steps it took (the checks
        // judge the run either way).
        settle_onto(
            &task.model,
            &task.solve,
            q,
            &target,
            &target_rotation,
            NEWTON_STEPS,
            1e-13,
            &mut data,
            &mut scratch,
        );
    }
    // Each piece: its first point is the end of the segment before it (or the start).
    let mut pieces = Vec::with_capacity(bounds.len() - 1);
    let mut cursor = 0;
    for w in bounds.windows(2) {
        let (first, end) = (w[0], w[1]);
        let mut grid = Vec::new();
        let point = |i: usize, segment: usize, local_s: f64| GridPoint {
            s: offset[segment] + local_s,
            segment,
            local_s,
            time: kept[i].time,
            q: q_at[i * n..(i + 1) * n].to_vec(),
            rows: Vec::new(),
            caps: Vec::new(),
        };
        // The piece starts where the previous segment ended: that kept point, at s = 0.
        grid.push(point(cursor, first, 0.0));
        cursor += 1;
        while cursor < kept.len() && kept[cursor].segment < end {
            grid.push(point(cursor, kept[cursor].segment, kept[cursor].local_s));
            cursor += 1;
        }
        cursor -= 1; // the piece's last point starts the next
        let length = piece_length[pieces.len()];
        if length > 0.0 && grid.len() == 2 {
            // A segment of one step: TOPP needs a point between its ends (the joints
            // halfway, to first order).
            let (a, b) = (&grid[0], &grid[1]);
            let half = 0.5 * (b.s - a.s);
            let middle = GridPoint {
                s: a.s + half,
                segment: b.segment,
                local_s: b.local_s - half,
                time: 0.5 * (a.time + b.time),
                q: a.q.iter().zip(&b.q).map(|(x, y)| 0.5 * (x + y)).collect(),
                rows: Vec::new(),
                caps: Vec::new(),
            };
            grid.insert(1, middle);
        }
        pieces.push(Piece {
            length,
            grid,
            tighten: BTreeMap::new(),
        });
    }
    Ok(pieces)
}

/// The derivatives `q'(s)` and `q''(s)` at each grid point of a piece (three-point
/// formulas; one-sided at the ends; a piece of two points gets their quotient).
fn path_derivatives(grid: &[GridPoint], n: usize) -> Vec<(Vec<f64>, Vec<f64>)> {
    let m = grid.len();
    (0..m)
        .map(|i| {
            if m == 2 {
                let ds = grid[1].s - grid[0].s;
                let first = (0..n).map(|j| (grid[1].q[j] - grid[0].q[j]) / ds).collect();
                return (first, vec![0.0; n]);
            }
            let (lo, at) = match i {
                0 => (0, 0),
                i if i == m - 1 => (m - 3, 2),
                i => (i - 1, 1),
            };
            let offsets = [0, 1, 2].map(|d| grid[lo + d].s - grid[i].s);
            let (w1, w2) = three_point_weights(offsets, at);
            let first = (0..n)
                .map(|j| (0..3).map(|d| w1[d] * grid[lo + d].q[j]).sum())
                .collect();
            let second = (0..n)
                .map(|j| (0..3).map(|d| w2[d] * grid[lo + d].q[j]).sum())
                .collect();
            (first, second)
        })
        .collect()
}

/// Fills a piece's constraints and solves it: `x` at the grid points and `u` between.
fn solve_piece(
    piece: &mut Piece,
    task: &Task,
    settings: &FastestSettings,
) -> std::result::Result<topp::Profile, String> {
    let model: &Model = &task.model;
    let n = model.dof();
    let mut data = Data::new(model);
    let derivatives = path_derivatives(&piece.grid, n);
    let last = piece.grid.len() - 1;
    let zero = vec![0.0; n];
    let tighten = &piece.tighten;
    for (i, point) in piece.grid.iter_mut().enumerate() {
        let factor = |limit: Limit| tighten.get(&(i, limit)).copied().unwrap_or(1.0);
        let scale = |limit: Limit| settings.safety * factor(limit);
        let (dq, ddq) = &derivatives[i];
        let segment = &task.path.segments[point.segment];
        let geometry = segment.at(point.local_s);
        // The wrench while the pen is down: the point ends a drawn segment (the piece's
        // first point ends the segment before), friction only where the pen moves.
        let ends_drawn = if i == 0 {
            point.segment == 0 || task.path.segments[point.segment - 1].pen_down()
        } else {
            segment.pen_down()
        };
        let wrench: Wrench = if ends_drawn {
            if i == 0 || i == last {
                task.contact_wrench(&crate::math::Vec3::zeros())
            } else {
                task.contact_wrench(&task.wall.direction_to_base(geometry.tangent))
            }
        } else {
            [0.0; 6]
        };
        point.rows.clear();
        point.caps.clear();
        let gravity = algorithm::rnea(model, &mut data, &point.q, &zero, &zero, &[0.0; 6]).clone();
        let c = algorithm::rnea(model, &mut data, &point.q, &zero, &zero, &wrench).clone();
        let (a, b) = if task.dynamics == Dynamics::Full {
            let a = algorithm::rnea(model, &mut data, &point.q, &zero, dq, &[0.0; 6]).clone() - &gravity;
            let b = algorithm::rnea(model, &mut data, &point.q, dq, ddq, &[0.0; 6]).clone() - &gravity;
            (a, b)
        } else {
            (crate::math::VecN::zeros(n), crate::math::VecN::zeros(n))
        };
        for (j, joint) in model.joints().iter().enumerate() {
            if let Some(v) = joint.max_velocity {
                let limit = Limit::Speed(j);
                if dq[j] != 0.0 {
                    point.caps.push((limit, (scale(limit) * v / dq[j]).powi(2)));
                }
            }
            if let Some(acc) = joint.max_acceleration {
                let limit = Limit::Acceleration(j);
                let bound = settings.safety * acc;
                point
                    .rows
                    .push(Row::new(limit, dq[j], ddq[j], 0.0, bound, factor(limit)));
            }
            if let Some(tau) = joint.max_torque {
                let limit = Limit::Torque(j);
                let bound = settings.safety * tau;
                point
                    .rows
                    .push(Row::new(limit, a[j], b[j], c[j], bound, factor(limit)));
            }
        }
        if let Some(v) = settings.max_pen_speed {
            point
                .caps
                .push((Limit::PenSpeed, (scale(Limit::PenSpeed) * v).powi(2)));
        }
        if let Some(acc) = settings.max_pen_acceleration {
            let limit = Limit::PenAcceleration;
            let bound = scale(limit) * acc;
            point.rows.push(Row::new(limit, 1.0, 0.0, 0.0, bound, 1.0));
            let kappa = geometry.curvature[0].hypot(geometry.curvature[1]);
            if kappa > 0.0 {
                point.caps.push((limit, bound / kappa));
            }
        }
    }
    let grid: Vec<f64> = piece.grid.iter().map(|p| p.s).collect();
    let constraints: Vec<Vec<topp::Linear>> = piece
        .grid
        .iter()
        .map(|p| p.rows.iter().map(Row::linear).collect())
        .collect();
    let x_max: Vec<f64> = piece
        .grid
        .iter()
        .map(|p| p.caps.iter().map(|c| c.1).fold(f64::INFINITY, f64::min))
        .collect();
    let profile = topp::time_optimal(&grid, &constraints, &x_max).map_err(|e| match e {
        topp::ToppError::Infeasible { index } => {
            // The first point where a limit is over even at rest says more than where the
            // backward pass gave up.
            let at_rest = piece.grid.iter().find_map(|p| {
                p.rows
                    .iter()
                    .find(|r| !(r.lower <= r.c && r.c <= r.upper))
                    .map(|r| (p, *r))
            });
            match at_rest {
                Some((point, r)) => {
                    let unit = r.limit.joint().map_or("", |j| model.joints()[j].kind.effort_unit());
                    let scaled = if settings.safety < 1.0 {
                        format!(" (the limit times timing.safety = {})", settings.safety)
                    } else {
                        String::new()
                    };
                    format!(
                        "no timing keeps every limit: {} is {:.2} {unit} at rest, from gravity and the wall's push, at \
                         t = {:.3} s of the scenario's own timing (segment {}), beyond {:.2} {unit}{scaled}",
                        r.limit.describe(),
                        r.c,
                        point.time,
                        point.segment + 1,
                        r.bound
                    )
                }
                None => {
                    let point = &piece.grid[index];
                    format!(
                        "no timing keeps every limit at t = {:.3} s of the scenario's own timing (segment {}): the limits there leave no speed from which the path can still stop in time",
                        point.time,
                        point.segment + 1
                    )
                }
            }
        }
        other => other.to_string(),
    })?;
    if let Some(i) = profile.x.iter().position(|x| !x.is_finite()) {
        return Err(format!(
            "nothing limits the speed at t = {:.3} s of the scenario's own timing (segment {}): no joint moves \
             there that has a speed limit; give timing.max_pen_speed",
            piece.grid[i].time,
            piece.grid[i].segment + 1
        ));
    }
    Ok(profile)
}

/// The piece's profile as knots of its segments' laws (arc length from the segment's
/// start, speed).
fn piece_knots(piece: &Piece, profile: &topp::Profile, knots: &mut [Option<(Vec<f64>, Vec<f64>)>]) {
    for (i, point) in piece.grid.iter().enumerate() {
        let v = profile.x[i].max(0.0).sqrt();
        if i > 0 && point.local_s > 0.0 {
            let entry = knots[point.segment].get_or_insert_with(|| {
                // The segment starts at the previous grid point (the end of the one before).
                let v0 = profile.x[i - 1].max(0.0).sqrt();
                (vec![0.0], vec![v0])
            });
            entry.0.push(point.local_s);
            entry.1.push(v);
        }
    }
}

/// The schedule of the knots, each speed times `factor`, segment `k` of duration `d` in
/// `steps(k, d)` steps; segments with no knots (of no length) keep their law in `reference`.
fn build_schedule(
    reference: &Schedule,
    knots: &[Option<(Vec<f64>, Vec<f64>)>],
    factor: f64,
    steps: impl Fn(usize, f64) -> usize,
) -> Result<Schedule> {
    let mut segments = Vec::with_capacity(knots.len());
    let mut start = 0.0;
    for (k, knot) in knots.iter().enumerate() {
        let timing = match knot {
            Some((s, v)) => {
                let mut timing = SegmentTiming::tabulated(
                    start,
                    reference.segments[k].length,
                    1,
                    s.clone(),
                    v.iter().map(|v| v * factor).collect(),
                )?;
                timing.steps = steps(k, timing.duration);
                timing
            }
            None => {
                let mut same = reference.segments[k].clone();
                same.start_time = start;
                same
            }
        };
        start += timing.duration;
        segments.push(timing);
    }
    Ok(Schedule { segments })
}

type BindingReport = (Vec<ProfilePoint>, Vec<(Limit, f64)>, f64);

/// The profile's points with the limit binding at each, and how long each binds.
fn binding_profile<'a>(
    pieces: impl Iterator<Item = &'a Piece>,
    profiles: &[topp::Profile],
    schedule: &Schedule,
) -> BindingReport {
    let mut points = Vec::new();
    let mut time_of: BTreeMap<Limit, f64> = BTreeMap::new();
    let mut unbound = 0.0;
    for (piece, profile) in pieces.zip(profiles) {
        let start = schedule.segments[piece.grid[0].segment].start_time;
        let m = piece.grid.len();
        for (i, point) in piece.grid.iter().enumerate() {
            let x = profile.x[i].max(0.0);
            let u = profile.u[i.min(m - 2)];
            let mut torque = vec![f64::NAN; point.q.len()];
            for r in &point.rows {
                if let Limit::Torque(j) = r.limit {
                    torque[j] = r.a * u + r.b * x + r.c;
                }
            }
            let mut best: Option<(Limit, f64)> = None;
            let mut consider = |limit: Limit, share: f64| {
                if best.is_none_or(|(_, b)| share > b) {
                    best = Some((limit, share));
                }
            };
            for r in &point.rows {
                // The share of the room the profile had (tightened, where the checks did).
                let value = r.a * u + r.b * x + r.c;
                let share = if value >= r.c {
                    (value - r.c) / (r.upper - r.c)
                } else {
                    (value - r.c) / (r.lower - r.c)
                };
                consider(r.limit, share);
            }
            for &(limit, cap) in &point.caps {
                let share = if limit == Limit::PenAcceleration {
                    x / cap
                } else {
                    (x / cap).sqrt()
                };
                consider(limit, share);
            }
            let binding = best.filter(|(_, share)| *share >= BINDING).map(|(l, _)| l);
            points.push(ProfilePoint {
                time: start + profile.time[i],
                speed: x.sqrt(),
                binding,
                torque,
            });
            if i + 1 < m {
                let span = profile.time[i + 1] - profile.time[i];
                match binding {
                    Some(limit) => *time_of.entry(limit).or_insert(0.0) += span,
                    None => unbound += span,
                }
            }
        }
    }
    let mut binding_time: Vec<(Limit, f64)> = time_of.into_iter().collect();
    binding_time.sort_by(|a, b| b.1.total_cmp(&a.1));
    (points, binding_time, unbound)
}
