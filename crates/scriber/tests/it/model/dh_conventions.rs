//! Standard and modified DH describe the same robot: a standard table rewritten in modified
//! DH gives the same frames, Jacobian, gravity, mass matrix and inverse dynamics.

use crate::common::physics::{assert_close, assert_close_matrix, jacobian_as_matrix, Scales, ROUND_OFF};
use crate::common::robots::{rpr_description, ur3_description};
use crate::common::strategies::Draws;
use scriber::algorithm;
use scriber::math::{Mat3, Vec3};
use scriber::model::dh::{Convention, DhJoint, DhRobot, DhTool};
use scriber::spatial::Transform;
use scriber::{Data, Model};
use std::f64::consts::{FRAC_PI_2, PI};

/// Rewrites a standard DH robot in modified DH.
///
/// Regrouping the standard product
/// `prod_i Rz(theta_i + q_i) Tz(d_i) Tx(a_i) Rx(alpha_i)` as
/// `[Rz Tz]_1 [Tx(a_1) Rx(alpha_1) Rz Tz]_2 ... [Tx(a_{n-1}) Rx(alpha_{n-1}) Rz Tz]_n
/// Tx(a_n) Rx(alpha_n)`, and using that `Tx` and `Rx` commute, modified row `i` is
/// `(alpha_{i-1}, a_{i-1}, theta_i, d_i)` (`alpha_0 = a_0 = 0`) and the trailing
/// `Tx(a_n) Rx(alpha_n)` goes in front of the tool placement.
///
/// Modified frame `i` is standard frame `i` before its `Tx(a_i) Rx(alpha_i)`, so a centre of
/// mass `c` and an inertia `I` of link `i` given in standard frame `i` are
/// `Tx(a_i) Rx(alpha_i) c = [a_i, 0, 0] + Rx(alpha_i) c` and `Rx(alpha_i) I Rx(alpha_i)^T` in
/// modified frame `i`. The tool stays the same physical frame, so its inertial is unchanged.
pub(super) fn standard_to_modified(standard: &DhRobot) -> DhRobot {
    assert_eq!(standard.convention, Convention::Standard);
    let n = standard.joints.len();
    let joints = (0..n)
        .map(|i| {
            let s = &standard.joints[i];
            let (alpha, a) = if i == 0 {
                (0.0, 0.0)
            } else {
                (standard.joints[i - 1].alpha, standard.joints[i - 1].a)
            };
            let modified_from_standard =
                Transform::translation(s.a, 0.0, 0.0).compose(&Transform::rot_x(s.alpha));
            let com = modified_from_standard.transform_point(&Vec3::from(s.com));
            let r = modified_from_standard.rotation;
            let [ixx, iyy, izz, ixy, ixz, iyz] = s.inertia;
            let inertia = r * Mat3::new(ixx, ixy, ixz, ixy, iyy, iyz, ixz, iyz, izz) * r.transpose();
            DhJoint {
                alpha,
                a,
                com: [com.x, com.y, com.z],
                inertia: [
                    inertia[(0, 0)],
                    inertia[(1, 1)],
                    inertia[(2, 2)],
                    inertia[(0, 1)],
                    inertia[(0, 2)],
                    inertia[(1, 2)],
                ],
                ..s.clone()
            }
        })
        .collect();
    let last = &standard.joints[n - 1];
    let flange = Transform::translation(last.a, 0.0, 0.0).compose(&Transform::rot_x(last.alpha));
    let tool = standard.tool.clone().unwrap_or(DhTool {
        xyz: [0.0; 3],
        rpy: [0.0; 3],
        mass: 0.0,
        com: [0.0; 3],
        inertia: [0.0; 6],
    });
    let placement = flange.compose(&Transform::from_xyz_rpy(tool.xyz, tool.rpy));
    let (roll, pitch, yaw) = nalgebra::Rotation3::from_matrix_unchecked(placement.rotation).euler_angles();
    let t = placement.translation;
    DhRobot {
        name: format!("{} (modified)", standard.name),
        convention: Convention::Modified,
        gravity: standard.gravity,
        joints,
        tool: Some(DhTool {
            xyz: [t.x, t.y, t.z],
            rpy: [roll, pitch, yaw],
            ..tool
        }),
        link_radii: None,
    }
}

/// The UR3 with everything the plain file leaves at zero: theta offsets, a last link length
/// and twist, anisotropic inertias with products, and a tool with mass.
pub(super) fn ur3_generalized() -> DhRobot {
    let mut robot = ur3_description();
    robot.name = "ur3-generalized".into();
    let mut rng = Draws::seeded(55);
    for joint in robot.joints.iter_mut() {
        joint.theta = rng.uniform(-1.0, 1.0);
        // Principal moments obeying the triangle inequality, rotated by a random rotation.
        let p = [
            rng.uniform(2e-3, 4e-3),
            rng.uniform(2e-3, 4e-3),
            rng.uniform(2e-3, 4e-3),
        ];
        let r = *nalgebra::Rotation3::from_euler_angles(
            rng.uniform(-PI, PI),
            rng.uniform(-1.5, 1.5),
            rng.uniform(-PI, PI),
        )
        .matrix();
        let i = r * Mat3::from_diagonal(&Vec3::from(p)) * r.transpose();
        joint.inertia = [i[(0, 0)], i[(1, 1)], i[(2, 2)], i[(0, 1)], i[(0, 2)], i[(1, 2)]];
    }
    robot.joints[5].a = 0.03;
    robot.joints[5].alpha = 0.4;
    robot.tool = Some(DhTool {
        xyz: [0.01, -0.02, 0.12],
        rpy: [0.3, -0.2, 0.5],
        mass: 0.3,
        com: [0.0, 0.01, -0.04],
        inertia: [2e-4, 3e-4, 2e-4, 1e-5, 0.0, -2e-5],
    });
    robot
}

fn check_same_robot(standard: &Model, modified: &Model, standard_rows: &[DhJoint], rng: &mut Draws) {
    let n = standard.dof();
    assert_eq!(modified.dof(), n);
    let mut ds = Data::new(standard);
    let mut dm = Data::new(modified);
    let scales = Scales::of(standard);
    let what = |w: &str| format!("{} standard vs modified: {w}", standard.name());
    for _ in 0..20 {
        let q = rng.q(standard);
        let qd = rng.vector(n, 2.0);
        let qdd = rng.vector(n, 4.0);
        let wrench = rng.wrench();

        let ps = *algorithm::forward_kinematics(standard, &mut ds, &q);
        let pm = *algorithm::forward_kinematics(modified, &mut dm, &q);
        assert_close(
            &what("TCP position"),
            ps.translation.as_slice(),
            pm.translation.as_slice(),
            ROUND_OFF * scales.length,
        );
        assert_close(
            &what("TCP rotation"),
            ps.rotation.as_slice(),
            pm.rotation.as_slice(),
            ROUND_OFF,
        );
        // Standard link frame i is modified link frame i followed by Tx(a_i) Rx(alpha_i).
        for (i, joint) in standard_rows.iter().enumerate() {
            let offset = Transform::translation(joint.a, 0.0, 0.0).compose(&Transform::rot_x(joint.alpha));
            let from_modified = dm.base_from_link[i].compose(&offset);
            let from_standard = ds.base_from_link[i];
            assert_close(
                &what(&format!("link frame {} origin", i + 1)),
                from_standard.translation.as_slice(),
                from_modified.translation.as_slice(),
                ROUND_OFF * scales.length,
            );
            assert_close(
                &what(&format!("link frame {} axes", i + 1)),
                from_standard.rotation.as_slice(),
                from_modified.rotation.as_slice(),
                ROUND_OFF,
            );
        }

        let js = jacobian_as_matrix(standard, &mut ds, &q);
        let jm = jacobian_as_matrix(modified, &mut dm, &q);
        assert_close_matrix(&what("Jacobian"), &js, &jm, ROUND_OFF * scales.length);

        let gs = algorithm::gravity(standard, &mut ds, &q).clone();
        let gm = algorithm::gravity(modified, &mut dm, &q).clone();
        assert_close(
            &what("gravity"),
            gs.as_slice(),
            gm.as_slice(),
            ROUND_OFF * scales.gravity,
        );

        let ms = algorithm::mass_matrix(standard, &mut ds, &q).clone();
        let mm = algorithm::mass_matrix(modified, &mut dm, &q).clone();
        assert_close_matrix(&what("mass matrix"), &ms, &mm, ROUND_OFF * scales.inertia);

        let ts = algorithm::rnea(standard, &mut ds, &q, &qd, &qdd, &wrench).clone();
        let tm = algorithm::rnea(modified, &mut dm, &q, &qd, &qdd, &wrench).clone();
        // |M qdd| <= n * 4 rad/s^2 * inertia (n <= 6), |C qd| <= inertia * (n * 2 rad/s)^2 / L
        // is smaller, |J^T F| <= 6 * 20 N * length.
        let tau_scale = scales.inertia * 24.0 + scales.gravity + 120.0 * scales.length;
        assert_close(&what("tau"), ts.as_slice(), tm.as_slice(), ROUND_OFF * tau_scale);
    }
}

#[test]
fn ur3_in_modified_dh_is_the_same_robot() {
    let standard = ur3_description();
    let modified = standard_to_modified(&standard);
    // The derivation, spelled out for the file's UR3: row i takes the previous twist/length.
    let alphas: Vec<f64> = modified.joints.iter().map(|j| j.alpha).collect();
    let lengths: Vec<f64> = modified.joints.iter().map(|j| j.a).collect();
    assert_eq!(alphas, [0.0, FRAC_PI_2, 0.0, 0.0, FRAC_PI_2, -FRAC_PI_2]);
    assert_eq!(lengths, [0.0, 0.0, -0.24365, -0.21325, 0.0, 0.0]);
    let mut rng = Draws::seeded(8);
    check_same_robot(
        &standard.to_model().unwrap(),
        &modified.to_model().unwrap(),
        &standard.joints,
        &mut rng,
    );
}

#[test]
fn generalized_ur3_and_prismatic_arm_in_modified_dh_are_the_same_robots() {
    let mut rng = Draws::seeded(9);
    for standard in [ur3_generalized(), rpr_description(Convention::Standard)] {
        let modified = standard_to_modified(&standard);
        check_same_robot(
            &standard.to_model().unwrap(),
            &modified.to_model().unwrap(),
            &standard.joints,
            &mut rng,
        );
    }
}
