//! The simulation on small scenarios: any scenario text that parses and has at most
//! [`MAX_SAMPLES`] samples simulates to a summary or an error, never a panic or a hang; an
//! accepted run's statistics are finite and agree with the samples it streamed. The seeds
//! (`fuzz/corpus/simulate/`) are `examples/*.toml` with fewer samples, and the tiny run
//! with each solver and torque model.
#![no_main]
use libfuzzer_sys::fuzz_target;
use scriber::task::scenario::Scenario;
use scriber::task::simulate::simulate;
use std::ops::ControlFlow;
use std::path::Path;

/// Cap on a run's samples, so one execution takes milliseconds, not seconds.
const MAX_SAMPLES: usize = 2000;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let base = Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../examples"));
    let Ok(scenario) = Scenario::from_str(text, "fuzz.toml", base, "fuzz") else {
        return;
    };
    let task = &scenario.task;
    if task.schedule.sample_count() > MAX_SAMPLES {
        return;
    }
    let n = task.model.dof();
    let mut streamed = 0usize;
    let mut last_time = f64::NEG_INFINITY;
    let mut worst_tracking = 0.0f64;
    let result = simulate(task, |sample| {
        assert_eq!(sample.index, streamed, "samples out of order");
        assert!(
            sample.time >= last_time,
            "time went back: {last_time} -> {}",
            sample.time
        );
        assert!(sample.q.len() == n && sample.tau.len() == n);
        last_time = sample.time;
        worst_tracking = worst_tracking.max(sample.tracking_error);
        streamed += 1;
        ControlFlow::Continue(())
    });
    let Ok(summary) = result else {
        return;
    };
    assert_eq!(summary.samples, streamed, "summary.samples vs samples streamed");
    assert_eq!(
        summary.samples,
        task.schedule.sample_count(),
        "samples vs the schedule"
    );
    assert!(summary.duration.is_finite() && summary.duration >= 0.0);
    for stats in [
        &summary.torque,
        &summary.gravity,
        &summary.contact,
        &summary.inertial,
        &summary.position,
        &summary.velocity,
    ] {
        for (max, min) in stats.max.iter().zip(&stats.min) {
            assert!(
                max.is_finite() && min.is_finite(),
                "statistic not finite: {min} .. {max}"
            );
            assert!(min <= max, "min {min} > max {max}");
        }
        assert!(stats.mean().iter().chain(&stats.rms()).all(|x| x.is_finite()));
    }
    for (name, value) in [
        ("max_tracking_error", summary.max_tracking_error),
        ("max_wall_distance", summary.max_wall_distance),
        ("max_orientation_error", summary.max_orientation_error),
        ("closure_error", summary.closure_error),
        ("end_error", summary.end_error),
        ("pen_up_travel", summary.pen_up_travel),
    ] {
        assert!(value.is_finite() && value >= 0.0, "{name} = {value}");
    }
    assert_eq!(
        summary.max_tracking_error, worst_tracking,
        "max_tracking_error vs the samples"
    );
    assert!(summary.singular_samples <= summary.samples);
    assert_eq!(summary.torque_peaks.len(), n);
});
