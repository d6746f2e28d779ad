//! The damped least-squares solve of `J qd = xd` that inverse kinematics and the
//! path-following integrators share: minimum norm at a singularity, variable damping near
//! one, and a Cholesky fast path along a path.

use crate::math::Jacobian;
use nalgebra::{DMatrix, DVector, Matrix6, Vector6};

/// Settings of the damped least-squares solve of `J qd = xd`.
///
/// With the singular value decomposition `J = U S V^T`, the solve is
/// `qd = sum_i v_i (u_i . xd) s_i / (s_i^2 + lambda_i^2)` over the singular values
/// `s_i > cutoff * s_max`; smaller ones count as exact rank loss and are left out, which
/// makes the result the **minimum-norm** solution at a singularity (no motion along
/// directions the task does not fix). Near-singular directions, `s_i < singular_threshold`,
/// are damped with `lambda_i^2 = damping^2 (1 - (s_i / singular_threshold)^2)` (Nakamura and
/// Hanafusa's variable damping, applied direction by direction), which bounds joint rates
/// at the price of a tracking error; well-conditioned directions are solved exactly.
///
/// Computed from the eigen-decomposition of the smaller Gram matrix (`J J^T` or `J^T J`).
/// Along a path the decomposition is rarely needed: when the directions lost at the previous
/// solve are still lost (`|J J^T u| <= cutoff^2 tr(J J^T)`) and a Cholesky factorisation
/// proves every other singular value above `singular_threshold`, the same result comes
/// from one Cholesky solve with those directions deflated.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DampedSolve {
    /// Relative cutoff below which a singular value counts as zero, default `1e-7` (the
    /// Gram matrix resolves singular values down to about `1e-8` of the largest).
    pub cutoff: f64,
    /// Singular value below which damping starts, default `1e-3` (m/rad).
    pub singular_threshold: f64,
    /// Largest damping `lambda_max`, default `0.01`.
    pub damping: f64,
}

impl Default for DampedSolve {
    fn default() -> Self {
        DampedSolve {
            cutoff: 1e-7,
            singular_threshold: 1e-3,
            damping: 0.01,
        }
    }
}

/// Result of one damped solve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SolveInfo {
    /// Smallest singular value of `J` (of its `min(6, n)` largest), m/rad; zero when `J`
    /// has lost rank.
    pub sigma_min: f64,
    /// Number of singular values above the cutoff.
    pub rank: usize,
    /// `sqrt(det(J J^T))` (product of the singular values).
    pub manipulability: f64,
}

/// Scratch for [`DampedSolve::solve`], sized once from the number of joints; it also
/// remembers what the last solve found, to start the next one from.
#[derive(Debug, Clone)]
pub struct SolveScratch {
    gram_small: DMatrix<f64>,
    lost: [Vector6<f64>; 6],
    lost_count: usize,
    smallest: Vector6<f64>,
    /// Whether `lost` and `smallest` hold anything yet.
    warm: bool,
    /// How many solves took the fast path (for tests and curiosity).
    fast_solves: usize,
}

impl SolveScratch {
    /// How many solves so far were settled without an eigen-decomposition.
    pub fn fast_solves(&self) -> usize {
        self.fast_solves
    }

    /// Scratch for an arm of `dof` joints.
    pub fn new(dof: usize) -> Self {
        SolveScratch {
            gram_small: DMatrix::zeros(dof.min(6), dof.min(6)),
            lost: [Vector6::zeros(); 6],
            lost_count: 0,
            smallest: Vector6::repeat(1.0 / 6f64.sqrt()),
            warm: false,
            fast_solves: 0,
        }
    }
}

impl DampedSolve {
    /// Solves `J qd = xd` (see the type's docs); writes `qd` (one value a joint).
    pub fn solve(
        &self,
        jacobian: &Jacobian,
        xd: &Vector6<f64>,
        qd: &mut [f64],
        scratch: &mut SolveScratch,
    ) -> SolveInfo {
        let n = jacobian.ncols();
        if n < 6 {
            return self.solve_few_joints(jacobian, xd, qd, scratch);
        }
        // J J^T = U S^2 U^T; qd = J^T y.
        let mut gram = Matrix6::zeros();
        for column in jacobian.column_iter() {
            let column: Vector6<f64> = column.into_owned();
            gram += column * column.transpose();
        }
        let (y, info) = match self.deflated_solve(&gram, xd, scratch) {
            Some(found) => {
                scratch.fast_solves += 1;
                found
            }
            None => self.eigen_solve(&gram, xd, scratch),
        };
        for (i, out) in qd.iter_mut().enumerate() {
            *out = jacobian.column(i).dot(&y);
        }
        info
    }

    /// Solves `J qd = xd` and adds the null-space motion of `z`:
    /// `qd = J^+ xd + (I - J^+ J) z`, computed as `J^+ (xd - J z) + z` (one solve; see
    /// [`redundancy`](crate::task::redundancy)). With `z = 0` it is [`DampedSolve::solve`].
    pub fn solve_with_null_space(
        &self,
        jacobian: &Jacobian,
        xd: &Vector6<f64>,
        z: &[f64],
        qd: &mut [f64],
        scratch: &mut SolveScratch,
    ) -> SolveInfo {
        let mut rhs = *xd;
        for (column, zi) in jacobian.column_iter().zip(z) {
            rhs -= column * *zi;
        }
        let info = self.solve(jacobian, &rhs, qd, scratch);
        for (out, zi) in qd.iter_mut().zip(z) {
            *out += zi;
        }
        info
    }

    /// The fast path: `y = (G + t sum u u^T)^-1 (xd - sum u (u . xd))` over the directions
    /// `u` lost at the previous solve, when they are still lost and every other eigenvalue
    /// of `G` is provably above `singular_threshold^2`. `None` when that cannot be shown.
    fn deflated_solve(
        &self,
        gram: &Matrix6<f64>,
        xd: &Vector6<f64>,
        scratch: &mut SolveScratch,
    ) -> Option<(Vector6<f64>, SolveInfo)> {
        if !scratch.warm {
            return None;
        }
        let trace = gram.trace();
        if trace.is_nan() || trace <= 0.0 {
            return None;
        }
        let lost_level = self.cutoff * self.cutoff * trace;
        let count = scratch.lost_count;
        if count > 0 {
            // The lost directions turn as the arm moves: follow them by two steps of inverse
            // iteration on G + eps I (each shrinks the error by eps / (smallest kept
            // eigenvalue)), then re-orthonormalise.
            let shifted = Cholesky6::new(&(gram + Matrix6::identity() * (1e-10 * trace)))?;
            for _ in 0..2 {
                for k in 0..count {
                    let mut u = shifted.solve(&scratch.lost[k]);
                    for previous in &scratch.lost[..k] {
                        u -= previous * previous.dot(&u);
                    }
                    let norm = u.norm();
                    if !norm.is_finite() || norm <= 0.0 {
                        return None;
                    }
                    scratch.lost[k] = u / norm;
                }
            }
        }
        let mut deflated = *gram;
        let mut rhs = *xd;
        for u in &scratch.lost[..count] {
            if (gram * u).norm() > lost_level {
                return None;
            }
            deflated += u * u.transpose() * trace;
            rhs -= u * u.dot(xd);
        }
        let threshold2 = self.singular_threshold * self.singular_threshold;
        if trace <= threshold2 {
            return None;
        }
        // Positive definite after the shift: every remaining eigenvalue exceeds threshold^2.
        Cholesky6::new(&(deflated - Matrix6::identity() * threshold2))?;
        let factor = Cholesky6::new(&deflated)?;
        let y = factor.solve(&rhs);
        if scratch.lost_count > 0 {
            return Some((
                y,
                SolveInfo {
                    sigma_min: 0.0,
                    rank: 6 - scratch.lost_count,
                    manipulability: 0.0,
                },
            ));
        }
        // Full rank: the smallest eigenvalue by inverse iteration from the last one's vector,
        // accepted when its residual shows it converged.
        let mut x = scratch.smallest;
        let mut rho = f64::NAN;
        for iteration in 0..12 {
            x = factor.solve(&x);
            let norm = x.norm();
            if !norm.is_finite() || norm <= 0.0 {
                return None;
            }
            x /= norm;
            let gx = gram * x;
            rho = x.dot(&gx);
            // Some eigenvalue lies within |G x - rho x| of rho (and, from inverse iteration on
            // a positive definite matrix, it is the smallest).
            if iteration >= 1 && (gx - x * rho).norm() <= 1e-6 * rho {
                break;
            }
            if iteration == 11 {
                return None;
            }
        }
        scratch.smallest = x;
        let determinant_root = factor.determinant_root();
        Some((
            y,
            SolveInfo {
                sigma_min: rho.max(0.0).sqrt(),
                rank: 6,
                manipulability: determinant_root.abs(),
            },
        ))
    }

    /// The general path, by the eigen-decomposition of `G`; refreshes the scratch's memory.
    fn eigen_solve(
        &self,
        gram: &Matrix6<f64>,
        xd: &Vector6<f64>,
        scratch: &mut SolveScratch,
    ) -> (Vector6<f64>, SolveInfo) {
        let eigen = gram.symmetric_eigen();
        let (info, sigma_max) = self.info(eigen.eigenvalues.as_slice());
        let mut y = Vector6::zeros();
        scratch.lost_count = 0;
        let mut smallest = (f64::INFINITY, 0);
        for i in 0..6 {
            let u = eigen.eigenvectors.column(i);
            let weight = self.weight(eigen.eigenvalues[i], sigma_max);
            if weight == 0.0 {
                scratch.lost[scratch.lost_count] = u.into_owned();
                scratch.lost_count += 1;
            } else if eigen.eigenvalues[i] < smallest.0 {
                smallest = (eigen.eigenvalues[i], i);
            }
            y += u * (u.dot(xd) * weight);
        }
        scratch.smallest = eigen.eigenvectors.column(smallest.1).into_owned();
        scratch.warm = true;
        (y, info)
    }

    /// Fewer joints than task rows: `J^T J = V S^2 V^T`, `qd = sum_i v_i (v_i . J^T xd) w_i`.
    fn solve_few_joints(
        &self,
        jacobian: &Jacobian,
        xd: &Vector6<f64>,
        qd: &mut [f64],
        scratch: &mut SolveScratch,
    ) -> SolveInfo {
        let n = jacobian.ncols();
        let g = &mut scratch.gram_small;
        g.gemm_tr(1.0, jacobian, jacobian, 0.0);
        let eigen = g.clone().symmetric_eigen();
        let (info, sigma_max) = self.info(eigen.eigenvalues.as_slice());
        let rhs: DVector<f64> = jacobian.tr_mul(xd);
        qd.fill(0.0);
        for i in 0..n {
            let v = eigen.eigenvectors.column(i);
            let scale = v.dot(&rhs) * self.weight(eigen.eigenvalues[i], sigma_max);
            for (out, vk) in qd.iter_mut().zip(v.iter()) {
                *out += vk * scale;
            }
        }
        info
    }

    /// `1 / (s^2 + lambda^2)` for the eigenvalue `s^2` of the Gram matrix, 0 below the cutoff.
    fn weight(&self, eigenvalue: f64, sigma_max: f64) -> f64 {
        let sigma = eigenvalue.max(0.0).sqrt();
        if sigma <= self.cutoff * sigma_max || sigma == 0.0 {
            return 0.0;
        }
        let mut lambda2 = 0.0;
        if sigma < self.singular_threshold {
            let ratio = sigma / self.singular_threshold;
            lambda2 = self.damping * self.damping * (1.0 - ratio * ratio);
        }
        1.0 / (sigma * sigma + lambda2)
    }

    /// The solve's report, and the largest singular value, from the Gram eigenvalues.
    fn info(&self, eigenvalues: &[f64]) -> (SolveInfo, f64) {
        let mut buffer = [0.0; 6];
        let sigma = &mut buffer[..eigenvalues.len()];
        for (s, e) in sigma.iter_mut().zip(eigenvalues) {
            *s = e.max(0.0).sqrt();
        }
        let sigma_max = sigma.iter().copied().fold(0.0, f64::max);
        let raw_min = sigma.iter().copied().fold(f64::INFINITY, f64::min);
        let rank = sigma
            .iter()
            .filter(|&&s| s > self.cutoff * sigma_max && s > 0.0)
            .count();
        // Round-off leaves ~1e-8 of the largest where the rank is lost; report it as zero.
        let lost = rank < sigma.len();
        let info = SolveInfo {
            sigma_min: if lost { 0.0 } else { raw_min },
            rank,
            manipulability: if lost { 0.0 } else { sigma.iter().product() },
        };
        (info, sigma_max)
    }
}

/// Cholesky factorisation `A = L L^T` of a symmetric positive definite 6x6 matrix, written
/// out for the hot loop (the general one costs several times more at this size).
struct Cholesky6 {
    l: [[f64; 6]; 6],
}

#[allow(clippy::needless_range_loop)] // the textbook index form reads best here
impl Cholesky6 {
    /// `None` unless `a` is (numerically) positive definite.
    #[inline]
    fn new(a: &Matrix6<f64>) -> Option<Cholesky6> {
        let mut l = [[0.0; 6]; 6];
        for j in 0..6 {
            let mut d = a[(j, j)];
            for k in 0..j {
                d -= l[j][k] * l[j][k];
            }
            if d <= 0.0 || d.is_nan() {
                return None;
            }
            let d = d.sqrt();
            l[j][j] = d;
            for i in j + 1..6 {
                let mut v = a[(i, j)];
                for k in 0..j {
                    v -= l[i][k] * l[j][k];
                }
                l[i][j] = v / d;
            }
        }
        Some(Cholesky6 { l })
    }

    /// `A^-1 b`.
    #[inline]
    fn solve(&self, b: &Vector6<f64>) -> Vector6<f64> {
        let l = &self.l;
        let mut y = [0.0; 6];
        for i in 0..6 {
            let mut v = b[i];
            for k in 0..i {
                v -= l[i][k] * y[k];
            }
            y[i] = v / l[i][i];
        }
        for i in (0..6).rev() {
            let mut v = y[i];
            for k in i + 1..6 {
                v -= l[k][i] * y[k];
            }
            y[i] = v / l[i][i];
        }
        Vector6::from(y)
    }

    /// `sqrt(det A)`, the product of the diagonal of `L`.
    fn determinant_root(&self) -> f64 {
        (0..6).map(|i| self.l[i][i]).product()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::catalog;
    use crate::{algorithm, Data};

    #[test]
    fn damped_solve_is_the_minimum_norm_solution_at_a_singularity() {
        // Report start: rank 5. The solve must give J qd = xd (xd in the range) with qd
        // orthogonal to the null space.
        let model = catalog::load("ur3-report").unwrap();
        let mut data = Data::new(&model);
        let q = [
            0.0,
            0.0,
            std::f64::consts::FRAC_PI_2,
            -std::f64::consts::FRAC_PI_2,
            0.0,
            0.0,
        ];
        let j = algorithm::jacobian(&model, &mut data, &q).clone();
        let xd = Vector6::new(0.0, -0.001, 0.0005, 0.0, 0.0, 0.0);
        let mut qd = vec![0.0; 6];
        let info = DampedSolve::default().solve(&j, &xd, &mut qd, &mut SolveScratch::new(6));
        assert!(
            info.sigma_min == 0.0 && info.rank == 5,
            "the start is singular: {info:?}"
        );
        let achieved = &j * nalgebra::DVector::from_column_slice(&qd);
        for r in 0..6 {
            assert!(
                (achieved[r] - xd[r]).abs() < 1e-12,
                "row {r}: {} vs {}",
                achieved[r],
                xd[r]
            );
        }
        let svd = j.clone().svd(false, true);
        let v_t = svd.v_t.unwrap();
        let null = v_t.row(5);
        let along: f64 = null.iter().zip(&qd).map(|(a, b)| a * b).sum();
        assert!(along.abs() < 1e-9, "component along the null space {along}");
    }

    /// The fast path must give what the eigen-decomposition gives: compare a solver that
    /// remembers the previous solve (fast path) with a fresh one (eigen path) along a
    /// sequence of nearby states, singular (the report's) and regular (a UR5e).
    #[test]
    fn warm_fast_path_equals_the_eigen_decomposition() {
        for (name, q0) in [
            (
                "ur3-report",
                [
                    0.0,
                    0.0,
                    std::f64::consts::FRAC_PI_2,
                    -std::f64::consts::FRAC_PI_2,
                    0.0,
                    0.0,
                ],
            ),
            ("ur5e", [0.3, -1.2, 1.4, -1.7, -1.4, 0.2]),
        ] {
            let model = catalog::load(name).unwrap();
            let mut data = Data::new(&model);
            let solve = DampedSolve::default();
            let mut warm = SolveScratch::new(6);
            let xd = Vector6::new(0.0, -0.0013, 0.0007, 0.0, 0.0, 0.0);
            for step in 0..50 {
                let mut q = q0;
                // Move within the plane of the report's parallel axes, so it stays singular.
                q[1] += 0.004 * step as f64;
                q[2] -= 0.003 * step as f64;
                let j = algorithm::jacobian(&model, &mut data, &q).clone();
                let (mut fast, mut exact) = (vec![0.0; 6], vec![0.0; 6]);
                let a = solve.solve(&j, &xd, &mut fast, &mut warm);
                let b = solve.solve(&j, &xd, &mut exact, &mut SolveScratch::new(6));
                assert_eq!(a.rank, b.rank, "{name} step {step}");
                for i in 0..6 {
                    assert!(
                        (fast[i] - exact[i]).abs() < 1e-10 * (1.0 + exact[i].abs()),
                        "{name} step {step} joint {i}: {} vs {}",
                        fast[i],
                        exact[i]
                    );
                }
                assert!(
                    (a.sigma_min - b.sigma_min).abs() < 1e-6 * (1e-12 + b.sigma_min),
                    "{name}: {a:?} vs {b:?}"
                );
                assert!(
                    (a.manipulability - b.manipulability).abs() < 1e-9 * (1e-12 + b.manipulability),
                    "{name}: {a:?} vs {b:?}"
                );
            }
            assert!(
                warm.fast_solves() >= 45,
                "{name}: only {} fast solves",
                warm.fast_solves()
            );
        }
    }
}
