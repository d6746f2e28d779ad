//! Speed spikes: a wrist flip and the workspace edge are warned with their cause at the time
//! the geometry predicts, a joint limit reached mid-flip is named with the spike, and a
//! well-conditioned line, the report's singular start and the Panda example give none.

use super::{
    crossing, near_singular, predicted_wrist_flip_time, run, scenario, spike_warnings, tool_axis,
    wrist_flip_text, UR3_D4, UR3_D6,
};
use scriber::task::scenario::Scenario;
use scriber::task::simulate::simulate;
use scriber::task::summary::ViolationKind;
use scriber::task::verdict::Verdict;
use scriber::task::warning::{Singularity, SpikeCause, SpikeQuantity, Warning};
use std::ops::ControlFlow;
use std::path::Path;

/// Passing 1.7 deg from the wrist singularity, joints 4 and 6 turn half a revolution in
/// about a second: one speed episode on joint 4 around the predicted time, caused by the
/// wrist (joints 4 and 6), and its sentence says so. The peak of the rates is where the
/// angle between the axes is smallest; the path's speed along `h` changes by a few per
/// cent over the episode, which shifts the peak by a small part of the episode's width:
/// the tolerance is 5 % of the episode plus a sample.
#[test]
fn a_wrist_flip_warns_of_a_speed_spike_from_the_wrist_at_the_predicted_time() {
    let s = scenario(&wrist_flip_text("ur3", -5.0));
    let (summary, rows) = run(&s);
    let predicted = predicted_wrist_flip_time(&s, &rows);
    let speed: Vec<_> = summary
        .warnings
        .iter()
        .filter_map(|w| match w {
            Warning::Spike {
                quantity: SpikeQuantity::Speed,
                joint,
                start_time,
                end_time,
                peak_time,
                peak,
                typical,
                causes,
                ..
            } => Some((
                *joint,
                *start_time,
                *end_time,
                *peak_time,
                *peak,
                *typical,
                causes,
            )),
            _ => None,
        })
        .collect();
    assert_eq!(speed.len(), 1, "{:#?}", summary.warnings);
    let (joint, start, end, peak_time, peak, typical, causes) = speed[0];
    assert!([4, 6].contains(&joint), "joint {joint}");
    assert!(start < predicted && predicted < end, "{start} {predicted} {end}");
    let dt = rows[1].time - rows[0].time;
    assert!(
        (peak_time - predicted).abs() < 0.05 * (end - start) + dt,
        "peak at {peak_time}, predicted {predicted}"
    );
    assert!(peak.abs() > 5.0 * typical, "{peak} {typical}");
    let (sigma, kind, joints) = near_singular(causes).expect("a near-singular cause");
    assert_eq!(kind, Singularity::Wrist);
    assert!(joints.contains(&4) && joints.contains(&6), "{joints:?}");
    let sigma_at_peak = rows
        .iter()
        .filter(|r| r.time >= start && r.time <= end)
        .map(|r| r.sigma_min)
        .fold(f64::INFINITY, f64::min);
    assert_eq!(sigma, sigma_at_peak);
    // The accelerations of the flip spike too (full dynamics), from the same cause.
    for w in spike_warnings(&summary) {
        if let Warning::Spike { causes, .. } = w {
            assert_eq!(
                near_singular(causes).map(|c| c.1),
                Some(Singularity::Wrist),
                "{w}"
            );
        }
        let text = w.to_string();
        assert!(text.contains("wrist") && text.contains("t = "), "{text}");
    }
    // The closest approach is the tool axis's elevation: q5 there is that angle.
    let (axis, _) = tool_axis(&s);
    let q5_min = rows.iter().map(|r| r.q[4].abs()).fold(f64::INFINITY, f64::min);
    assert!(
        (q5_min - axis.z.asin()).abs() < 1e-3,
        "{q5_min} {}",
        axis.z.asin()
    );
}

/// The same arm moving the other way stretches its elbow towards the workspace edge: the
/// spike's cause is the elbow, and while it lasts the elbow (q3, straight at 0 in the UR's
/// DH) is within 5 deg of straight (10 deg for accelerations), at the end of the line (the solver's damping below
/// `singular_threshold` then caps the rates, so the episode may end a few samples early).
#[test]
fn the_workspace_edge_warns_of_a_spike_from_the_stretched_elbow() {
    let text = wrist_flip_text("ur3", -10.0)
        .replace("to = [0.2, 0.0]", "to = [-0.134, 0.0]")
        .replace("segment_duration = 10.0", "segment_duration = 6.7")
        .replace("samples_per_segment = 2000", "samples_per_segment = 1340");
    let (summary, rows) = run(&scenario(&text));
    let spikes = spike_warnings(&summary);
    assert!(!spikes.is_empty(), "{:#?}", summary.warnings);
    let end = rows.last().expect("samples").time;
    for w in &spikes {
        let Warning::Spike {
            quantity,
            start_time,
            end_time,
            causes,
            ..
        } = w
        else {
            panic!("{w}")
        };
        // Accelerations grow faster than speeds towards the edge (the rate of a 1/sigma
        // speed), so they stand out from their typical level further from straight.
        let (straight_within, late) = match quantity {
            SpikeQuantity::Speed => (5f64, 0.99),
            SpikeQuantity::Acceleration => (10f64, 0.98),
        };
        assert_eq!(
            near_singular(causes).map(|c| c.1),
            Some(Singularity::Elbow),
            "{w}"
        );
        for r in rows
            .iter()
            .filter(|r| r.time >= *start_time && r.time <= *end_time)
        {
            assert!(
                r.q[2].abs() < straight_within.to_radians(),
                "{w}: q3 = {} at {}",
                r.q[2],
                r.time
            );
        }
        assert!(*start_time > late * end, "{w}");
        assert!(w.to_string().contains("elbow stretched out"), "{w}");
    }
}

/// Joint 4 limited at -1.5 rad: the flip drives it past, mid-path. Positions are not
/// clamped, so the motion (and the spike) is the same as without the limit, and the
/// warning adds the limit to the cause, at the time the joint passes -1.5. The verdict's
/// first joint-limit violation falls inside that episode and says so.
#[test]
fn a_joint_limit_reached_mid_flip_is_named_with_the_spike() {
    let s = scenario(&wrist_flip_text("ur3_tight_wrist.toml", -5.0));
    let (summary, rows) = run(&s);
    let crossed = rows.iter().find(|r| r.q[3] < -1.5).expect("q4 passes -1.5").time;
    let violation = summary
        .violations
        .iter()
        .find(|v| v.kind == ViolationKind::PositionLimit && v.joint == 4)
        .expect("a position-limit violation of joint 4");
    assert_eq!(violation.time, crossed);
    let limit = summary.warnings.iter().find_map(|w| match w {
        Warning::Spike { causes, .. } => causes.iter().find_map(|c| match c {
            SpikeCause::JointLimit { joint, time } => Some((*joint, *time, w.to_string())),
            _ => None,
        }),
        _ => None,
    });
    let (joint, time, text) = limit.expect("a spike naming the limit");
    assert_eq!(joint, 4);
    assert!(time >= crossed, "{time} {crossed}");
    assert!(text.contains("joint 4 beyond its position limit"), "{text}");
    // The verdict's first joint-limit violation is inside the flip's speed spike.
    let verdict = Verdict::of(&summary);
    let k = verdict
        .first_violations
        .iter()
        .position(|v| v.kind == ViolationKind::PositionLimit)
        .expect("a first joint-limit violation");
    let spike = verdict.first_violations_in_spike[k]
        .as_ref()
        .expect("inside a spike");
    assert!(
        spike.start_time <= crossed && crossed <= spike.end_time,
        "{spike:?}"
    );
    let lines = verdict.lines(&summary).join("\n");
    assert!(
        lines.contains("first joint limit: joint 4")
            && lines.contains("near a wrist singularity and with joint 4 beyond its position limit"),
        "{lines}"
    );
}

/// Far from any singularity (the tool axis 17 deg above the horizontal), the same line gives
/// no spike: this is what makes the tests above able to fail. Joint 1 limited at -0.2 rad is
/// reached mid-path at the time the geometry predicts (`q1` solves `(p - d6 t) . z1(q1) =
/// d4`, `z1 = (sin q1, -cos q1, 0)`) and recorded as a violation, with no spike.
#[test]
fn a_well_conditioned_line_gives_no_spike_and_its_limit_is_reached_when_predicted() {
    let s = scenario(&wrist_flip_text("ur3_tight_base.toml", -60.0));
    let (summary, rows) = run(&s);
    assert!(spike_warnings(&summary).is_empty(), "{:#?}", summary.warnings);
    let (axis, _) = tool_axis(&s);
    let (sin, cos) = (-0.2f64).sin_cos();
    let predicted = crossing(&rows, |p| {
        (p[0] - UR3_D6 * axis.x) * sin - (p[1] - UR3_D6 * axis.y) * cos - UR3_D4
    });
    let violation = summary
        .violations
        .iter()
        .find(|v| v.kind == ViolationKind::PositionLimit && v.joint == 1)
        .expect("joint 1 passes its limit");
    // The first sample past the limit is within one step after the crossing (RK4 keeps q1
    // on the exact solution to far better than a step's change of q1).
    let dt = rows[1].time - rows[0].time;
    assert!(
        violation.time >= predicted && violation.time < predicted + dt + 1e-9,
        "{} vs {predicted}",
        violation.time
    );
}

/// The founding report starts at a wrist singularity (four parallel axes, rank 5) and stays
/// there: the singular warning says so from t = 0 for every sample. The joint rates there
/// are small and smooth (minimum-norm), so no spike is claimed.
#[test]
fn the_reports_start_singularity_is_warned_from_the_first_sample_without_a_spike() {
    let report = Scenario::report();
    let summary = simulate(&report.task, |_| ControlFlow::Continue(())).unwrap();
    let singular = summary
        .warnings
        .iter()
        .find_map(|w| match w {
            Warning::Singular {
                rank,
                full_rank,
                samples,
                total_samples,
                first_time,
                ..
            } => Some((
                *rank,
                *full_rank,
                *samples,
                *total_samples,
                *first_time,
                w.to_string(),
            )),
            _ => None,
        })
        .expect("a singular warning");
    assert_eq!(singular.0, 5);
    assert_eq!(singular.1, 6);
    assert_eq!(singular.2, singular.3);
    assert_eq!(singular.4, 0.0);
    assert!(
        singular.5.contains("first minimum at t = 0.000 s"),
        "{}",
        singular.5
    );
    assert!(spike_warnings(&summary).is_empty(), "{:#?}", summary.warnings);
}

/// No example warns of a spike: they are well conditioned throughout, and the accelerations
/// their speed profiles ask for (the Panda's corners, the UR5's ramps, whose ends fall on a
/// sample whose second difference still sees the ramp) are what the path asks.
#[test]
fn no_example_warns_of_a_spike() {
    let examples = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples");
    let mut paths: Vec<_> = std::fs::read_dir(&examples)
        .unwrap()
        .map(|entry| entry.unwrap().path())
        .filter(|path| path.extension().is_some_and(|e| e == "toml"))
        .collect();
    paths.sort();
    assert!(paths.len() >= 7, "{paths:?}");
    for path in paths {
        let s = Scenario::load(&path).unwrap();
        let summary = simulate(&s.task, |_| ControlFlow::Continue(())).unwrap();
        assert!(
            spike_warnings(&summary).is_empty(),
            "{}: {:#?}",
            path.display(),
            summary.warnings
        );
    }
}

/// The warning's JSON carries its fields with their units.
#[test]
fn a_spike_serialises_its_times_causes_and_unit() {
    let s = scenario(&wrist_flip_text("ur3", -5.0));
    let (summary, _) = run(&s);
    let w = spike_warnings(&summary)
        .into_iter()
        .find(|w| {
            matches!(
                w,
                Warning::Spike {
                    quantity: SpikeQuantity::Speed,
                    ..
                }
            )
        })
        .expect("a speed spike");
    let json = serde_json::to_value(w).unwrap();
    assert_eq!(json["kind"], "spike");
    assert_eq!(json["quantity"], "speed");
    assert_eq!(json["unit"], "rad/s");
    for key in [
        "start_time_s",
        "end_time_s",
        "peak_time_s",
        "peak",
        "typical",
        "joint",
    ] {
        assert!(json[key].is_number(), "{key}: {json}");
    }
    assert_eq!(json["causes"][0]["cause"], "near_singular");
    assert_eq!(json["causes"][0]["singularity"], "wrist");
}
