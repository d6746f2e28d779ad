//! Acceleration spikes: a corner at full speed spikes at the segment end, a 7-joint arm near
//! a wrist singularity spikes on the flanks of its speed peak, and the verdict says when the
//! limiting peak lies inside a spike.

use super::{near_singular, predicted_wrist_flip_time, run, scenario, spike_warnings, wrist_flip_text, Row};
use scriber::task::scenario::Scenario;
use scriber::task::simulate::simulate;
use scriber::task::verdict::Verdict;
use scriber::task::warning::{Singularity, SpikeCause, SpikeQuantity, Warning};
use std::ops::ControlFlow;

/// Per-segment timing turns a corner at full speed: the path's velocity jumps at t = 5 s
/// (the end of the first of two 5 s segments), the joint accelerations of full dynamics
/// spike over the samples whose three-point stencil straddles it, and the warning names the
/// segment end at exactly that time. With quasi-static torques accelerations are not
/// checked, and the speeds (same size before and after) do not spike.
#[test]
fn a_corner_at_full_speed_is_an_acceleration_spike_at_the_segment_end() {
    let text = wrist_flip_text("ur3", -60.0)
        .replace(
            "shape = \"line\"\nfrom = [0.0, 0.0]\nto = [0.2, 0.0]",
            "shape = \"polyline\"\npoints = [[0.0, 0.0], [0.05, 0.0], [0.05, 0.05]]",
        )
        .replace("segment_duration = 10.0", "segment_duration = 5.0")
        .replace("samples_per_segment = 2000", "samples_per_segment = 500");
    let (summary, _) = run(&scenario(&text));
    let spikes = spike_warnings(&summary);
    assert_eq!(spikes.len(), 1, "{:#?}", summary.warnings);
    let Warning::Spike {
        quantity,
        start_time,
        end_time,
        causes,
        ..
    } = spikes[0]
    else {
        panic!("{}", spikes[0])
    };
    assert_eq!(*quantity, SpikeQuantity::Acceleration);
    assert!(
        (*start_time - 5.0).abs() < 0.011 && (*end_time - 5.0).abs() < 0.011,
        "{}",
        spikes[0]
    );
    assert!(
        causes.contains(&SpikeCause::SegmentBoundary { time: 5.0 }),
        "{}",
        spikes[0]
    );
    assert!(near_singular(causes).is_none(), "{}", spikes[0]);
    assert!(summary.warnings.contains(&Warning::AccelerationSpike));

    let quasi_static = text.replace("dynamics = \"full\"", "dynamics = \"quasi-static\"");
    let (summary, _) = run(&scenario(&quasi_static));
    assert!(spike_warnings(&summary).is_empty(), "{:#?}", summary.warnings);
}

/// The wrist-flip line of [`wrist_flip_text`] for the 7-joint UR3 with a pen spindle.
fn seven_joint_flip_text() -> String {
    wrist_flip_text("ur3_pen_spindle.toml", -5.0).replace(
        "joints_deg = [0, -60, 60, -5, 20, 0]",
        "joints_deg = [0, -60, 60, -5, 20, 0, 0]",
    )
}

/// The wrist-flip line drawn by a 7-joint arm: the UR3 with a pen spindle (joint 7, about
/// joint 6's axis; `tests/data/ur3_pen_spindle.toml`). The pen's path, and so the geometry
/// of the closest approach, is the UR3's; the minimum-norm rates share joint 6's turn with
/// the spindle. Passing 1.7 deg from alignment (smallest singular value 0.006 against a
/// typical 0.07), the speeds peak at the predicted time and the accelerations, the rate of
/// that peak, jump on its flanks to two orders of magnitude over their typical level: zero
/// at the top of the speed peak, they peak once before and once after it, within the speed
/// episode's width. Every episode names the wrist. Far from the singularity (the tool axis
/// 17 deg above the horizontal) the same line gives no spike.
#[test]
fn a_seven_joint_arm_near_a_wrist_singularity_warns_of_acceleration_spikes_around_it() {
    let text = seven_joint_flip_text();
    let s = scenario(&text);
    assert_eq!(s.task.model.dof(), 7);
    let (summary, rows) = run(&s);
    let predicted = predicted_wrist_flip_time(&s, &rows);
    let episodes: Vec<_> = summary
        .warnings
        .iter()
        .filter_map(|w| match w {
            Warning::Spike {
                quantity,
                start_time,
                end_time,
                peak_time,
                peak,
                typical,
                causes,
                ..
            } => Some((
                *quantity,
                *start_time,
                *end_time,
                *peak_time,
                *peak,
                *typical,
                causes,
                w,
            )),
            _ => None,
        })
        .collect();
    for e in &episodes {
        assert_eq!(
            near_singular(e.6).map(|c| c.1),
            Some(Singularity::Wrist),
            "{}",
            e.7
        );
        assert!(e.7.to_string().contains("wrist"), "{}", e.7);
    }
    let speed: Vec<_> = episodes.iter().filter(|e| e.0 == SpikeQuantity::Speed).collect();
    assert_eq!(speed.len(), 1, "{:#?}", summary.warnings);
    let (_, start, end, peak_time, _, _, _, _) = *speed[0];
    let dt = rows[1].time - rows[0].time;
    assert!(
        (peak_time - predicted).abs() < 0.05 * (end - start) + dt,
        "speed peak at {peak_time}, predicted {predicted}"
    );
    let acceleration: Vec<_> = episodes
        .iter()
        .filter(|e| e.0 == SpikeQuantity::Acceleration)
        .collect();
    let before = acceleration.iter().find(|e| e.3 < predicted);
    let after = acceleration.iter().find(|e| e.3 > predicted);
    let (Some(before), Some(after)) = (before, after) else {
        panic!(
            "acceleration peaks on both flanks of {predicted}: {:#?}",
            summary.warnings
        )
    };
    for e in [before, after] {
        assert!((e.3 - predicted).abs() < end - start, "{}", e.7);
        assert!(e.4.abs() > 10.0 * e.5, "{}", e.7);
        eprintln!(
            "7-joint flip: qdd peak {:.3} rad/s^2 (typically {:.3e}) at t = {:.3} s, closest approach predicted at {predicted:.3} s",
            e.4, e.5, e.3
        );
    }
    eprintln!("7-joint flip: speed peak at t = {peak_time:.3} s, predicted {predicted:.3} s");

    let far = text.replace("joints_deg = [0, -60, 60, -5,", "joints_deg = [0, -60, 60, -60,");
    let (summary, _) = run(&scenario(&far));
    assert!(spike_warnings(&summary).is_empty(), "{:#?}", summary.warnings);
}

/// The verdict of the 7-joint flip drawn in 2 s (0.1 m/s): accelerations reach about 100
/// rad/s^2 and the limiting joint's peak falls inside an acceleration spike near the wrist
/// singularity, and the verdict says so. Checked from the samples, not the verdict's
/// bookkeeping: the sample where `|tau_j|` is largest lies inside the episode, and without
/// its inertial part (gravity and contact alone, `tau - tau_inertial`) that joint stays
/// below the peak everywhere on the drawing: the spike sets it. The same line in 10 s also
/// peaks inside a spike, but there gravity alone reaches as high: the verdict says the
/// drawing sets it. Far from the singularity, and in the default scenario (the founding
/// report), the limiting peaks lie outside any spike.
#[test]
fn the_verdict_says_when_the_limiting_peak_lies_inside_a_spike() {
    let fast = seven_joint_flip_text().replace("segment_duration = 10.0", "segment_duration = 2.0");
    let (summary, rows) = run(&scenario(&fast));
    let verdict = Verdict::of(&summary);
    let limiting = verdict.limiting_joint.clone().expect("rated joints");
    let spike = limiting
        .in_spike
        .clone()
        .expect("the limiting peak is inside a spike");
    assert_eq!(spike.quantity, SpikeQuantity::Acceleration);
    assert_eq!(
        near_singular(&spike.causes).map(|c| c.1),
        Some(Singularity::Wrist)
    );
    let j = limiting.joint - 1;
    let worst = rows
        .iter()
        .max_by(|a, b| a.tau[j].abs().total_cmp(&b.tau[j].abs()))
        .expect("samples");
    assert_eq!(worst.tau[j], limiting.peak);
    assert!(
        spike.start_time <= worst.time && worst.time <= spike.end_time,
        "peak at {} outside {spike:?}",
        worst.time
    );
    let without_inertia = |rows: &[Row]| {
        rows.iter()
            .map(|r| (r.tau[j] - r.tau_inertial[j]).abs())
            .fold(0.0, f64::max)
    };
    let quasi_static = without_inertia(&rows);
    assert_eq!(limiting.peak_without_inertia, quasi_static);
    assert!(
        quasi_static < limiting.peak.abs(),
        "{quasi_static} vs {}",
        limiting.peak
    );
    assert!(limiting.set_by_spike());
    // summary.json's `verdict.limiting_joint.spike`.
    let json = serde_json::to_value(&spike).unwrap();
    assert_eq!(json["quantity"], "acceleration");
    assert_eq!(json["start_time_s"], spike.start_time);
    assert_eq!(json["end_time_s"], spike.end_time);
    assert_eq!(json["causes"][0]["singularity"], "wrist");
    eprintln!(
        "7-joint flip in 2 s: joint {} peak {:.4} N m at t = {:.3} s inside {:.3}..{:.3} s, {:.4} without inertia",
        j + 1,
        limiting.peak,
        limiting.at.time,
        spike.start_time,
        spike.end_time,
        quasi_static
    );
    let line = verdict
        .lines(&summary)
        .into_iter()
        .find(|l| l.contains("limiting joint"))
        .expect("a limiting line");
    assert!(
        line.contains("inside an acceleration spike near a wrist singularity")
            && line.contains("the peak is set by the spike, not the drawing"),
        "{line}"
    );

    let (summary, rows) = run(&scenario(&seven_joint_flip_text()));
    let verdict = Verdict::of(&summary);
    let limiting = verdict.limiting_joint.clone().expect("rated joints");
    assert!(limiting.in_spike.is_some(), "{:#?}", verdict.lines(&summary));
    {
        let j = limiting.joint - 1;
        let quasi_static = rows
            .iter()
            .map(|r| (r.tau[j] - r.tau_inertial[j]).abs())
            .fold(0.0, f64::max);
        assert!(
            quasi_static >= limiting.peak.abs(),
            "{quasi_static} {}",
            limiting.peak
        );
        assert!(!limiting.set_by_spike());
        let line = verdict.lines(&summary).join("\n");
        assert!(
            !line.contains("the peak is set by the spike")
                && line.contains("so the drawing sets the peak, not the spike"),
            "{line}"
        );
        eprintln!("7-joint flip in 10 s: {line}");
    }

    let far =
        seven_joint_flip_text().replace("joints_deg = [0, -60, 60, -5,", "joints_deg = [0, -60, 60, -60,");
    let (summary, _) = run(&scenario(&far));
    let verdict = Verdict::of(&summary);
    assert!(verdict.limiting_joint.expect("rated joints").in_spike.is_none());
    assert!(verdict.first_violations_in_spike.iter().all(Option::is_none));

    let report = Scenario::report();
    let summary = simulate(&report.task, |_| ControlFlow::Continue(())).unwrap();
    let verdict = Verdict::of(&summary);
    assert!(verdict
        .limiting_joint
        .clone()
        .expect("rated joints")
        .in_spike
        .is_none());
    assert!(
        verdict.lines(&summary).iter().all(|l| !l.contains("spike")),
        "{:#?}",
        verdict.lines(&summary)
    );
}
