//! Joint speed and acceleration spikes: warned with time and cause where the geometry says
//! they must be, and not where nothing jumps. The runs and the geometry of the UR3's wrist
//! flip are here; the speed spikes are checked in `speed.rs`, the acceleration spikes (and
//! the verdict's word on them) in `acceleration.rs`.

mod acceleration;
mod speed;

use scriber::algorithm::forward_kinematics;
use scriber::model::Data;
use scriber::task::scenario::Scenario;
use scriber::task::simulate::{simulate, Sample};
use scriber::task::summary::Summary;
use scriber::task::warning::{Singularity, SpikeCause, Warning};
use std::ops::ControlFlow;
use std::path::Path;

fn scenario(text: &str) -> Scenario {
    let base = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data");
    Scenario::from_str(text, "test.toml", &base, "test").expect("the scenario loads")
}

struct Row {
    time: f64,
    q: Vec<f64>,
    #[allow(dead_code)]
    qd: Vec<f64>,
    ideal: [f64; 3],
    sigma_min: f64,
    tau: Vec<f64>,
    tau_inertial: Vec<f64>,
}

fn run(s: &Scenario) -> (Summary, Vec<Row>) {
    let mut rows = Vec::new();
    let summary = simulate(&s.task, |x: &Sample| {
        rows.push(Row {
            time: x.time,
            q: x.q.to_vec(),
            qd: x.qd.to_vec(),
            ideal: [x.ideal.x, x.ideal.y, x.ideal.z],
            sigma_min: x.sigma_min,
            tau: x.tau.to_vec(),
            tau_inertial: x.tau_inertial.to_vec(),
        });
        ControlFlow::Continue(())
    })
    .expect("the run succeeds");
    (summary, rows)
}

/// The UR3's wrist offsets (standard DH, `scriber robot show ur3`): `d4` along joint 2-4's
/// axes, `d6` from the wrist to the flange along the tool axis.
const UR3_D4: f64 = 0.11235;
const UR3_D6: f64 = 0.0819;

/// A UR3 whose tool axis is 20 deg from joint 4's axis and 3.4 deg above the horizontal draws
/// a 0.2 m line across the wall in 10 s (RK4, full dynamics).
fn wrist_flip_text(robot: &str, q4_deg: f64) -> String {
    format!(
        r#"robot = "{robot}"
dynamics = "full"
[start]
joints_deg = [0, -60, 60, {q4_deg}, 20, 0]
[wall]
normal = [1.0, 0.0, 0.0]
up = [0.0, 0.0, 1.0]
[[drawing.shapes]]
shape = "line"
from = [0.0, 0.0]
to = [0.2, 0.0]
[timing]
segment_duration = 10.0
samples_per_segment = 2000
[contact]
force = 0.0
[solver]
method = "rk4"
"#
    )
}

/// The tool axis at the start, and its horizontal direction.
fn tool_axis(s: &Scenario) -> (nalgebra::Vector3<f64>, nalgebra::Vector3<f64>) {
    let model = &s.task.model;
    let mut data = Data::new(model);
    let axis = forward_kinematics(model, &mut data, &s.task.start)
        .rotation
        .column(2)
        .into_owned();
    let horizontal = nalgebra::Vector3::new(axis.x, axis.y, 0.0).normalize();
    (axis, horizontal)
}

/// First time along the ideal path where `f(ideal)` changes sign, by linear interpolation
/// between the samples.
fn crossing(rows: &[Row], f: impl Fn(&[f64; 3]) -> f64) -> f64 {
    rows.windows(2)
        .find_map(|w| {
            let (a, b) = (f(&w[0].ideal), f(&w[1].ideal));
            (a.signum() != b.signum()).then(|| w[0].time + (w[1].time - w[0].time) * a / (a - b))
        })
        .expect("the path crosses")
}

/// When the UR3's wrist is closest to its singularity along the path, from the geometry
/// alone. Joints 4 and 6 align when joint 4's axis `z1 = (sin q1, -cos q1, 0)` (shared by
/// joints 2-4) is parallel to the tool axis `t`; held fixed, `t` is 1.7 deg above the
/// horizontal here, so the closest approach is where `z1` equals `t`'s horizontal direction
/// `h`. The wrist point `p - d6 t` lies `d4` off the arm plane along `z1`, so that happens
/// where `(p - d6 t) . h = d4`: a plane the straight path crosses once.
fn predicted_wrist_flip_time(s: &Scenario, rows: &[Row]) -> f64 {
    let (axis, h) = tool_axis(s);
    crossing(rows, |p| {
        (p[0] - UR3_D6 * axis.x) * h.x + (p[1] - UR3_D6 * axis.y) * h.y - UR3_D4
    })
}

fn spike_warnings(summary: &Summary) -> Vec<&Warning> {
    summary
        .warnings
        .iter()
        .filter(|w| matches!(w, Warning::Spike { .. } | Warning::MoreSpikes { .. }))
        .collect()
}

fn near_singular(causes: &[SpikeCause]) -> Option<(f64, Singularity, &[usize])> {
    causes.iter().find_map(|c| match c {
        SpikeCause::NearSingular {
            sigma_min,
            singularity,
            joints,
            ..
        } => Some((*sigma_min, *singularity, joints.as_slice())),
        _ => None,
    })
}
