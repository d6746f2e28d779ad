//! The algorithms, one a file. Each takes `(&Model, &mut Data, ...)`, fills [`Data`] and
//! returns a reference to its result; none allocates except [`manipulability`] (an SVD)
//! and [`nonlinear_effects`] for arms of more than 16 joints.
//!
//! | function | computes | fills |
//! | --- | --- | --- |
//! | [`forward_kinematics`] | every joint and link frame and the TCP, base frame | `base_from_joint`, `base_from_link`, `base_from_tcp` |
//! | [`jacobian`] | geometric Jacobian at the TCP, rows `[v; w]`, base axes | kinematics + `jacobian` |
//! | [`jacobian_tcp_axes`] | the same Jacobian in TCP-frame axes | kinematics + `jacobian`, `jacobian_tcp` |
//! | [`gravity`] | `g(q)`, the torque that holds the arm against gravity | kinematics + `gravity` |
//! | [`rnea`] | `tau = M(q) qdd + C(q, qd) qd + g(q) - J(q)^T F` | `tau` |
//! | [`nonlinear_effects`] | `C(q, qd) qd + g(q)` | `tau` |
//! | [`mass_matrix`] | `M(q)` by the composite rigid body algorithm | kinematics + `mass_matrix` |
//! | [`static_torque`] | `g(q) - J(q)^T F` | kinematics + `jacobian`, `gravity`, `tau` |
//! | [`manipulability`] | `sqrt(det(J J^T))` | kinematics + `jacobian` |
//!
//!
//! [`compare`] runs these algorithms on two models of one arm (a DH table and a URDF, say)
//! to say whether they agree.
//!
//! All lengths of `q`, `qd`, `qdd` must equal [`Model::dof`](crate::Model::dof); the
//! functions panic otherwise (check user input with
//! [`Model::check_dimension`](crate::Model::check_dimension) first).
//!
//! [`Data`]: crate::Data

pub mod compare;
mod crba;
mod gravity;
mod jacobian;
mod kinematics;
mod manipulability;
mod rnea;
mod static_torque;
pub mod topp;

pub use crba::mass_matrix;
pub use gravity::gravity;
pub use jacobian::{jacobian, jacobian_tcp_axes};
pub use kinematics::forward_kinematics;
pub use manipulability::manipulability;
pub use rnea::{nonlinear_effects, rnea};
pub use static_torque::static_torque;

pub(crate) use gravity::gravity_from_kinematics;
pub(crate) use jacobian::jacobian_from_kinematics;
pub(crate) use kinematics::joint_placements;
