//! The simulation on small scenarios: any scenario text that parses and has at most
//! [`MAX_SAMPLES`] samples simulates to a summary or an error, never a panic or a hang; an
//! accepted run's statistics are finite and agree with the samples it streamed. Inputs that
//! are UTF-8 are read as scenario files; other bytes build a small scenario field by field
//! ([`built_scenario`]). The seeds (`fuzz/corpus/simulate/`) are `examples/*.toml` with fewer
//! samples, the tiny run with each solver and torque model, and a few byte strings.
#![no_main]
use libfuzzer_sys::arbitrary::{self, Unstructured};
use libfuzzer_sys::fuzz_target;
use scriber::task::scenario::Scenario;
use scriber::task::simulate::simulate;
use std::ops::ControlFlow;
use std::path::Path;

/// Cap on a run's samples, so one execution takes milliseconds, not seconds.
const MAX_SAMPLES: usize = 2000;

fuzz_target!(|data: &[u8]| {
    // UTF-8 inputs are scenario files as written; other bytes build one (`built_scenario`).
    let built;
    let text = match std::str::from_utf8(data) {
        Ok(text) => text,
        Err(_) => match built_scenario(&mut Unstructured::new(data)) {
            Ok(toml) => {
                built = toml;
                &built
            }
            Err(_) => return,
        },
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
        let finite = |values: &[f64]| values.iter().all(|x| x.is_finite());
        assert!(
            finite(sample.q) && finite(sample.qd) && finite(sample.qdd) && finite(sample.tau),
            "sample {} at t = {} s: a joint quantity is not finite",
            sample.index,
            sample.time
        );
        assert!(sample.tracking_error.is_finite() && finite(&sample.wrench));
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

/// A scenario built from raw bytes (inputs that are not UTF-8): robot, start, wall, one to
/// three shapes, timing, contact, solver and torque model chosen by the bytes, numbers mostly
/// within sensible ranges and now and then any `f64` at all, so the fuzzer reaches the
/// simulation itself rather than the readers' error paths.
fn built_scenario(u: &mut Unstructured) -> arbitrary::Result<String> {
    let mut toml = String::new();
    let (robot, start) = *u.choose(&[
        ("ur3-report", "joints_deg = [0, 0, 90, -90, 0, 0]"),
        ("ur3", "on_wall = true\nguess_deg = [0, -90, 90, -90, -90, 0]"),
        ("ur5e", "on_wall = true\nguess_deg = [0, -100, 100, -90, -90, 0]"),
        ("ur10e", "on_wall = true\nguess_deg = [0, -100, 100, -90, -90, 0]"),
        ("urdf/panda.urdf", "on_wall = true"),
    ])?;
    let dynamics = *u.choose(&["quasi-static", "full"])?;
    toml += &format!("robot = \"{robot}\"\ndynamics = \"{dynamics}\"\n[start]\n{start}\n[wall]\n");
    if robot != "ur3-report" {
        let point = [
            number(u, -0.7, -0.3)?,
            number(u, -0.3, 0.3)?,
            number(u, 0.2, 0.7)?,
        ];
        toml += &format!("point = {}\n", list(&point));
    }
    toml += "normal = [1.0, 0.0, 0.0]\nup = [0.0, 0.0, 1.0]\n[drawing]\n";
    toml += &format!("scale = {}\n", float(number(u, 0.2, 2.0)?));
    if u.arbitrary()? {
        toml += "order = \"file\"\n";
    }
    for _ in 0..u.int_in_range(1..=3)? {
        toml += "[[drawing.shapes]]\n";
        let c = [number(u, -0.05, 0.05)?, number(u, -0.05, 0.05)?];
        let r = number(u, 0.0, 0.06)?;
        toml += &match u.int_in_range(0..=6)? {
            0 => format!(
                "shape = \"line\"\nfrom = {}\nto = {}\n",
                list(&c),
                list(&[number(u, -0.05, 0.05)?, number(u, -0.05, 0.05)?])
            ),
            1 => format!(
                "shape = \"circle\"\ncenter = {}\nradius = {}\n",
                list(&c),
                float(r)
            ),
            2 => format!(
                "shape = \"arc\"\ncenter = {}\nradius = {}\nsweep_deg = {}\n",
                list(&c),
                float(r),
                float(number(u, -400.0, 400.0)?)
            ),
            3 => format!(
                "shape = \"rectangle\"\ncorner = {}\nwidth = {}\nheight = {}\n",
                list(&c),
                float(r),
                float(number(u, 0.0, 0.06)?)
            ),
            4 => format!(
                "shape = \"polygon\"\ncenter = {}\nradius = {}\nsides = {}\n",
                list(&c),
                float(r),
                u.int_in_range(0..=12)?
            ),
            5 => format!(
                "shape = \"arch\"\ncenter = {}\nradius = {}\nheight = {}\n",
                list(&c),
                float(r),
                float(number(u, 0.0, 0.06)?)
            ),
            _ => {
                let points: Vec<String> = (0..u.int_in_range(0..=6)?)
                    .map(|_| Ok(list(&[number(u, -0.05, 0.05)?, number(u, -0.05, 0.05)?])))
                    .collect::<arbitrary::Result<_>>()?;
                format!(
                    "shape = \"polyline\"\npoints = [{}]\nclosed = {}\n",
                    points.join(", "),
                    u.arbitrary::<bool>()?
                )
            }
        };
    }
    toml += "[timing]\n";
    if u.arbitrary()? {
        toml += &format!(
            "segment_duration = {}\nsamples_per_segment = {}\n",
            float(number(u, 0.0, 5.0)?),
            u.int_in_range(0..=60)?
        );
    } else {
        toml += &format!(
            "speed = {}\nacceleration = {}\nrate = {}\n",
            float(number(u, 0.0, 0.3)?),
            float(number(u, 0.0, 2.0)?),
            float(number(u, 0.0, 200.0)?)
        );
    }
    toml += &format!(
        "[contact]\nforce = {}\nfriction = {}\n[solver]\n",
        float(number(u, 0.0, 30.0)?),
        float(number(u, 0.0, 1.0)?)
    );
    match u.int_in_range(0..=2)? {
        0 => toml += "method = \"euler\"\n",
        1 => toml += "method = \"rk4\"\n",
        _ => {
            toml += &format!(
                "method = \"closed-loop\"\nposition_gain = {}\norientation_gain = {}\n",
                float(number(u, 0.0, 30.0)?),
                float(number(u, 0.0, 30.0)?)
            )
        }
    }
    if u.arbitrary()? {
        toml += &format!(
            "singular_threshold = {}\ndamping = {}\n",
            float(number(u, 0.0, 0.1)?),
            float(number(u, 0.0, 0.1)?)
        );
    }
    Ok(toml)
}

/// A number in `lo..=hi` 63 times in 64; otherwise any
/// `f64` (NaN, infinities, subnormals, huge values).
fn number(u: &mut Unstructured, lo: f64, hi: f64) -> arbitrary::Result<f64> {
    if u.ratio(1, 64)? {
        return u.arbitrary();
    }
    Ok(lo + (hi - lo) * f64::from(u.arbitrary::<u16>()?) / f64::from(u16::MAX))
}

/// `x` as a TOML float.
fn float(x: f64) -> String {
    if x.is_nan() {
        "nan".into()
    } else if x.is_infinite() {
        if x > 0.0 {
            "inf".into()
        } else {
            "-inf".into()
        }
    } else {
        format!("{x:?}")
    }
}

/// A TOML array of floats.
fn list(values: &[f64]) -> String {
    let items: Vec<String> = values.iter().map(|&x| float(x)).collect();
    format!("[{}]", items.join(", "))
}
