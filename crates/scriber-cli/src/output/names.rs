//! The files a draw run writes into its output folder, named once.

/// One row a kept sample ([`csv`](super::csv)).
pub const TRAJECTORY: &str = "trajectory.csv";
/// The summary and verdict ([`json`](super::json)).
pub const SUMMARY: &str = "summary.json";
/// The drawn shape on the wall ([`figures`](super::figures)).
pub const SHAPE_SVG: &str = "shape.svg";
/// The drawn shape, as a picture.
pub const SHAPE_PNG: &str = "shape.png";
/// The joint torques over time.
pub const TORQUES_SVG: &str = "torques.svg";
/// The joint torques, as a picture.
pub const TORQUES_PNG: &str = "torques.png";
/// The fastest timing's pen speed by binding limit (`timing.fastest = true` only).
pub const SPEED_SVG: &str = "speed.svg";
/// The same, as a picture.
pub const SPEED_PNG: &str = "speed.png";
/// The HTML report ([`report`](super::report)).
pub const REPORT: &str = "report.html";

/// Every name a draw run writes. Anything else in the output folder is the user's and is
/// carried over to the new set ([`set`](super::set)).
pub const ALL: [&str; 9] = [
    TRAJECTORY,
    SUMMARY,
    SHAPE_SVG,
    SHAPE_PNG,
    TORQUES_SVG,
    TORQUES_PNG,
    SPEED_SVG,
    SPEED_PNG,
    REPORT,
];

/// One row a run of a sweep (`scriber sweep`).
pub const SWEEP_CSV: &str = "sweep.csv";
/// The sweep's rows as JSON lines, with each run's verdict lines.
pub const SWEEP_JSONL: &str = "sweep.jsonl";
/// The heatmap of the first two varied keys.
pub const HEATMAP_SVG: &str = "heatmap.svg";
/// The heatmap, as a picture.
pub const HEATMAP_PNG: &str = "heatmap.png";

/// What a shard of a sweep (`--shard I/N`) ran: the grid, the scenario and its slice.
pub const SHARD_JSON: &str = "shard.json";

/// Every name a sweep writes, sharded or not; anything else in its output folder is the
/// user's.
pub const SWEEP_ALL: [&str; 5] = [SWEEP_CSV, SWEEP_JSONL, HEATMAP_SVG, HEATMAP_PNG, SHARD_JSON];

/// The best placement found by `scriber place`, as a runnable scenario.
pub const PLACE_BEST: &str = "best.toml";
/// Every placement `scriber place` tried.
pub const PLACE_CANDIDATES: &str = "candidates.csv";
/// Every name `scriber place` writes; anything else in its output folder is the user's.
pub const PLACE_ALL: [&str; 2] = [PLACE_BEST, PLACE_CANDIDATES];
