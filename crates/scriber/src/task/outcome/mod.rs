//! What a run yields, as data: every output (terminal, `summary.json`, report) is a view of
//! these values.
//!
//! - [`summary`]: the statistics of a run, accumulated sample by sample.
//! - [`warning`]: the typed warnings of a run (singular Jacobian, acceleration spikes,
//!   broken limits, an open shape).
//! - [`violation`]: each broken limit, stored once.
//! - [`verdict`]: what a person acts on: feasible or not, the limiting joint, the first
//!   violation of each kind, the force headroom.

mod record;
pub mod summary;
pub mod verdict;
pub mod violation;
pub mod warning;
