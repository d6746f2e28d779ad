//! Gravity torques: inverse dynamics at rest, the static torque without a wrench, and the
//! gradient of the potential energy, with gravity along any direction.

use crate::common::physics::{
    assert_close, described_bodies, shifted, unit, Scales, FINITE_DIFFERENCE, G0, H, ROUND_OFF,
};
use crate::common::robots::{all_models, puma_description, ur3, ur3_with_gravity};
use crate::common::strategies::Draws;
use scriber::algorithm;
use scriber::{Data, Model};

/// Potential energy `P(q) = -sum_k m_k gravity . c_k`, `c_k` from forward kinematics.
fn potential(model: &Model, data: &mut Data, q: &[f64]) -> f64 {
    algorithm::forward_kinematics(model, data, q);
    let g = model.gravity();
    model
        .bodies()
        .iter()
        .zip(&data.base_from_joint)
        .map(|(body, frame)| -body.mass * g.dot(&frame.transform_point(&body.com)))
        .sum()
}

/// `P(q) = -sum_k m_k gravity . c_k` over the [`described_bodies`].
fn potential_from_description(model: &Model, data: &mut Data, q: &[f64]) -> f64 {
    let g = model.gravity();
    described_bodies(model, data, q)
        .iter()
        .map(|b| -b.mass * g.dot(&b.base_from_frame.transform_point(&b.com)))
        .sum()
}

/// Test 2: `g(q)` equals inverse dynamics at rest, the static torque without wrench, and the
/// gradient of the potential energy.
pub(super) fn check_gravity(model: &Model, q: &[f64]) {
    let mut data = Data::new(model);
    let n = model.dof();
    let scale = Scales::of(model).gravity;
    let g = algorithm::gravity(model, &mut data, q).as_slice().to_vec();
    let zeros = vec![0.0; n];
    let at_rest = algorithm::rnea(model, &mut data, q, &zeros, &zeros, &[0.0; 6])
        .as_slice()
        .to_vec();
    assert_close(
        &format!("{}: rnea(q, 0, 0, 0) vs gravity(q) at q = {q:?}", model.name()),
        &at_rest,
        &g,
        ROUND_OFF * scale,
    );
    let held = algorithm::static_torque(model, &mut data, q, &[0.0; 6])
        .as_slice()
        .to_vec();
    assert_close(
        &format!("{}: static_torque(q, 0)", model.name()),
        &held,
        &g,
        ROUND_OFF * scale,
    );
    let robot = model.description().expect("a DH model");
    let described_mass: f64 =
        robot.joints.iter().map(|j| j.mass).sum::<f64>() + robot.tool.as_ref().map_or(0.0, |t| t.mass);
    assert_close(
        &format!("{}: total mass, tool included", model.name()),
        &[model.total_mass()],
        &[described_mass],
        ROUND_OFF * described_mass,
    );
    for (what, energy) in [
        (
            "P from Model::bodies()",
            potential as fn(&Model, &mut Data, &[f64]) -> f64,
        ),
        ("P from the DH description", potential_from_description),
    ] {
        let gradient: Vec<f64> = (0..n)
            .map(|i| {
                let e = unit(n, i);
                (energy(model, &mut data, &shifted(q, &e, H)) - energy(model, &mut data, &shifted(q, &e, -H)))
                    / (2.0 * H)
            })
            .collect();
        assert_close(
            &format!("{}: gravity(q) vs d/dq of {what} at q = {q:?}", model.name()),
            &g,
            &gradient,
            FINITE_DIFFERENCE * scale,
        );
    }
}

#[test]
fn gravity_is_rnea_at_rest_and_gradient_of_potential() {
    let mut rng = Draws::seeded(2);
    for model in all_models() {
        for _ in 0..10 {
            let q = rng.q(&model);
            check_gravity(&model, &q);
        }
    }
}

#[test]
fn vertical_gravity_loads_no_torque_on_a_vertical_base_joint() {
    // UR3 joint 1 turns about base z, parallel to gravity: moving it changes no height.
    let model = ur3();
    let mut data = Data::new(model);
    let mut rng = Draws::seeded(22);
    let tol = ROUND_OFF * Scales::of(model).gravity;
    for _ in 0..20 {
        let q = rng.q(model);
        let g = algorithm::gravity(model, &mut data, &q);
        assert!(g[0].abs() <= tol, "g_1 = {} at q = {q:?}", g[0]);
        assert!(
            g.amax() > 1.0,
            "an arm of 8 kg must need some torque at q = {q:?}"
        );
    }
}

#[test]
fn sideways_gravity_is_gradient_of_potential_and_rnea_at_rest() {
    let mut rng = Draws::seeded(13);
    for gravity in [[G0, 0.0, 0.0], [0.0, -G0, 0.0], [3.1, -4.2, -7.7]] {
        let model = ur3_with_gravity(gravity);
        let mut robot = puma_description();
        robot.gravity = gravity;
        let puma_sideways = robot.to_model().unwrap();
        for model in [&model, &puma_sideways] {
            for _ in 0..10 {
                let q = rng.q(model);
                check_gravity(model, &q);
            }
        }
    }
    // Gravity along base x loads the vertical base joint, which vertical gravity never does
    // (see `vertical_gravity_loads_no_torque_on_a_vertical_base_joint`).
    let model = ur3_with_gravity([G0, 0.0, 0.0]);
    let mut data = Data::new(&model);
    let q = [0.0, -1.0, 1.0, 0.0, 0.0, 0.0];
    assert!(algorithm::gravity(&model, &mut data, &q)[0].abs() > 0.1);
}
