//! Writes sample plots with realistic data into a folder, to look at the
//! plotting module's output without running a simulation.
//!
//! ```text
//! cargo run --example plot_demo -p scriber-cli -- /tmp/plotdemo
//! ```
//!
//! Writes `torques.{svg,png}` (six joints, 5001 samples over 200 s),
//! `shape.{svg,png}` (an arch: a semicircle on a rectangle), and
//! `torques_big.{svg,png}` (one million samples with a gap of NaNs, to show
//! decimation), and prints how long each took.

// The figures, with the rest of the binary's outputs (unused here).
#[allow(dead_code, unused_imports)]
#[path = "../src/output/mod.rs"]
mod output;

use std::f64::consts::PI;
use std::path::PathBuf;
use std::time::Instant;

use anyhow::{Context, Result};
use output::figures::{write_shape, write_torques, Series, ShapePlot, TorquePlot};

fn main() -> Result<()> {
    let dir: PathBuf = std::env::args_os()
        .nth(1)
        .context("usage: plot_demo OUTPUT_DIR")?
        .into();
    std::fs::create_dir_all(&dir).with_context(|| format!("cannot create {}", dir.display()))?;

    torques(&dir)?;
    shape(&dir)?;
    big(&dir)?;
    Ok(())
}

/// Six joints of a UR3-like arm drawing for 200 s, in five segments of 40 s.
fn torques(dir: &std::path::Path) -> Result<()> {
    let n = 5001;
    let time: Vec<f64> = (0..n).map(|k| k as f64 * 200.0 / (n - 1) as f64).collect();
    let boundaries: Vec<f64> = (0..=5).map(|i| i as f64 * 40.0).collect();

    // Mean gravity torque and its swing with the pose, per joint (N m).
    let gravity_mean = [-1.75, -15.5, -5.0, -0.55, 0.08, 0.0];
    let gravity_swing = [0.15, 3.8, 1.6, 0.15, 0.04, 0.0];
    // Pen pressing on the wall, only while a segment is being drawn.
    let contact_level = [-0.12, -1.6, 0.7, -0.05, 0.02, 0.0];
    // Inertial spikes when a segment starts and stops.
    let inertial_peak = [0.1, 0.9, 0.5, 0.06, 0.03, 0.0];

    let mut gravity = vec![Vec::<f64>::new(); 6];
    let mut contact = vec![Vec::<f64>::new(); 6];
    let mut inertial = vec![Vec::<f64>::new(); 6];
    for &t in &time {
        let s = t % 40.0; // time within the segment
        let pen_down = smooth_step((s - 2.0) / 2.0) * smooth_step((38.0 - s) / 2.0);
        let accel = (-((s - 1.0) / 0.6).powi(2)).exp() - (-((s - 39.0) / 0.6).powi(2)).exp();
        for j in 0..6 {
            let phase = j as f64 * 0.7;
            gravity[j].push(
                gravity_mean[j]
                    + gravity_swing[j] * (2.0 * PI * t / 80.0 + phase).sin()
                    + 0.3 * gravity_swing[j] * (2.0 * PI * t / 13.0).sin(),
            );
            contact[j].push(contact_level[j] * pen_down);
            inertial[j].push(inertial_peak[j] * accel);
        }
    }
    let total: Vec<Vec<f64>> = (0..6)
        .map(|j| {
            (0..n)
                .map(|k| gravity[j][k] + contact[j][k] + inertial[j][k])
                .collect()
        })
        .collect();

    let series = [
        Series {
            label: "total",
            per_joint: &total,
        },
        Series {
            label: "gravity",
            per_joint: &gravity,
        },
        Series {
            label: "contact",
            per_joint: &contact,
        },
        Series {
            label: "inertial",
            per_joint: &inertial,
        },
    ];
    let labels: Vec<String> = (1..=6).map(|j| format!("joint {j}")).collect();
    let units = ["N m"; 6];
    let rated = [
        Some(56.0),
        Some(56.0),
        Some(28.0),
        Some(12.0),
        Some(12.0),
        Some(12.0),
    ];
    let plot = TorquePlot {
        title: "ur3-report: joint torques",
        time: &time,
        series: &series,
        joint_labels: &labels,
        units: &units,
        rated: &rated,
        segment_boundaries: &boundaries,
        stroke_starts: &[],
    };
    let start = Instant::now();
    write_torques(&dir.join("torques.svg"), &dir.join("torques.png"), &plot)?;
    println!(
        "torques.svg, torques.png: {} samples x 6 joints x 4 series in {:.2?}",
        n,
        start.elapsed()
    );
    Ok(())
}

/// An arch: a semicircle of radius 50 mm on a 100 mm x 50 mm rectangle,
/// drawn with a little sag and lag.
fn shape(dir: &std::path::Path) -> Result<()> {
    let mut ideal = Vec::new();
    let line = |from: [f64; 2], to: [f64; 2], steps: usize, out: &mut Vec<[f64; 2]>| {
        for i in 0..steps {
            let f = i as f64 / steps as f64;
            out.push([from[0] + f * (to[0] - from[0]), from[1] + f * (to[1] - from[1])]);
        }
    };
    line([-50.0, 0.0], [50.0, 0.0], 400, &mut ideal);
    line([50.0, 0.0], [50.0, 50.0], 200, &mut ideal);
    for i in 0..628 {
        let a = PI * i as f64 / 628.0;
        ideal.push([50.0 * a.cos(), 50.0 + 50.0 * a.sin()]);
    }
    line([-50.0, 50.0], [-50.0, 0.0], 200, &mut ideal);
    ideal.push([-50.0, 0.0]);

    // The drawn path: the arm sags under gravity further from its base (at
    // the right) and rounds the corners a little.
    let drawn: Vec<[f64; 2]> = ideal
        .iter()
        .enumerate()
        .map(|(k, p)| {
            let sag = 0.8 + 0.012 * (p[0] + 50.0);
            let wobble = 0.35 * (k as f64 * 0.05).sin();
            [p[0] + 0.25 * (k as f64 * 0.013).cos(), p[1] - sag + wobble]
        })
        .collect();

    let plot = ShapePlot {
        title: "ur3-report: shape on the wall",
        ideal: &ideal,
        drawn: &drawn,
        start: ideal[0],
        travel: &[],
        stroke_starts: &[],
    };
    let start = Instant::now();
    write_shape(&dir.join("shape.svg"), &dir.join("shape.png"), &plot)?;
    println!(
        "shape.svg, shape.png: {} points in {:.2?}",
        ideal.len(),
        start.elapsed()
    );
    Ok(())
}

/// One million samples, two joints (one prismatic), with a gap of NaNs.
fn big(dir: &std::path::Path) -> Result<()> {
    let n = 1_000_000;
    let time: Vec<f64> = (0..n).map(|k| k as f64 * 1e-3).collect();
    let mut revolute: Vec<f64> = time
        .iter()
        .map(|t| -3.0 + 0.5 * (t * 0.05).sin() + 0.05 * (t * 7.0).sin())
        .collect();
    revolute[400_000] = 2.5; // a one-sample spike that must survive decimation
    for v in &mut revolute[600_000..620_000] {
        *v = f64::NAN;
    }
    let prismatic: Vec<f64> = time.iter().map(|t| 40.0 + 5.0 * (t * 0.01).cos()).collect();
    let per_joint = vec![revolute, prismatic];
    let series = [Series {
        label: "total",
        per_joint: &per_joint,
    }];
    let plot = TorquePlot {
        title: "decimation check: 10^6 samples",
        time: &time,
        series: &series,
        joint_labels: &["joint 1".to_string(), "joint 2 (linear axis)".to_string()],
        units: &["N m", "N"],
        rated: &[Some(5.0), Some(300.0)],
        segment_boundaries: &[250.0, 500.0, 750.0],
        stroke_starts: &[],
    };
    let start = Instant::now();
    write_torques(&dir.join("torques_big.svg"), &dir.join("torques_big.png"), &plot)?;
    println!(
        "torques_big.svg, torques_big.png: {} samples x 2 joints in {:.2?}",
        n,
        start.elapsed()
    );
    Ok(())
}

/// 0 below 0, 1 above 1, smooth in between.
fn smooth_step(x: f64) -> f64 {
    let x = x.clamp(0.0, 1.0);
    x * x * (3.0 - 2.0 * x)
}
