//! Fitting the base placement, tool placement and a length scale that make one model's poses
//! match another's: Gauss-Newton on the pose differences, each variant from a few starts.

use super::report::{Hint, HintKind, PoseDifference};
use crate::algorithm::forward_kinematics;
use crate::math::{Mat3, MatN, Vec3, VecN};
use crate::model::{Data, JointKind, Model};
use crate::spatial::rotation::{rotation_exp, rotation_log};
use crate::spatial::Transform;

/// The rotation nearest to `m` (Frobenius), by SVD.
pub(super) fn nearest_rotation(m: &Mat3) -> Mat3 {
    let svd = m.svd(true, true);
    let (u, v_t) = (svd.u.unwrap(), svd.v_t.unwrap());
    let d = (u * v_t).determinant().signum();
    u * Mat3::from_diagonal(&Vec3::new(1.0, 1.0, d)) * v_t
}

/// What model B is changed by in a fit, beyond base and tool.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum Variant {
    /// B as it is.
    Plain,
    /// `q_B,i = q_i + extra`.
    Offset(usize),
    /// `q_B,i = extra - q_i`.
    Flip(usize),
    /// B's positions times `exp(extra)` (a log scale keeps the unknown well conditioned).
    Scale,
}

/// The result of one fit.
pub(super) struct Fit {
    pub(super) base: Transform,
    pub(super) tool: Transform,
    pub(super) extra: f64,
    pub(super) cost: f64,
    pub(super) residual: PoseDifference,
}

/// Fits `T_base FK_B'(q) T_tool` to the targets `FK_A(q)`.
pub(super) struct Fitter<'a> {
    pub(super) model: &'a Model,
    pub(super) qs: &'a [Vec<f64>],
    pub(super) targets: &'a [Transform],
}

impl Fitter<'_> {
    /// `FK_B` of the variant at every sample, before base and tool.
    pub(super) fn poses(&self, variant: &Variant, extra: f64) -> Vec<Transform> {
        let mut data = Data::new(self.model);
        let mut q_b = vec![0.0; self.model.dof()];
        self.qs
            .iter()
            .map(|q| {
                q_b.copy_from_slice(q);
                match *variant {
                    Variant::Offset(i) => q_b[i] += extra,
                    Variant::Flip(i) => q_b[i] = extra - q[i],
                    Variant::Plain | Variant::Scale => {}
                }
                let mut pose = *forward_kinematics(self.model, &mut data, &q_b);
                if *variant == Variant::Scale {
                    pose.translation *= extra.exp();
                }
                pose
            })
            .collect()
    }

    /// The closed-form guess of base and tool for the poses of B.
    pub(super) fn initial_guess(&self, poses: &[Transform]) -> (Transform, Transform) {
        // R_A = R_b R_B R_t, so R_Ak R_Al^T = R_b (R_Bk R_Bl^T) R_b^T: the rotation vectors of
        // the relative motions are related by R_b alone (Kabsch).
        let mut h = Mat3::zeros();
        for k in 1..poses.len() {
            let a = rotation_log(&(self.targets[k].rotation * self.targets[k - 1].rotation.transpose()));
            let b = rotation_log(&(poses[k].rotation * poses[k - 1].rotation.transpose()));
            h += a * b.transpose();
        }
        let r_base = if h.norm() > 0.0 {
            nearest_rotation(&h)
        } else {
            Mat3::identity()
        };
        let mut sum = Mat3::zeros();
        for (target, pose) in self.targets.iter().zip(poses) {
            sum += pose.rotation.transpose() * r_base.transpose() * target.rotation;
        }
        let r_tool = nearest_rotation(&sum);
        // p_A = p_b + R_b R_B p_t + R_b p_B: linear in (p_b, p_t).
        let mut normal = nalgebra::Matrix6::<f64>::zeros();
        let mut rhs = nalgebra::Vector6::<f64>::zeros();
        for (target, pose) in self.targets.iter().zip(poses) {
            let mut rows = nalgebra::Matrix3x6::<f64>::zeros();
            rows.fixed_view_mut::<3, 3>(0, 0).copy_from(&Mat3::identity());
            rows.fixed_view_mut::<3, 3>(0, 3)
                .copy_from(&(r_base * pose.rotation));
            normal += rows.transpose() * rows;
            rhs += rows.transpose() * (target.translation - r_base * pose.translation);
        }
        let solution = normal
            .pseudo_inverse(1e-12)
            .map(|inverse| inverse * rhs)
            .unwrap_or_else(|_| nalgebra::Vector6::zeros());
        (
            Transform {
                rotation: r_base,
                translation: Vec3::new(solution[0], solution[1], solution[2]),
            },
            Transform {
                rotation: r_tool,
                translation: Vec3::new(solution[3], solution[4], solution[5]),
            },
        )
    }

    /// The residual vector: per sample, the position error (m) and the orientation error
    /// (rad, rotation vector in A's base axes).
    pub(super) fn residuals(&self, poses: &[Transform], base: &Transform, tool: &Transform, out: &mut VecN) {
        for (k, (target, pose)) in self.targets.iter().zip(poses).enumerate() {
            let predicted = base.compose(pose).compose(tool);
            let dp = target.translation - predicted.translation;
            let dr = rotation_log(&(target.rotation * predicted.rotation.transpose()));
            out.fixed_rows_mut::<3>(6 * k).copy_from(&dp);
            out.fixed_rows_mut::<3>(6 * k + 3).copy_from(&dr);
        }
    }

    /// Base, tool and the variant's unknown by Levenberg-Marquardt from a closed-form
    /// guess (the variant's unknown from `start`, or 0; the scale from the spread of the
    /// TCP positions).
    pub(super) fn fit(&self, variant: &Variant, start: Option<f64>) -> Fit {
        let extra0 = match (variant, start) {
            (_, Some(value)) => value,
            (Variant::Scale, None) => self.log_scale_guess(),
            _ => 0.0,
        };
        let has_extra = *variant != Variant::Plain;
        let unknowns = if has_extra { 13 } else { 12 };
        let mut poses = self.poses(variant, extra0);
        let (mut base, mut tool) = self.initial_guess(&poses);
        let mut extra = extra0;
        let rows = 6 * self.targets.len();
        let mut r = VecN::zeros(rows);
        self.residuals(&poses, &base, &tool, &mut r);
        let mut cost = r.norm_squared();
        let mut jacobian = MatN::zeros(rows, unknowns);
        let (mut plus, mut minus, mut trial) = (VecN::zeros(rows), VecN::zeros(rows), VecN::zeros(rows));
        let mut lambda = 1e-3;
        for _ in 0..100 {
            self.jacobian(&poses, &base, &tool, &mut jacobian);
            if has_extra {
                // The variant's unknown by central differences.
                let step = 1e-6;
                for (sign, out) in [(1.0, &mut plus), (-1.0, &mut minus)] {
                    self.residuals(&self.poses(variant, extra + sign * step), &base, &tool, out);
                }
                jacobian.set_column(12, &((&plus - &minus) / (2.0 * step)));
            }
            let jtj = jacobian.transpose() * &jacobian;
            let jtr = jacobian.transpose() * &r;
            let mut improved = false;
            while lambda < 1e12 {
                let mut damped = jtj.clone();
                for d in 0..unknowns {
                    damped[(d, d)] += lambda * (jtj[(d, d)] + 1e-12);
                }
                let Some(delta) = damped.cholesky().map(|c| c.solve(&(-&jtr))) else {
                    lambda *= 10.0;
                    continue;
                };
                let mut full = [0.0; 13];
                full[..unknowns].copy_from_slice(delta.as_slice());
                let (b, t, e) = apply(&base, &tool, extra, &full);
                let trial_poses = if has_extra {
                    self.poses(variant, e)
                } else {
                    poses.clone()
                };
                self.residuals(&trial_poses, &b, &t, &mut trial);
                let trial_cost = trial.norm_squared();
                if trial_cost < cost {
                    let converged = cost - trial_cost <= 1e-12 * cost;
                    (base, tool, extra, poses, cost) = (b, t, e, trial_poses, trial_cost);
                    std::mem::swap(&mut r, &mut trial);
                    lambda = (lambda / 5.0).max(1e-12);
                    improved = !converged;
                    break;
                }
                lambda *= 4.0;
            }
            if !improved || cost < 1e-28 {
                break;
            }
        }
        let residual = difference(self.qs, self.targets, &poses, &base, &tool);
        Fit {
            base,
            tool,
            extra,
            cost,
            residual,
        }
    }

    /// The residuals' derivatives by the base and tool steps of [`apply`], to first order
    /// in the orientation error (Gauss-Newton's usual approximation, exact at a zero
    /// residual): for the prediction `(R, p) = T_base P T_tool`,
    /// `d(dp) = [p - p_b]x w_b - v_b - R_b R_P v_t` and `d(dr) = -w_b - R_b R_P w_t`.
    pub(super) fn jacobian(&self, poses: &[Transform], base: &Transform, tool: &Transform, out: &mut MatN) {
        for (k, pose) in poses.iter().enumerate() {
            let placed = base.compose(pose);
            let p = placed.compose(tool).translation;
            let lever = crate::math::skew(&(p - base.translation));
            let r = placed.rotation;
            let mut block = out.fixed_view_mut::<6, 12>(6 * k, 0);
            block.fill(0.0);
            block.fixed_view_mut::<3, 3>(0, 0).copy_from(&lever);
            block.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-Mat3::identity()));
            block.fixed_view_mut::<3, 3>(0, 9).copy_from(&(-r));
            block.fixed_view_mut::<3, 3>(3, 0).copy_from(&(-Mat3::identity()));
            block.fixed_view_mut::<3, 3>(3, 6).copy_from(&(-r));
        }
    }

    /// `ln(spread of A's TCP positions / spread of B's)`: the scale guess.
    pub(super) fn log_scale_guess(&self) -> f64 {
        let spread = |points: &mut dyn Iterator<Item = Vec3>| {
            let points: Vec<Vec3> = points.collect();
            let mean = points.iter().sum::<Vec3>() / points.len() as f64;
            points
                .iter()
                .map(|p| (p - mean).norm_squared())
                .sum::<f64>()
                .sqrt()
        };
        let a = spread(&mut self.targets.iter().map(|t| t.translation));
        let b = spread(&mut self.poses(&Variant::Plain, 0.0).iter().map(|t| t.translation));
        if a > 0.0 && b > 0.0 {
            (a / b).ln()
        } else {
            0.0
        }
    }

    /// The fits with one more unknown, reported where they explain most of what the
    /// alignment leaves, best first.
    pub(super) fn hints(&self, aligned: &Fit) -> Vec<Hint> {
        // Nothing to explain once the residual is at round-off.
        if aligned.residual.rms_position_m < 1e-9 && aligned.residual.rms_orientation_rad < 1e-9 {
            return Vec::new();
        }
        let explains = |fit: &Fit| fit.cost < 0.0625 * aligned.cost;
        let mut hints = Vec::new();
        let half_turns = [0.0, 0.5, 1.0, -0.5];
        for i in 0..self.model.dof() {
            let kind = self.model.joints()[i].kind;
            for variant in [Variant::Offset(i), Variant::Flip(i)] {
                // Several starts: an offset of a quarter or half turn is beyond the reach of
                // a local fit from zero.
                let starts: Vec<f64> = match kind {
                    JointKind::Revolute => half_turns.iter().map(|h| h * std::f64::consts::PI).collect(),
                    JointKind::Prismatic => vec![0.0],
                };
                let best = starts
                    .into_iter()
                    .map(|s| self.fit(&variant, Some(s)))
                    .min_by(|x, y| x.cost.total_cmp(&y.cost))
                    .expect("at least one start");
                if !explains(&best) {
                    continue;
                }
                let unit = kind.position_unit();
                let value = match kind {
                    JointKind::Revolute => wrap_angle(best.extra),
                    JointKind::Prismatic => best.extra,
                };
                let (kind, message) = match variant {
                    Variant::Offset(_) => (
                        HintKind::JointOffset,
                        format!(
                            "joint {}: B's zero is A's {value:.6} {unit}{}: with q_B = q_A + ({value:.6}) the residual falls to {:.3e} m, {:.3e} rad",
                            i + 1,
                            degrees(kind, value),
                            best.residual.max_position_m,
                            best.residual.max_orientation_rad
                        ),
                    ),
                    _ => (
                        HintKind::FlippedAxis,
                        format!(
                            "joint {}: B's axis points the other way: with q_B = ({value:.6}) - q_A the residual falls to {:.3e} m, {:.3e} rad",
                            i + 1,
                            best.residual.max_position_m,
                            best.residual.max_orientation_rad
                        ),
                    ),
                };
                hints.push((
                    best.cost,
                    Hint {
                        kind,
                        joint: Some(i + 1),
                        value,
                        residual: best.residual,
                        message,
                    },
                ));
            }
        }
        let scaled = self.fit(&Variant::Scale, None);
        if explains(&scaled) {
            let s = scaled.extra.exp();
            let units = if (s / 1e-3 - 1.0).abs() < 0.05 {
                ": B's lengths look like millimetres where A's are metres"
            } else if (s / 1e3 - 1.0).abs() < 0.05 {
                ": B's lengths look like metres where A's are millimetres"
            } else {
                ""
            };
            hints.push((
                scaled.cost,
                Hint {
                    kind: HintKind::LengthScale,
                    joint: None,
                    value: s,
                    message: format!(
                    "B's lengths times {s:.6} match A's{units}: the residual falls to {:.3e} m, {:.3e} rad",
                    scaled.residual.max_position_m, scaled.residual.max_orientation_rad
                ),
                    residual: scaled.residual,
                },
            ));
        }
        // The best explanation first.
        hints.sort_by(|x, y| x.0.total_cmp(&y.0));
        hints.into_iter().map(|(_, hint)| hint).collect()
    }
}

/// Base, tool and extra after a step `delta` = (base rotation, base translation, tool
/// rotation, tool translation, extra): rotations are updated on the left by `exp`.
pub(super) fn apply(
    base: &Transform,
    tool: &Transform,
    extra: f64,
    delta: &[f64; 13],
) -> (Transform, Transform, f64) {
    let v = |k: usize| Vec3::new(delta[k], delta[k + 1], delta[k + 2]);
    (
        Transform {
            rotation: rotation_exp(&v(0)) * base.rotation,
            translation: base.translation + v(3),
        },
        Transform {
            rotation: rotation_exp(&v(6)) * tool.rotation,
            translation: tool.translation + v(9),
        },
        extra + delta[12],
    )
}

/// `angle` in `(-pi, pi]`.
pub(super) fn wrap_angle(angle: f64) -> f64 {
    use std::f64::consts::{PI, TAU};
    let wrapped = angle.rem_euclid(TAU);
    if wrapped > PI {
        wrapped - TAU
    } else {
        wrapped
    }
}

/// ` (x deg)` for a revolute joint.
fn degrees(kind: JointKind, value: f64) -> String {
    match kind {
        JointKind::Revolute => format!(" ({:.4} deg)", value.to_degrees()),
        JointKind::Prismatic => String::new(),
    }
}

/// `targets` against `base * poses * tool`, sample by sample.
pub(super) fn difference(
    qs: &[Vec<f64>],
    targets: &[Transform],
    poses: &[Transform],
    base: &Transform,
    tool: &Transform,
) -> PoseDifference {
    let (mut max_p, mut sum_p, mut max_r, mut sum_r, mut worst) = (0.0f64, 0.0, 0.0f64, 0.0, 0);
    for (k, (target, pose)) in targets.iter().zip(poses).enumerate() {
        let predicted = base.compose(pose).compose(tool);
        let dp = (target.translation - predicted.translation).norm();
        let dr = rotation_log(&(target.rotation * predicted.rotation.transpose())).norm();
        if dp > max_p {
            (max_p, worst) = (dp, k);
        }
        max_r = max_r.max(dr);
        sum_p += dp * dp;
        sum_r += dr * dr;
    }
    let count = targets.len() as f64;
    PoseDifference {
        max_position_m: max_p,
        rms_position_m: (sum_p / count).sqrt(),
        max_orientation_rad: max_r,
        rms_orientation_rad: (sum_r / count).sqrt(),
        worst_q: qs[worst].clone(),
    }
}
