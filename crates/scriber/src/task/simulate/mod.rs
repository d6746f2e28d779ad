//! The drawing simulation: joint motion along the path and joint torques against the wall.
//!
//! **Motion.** The TCP follows the ideal path `x(t)` (timed by a [`Schedule`]) with its
//! orientation held at the start orientation, by resolved-rate control: at each sample
//! `qd = J(q)^+ xd`, with `J^+` the damped least-squares inverse of [`DampedSolve`](crate::task::ik::DampedSolve)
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
//! recorded as a [`ViolationKind::PositionLimit`](crate::task::summary::ViolationKind::PositionLimit) naming the joint, time and segment (and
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
//! pass, see [`spike`].

//!
//! Where things are: `task.rs` holds the [`Task`] and [`Sample`] types, this file the loop,
//! `stencil.rs` the derivative weights, [`spike`] the spike detector; the statistics are added
//! up by [`Summary`]'s accumulation ([`crate::task::outcome`]).

use crate::algorithm::{self, gravity_from_kinematics, jacobian_from_kinematics, joint_placements};
use crate::error::{Error, Result};
use crate::math::{Vec3, Wrench};
use crate::model::{Data, Model};
use crate::spatial::rotation::{angle_between, orientation_error};
use crate::task::ik::{SolveInfo, SolveScratch};
use crate::task::outcome::summary::Summary;
use crate::task::timing::{PathState, Schedule};
use crate::task::wall::reach::WallPlacement;
use std::ops::ControlFlow;

pub mod spike;
pub(crate) mod stencil;
mod task;

use stencil::{three_point_weights, Stencil};
pub use task::{Contact, Dynamics, Integrator, Sample, Task};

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
    std::iter::once(first).chain(schedule.sample_points().map(move |(k, local)| {
        let seg = &segments[k];
        let (leave_segment, leave_local) = if local < seg.duration || k == last {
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
    }))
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
    info: SolveInfo,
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
            info: SolveInfo {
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

/// What the run adds up across samples, beside the summary: where the pen went (for the
/// closure and end errors) and the spike detector.
struct Bookkeeping {
    spikes: spike::SpikeDetector,
    /// Whether each stroke of the path is closed.
    closed_strokes: Vec<bool>,
    first_tcp: Option<Vec3>,
    last_tcp: Vec3,
    // Where the pen was when the current stroke started (for its closure error).
    stroke_start_tcp: Option<Vec3>,
    closure_error: f64,
    last_index: usize,
}

/// Simulates `task`, handing every sample to `sink` as soon as it is complete (one sample
/// behind the integration, see the module docs); returns the summary. `sink` may stop the
/// run early with `ControlFlow::Break`.
///
/// # Errors
/// [`Error::Diverged`] if the joint state stops being finite (the solve broke down),
/// naming the sample and time.
pub fn simulate<F>(task: &Task, sink: F) -> Result<Summary>
where
    F: FnMut(&Sample) -> ControlFlow<()>,
{
    run(task, None, sink)
}

/// [`simulate`] along given joints instead of the rate solve's: `joints` holds one value a
/// joint for every sample of the task's schedule, sample after sample (so
/// `sample_count * dof` values). Everything else is as a simulated run's: the rates and
/// accelerations from the samples' joints (the three-point formulas with full dynamics; the
/// step's difference quotient quasi-statically), the torques, the tracking error to the
/// ideal path at each sample's time and the verdict. A motion exported from a run and
/// replayed gives that run's torques.
///
/// # Errors
/// [`Error::Dimension`] when `joints` is not one value a joint a sample; as [`simulate`].
pub fn replay<F>(task: &Task, joints: &[f64], sink: F) -> Result<Summary>
where
    F: FnMut(&Sample) -> ControlFlow<()>,
{
    let expected = task.schedule.sample_count() * task.model.dof();
    if joints.len() != expected {
        return Err(Error::Dimension {
            what: "replayed joints (one a joint a sample)".into(),
            expected,
            found: joints.len(),
        });
    }
    run(task, Some(joints), sink)
}

#[allow(clippy::needless_range_loop)] // joint-indexed numerics read best with indices
fn run<F>(task: &Task, prescribed: Option<&[f64]>, mut sink: F) -> Result<Summary>
where
    F: FnMut(&Sample) -> ControlFlow<()>,
{
    let model = &task.model;
    let n = model.dof();
    model.check_dimension("start", &task.start)?;
    crate::task::wall::reach::check_reach(model, &task.wall, &task.path, WallPlacement::Given)?;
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
    let mut q = match prescribed {
        Some(joints) => joints[..n].to_vec(),
        None => task.start.clone(),
    };
    let target_rotation = algorithm::forward_kinematics(model, &mut s.probe, &q).rotation;
    let strokes = task.path.stroke_numbers();
    let closed_strokes = task.path.closed_strokes();
    summary.closed_path = closed_strokes.iter().any(|&c| c);
    summary.strokes = closed_strokes.len();
    summary.pen_up_travel = task.path.pen_up_travel();
    summary.file_order_travel = task.path.file_order_travel;
    let mut book = Bookkeeping {
        spikes: spike::SpikeDetector::new(task),
        closed_strokes,
        first_tcp: None,
        last_tcp: Vec3::zeros(),
        stroke_start_tcp: None,
        closure_error: 0.0,
        last_index: task.schedule.sample_count() - 1,
    };
    let last_index = book.last_index;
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
        p.orientation_error = angle_between(&tcp.rotation, &target_rotation);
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
                    &task.state(segment, t0 + fraction * dt),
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
        match prescribed {
            // The next sample's joints are given: the step's rate is the one that reaches them.
            Some(joints) if index < last_index => {
                let next = &joints[(index + 1) * n..(index + 2) * n];
                for i in 0..n {
                    p.step_rate[i] = (next[i] - q[i]) / dt;
                }
                q.copy_from_slice(next);
            }
            Some(_) => {}
            None => {
                for i in 0..n {
                    q[i] += dt * p.step_rate[i];
                }
            }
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
            if book.complete(task, &mut summary, &slots, k, &sample, &mut sink) {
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
            book.complete(task, &mut summary, &slots, last_index, &sample, &mut sink);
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
    summary.finish(task);
    book.spikes.finish(task, &mut summary.warnings);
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

impl Bookkeeping {
    /// Records finished sample `k` (its pending state in `slots`, with the samples its
    /// rates were taken from) and hands it to `sink`; true when `sink` stops the run.
    fn complete<F>(
        &mut self,
        task: &Task,
        summary: &mut Summary,
        slots: &[Pending; 3],
        k: usize,
        sample: &Sample,
        sink: &mut F,
    ) -> bool
    where
        F: FnMut(&Sample) -> ControlFlow<()>,
    {
        let p = &slots[k % 3];
        summary.add_sample(task, sample, &p.data);
        // The slots hold the samples that sample k's difference quotients span (k and the
        // nearest on either side or on one side): its rates answer to the path's demand over
        // all of them. The node's own demand alone misses an acceleration that ends exactly
        // at it, which its second difference still sees.
        // A slot holds no sample further than 2 from k, and an unused one zero demand.
        let demand = slots.iter().fold((0.0f64, 0.0f64), |(v, a), other| {
            (v.max(other.demand.0), a.max(other.demand.1))
        });
        self.spikes.add(
            task,
            sample,
            &p.data,
            demand,
            p.velocity_jump,
            p.pen_down != p.leaves_down,
        );
        let tcp = sample.tcp;
        self.first_tcp.get_or_insert(tcp);
        self.last_tcp = tcp;
        let index = sample.index;
        // A stroke starts where the step leaving a sample is drawn after a pen-up move (or
        // at the start), and ends where a drawn step is followed by a pen-up move (or the end).
        if p.leaves_down && (index == 0 || !p.pen_down) {
            self.stroke_start_tcp = Some(tcp);
        }
        let stroke_ends = p.pen_down && (index == self.last_index || !p.leaves_down);
        if stroke_ends
            && self
                .closed_strokes
                .get(sample.stroke - 1)
                .copied()
                .unwrap_or(false)
        {
            if let Some(start) = self.stroke_start_tcp.take() {
                self.closure_error = self.closure_error.max((tcp - start).norm());
            }
        }
        sink(sample).is_break()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::task::scenario::Scenario;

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
