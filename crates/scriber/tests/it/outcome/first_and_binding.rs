//! Which sample a verdict names: the first violation of a kind is the earliest over every
//! joint (and within a joint the first sample that broke it, recomputed from the samples of a
//! run), and the force headroom binds at the sample that set the upper end of the binding
//! joint's interval (hand-solved intervals).

use scriber::task::scenario::Scenario;
use scriber::task::simulate::simulate;
use scriber::task::summary::{HeadroomInterval, Summary, Violation, ViolationKind, When};
use scriber::task::verdict::{Headroom, Verdict};
use std::ops::ControlFlow;

fn at(time: f64) -> When {
    When {
        time,
        segment: 1,
        stroke: 1,
    }
}

fn violation(kind: ViolationKind, joint: usize, time: f64) -> Violation {
    Violation {
        kind,
        joint,
        time,
        segment: 1,
        value: 2.0,
        limit: 1.0,
        samples: 1,
        worst: 2.0,
        stroke: 1,
        worst_excess: 1.0,
    }
}

/// Violations stored per joint in the order their joints first broke a limit, the earliest
/// of each kind neither first nor last in the list: the verdict names the earliest of each
/// kind, kinds in `ViolationKind::ALL`'s order.
#[test]
fn the_first_violation_of_each_kind_is_the_earliest_over_the_joints() {
    let model = scriber::catalog::load("ur3").unwrap();
    let mut summary = Summary::new(&model);
    summary.violations = vec![
        violation(ViolationKind::RatedTorque, 3, 2.0),
        violation(ViolationKind::PositionLimit, 4, 3.0),
        violation(ViolationKind::RatedTorque, 1, 0.5),
        violation(ViolationKind::PositionLimit, 2, 0.25),
        violation(ViolationKind::RatedTorque, 2, 1.0),
        violation(ViolationKind::PositionLimit, 5, 4.0),
    ];
    let verdict = Verdict::of(&summary);
    let firsts: Vec<(ViolationKind, usize, f64)> = verdict
        .first_violations
        .iter()
        .map(|v| (v.kind, v.joint, v.time))
        .collect();
    assert_eq!(
        firsts,
        [
            (ViolationKind::PositionLimit, 2, 0.25),
            (ViolationKind::RatedTorque, 1, 0.5)
        ]
    );
    assert_eq!(verdict.first_violations_in_spike, [None, None]);
    assert!(!verdict.feasible);
    let details = verdict.details(&summary);
    let texts: Vec<String> = details.iter().map(ToString::to_string).collect();
    assert!(
        texts.contains(
            &"first joint limit: joint 2 at t = 0.250 s, segment 1, stroke 1 (2.000000 vs limit 1.000000)"
                .to_string()
        ),
        "{texts:?}"
    );
    assert!(texts
        .iter()
        .any(|t| t.starts_with("first rated torque: joint 1 at t = 0.500 s")));
}

/// The report pressing with four times its headroom breaks joint 1's rating at many samples:
/// the stored violation is the first sample beyond the rating (its time, segment and value),
/// with the count and the worst value over all of them, all recomputed from the samples.
#[test]
fn a_broken_rating_is_stored_at_its_first_sample_with_the_count_and_worst_of_all() {
    let mut scenario = Scenario::report();
    let at_headroom = simulate(&scenario.task, |_| ControlFlow::Continue(())).unwrap();
    let headroom = Verdict::of(&at_headroom).headroom.unwrap().force.unwrap();
    scenario.task.contact.force = 4.0 * headroom;
    let rated: Vec<Option<f64>> = scenario.task.model.rated_torques();
    let n = rated.len();
    // Per joint: (time, segment, value) of the first sample beyond, the count, the worst.
    let mut first: Vec<Option<(f64, usize, f64)>> = vec![None; n];
    let mut count = vec![0usize; n];
    let mut worst = vec![0.0f64; n];
    let summary = simulate(&scenario.task, |s| {
        for j in 0..n {
            if let Some(r) = rated[j] {
                if s.tau[j].abs() > r {
                    first[j].get_or_insert((s.time, s.segment, s.tau[j]));
                    count[j] += 1;
                    if s.tau[j].abs() > worst[j].abs() {
                        worst[j] = s.tau[j];
                    }
                }
            }
        }
        ControlFlow::Continue(())
    })
    .unwrap();
    let broken: Vec<usize> = (0..n).filter(|&j| count[j] > 0).collect();
    assert!(!broken.is_empty());
    assert!(
        broken.iter().any(|&j| count[j] > 10),
        "several samples break: {count:?}"
    );
    for j in 0..n {
        let stored = summary
            .violations
            .iter()
            .find(|v| v.kind == ViolationKind::RatedTorque && v.joint == j + 1);
        match (first[j], stored) {
            (None, None) => {}
            (Some((time, segment, value)), Some(v)) => {
                assert_eq!(
                    (v.time, v.segment, v.value),
                    (time, segment, value),
                    "joint {}",
                    j + 1
                );
                assert_eq!(v.samples, count[j], "joint {}", j + 1);
                assert_eq!(v.worst, worst[j], "joint {}", j + 1);
                assert_eq!(v.limit, rated[j].unwrap());
            }
            (expected, got) => panic!("joint {}: {expected:?} vs {got:?}", j + 1),
        }
    }
    let earliest = broken
        .iter()
        .map(|&j| first[j].unwrap().0)
        .fold(f64::INFINITY, f64::min);
    let verdict = Verdict::of(&summary);
    let rating = verdict
        .first_violations
        .iter()
        .find(|v| v.kind == ViolationKind::RatedTorque)
        .expect("a first rated torque");
    assert_eq!(rating.time, earliest);
}

/// Hand-solved intervals of `|a + f b| <= R`. Joint 1, `R = 20`: `(10, 2)` at t = 0 gives
/// `[-15, 5]` (sets the upper end), `(-30, 4)` at t = 1 gives `[2.5, 12.5]` (sets the lower
/// end): admissible `[2.5, 5]`, binding at 5 N at t = 0. Joint 2, `R = 100`: `(0, 1)` at t = 3,
/// then `(-150, 1)` at t = 4 sets the lower end to 50: admissible `[50, 100]`, so 100 N at
/// t = 3. Joint 3 has no force that works (a sample at t = 6 empties it after its lower end
/// came at t = 5), which ranks below every force: it binds, at the emptying sample.
#[test]
fn the_headroom_binds_where_the_upper_end_of_the_interval_was_set() {
    let model = scriber::catalog::load("ur3").unwrap();
    let mut summary = Summary::new(&model);
    summary.force = 1.0;
    let mut joint1 = HeadroomInterval::unbounded();
    joint1.add(10.0, 2.0, 20.0, at(0.0));
    joint1.add(-30.0, 4.0, 20.0, at(1.0));
    let mut joint2 = HeadroomInterval::unbounded();
    joint2.add(0.0, 1.0, 100.0, at(3.0));
    joint2.add(-150.0, 1.0, 100.0, at(4.0));
    summary.headroom = vec![Some(joint1), Some(joint2), None, None, None, None];
    assert_eq!(summary.force_headroom(), Some((Some(5.0), 1, Some(at(0.0)))));
    let verdict = Verdict::of(&summary);
    assert_eq!(
        verdict.headroom,
        Some(Headroom {
            force: Some(5.0),
            joint: 1,
            at: Some(at(0.0))
        })
    );
    let texts: Vec<String> = verdict
        .details(&summary)
        .iter()
        .map(ToString::to_string)
        .collect();
    assert!(
        texts.contains(
            &"force headroom: up to 5.000 N pressing (now 1.000 N); joint 1 binds at t = 0.000 s".to_string()
        ),
        "{texts:?}"
    );
    // Joint 1 alone left out: joint 2 binds at the sample of its upper end.
    summary.headroom[0] = None;
    assert_eq!(summary.force_headroom(), Some((Some(100.0), 2, Some(at(3.0)))));
    // Joint 2 also needs at least 50 N: said so, rounded up to a millinewton.
    let texts: Vec<String> = Verdict::of(&summary)
        .details(&summary)
        .iter()
        .map(ToString::to_string)
        .collect();
    assert!(
        texts.contains(&"joint 2 needs at least 50.000 N of pressing to stay within its rating".to_string()),
        "{texts:?}"
    );
    // An empty interval: no force works, named at the sample that emptied it.
    let mut joint3 = HeadroomInterval::unbounded();
    joint3.add(-120.0, 1.0, 100.0, at(5.0));
    joint3.add(300.0, 0.0, 100.0, at(6.0));
    assert_eq!(joint3.largest_force(), None);
    summary.headroom[2] = Some(joint3);
    assert_eq!(summary.force_headroom(), Some((None, 3, Some(at(6.0)))));
}
