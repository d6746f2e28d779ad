//! Joint speed and acceleration spikes: warned with time and cause where the geometry says
//! they must be, and not where nothing jumps.

use scriber::algorithm::forward_kinematics;
use scriber::model::Data;
use scriber::task::scenario::Scenario;
use scriber::task::simulate::{simulate, Sample};
use scriber::task::summary::Summary;
use scriber::task::summary::ViolationKind;
use scriber::task::verdict::Verdict;
use scriber::task::warning::{Singularity, SpikeCause, SpikeQuantity, Warning};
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

/// The 7-joint Panda example (full dynamics, speed profile with acceleration corners) is
/// well conditioned throughout: the corners' accelerations are what the path asks and are
/// not spikes.
#[test]
fn the_panda_example_has_no_spike() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/whiteboard-panda.toml");
    let s = Scenario::load(&path).unwrap();
    let summary = simulate(&s.task, |_| ControlFlow::Continue(())).unwrap();
    assert!(spike_warnings(&summary).is_empty(), "{:#?}", summary.warnings);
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
