//! The wrench terms' signs: `tau - g = -J^T F`, by the static torque and by inverse dynamics,
//! on a planar 2R arm stretched out.

use crate::common::physics::{assert_close, Scales, G0, ROUND_OFF};
use crate::common::robots::{planar_2r, Planar};
use scriber::algorithm;
use scriber::math::Wrench;
use scriber::Data;

#[test]
fn planar_2r_wrench_and_gravity_signs() {
    let p = Planar::point_masses();
    let model = planar_2r(&p);
    let mut data = Data::new(&model);
    let [l1, l2] = p.l;
    let [m1, m2] = p.m;
    let q = [0.0, 0.0];
    let zeros = [0.0, 0.0];
    let f = 7.0;
    let tol = ROUND_OFF * Scales::of(&model).gravity;
    let g = algorithm::gravity(&model, &mut data, &q).clone();
    // Stretched along +x with gravity along -y: both motors must lift (positive, about +z).
    assert_close(
        "g at q = 0",
        g.as_slice(),
        &[G0 * ((m1 + m2) * l1 + m2 * l2), G0 * m2 * l2],
        tol,
    );
    // `tau - g = -J^T F`, by the wrench-aware kernels.
    let minus_jt_f = |data: &mut Data, wrench: &Wrench| -> [Vec<f64>; 2] {
        let by_rnea = algorithm::rnea(&model, data, &q, &zeros, &zeros, wrench).clone() - &g;
        let by_static = algorithm::static_torque(&model, data, &q, wrench).clone() - &g;
        [by_rnea.as_slice().to_vec(), by_static.as_slice().to_vec()]
    };
    // A push along the stretched arm reaches both axes with no lever arm.
    for got in minus_jt_f(&mut data, &[f, 0.0, 0.0, 0.0, 0.0, 0.0]) {
        assert_close("+x push at the tip", &got, &[0.0, 0.0], tol);
    }
    // The environment lifting the tip (+y) would turn both joints positively; the motors
    // hold it with negative torques, lever arms l1 + l2 and l2.
    for got in minus_jt_f(&mut data, &[0.0, f, 0.0, 0.0, 0.0, 0.0]) {
        assert_close("+y force at the tip", &got, &[-f * (l1 + l2), -f * l2], tol);
    }
    // A pure moment about +z on the tool is resisted by both joints equally.
    for got in minus_jt_f(&mut data, &[0.0, 0.0, 0.0, 0.0, 0.0, f]) {
        assert_close("+z moment on the tool", &got, &[-f, -f], tol);
    }
}
