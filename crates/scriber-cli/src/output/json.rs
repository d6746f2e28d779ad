//! `summary.json`: the library's typed summary and verdict, laid out as typed records, so
//! the file is a view of the same values the terminal and the report show. Keys are only
//! ever added (other tools read them); the verdict comes first.

use crate::output::run::DrawRun;
use scriber::task::redundancy::joint_limit_margins;
use scriber::task::simulate::{Dynamics, Integrator};
use scriber::task::summary::{JointStats, Violation, When};
use scriber::task::verdict::InSpike;
use scriber::task::warning::Warning;
use serde::ser::SerializeMap;
use serde::{Serialize, Serializer};

/// The whole file.
#[derive(Serialize)]
pub struct SummaryJson<'a> {
    verdict: VerdictJson,
    scenario: &'a str,
    robot: &'a str,
    samples: usize,
    duration_s: f64,
    solver: Integrator,
    dynamics: Dynamics,
    contact: ContactJson,
    start_joints: &'a [f64],
    torque: StatsJson<'a>,
    torque_parts: TorquePartsJson<'a>,
    joints: JointsJson<'a>,
    rated_torque: &'a [Option<f64>],
    torque_margin: Vec<Option<f64>>,
    torque_utilisation: Vec<Option<f64>>,
    /// Speed limit a joint (rad/s or m/s; `null`: none known).
    speed_limit: &'a [Option<f64>],
    /// Each joint's largest `|qd|`, signed, and when.
    speed_peak: Vec<PeakJson>,
    /// `|speed_peak| / speed_limit`.
    speed_utilisation: Vec<Option<f64>>,
    /// Acceleration limit a joint (rad/s^2 or m/s^2; `null`: none known).
    acceleration_limit: &'a [Option<f64>],
    /// Each joint's largest `|qdd|`, signed, and when.
    acceleration_peak: Vec<PeakJson>,
    /// `|acceleration_peak| / acceleration_limit`.
    acceleration_utilisation: Vec<Option<f64>>,
    joint_limit_margin: Vec<Option<f64>>,
    tracking: TrackingJson,
    singularity: SingularityJson,
    strokes: StrokesJson,
    violations: Vec<ViolationJson>,
    warnings: Vec<String>,
    /// Typed, each once: broken limits are detailed under `violations` already.
    warnings_typed: Vec<&'a Warning>,
    notes: &'a [String],
    /// With `timing.fastest = true`: how the timing was found and what binds it.
    #[serde(skip_serializing_if = "Option::is_none")]
    fastest: Option<FastestJson>,
    compute_seconds: f64,
}

/// `fastest` in `summary.json`.
#[derive(Serialize)]
struct FastestJson {
    duration_s: f64,
    /// At the scenario's own timing, along whose joint path the fastest was found.
    reference_duration_s: f64,
    speed_up: f64,
    safety: f64,
    passes: usize,
    /// Every sample within every limit times `safety` (else the verdict says where).
    within_limits: bool,
    /// (grid point, limit) pairs the checks tightened, and the smallest factor.
    tightened_points: usize,
    tightest_factor: f64,
    /// How long each limit binds, longest first.
    binding: Vec<BindingJson>,
    unbound_s: f64,
}

#[derive(Serialize)]
struct BindingJson {
    /// `speed`, `acceleration`, `torque`, `pen-speed`, `pen-acceleration`.
    limit: &'static str,
    /// 1-based; `null` for the pen's limits.
    joint: Option<usize>,
    seconds: f64,
}

impl FastestJson {
    fn new(fastest: &scriber::task::fastest::Fastest) -> FastestJson {
        FastestJson {
            duration_s: fastest.duration(),
            reference_duration_s: fastest.reference_duration,
            speed_up: fastest.reference_duration / fastest.duration(),
            safety: fastest.safety,
            passes: fastest.passes,
            within_limits: fastest.within,
            tightened_points: fastest.tightened,
            tightest_factor: fastest.tightest,
            binding: fastest
                .binding_time
                .iter()
                .map(|(limit, seconds)| BindingJson {
                    limit: limit.kind(),
                    joint: limit.joint().map(|j| j + 1),
                    seconds: *seconds,
                })
                .collect(),
            unbound_s: fastest.unbound_time,
        }
    }
}

impl<'a> SummaryJson<'a> {
    /// The file of `run`.
    pub fn new(run: &'a DrawRun) -> Self {
        let (scenario, summary) = (run.scenario, &run.summary);
        let task = &scenario.task;
        SummaryJson {
            verdict: VerdictJson::new(run),
            scenario: &scenario.name,
            robot: &summary.robot,
            samples: summary.samples,
            duration_s: summary.duration,
            solver: task.integrator,
            dynamics: task.dynamics,
            contact: ContactJson {
                force_n: task.contact.force,
                friction: task.contact.friction,
            },
            start_joints: &task.start,
            torque: StatsJson::new(&summary.torque),
            torque_parts: TorquePartsJson {
                gravity: StatsJson::new(&summary.gravity),
                contact: StatsJson::new(&summary.contact),
                inertial: StatsJson::new(&summary.inertial),
            },
            joints: JointsJson {
                position: StatsJson::new(&summary.position),
                velocity: StatsJson::new(&summary.velocity),
            },
            rated_torque: &summary.rated,
            torque_margin: summary.torque_margin(),
            torque_utilisation: summary.torque_utilisation(),
            speed_limit: &summary.speed_limits,
            speed_peak: summary.speed_peaks.iter().map(PeakJson::new).collect(),
            speed_utilisation: summary.speed_utilisation(),
            acceleration_limit: &summary.acceleration_limits,
            acceleration_peak: summary.acceleration_peaks.iter().map(PeakJson::new).collect(),
            acceleration_utilisation: summary.acceleration_utilisation(),
            joint_limit_margin: joint_limit_margins(&task.model, summary),
            tracking: TrackingJson {
                max_error: summary.max_tracking_error,
                max_error_time_s: summary.max_tracking_error_time,
                closure_error: summary.closure_error,
                end_error: summary.end_error,
                closed_path: summary.closed_path,
                max_orientation_error_rad: summary.max_orientation_error,
                max_wall_distance: summary.max_wall_distance,
            },
            singularity: SingularityJson {
                min_singular_value: summary.min_singular_value,
                min_singular_value_time_s: summary.min_singular_value_time,
                samples_below_threshold: summary.singular_samples,
                min_manipulability: summary.min_manipulability,
                min_rank: summary.min_rank,
            },
            strokes: StrokesJson {
                count: summary.strokes,
                pen_up_travel_m: summary.pen_up_travel,
                file_order_pen_up_travel_m: summary.file_order_travel,
                drawn_length_m: task.path.drawn_length(),
            },
            violations: summary.violations.iter().map(ViolationJson::new).collect(),
            warnings: summary.all_warnings().iter().map(ToString::to_string).collect(),
            warnings_typed: summary.warnings.iter().collect(),
            notes: &scenario.notes,
            fastest: scenario.fastest.as_ref().map(FastestJson::new),
            compute_seconds: run.compute_seconds,
        }
    }
}

#[derive(Serialize)]
struct ContactJson {
    force_n: f64,
    friction: f64,
}

#[derive(Serialize)]
struct StatsJson<'a> {
    max: &'a [f64],
    min: &'a [f64],
    mean: Vec<f64>,
    rms: Vec<f64>,
    peak: Vec<f64>,
}

impl<'a> StatsJson<'a> {
    fn new(stats: &'a JointStats) -> Self {
        StatsJson {
            max: &stats.max,
            min: &stats.min,
            mean: stats.mean(),
            rms: stats.rms(),
            peak: stats.peak(),
        }
    }
}

#[derive(Serialize)]
struct TorquePartsJson<'a> {
    gravity: StatsJson<'a>,
    contact: StatsJson<'a>,
    inertial: StatsJson<'a>,
}

#[derive(Serialize)]
struct JointsJson<'a> {
    position: StatsJson<'a>,
    velocity: StatsJson<'a>,
}

#[derive(Serialize)]
struct TrackingJson {
    max_error: f64,
    max_error_time_s: f64,
    closure_error: f64,
    end_error: f64,
    closed_path: bool,
    max_orientation_error_rad: f64,
    max_wall_distance: f64,
}

#[derive(Serialize)]
struct SingularityJson {
    min_singular_value: f64,
    min_singular_value_time_s: f64,
    samples_below_threshold: usize,
    min_manipulability: f64,
    min_rank: usize,
}

#[derive(Serialize)]
struct StrokesJson {
    count: usize,
    pen_up_travel_m: f64,
    file_order_pen_up_travel_m: f64,
    drawn_length_m: f64,
}

/// A broken limit in the `violations` list (`kind` is the label, as it has always been).
#[derive(Serialize)]
struct ViolationJson {
    kind: &'static str,
    joint: usize,
    time_s: f64,
    segment: usize,
    value: f64,
    limit: f64,
    samples: usize,
    worst: f64,
    stroke: usize,
}

impl ViolationJson {
    fn new(v: &Violation) -> Self {
        ViolationJson {
            kind: v.kind.label(),
            joint: v.joint,
            time_s: v.time,
            segment: v.segment,
            value: v.value,
            limit: v.limit,
            samples: v.samples,
            worst: v.worst,
            stroke: v.stroke,
        }
    }
}

#[derive(Serialize)]
struct PeakJson {
    value: f64,
    #[serde(flatten)]
    at: WhenJson,
}

impl PeakJson {
    fn new(peak: &scriber::task::summary::Peak) -> Self {
        PeakJson {
            value: peak.value,
            at: WhenJson::new(&peak.at),
        }
    }
}

#[derive(Serialize)]
struct WhenJson {
    time_s: f64,
    segment: usize,
    stroke: usize,
}

impl WhenJson {
    fn new(at: &When) -> Self {
        WhenJson {
            time_s: at.time,
            segment: at.segment,
            stroke: at.stroke,
        }
    }
}

/// A force, or `null` for an infinity (JSON has none; the `status` beside it says
/// `unbounded`).
fn finite_force(force: Option<f64>) -> Option<f64> {
    force.filter(|f| f.is_finite())
}

fn force_status(force: Option<f64>) -> &'static str {
    match force {
        None => "none",
        Some(f) if f.is_infinite() => "unbounded",
        Some(_) => "bounded",
    }
}

/// The `verdict` object.
#[derive(Serialize)]
struct VerdictJson {
    feasible: bool,
    limiting_joint: Option<LimitingJointJson>,
    limiting_speed: Option<LimitingSpeedJson>,
    limiting_acceleration: Option<LimitingSpeedJson>,
    first_violations: FirstViolations,
    force_headroom: Option<HeadroomJson>,
    force_headroom_per_joint: Vec<JointHeadroomJson>,
    link_wall_clearance: Option<ClearanceJson>,
    lines: Vec<String>,
}

impl VerdictJson {
    fn new(run: &DrawRun) -> Self {
        let (verdict, summary) = (&run.verdict, &run.summary);
        VerdictJson {
            feasible: verdict.feasible,
            limiting_joint: verdict.limiting_joint.clone().map(|j| LimitingJointJson {
                joint: j.joint,
                peak: j.peak,
                rated: j.rated,
                share: j.share,
                time_s: j.at.time,
                segment: j.at.segment,
                stroke: j.at.stroke,
                in_spike: j.in_spike.is_some(),
                set_by_spike: j.set_by_spike(),
                peak_without_inertia: j.peak_without_inertia,
                spike: j.in_spike,
            }),
            limiting_speed: verdict.limiting_speed.as_ref().map(LimitingSpeedJson::new),
            limiting_acceleration: verdict.limiting_acceleration.as_ref().map(LimitingSpeedJson::new),
            first_violations: FirstViolations(
                verdict
                    .first_violations
                    .iter()
                    .zip(&verdict.first_violations_in_spike)
                    .map(|(v, spike)| FirstViolationJson {
                        key: v.kind.key(),
                        joint: v.joint,
                        time_s: v.time,
                        segment: v.segment,
                        stroke: v.stroke,
                        value: v.value,
                        limit: v.limit,
                        samples: v.samples,
                        worst: v.worst,
                        what: v.describe(),
                        in_spike: spike.is_some(),
                        spike: spike.clone(),
                    })
                    .collect(),
            ),
            force_headroom: verdict.headroom.map(|h| HeadroomJson {
                max_force_n: finite_force(h.force),
                status: force_status(h.force),
                joint: h.joint,
                binds_at: h
                    .at
                    .filter(|_| h.force.is_some_and(f64::is_finite))
                    .as_ref()
                    .map(WhenJson::new),
                force_n: summary.force,
            }),
            force_headroom_per_joint: summary
                .headroom
                .iter()
                .enumerate()
                .map(|(i, interval)| match interval {
                    None => JointHeadroomJson::Unknown {
                        joint: i + 1,
                        max_force_n: None,
                        status: "no rating or no contact force",
                    },
                    Some(h) => {
                        let largest = h.largest_force();
                        JointHeadroomJson::Known {
                            joint: i + 1,
                            max_force_n: finite_force(largest),
                            min_force_n: if h.lowest > 0.0 { h.lowest } else { 0.0 },
                            status: force_status(largest),
                            binds_at: h
                                .highest_at
                                .filter(|_| largest.is_some_and(f64::is_finite))
                                .as_ref()
                                .map(WhenJson::new),
                        }
                    }
                })
                .collect(),
            link_wall_clearance: verdict.link_clearance.map(|c| ClearanceJson {
                link: c.link,
                distance_m: c.distance,
                time_s: c.at.time,
                segment: c.at.segment,
                stroke: c.at.stroke,
            }),
            lines: run.verdict_lines(),
        }
    }
}

#[derive(Serialize)]
struct LimitingJointJson {
    joint: usize,
    peak: f64,
    rated: f64,
    share: f64,
    time_s: f64,
    segment: usize,
    stroke: usize,
    /// Whether the peak falls inside a spike episode, whether the spike sets it (above
    /// the joint's peak without inertial torques), and which episode.
    in_spike: bool,
    set_by_spike: bool,
    peak_without_inertia: f64,
    spike: Option<InSpike>,
}

/// The joint nearest its speed limit (`share = |peak| / limit`; the same path timed
/// `1 / share` times faster brings it to the limit).
#[derive(Serialize)]
struct LimitingSpeedJson {
    joint: usize,
    peak: f64,
    limit: f64,
    share: f64,
    time_s: f64,
    segment: usize,
    stroke: usize,
}

impl LimitingSpeedJson {
    fn new(j: &scriber::task::verdict::LimitingSpeed) -> Self {
        LimitingSpeedJson {
            joint: j.joint,
            peak: j.peak,
            limit: j.limit,
            share: j.share,
            time_s: j.at.time,
            segment: j.at.segment,
            stroke: j.at.stroke,
        }
    }
}

/// The first violation of each kind, keyed by the kind's machine name, in verdict order.
struct FirstViolations(Vec<FirstViolationJson>);

impl Serialize for FirstViolations {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let mut map = serializer.serialize_map(Some(self.0.len()))?;
        for v in &self.0 {
            map.serialize_entry(v.key, v)?;
        }
        map.end()
    }
}

#[derive(Serialize)]
struct FirstViolationJson {
    #[serde(skip)]
    key: &'static str,
    joint: usize,
    time_s: f64,
    segment: usize,
    stroke: usize,
    value: f64,
    limit: f64,
    samples: usize,
    worst: f64,
    what: String,
    in_spike: bool,
    spike: Option<InSpike>,
}

#[derive(Serialize)]
struct HeadroomJson {
    max_force_n: Option<f64>,
    status: &'static str,
    joint: usize,
    binds_at: Option<WhenJson>,
    force_n: f64,
}

/// One joint's force headroom: unknown without a rating or a contact force.
#[derive(Serialize)]
#[serde(untagged)]
enum JointHeadroomJson {
    Unknown {
        joint: usize,
        max_force_n: Option<f64>,
        status: &'static str,
    },
    Known {
        joint: usize,
        max_force_n: Option<f64>,
        min_force_n: f64,
        status: &'static str,
        binds_at: Option<WhenJson>,
    },
}

#[derive(Serialize)]
struct ClearanceJson {
    link: usize,
    distance_m: f64,
    time_s: f64,
    segment: usize,
    stroke: usize,
}
