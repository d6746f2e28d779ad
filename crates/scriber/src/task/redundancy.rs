//! What an arm with more than six joints does with its spare freedom, and how far a run
//! stayed from the joint limits.
//!
//! A drawing fixes six TCP rates (three linear, three angular), so an arm of `n > 6` joints
//! has an `n - 6` dimensional null space of motions that leave the pen where it is. The rate
//! solve uses it to descend
//!
//! ```text
//! H(q) = limit_weight / 2 * sum_i ((q_i - c_i) / h_i)^2          (joints with limits)
//!      + posture_weight / 2 * sum_i (q_i - q_start_i)^2            (every joint)
//! ```
//!
//! with `c_i` the middle and `h_i` half the width of joint `i`'s range: the first term is
//! Liégeois' distance from mid-range, normalised so a joint at a limit counts 1 whatever its
//! range; the second keeps the arm near the posture it started in, in rad^2 (m^2 for
//! prismatic joints), so the self-motion does not wander. The joint rates are
//!
//! ```text
//! qd = J^+ xd + (I - J^+ J) z,   z = -gain * grad H(q)
//! ```
//!
//! (computed as `J^+ (xd - J z) + z`, one solve). Where `J J^+ = I` (full rank, no damping)
//! the second part moves no TCP rate, and `dH/dt = grad H . (I - J^+ J) z = -gain |P grad H|^2
//! <= 0` along it, `P` the orthogonal projector on the null space: the task is followed
//! exactly and `H` goes down as fast as the task allows. Near a singularity the damped `J^+`
//! lets a little of the null-space motion into the task, like the damping itself.
//!
//! Each sample steps the descent by `dt`; it is stable while `gain * dt` times the largest
//! curvature of `H` ([`NullSpace::stiffness`]) stays below 1 (a scenario file with more is
//! refused; the defaults give 0.016 on a Panda sampled at 100 Hz).
//!
//! Six joints or fewer have no spare freedom; the term is then not applied at all, and the
//! solve is exactly the minimum-norm one.

use super::summary::Summary;
use crate::model::Model;

/// Gains of the null-space term (scenario `[solver]` keys `null_space_gain`,
/// `null_space_limit_weight`, `null_space_posture_weight`; see the module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NullSpace {
    /// `gain`, 1/s (times rad^2 for the normalised limit term): how fast `H` is descended.
    pub gain: f64,
    /// Weight of the distance-from-mid-range term.
    pub limit_weight: f64,
    /// Weight of the distance-from-the-start-posture term, 1/rad^2.
    pub posture_weight: f64,
}

impl Default for NullSpace {
    fn default() -> Self {
        // Measured on a Panda at a whiteboard (tests/it/redundancy.rs): gain 3 moves the joints
        // at most ~0.1 rad/s more than the task does, and a posture weight of a tenth of the
        // limit weight lets a start near a limit move away from it.
        NullSpace {
            gain: 3.0,
            limit_weight: 1.0,
            posture_weight: 0.1,
        }
    }
}

/// Middle and half-width of a joint's range, `None` without limits.
fn range(model: &Model, i: usize) -> Option<(f64, f64)> {
    model.joints()[i]
        .limits
        .filter(|[lo, hi]| hi > lo)
        .map(|[lo, hi]| (0.5 * (lo + hi), 0.5 * (hi - lo)))
}

impl NullSpace {
    /// `H(q)` of the module docs, with `posture` the start posture.
    pub fn objective(&self, model: &Model, posture: &[f64], q: &[f64]) -> f64 {
        let mut h = 0.0;
        for i in 0..model.dof() {
            if let Some((middle, half)) = range(model, i) {
                h += 0.5 * self.limit_weight * ((q[i] - middle) / half).powi(2);
            }
            h += 0.5 * self.posture_weight * (q[i] - posture[i]).powi(2);
        }
        h
    }

    /// `grad H(q)`, written into `out`.
    pub fn gradient(&self, model: &Model, posture: &[f64], q: &[f64], out: &mut [f64]) {
        for (i, g) in out.iter_mut().enumerate().take(model.dof()) {
            *g = self.posture_weight * (q[i] - posture[i]);
            if let Some((middle, half)) = range(model, i) {
                *g += self.limit_weight * (q[i] - middle) / (half * half);
            }
        }
    }

    /// The largest curvature of `H`, `max_i (limit_weight / h_i^2 + posture_weight)` (its
    /// Hessian is diagonal): a step `dt` of the descent is stable while
    /// `gain * dt * stiffness < 1`, which scenario files check.
    pub fn stiffness(&self, model: &Model) -> f64 {
        (0..model.dof())
            .map(|i| {
                self.posture_weight
                    + range(model, i).map_or(0.0, |(_, half)| self.limit_weight / (half * half))
            })
            .fold(0.0, f64::max)
    }

    /// The joint rates `z = -gain grad H(q)` that the rate solve projects on the null space.
    pub fn motion(&self, model: &Model, posture: &[f64], q: &[f64], out: &mut [f64]) {
        self.gradient(model, posture, q, out);
        for z in out.iter_mut() {
            *z *= -self.gain;
        }
    }
}

/// How far each joint stayed from its nearer limit over a run, from the run's smallest and
/// largest positions: `min(min q - lower, upper - max q)`, rad or m (negative: a limit was
/// crossed by that much). `None` for joints without limits.
pub fn joint_limit_margins(model: &Model, summary: &Summary) -> Vec<Option<f64>> {
    model
        .joints()
        .iter()
        .enumerate()
        .map(|(i, joint)| {
            joint
                .limits
                .map(|[lo, hi]| (summary.position.min[i] - lo).min(hi - summary.position.max[i]))
        })
        .collect()
}

/// The smallest of [`joint_limit_margins`], with its 1-based joint; `None` if no joint has
/// limits.
pub fn worst_joint_limit_margin(model: &Model, summary: &Summary) -> Option<(usize, f64)> {
    joint_limit_margins(model, summary)
        .into_iter()
        .enumerate()
        .filter_map(|(i, m)| m.map(|m| (i + 1, m)))
        .min_by(|a, b| a.1.total_cmp(&b.1))
}
