//! Numeric inverse kinematics and the damped least-squares solve they share with the
//! path-following integrators.//!
//! - [`damped`]: the damped least-squares solve ([`DampedSolve`]), minimum norm at a
//!   singularity, with its scratch and what it reports ([`SolveInfo`]).
//! - this file: multi-start inverse kinematics for a position and a tool axis
//!   ([`solve_position_and_axis`]).
//!
//! [`orientation_error`] (from [`crate::spatial::rotation`]) is the orientation feedback
//! the closed-loop integrator uses.

use crate::algorithm;
use crate::error::{Error, Result};
use crate::math::{Jacobian, Mat3, Vec3};
use crate::model::{Data, Model};
pub use crate::spatial::rotation::orientation_error;
use crate::task::redundancy::NullSpace;
use nalgebra::Vector6;

pub mod damped;

pub use damped::{DampedSolve, SolveInfo, SolveScratch};

/// The seed of the perturbed starts: fixed, so a scenario's start pose is the same on every
/// run and every platform.
const IK_SEED: u64 = 0x9e37_79b9_7f4a_7c15;

/// What the TCP must reach.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IkTarget {
    /// TCP position in the base frame, m.
    pub position: Vec3,
    /// Desired direction of the TCP z axis (the pen's axis) in the base frame; rotation
    /// about it is free.
    pub tool_axis: Vec3,
}

/// Newton steps of `solve` from `q` (changed in place) until the TCP is at `position` with
/// the orientation `rotation` (base frame), within `tolerance` (m, and rad of the
/// orientation error), at most `steps` of them; whether it got there. `data` and `scratch`
/// are the model's scratch.
#[allow(clippy::too_many_arguments)] // the target, the solve and the scratch, each needed
pub fn settle_onto(
    model: &Model,
    solve: &DampedSolve,
    q: &mut [f64],
    position: &Vec3,
    rotation: &Mat3,
    steps: usize,
    tolerance: f64,
    data: &mut Data,
    scratch: &mut SolveScratch,
) -> bool {
    let mut step = vec![0.0; q.len()];
    for taken in 0..=steps {
        algorithm::jacobian(model, data, q);
        let tcp = &data.base_from_tcp;
        let dp = position - tcp.translation;
        let dw = orientation_error(&tcp.rotation, rotation);
        if dp.norm() < tolerance && dw.norm() < tolerance {
            return true;
        }
        if taken == steps {
            break;
        }
        let error = Vector6::new(dp.x, dp.y, dp.z, dw.x, dw.y, dw.z);
        solve.solve(&data.jacobian, &error, &mut step, scratch);
        for (qj, dj) in q.iter_mut().zip(&step) {
            *qj += dj;
        }
    }
    false
}

/// Damped least-squares (Levenberg-Marquardt style) inverse kinematics for a TCP position
/// and tool axis, within joint limits (each iterate is clamped into them), returning the
/// solution **nearest the guess**.
///
/// It descends from several starts, in a fixed order so the result is deterministic: the
/// guess, the model's [`home`](Model::home), the middle of the limits, then guesses
/// perturbed by growing amounts (up to half of each joint's range). Of the solutions found,
/// it returns the one nearest the guess in the distance `sum_i ((q_i - guess_i) / h_i)^2`,
/// `h_i` half the width of joint `i`'s range (`pi` without limits), so every joint's move
/// counts relative to how far it can go. The target fixes five numbers (the position and
/// the pen's direction; the turn about the pen is free), so an arm of six or more joints has
/// a family of solutions through each one found: each descent also moves in the null space
/// of the task towards the guess (and away from the limits), by the [`NullSpace`] term with
/// the guess as the posture, and ends only once that motion has settled, on the member of
/// the family nearest the guess, not just any.
/// Converges when the position error is below `1e-9` m and the axis error below `1e-9` rad.
///
/// # Errors
/// [`Error::Ik`] when no start converges (target out of reach, or only reachable
/// outside the joint limits), saying which start came closest, by how much, and which joints
/// were held at a limit there.
pub fn solve_position_and_axis(model: &Model, target: &IkTarget, guess: &[f64]) -> Result<Vec<f64>> {
    model.check_dimension("guess", guess)?;
    // A non-finite guess would make every residual infinite and read as "out of reach".
    if let Some(k) = guess.iter().position(|v| !v.is_finite()) {
        return Err(Error::InvalidScenario {
            field: "guess".into(),
            problem: format!("joint {}: must be a finite number, got {}", k + 1, guess[k]),
        });
    }
    let axis = target.tool_axis.normalize();
    let mut starts: Vec<(String, Vec<f64>)> = vec![("the guess".into(), guess.to_vec())];
    for (name, q) in [
        ("the home posture", model.home()),
        ("mid-range", model.mid_range()),
    ] {
        if starts.iter().all(|(_, s)| *s != q) {
            starts.push((name.into(), q));
        }
    }
    let perturbed = 32 - starts.len();
    // The starts' sequence is PCG's 64-bit LCG (Knuth's MMIX constants), its top 53 bits a
    // uniform number: kept as it is, since another generator would move every start pose IK
    // solves (within its 1e-9 tolerance) and so every number of the runs that use one.
    let mut seed: u64 = IK_SEED;
    for k in 0..perturbed {
        let amount = (k + 1) as f64 / perturbed as f64;
        let mut q = guess.to_vec();
        for (i, qi) in q.iter_mut().enumerate() {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let unit = (seed >> 11) as f64 / (1u64 << 53) as f64;
            *qi += (unit - 0.5) * 2.0 * amount * half_range(model, i);
        }
        starts.push((format!("perturbed guess {}", k + 1), q));
    }
    let mut data = Data::new(model);
    let mut nearest: Option<(f64, Vec<f64>)> = None;
    let mut closest: Option<(usize, Descent)> = None;
    for (index, (_, start)) in starts.iter().enumerate() {
        let descent = descend(model, &mut data, target, &axis, start, guess);
        if let Some(q) = &descent.solution {
            let distance = weighted_distance(model, q, guess);
            if nearest.as_ref().is_none_or(|(best, _)| distance < *best) {
                nearest = Some((distance, q.clone()));
            }
        }
        if closest
            .as_ref()
            .is_none_or(|(_, best)| descent.residual < best.residual)
        {
            closest = Some((index, descent));
        }
    }
    if let Some((_, q)) = nearest {
        return Ok(q);
    }
    let (index, closest) = closest.expect("at least one start");
    Err(Error::Ik(Box::new(crate::error::IkError {
        position: target.position.into(),
        tool_axis: axis.into(),
        starts: starts.len(),
        closest_start: starts[index].0.to_string(),
        closest_index: index + 1,
        residual: closest.residual,
        held_at_limits: closest.at_limits.iter().map(|i| i + 1).collect(),
    })))
}

/// Half the width of a joint's range, `pi` without limits (a revolute joint's half turn).
fn half_range(model: &Model, i: usize) -> f64 {
    model.joints()[i].limits.map_or(std::f64::consts::PI, |[lo, hi]| {
        (0.5 * (hi - lo)).min(std::f64::consts::PI)
    })
}

/// `sum_i ((a_i - b_i) / h_i)^2`, `h_i` from [`half_range`].
fn weighted_distance(model: &Model, a: &[f64], b: &[f64]) -> f64 {
    (0..model.dof())
        .map(|i| ((a[i] - b[i]) / half_range(model, i).max(1e-9)).powi(2))
        .sum()
}

/// What one descent found.
struct Descent {
    /// The converged joint angles, wrapped, if it converged.
    solution: Option<Vec<f64>>,
    /// The smallest residual met (m or rad).
    residual: f64,
    /// Joints held at a limit at that smallest residual (0-based).
    at_limits: Vec<usize>,
}

/// One damped least-squares descent from `start`. The task is five-dimensional (the turn
/// about the pen's axis is free: the angular rows of `J` are projected off the axis), so an
/// arm of six or more joints has spare freedom, spent on a null-space pull towards
/// `posture`.
fn descend(
    model: &Model,
    data: &mut Data,
    target: &IkTarget,
    axis: &Vec3,
    start: &[f64],
    posture: &[f64],
) -> Descent {
    let n = model.dof();
    let solve = DampedSolve {
        cutoff: 1e-7,
        singular_threshold: 1e-2,
        damping: 0.05,
    };
    // Per iteration (not per second): a fifth of the way to the posture's minimum each step.
    let null_space = (n > 5).then_some(NullSpace {
        gain: 0.2,
        limit_weight: 0.1,
        posture_weight: 1.0,
    });
    let mut scratch = SolveScratch::new(n);
    let mut q = start.to_vec();
    let mut qd = vec![0.0; n];
    let mut z = vec![0.0; n];
    let mut best = Descent {
        solution: None,
        residual: f64::INFINITY,
        at_limits: Vec::new(),
    };
    let iterations = if null_space.is_some() { 600 } else { 200 };
    for _ in 0..iterations {
        clamp_to_limits(model, &mut q);
        algorithm::jacobian(model, data, &q);
        let mut task_jacobian = data.jacobian.clone();
        for mut column in task_jacobian.column_iter_mut() {
            let along = axis.dot(&column.fixed_rows::<3>(3));
            column.fixed_rows_mut::<3>(3).axpy(-along, axis, 1.0);
        }
        let tcp = data.base_from_tcp;
        let dp = target.position - tcp.translation;
        let tool_z: Vec3 = tcp.rotation.column(2).into_owned();
        let dw = tool_z.cross(axis);
        let residual = dp.norm().max(dw.norm() + (1.0 - tool_z.dot(axis)).max(0.0));
        if residual < best.residual {
            best.residual = residual;
            best.at_limits = (0..n)
                .filter(|&i| {
                    model.joints()[i]
                        .limits
                        .is_some_and(|[lo, hi]| q[i] <= lo || q[i] >= hi)
                })
                .collect();
        }
        let on_target = dp.norm() < 1e-9 && dw.norm() < 1e-9 && tool_z.dot(axis) > 0.0;
        // A pen pointing the wrong way needs a big turn: ask for a quarter turn at most.
        let dw = if tool_z.dot(axis) < 0.0 && dw.norm() < 1e-6 {
            tcp.rotation.column(0).into_owned() * 1.5
        } else if tool_z.dot(axis) < 0.0 {
            dw.normalize() * 1.5
        } else {
            dw
        };
        let step = dp.norm().max(dw.norm());
        let scale = if step > 0.2 { 0.2 / step } else { 1.0 };
        let xd = Vector6::new(dp.x, dp.y, dp.z, dw.x, dw.y, dw.z) * scale;
        match &null_space {
            None if on_target => {
                best.solution = Some(finished(model, q, posture));
                return best;
            }
            None => z.fill(0.0),
            Some(null_space) => null_space.motion(model, posture, &q, &mut z),
        }
        step_within_limits(
            model,
            &solve,
            &task_jacobian,
            &xd,
            &q,
            &mut z,
            &mut qd,
            &mut scratch,
        );
        if null_space.is_some() && on_target {
            // Done when on target and the self-motion has settled (or is held by a limit).
            let mut moved: Vec<f64> = q.iter().zip(&qd).map(|(qi, d)| qi + d).collect();
            clamp_to_limits(model, &mut moved);
            let settled = moved
                .iter()
                .zip(&q)
                .map(|(m, qi)| (m - qi) * (m - qi))
                .sum::<f64>()
                .sqrt()
                < 1e-9;
            if settled {
                best.solution = Some(finished(model, q, posture));
                return best;
            }
        }
        for (qi, dqi) in q.iter_mut().zip(&qd) {
            *qi += dqi;
        }
    }
    best
}

/// The step `qd = J^+ (xd - J z) + z` with the joints held at a limit that it would push
/// further out taken out of the solve (their Jacobian column and `z` set to zero, so the
/// other joints make up for them), repeated until no such joint is left: clamping alone
/// would leave the descent stuck against the limit.
#[allow(clippy::too_many_arguments)]
fn step_within_limits(
    model: &Model,
    solve: &DampedSolve,
    jacobian: &Jacobian,
    xd: &Vector6<f64>,
    q: &[f64],
    z: &mut [f64],
    qd: &mut [f64],
    scratch: &mut SolveScratch,
) {
    solve.solve_with_null_space(jacobian, xd, z, qd, scratch);
    let mut held: Option<Jacobian> = None;
    for _ in 0..model.dof() {
        let mut changed = false;
        for (i, joint) in model.joints().iter().enumerate() {
            let Some([lo, hi]) = joint.limits else { continue };
            let out = (q[i] <= lo && qd[i] < 0.0) || (q[i] >= hi && qd[i] > 0.0);
            let j = held.get_or_insert_with(|| jacobian.clone());
            if out && j.column(i).iter().any(|v| *v != 0.0) {
                j.column_mut(i).fill(0.0);
                z[i] = 0.0;
                changed = true;
            }
        }
        if !changed {
            break;
        }
        let j = held.as_ref().expect("set when a joint is held");
        solve.solve_with_null_space(j, xd, z, qd, scratch);
        for (i, joint) in model.joints().iter().enumerate() {
            if joint.limits.is_some() && j.column(i).iter().all(|v| *v == 0.0) {
                qd[i] = 0.0;
            }
        }
    }
}

/// A converged solution with each revolute angle moved by whole turns to the value nearest
/// `reference` (the guess) that stays within the limits: the same pose, with the joint angles
/// the guess asked for (a joint with a +-360 deg range has two choices for every pose).
fn finished(model: &Model, mut q: Vec<f64>, reference: &[f64]) -> Vec<f64> {
    use std::f64::consts::TAU;
    for ((qi, joint), r) in q.iter_mut().zip(model.joints()).zip(reference) {
        if joint.kind != crate::model::JointKind::Revolute {
            continue;
        }
        let nearest = *qi - TAU * ((*qi - r) / TAU).round();
        let mut best = *qi;
        for candidate in [nearest - TAU, nearest, nearest + TAU] {
            let inside = joint
                .limits
                .is_none_or(|[lo, hi]| candidate >= lo && candidate <= hi);
            if inside && (candidate - r).abs() < (best - r).abs() {
                best = candidate;
            }
        }
        *qi = best;
    }
    q
}

fn clamp_to_limits(model: &Model, q: &mut [f64]) {
    for (qi, joint) in q.iter_mut().zip(model.joints()) {
        if let Some([lo, hi]) = joint.limits {
            *qi = qi.clamp(lo, hi);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::catalog;

    #[test]
    fn ik_reaches_a_point_with_the_pen_along_minus_x() {
        let model = catalog::load("ur5e").unwrap();
        let target = IkTarget {
            position: Vec3::new(-0.5, -0.2, 0.4),
            tool_axis: -Vec3::x(),
        };
        let q = solve_position_and_axis(&model, &target, &[0.0, -1.5, 1.5, -1.5, -1.5, 0.0]).unwrap();
        let mut data = Data::new(&model);
        let tcp = *algorithm::forward_kinematics(&model, &mut data, &q);
        assert!((tcp.translation - target.position).norm() < 1e-8);
        assert!((tcp.rotation.column(2) + Vec3::x()).norm() < 1e-8);
    }

    #[test]
    fn ik_reports_an_unreachable_point() {
        let model = catalog::load("ur3").unwrap();
        let target = IkTarget {
            position: Vec3::new(3.0, 0.0, 0.0),
            tool_axis: Vec3::x(),
        };
        let err = solve_position_and_axis(&model, &target, &[0.0; 6])
            .unwrap_err()
            .to_string();
        assert!(err.contains("out of reach"), "{err}");
    }
}
