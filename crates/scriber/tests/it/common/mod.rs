//! Helpers shared by the integration tests.
pub mod physics;
pub mod robots;
pub mod strategies;
