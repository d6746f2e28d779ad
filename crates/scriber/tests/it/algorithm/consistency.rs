//! Every kernel at once: a planar 2R arm against its closed-form dynamics, and prismatic
//! joints (a vertical lift, exact in floating point, and arms that pass every physics check).

use super::crba::{check_kinetic_energy_of_bodies, check_mass_matrix};
use super::gravity::check_gravity;
use super::jacobian::check_jacobian_fd;
use super::rnea::{check_coriolis_christoffel, check_power_balance, check_rnea_decomposition};
use crate::common::physics::{assert_close, assert_close_matrix, jacobian_as_matrix, Scales, G0, ROUND_OFF};
use crate::common::robots::{planar_2r, row, rpr_modified, rpr_standard, Planar};
use crate::common::strategies::Draws;
use scriber::algorithm;
use scriber::math::VecN;
use scriber::model::dh::{Convention, DhRobot};
use scriber::{Data, JointKind, Model};

// ---------------------------------------------------------------------------------------
// Planar 2R arm against closed-form expressions
// ---------------------------------------------------------------------------------------

#[test]
fn planar_2r_matches_closed_form_dynamics() {
    let mut rng = Draws::seeded(10);
    for p in [Planar::point_masses(), Planar::rods()] {
        let model = planar_2r(&p);
        let mut data = Data::new(&model);
        let scales = Scales::of(&model);
        for _ in 0..25 {
            let q = rng.q(&model);
            let qd = rng.vector(2, 2.0);
            let qdd = rng.vector(2, 4.0);
            let wrench = rng.wrench();

            let tcp = algorithm::forward_kinematics(&model, &mut data, &q).translation;
            assert_close("2R TCP", tcp.as_slice(), &p.tcp(&q), ROUND_OFF * scales.length);
            let j = jacobian_as_matrix(&model, &mut data, &q);
            assert_close_matrix("2R Jacobian", &j, &p.jacobian(&q), ROUND_OFF * scales.length);

            let g = algorithm::gravity(&model, &mut data, &q).clone();
            assert_close(
                "2R gravity",
                g.as_slice(),
                &p.gravity(&q),
                ROUND_OFF * scales.gravity,
            );
            let m = algorithm::mass_matrix(&model, &mut data, &q).clone();
            assert_close_matrix(
                "2R mass matrix",
                &m,
                &p.mass_matrix(&q),
                ROUND_OFF * scales.inertia,
            );
            let c = algorithm::nonlinear_effects(&model, &mut data, &q, &qd).clone() - &g;
            assert_close(
                "2R C(q, qd) qd",
                c.as_slice(),
                &p.coriolis(&q, &qd),
                // |C qd| <= |dM/dq| (|qd1| + |qd2|)^2 <= inertia * 4^2.
                ROUND_OFF * scales.inertia * 16.0,
            );

            let closed_form = p.mass_matrix(&q) * VecN::from_column_slice(&qdd)
                + VecN::from_vec(p.coriolis(&q, &qd))
                + VecN::from_vec(p.gravity(&q))
                - p.jacobian(&q).transpose() * VecN::from_column_slice(&wrench);
            let tau = algorithm::rnea(&model, &mut data, &q, &qd, &qdd, &wrench).clone();
            // As in `check_same_robot`: |M qdd| + |C qd| + |g| + |J^T F|.
            let tau_scale = scales.inertia * 24.0 + scales.gravity + 120.0 * scales.length;
            assert_close(
                "2R tau",
                tau.as_slice(),
                closed_form.as_slice(),
                ROUND_OFF * tau_scale,
            );
        }
    }
}

// ---------------------------------------------------------------------------------------
// Prismatic joints
// ---------------------------------------------------------------------------------------

fn vertical_lift(convention: Convention, alpha: f64, mass: f64) -> Model {
    DhRobot {
        name: "lift".into(),
        convention,
        gravity: [0.0, 0.0, -G0],
        joints: vec![row(
            JointKind::Prismatic,
            0.0,
            alpha,
            0.1,
            0.0,
            mass,
            [0.01, 0.02, 0.03],
            [0.01, 0.02, 0.015, 0.0, 0.0, 0.0],
        )],
        tool: None,
        link_radii: None,
    }
    .to_model()
    .unwrap()
}

#[test]
fn vertical_prismatic_joint_lifts_its_weight_exactly() {
    let m = 2.5;
    let mut rng = Draws::seeded(11);
    for convention in [Convention::Standard, Convention::Modified] {
        let model = vertical_lift(convention, 0.0, m);
        let mut data = Data::new(&model);
        for _ in 0..10 {
            let q = [rng.uniform(-0.2, 0.4)];
            let qd = [rng.uniform(-1.0, 1.0)];
            let qdd = rng.uniform(-3.0, 3.0);
            // The axis is exactly base z, so these are exact in floating point.
            assert_eq!(
                algorithm::gravity(&model, &mut data, &q)[0],
                m * G0,
                "{convention:?}"
            );
            assert_eq!(
                algorithm::mass_matrix(&model, &mut data, &q)[(0, 0)],
                m,
                "{convention:?}"
            );
            assert_eq!(
                algorithm::rnea(&model, &mut data, &q, &qd, &[0.0], &[0.0; 6])[0],
                m * G0,
                "{convention:?}: a translating body has no velocity terms"
            );
            let tau = algorithm::rnea(&model, &mut data, &q, &qd, &[qdd], &[0.0; 6])[0];
            assert_close(
                "lift m (g + qdd)",
                &[tau],
                &[m * (G0 + qdd)],
                ROUND_OFF * m * (G0 + 3.0),
            );
            // The environment pushing up with f takes f off the motor.
            let f = 4.0;
            let tau = algorithm::rnea(&model, &mut data, &q, &qd, &[0.0], &[0.0, 0.0, f, 0.0, 0.0, 0.0])[0];
            assert_close(
                "lift with an upward push",
                &[tau],
                &[m * G0 - f],
                ROUND_OFF * m * G0,
            );
        }
    }
    // Modified DH: alpha_1 tilts joint 1's axis to (0, -sin alpha, cos alpha), so only the
    // component g0 cos(alpha) of the weight lies along it.
    let alpha = 0.3;
    let model = vertical_lift(Convention::Modified, alpha, m);
    let mut data = Data::new(&model);
    let g = algorithm::gravity(&model, &mut data, &[0.1])[0];
    assert_close("tilted lift", &[g], &[m * G0 * alpha.cos()], ROUND_OFF * m * G0);
}

#[test]
fn prismatic_arms_pass_every_physics_check() {
    let mut rng = Draws::seeded(12);
    for model in [rpr_standard(), rpr_modified()] {
        assert_eq!(model.joints()[1].kind, JointKind::Prismatic);
        let mut data = Data::new(&model);
        for _ in 0..10 {
            let q = rng.q(&model);
            let qd = rng.vector(3, 1.5);
            let qdd = rng.vector(3, 3.0);
            let wrench = rng.wrench();
            check_jacobian_fd(&model, &q);
            // A prismatic column is [z; 0]: no angular part at all.
            let j = algorithm::jacobian(&model, &mut data, &q).clone();
            assert_eq!([j[(3, 1)], j[(4, 1)], j[(5, 1)]], [0.0; 3]);
            let z = data.base_from_joint[1].rotation.column(2).into_owned();
            assert_eq!([j[(0, 1)], j[(1, 1)], j[(2, 1)]], [z.x, z.y, z.z]);
            check_gravity(&model, &q);
            check_rnea_decomposition(&model, &q, &qd, &qdd, &wrench);
            check_mass_matrix(&model, &q);
            check_coriolis_christoffel(&model, &q, &qd);
            check_kinetic_energy_of_bodies(&model, &q, &qd);
        }
        check_power_balance(&model, &mut rng);
    }
}
