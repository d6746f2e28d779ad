//! Writes the first pass of a scenario's fastest timing as JSON: each piece's grid, joint
//! path and derivatives, torque rows and the profile scriber's TOPP-RA found, for the
//! independent check with toppra (`scripts/topp-reference/drawings.py`).
//!
//! ```text
//! cargo run --release -p scriber --example fastest_problem -- examples/whiteboard-ur5e-logo.toml out.json
//! ```
//! The scenario need not say `fastest = true`: its own timing is the reference either way.

use scriber::task::fastest::{first_pass, FastestSettings};
use scriber::task::scenario::Scenario;
use serde_json::json;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let [_, scenario, out] = args.as_slice() else {
        return Err("usage: fastest_problem SCENARIO.toml OUT.json".into());
    };
    let scenario = Scenario::load(std::path::Path::new(scenario))?;
    let task = &scenario.task;
    let pieces = first_pass(task, &FastestSettings::default())?;
    let joints = task.model.joints();
    let rows = |rows: &[scriber::algorithm::topp::Linear]| -> Vec<[f64; 5]> {
        rows.iter().map(|r| [r.a, r.b, r.c, r.lower, r.upper]).collect()
    };
    let document = json!({
        "scenario": scenario.name,
        "velocity_limit": joints.iter().map(|j| j.max_velocity).collect::<Vec<_>>(),
        "acceleration_limit": joints.iter().map(|j| j.max_acceleration).collect::<Vec<_>>(),
        "pieces": pieces.iter().map(|p| json!({
            "grid": p.grid,
            "q": p.q,
            "dq": p.dq,
            "ddq": p.ddq,
            "torque_rows": p.torque.iter().map(|r| rows(r)).collect::<Vec<_>>(),
            "x_max": p.x_max.iter().map(|x| if x.is_finite() { Some(*x) } else { None }).collect::<Vec<_>>(),
            "duration_s": p.profile.duration(),
        })).collect::<Vec<_>>(),
    });
    std::fs::write(out, serde_json::to_string(&document)?)?;
    let total: f64 = pieces.iter().map(|p| p.profile.duration()).sum();
    println!("{} pieces, {total:.6} s", pieces.len());
    Ok(())
}
