//! Physics checks of scriber's kernels that need no reference data: each kernel is checked
//! against a physical law or an independent computation (finite differences of forward
//! kinematics, of the potential and of the kinetic energy, the power balance, closed-form
//! textbook expressions, a re-derivation in the other DH convention).
//!
//! One file per kernel of `scriber::algorithm`, and `consistency.rs` for the checks that run
//! every kernel at once. The tolerances are explained in `common/physics.rs`.

mod consistency;
mod crba;
mod gravity;
mod jacobian;
mod kinematics;
mod rnea;
mod static_torque;
mod topp_drawings;
mod topp_reference;
