//! Robot models: the DH conventions and validation, robot files, the URDF loader, and the
//! kernels on the models of `tests/data` and `examples/urdf/` against Pinocchio.

mod dh_conventions;
mod reference;
mod robot_file;
mod urdf_edges;
mod urdf_loader;
mod urdf_reference;
mod urdf_refusals;
mod validation;
