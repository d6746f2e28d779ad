//! Rigid-body spatial algebra: placements (rigid transforms), inertias, and rotations as
//! rotation vectors and angles ([`rotation`]).
//!
//! Motion and force vectors are kept as pairs of 3-vectors (`[linear; angular]` and
//! `[force; moment]`) inside the algorithms, so no 6-vector type is needed here.

mod inertia;
pub mod rotation;
mod sincos;
mod transform;

pub use inertia::Inertial;
pub use transform::Transform;
