//! Which sample and joint a verdict names, worked by hand: the first violation of a kind is
//! the earliest over every joint (and within a joint the first sample that broke it,
//! recomputed from the samples of a run), the force headroom binds at the sample that set the
//! upper end of the binding joint's interval, the limiting joint is the largest share of a
//! rating and names the spike it falls in; the per-joint statistics, margins and the order
//! of the warnings.

use scriber::task::scenario::Scenario;
use scriber::task::simulate::simulate;
use scriber::task::summary::{
    HeadroomInterval, JointStats, LinkClearance, Peak, Summary, Violation, ViolationKind, When,
};
use scriber::task::verdict::{Headroom, InSpike, LimitingJoint, Verdict};
use scriber::task::warning::{SpikeCause, SpikeQuantity, Warning};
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

/// Ties and edges of the hand-solved intervals: a torque exactly on its rating with no lever
/// arm is within it (`|a| <= R`); of two samples that set the same end, or that both empty
/// the interval, the first is named.
#[test]
fn headroom_ends_on_a_tie_keep_the_first_sample() {
    // |20 + 0 f| <= 20 holds for every force.
    let mut on_rating = HeadroomInterval::unbounded();
    on_rating.add(20.0, 0.0, 20.0, at(0.0));
    on_rating.add(-20.0, 0.0, 20.0, at(1.0));
    assert_eq!(on_rating, HeadroomInterval::unbounded());
    // (10, 2) at t = 0 and (0, 4) at t = 2 both give the upper end 5 (`[-15, 5]`, `[-5, 5]`);
    // (-30, 4) at t = 1 and (-25, 2) at t = 3 the lower end 2.5 (`[2.5, 12.5]`, `[2.5, 22.5]`).
    let mut tied = HeadroomInterval::unbounded();
    tied.add(10.0, 2.0, 20.0, at(0.0));
    tied.add(-30.0, 4.0, 20.0, at(1.0));
    tied.add(0.0, 4.0, 20.0, at(2.0));
    tied.add(-25.0, 2.0, 20.0, at(3.0));
    assert_eq!((tied.lowest, tied.highest), (2.5, 5.0));
    assert_eq!(tied.highest_at, Some(at(0.0)));
    assert_eq!(tied.lowest_at, Some(at(1.0)));
    // Emptied twice: named at the first.
    let mut emptied = HeadroomInterval::unbounded();
    emptied.add(30.0, 0.0, 20.0, at(4.0));
    emptied.add(-30.0, 0.0, 20.0, at(5.0));
    assert_eq!(emptied.highest, f64::NEG_INFINITY);
    assert_eq!(emptied.highest_at, Some(at(4.0)));
    assert_eq!(emptied.largest_force(), None);
}

/// Per-joint statistics by hand: samples (1, -2), (-3, 0), (2, 5) give max (2, 5), min
/// (-3, -2), mean (0, 1), rms (sqrt(14/3), sqrt(29/3)) and peak (3, 5).
#[test]
fn joint_statistics_match_the_hand_sums() {
    let mut stats = JointStats::new(2);
    for sample in [[1.0, -2.0], [-3.0, 0.0], [2.0, 5.0]] {
        stats.add(&sample);
    }
    assert_eq!(stats.max, [2.0, 5.0]);
    assert_eq!(stats.min, [-3.0, -2.0]);
    assert_eq!(stats.mean(), [0.0, 1.0]);
    let rms = stats.rms();
    for (got, squares) in rms.iter().zip([14.0, 29.0]) {
        let expected: f64 = (squares / 3.0f64).sqrt();
        assert!((got - expected).abs() < 1e-15, "{rms:?}");
    }
    assert_eq!(stats.peak(), [3.0, 5.0]);
    // Nothing added: zero mean and rms, not NaN.
    let empty = JointStats::new(1);
    assert_eq!((empty.mean(), empty.rms()), (vec![0.0], vec![0.0]));
}

/// Two joints binding at the same force: the first is named. The margins and shares of the
/// ratings by hand from peaks (3, 5, ...) against ratings (10, none, 4, ...), and the warnings
/// in print order: the run's own first, then each broken limit, then the rest.
#[test]
fn ties_margins_and_the_order_of_warnings_by_hand() {
    let model = scriber::catalog::load("ur3").unwrap();
    let mut summary = Summary::new(&model);
    let mut five = HeadroomInterval::unbounded();
    five.add(10.0, 2.0, 20.0, at(0.0));
    let mut five_later = HeadroomInterval::unbounded();
    five_later.add(0.0, 4.0, 20.0, at(2.0));
    summary.headroom = vec![None, Some(five), Some(five_later), None, None, None];
    assert_eq!(summary.force_headroom(), Some((Some(5.0), 2, Some(at(0.0)))));

    summary.torque = JointStats::new(6);
    summary.torque.add(&[3.0, -5.0, -6.0, 1.0, 0.0, 0.0]);
    summary.torque.add(&[-1.0, 2.0, 2.0, -2.0, 0.0, 0.0]);
    summary.rated = vec![Some(10.0), None, Some(4.0), Some(8.0), None, None];
    assert_eq!(
        summary.torque_margin(),
        [Some(7.0), None, Some(-2.0), Some(6.0), None, None]
    );
    assert_eq!(
        summary.torque_utilisation(),
        [Some(0.3), None, Some(1.5), Some(0.25), None, None]
    );

    let singular = Warning::Singular {
        sigma_min: 1e-4,
        threshold: 1e-3,
        rank: 5,
        full_rank: 6,
        samples: 3,
        total_samples: 50,
        first_time: 0.5,
    };
    let open = Warning::OpenShape { gap: 0.01 };
    summary.warnings = vec![singular.clone(), Warning::AccelerationSpike, open.clone()];
    let broken = violation(ViolationKind::Tracking, 0, 1.0);
    summary.violations = vec![broken.clone()];
    assert_eq!(
        summary.all_warnings(),
        [
            singular,
            Warning::AccelerationSpike,
            Warning::Violation(broken),
            open
        ]
    );
}

fn spike(quantity: SpikeQuantity, joint: usize, start: f64, end: f64, causes: Vec<SpikeCause>) -> Warning {
    Warning::Spike {
        quantity,
        joint,
        start_time: start,
        end_time: end,
        peak_time: (start + end) / 2.0,
        peak: 9.0,
        typical: 1.0,
        unit: "rad/s",
        causes,
    }
}

/// The limiting joint is the rated one with the largest `|peak| / rating` (the first of a
/// tie; an unrated joint's larger peak does not count), a peak inside a listed spike episode
/// names it (an acceleration episode before a speed one, both ends inclusive), and it is set
/// by the spike only above what gravity and contact alone give the joint. Shares, times and
/// words by hand.
#[test]
fn the_limiting_joint_and_its_spike_as_worked_by_hand() {
    let model = scriber::catalog::load("ur3").unwrap();
    let mut summary = Summary::new(&model);
    summary.rated = vec![Some(100.0), Some(50.0), None, Some(10.0), None, None];
    let peak = |value, time| Peak { value, at: at(time) };
    // Shares 0.6, 0.6, -, 0.5.
    summary.torque_peaks = vec![
        peak(-60.0, 1.0),
        peak(30.0, 2.0),
        peak(1000.0, 0.5),
        peak(5.0, 3.0),
        peak(0.0, 0.0),
        peak(0.0, 0.0),
    ];
    summary.peaks_without_inertia = vec![60.0, 35.0, 0.0, 5.0, 0.0, 0.0];
    let limiting = Verdict::of(&summary).limiting_joint.unwrap();
    assert_eq!((limiting.joint, limiting.peak, limiting.rated), (1, -60.0, 100.0));
    assert_eq!((limiting.share, limiting.at), (0.6, at(1.0)));
    assert_eq!(limiting.in_spike, None);
    assert!(!limiting.set_by_spike());

    // Joint 2 at 40 of 50: 0.8, inside both episodes at t = 2.
    summary.torque_peaks[1] = peak(40.0, 2.0);
    summary.warnings = vec![
        spike(SpikeQuantity::Acceleration, 6, 1.9, 2.1, vec![]),
        spike(
            SpikeQuantity::Speed,
            5,
            1.5,
            2.5,
            vec![SpikeCause::SegmentBoundary { time: 2.0 }],
        ),
    ];
    summary.violations = vec![violation(ViolationKind::VelocityLimit, 5, 2.5)];
    let verdict = Verdict::of(&summary);
    let limiting = verdict.limiting_joint.clone().unwrap();
    assert_eq!((limiting.joint, limiting.share, limiting.at), (2, 0.8, at(2.0)));
    let in_spike = limiting.in_spike.clone().expect("inside the episodes");
    assert_eq!(
        (
            in_spike.quantity,
            in_spike.joint,
            in_spike.start_time,
            in_spike.end_time
        ),
        (SpikeQuantity::Acceleration, 6, 1.9, 2.1)
    );
    assert_eq!(in_spike.peak_time, 2.0);
    // 40 above the 35 without inertia: set by the spike; at 40 or above, not.
    assert!(limiting.set_by_spike());
    for without in [40.0, 45.0] {
        let j = LimitingJoint {
            peak_without_inertia: without,
            ..limiting.clone()
        };
        assert!(!j.set_by_spike(), "{without}");
    }
    // The speed episode's ends are inside it; past them, nothing.
    let speed = InSpike::containing(&summary, 2.5).expect("the speed episode's end");
    assert_eq!((speed.quantity, speed.joint), (SpikeQuantity::Speed, 5));
    assert_eq!(InSpike::containing(&summary, 1.5).map(|s| s.joint), Some(5));
    assert_eq!(InSpike::containing(&summary, 2.51), None);
    assert_eq!(InSpike::containing(&summary, 1.49), None);
    // Speed listed first: the acceleration episode still wins where both hold.
    summary.warnings.reverse();
    assert_eq!(
        InSpike::containing(&summary, 2.0).map(|s| s.quantity),
        Some(SpikeQuantity::Acceleration)
    );
    summary.warnings.reverse();
    assert_eq!(
        verdict.first_violations_in_spike,
        [Some(speed.clone())],
        "the speed violation at t = 2.5 s"
    );
    assert_eq!(
        speed.clause(),
        "inside a speed spike at a velocity jump of the timing (t = 1.500 to 2.500 s)"
    );
    assert_eq!(
        in_spike.clause(),
        "inside an acceleration spike of unidentified cause (t = 1.900 to 2.100 s)"
    );

    summary.link_clearance = Some(LinkClearance {
        link: 3,
        distance: -0.002,
        at: at(1.25),
    });
    let verdict = Verdict::of(&summary);
    let lines = verdict.lines(&summary);
    assert_eq!(lines[0], "verdict: NOT FEASIBLE: 1 limit(s) broken");
    assert_eq!(
        lines[1],
        "  limiting joint: 2 at 80.0% of its rating (40.0000 of 50.0) at t = 2.000 s, segment 1, stroke 1, \
         inside an acceleration spike of unidentified cause (t = 1.900 to 2.100 s): the peak is set by the \
         spike, not the drawing (without inertial torques the joint peaks at 35.0000)"
    );
    assert!(
        lines[2].starts_with("  first velocity limit: joint 5 at t = 2.500 s"),
        "{lines:?}"
    );
    assert_eq!(
        lines.last().unwrap(),
        "  closest link to the wall: link 3 at -2.0 mm, THROUGH the wall (t = 1.250 s)"
    );
    // Nothing broken: the feasible headline.
    summary.violations.clear();
    assert!(Verdict::of(&summary)
        .headline(&summary)
        .starts_with("FEASIBLE: no joint limit"));
}

/// Two episodes of one quantity holding the same time (on different joints): the first listed
/// is named, for speed and for acceleration alike.
#[test]
fn of_two_episodes_of_a_quantity_the_first_listed_is_named() {
    let model = scriber::catalog::load("ur3").unwrap();
    let mut summary = Summary::new(&model);
    for quantity in [SpikeQuantity::Speed, SpikeQuantity::Acceleration] {
        summary.warnings = vec![
            spike(quantity, 2, 1.0, 3.0, vec![]),
            spike(quantity, 4, 1.5, 2.5, vec![]),
        ];
        let named = InSpike::containing(&summary, 2.0).expect("inside both");
        assert_eq!((named.quantity, named.joint), (quantity, 2));
    }
}

/// The verdict's words for the other cases: a wall crossing names its link, a tracking error
/// the pen; a headroom that never binds is unbounded, none at all names the joint; a run at
/// 0 N with rated joints says the headroom is not computed, and without ratings says nothing.
#[test]
fn the_verdict_names_links_the_pen_and_every_kind_of_headroom() {
    let model = scriber::catalog::load("ur3").unwrap();
    let mut summary = Summary::new(&model);
    summary.force = 2.0;
    summary.violations = vec![
        violation(ViolationKind::WallCrossing, 4, 1.0),
        violation(ViolationKind::Tracking, 0, 2.0),
    ];
    let lines = |summary: &Summary| Verdict::of(summary).lines(summary);
    let text = lines(&summary);
    assert!(
        text.iter()
            .any(|l| l.starts_with("  first link through the wall: link 4 at t = 1.000 s")),
        "{text:?}"
    );
    assert!(
        text.iter()
            .any(|l| l.starts_with("  first path not followed: pen at t = 2.000 s")),
        "{text:?}"
    );
    // Every interval unbounded: the force loads no rated joint.
    assert!(
        text.contains(&"  force headroom: unbounded (the pressing force loads no rated joint)".to_string())
    );
    // Joint 2 admits [0, 20]: it binds at 20 N and needs no pressing (a lower end of
    // exactly 0 is no need).
    let mut from_zero = HeadroomInterval::unbounded();
    from_zero.add(-20.0, 2.0, 20.0, at(0.25));
    assert_eq!((from_zero.lowest, from_zero.highest), (0.0, 20.0));
    summary.headroom[1] = Some(from_zero);
    let text = lines(&summary);
    assert!(text.iter().any(|l| l.contains("up to 20.000 N")), "{text:?}");
    assert!(!text.iter().any(|l| l.contains("needs at least")), "{text:?}");
    // Joint 3 broken at every force.
    let mut broken = HeadroomInterval::unbounded();
    broken.add(30.0, 0.0, 20.0, at(0.5));
    summary.headroom[2] = Some(broken);
    assert!(lines(&summary)
        .contains(&"  force headroom: none: joint 3 breaks its rating at every pressing force".to_string()));
    // At 0 N: no headroom, said so while a joint is rated, silent once none is.
    summary.headroom = vec![None; 6];
    summary.force = 0.0;
    assert!(lines(&summary)
        .iter()
        .any(|l| l.starts_with("  force headroom: not computed: the run presses with 0 N")));
    summary.rated = vec![None; 6];
    assert!(!lines(&summary).iter().any(|l| l.contains("force headroom")));
    // Pressing without ratings: silent too.
    summary.force = 2.0;
    assert!(!lines(&summary).iter().any(|l| l.contains("force headroom")));
}
