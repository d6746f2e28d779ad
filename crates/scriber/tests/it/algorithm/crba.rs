//! The mass matrix: symmetric positive definite, its columns are inverse dynamics of unit
//! accelerations, and `qd^T M qd / 2` is the kinetic energy summed over the bodies.

use crate::common::physics::{
    angular_rate, assert_close, described_bodies, kinetic_energy, shifted, unit, Scales, FINITE_DIFFERENCE,
    H, ROUND_OFF,
};
use crate::common::robots::all_models;
use crate::common::strategies::Draws;
use scriber::algorithm;
use scriber::{Data, Model};

/// Test 3/4: `M(q)` symmetric positive definite, and column `j` is `rnea(q, 0, e_j, 0) - g`.
pub(super) fn check_mass_matrix(model: &Model, q: &[f64]) {
    let mut data = Data::new(model);
    let n = model.dof();
    let scales = Scales::of(model);
    let m = algorithm::mass_matrix(model, &mut data, q).clone();
    assert_eq!(
        m,
        m.transpose(),
        "{}: M(q) must be exactly symmetric",
        model.name()
    );
    assert!(
        m.clone().cholesky().is_some(),
        "{}: M(q) is not positive definite at q = {q:?}: {m}",
        model.name()
    );
    let smallest = m.clone().symmetric_eigen().eigenvalues.min();
    assert!(
        smallest > 0.0,
        "{}: smallest eigenvalue of M(q) is {smallest:e}",
        model.name()
    );
    let g = algorithm::gravity(model, &mut data, q).clone();
    let zeros = vec![0.0; n];
    for j in 0..n {
        let tau = algorithm::rnea(model, &mut data, q, &zeros, &unit(n, j), &[0.0; 6]).clone();
        let column = tau - &g;
        assert_close(
            &format!(
                "{}: M e_{} vs rnea(q, 0, e_j, 0) - g(q) at q = {q:?}",
                model.name(),
                j + 1
            ),
            column.as_slice(),
            m.column(j).as_slice(),
            ROUND_OFF * (scales.inertia + scales.gravity),
        );
    }
}

/// Test 4: `qd^T M qd / 2` equals the kinetic energy summed over the bodies of the DH
/// description (links and tool, see [`described_bodies`]),
/// `sum_k m_k |v_k|^2 / 2 + w_k^T I_k w_k / 2`, with the centre-of-mass velocities `v_k` and
/// angular velocities `w_k` taken by central differences of forward kinematics along `qd`.
pub(super) fn check_kinetic_energy_of_bodies(model: &Model, q: &[f64], qd: &[f64]) {
    let mut data = Data::new(model);
    let t_matrix = kinetic_energy(model, &mut data, q, qd);
    let at_q = described_bodies(model, &mut data, q);
    let plus = described_bodies(model, &mut data, &shifted(q, qd, H));
    let minus = described_bodies(model, &mut data, &shifted(q, qd, -H));
    let mut t_bodies = 0.0;
    for ((body, p), m) in at_q.iter().zip(&plus).zip(&minus) {
        let v = (p.base_from_frame.transform_point(&body.com) - m.base_from_frame.transform_point(&body.com))
            / (2.0 * H);
        let w = angular_rate(&p.base_from_frame.rotation, &m.base_from_frame.rotation, H);
        let r = body.base_from_frame.rotation;
        let inertia = r * body.inertia * r.transpose();
        t_bodies += 0.5 * body.mass * v.norm_squared() + 0.5 * w.dot(&(inertia * w));
    }
    // Velocities carry the relative finite-difference error; the energy is quadratic in them.
    let speed: f64 = qd.iter().map(|x| x.abs()).sum();
    let tol = FINITE_DIFFERENCE * Scales::of(model).inertia * speed * speed;
    assert_close(
        &format!(
            "{}: qd^T M qd / 2 vs sum of body energies at q = {q:?}",
            model.name()
        ),
        &[t_matrix],
        &[t_bodies],
        tol,
    );
}

#[test]
fn mass_matrix_is_symmetric_positive_definite_and_matches_rnea_columns() {
    let mut rng = Draws::seeded(4);
    for model in all_models() {
        for _ in 0..10 {
            let q = rng.q(&model);
            check_mass_matrix(&model, &q);
        }
    }
}

#[test]
fn kinetic_energy_from_mass_matrix_equals_sum_over_bodies() {
    let mut rng = Draws::seeded(6);
    for model in all_models() {
        for _ in 0..10 {
            let q = rng.q(&model);
            let qd = rng.vector(model.dof(), 1.5);
            check_kinetic_energy_of_bodies(&model, &q, &qd);
        }
    }
}
