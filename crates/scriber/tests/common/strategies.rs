//! Shared proptest strategies: random valid robots (either DH convention, revolute and
//! prismatic joints, real inertias, any gravity direction, with or without a tool) and random
//! states for them. Include with `mod common;` and `use common::strategies::*;`.

use proptest::prelude::*;
use scriber::model::dh::{Convention, DhJoint, DhRobot, DhTool};
use scriber::JointKind;
use std::f64::consts::PI;

/// Largest joint count drawn: seven, the most of any arm in the catalog or the examples.
pub const MAX_JOINTS: usize = 7;
/// Range of a prismatic joint's position, m (their `d + q` stays within half a metre).
pub const PRISMATIC_RANGE: f64 = 0.3;

/// A rotation matrix (row-major) from roll, pitch, yaw: `Rz(yaw) Ry(pitch) Rx(roll)`.
fn rotation(rpy: [f64; 3]) -> [[f64; 3]; 3] {
    let r = nalgebra::Rotation3::from_euler_angles(rpy[0], rpy[1], rpy[2]);
    let m = r.matrix();
    [0, 1, 2].map(|i| [0, 1, 2].map(|j| m[(i, j)]))
}

/// A physical inertia `[ixx, iyy, izz, ixy, ixz, iyz]` about the centre of mass: a solid box
/// of mass `mass` and sides `sides`, turned by `rpy`, so it is positive definite and meets
/// the triangle inequality by construction.
pub fn box_inertia(mass: f64, sides: [f64; 3], rpy: [f64; 3]) -> [f64; 6] {
    let [x, y, z] = sides.map(|s| s * s);
    let principal = [
        mass * (y + z) / 12.0,
        mass * (x + z) / 12.0,
        mass * (x + y) / 12.0,
    ];
    let r = rotation(rpy);
    // I = R diag(principal) R^T
    let entry = |i: usize, j: usize| (0..3).map(|k| r[i][k] * principal[k] * r[j][k]).sum::<f64>();
    [
        entry(0, 0),
        entry(1, 1),
        entry(2, 2),
        entry(0, 1),
        entry(0, 2),
        entry(1, 2),
    ]
}

fn angle() -> impl Strategy<Value = f64> {
    -PI..PI
}

fn offset() -> impl Strategy<Value = f64> {
    -0.5..0.5
}

fn inertial() -> impl Strategy<Value = (f64, [f64; 3], [f64; 6])> {
    (
        0.05..5.0f64,
        prop::array::uniform3(-0.2..0.2f64),
        prop::array::uniform3(0.01..0.4f64),
        prop::array::uniform3(angle()),
    )
        .prop_map(|(mass, com, sides, rpy)| (mass, com, box_inertia(mass, sides, rpy)))
}

/// One DH row: revolute four times in five, any geometry within half a metre.
pub fn dh_joint() -> impl Strategy<Value = DhJoint> {
    (
        prop::bool::weighted(0.2),
        offset(),
        angle(),
        offset(),
        angle(),
        inertial(),
    )
        .prop_map(|(prismatic, a, alpha, d, theta, (mass, com, inertia))| DhJoint {
            kind: if prismatic {
                JointKind::Prismatic
            } else {
                JointKind::Revolute
            },
            a,
            alpha,
            d,
            theta,
            mass,
            com,
            inertia,
            limits: None,
            max_velocity: None,
            max_torque: None,
        })
}

/// A tool: placement, mass and inertia like a link's.
pub fn tool() -> impl Strategy<Value = DhTool> {
    (
        prop::array::uniform3(-0.2..0.2f64),
        prop::array::uniform3(angle()),
        inertial(),
    )
        .prop_map(|(xyz, rpy, (mass, com, inertia))| DhTool {
            xyz,
            rpy,
            mass,
            com,
            inertia,
        })
}

/// A gravity vector of 9.81 m/s^2 in any direction (base `-z` one time in two).
pub fn gravity() -> impl Strategy<Value = [f64; 3]> {
    prop_oneof![
        Just([0.0, 0.0, -9.81]),
        (angle(), -PI / 2.0..PI / 2.0).prop_map(|(azimuth, elevation)| {
            let (s, c) = elevation.sin_cos();
            [9.81 * c * azimuth.cos(), 9.81 * c * azimuth.sin(), 9.81 * s]
        }),
    ]
}

/// A valid robot of 1 to [`MAX_JOINTS`] joints.
pub fn robot() -> impl Strategy<Value = DhRobot> {
    (
        prop::collection::vec(dh_joint(), 1..=MAX_JOINTS),
        prop::bool::ANY,
        gravity(),
        prop::option::of(tool()),
    )
        .prop_map(|(joints, modified, gravity, tool)| DhRobot {
            name: "random".to_string(),
            convention: if modified {
                Convention::Modified
            } else {
                Convention::Standard
            },
            gravity,
            joints,
            tool,
            link_radii: None,
        })
}

/// A state of `robot`: positions (`-pi..pi` rad, or [`PRISMATIC_RANGE`] m for prismatic
/// joints), rates in `-2..2`, accelerations in `-5..5` and a wrench of up to 20 N, 2 N m.
pub fn state(robot: &DhRobot) -> impl Strategy<Value = State> {
    let positions: Vec<BoxedStrategy<f64>> = robot
        .joints
        .iter()
        .map(|j| match j.kind {
            JointKind::Prismatic => (-PRISMATIC_RANGE..PRISMATIC_RANGE).boxed(),
            JointKind::Revolute => angle().boxed(),
        })
        .collect();
    let n = robot.joints.len();
    (
        positions,
        prop::collection::vec(-2.0..2.0f64, n),
        prop::collection::vec(-5.0..5.0f64, n),
        prop::array::uniform3(-20.0..20.0f64),
        prop::array::uniform3(-2.0..2.0f64),
    )
        .prop_map(|(q, qd, qdd, force, moment)| State {
            q,
            qd,
            qdd,
            wrench: [force[0], force[1], force[2], moment[0], moment[1], moment[2]],
        })
}

/// A robot with a state for it.
pub fn robot_and_state() -> impl Strategy<Value = (DhRobot, State)> {
    robot().prop_flat_map(|robot| {
        let state = state(&robot);
        (Just(robot), state)
    })
}

/// Joint positions, rates, accelerations and the external wrench at the TCP.
#[derive(Debug, Clone)]
pub struct State {
    /// rad or m.
    pub q: Vec<f64>,
    /// rad/s or m/s.
    pub qd: Vec<f64>,
    /// rad/s^2 or m/s^2.
    pub qdd: Vec<f64>,
    /// What the environment applies to the robot at the TCP, base axes.
    pub wrench: [f64; 6],
}
