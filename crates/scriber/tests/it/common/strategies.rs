//! Shared proptest strategies: random valid robots (either DH convention, revolute and
//! prismatic joints, real inertias, any gravity direction, with or without a tool) and random
//! states for them; joint positions and wrenches for any [`Model`]; small drawings a UR arm
//! reaches on a wall; and [`Draws`], single draws with a fixed seed for tests that check a
//! few fixed states. Include with `mod common;` and `use common::strategies::*;`.

// Each test file uses some of these helpers, never all.
#![allow(dead_code)]

use proptest::prelude::*;
use proptest::strategy::ValueTree;
use proptest::test_runner::{RngAlgorithm, TestRng, TestRunner};
use scriber::model::dh::{Convention, DhJoint, DhRobot, DhTool};
use scriber::{JointKind, Model};
use std::f64::consts::PI;
use std::ops::Range;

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
            max_acceleration: None,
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
        wrench(20.0, 2.0),
    )
        .prop_map(|(q, qd, qdd, wrench)| State { q, qd, qdd, wrench })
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

/// Joint positions of `model`: any angle for revolute joints, `prismatic` (m) for prismatic.
pub fn joint_positions(model: &Model, prismatic: Range<f64>) -> impl Strategy<Value = Vec<f64>> {
    model
        .joints()
        .iter()
        .map(|j| match j.kind {
            JointKind::Revolute => angle().boxed(),
            JointKind::Prismatic => prismatic.clone().boxed(),
        })
        .collect::<Vec<_>>()
}

/// A wrench of up to `force` N a component and `moment` N m a component.
pub fn wrench(force: f64, moment: f64) -> impl Strategy<Value = [f64; 6]> {
    (
        prop::array::uniform3(-force..force),
        prop::array::uniform3(-moment..moment),
    )
        .prop_map(|(f, m)| [f[0], f[1], f[2], m[0], m[1], m[2]])
}

/// Draws single values from strategies with a fixed seed, for tests that check a few fixed
/// states (the same on every run and machine) rather than search for a failing case.
pub struct Draws(TestRunner);

impl Draws {
    /// A generator whose draws depend only on `seed`.
    pub fn seeded(seed: u64) -> Draws {
        let mut bytes = [0u8; 32];
        bytes[..8].copy_from_slice(&seed.to_le_bytes());
        let rng = TestRng::from_seed(RngAlgorithm::ChaCha, &bytes);
        Draws(TestRunner::new_with_rng(ProptestConfig::default(), rng))
    }

    /// One value of `strategy`.
    pub fn draw<S: Strategy>(&mut self, strategy: S) -> S::Value {
        strategy
            .new_tree(&mut self.0)
            .unwrap_or_else(|reason| panic!("strategy refused to draw: {reason}"))
            .current()
    }

    /// A number uniform in `lo..hi`.
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.draw(lo..hi)
    }

    /// `n` numbers uniform in `-bound..bound`.
    pub fn vector(&mut self, n: usize, bound: f64) -> Vec<f64> {
        self.draw(prop::collection::vec(-bound..bound, n))
    }

    /// Joint positions of `model` ([`joint_positions`], prismatic strokes in `-0.2..0.4` m).
    pub fn q(&mut self, model: &Model) -> Vec<f64> {
        self.draw(joint_positions(model, -0.2..0.4))
    }

    /// A wrench of up to 20 N and 3 N m a component.
    pub fn wrench(&mut self) -> [f64; 6] {
        self.draw(wrench(20.0, 3.0))
    }
}

/// A smooth joint trajectory `q(t) = q0 + A sin(w t + phi)`, with its exact rates and
/// accelerations.
#[derive(Debug, Clone)]
pub struct Trajectory {
    /// rad or m.
    pub q0: Vec<f64>,
    /// rad or m.
    pub amplitude: Vec<f64>,
    /// rad/s.
    pub frequency: Vec<f64>,
    /// rad.
    pub phase: Vec<f64>,
}

impl Trajectory {
    fn map(&self, f: impl Fn(f64, f64, f64, f64) -> f64) -> Vec<f64> {
        (0..self.q0.len())
            .map(|i| f(self.q0[i], self.amplitude[i], self.frequency[i], self.phase[i]))
            .collect()
    }
    /// Positions at `t`.
    pub fn q(&self, t: f64) -> Vec<f64> {
        self.map(|q0, a, w, p| q0 + a * (w * t + p).sin())
    }
    /// Rates at `t`.
    pub fn qd(&self, t: f64) -> Vec<f64> {
        self.map(|_, a, w, p| a * w * (w * t + p).cos())
    }
    /// Accelerations at `t`.
    pub fn qdd(&self, t: f64) -> Vec<f64> {
        self.map(|_, a, w, p| -a * w * w * (w * t + p).sin())
    }
    /// Bound on `sum |qd_i|`.
    pub fn speed(&self) -> f64 {
        self.amplitude
            .iter()
            .zip(&self.frequency)
            .map(|(a, w)| a * w)
            .sum()
    }
    /// The largest `w`, rad/s.
    pub fn max_frequency(&self) -> f64 {
        self.frequency.iter().copied().fold(0.0, f64::max)
    }
}

/// A [`Trajectory`] for joints of `kinds`: centred anywhere ([`joint_positions`] with
/// prismatic strokes in `-0.2..0.4` m), amplitudes of 0.2 to 0.8 rad (0.05 to 0.15 m for
/// prismatic joints), frequencies of 0.5 to 2 rad/s, any phase.
pub fn trajectory_of(kinds: &[JointKind]) -> impl Strategy<Value = Trajectory> {
    let n = kinds.len();
    let centres: Vec<BoxedStrategy<f64>> = kinds
        .iter()
        .map(|kind| match kind {
            JointKind::Revolute => angle().boxed(),
            JointKind::Prismatic => (-0.2..0.4f64).boxed(),
        })
        .collect();
    let amplitudes: Vec<BoxedStrategy<f64>> = kinds
        .iter()
        .map(|kind| match kind {
            JointKind::Revolute => (0.2..0.8f64).boxed(),
            JointKind::Prismatic => (0.05..0.15f64).boxed(),
        })
        .collect();
    (
        centres,
        amplitudes,
        prop::collection::vec(0.5..2.0f64, n),
        prop::collection::vec(angle(), n),
    )
        .prop_map(|(q0, amplitude, frequency, phase)| Trajectory {
            q0,
            amplitude,
            frequency,
            phase,
        })
}

/// A [`Trajectory`] of `model`'s joints.
pub fn trajectory(model: &Model) -> impl Strategy<Value = Trajectory> {
    let kinds: Vec<JointKind> = model.joints().iter().map(|j| j.kind).collect();
    trajectory_of(&kinds)
}

/// A robot with a smooth trajectory for its joints.
pub fn robot_and_trajectory() -> impl Strategy<Value = (DhRobot, Trajectory)> {
    robot().prop_flat_map(|robot| {
        let kinds: Vec<JointKind> = robot.joints.iter().map(|j| j.kind).collect();
        (Just(robot), trajectory_of(&kinds))
    })
}

/// A small shape on a wall, in wall coordinates (m), as a scenario's `[[drawing.shapes]]`.
#[derive(Debug, Clone)]
pub enum SmallShape {
    /// A straight line.
    Line { from: [f64; 2], to: [f64; 2] },
    /// A full circle starting at `start_deg`.
    Circle {
        center: [f64; 2],
        radius: f64,
        start_deg: f64,
    },
    /// A regular polygon.
    Polygon {
        center: [f64; 2],
        radius: f64,
        sides: usize,
        start_deg: f64,
    },
}

impl SmallShape {
    /// The shape's `[[drawing.shapes]]` table.
    pub fn to_toml(&self) -> String {
        match self {
            SmallShape::Line { from, to } => format!(
                "[[drawing.shapes]]\nshape = \"line\"\nfrom = [{:?}, {:?}]\nto = [{:?}, {:?}]\n",
                from[0], from[1], to[0], to[1]
            ),
            SmallShape::Circle {
                center,
                radius,
                start_deg,
            } => format!(
                "[[drawing.shapes]]\nshape = \"circle\"\ncenter = [{:?}, {:?}]\nradius = {radius:?}\nstart_deg = {start_deg:?}\n",
                center[0], center[1]
            ),
            SmallShape::Polygon {
                center,
                radius,
                sides,
                start_deg,
            } => format!(
                "[[drawing.shapes]]\nshape = \"polygon\"\ncenter = [{:?}, {:?}]\nradius = {radius:?}\nsides = {sides}\nstart_deg = {start_deg:?}\n",
                center[0], center[1]
            ),
        }
    }
}

/// A line of 1 to 5 cm, or a circle or polygon (3 to 8 sides) of 1 to 5 cm radius, starting
/// (line) or centred (circle, polygon) within 5 cm of the wall point along each wall axis:
/// no point lies more than 12.1 cm (`5 sqrt(2) + 5` cm) from it.
pub fn small_shape() -> impl Strategy<Value = SmallShape> {
    let place = prop::array::uniform2(-0.05..0.05f64);
    let size = 0.01..0.05f64;
    prop_oneof![
        (place.clone(), size.clone(), angle()).prop_map(|(from, length, direction)| {
            let to = [
                from[0] + length * direction.cos(),
                from[1] + length * direction.sin(),
            ];
            SmallShape::Line { from, to }
        }),
        (place.clone(), size.clone(), -180.0..180.0f64).prop_map(|(center, radius, start_deg)| {
            SmallShape::Circle {
                center,
                radius,
                start_deg,
            }
        }),
        (place, size, 3usize..=8, -180.0..180.0f64).prop_map(|(center, radius, sides, start_deg)| {
            SmallShape::Polygon {
                center,
                radius,
                sides,
                start_deg,
            }
        }),
    ]
}
