//! The library's integration tests, in one test binary: one link of the crate instead of one
//! per test file. The modules follow the library's own: `algorithm/` checks each kernel
//! against physics, `model/` the DH tables, robot files and URDFs (and the Pinocchio
//! references), `drawing/` the shapes, SVG, text and stroke order, `simulate/` the runs and
//! their spikes, `outcome/` the summary and verdict; the rest check the scenario's errors and
//! limits, the file readers, arms with more than six joints, and properties of random robots.
//! Helpers shared between them are in `common/`.

mod algorithm;
mod common;
mod drawing;
mod errors;
mod limits;
mod model;
mod outcome;
mod overrides;
mod properties;
mod readers;
mod redundancy;
mod simulate;
