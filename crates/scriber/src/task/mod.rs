//! Drawing tasks: a pen on a robot's TCP traces a drawing on a wall while pressing on it.
//!
//! The folders follow the data flow of a run, from what is drawn to what it costs:
//!
//! - [`drawing`]: shapes (line, polyline, arc, circle, rectangle, polygon, the report's
//!   arch, svg, text) compiled into strokes of [`drawing::Segment`]s joined by pen-up moves
//!   ([`drawing::Path`]); stroke [`order`]; strokes from [`svg`] files and [`text`].
//! - [`wall`]: the [`Wall`], a plane with in-plane axes (drawings live in wall coordinates
//!   `(right, up)`, m); the links' [`clearance`] to it; the early out-of-[`reach`] check.
//! - [`timing`]: how fast each segment is traced (the report's constant speed per segment,
//!   or a trapezoidal speed profile), and where the samples fall.
//! - [`fastest`]: the fastest timing within the arm's limits (TOPP-RA along the joint path,
//!   then checked by the simulation).
//! - [`ik`]: the damped least-squares solve the motion uses, and multi-start inverse
//!   kinematics for the start pose.
//! - [`redundancy`]: what arms with more than six joints do with their spare freedom.
//! - [`simulate`]: the [`simulate::Task`] and its [`simulate::Sample`]s; joint motion by
//!   resolved-rate integration along the path and joint torques with the wall's reaction
//!   (quasi-static or full dynamics), streamed sample by sample; the [`spike`] detector.
//! - [`outcome`]: what a run yields: the [`summary`] accumulated sample by sample, the typed
//!   [`warning`]s, each broken limit stored once, and the [`verdict`] as data.
//! - [`scenario`]: the TOML scenario format and the founding report's default scenario.
//! - [`report_replica`]: the report's script, mistakes included, to explain its table.
//!
//! The modules re-exported here (`task::order`, `task::summary`, ...) keep the paths they
//! had before the folders existed.

pub mod drawing;
pub mod fastest;
pub mod ik;
pub mod outcome;
pub mod redundancy;
pub mod report_replica;
pub mod scenario;
pub mod simulate;
pub mod timing;
pub mod wall;

pub use drawing::{fill, order, svg, text};
pub use outcome::{summary, verdict, warning};
pub use simulate::spike;
pub use wall::{clearance, reach, Wall};
