//! The drawing simulation: joint motion along the path and joint torques against the wall.
//!
//! **Motion.** The TCP follows the ideal path `x(t)` (timed by a [`Schedule`]) with its
//! orientation held at the start orientation, by resolved-rate control: at each sample
//! `qd = J(q)^+ xd`, with `J^+` the damped least-squares inverse of [`DampedSolve`]
//! (minimum norm at a singularity), and
//! - [`Integrator::Euler`]: `xd = [v(t); 0]`, `q += qd dt` (open loop, the report's);
//! - [`Integrator::ClosedLoop`]: `xd = [v(t) + kp (x(t) - p(q)); ko e_R]`, `e_R` the
//!   orientation error, `q += qd dt`: errors decay at rate `kp` instead of accumulating;
//! - [`Integrator::Rk4`]: the open-loop ODE `q' = J(q)^+ [v(t); 0]` by classical Runge-Kutta.
//!
//! An arm with more than six joints adds, with [`Task::null_space`] set, the null-space
//! motion `(I - J^+ J) z` that keeps its joints near mid-range and near the start posture
//! (see [`redundancy`](super::redundancy)); the rate is then `J^+ xd + (I - J^+ J) z`.
//!
//! Joint positions are not clamped to their limits: a sample outside a joint's range is
//! recorded as a [`ViolationKind::PositionLimit`] naming the joint, time and segment (and
//! fails `scriber draw --strict`), so the numbers stay those of the motion the task asks.
//! **Pen-up moves.** Between strokes the ideal path leaves the wall along its normal
//! ([`Segment::PenUp`](super::drawing::Segment::PenUp)); the TCP follows it in 3-D the same
//! way, and the tracking error is measured to that 3-D ideal path. A sample is *pen down*
//! when the segment it ends is drawn (the start counts as segment 1): the sample where a
//! stroke ends still presses, the one where the pen touches down again does not yet. With
//! the pen up the wrench is exactly zero: no force, no friction.
//!
//! **Torques.** The wall pushes the pen with the wrench `F = [f n - mu f t; 0]` (normal
//! force `f` along the wall normal `n`, Coulomb drag against the direction of travel `t`),
//! base-frame components at the TCP. Quasi-static: `tau = g(q) - J(q)^T F`. Full:
//! `tau = M(q) qdd + C(q, qd) qd + g(q) - J(q)^T F`, the split reported being gravity
//! `g(q)`, contact `-J^T F`, and inertial + Coriolis (the rest).
//!
//! **Joint rates and accelerations recorded.** Every integrator advances by
//! `q_{k+1} = q_k + dt_k r_k`, with `r_k` the rate of the step leaving sample `k` (for RK4
//! the combined rate `(k1 + 2 k2 + 2 k3 + k4) / 6`, not its first stage).
//! - Quasi-static: `qd_k = r_k` and `qdd_k = (r_k - r_{k-1}) / dt_{k-1}` (0 at the start),
//!   as the motion was integrated; they do not enter the torques.
//! - Full: inverse dynamics is evaluated at one state, sample `k`'s: `q_k` with `qd_k` and
//!   `qdd_k` the first and second derivative at `t_k` of the quadratic through `q_{k-1}`,
//!   `q_k`, `q_{k+1}` (the non-uniform three-point formulas; with steps `a` before and `b`
//!   after, `qd_k = [-b^2 q_{k-1} + (b^2 - a^2) q_k + a^2 q_{k+1}] / (a b (a + b))`, error
//!   `O(dt^2)`, and `qdd_k = 2 [b q_{k-1} - (a + b) q_k + a q_{k+1}] / (a b (a + b))`,
//!   `O(dt^2)` for equal steps). The first and last sample use the one-sided quadratic
//!   through their two neighbours on one side (`qd` still `O(dt^2)`, `qdd` `O(dt)`); a run of
//!   two samples uses their difference quotient and no acceleration. (The step rate `r_k`
//!   and its backward difference, used before, lie half a step apart: an `O(dt)` error.)
//!
//! Samples are the start and the state after every step; each is handed to a callback as
//! soon as it is complete: one step behind the integration (two at the start), since its
//! rates need the next sample's joints. Memory does not grow with the number of samples.
//!
//! **Spikes.** Joint speed and acceleration spikes are found and explained as the samples
//! pass, see [`spike`](super::spike).

use super::drawing::Path;
use super::ik::{orientation_error, DampedSolve, SolveScratch};
use super::redundancy::NullSpace;
use super::summary::{LinkClearance, Peak, Summary, ViolationKind, When};
use super::timing::{PathState, Schedule};
use super::warning::Warning;
use super::Wall;
use crate::algorithm::{self, gravity_from_kinematics, jacobian_from_kinematics, joint_placements};
use crate::error::{Error, Result};
use crate::math::{Mat3, Vec3, Wrench};
use crate::model::{Data, Model};
use nalgebra::Vector6;
use std::ops::ControlFlow;

/// How joint rates are integrated along the path (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Integrator {
    /// Open-loop explicit Euler, the report's method.
    Euler,
    /// Resolved rate with feedback on the position and orientation error.
    ClosedLoop {
        /// Position feedback gain `kp`, 1/s.
        position_gain: f64,
        /// Orientation feedback gain `ko`, 1/s.
        orientation_gain: f64,
    },
    /// Open-loop classical fourth-order Runge-Kutta.
    Rk4,
}

impl Integrator {
    /// The name scenario files (`[solver] method`) and `summary.json` (`solver`) use.
    pub fn name(&self) -> &'static str {
        match self {
            Integrator::Euler => "euler",
            Integrator::ClosedLoop { .. } => "closed-loop",
            Integrator::Rk4 => "rk4",
        }
    }
}

/// Serialises as [`Integrator::name`]; the gains are the scenario's, reported beside it.
impl serde::Serialize for Integrator {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> std::result::Result<S::Ok, S::Error> {
        serializer.serialize_str(self.name())
    }
}

/// Which torque model is used. Serialises as the name scenario files use (`dynamics = ...`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Dynamics {
    /// `tau = g(q) - J^T F` (the report's).
    QuasiStatic,
    /// Full inverse dynamics along the trajectory.
    Full,
}

impl Dynamics {
    /// The name scenario files and `summary.json` use: `"quasi-static"` or `"full"`.
    pub fn name(self) -> &'static str {
        match self {
            Dynamics::QuasiStatic => "quasi-static",
            Dynamics::Full => "full",
        }
    }
}

/// The pen's contact with the wall.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Contact {
    /// Force with which the pen presses into the wall, N (0: drawing in the air).
    pub force: f64,
    /// Coulomb friction coefficient between pen and wall (0: frictionless).
    pub friction: f64,
}

/// A complete drawing task, ready to simulate.
#[derive(Debug, Clone)]
pub struct Task {
    /// The robot.
    pub model: Model,
    /// Joint positions at the start, rad or m.
    pub start: Vec<f64>,
    /// The wall.
    pub wall: Wall,
    /// The drawing, wall coordinates.
    pub path: Path,
    /// Its timing.
    pub schedule: Schedule,
    /// Pen-wall contact.
    pub contact: Contact,
    /// How joint rates are integrated.
    pub integrator: Integrator,
    /// The damped least-squares settings.
    pub solve: DampedSolve,
    /// The null-space term for arms with more than six joints (`None`: minimum-norm rates).
    pub null_space: Option<NullSpace>,
    /// Torque model.
    pub dynamics: Dynamics,
    /// Distance from the ideal path beyond which the path counts as not followed, m.
    pub tracking_tolerance: f64,
}

/// One sample of a run, handed to the callback of [`simulate`].
#[derive(Debug, Clone)]
pub struct Sample<'a> {
    /// 0-based sample index.
    pub index: usize,
    /// Time, s.
    pub time: f64,
    /// 1-based segment the sample ends (the start counts as segment 1).
    pub segment: usize,
    /// 1-based stroke of that segment (a pen-up move counts to the stroke it leads to).
    pub stroke: usize,
    /// Whether the pen touches the wall (the segment the sample ends is drawn, not a
    /// pen-up move); the wrench is zero otherwise.
    pub pen_down: bool,
    /// Joint positions, rad or m.
    pub q: &'a [f64],
    /// Joint rates, rad/s or m/s: quasi-static, the rate of the step leaving this sample
    /// (`q_{k+1} = q_k + dt qd_k`); full dynamics, the three-point derivative at this
    /// sample that the torques use (see the module docs).
    pub qd: &'a [f64],
    /// Joint accelerations: quasi-static `(qd_k - qd_{k-1}) / dt`; full dynamics the
    /// three-point second derivative at this sample.
    pub qdd: &'a [f64],
    /// TCP position, base frame, m.
    pub tcp: Vec3,
    /// Ideal position on the path, base frame, m.
    pub ideal: Vec3,
    /// `|tcp - ideal|`, m.
    pub tracking_error: f64,
    /// Rotation angle between the TCP orientation and the start orientation, rad.
    pub orientation_error: f64,
    /// The wall's wrench on the pen, base frame, N and N m.
    pub wrench: Wrench,
    /// Total joint torque, N m.
    pub tau: &'a [f64],
    /// Gravity part `g(q)`.
    pub tau_gravity: &'a [f64],
    /// Contact part `-J^T F`.
    pub tau_contact: &'a [f64],
    /// Inertial + Coriolis part.
    pub tau_inertial: &'a [f64],
    /// `sqrt(det(J J^T))`.
    pub manipulability: f64,
    /// Smallest singular value of `J`.
    pub sigma_min: f64,
    /// Rank of `J` (singular values above the solver's cutoff).
    pub rank: usize,
}

/// Where one sample lies in the schedule: the segment it ends and the step that leaves it.
#[derive(Debug, Clone, Copy)]
struct Node {
    time: f64,
    label: usize,
    arrive_segment: usize,
    arrive_local: f64,
    leave_segment: usize,
    leave_local: f64,
    leave_dt: f64,
    arrive_dt: f64,
}

fn nodes(schedule: &Schedule) -> impl Iterator<Item = Node> + '_ {
    let segments = &schedule.segments;
    let last = segments.len() - 1;
    let first = Node {
        time: 0.0,
        label: 1,
        arrive_segment: 0,
        arrive_local: 0.0,
        leave_segment: 0,
        leave_local: 0.0,
        leave_dt: segments[0].dt(),
        arrive_dt: segments[0].dt(),
    };
    std::iter::once(first).chain(segments.iter().enumerate().flat_map(move |(k, seg)| {
        (1..=seg.steps).map(move |j| {
            // The last sample ends exactly at `duration` (d * n / n may be an ulp off), so it
            // is exactly the next segment's start time and sample times never go back.
            let local = if j == seg.steps {
                seg.duration
            } else {
                seg.duration * j as f64 / seg.steps as f64
            };
            let (leave_segment, leave_local) = if j < seg.steps || k == last {
                (k, local)
            } else {
                (k + 1, 0.0)
            };
            Node {
                time: seg.start_time + local,
                label: k + 1,
                arrive_segment: k,
                arrive_local: local,
                leave_segment,
                leave_local,
                leave_dt: segments[leave_segment].dt(),
                arrive_dt: seg.dt(),
            }
        })
    }))
}

fn rotation_angle(a: &Mat3, b: &Mat3) -> f64 {
    // atan2 of the skew part's size over the symmetric part: `acos` of the trace alone
    // loses the small angles, about 3e-8 rad of noise floor near the identity.
    let r = a.transpose() * b;
    let sin = 0.5
        * Vec3::new(
            r[(2, 1)] - r[(1, 2)],
            r[(0, 2)] - r[(2, 0)],
            r[(1, 0)] - r[(0, 1)],
        )
        .norm();
    let cos = 0.5 * (r.trace() - 1.0);
    sin.atan2(cos)
}

struct Scratch {
    probe: Data,
    solve: SolveScratch,
    qd: Vec<f64>,
    qdd: Vec<f64>,
    stage: [Vec<f64>; 4],
    q_stage: Vec<f64>,
    null_motion: Vec<f64>,
    tau: Vec<f64>,
    inertial: Vec<f64>,
}

/// One sample's state at its joints `q`, kept until its torques can be evaluated (with full
/// dynamics they need the next sample's joints, see the module docs).
struct Pending {
    index: usize,
    node: Node,
    q: Vec<f64>,
    /// The rate that advanced `q` to the next sample: `q_{k+1} = q_k + dt step_rate`.
    step_rate: Vec<f64>,
    wrench: Wrench,
    gravity: Vec<f64>,
    contact: Vec<f64>,
    tcp: Vec3,
    ideal: Vec3,
    tracking_error: f64,
    orientation_error: f64,
    info: super::ik::SolveInfo,
    pen_down: bool,
    leaves_down: bool,
    /// The path's velocity jumps here (a segment end of per-segment timing).
    velocity_jump: bool,
    /// The ideal path's largest speed and acceleration on either side of the sample, m/s
    /// and m/s^2 (what the joints must give through the Jacobian).
    demand: (f64, f64),
    /// Kinematics, Jacobian and gravity at `q`.
    data: Data,
}

impl Pending {
    fn new(model: &Model) -> Self {
        let n = model.dof();
        Pending {
            index: 0,
            node: Node {
                time: 0.0,
                label: 1,
                arrive_segment: 0,
                arrive_local: 0.0,
                leave_segment: 0,
                leave_local: 0.0,
                leave_dt: 0.0,
                arrive_dt: 0.0,
            },
            q: vec![0.0; n],
            step_rate: vec![0.0; n],
            wrench: [0.0; 6],
            gravity: vec![0.0; n],
            contact: vec![0.0; n],
            tcp: Vec3::zeros(),
            ideal: Vec3::zeros(),
            tracking_error: 0.0,
            orientation_error: 0.0,
            info: super::ik::SolveInfo {
                sigma_min: 0.0,
                rank: 0,
                manipulability: 0.0,
            },
            pen_down: false,
            leaves_down: false,
            velocity_jump: false,
            demand: (0.0, 0.0),
            data: Data::new(model),
        }
    }
}

/// Which samples give the joint rate and acceleration of a sample (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Stencil {
    /// The only sample: its step rate, no acceleration.
    Single,
    /// One of two samples: their difference quotient, no acceleration.
    Pair,
    /// The first of three (one-sided).
    Forward,
    /// The middle of three.
    Central,
    /// The last of three (one-sided).
    Backward,
}

/// Weights of the first and second derivative at `offsets[at]` (= 0) of the quadratic
/// through three samples at times `offsets` (relative to the sample): the non-uniform
/// three-point formulas, exact for quadratics.
fn three_point_weights(offsets: [f64; 3], at: usize) -> ([f64; 3], [f64; 3]) {
    let x = offsets[at];
    let mut first = [0.0; 3];
    let mut second = [0.0; 3];
    for m in 0..3 {
        let (a, b) = (offsets[(m + 1) % 3], offsets[(m + 2) % 3]);
        let denominator = (offsets[m] - a) * (offsets[m] - b);
        first[m] = (2.0 * x - a - b) / denominator;
        second[m] = 2.0 / denominator;
    }
    (first, second)
}

/// What the run adds up across samples, beside the summary.
struct Bookkeeping {
    first_tcp: Option<Vec3>,
    last_tcp: Vec3,
    // Where the pen was when the current stroke started (for its closure error).
    stroke_start_tcp: Option<Vec3>,
    closure_error: f64,
    last_index: usize,
}

impl Task {
    fn state(&self, segment: usize, local: f64) -> PathState {
        self.schedule.state(&self.path, segment, local)
    }

    fn xd_open_loop(&self, state: &PathState) -> Vector6<f64> {
        let v = self.wall.direction_to_base(state.velocity) + self.wall.normal * state.height_velocity;
        Vector6::new(v.x, v.y, v.z, 0.0, 0.0, 0.0)
    }

    /// The ideal pen position of `state` in the base frame: on the wall, or above it by the
    /// state's height during pen-up moves.
    fn ideal_position(&self, state: &PathState) -> Vec3 {
        self.wall.to_base(state.position) + self.wall.normal * state.height
    }

    /// The wall's wrench on the pen when travelling with `velocity` (base frame, m/s).
    pub fn contact_wrench(&self, velocity: &Vec3) -> Wrench {
        let mut f = self.wall.normal * self.contact.force;
        if let Some(direction) = velocity.try_normalize(1e-15) {
            f -= direction * (self.contact.friction * self.contact.force);
        }
        [f.x, f.y, f.z, 0.0, 0.0, 0.0]
    }

    /// The null-space term in force: set and with spare joints to use it.
    fn active_null_space(&self) -> Option<&NullSpace> {
        self.null_space.as_ref().filter(|_| self.model.dof() > 6)
    }

    /// Joint rates for the TCP rates `xd` with the Jacobian in `data` (see the module
    /// docs); `null_motion` is scratch of one value a joint.
    fn rate(
        &self,
        data: &Data,
        scratch: &mut SolveScratch,
        q: &[f64],
        xd: &Vector6<f64>,
        null_motion: &mut [f64],
        out: &mut [f64],
    ) -> super::ik::SolveInfo {
        match self.active_null_space() {
            None => self.solve.solve(&data.jacobian, xd, out, scratch),
            Some(null_space) => {
                null_space.motion(&self.model, &self.start, q, null_motion);
                self.solve
                    .solve_with_null_space(&data.jacobian, xd, null_motion, out, scratch)
            }
        }
    }

    /// Rates of the open-loop ODE at `q`, time `local` of `segment`, using `data` as scratch.
    #[allow(clippy::too_many_arguments)]
    fn open_loop_rate(
        &self,
        data: &mut Data,
        scratch: &mut SolveScratch,
        q: &[f64],
        segment: usize,
        local: f64,
        null_motion: &mut [f64],
        out: &mut [f64],
    ) {
        let state = self.state(segment, local);
        algorithm::jacobian(&self.model, data, q);
        self.rate(data, scratch, q, &self.xd_open_loop(&state), null_motion, out);
    }
}

/// Simulates `task`, handing every sample to `sink` as soon as it is complete (one sample
/// behind the integration, see the module docs); returns the summary. `sink` may stop the
/// run early with `ControlFlow::Break`.
///
/// # Errors
/// [`Error::Diverged`] if the joint state stops being finite (the solve broke down),
/// naming the sample and time.
#[allow(clippy::needless_range_loop)] // joint-indexed numerics read best with indices
pub fn simulate<F>(task: &Task, mut sink: F) -> Result<Summary>
where
    F: FnMut(&Sample) -> ControlFlow<()>,
{
    let model = &task.model;
    let n = model.dof();
    model.check_dimension("start", &task.start)?;
    super::reach::check_reach(model, &task.wall, &task.path)?;
    let mut s = Scratch {
        probe: Data::new(model),
        solve: SolveScratch::new(n),
        qd: vec![0.0; n],
        qdd: vec![0.0; n],
        stage: [vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]],
        q_stage: vec![0.0; n],
        null_motion: vec![0.0; n],
        tau: vec![0.0; n],
        inertial: vec![0.0; n],
    };
    // The last three samples, sample k in slot k % 3.
    let mut slots = [Pending::new(model), Pending::new(model), Pending::new(model)];
    let mut summary = Summary::new(model);
    summary.duration = task.schedule.duration();
    let mut q = task.start.clone();
    let target_rotation = algorithm::forward_kinematics(model, &mut s.probe, &q).rotation;
    let strokes = task.path.stroke_numbers();
    let closed_strokes = task.path.closed_strokes();
    summary.closed_path = closed_strokes.iter().any(|&c| c);
    summary.strokes = closed_strokes.len();
    summary.pen_up_travel = task.path.pen_up_travel();
    summary.file_order_travel = task.path.file_order_travel;
    let mut book = Bookkeeping {
        first_tcp: None,
        last_tcp: Vec3::zeros(),
        stroke_start_tcp: None,
        closure_error: 0.0,
        last_index: task.schedule.sample_count() - 1,
    };
    let last_index = book.last_index;
    let mut spikes = super::spike::SpikeDetector::new(task);
    let mut stopped = false;
    for (index, node) in nodes(&task.schedule).enumerate() {
        if q.iter().any(|x| !x.is_finite()) {
            return Err(Error::Diverged {
                sample: index,
                time: node.time,
            });
        }
        let p = &mut slots[index % 3];
        p.index = index;
        p.node = node;
        p.q.copy_from_slice(&q);
        // Kinematics, Jacobian and gravity at q, once.
        joint_placements(model, &mut p.data, &q);
        jacobian_from_kinematics(model, &mut p.data);
        gravity_from_kinematics(model, &mut p.data);
        let tcp = p.data.base_from_tcp;
        let arrive = task.state(node.arrive_segment, node.arrive_local);
        let leave = task.state(node.leave_segment, node.leave_local);
        p.ideal = task.ideal_position(&arrive);
        p.pen_down = task.path.segments[node.arrive_segment].pen_down();
        p.leaves_down = task.path.segments[node.leave_segment].pen_down();
        let (v_arrive, v_leave) = (task.xd_open_loop(&arrive), task.xd_open_loop(&leave));
        p.velocity_jump = (v_leave - v_arrive).norm() > 1e-9 * (1.0 + v_leave.norm().max(v_arrive.norm()));
        let acceleration = |state: &PathState| {
            (task.wall.direction_to_base(state.acceleration) + task.wall.normal * state.height_acceleration)
                .norm()
        };
        p.demand = (
            v_leave.norm().max(v_arrive.norm()),
            acceleration(&arrive).max(acceleration(&leave)),
        );
        p.wrench = if p.pen_down {
            // Friction against the travel on the wall: at a stroke's end, the way it arrived.
            let along = if p.leaves_down {
                leave.velocity
            } else {
                arrive.velocity
            };
            task.contact_wrench(&task.wall.direction_to_base(along))
        } else {
            [0.0; 6]
        };
        for i in 0..n {
            let column = p.data.jacobian.column(i);
            p.gravity[i] = p.data.gravity[i];
            p.contact[i] = -(0..6).map(|r| column[r] * p.wrench[r]).sum::<f64>();
        }
        // Joint rates for the step that leaves this sample.
        let xd = match task.integrator {
            Integrator::Euler | Integrator::Rk4 => v_leave,
            Integrator::ClosedLoop {
                position_gain,
                orientation_gain,
            } => {
                let target = task.ideal_position(&leave);
                let dp = (target - tcp.translation) * position_gain;
                let dw = orientation_error(&tcp.rotation, &target_rotation) * orientation_gain;
                let mut xd = v_leave;
                let mut linear = xd.fixed_rows_mut::<3>(0);
                linear += dp;
                xd.fixed_rows_mut::<3>(3).copy_from(&dw);
                xd
            }
        };
        p.info = task.rate(
            &p.data,
            &mut s.solve,
            &q,
            &xd,
            &mut s.null_motion,
            &mut p.step_rate,
        );
        p.tcp = tcp.translation;
        p.tracking_error = (tcp.translation - p.ideal).norm();
        p.orientation_error = rotation_angle(&tcp.rotation, &target_rotation);
        // Step to the next sample.
        let dt = node.leave_dt;
        if task.integrator == Integrator::Rk4 {
            let (segment, t0) = (node.leave_segment, node.leave_local);
            s.stage[0].copy_from_slice(&p.step_rate);
            for (k, fraction) in [(1, 0.5), (2, 0.5), (3, 1.0)] {
                for i in 0..n {
                    s.q_stage[i] = q[i] + fraction * dt * s.stage[k - 1][i];
                }
                let mut out = std::mem::take(&mut s.stage[k]);
                task.open_loop_rate(
                    &mut s.probe,
                    &mut s.solve,
                    &s.q_stage,
                    segment,
                    t0 + fraction * dt,
                    &mut s.null_motion,
                    &mut out,
                );
                s.stage[k] = out;
            }
            // The rate recorded is the one that advances q.
            for i in 0..n {
                p.step_rate[i] =
                    (s.stage[0][i] + 2.0 * s.stage[1][i] + 2.0 * s.stage[2][i] + s.stage[3][i]) / 6.0;
            }
        }
        for i in 0..n {
            q[i] += dt * p.step_rate[i];
        }
        // Finish the samples whose neighbours are now known.
        let ready: &[(usize, Stencil)] = match index {
            1 if last_index == 1 => &[(0, Stencil::Pair), (1, Stencil::Pair)],
            2 => &[(0, Stencil::Forward), (1, Stencil::Central)],
            k if k >= 3 => &[(k - 1, Stencil::Central)],
            _ => &[],
        };
        for &(k, stencil) in ready {
            let sample = finish_sample(task, &slots, k, stencil, &mut s, &strokes);
            if complete(
                task,
                &mut summary,
                &mut book,
                &mut spikes,
                &closed_strokes,
                &slots[k % 3],
                &sample,
                &mut sink,
            ) {
                stopped = true;
                break;
            }
        }
        if stopped {
            break;
        }
    }
    if !stopped {
        let stencil = match last_index {
            0 => Some(Stencil::Single),
            1 => None,
            _ => Some(Stencil::Backward),
        };
        if let Some(stencil) = stencil {
            let sample = finish_sample(task, &slots, last_index, stencil, &mut s, &strokes);
            complete(
                task,
                &mut summary,
                &mut book,
                &mut spikes,
                &closed_strokes,
                &slots[last_index % 3],
                &sample,
                &mut sink,
            );
        }
    }
    summary.closure_error =
        if task.path.stroke_count() > 1 || task.path.segments.iter().any(|s| !s.pen_down()) {
            book.closure_error
        } else {
            // One stroke: where the pen ended against where it started, as always.
            (book.last_tcp - book.first_tcp.unwrap_or_default()).norm()
        };
    let last = task.path.segments.len() - 1;
    let end = task.wall.to_base(task.path.segments[last].end());
    summary.end_error = (book.last_tcp - end).norm();
    finish(task, &mut summary);
    spikes.finish(task, &mut summary.warnings);
    Ok(summary)
}

/// Joint rates, accelerations and torques of sample `k` from the samples around it.
#[allow(clippy::needless_range_loop)]
fn finish_sample<'a>(
    task: &Task,
    slots: &'a [Pending; 3],
    k: usize,
    stencil: Stencil,
    s: &'a mut Scratch,
    strokes: &[usize],
) -> Sample<'a> {
    let n = task.model.dof();
    let p = &slots[k % 3];
    match (task.dynamics, stencil) {
        (_, Stencil::Single) => {
            s.qd.copy_from_slice(&p.step_rate);
            s.qdd.iter_mut().for_each(|x| *x = 0.0);
        }
        (Dynamics::QuasiStatic, _) => {
            // The step rate and its backward difference, as the motion was integrated.
            s.qd.copy_from_slice(&p.step_rate);
            for i in 0..n {
                s.qdd[i] = if k == 0 {
                    0.0
                } else {
                    (p.step_rate[i] - slots[(k - 1) % 3].step_rate[i]) / p.node.arrive_dt
                };
            }
        }
        (Dynamics::Full, Stencil::Pair) => {
            let (a, b) = (&slots[0], &slots[1]);
            for i in 0..n {
                s.qd[i] = (b.q[i] - a.q[i]) / a.node.leave_dt;
                s.qdd[i] = 0.0;
            }
        }
        (Dynamics::Full, _) => {
            // The three samples around k, and their times relative to k's.
            let (first, at) = match stencil {
                Stencil::Forward => (k, 0),
                Stencil::Central => (k - 1, 1),
                _ => (k - 2, 2),
            };
            let three = [
                &slots[first % 3],
                &slots[(first + 1) % 3],
                &slots[(first + 2) % 3],
            ];
            let (h1, h2) = (three[0].node.leave_dt, three[1].node.leave_dt);
            let offsets = match at {
                0 => [0.0, h1, h1 + h2],
                1 => [-h1, 0.0, h2],
                _ => [-(h1 + h2), -h2, 0.0],
            };
            let (w1, w2) = three_point_weights(offsets, at);
            for i in 0..n {
                s.qd[i] = (0..3).map(|m| w1[m] * three[m].q[i]).sum();
                s.qdd[i] = (0..3).map(|m| w2[m] * three[m].q[i]).sum();
            }
        }
    }
    match task.dynamics {
        Dynamics::QuasiStatic => {
            for i in 0..n {
                s.tau[i] = p.gravity[i] + p.contact[i];
                s.inertial[i] = 0.0;
            }
        }
        Dynamics::Full => {
            let tau = algorithm::rnea(&task.model, &mut s.probe, &p.q, &s.qd, &s.qdd, &p.wrench);
            for i in 0..n {
                s.tau[i] = tau[i];
                s.inertial[i] = tau[i] - p.gravity[i] - p.contact[i];
            }
        }
    }
    Sample {
        index: p.index,
        time: p.node.time,
        segment: p.node.label,
        stroke: strokes[p.node.arrive_segment],
        pen_down: p.pen_down,
        q: &p.q,
        qd: &s.qd,
        qdd: &s.qdd,
        tcp: p.tcp,
        ideal: p.ideal,
        tracking_error: p.tracking_error,
        orientation_error: p.orientation_error,
        wrench: p.wrench,
        tau: &s.tau,
        tau_gravity: &p.gravity,
        tau_contact: &p.contact,
        tau_inertial: &s.inertial,
        manipulability: p.info.manipulability,
        sigma_min: p.info.sigma_min,
        rank: p.info.rank,
    }
}

/// Records a finished sample and hands it to `sink`; true when `sink` stops the run.
#[allow(clippy::too_many_arguments)]
fn complete<F>(
    task: &Task,
    summary: &mut Summary,
    book: &mut Bookkeeping,
    spikes: &mut super::spike::SpikeDetector,
    closed_strokes: &[bool],
    p: &Pending,
    sample: &Sample,
    sink: &mut F,
) -> bool
where
    F: FnMut(&Sample) -> ControlFlow<()>,
{
    record(task, summary, sample, &p.data);
    spikes.add(
        task,
        sample,
        &p.data,
        p.demand,
        p.velocity_jump,
        p.pen_down != p.leaves_down,
    );
    let tcp = sample.tcp;
    book.first_tcp.get_or_insert(tcp);
    book.last_tcp = tcp;
    let index = sample.index;
    // A stroke starts where the step leaving a sample is drawn after a pen-up move (or
    // at the start), and ends where a drawn step is followed by a pen-up move (or the end).
    if p.leaves_down && (index == 0 || !p.pen_down) {
        book.stroke_start_tcp = Some(tcp);
    }
    let stroke_ends = p.pen_down && (index == book.last_index || !p.leaves_down);
    if stroke_ends && closed_strokes.get(sample.stroke - 1).copied().unwrap_or(false) {
        if let Some(start) = book.stroke_start_tcp.take() {
            book.closure_error = book.closure_error.max((tcp - start).norm());
        }
    }
    sink(sample).is_break()
}

/// Adds one sample to the summary; `data` holds the sample's joint frames.
fn record(task: &Task, summary: &mut Summary, sample: &Sample, data: &Data) {
    let model = &task.model;
    let when = When {
        time: sample.time,
        segment: sample.segment,
        stroke: sample.stroke,
    };
    summary.stroke_now = when.stroke;
    record_verdict(task, summary, sample, data, when);
    summary.samples += 1;
    summary.torque.add(sample.tau);
    summary.gravity.add(sample.tau_gravity);
    summary.contact.add(sample.tau_contact);
    summary.inertial.add(sample.tau_inertial);
    summary.position.add(sample.q);
    summary.velocity.add(sample.qd);
    if sample.tracking_error > summary.max_tracking_error {
        summary.max_tracking_error = sample.tracking_error;
        summary.max_tracking_error_time = sample.time;
    }
    if sample.pen_down {
        summary.max_wall_distance = summary
            .max_wall_distance
            .max(task.wall.distance(&sample.tcp).abs());
    }
    summary.max_orientation_error = summary.max_orientation_error.max(sample.orientation_error);
    if sample.sigma_min < summary.min_singular_value {
        summary.min_singular_value = sample.sigma_min;
        summary.min_singular_value_time = sample.time;
    }
    if sample.sigma_min < task.solve.singular_threshold {
        summary.singular_samples += 1;
    }
    summary.min_rank = summary.min_rank.min(sample.rank);
    summary.min_manipulability = summary.min_manipulability.min(sample.manipulability);
    let (t, seg) = (sample.time, sample.segment);
    for (i, joint) in model.joints().iter().enumerate() {
        if let Some([lo, hi]) = joint.limits {
            let q = sample.q[i];
            if q < lo || q > hi {
                summary.record(
                    ViolationKind::PositionLimit,
                    i + 1,
                    t,
                    seg,
                    q,
                    if q < lo { lo } else { hi },
                );
            }
        }
        if let Some(limit) = joint.max_velocity {
            if sample.qd[i].abs() > limit {
                summary.record(ViolationKind::VelocityLimit, i + 1, t, seg, sample.qd[i], limit);
            }
        }
        if let Some(limit) = joint.max_torque {
            if sample.tau[i].abs() > limit {
                summary.record(ViolationKind::RatedTorque, i + 1, t, seg, sample.tau[i], limit);
            }
        }
    }
    if sample.tracking_error > task.tracking_tolerance {
        summary.record(
            ViolationKind::Tracking,
            0,
            t,
            seg,
            sample.tracking_error,
            task.tracking_tolerance,
        );
    }
}

/// The verdict's running parts: torque peaks, force headroom, link clearance, reach.
fn record_verdict(task: &Task, summary: &mut Summary, sample: &Sample, data: &Data, when: When) {
    for (peak, &tau) in summary.torque_peaks.iter_mut().zip(sample.tau) {
        if tau.abs() > peak.value.abs() || summary.samples == 0 {
            *peak = Peak { value: tau, at: when };
        }
    }
    for (i, peak) in summary.peaks_without_inertia.iter_mut().enumerate() {
        *peak = peak.max((sample.tau[i] - sample.tau_inertial[i]).abs());
    }
    // tau = (tau - contact) + f * (contact / f): exact in f, see `verdict`'s module docs.
    let force = task.contact.force;
    if force > 0.0 {
        let ratings = task.model.joints().iter().map(|j| j.max_torque);
        for (i, (interval, rated)) in summary.headroom.iter_mut().zip(ratings).enumerate() {
            if let (Some(interval), Some(rated)) = (interval, rated) {
                let per_newton = sample.tau_contact[i] / force;
                interval.add(sample.tau[i] - sample.tau_contact[i], per_newton, rated, when);
            }
        }
    }
    if let Some((link, distance)) =
        super::clearance::closest_link(&task.model, &data.base_from_joint, &task.wall)
    {
        if summary.link_clearance.is_none_or(|c| distance < c.distance) {
            summary.link_clearance = Some(LinkClearance {
                link,
                distance,
                at: when,
            });
        }
        if distance < 0.0 {
            summary.record(
                ViolationKind::WallCrossing,
                link,
                when.time,
                when.segment,
                distance,
                0.0,
            );
        }
    }
    // Off the path because the arm cannot get there: singular with the lost direction mostly
    // a pen translation (stretched out). A wrist singularity, which leaves the pen free to
    // move, does not count.
    if sample.tracking_error > task.tracking_tolerance
        && sample.sigma_min < task.solve.singular_threshold
        && deficient_direction_linear_share(data) > 0.5
    {
        summary.record(
            ViolationKind::Reach,
            0,
            when.time,
            when.segment,
            sample.tracking_error,
            task.tracking_tolerance,
        );
    }
}

/// How much of the direction the TCP moves worst in (the least singular direction of `J`, a
/// unit `[v; w]`) is a translation of the pen: near 1 for an arm stretched to its reach, small
/// for a wrist singularity, which leaves the pen free to move.
fn deficient_direction_linear_share(data: &Data) -> f64 {
    let j = &data.jacobian;
    let gram = nalgebra::Matrix6::from_iterator((j * j.transpose()).iter().copied());
    let eigen = nalgebra::SymmetricEigen::new(gram);
    let k = eigen.eigenvalues.imin();
    eigen.eigenvectors.column(k).fixed_rows::<3>(0).norm()
}

fn finish(task: &Task, summary: &mut Summary) {
    summary.force = task.contact.force;
    if task.contact.force <= 0.0 {
        summary.headroom.iter_mut().for_each(|h| *h = None);
    }
    let threshold = task.solve.singular_threshold;
    if summary.singular_samples > 0 {
        summary.warnings.push(Warning::Singular {
            sigma_min: summary.min_singular_value,
            threshold,
            rank: summary.min_rank,
            full_rank: task.model.dof().min(6),
            samples: summary.singular_samples,
            total_samples: summary.samples,
            first_time: summary.min_singular_value_time,
        });
    }
    if task.dynamics == Dynamics::Full {
        if let Some(first) = task.schedule.segments.first() {
            let jumps = task.schedule.segments.len() > 1 || first.progress(0.0).1 > 0.0;
            let constant = (first.progress(0.0).1 - first.progress(first.duration).1).abs() < 1e-15
                && first.progress(0.0).1 > 0.0;
            if jumps && constant {
                summary.warnings.push(Warning::AccelerationSpike);
            }
        }
    }
    for v in &summary.violations {
        summary.warnings.push(Warning::Violation(v.clone()));
    }
    if summary.closed_path && summary.closure_error > task.tracking_tolerance {
        summary.warnings.push(Warning::OpenShape {
            gap: summary.closure_error,
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::task::scenario::Scenario;

    /// The angle between two orientations, against the angle that made them: tiny angles
    /// (where `acos` of the trace has a 3e-8 rad floor), a generic one and a half turn.
    #[test]
    fn rotation_angle_is_exact_from_tiny_angles_to_a_half_turn() {
        let base = nalgebra::Rotation3::from_euler_angles(0.3, -0.7, 1.1).into_inner();
        let axis = nalgebra::Unit::new_normalize(Vec3::new(1.0, -2.0, 0.5));
        for angle in [1e-12, 1e-9, 3e-8, 1e-4, 0.7, 2.5, std::f64::consts::PI] {
            let turned = base * nalgebra::Rotation3::from_axis_angle(&axis, angle).into_inner();
            let found = rotation_angle(&base, &turned);
            assert!((found - angle).abs() <= 1e-15 + 1e-12 * angle, "{angle}: {found}");
        }
    }

    /// The three-point weights differentiate any quadratic exactly at each of its three
    /// (unequally spaced) nodes, to round-off; for a cubic the first derivative at the middle
    /// node is off by `q''' a b / 6`, the second-order error the module docs state.
    #[test]
    fn three_point_weights_are_exact_for_quadratics_and_second_order_for_cubics() {
        let (a, b) = (0.013, 0.007);
        let quadratic = |t: f64| 0.3 - 1.7 * t + 2.9 * t * t;
        for (offsets, at) in [([0.0, a, a + b], 0), ([-a, 0.0, b], 1), ([-(a + b), -b, 0.0], 2)] {
            let (first, second) = three_point_weights(offsets, at);
            let d1: f64 = (0..3).map(|m| first[m] * quadratic(offsets[m])).sum();
            let d2: f64 = (0..3).map(|m| second[m] * quadratic(offsets[m])).sum();
            assert!((d1 + 1.7).abs() < 1e-12, "{at}: {d1}");
            assert!((d2 - 5.8).abs() < 1e-9, "{at}: {d2}");
        }
        // The quadratic through t^3 at (-a, 0, b) has slope a b at 0: error q''' a b / 6.
        let nodes = [-a, 0.0, b];
        let (first, _) = three_point_weights(nodes, 1);
        let d1: f64 = (0..3).map(|m| first[m] * nodes[m].powi(3)).sum();
        assert!((d1 - a * b).abs() < 1e-15, "{d1}");
    }

    #[test]
    fn solver_and_dynamics_serialise_as_the_scenario_files_spell_them() {
        let closed = Integrator::ClosedLoop {
            position_gain: 5.0,
            orientation_gain: 5.0,
        };
        for (integrator, name) in [
            (Integrator::Euler, "euler"),
            (closed, "closed-loop"),
            (Integrator::Rk4, "rk4"),
        ] {
            assert_eq!(serde_json::to_value(integrator).unwrap(), name);
            assert_eq!(integrator.name(), name);
        }
        for (dynamics, name) in [(Dynamics::QuasiStatic, "quasi-static"), (Dynamics::Full, "full")] {
            assert_eq!(serde_json::to_value(dynamics).unwrap(), name);
            assert_eq!(dynamics.name(), name);
        }
    }

    fn run(integrator: Integrator) -> Summary {
        let mut scenario = Scenario::report();
        scenario.task.integrator = integrator;
        simulate(&scenario.task, |_| ControlFlow::Continue(())).unwrap()
    }

    /// Open-loop Euler drifts by O(dt) (here 0.07 mm over the arch); feedback bounds the
    /// error by about `|x''| dt / kp`; RK4's O(dt^4) error is at round-off for these slow,
    /// smooth segments. Each bound is a decade above what the method gives, a decade below
    /// the next method's error, so swapping two integrators fails the test.
    #[test]
    fn integrators_track_the_arch_in_order_of_accuracy() {
        let euler = run(Integrator::Euler);
        let closed = run(Integrator::ClosedLoop {
            position_gain: 5.0,
            orientation_gain: 5.0,
        });
        let rk4 = run(Integrator::Rk4);
        assert!(
            euler.max_tracking_error > 2e-5 && euler.max_tracking_error < 2e-4,
            "{}",
            euler.max_tracking_error
        );
        assert!(closed.max_tracking_error < 3e-6, "{}", closed.max_tracking_error);
        assert!(rk4.max_tracking_error < 1e-10, "{}", rk4.max_tracking_error);
        for s in [&euler, &closed, &rk4] {
            assert_eq!(s.samples, 5001);
            assert!(s.max_orientation_error < 1e-6);
            assert!(
                s.max_wall_distance < 1e-9,
                "the pen leaves the wall: {}",
                s.max_wall_distance
            );
        }
    }

    /// Joint 1 carries the wall force's moment about the vertical axis: 5 N times the tip's
    /// y coordinate, at every sample; joint 6 carries nothing.
    #[test]
    fn report_joint_1_is_the_wall_moment_and_joint_6_is_free() {
        let scenario = Scenario::report();
        simulate(&scenario.task, |sample| {
            assert!(
                (sample.tau[0] - 5.0 * sample.tcp.y).abs() < 1e-12,
                "t = {}",
                sample.time
            );
            assert!(sample.tau[5].abs() < 1e-12);
            ControlFlow::Continue(())
        })
        .unwrap();
    }

    /// Friction drags against the travel: its work over the path is `-mu f L`, so the power
    /// `-qd . tau_contact_friction` summed over the steps must give `mu f L` (here computed
    /// from the contact torques of a run with and one without friction).
    #[test]
    fn friction_dissipates_mu_f_times_the_path_length() {
        let mut with = Scenario::report();
        with.task.contact.friction = 0.4;
        let without = Scenario::report();
        let collect = |task: &Task| {
            let mut rows = Vec::new();
            simulate(task, |s| {
                rows.push((s.qd.to_vec(), s.tau_contact.to_vec()));
                ControlFlow::Continue(())
            })
            .unwrap();
            rows
        };
        let (a, b) = (collect(&with.task), collect(&without.task));
        let mut work = 0.0;
        for (k, ((qd, ca), (_, cb))) in a.iter().zip(&b).enumerate().take(a.len() - 1) {
            // The motor torque -J^T F_friction times the joint rate over each step (step k
            // leaves sample k and lies in segment k / 1000).
            let dt = with.task.schedule.segments[k / 1000].dt();
            work += dt
                * qd.iter()
                    .zip(ca.iter().zip(cb))
                    .map(|(v, (x, y))| v * (x - y))
                    .sum::<f64>();
        }
        let expected = 0.4 * 5.0 * with.task.path.length();
        // Euler's O(dt) drift of the path (~1e-4 relative) bounds the difference.
        assert!(
            (work - expected).abs() < 1e-3 * expected,
            "work {work} vs {expected}"
        );
    }
}
