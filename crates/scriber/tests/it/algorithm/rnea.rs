//! Inverse dynamics: `rnea = M qdd + nle - J^T F`, the velocity terms against the Christoffel
//! symbols of the mass matrix, and the power balance along smooth trajectories.

use crate::common::physics::{
    assert_close, jacobian_as_matrix, kinetic_energy, max_abs, shifted, unit, Scales, FINITE_DIFFERENCE, H,
    ROUND_OFF,
};
use crate::common::robots::all_models;
use crate::common::strategies::{trajectory, Draws};
use scriber::algorithm;
use scriber::math::{MatN, VecN, Wrench};
use scriber::{Data, Model};

/// Test 3: `rnea(q, qd, qdd, F) = M qdd + nle(q, qd) - J^T F`, and the static torque is
/// `rnea(q, 0, 0, F)`.
pub(super) fn check_rnea_decomposition(model: &Model, q: &[f64], qd: &[f64], qdd: &[f64], wrench: &Wrench) {
    let mut data = Data::new(model);
    let n = model.dof();
    let m = algorithm::mass_matrix(model, &mut data, q).clone();
    let nle = algorithm::nonlinear_effects(model, &mut data, q, qd).clone();
    let j = jacobian_as_matrix(model, &mut data, q);
    let f = VecN::from_column_slice(wrench);
    let want = &m * VecN::from_column_slice(qdd) + &nle - j.transpose() * &f;
    let tau = algorithm::rnea(model, &mut data, q, qd, qdd, wrench).clone();
    let scale = n as f64 * m.abs().max() * max_abs(qdd.iter().copied())
        + nle.amax()
        + 6.0 * j.abs().max() * max_abs(wrench.iter().copied())
        + Scales::of(model).gravity;
    assert_close(
        &format!(
            "{}: rnea vs M qdd + nle - J^T F at q = {q:?}, qd = {qd:?}",
            model.name()
        ),
        tau.as_slice(),
        want.as_slice(),
        ROUND_OFF * scale,
    );
    let zeros = vec![0.0; n];
    let static_rnea = algorithm::rnea(model, &mut data, q, &zeros, &zeros, wrench).clone();
    let static_torque = algorithm::static_torque(model, &mut data, q, wrench).clone();
    assert_close(
        &format!("{}: static_torque vs rnea(q, 0, 0, F)", model.name()),
        static_torque.as_slice(),
        static_rnea.as_slice(),
        ROUND_OFF * scale,
    );
}

/// Test 3/4: the velocity terms `nle(q, qd) - g(q)` equal the Christoffel form built from
/// central differences of `M(q)`: `c_i = sum_jk (dM_ij/dq_k - dM_jk/dq_i / 2) qd_j qd_k`.
pub(super) fn check_coriolis_christoffel(model: &Model, q: &[f64], qd: &[f64]) {
    let mut data = Data::new(model);
    let n = model.dof();
    let scales = Scales::of(model);
    let dm: Vec<MatN> = (0..n)
        .map(|k| {
            let e = unit(n, k);
            let plus = algorithm::mass_matrix(model, &mut data, &shifted(q, &e, H)).clone();
            let minus = algorithm::mass_matrix(model, &mut data, &shifted(q, &e, -H)).clone();
            (plus - minus) / (2.0 * H)
        })
        .collect();
    let want: Vec<f64> = (0..n)
        .map(|i| {
            let mut c = 0.0;
            for j in 0..n {
                for k in 0..n {
                    c += (dm[k][(i, j)] - 0.5 * dm[i][(j, k)]) * qd[j] * qd[k];
                }
            }
            c
        })
        .collect();
    let g = algorithm::gravity(model, &mut data, q).clone();
    let c = algorithm::nonlinear_effects(model, &mut data, q, qd).clone() - g;
    // Each dM entry carries the finite-difference error `FINITE_DIFFERENCE * inertia`; the
    // sum weights it by at most `(sum |qd|)^2`.
    let speed: f64 = qd.iter().map(|x| x.abs()).sum();
    let tol = FINITE_DIFFERENCE * scales.inertia * speed * speed + ROUND_OFF * scales.gravity;
    assert_close(
        &format!(
            "{}: C(q, qd) qd vs Christoffel symbols of M at q = {q:?}, qd = {qd:?}",
            model.name()
        ),
        c.as_slice(),
        &want,
        tol,
    );
}

/// Test 4: power balance along a trajectory, `qd . (tau - g) = dT/dt` without wrench, with
/// `dT/dt` by central differences in time of `T(q(t), qd(t))`.
pub(super) fn check_power_balance(model: &Model, rng: &mut Draws) {
    let mut data = Data::new(model);
    let path = rng.draw(trajectory(model));
    // T is bounded by `inertia * speed^2 / 2`; each time derivative brings at most a factor of
    // `2 * max_frequency` (T is quadratic in the trajectory), so `|T'''| <= (2 w)^3 T_max` and
    // the central difference is good to `FINITE_DIFFERENCE * (1 + 2 w)^3 * T_max`.
    let energy = 0.5 * Scales::of(model).inertia * path.speed().powi(2);
    let tol = FINITE_DIFFERENCE * (1.0 + 2.0 * path.max_frequency()).powi(3) * energy;
    for step in 0..8 {
        let t = 0.37 * step as f64;
        let (q, qd, qdd) = (path.q(t), path.qd(t), path.qdd(t));
        let tau = algorithm::rnea(model, &mut data, &q, &qd, &qdd, &[0.0; 6]).clone();
        let g = algorithm::gravity(model, &mut data, &q).clone();
        let power = VecN::from_column_slice(&qd).dot(&(tau - g));
        let t_plus = kinetic_energy(model, &mut data, &path.q(t + H), &path.qd(t + H));
        let t_minus = kinetic_energy(model, &mut data, &path.q(t - H), &path.qd(t - H));
        let rate = (t_plus - t_minus) / (2.0 * H);
        assert_close(
            &format!("{}: qd . (tau - g) vs dT/dt at t = {t} s", model.name()),
            &[power],
            &[rate],
            tol,
        );
    }
}

#[test]
fn rnea_is_mass_matrix_plus_nonlinear_effects_minus_jacobian_transpose_wrench() {
    let mut rng = Draws::seeded(3);
    for model in all_models() {
        for _ in 0..10 {
            let q = rng.q(&model);
            let qd = rng.vector(model.dof(), 2.0);
            let qdd = rng.vector(model.dof(), 4.0);
            let wrench = rng.wrench();
            check_rnea_decomposition(&model, &q, &qd, &qdd, &wrench);
        }
    }
}

#[test]
fn velocity_terms_match_christoffel_symbols_of_the_mass_matrix() {
    let mut rng = Draws::seeded(5);
    for model in all_models() {
        for _ in 0..4 {
            let q = rng.q(&model);
            let qd = rng.vector(model.dof(), 1.5);
            check_coriolis_christoffel(&model, &q, &qd);
        }
    }
}

#[test]
fn power_balance_along_smooth_trajectories() {
    let mut rng = Draws::seeded(7);
    for model in all_models() {
        for _ in 0..3 {
            check_power_balance(&model, &mut rng);
        }
    }
}
