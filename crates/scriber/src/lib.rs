//! # scriber
//!
//! Kinematics, dynamics and contact-task simulation for serial robot arms that draw on
//! surfaces: *if this arm traces this drawing on this surface while pressing with this force,
//! what joint motion and what joint torques does it take, and can its motors do it?*
//!
//! The crate is split the way the physics is:
//!
//! - [`math`]: the numeric types (`Vec3`, `Jacobian`, `Wrench`, wall points `Point2`, ...).
//! - [`spatial`]: rigid transforms, rigid-body inertias, rotation vectors and angles.
//! - [`model`]: the immutable robot [`Model`] (a chain of joint placements, joint axes and
//!   body inertials), built from DH tables ([`model::dh`]), URDF files ([`model::urdf`]) or robot files
//!   ([`model::robot_file`]), and the built-in [`model::catalog`]; [`Data`] holds every
//!   scratch buffer and result, sized once from a model.
//! - [`algorithm`]: one algorithm a file: forward kinematics, Jacobian, gravity torque,
//!   recursive Newton-Euler, composite rigid body mass matrix, static torque, manipulability;
//!   and [`algorithm::compare`], which runs them on two models of one arm.
//! - [`task`]: the drawing task, in folders that follow a run's data flow: the drawing, the
//!   wall, the timing, inverse kinematics, the simulation, its outcome (summary, warnings,
//!   verdict) and the scenario file that sets it all up.
//! - [`limits`]: every bound on input, with its reason; [`io`]: bounded file reading.
//! - [`error`]: the [`Error`] every function returns, with one structured error per area
//!   (reading files, TOML, robot files, scenarios) chained by `source()`;
//!   [`toml_location`] finds a key path's line and column in a TOML file for them.
//!
//! ## Conventions (used everywhere, tested)
//!
//! - SI units: metres, radians, seconds, kilograms, newtons, newton metres. Degrees appear
//!   only at the command-line edge, behind flags that say so.
//! - Standard DH: `A_i = Rz(theta_i + q_i) Tz(d_i) Tx(a_i) Rx(alpha_i)` (prismatic:
//!   `Tz(d_i + q_i)`). Modified (Craig) DH: `A_i = Rx(alpha_i) Tx(a_i) Rz(theta_i + q_i) Tz(d_i)`.
//! - Link frame `i` is the frame after `A_i`; centres of mass and inertias of link `i` are
//!   given in it, inertias about the centre of mass as `[ixx, iyy, izz, ixy, ixz, iyz]`.
//! - Jacobians have rows `[v; w]` (linear velocity of the TCP, then angular velocity), in
//!   base-frame axes unless a function's name says otherwise.
//! - An external wrench `F = [fx, fy, fz, mx, my, mz]` is what the **environment applies to
//!   the robot** at the TCP, in base-frame components; it enters the equation of motion as
//!   `tau = M(q) qdd + C(q, qd) qd + g(q) - J(q)^T F`.
//! - `g(q)` is the torque that holds the arm still against gravity.
//!
//! ## Example
//!
//! ```
//! use scriber::{algorithm, catalog, Data};
//!
//! let model = catalog::load("ur3-report").unwrap();
//! let mut data = Data::new(&model);
//! let q = [0.0, 0.0, std::f64::consts::FRAC_PI_2, -std::f64::consts::FRAC_PI_2, 0.0, 0.0];
//! let tcp = algorithm::forward_kinematics(&model, &mut data, &q);
//! // The report's pen tip starts at (-0.2173, -0.3878, 1.03611) m.
//! assert!((tcp.translation - nalgebra::Vector3::new(-0.2173, -0.3878, 1.03611)).norm() < 1e-12);
//! // Pressing 5 N into a wall whose normal is base x: the wall pushes back with +5 N along x.
//! let wrench = [5.0, 0.0, 0.0, 0.0, 0.0, 0.0];
//! let tau = algorithm::static_torque(&model, &mut data, &q, &wrench);
//! // Joint 1 resists 5 N acting 0.3878 m from its axis.
//! assert!((tau[0] - (-5.0 * 0.3878)).abs() < 1e-9);
//! ```
#![warn(missing_docs)]

pub mod algorithm;
pub mod error;
pub mod io;
pub mod limits;
pub mod math;
pub mod model;
pub mod spatial;
pub mod task;
pub mod toml_location;

pub use error::Error;
pub use model::{catalog, Data, JointKind, Model};
