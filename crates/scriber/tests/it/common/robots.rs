//! The DH robots the physics checks run on: the reference files of `tests/data`, an arm with a
//! prismatic joint in either convention, the UR3 under other gravity vectors, and a planar 2R
//! arm whose dynamics are known in closed form.

use super::physics::G0;
use scriber::math::MatN;
use scriber::model::dh::{Convention, DhJoint, DhRobot, DhTool};
use scriber::model::robot_file;
use scriber::{JointKind, Model};
use std::f64::consts::FRAC_PI_2;
use std::path::PathBuf;
use std::sync::OnceLock;

pub fn data_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data")
}

pub fn read_text(path: &PathBuf) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

pub fn description(file: &str) -> DhRobot {
    let path = data_dir().join(file);
    robot_file::parse(&read_text(&path), &path.display().to_string()).unwrap()
}

pub fn ur3_description() -> DhRobot {
    description("ur3.toml")
}

pub fn puma_description() -> DhRobot {
    description("puma_mdh.toml")
}

pub fn ur3() -> &'static Model {
    static MODEL: OnceLock<Model> = OnceLock::new();
    MODEL.get_or_init(|| ur3_description().to_model().unwrap())
}

pub fn puma() -> &'static Model {
    static MODEL: OnceLock<Model> = OnceLock::new();
    MODEL.get_or_init(|| puma_description().to_model().unwrap())
}

#[allow(clippy::too_many_arguments)]
pub fn row(
    kind: JointKind,
    a: f64,
    alpha: f64,
    d: f64,
    theta: f64,
    mass: f64,
    com: [f64; 3],
    inertia: [f64; 6],
) -> DhJoint {
    DhJoint {
        kind,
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
    }
}

/// A revolute-prismatic-revolute arm with products of inertia, offsets on every parameter
/// and a tool with mass, in the given convention.
pub fn rpr_description(convention: Convention) -> DhRobot {
    use JointKind::{Prismatic, Revolute};
    DhRobot {
        name: format!("rpr-{convention:?}"),
        convention,
        gravity: [0.0, 0.0, -G0],
        joints: vec![
            row(
                Revolute,
                0.05,
                -FRAC_PI_2,
                0.3,
                0.2,
                3.0,
                [0.01, 0.05, -0.02],
                [0.02, 0.015, 0.02, 0.001, 0.0, -0.002],
            ),
            row(
                Prismatic,
                0.02,
                FRAC_PI_2,
                0.2,
                0.3,
                2.0,
                [0.0, 0.01, -0.1],
                [0.01, 0.01, 0.002, 0.0, 0.0005, 0.0],
            ),
            row(
                Revolute,
                0.15,
                0.4,
                0.05,
                0.1,
                1.0,
                [-0.05, 0.01, 0.02],
                [0.002, 0.003, 0.004, 0.0002, -0.0001, 0.0003],
            ),
        ],
        tool: Some(DhTool {
            xyz: [0.02, 0.01, 0.1],
            rpy: [0.1, -0.2, 0.3],
            mass: 0.2,
            com: [0.0, 0.005, -0.03],
            inertia: [1e-4, 1e-4, 5e-5, 0.0, 0.0, 1e-5],
        }),
        link_radii: None,
    }
}

pub fn rpr_standard() -> Model {
    rpr_description(Convention::Standard).to_model().unwrap()
}

pub fn rpr_modified() -> Model {
    rpr_description(Convention::Modified).to_model().unwrap()
}

/// UR3 of `tests/data/ur3.toml` with another gravity vector.
pub fn ur3_with_gravity(gravity: [f64; 3]) -> Model {
    let mut robot = ur3_description();
    robot.name = format!("ur3 with gravity {gravity:?}");
    robot.gravity = gravity;
    robot.to_model().unwrap()
}

/// Every model the generic physics checks run on: both file models, both prismatic arms,
/// gravity in odd directions.
pub fn all_models() -> Vec<Model> {
    vec![
        ur3().clone(),
        puma().clone(),
        rpr_standard(),
        rpr_modified(),
        ur3_with_gravity([3.1, -4.2, -7.7]),
        planar_2r(&Planar::rods()),
    ]
}

// ---------------------------------------------------------------------------------------
// Planar 2R arm against closed-form expressions
// ---------------------------------------------------------------------------------------

/// A planar 2R arm: standard DH `a_i = l_i`, `alpha_i = d_i = theta_i = 0`, both axes along
/// base z, gravity `-g0 y` so it acts in the plane.
///
/// Link `i` is a body of mass `m_i` whose centre of mass lies on the link at `lc_i` from
/// joint `i`, with inertia `i_zz` about its centre of mass. DH frame `i` sits at the distal
/// end of link `i` with x along the link, so the centre of mass is `(lc_i - l_i, 0, 0)` there.
/// Point masses at the link ends: `lc_i = l_i`, `I_i = 0`. Uniform rods: `lc_i = l_i / 2`,
/// `I_i = m_i l_i^2 / 12` about the y and z axes through the centre, 0 about the rod.
///
/// With `c1 = cos q1`, `c12 = cos(q1 + q2)` and so on, the centres of mass are
/// `p1 = lc1 (c1, s1)` and `p2 = l1 (c1, s1) + lc2 (c12, s12)`, the angular rates `qd1` and
/// `qd1 + qd2`, so `T = (m1 lc1^2 + I1) qd1^2 / 2 + m2 |p2'|^2 / 2 + I2 (qd1 + qd2)^2 / 2`
/// with `|p2'|^2 = l1^2 qd1^2 + lc2^2 (qd1 + qd2)^2 + 2 l1 lc2 c2 qd1 (qd1 + qd2)`:
///
/// - `M11 = m1 lc1^2 + I1 + m2 (l1^2 + lc2^2 + 2 l1 lc2 c2) + I2`,
///   `M12 = m2 (lc2^2 + l1 lc2 c2) + I2`, `M22 = m2 lc2^2 + I2`;
/// - with `h = m2 l1 lc2 s2` (Christoffel symbols of `M`):
///   `C qd = (-h (2 qd1 qd2 + qd2^2), h qd1^2)`;
/// - `P = g0 (m1 lc1 s1 + m2 (l1 s1 + lc2 s12))`, so
///   `g = (g0 ((m1 lc1 + m2 l1) c1 + m2 lc2 c12), g0 m2 lc2 c12)`;
/// - TCP (end of link 2) `(l1 c1 + l2 c12, l1 s1 + l2 s12, 0)`, Jacobian
///   `[[-l1 s1 - l2 s12, -l2 s12], [l1 c1 + l2 c12, l2 c12], [0, 0], [0, 0], [0, 0], [1, 1]]`.
#[derive(Clone, Copy)]
pub struct Planar {
    pub l: [f64; 2],
    pub m: [f64; 2],
    pub lc: [f64; 2],
    pub izz: [f64; 2],
}

impl Planar {
    pub fn point_masses() -> Planar {
        Planar {
            l: [0.45, 0.3],
            m: [1.7, 0.9],
            lc: [0.45, 0.3],
            izz: [0.0, 0.0],
        }
    }
    pub fn rods() -> Planar {
        let (l, m) = ([0.5, 0.35], [2.3, 1.1]);
        Planar {
            l,
            m,
            lc: [l[0] / 2.0, l[1] / 2.0],
            izz: [m[0] * l[0] * l[0] / 12.0, m[1] * l[1] * l[1] / 12.0],
        }
    }
    pub fn mass_matrix(&self, q: &[f64]) -> MatN {
        let Planar { l, m, lc, izz } = *self;
        let c2 = q[1].cos();
        let m11 = m[0] * lc[0] * lc[0]
            + izz[0]
            + m[1] * (l[0] * l[0] + lc[1] * lc[1] + 2.0 * l[0] * lc[1] * c2)
            + izz[1];
        let m12 = m[1] * (lc[1] * lc[1] + l[0] * lc[1] * c2) + izz[1];
        let m22 = m[1] * lc[1] * lc[1] + izz[1];
        MatN::from_row_slice(2, 2, &[m11, m12, m12, m22])
    }
    pub fn coriolis(&self, q: &[f64], qd: &[f64]) -> Vec<f64> {
        let h = self.m[1] * self.l[0] * self.lc[1] * q[1].sin();
        vec![-h * (2.0 * qd[0] * qd[1] + qd[1] * qd[1]), h * qd[0] * qd[0]]
    }
    pub fn gravity(&self, q: &[f64]) -> Vec<f64> {
        let Planar { l, m, lc, .. } = *self;
        let (c1, c12) = (q[0].cos(), (q[0] + q[1]).cos());
        vec![
            G0 * ((m[0] * lc[0] + m[1] * l[0]) * c1 + m[1] * lc[1] * c12),
            G0 * m[1] * lc[1] * c12,
        ]
    }
    pub fn tcp(&self, q: &[f64]) -> [f64; 3] {
        let [l1, l2] = self.l;
        [
            l1 * q[0].cos() + l2 * (q[0] + q[1]).cos(),
            l1 * q[0].sin() + l2 * (q[0] + q[1]).sin(),
            0.0,
        ]
    }
    pub fn jacobian(&self, q: &[f64]) -> MatN {
        let [l1, l2] = self.l;
        let (s1, c1, s12, c12) = (q[0].sin(), q[0].cos(), (q[0] + q[1]).sin(), (q[0] + q[1]).cos());
        MatN::from_row_slice(
            6,
            2,
            &[
                -l1 * s1 - l2 * s12,
                -l2 * s12,
                l1 * c1 + l2 * c12,
                l2 * c12,
                0.0,
                0.0,
                0.0,
                0.0,
                0.0,
                0.0,
                1.0,
                1.0,
            ],
        )
    }
}

pub fn planar_2r(p: &Planar) -> Model {
    let rows = (0..2)
        .map(|i| {
            let (m, l, lc, izz) = (p.m[i], p.l[i], p.lc[i], p.izz[i]);
            // A rod: izz about z, the same about y, none about its own (x) axis.
            row(
                JointKind::Revolute,
                l,
                0.0,
                0.0,
                0.0,
                m,
                [lc - l, 0.0, 0.0],
                [0.0, izz, izz, 0.0, 0.0, 0.0],
            )
        })
        .collect();
    DhRobot {
        name: "planar-2r".into(),
        convention: Convention::Standard,
        gravity: [0.0, -G0, 0.0],
        joints: rows,
        tool: None,
        link_radii: None,
    }
    .to_model()
    .unwrap()
}
