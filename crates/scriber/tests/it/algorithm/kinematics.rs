//! Forward kinematics is the product of the DH matrices, written out entry by entry from the
//! conventions.

use crate::common::physics::{assert_close, Scales, ROUND_OFF};
use crate::common::robots::all_models;
use crate::common::strategies::Draws;
use scriber::algorithm;
use scriber::model::dh::{Convention, DhJoint, DhTool};
use scriber::spatial::Transform;
use scriber::{Data, JointKind};

/// The DH matrix `A_i` written out entry by entry from the conventions (independent of the
/// library's `Transform` helpers): standard `Rz(theta) Tz(d) Tx(a) Rx(alpha)`, modified
/// `Rx(alpha) Tx(a) Rz(theta) Tz(d)`, with `q` added to `theta` (revolute) or `d` (prismatic).
fn dh_matrix(convention: Convention, row: &DhJoint, q: f64) -> nalgebra::Matrix4<f64> {
    let (theta, d) = match row.kind {
        JointKind::Revolute => (row.theta + q, row.d),
        JointKind::Prismatic => (row.theta, row.d + q),
    };
    let (st, ct) = theta.sin_cos();
    let (sa, ca) = row.alpha.sin_cos();
    let a = row.a;
    #[rustfmt::skip]
    let m = match convention {
        Convention::Standard => nalgebra::Matrix4::new(
            ct, -st * ca, st * sa, a * ct,
            st, ct * ca, -ct * sa, a * st,
            0.0, sa, ca, d,
            0.0, 0.0, 0.0, 1.0,
        ),
        Convention::Modified => nalgebra::Matrix4::new(
            ct, -st, 0.0, a,
            st * ca, ct * ca, -sa, -sa * d,
            st * sa, ct * sa, ca, ca * d,
            0.0, 0.0, 0.0, 1.0,
        ),
    };
    m
}

/// `[R | xyz]` with `R = Rz(yaw) Ry(pitch) Rx(roll)`, written out.
fn tool_matrix(tool: &DhTool) -> nalgebra::Matrix4<f64> {
    let [r, p, y] = tool.rpy;
    let (sr, cr) = r.sin_cos();
    let (sp, cp) = p.sin_cos();
    let (sy, cy) = y.sin_cos();
    let [x, yy, z] = tool.xyz;
    #[rustfmt::skip]
    let m = nalgebra::Matrix4::new(
        cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr, x,
        sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr, yy,
        -sp, cp * sr, cp * cr, z,
        0.0, 0.0, 0.0, 1.0,
    );
    m
}

fn assert_pose(what: &str, got: &Transform, want: &nalgebra::Matrix4<f64>, length: f64) {
    let rotation: Vec<f64> = (0..3)
        .flat_map(|r| (0..3).map(move |c| (r, c)))
        .map(|i| want[i])
        .collect();
    let got_rotation: Vec<f64> = (0..3)
        .flat_map(|r| (0..3).map(move |c| (r, c)))
        .map(|i| got.rotation[i])
        .collect();
    assert_close(&format!("{what} axes"), &got_rotation, &rotation, ROUND_OFF);
    let translation = [want[(0, 3)], want[(1, 3)], want[(2, 3)]];
    assert_close(
        &format!("{what} origin"),
        got.translation.as_slice(),
        &translation,
        ROUND_OFF * length,
    );
}

#[test]
fn forward_kinematics_is_the_product_of_dh_matrices() {
    let mut rng = Draws::seeded(14);
    for model in all_models() {
        let robot = model.description().unwrap().clone();
        let mut data = Data::new(&model);
        let length = Scales::of(&model).length;
        for _ in 0..10 {
            let q = rng.q(&model);
            let tcp = *algorithm::forward_kinematics(&model, &mut data, &q);
            let mut frame = nalgebra::Matrix4::identity();
            for (i, row) in robot.joints.iter().enumerate() {
                frame *= dh_matrix(robot.convention, row, q[i]);
                let what = format!("{}: link frame {} at q = {q:?}", model.name(), i + 1);
                assert_pose(&what, &data.base_from_link[i], &frame, length);
            }
            if let Some(tool) = &robot.tool {
                frame *= tool_matrix(tool);
            }
            assert_pose(
                &format!("{}: TCP at q = {q:?}", model.name()),
                &tcp,
                &frame,
                length,
            );
        }
    }
}
