//! The founding report's loop, for the comparison with a Pinocchio C++ loop of the same
//! kernels (`scripts/pinocchio-loop/`): writes each sample's joints, the TCP velocity the
//! step asks for, the wall's wrench and the step, and times scriber's whole run of the
//! scenario (best of 30).
//!
//! ```text
//! cargo run --release -p scriber --example loop_inputs -- inputs.txt
//! ```
//! `inputs.txt`: the sample count and the joint count, then a line a sample: `q` (6), the
//! TCP velocity `[v; w]` of the step leaving it (6), the wrench (6), the step (s).

use scriber::task::scenario::Scenario;
use scriber::task::simulate::simulate;
use std::fmt::Write;
use std::ops::ControlFlow;
use std::time::Instant;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let out = std::env::args().nth(1).ok_or("usage: loop_inputs OUT.txt")?;
    let scenario = Scenario::report();
    let task = &scenario.task;
    let schedule = &task.schedule;
    // Where each sample's step leaves from: the segment and the local time (a segment's end
    // leaves into the next one).
    let last = schedule.segments.len() - 1;
    let mut leaving = vec![(0, 0.0)];
    leaving.extend(schedule.sample_points().map(|(k, local)| {
        if local >= schedule.segments[k].duration && k < last {
            (k + 1, 0.0)
        } else {
            (k, local)
        }
    }));
    let mut text = String::new();
    writeln!(text, "{} {}", schedule.sample_count(), task.model.dof())?;
    let mut index = 0;
    simulate(task, |sample| {
        let (k, local) = leaving[index];
        let state = schedule.state(&task.path, k, local);
        let v = task.wall.direction_to_base(state.velocity) + task.wall.normal * state.height_velocity;
        let dt = schedule.segments[k].dt();
        let mut line: Vec<String> = sample.q.iter().map(|x| format!("{x:e}")).collect();
        line.extend([v.x, v.y, v.z, 0.0, 0.0, 0.0].iter().map(|x| format!("{x:e}")));
        line.extend(sample.wrench.iter().map(|x| format!("{x:e}")));
        line.push(format!("{dt:e}"));
        let _ = writeln!(text, "{}", line.join(" "));
        index += 1;
        ControlFlow::Continue(())
    })?;
    std::fs::write(&out, text)?;
    let mut best = f64::INFINITY;
    for _ in 0..30 {
        let started = Instant::now();
        simulate(task, |_| ControlFlow::Continue(()))?;
        best = best.min(started.elapsed().as_secs_f64());
    }
    println!(
        "scriber {} samples: {:.3} ms (best of 30, the whole run)",
        schedule.sample_count(),
        best * 1e3
    );
    Ok(())
}
