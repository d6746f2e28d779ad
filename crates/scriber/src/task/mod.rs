//! Drawing tasks: a pen on a robot's TCP traces a drawing on a wall while pressing on it.
//!
//! - [`Wall`], a plane with in-plane axes; drawings live in wall coordinates `(right, up)`, m.
//! - [`drawing`], shapes (line, polyline, arc, circle, rectangle, polygon, the report's arch,
//!   svg, text) compiled into strokes of [`drawing::Segment`]s joined by pen-up moves.
//! - [`order`], stroke order: greedy nearest neighbour, 2-opt and Or-opt to shorten
//!   pen-up travel.
//! - [`timing`], how fast each segment is traced (the report's constant speed per segment,
//!   or a trapezoidal speed profile), and where the samples fall.
//! - [`ik`], numeric inverse kinematics for the start pose.
//! - [`redundancy`], what arms with more than six joints do with their spare freedom (stay
//!   near mid-range and near the start posture), and joint-limit margins of a run.
//! - [`simulate`], joint motion by resolved-rate integration along the path, and joint
//!   torques with the wall's reaction (quasi-static or full dynamics), streamed sample by
//!   sample.
//! - [`summary`], statistics of a run (the report's max/min/mean and more) and violations.
//! - [`warning`], the typed warnings of a run (singular Jacobian, acceleration spikes,
//!   broken limits, an open shape).
//! - [`verdict`], what a person acts on: feasible or not, the limiting joint, the first
//!   violation of each kind, the force headroom; [`clearance`], the links' capsules against
//!   the wall; [`reach`], the early out-of-reach check.
//! - [`scenario`], the TOML scenario format and the founding report's default scenario.
//! - [`report_replica`], the report's script, mistakes included, to explain its table.
//! - [`svg`] and [`text`], strokes (polylines the pen draws without lifting) from an SVG
//!   file and from text in a single-stroke font.

pub mod clearance;
pub mod drawing;
pub mod ik;
pub mod order;
pub mod reach;
pub mod redundancy;
pub mod report_replica;
pub mod scenario;
pub mod simulate;
pub mod spike;
pub mod summary;
pub mod svg;
pub mod text;
pub mod timing;
pub mod verdict;
mod wall;
pub mod warning;

pub use wall::Wall;
