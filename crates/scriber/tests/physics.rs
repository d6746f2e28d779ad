//! Physics checks of scriber's kernels that need no reference data: each kernel is checked
//! against a physical law or an independent computation (finite differences of forward
//! kinematics, of the potential and of the kinetic energy, the power balance, closed-form
//! textbook expressions, a re-derivation in the other DH convention).
//!
//! # Tolerances
//!
//! Every tolerance is `factor * scale`, with `scale` a bound on the size of the quantity
//! compared, built from the model (see [`Scales`]), and `factor` chosen from the method:
//!
//! - Two exact algorithms compared in floating point (RNEA against CRBA, gravity against
//!   RNEA, standard against modified DH): both perform a few dozen dependent roundings of
//!   size `eps = 2.2e-16` per joint, so they agree to about `n * 10 * eps * scale < 1e-14
//!   scale`; we allow `ROUND_OFF = 1e-12` (100x margin, still far below any modelling error).
//! - Central differences with step `H = 1e-5` of a unit-scale function `f`: truncation
//!   `H^2 / 6 |f'''| ~ 2e-11 scale` plus cancellation `k eps |f| / H ~ k 2e-11 scale`
//!   (`k` a few roundings in evaluating `f`), so about `1e-10 scale`; we allow
//!   `FINITE_DIFFERENCE = 1e-8` (100x margin). A wrong term (a missing Coriolis term, a
//!   wrong sign, a lever arm about the wrong point) is of size `scale`, 1e8 times larger.
//!   `H = 1e-5 ~ eps^(1/3)` is the step that balances the two error terms.

mod common;

use common::strategies::{trajectory, Draws};
use proptest::prelude::*;
use scriber::algorithm;
use scriber::math::{Mat3, MatN, Vec3, VecN, Wrench};
use scriber::model::dh::{Convention, DhJoint, DhRobot, DhTool};
use scriber::model::robot_file;
use scriber::spatial::Transform;
use scriber::{catalog, Data, Error, JointKind, Model};
use std::f64::consts::{FRAC_PI_2, PI};
use std::path::PathBuf;
use std::sync::OnceLock;

/// Relative agreement of two exact algorithms in f64 (see the module docs).
const ROUND_OFF: f64 = 1e-12;
/// Relative agreement of a central difference with step [`H`] (see the module docs).
const FINITE_DIFFERENCE: f64 = 1e-8;
/// Central-difference step, in rad, m or s.
const H: f64 = 1e-5;
/// Standard gravity, m/s^2.
const G0: f64 = 9.81;

// ---------------------------------------------------------------------------------------
// Fixtures
// ---------------------------------------------------------------------------------------

fn data_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data")
}

fn robots_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("robots")
}

fn read_text(path: &PathBuf) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

fn description(file: &str) -> DhRobot {
    let path = data_dir().join(file);
    robot_file::parse(&read_text(&path), &path.display().to_string()).unwrap()
}

fn ur3_description() -> DhRobot {
    description("ur3.toml")
}

fn puma_description() -> DhRobot {
    description("puma_mdh.toml")
}

fn ur3() -> &'static Model {
    static MODEL: OnceLock<Model> = OnceLock::new();
    MODEL.get_or_init(|| ur3_description().to_model().unwrap())
}

fn puma() -> &'static Model {
    static MODEL: OnceLock<Model> = OnceLock::new();
    MODEL.get_or_init(|| puma_description().to_model().unwrap())
}

#[allow(clippy::too_many_arguments)]
fn row(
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
        max_torque: None,
    }
}

/// A revolute-prismatic-revolute arm with products of inertia, offsets on every parameter
/// and a tool with mass, in the given convention.
fn rpr_description(convention: Convention) -> DhRobot {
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

fn rpr_standard() -> Model {
    rpr_description(Convention::Standard).to_model().unwrap()
}

fn rpr_modified() -> Model {
    rpr_description(Convention::Modified).to_model().unwrap()
}

/// UR3 of `tests/data/ur3.toml` with another gravity vector.
fn ur3_with_gravity(gravity: [f64; 3]) -> Model {
    let mut robot = ur3_description();
    robot.name = format!("ur3 with gravity {gravity:?}");
    robot.gravity = gravity;
    robot.to_model().unwrap()
}

/// Every model the generic physics checks run on: both file models, both prismatic arms,
/// gravity in odd directions.
fn all_models() -> Vec<Model> {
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
// Small numeric helpers (approx is not a dev-dependency)
// ---------------------------------------------------------------------------------------

fn max_abs(v: impl IntoIterator<Item = f64>) -> f64 {
    v.into_iter().fold(0.0, |m, x| m.max(x.abs()))
}

fn assert_close(what: &str, got: &[f64], want: &[f64], tol: f64) {
    assert_eq!(got.len(), want.len(), "{what}: length");
    let err = max_abs(got.iter().zip(want).map(|(g, w)| g - w));
    assert!(
        err <= tol,
        "{what}: max error {err:.3e} > tolerance {tol:.3e}\n  got  {got:?}\n  want {want:?}"
    );
}

fn assert_close_matrix(what: &str, got: &MatN, want: &MatN, tol: f64) {
    assert_eq!(got.shape(), want.shape(), "{what}: shape");
    let err = (got - want).abs().max();
    assert!(
        err <= tol,
        "{what}: max error {err:.3e} > tolerance {tol:.3e}\n  got  {got}\n  want {want}"
    );
}

fn jacobian_as_matrix(model: &Model, data: &mut Data, q: &[f64]) -> MatN {
    let j = algorithm::jacobian(model, data, q);
    MatN::from_fn(6, model.dof(), |r, c| j[(r, c)])
}

fn unit(n: usize, i: usize) -> Vec<f64> {
    let mut e = vec![0.0; n];
    e[i] = 1.0;
    e
}

fn shifted(q: &[f64], direction: &[f64], step: f64) -> Vec<f64> {
    q.iter().zip(direction).map(|(x, d)| x + step * d).collect()
}

/// `w` with `skew(w) = (m - m^T) / 2`.
fn vee_of_antisymmetric_part(m: &Mat3) -> Vec3 {
    Vec3::new(
        m[(2, 1)] - m[(1, 2)],
        m[(0, 2)] - m[(2, 0)],
        m[(1, 0)] - m[(0, 1)],
    ) * 0.5
}

/// Central-difference angular velocity (base axes) of a rotation sampled at `t - h` and
/// `t + h`: `R(t+h) R(t-h)^T = exp(2 h skew(w) + O(h^3))` (the second-order terms cancel by
/// symmetry), and `vee` of its antisymmetric part is `sin(2 h |w|) w / |w| = 2 h w + O(h^3)`.
fn angular_rate(r_plus: &Mat3, r_minus: &Mat3, h: f64) -> Vec3 {
    vee_of_antisymmetric_part(&(r_plus * r_minus.transpose())) / (2.0 * h)
}

/// Bounds on the sizes of a model's quantities, for the tolerances.
struct Scales {
    /// m: bound on any distance from the base to a joint origin, centre of mass or the TCP.
    length: f64,
    /// kg m^2: bound on the entries of `M(q)`.
    inertia: f64,
    /// N m: bound on the entries of `g(q)`.
    gravity: f64,
}

impl Scales {
    fn of(model: &Model) -> Scales {
        let chain: f64 = model
            .joints()
            .iter()
            .map(|j| j.parent_from_joint.translation.norm() + j.joint_from_link.translation.norm())
            .sum();
        let stroke = 0.4
            * model
                .joints()
                .iter()
                .filter(|j| j.kind == JointKind::Prismatic)
                .count() as f64;
        let com = max_abs(model.bodies().iter().map(|b| b.com.norm()));
        let length = 1.0 + chain + stroke + model.joint_from_tcp().translation.norm() + com;
        let mass = model.total_mass();
        let rotational: f64 = model.bodies().iter().map(|b| b.inertia.trace()).sum();
        Scales {
            length,
            inertia: mass * length * length + rotational,
            gravity: mass * model.gravity().norm() * length,
        }
    }
}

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

/// One rigid body as a DH description gives it: `base_from_frame` of the frame its
/// inertial is given in, mass, centre of mass and inertia about it in that frame.
struct DescribedBody {
    base_from_frame: Transform,
    mass: f64,
    com: Vec3,
    inertia: Mat3,
}

fn inertia_matrix([ixx, iyy, izz, ixy, ixz, iyz]: [f64; 6]) -> Mat3 {
    Mat3::new(ixx, ixy, ixz, ixy, iyy, iyz, ixz, iyz, izz)
}

/// The bodies straight from the model's DH description, placed by forward kinematics at
/// `q`: link `i` in link frame `i` (`base_from_link[i]`), the tool in the TCP frame. This
/// does not use `Model::bodies()`, so it checks how the library moved the link inertials
/// into joint frames and merged the tool into the last body.
fn described_bodies(model: &Model, data: &mut Data, q: &[f64]) -> Vec<DescribedBody> {
    let robot = model
        .description()
        .expect("models built from DH tables keep them");
    algorithm::forward_kinematics(model, data, q);
    let mut bodies: Vec<DescribedBody> = robot
        .joints
        .iter()
        .zip(&data.base_from_link)
        .map(|(row, frame)| DescribedBody {
            base_from_frame: *frame,
            mass: row.mass,
            com: Vec3::from(row.com),
            inertia: inertia_matrix(row.inertia),
        })
        .collect();
    if let Some(tool) = &robot.tool {
        bodies.push(DescribedBody {
            base_from_frame: data.base_from_tcp,
            mass: tool.mass,
            com: Vec3::from(tool.com),
            inertia: inertia_matrix(tool.inertia),
        });
    }
    bodies
}

/// `P(q) = -sum_k m_k gravity . c_k` over the [`described_bodies`].
fn potential_from_description(model: &Model, data: &mut Data, q: &[f64]) -> f64 {
    let g = model.gravity();
    described_bodies(model, data, q)
        .iter()
        .map(|b| -b.mass * g.dot(&b.base_from_frame.transform_point(&b.com)))
        .sum()
}

fn kinetic_energy(model: &Model, data: &mut Data, q: &[f64], qd: &[f64]) -> f64 {
    let m = algorithm::mass_matrix(model, data, q);
    let v = VecN::from_column_slice(qd);
    0.5 * v.dot(&(m * &v))
}

// ---------------------------------------------------------------------------------------
// Generic checks
// ---------------------------------------------------------------------------------------

/// Test 1: every Jacobian column against central differences of forward kinematics, and the
/// TCP-axes Jacobian against `diag(R^T, R^T) J`.
fn check_jacobian_fd(model: &Model, q: &[f64]) {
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

/// Test 2: `g(q)` equals inverse dynamics at rest, the static torque without wrench, and the
/// gradient of the potential energy.
fn check_gravity(model: &Model, q: &[f64]) {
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

/// Test 3: `rnea(q, qd, qdd, F) = M qdd + nle(q, qd) - J^T F`, and the static torque is
/// `rnea(q, 0, 0, F)`.
fn check_rnea_decomposition(model: &Model, q: &[f64], qd: &[f64], qdd: &[f64], wrench: &Wrench) {
    let mut data = Data::new(model);
    let n = model.dof();
    let m = algorithm::mass_matrix(model, &mut data, q).clone();
    let nle = algorithm::nonlinear_effects(model, &mut data, q, qd).clone();
    let j = jacobian_as_matrix(model, &mut data, q);
    let f = VecN::from_column_slice(wrench);
    let want = &m * VecN::from_column_slice(qdd) + &nle - j.transpose() * &f;
    let tau = algorithm::rnea(model, &mut data, q, qd, qdd, wrench).clone();
    let scale = n as f64 * m.abs().max() * max_abs(qdd.iter().copied())
        + nle.amax()
        + 6.0 * j.abs().max() * max_abs(wrench.iter().copied())
        + Scales::of(model).gravity;
    assert_close(
        &format!(
            "{}: rnea vs M qdd + nle - J^T F at q = {q:?}, qd = {qd:?}",
            model.name()
        ),
        tau.as_slice(),
        want.as_slice(),
        ROUND_OFF * scale,
    );
    let zeros = vec![0.0; n];
    let static_rnea = algorithm::rnea(model, &mut data, q, &zeros, &zeros, wrench).clone();
    let static_torque = algorithm::static_torque(model, &mut data, q, wrench).clone();
    assert_close(
        &format!("{}: static_torque vs rnea(q, 0, 0, F)", model.name()),
        static_torque.as_slice(),
        static_rnea.as_slice(),
        ROUND_OFF * scale,
    );
}

/// Test 3/4: `M(q)` symmetric positive definite, and column `j` is `rnea(q, 0, e_j, 0) - g`.
fn check_mass_matrix(model: &Model, q: &[f64]) {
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

/// Test 3/4: the velocity terms `nle(q, qd) - g(q)` equal the Christoffel form built from
/// central differences of `M(q)`: `c_i = sum_jk (dM_ij/dq_k - dM_jk/dq_i / 2) qd_j qd_k`.
fn check_coriolis_christoffel(model: &Model, q: &[f64], qd: &[f64]) {
    let mut data = Data::new(model);
    let n = model.dof();
    let scales = Scales::of(model);
    let dm: Vec<MatN> = (0..n)
        .map(|k| {
            let e = unit(n, k);
            let plus = algorithm::mass_matrix(model, &mut data, &shifted(q, &e, H)).clone();
            let minus = algorithm::mass_matrix(model, &mut data, &shifted(q, &e, -H)).clone();
            (plus - minus) / (2.0 * H)
        })
        .collect();
    let want: Vec<f64> = (0..n)
        .map(|i| {
            let mut c = 0.0;
            for j in 0..n {
                for k in 0..n {
                    c += (dm[k][(i, j)] - 0.5 * dm[i][(j, k)]) * qd[j] * qd[k];
                }
            }
            c
        })
        .collect();
    let g = algorithm::gravity(model, &mut data, q).clone();
    let c = algorithm::nonlinear_effects(model, &mut data, q, qd).clone() - g;
    // Each dM entry carries the finite-difference error `FINITE_DIFFERENCE * inertia`; the
    // sum weights it by at most `(sum |qd|)^2`.
    let speed: f64 = qd.iter().map(|x| x.abs()).sum();
    let tol = FINITE_DIFFERENCE * scales.inertia * speed * speed + ROUND_OFF * scales.gravity;
    assert_close(
        &format!(
            "{}: C(q, qd) qd vs Christoffel symbols of M at q = {q:?}, qd = {qd:?}",
            model.name()
        ),
        c.as_slice(),
        &want,
        tol,
    );
}

/// Test 4: `qd^T M qd / 2` equals the kinetic energy summed over the bodies of the DH
/// description (links and tool, see [`described_bodies`]),
/// `sum_k m_k |v_k|^2 / 2 + w_k^T I_k w_k / 2`, with the centre-of-mass velocities `v_k` and
/// angular velocities `w_k` taken by central differences of forward kinematics along `qd`.
fn check_kinetic_energy_of_bodies(model: &Model, q: &[f64], qd: &[f64]) {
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

/// Test 4: power balance along a trajectory, `qd . (tau - g) = dT/dt` without wrench, with
/// `dT/dt` by central differences in time of `T(q(t), qd(t))`.
fn check_power_balance(model: &Model, rng: &mut Draws) {
    let mut data = Data::new(model);
    let path = rng.draw(trajectory(model));
    // T is bounded by `inertia * speed^2 / 2`; each time derivative brings at most a factor of
    // `2 * max_frequency` (T is quadratic in the trajectory), so `|T'''| <= (2 w)^3 T_max` and
    // the central difference is good to `FINITE_DIFFERENCE * (1 + 2 w)^3 * T_max`.
    let energy = 0.5 * Scales::of(model).inertia * path.speed().powi(2);
    let tol = FINITE_DIFFERENCE * (1.0 + 2.0 * path.max_frequency()).powi(3) * energy;
    for step in 0..8 {
        let t = 0.37 * step as f64;
        let (q, qd, qdd) = (path.q(t), path.qd(t), path.qdd(t));
        let tau = algorithm::rnea(model, &mut data, &q, &qd, &qdd, &[0.0; 6]).clone();
        let g = algorithm::gravity(model, &mut data, &q).clone();
        let power = VecN::from_column_slice(&qd).dot(&(tau - g));
        let t_plus = kinetic_energy(model, &mut data, &path.q(t + H), &path.qd(t + H));
        let t_minus = kinetic_energy(model, &mut data, &path.q(t - H), &path.qd(t - H));
        let rate = (t_plus - t_minus) / (2.0 * H);
        assert_close(
            &format!("{}: qd . (tau - g) vs dT/dt at t = {t} s", model.name()),
            &[power],
            &[rate],
            tol,
        );
    }
}

// ---------------------------------------------------------------------------------------
// 1. Jacobian vs finite differences
// ---------------------------------------------------------------------------------------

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

// ---------------------------------------------------------------------------------------
// 2. Gravity
// ---------------------------------------------------------------------------------------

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

// ---------------------------------------------------------------------------------------
// 3. Inverse dynamics decomposition and the mass matrix
// ---------------------------------------------------------------------------------------

#[test]
fn rnea_is_mass_matrix_plus_nonlinear_effects_minus_jacobian_transpose_wrench() {
    let mut rng = Draws::seeded(3);
    for model in all_models() {
        for _ in 0..10 {
            let q = rng.q(&model);
            let qd = rng.vector(model.dof(), 2.0);
            let qdd = rng.vector(model.dof(), 4.0);
            let wrench = rng.wrench();
            check_rnea_decomposition(&model, &q, &qd, &qdd, &wrench);
        }
    }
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
fn velocity_terms_match_christoffel_symbols_of_the_mass_matrix() {
    let mut rng = Draws::seeded(5);
    for model in all_models() {
        for _ in 0..4 {
            let q = rng.q(&model);
            let qd = rng.vector(model.dof(), 1.5);
            check_coriolis_christoffel(&model, &q, &qd);
        }
    }
}

// ---------------------------------------------------------------------------------------
// 4. Energy and power
// ---------------------------------------------------------------------------------------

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

#[test]
fn power_balance_along_smooth_trajectories() {
    let mut rng = Draws::seeded(7);
    for model in all_models() {
        for _ in 0..3 {
            check_power_balance(&model, &mut rng);
        }
    }
}

// ---------------------------------------------------------------------------------------
// 5. Standard vs modified DH
// ---------------------------------------------------------------------------------------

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
fn standard_to_modified(standard: &DhRobot) -> DhRobot {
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
fn ur3_generalized() -> DhRobot {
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

// ---------------------------------------------------------------------------------------
// 6. Planar 2R arm against closed-form expressions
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
struct Planar {
    l: [f64; 2],
    m: [f64; 2],
    lc: [f64; 2],
    izz: [f64; 2],
}

impl Planar {
    fn point_masses() -> Planar {
        Planar {
            l: [0.45, 0.3],
            m: [1.7, 0.9],
            lc: [0.45, 0.3],
            izz: [0.0, 0.0],
        }
    }
    fn rods() -> Planar {
        let (l, m) = ([0.5, 0.35], [2.3, 1.1]);
        Planar {
            l,
            m,
            lc: [l[0] / 2.0, l[1] / 2.0],
            izz: [m[0] * l[0] * l[0] / 12.0, m[1] * l[1] * l[1] / 12.0],
        }
    }
    fn mass_matrix(&self, q: &[f64]) -> MatN {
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
    fn coriolis(&self, q: &[f64], qd: &[f64]) -> Vec<f64> {
        let h = self.m[1] * self.l[0] * self.lc[1] * q[1].sin();
        vec![-h * (2.0 * qd[0] * qd[1] + qd[1] * qd[1]), h * qd[0] * qd[0]]
    }
    fn gravity(&self, q: &[f64]) -> Vec<f64> {
        let Planar { l, m, lc, .. } = *self;
        let (c1, c12) = (q[0].cos(), (q[0] + q[1]).cos());
        vec![
            G0 * ((m[0] * lc[0] + m[1] * l[0]) * c1 + m[1] * lc[1] * c12),
            G0 * m[1] * lc[1] * c12,
        ]
    }
    fn tcp(&self, q: &[f64]) -> [f64; 3] {
        let [l1, l2] = self.l;
        [
            l1 * q[0].cos() + l2 * (q[0] + q[1]).cos(),
            l1 * q[0].sin() + l2 * (q[0] + q[1]).sin(),
            0.0,
        ]
    }
    fn jacobian(&self, q: &[f64]) -> MatN {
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

fn planar_2r(p: &Planar) -> Model {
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

// ---------------------------------------------------------------------------------------
// 7. Prismatic joints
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

// ---------------------------------------------------------------------------------------
// 8. Gravity in other directions
// ---------------------------------------------------------------------------------------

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

// ---------------------------------------------------------------------------------------
// 9. Model validation errors
// ---------------------------------------------------------------------------------------

fn expect_error(robot: &DhRobot, what: &str, needles: &[&str]) -> Error {
    let err = match robot.to_model() {
        Ok(_) => panic!("{what}: the model was accepted"),
        Err(e) => e,
    };
    let message = err.to_string();
    for needle in needles {
        assert!(
            message.contains(needle),
            "{what}: message {message:?} should contain {needle:?}"
        );
    }
    err
}

#[test]
fn invalid_models_are_rejected_naming_joint_and_field() {
    let base = ur3_description();
    let with = |change: &dyn Fn(&mut DhRobot)| {
        let mut robot = base.clone();
        change(&mut robot);
        robot
    };

    let err = expect_error(
        &with(&|r| r.joints[2].mass = -1.0),
        "negative mass",
        &["joint 3", "mass"],
    );
    assert!(
        matches!(
            err,
            Error::InvalidJoint {
                joint: 3,
                field: "mass",
                ..
            }
        ),
        "{err:?}"
    );
    expect_error(
        &with(&|r| r.joints[2].mass = f64::NAN),
        "NaN mass",
        &["joint 3", "mass"],
    );
    let err = expect_error(
        &with(&|r| r.joints[2].inertia = [1e-3, 1e-3, 3e-3, 0.0, 0.0, 0.0]),
        "triangle inequality",
        &["joint 3", "inertia", "triangle"],
    );
    assert!(
        matches!(
            err,
            Error::InvalidJoint {
                joint: 3,
                field: "inertia",
                ..
            }
        ),
        "{err:?}"
    );
    expect_error(
        &with(&|r| r.joints[1].inertia = [-1e-3, 1e-3, 1e-3, 0.0, 0.0, 0.0]),
        "negative moment",
        &["joint 2", "inertia", "positive semi-definite"],
    );
    let err = expect_error(&with(&|r| r.joints[1].a = f64::NAN), "NaN a", &["joint 2", "`a`"]);
    assert!(
        matches!(
            err,
            Error::InvalidJoint {
                joint: 2,
                field: "a",
                ..
            }
        ),
        "{err:?}"
    );
    expect_error(
        &with(&|r| r.joints[4].d = f64::INFINITY),
        "infinite d",
        &["joint 5", "`d`"],
    );
    expect_error(
        &with(&|r| r.joints[0].alpha = f64::NEG_INFINITY),
        "infinite alpha",
        &["joint 1", "`alpha`"],
    );
    expect_error(
        &with(&|r| r.joints[5].theta = f64::NAN),
        "NaN theta",
        &["joint 6", "`theta`"],
    );
    expect_error(
        &with(&|r| r.joints[0].com = [0.0, f64::NAN, 0.0]),
        "NaN com",
        &["joint 1", "com"],
    );
    let err = expect_error(
        &with(&|r| r.joints[3].limits = Some([1.0, -1.0])),
        "lower > upper",
        &["joint 4", "limits"],
    );
    assert!(
        matches!(
            err,
            Error::InvalidJoint {
                joint: 4,
                field: "limits",
                ..
            }
        ),
        "{err:?}"
    );
    expect_error(
        &with(&|r| r.joints[1].max_velocity = Some(0.0)),
        "zero speed",
        &["joint 2", "max_velocity"],
    );
    expect_error(
        &with(&|r| r.joints[5].max_torque = Some(-1.0)),
        "negative torque",
        &["joint 6", "max_torque"],
    );
    let err = expect_error(&with(&|r| r.joints.clear()), "no joints", &["no joints"]);
    assert!(matches!(err, Error::NoJoints), "{err:?}");

    // The tool's own fields.
    let puma = puma_description();
    let mut robot = puma.clone();
    robot.tool.as_mut().unwrap().mass = -0.05;
    expect_error(&robot, "negative tool mass", &["tool", "mass"]);
    let mut robot = puma.clone();
    robot.tool.as_mut().unwrap().inertia = [1e-5, 1e-5, 3e-5, 0.0, 0.0, 0.0];
    expect_error(&robot, "tool inertia", &["tool", "inertia"]);

    // Valid limits with lower == upper and the unchanged files are accepted.
    assert!(with(&|r| r.joints[3].limits = Some([0.5, 0.5]))
        .to_model()
        .is_ok());
    assert!(base.to_model().is_ok() && puma.to_model().is_ok());
}

/// Robot file text with the first occurrence of `from` replaced, and the 1-based line of the
/// replacement.
fn edited_file(file: &str, from: &str, to: &str) -> (String, usize) {
    let text = read_text(&data_dir().join(file));
    let at = text
        .find(from)
        .unwrap_or_else(|| panic!("{file} has no {from:?}"));
    let line = text[..at].lines().count() + 1;
    (text.replacen(from, to, 1), line)
}

#[test]
fn invalid_robot_files_are_rejected_naming_file_joint_and_field() {
    // A value error inside a file: the file, the joint and the field.
    let (text, _) = edited_file("ur3.toml", "mass = 1.26", "mass = -1.26");
    let message = robot_file::model_from_str(&text, "arm.toml")
        .unwrap_err()
        .to_string();
    for needle in ["arm.toml", "joint 3", "mass"] {
        assert!(message.contains(needle), "{message:?} should contain {needle:?}");
    }
    let (text, _) = edited_file(
        "ur3.toml",
        "inertia = [0.001, 0.001, 0.001",
        "inertia = [0.001, 0.001, 0.003",
    );
    let message = robot_file::model_from_str(&text, "arm.toml")
        .unwrap_err()
        .to_string();
    for needle in ["arm.toml", "joint 1", "inertia"] {
        assert!(message.contains(needle), "{message:?} should contain {needle:?}");
    }
    // A misspelt key in joint 3: the file, the line and the key (serde reports the position
    // in the file, not the index of the [[joints]] table).
    let (text, line) = edited_file("ur3.toml", "mass = 1.26", "masss = 1.26");
    let message = robot_file::model_from_str(&text, "arm.toml")
        .unwrap_err()
        .to_string();
    for needle in [
        "arm.toml".to_string(),
        format!("line {line}"),
        "masss".to_string(),
    ] {
        assert!(message.contains(&needle), "{message:?} should contain {needle:?}");
    }
    let (text, line) = edited_file(
        "puma_mdh.toml",
        "rpy = [0.0, 0.0, 0.0]",
        "rpy = [0.0, 0.0, 0.0]\ncolour = 1",
    );
    let message = robot_file::parse(&text, "pen.toml").unwrap_err().to_string();
    for needle in [
        "pen.toml".to_string(),
        format!("line {}", line + 1),
        "colour".to_string(),
    ] {
        assert!(message.contains(&needle), "{message:?} should contain {needle:?}");
    }
    let message = robot_file::model_from_str("name = \"x\"\njoints = []\n", "empty.toml")
        .unwrap_err()
        .to_string();
    assert!(
        message.contains("empty.toml") && message.contains("no joints"),
        "{message:?}"
    );
}

#[test]

fn last_link_is_validated_on_its_own_when_a_tool_is_attached() {
    // puma_mdh.toml has a 0.05 kg tool. Joint 6 alone is impossible in both cases below, but
    // `DhRobot::to_model` validates `bodies[5]` after merging the tool into it.
    let mut robot = puma_description();
    robot.joints[5].mass = -0.01; // merged with the tool: 0.04 kg, accepted
    expect_error(
        &robot,
        "negative last-link mass under a tool",
        &["joint 6", "mass"],
    );
    let mut robot = puma_description();
    robot.joints[5].inertia = [0.0, 0.0, 1e-4, 0.0, 0.0, 0.0]; // 0 + 0 < 1e-4; the tool's parallel-axis terms hide it
    expect_error(
        &robot,
        "triangle-breaking last-link inertia under a tool",
        &["joint 6", "inertia"],
    );
}

// ---------------------------------------------------------------------------------------
// 10. Robot-file round trip
// ---------------------------------------------------------------------------------------

fn check_round_trip(what: &str, robot: &DhRobot) {
    let text = robot_file::to_toml(robot);
    let back = robot_file::parse(&text, what).unwrap_or_else(|e| panic!("{what}: {e}\n{text}"));
    assert_eq!(&back, robot, "{what}: description after the round trip\n{text}");
    let model = robot.to_model().unwrap_or_else(|e| panic!("{what}: {e}"));
    let model_back = back.to_model().unwrap();
    assert_eq!(model_back, model, "{what}: model after the round trip");
    assert_eq!(model_back.description(), Some(robot));
}

#[test]
fn robot_files_round_trip_to_equal_descriptions_and_models() {
    for file in ["ur3.toml", "puma_mdh.toml"] {
        check_round_trip(file, &description(file));
    }
    let names: Vec<&str> = catalog::names().collect();
    assert!(!names.is_empty());
    for name in names {
        let model = catalog::load(name).unwrap();
        let robot = model
            .description()
            .expect("a built-in model keeps its DH description")
            .clone();
        check_round_trip(name, &robot);
        let back =
            robot_file::model_from_str(&robot_file::to_toml(&robot), &format!("built-in {name}")).unwrap();
        assert_eq!(back, model, "{name}: catalog model after the round trip");
    }
    // Every shipped robot file, built in or not.
    let mut files: Vec<PathBuf> = std::fs::read_dir(robots_dir())
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    files.sort();
    assert!(!files.is_empty());
    for path in files {
        let what = path.display().to_string();
        check_round_trip(&what, &robot_file::parse(&read_text(&path), &what).unwrap());
    }
    // Models built in code: prismatic joints, tools, and floats without short decimals.
    check_round_trip("rpr standard", &rpr_description(Convention::Standard));
    check_round_trip("rpr modified", &rpr_description(Convention::Modified));
    check_round_trip("generalized ur3", &ur3_generalized());
    check_round_trip("ur3 modified", &standard_to_modified(&ur3_description()));
    let mut awkward = rpr_description(Convention::Modified);
    awkward.gravity = [0.1 + 0.2, -1.0 / 3.0, -G0 * PI];
    awkward.joints[0].a = 1e-300;
    awkward.joints[0].d = 5e-324;
    awkward.joints[1].theta = -0.0;
    awkward.joints[2].mass = 1.0 / 7.0;
    // Extreme but inside scriber::limits (joint values within 1000, torques up to 1e7).
    awkward.joints[2].limits = Some([-(1000.0 - 1e-12), 2.0_f64.sqrt()]);
    awkward.joints[2].max_velocity = Some(f64::MIN_POSITIVE);
    awkward.joints[2].max_torque = Some(1e7 * (1.0 - f64::EPSILON));
    check_round_trip("awkward floats", &awkward);
}
