//! The Jacobian against central differences of forward kinematics, and the TCP-axes Jacobian
//! against the base-axes one.

use crate::common::physics::{
    angular_rate, assert_close, jacobian_as_matrix, shifted, unit, Scales, FINITE_DIFFERENCE, H, ROUND_OFF,
};
use crate::common::robots::{all_models, puma, ur3};
use crate::common::strategies::Draws;
use proptest::prelude::*;
use scriber::algorithm;
use scriber::math::Vec3;
use scriber::{Data, Model};
use std::f64::consts::PI;

/// Test 1: every Jacobian column against central differences of forward kinematics, and the
/// TCP-axes Jacobian against `diag(R^T, R^T) J`.
pub(super) fn check_jacobian_fd(model: &Model, q: &[f64]) {
    let mut data = Data::new(model);
    let n = model.dof();
    let j = jacobian_as_matrix(model, &mut data, q);
    let rotation = data.base_from_tcp.rotation;
    let scale = Scales::of(model).length;
    for i in 0..n {
        let plus = *algorithm::forward_kinematics(model, &mut data, &shifted(q, &unit(n, i), H));
        let minus = *algorithm::forward_kinematics(model, &mut data, &shifted(q, &unit(n, i), -H));
        let v = (plus.translation - minus.translation) / (2.0 * H);
        let w = angular_rate(&plus.rotation, &minus.rotation, H);
        let fd = [v.x, v.y, v.z, w.x, w.y, w.z];
        let column: Vec<f64> = (0..6).map(|r| j[(r, i)]).collect();
        assert_close(
            &format!("{}: Jacobian column {} at q = {q:?}", model.name(), i + 1),
            &column,
            &fd,
            FINITE_DIFFERENCE * scale,
        );
    }
    // Same products in another order: round-off only.
    let tcp_axes = algorithm::jacobian_tcp_axes(model, &mut data, q).clone();
    for i in 0..n {
        let c = j.column(i);
        let v = rotation.transpose() * Vec3::new(c[0], c[1], c[2]);
        let w = rotation.transpose() * Vec3::new(c[3], c[4], c[5]);
        let want = [v.x, v.y, v.z, w.x, w.y, w.z];
        let got: Vec<f64> = tcp_axes.column(i).iter().copied().collect();
        assert_close(
            &format!("{}: TCP-axes Jacobian column {}", model.name(), i + 1),
            &got,
            &want,
            ROUND_OFF * scale,
        );
    }
}

proptest! {
    // No regression file: a failure prints its input, and the tree stays untouched.
    #![proptest_config(ProptestConfig { cases: 48, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn ur3_jacobian_matches_finite_differences(q in prop::array::uniform6(-PI..PI)) {
        check_jacobian_fd(ur3(), &q);
    }

    #[test]
    fn puma_jacobian_matches_finite_differences(q in prop::array::uniform6(-PI..PI)) {
        check_jacobian_fd(puma(), &q);
    }
}

#[test]
fn jacobian_matches_finite_differences_on_every_model() {
    let mut rng = Draws::seeded(1);
    for model in all_models() {
        for _ in 0..10 {
            let q = rng.q(&model);
            check_jacobian_fd(&model, &q);
        }
    }
}
