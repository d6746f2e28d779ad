//! The drawing simulation without file output.
//!
//! `cargo bench --bench draw`: `draw/report_default` simulates the founding report's
//! scenario (5001 samples: kinematics, Jacobian, gravity, contact torque and a
//! minimum-norm rate solve at each).
//!
//! `draw/sweep_run_*` is one run of a sweep, as `scriber sweep` makes it: the scenario text
//! read with a cell's `--set` override, the simulation, the verdict. Its throughput is the
//! runs a second one core does (criterion prints it as `elem/s`): on the founding report's
//! scenario and on the UR5e logo example (`examples/whiteboard-ur5e-logo.toml`, an SVG
//! drawing with pen-up moves, closed-loop tracking and full dynamics).

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use scriber::task::outcome::verdict::Verdict;
use scriber::task::scenario::{Override, Scenario};
use scriber::task::simulate::simulate;
use std::ops::ControlFlow;

fn draw(c: &mut Criterion) {
    let scenario = Scenario::report();
    let mut group = c.benchmark_group("draw");
    group.sample_size(20);
    group.bench_function("report_default", |b| {
        b.iter(|| {
            let summary = simulate(&scenario.task, |_| ControlFlow::Continue(())).expect("the report runs");
            assert_eq!(summary.samples, 5001);
            summary
        })
    });
    // One run of a sweep: read, simulate, judge.
    group.throughput(Throughput::Elements(1));
    let examples = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples");
    for (name, file, set) in [
        ("sweep_run_report", "report.toml", "contact.force=6"),
        (
            "sweep_run_logo",
            "whiteboard-ur5e-logo.toml",
            "wall.point[2]=0.46",
        ),
    ] {
        let path = examples.join(file);
        let text = std::fs::read_to_string(&path).expect("the example is in the repository");
        let overrides = [Override::parse(set).expect("a valid override")];
        let base = path.parent().expect("a folder").to_path_buf();
        group.bench_function(name, |b| {
            b.iter(|| {
                let scenario =
                    Scenario::from_str_with(&text, file, &base, name, &overrides).expect("the example reads");
                let summary =
                    simulate(&scenario.task, |_| ControlFlow::Continue(())).expect("the example runs");
                Verdict::of(&summary)
            })
        });
    }
    group.finish();
}

criterion_group!(benches, draw);
criterion_main!(benches);
