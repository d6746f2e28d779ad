//! Scenario files (TOML): a drawing task for any arm, wall and drawing. Every field has a
//! default; unknown keys are an error. See `examples/*.toml` for annotated files.
//! Every number is checked against its bound in [`crate::limits`] (listed with the reasons
//! in `docs/limits.md`), every fixed-length array for its exact length, and the wall must
//! face the robot: its normal points from the wall towards the pen and the robot's base.
//!
//! ```toml
//! robot = "ur3-report"               # built-in name, robot file or URDF (relative to this file)
//! # tip = "tool0"                    # URDF only: the tip link (default: end of the longest chain)
//!
//! # [tool]                           # optional: a tool fixed to the robot's TCP, placed in the
//! # xyz = [0.0, 0.0, 0.12]           # TCP frame by xyz then rpy; its com and inertia are in the
//! # rpy = [0.0, 0.0, 0.0]            # tool frame (the new TCP); its mass joins the last body
//! # mass = 0.05
//! # com = [0.0, 0.0, -0.06]
//! # inertia = [1e-5, 1e-5, 1e-6, 0.0, 0.0, 0.0]
//! dynamics = "quasi-static"          # or "full"
//!
//! [start]
//! joints_deg = [0, 0, 90, -90, 0, 0] # or joints = [...] in rad/m, or on_wall = true
//! # on_wall = true                   # solve IK: pen tip at the drawing's first point, pen
//! # guess_deg = [...]                # along -normal, starting from this guess (or
//! #                                  # guess = [...] in rad/m; default: the robot's home)
//!
//! [wall]
//! # point = [x, y, z]                # default: the pen tip at the start joints
//! normal = [1.0, 0.0, 0.0]           # out of the wall, towards the pen
//! up = [0.0, 0.0, 1.0]
//! # link_radii = [0.06, 0.05, 0.04, 0.04, 0.04, 0.04]   # m, one a joint: the links'
//! #                                  # capsules for the wall clearance check (default: the
//! #                                  # robot file's link_radii, else 0.04 m each)
//!
//! [drawing]
//! origin = [0.0, 0.0]                # m, wall coordinates of the drawing's origin
//! scale = 1.0
//! clearance = 0.01                   # m, pen-up height between strokes
//! order = "shortest"                 # or "file": keep the file's stroke order
//! [[drawing.shapes]]
//! shape = "arch"                     # line, polyline, arc, circle, rectangle, polygon, arch,
//! center = [0.0, -0.05]              # svg, text (see drawing::Shape for every key)
//! radius = 0.05
//! height = 0.05
//!
//! [timing]                           # per segment ...
//! segment_duration = 40.0            # s, or durations = [...] (drawn segments only)
//! samples_per_segment = 1000         # or samples = [...]
//! # travel_speed = 0.05              # m/s of pen-up moves (default: mean drawing speed)
//! # travel_rate = 25.0               # Hz of pen-up moves (default: mean drawing rate)
//! # speed = 0.01                     # ... or m/s with
//! # acceleration = 0.05              # m/s^2 and
//! # rate = 100.0                     # Hz; pen-up moves: travel_speed (default speed) and
//! # travel_acceleration = 0.05       # m/s^2 (default acceleration)
//!
//! [contact]
//! force = 5.0                        # N into the wall
//! friction = 0.0                     # Coulomb coefficient
//!
//! [solver]
//! method = "closed-loop"             # "euler" (the report's), "closed-loop", "rk4"
//! position_gain = 5.0                # 1/s (closed-loop)
//! orientation_gain = 5.0             # 1/s (closed-loop)
//! singular_threshold = 0.001         # damping starts below this singular value
//! damping = 0.01                     # largest damping
//! cutoff = 1e-7                      # relative rank cutoff
//! tracking_tolerance = 0.001         # m
//! null_space = true                  # arms with > 6 joints: use the spare freedom to stay
//! null_space_gain = 3.0              # near mid-range and the start posture (see
//! null_space_limit_weight = 1.0      # task::redundancy for what is minimised); no effect
//! null_space_posture_weight = 0.1    # on arms of 6 joints or fewer
//! ```
//!
//! ## Strokes and where the pen starts
//!
//! Consecutive shapes that meet form one stroke; elsewhere the pen lifts by `clearance`,
//! travels and comes down (see [`super::drawing`]). With `order = "shortest"` the strokes
//! are reordered and reversed to shorten that travel ([`super::order`]), with one rule for
//! the start: with `start.on_wall = true`, or start joints and no `wall.point`, the pen
//! starts on the file's first stroke, which stays first (the IK target, or where the drawing
//! is placed); with start joints and a `wall.point`, the pen tip must be on the wall, and
//! if it is not on the first stroke's start the drawing begins with a pen-up move from
//! there, the first stroke then chosen freely.

use crate::algorithm;
use crate::catalog;
use crate::error::{Error, Result, ScenarioError};
use crate::limits;
use crate::math::Vec3;
use crate::model::{Data, JointKind, Model};
use crate::task::drawing::{Path, PenUpMoves, Point2, Segment, Shape, CONNECT_TOLERANCE, DEFAULT_CLEARANCE};
use crate::task::ik::{self, DampedSolve, IkTarget};
use crate::task::order::{Order, PenStart};
use crate::task::redundancy::NullSpace;
use crate::task::report_replica::{report_arch, report_start};
use crate::task::simulate::{Contact, Dynamics, Integrator, Task};
use crate::task::timing::{Schedule, Timing, TravelTiming};
use crate::task::Wall;
use serde::Deserialize;
use std::path::Path as FsPath;

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct ScenarioFile {
    name: Option<String>,
    robot: Option<String>,
    /// The tip link of a URDF robot.
    tip: Option<String>,
    /// A tool fixed to the robot's TCP, as in robot files.
    tool: Option<crate::model::dh::DhTool>,
    dynamics: Option<String>,
    #[serde(default)]
    start: StartFile,
    #[serde(default)]
    wall: WallFile,
    #[serde(default)]
    drawing: DrawingFile,
    #[serde(default)]
    timing: TimingFile,
    #[serde(default)]
    contact: ContactFile,
    #[serde(default)]
    solver: SolverFile,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct StartFile {
    joints: Option<Vec<f64>>,
    joints_deg: Option<Vec<f64>>,
    on_wall: Option<bool>,
    guess: Option<Vec<f64>>,
    guess_deg: Option<Vec<f64>>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct WallFile {
    #[serde(default, deserialize_with = "limits::exact::exact_option")]
    point: Option<[f64; 3]>,
    #[serde(default, deserialize_with = "limits::exact::exact_option")]
    normal: Option<[f64; 3]>,
    #[serde(default, deserialize_with = "limits::exact::exact_option")]
    up: Option<[f64; 3]>,
    link_radii: Option<Vec<f64>>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct DrawingFile {
    #[serde(default, deserialize_with = "limits::exact::exact_option")]
    origin: Option<Point2>,
    scale: Option<f64>,
    clearance: Option<f64>,
    order: Option<String>,
    /// The library's own shape type: its serde attributes are the file format.
    shapes: Option<Vec<Shape>>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct TimingFile {
    segment_duration: Option<f64>,
    durations: Option<Vec<f64>>,
    #[serde(default, deserialize_with = "limits::samples::option")]
    samples_per_segment: Option<usize>,
    #[serde(default, deserialize_with = "limits::samples::list")]
    samples: Option<Vec<usize>>,
    speed: Option<f64>,
    acceleration: Option<f64>,
    rate: Option<f64>,
    travel_speed: Option<f64>,
    travel_acceleration: Option<f64>,
    travel_rate: Option<f64>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct ContactFile {
    force: Option<f64>,
    friction: Option<f64>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct SolverFile {
    method: Option<String>,
    position_gain: Option<f64>,
    orientation_gain: Option<f64>,
    singular_threshold: Option<f64>,
    damping: Option<f64>,
    cutoff: Option<f64>,
    tracking_tolerance: Option<f64>,
    null_space: Option<bool>,
    null_space_gain: Option<f64>,
    null_space_limit_weight: Option<f64>,
    null_space_posture_weight: Option<f64>,
}

/// A loaded scenario: the task and a name for it.
#[derive(Debug, Clone)]
pub struct Scenario {
    /// A name for reports.
    pub name: String,
    /// The task, ready for [`simulate`](super::simulate::simulate).
    pub task: Task,
    /// Notes about how the scenario was set up (e.g. the solved start joints).
    pub notes: Vec<String>,
}

fn invalid(field: &str, problem: impl Into<String>) -> Error {
    Error::InvalidScenario {
        field: field.to_string(),
        problem: problem.into(),
    }
}

/// `value` if finite and within `[low, high]`, else an error naming `field` and the range.
fn in_range(field: &str, value: f64, low: f64, high: f64, unit: &str) -> Result<f64> {
    if low == f64::MIN_POSITIVE {
        // "> 0" reads better than the smallest positive number.
        return positive_at_most(field, value, high, unit);
    }
    limits::check_range(value, low, high, unit).map_err(|problem| invalid(field, problem))
}

/// `value` if finite, > 0 and at most `high`, else an error naming `field` and the bound.
fn positive_at_most(field: &str, value: f64, high: f64, unit: &str) -> Result<f64> {
    limits::check_positive(value, high, unit).map_err(|problem| invalid(field, problem))
}

fn degrees_to_joints(model: &Model, field: &str, values: &[f64]) -> Result<Vec<f64>> {
    model.check_dimension(field, values)?;
    Ok(values
        .iter()
        .zip(model.joints())
        .map(|(v, joint)| {
            if joint.kind == JointKind::Revolute {
                v.to_radians()
            } else {
                *v
            }
        })
        .collect())
}

impl Scenario {
    /// The founding report's scenario, exactly: `ur3-report` at `(0, 0, 90, -90, 0, 0)` deg,
    /// the wall through the start pen tip with normal base x, the arch traced in 5 segments of
    /// 40 s and 1000 steps, 5 N into the wall, open-loop Euler, quasi-static torques.
    pub fn report() -> Scenario {
        let model = catalog::load("ur3-report").expect("the built-in ur3-report loads");
        let start = report_start().to_vec();
        let mut data = Data::new(&model);
        let tip = algorithm::forward_kinematics(&model, &mut data, &start).translation;
        let wall = Wall::new(tip, Vec3::x(), Vec3::z()).expect("a valid wall");
        let path = Path::from_shapes(&[report_arch()], [0.0, 0.0], 1.0).expect("a valid arch");
        let schedule = Timing::report().schedule(&path).expect("a valid timing");
        Scenario {
            name: "report".into(),
            task: Task {
                model,
                start,
                wall,
                path,
                schedule,
                contact: Contact {
                    force: 5.0,
                    friction: 0.0,
                },
                integrator: Integrator::Euler,
                solve: DampedSolve::default(),
                null_space: Some(NullSpace::default()),
                dynamics: Dynamics::QuasiStatic,
                tracking_tolerance: 1e-3,
            },
            notes: vec![
                "the founding report's scenario; the report's own table came from a script with two \
                 mistakes and differs from these numbers: see docs/report.md"
                    .to_string(),
            ],
        }
    }

    /// Reads a scenario file. Robot files named in it are looked up relative to its folder.
    ///
    /// # Errors
    /// [`Error::Read`] when the file cannot be read, and the errors of [`Scenario::from_str`].
    pub fn load(path: &FsPath) -> Result<Scenario> {
        let name = path.display().to_string();
        let text = crate::io::read_text_file(path, "scenario", crate::io::MAX_SCENARIO_BYTES)?;
        let base = path.parent().unwrap_or(FsPath::new("."));
        let default_name = path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default();
        Scenario::from_str(&text, &name, base, &default_name)
    }

    /// Parses a scenario's text; `source_name` prefixes errors, `base` resolves robot files.
    ///
    /// # Errors
    /// [`Error::Toml`] for a syntax error, a value of the wrong type or an unknown key, with
    /// the dotted key path, line and column; [`Error::Scenario`] for a bad value, with the
    /// key path as written (`drawing.shapes[2].radius`), the line and column of its value
    /// (of its table, for a key left to its default) and, for a bad robot, URDF or SVG file
    /// that a key names, that file's error as its [`source`](std::error::Error::source).
    pub fn from_str(text: &str, source_name: &str, base: &FsPath, default_name: &str) -> Result<Scenario> {
        let file: ScenarioFile = toml::from_str(text).map_err(|e| {
            let shape = failing_shape(text).map(|i| format!("drawing.shapes[{i}]"));
            crate::toml_location::toml_error_within(text, source_name, &e, shape.as_deref())
        })?;
        build(file, base, default_name).map_err(|e| placed_in_file(e, text, source_name))
    }
}

/// The first of the drawing's shapes that does not read as a [`Shape`]: serde reports errors
/// inside a tagged enum at the whole array, so the culprit is found by reading each alone.
fn failing_shape(text: &str) -> Option<usize> {
    let table: toml::Table = toml::from_str(text).ok()?;
    let shapes = table.get("drawing")?.get("shapes")?.as_array()?;
    shapes
        .iter()
        .position(|shape| Shape::deserialize(shape.clone()).is_err())
}

/// `error` as a [`ScenarioError`] of the file `source_name` (whose text is `text`): the key
/// it names, found in the text for its line and column.
fn placed_in_file(error: Error, text: &str, source_name: &str) -> Error {
    let mut error = match error {
        Error::Scenario(error) => *error,
        Error::InvalidScenario { field, problem } => ScenarioError::new(field, problem),
        Error::Dimension {
            what,
            expected,
            found,
        } => ScenarioError::new(what, format!("expected {expected} values, got {found}")),
        Error::InvalidTool { field, problem } => ScenarioError::new(format!("tool.{field}"), problem),
        other => ScenarioError {
            source: Some(Box::new(other)),
            ..ScenarioError::new("", "")
        },
    };
    error.source_name = source_name.to_string();
    if !error.key.is_empty() {
        let found = crate::toml_location::Document::parse(text).and_then(|d| d.locate(&error.key));
        error.location = found.map(|f| f.location);
        // A key that is not a plain path (none today) is not called a default.
        error.key_in_file = found.map_or(crate::toml_location::parse_path(&error.key).is_none(), |f| {
            f.in_file
        });
    }
    Error::Scenario(Box::new(error))
}

fn load_robot(name: &str, tip: Option<&str>, base: &FsPath) -> Result<Model> {
    let path = base.join(name);
    if catalog::source(name).is_none() && !path.exists() {
        return Err(invalid(
            "robot",
            format!(
                "`{}` is neither a built-in robot ({}) nor a robot or URDF file ({} does not exist)",
                limits::echo(name),
                catalog::names().collect::<Vec<_>>().join(", "),
                limits::echo(&path.display().to_string())
            ),
        ));
    }
    catalog::resolve_with(name, tip, base)
}

/// The robot with the scenario's tool and link radii, and the notes its loading left.
fn robot(file: &ScenarioFile, base: &FsPath) -> Result<Model> {
    let name = file.robot.as_deref().unwrap_or("ur3-report");
    let mut model = load_robot(name, file.tip.as_deref(), base).map_err(|e| match e {
        Error::InvalidScenario { .. } => e,
        Error::InvalidModel {
            field: "tip",
            problem,
        } => invalid("tip", problem),
        // A tip that is not a link of the URDF: the `tip` key is at fault.
        Error::InvalidUrdf { ref element, .. } if element.starts_with("tip ") => {
            Error::in_named_file("tip", format!("{:?}", file.tip.as_deref().unwrap_or_default()), e)
        }
        // The robot file's own error, under the key that names it.
        other => Error::in_named_file("robot", format!("{name:?}"), other),
    })?;
    if let Some(tool) = &file.tool {
        // Placed in the frame of the robot's TCP; com and inertia in the tool frame.
        model = model.with_tool(tool)?;
    }
    if let Some(radii) = &file.wall.link_radii {
        for &radius in radii {
            in_range("wall.link_radii", radius, 0.0, limits::MAX_LINK_RADIUS_M, " m")?;
        }
        model = model.with_link_radii(radii, "wall.link_radii")?;
    }
    Ok(model)
}

/// The scenario, section by section: robot, dynamics, the drawing's strokes, start pose and
/// wall (which fix where the pen starts), the path with its pen-up moves, timing, contact,
/// solver.
fn build(file: ScenarioFile, base: &FsPath, default_name: &str) -> Result<Scenario> {
    let model = robot(&file, base)?;
    let mut notes: Vec<String> = model.notes().to_vec();
    let dynamics = dynamics(file.dynamics.as_deref())?;
    let strokes = drawing_strokes(&file.drawing, base)?;
    let (start, wall, pen_start) = start_and_wall(&model, &file.start, &file.wall, &strokes, &mut notes)?;
    let path = drawing_path(&file.drawing, strokes, pen_start)?;
    crate::task::wall::reach::check_reach(&model, &wall, &path)?;
    let schedule = timing(&file.timing, &path)?;
    let contact = contact(&file.contact)?;
    let (solve, integrator, tracking_tolerance) = solver(&file.solver, &schedule)?;
    let null_space = null_space(&file.solver, &model, &schedule)?;
    Ok(Scenario {
        name: file.name.unwrap_or_else(|| default_name.to_string()),
        task: Task {
            model,
            start,
            wall,
            path,
            schedule,
            contact,
            integrator,
            solve,
            null_space,
            dynamics,
            tracking_tolerance,
        },
        notes,
    })
}

fn dynamics(name: Option<&str>) -> Result<Dynamics> {
    match name.unwrap_or("quasi-static") {
        "quasi-static" => Ok(Dynamics::QuasiStatic),
        "full" => Ok(Dynamics::Full),
        other => Err(invalid(
            "dynamics",
            format!(
                "expected \"quasi-static\" or \"full\", got \"{}\"",
                limits::echo(other)
            ),
        )),
    }
}

/// The placed strokes in file order; `svg` files are resolved relative to `base`.
fn drawing_strokes(drawing: &DrawingFile, base: &FsPath) -> Result<Vec<Vec<Segment>>> {
    let shapes: Vec<Shape> = match &drawing.shapes {
        Some(list) => list
            .iter()
            .cloned()
            .map(|shape| match shape {
                Shape::Svg {
                    file,
                    width,
                    height,
                    center,
                    tolerance,
                } => Shape::Svg {
                    file: base.join(file),
                    width,
                    height,
                    center,
                    tolerance,
                },
                other => other,
            })
            .collect(),
        None => vec![report_arch()],
    };
    let origin = drawing.origin.unwrap_or([0.0, 0.0]);
    let scale = drawing.scale.unwrap_or(1.0);
    Path::strokes_from_shapes(&shapes, origin, scale)
}

/// The strokes joined by pen-up moves in the order `drawing.order` asks for.
fn drawing_path(drawing: &DrawingFile, strokes: Vec<Vec<Segment>>, start: PenStart) -> Result<Path> {
    let order = match drawing.order.as_deref().unwrap_or("shortest") {
        "shortest" => Order::Shortest,
        "file" => Order::File,
        other => {
            return Err(invalid(
                "drawing.order",
                format!(
                    "expected \"shortest\" or \"file\", got \"{}\"",
                    limits::echo(other)
                ),
            ))
        }
    };
    let clearance = positive_at_most(
        "drawing.clearance",
        drawing.clearance.unwrap_or(DEFAULT_CLEARANCE),
        limits::MAX_CLEARANCE_M,
        " m",
    )?;
    Path::from_strokes(
        strokes,
        &PenUpMoves {
            clearance,
            order,
            start,
        },
    )
}

fn timing(t: &TimingFile, path: &Path) -> Result<Schedule> {
    let per_segment = t.segment_duration.is_some()
        || t.durations.is_some()
        || t.samples_per_segment.is_some()
        || t.samples.is_some();
    let by_speed = t.speed.is_some() || t.acceleration.is_some() || t.rate.is_some();
    if per_segment && by_speed {
        return Err(invalid(
            "timing",
            "give either per-segment durations and samples, or speed, acceleration and rate, not both",
        ));
    }
    if t.segment_duration.is_some() && t.durations.is_some() {
        return Err(invalid("timing", "give segment_duration or durations, not both"));
    }
    if t.samples_per_segment.is_some() && t.samples.is_some() {
        return Err(invalid("timing", "give samples_per_segment or samples, not both"));
    }
    if let Some(duration) = t.segment_duration {
        in_range(
            "timing.segment_duration",
            duration,
            f64::MIN_POSITIVE,
            limits::MAX_DURATION_S,
            " s (one day)",
        )?;
    }
    if let Some(samples) = t.samples_per_segment {
        if samples == 0 || samples as u64 > limits::MAX_TOTAL_SAMPLES {
            return Err(invalid(
                "timing.samples_per_segment",
                format!(
                    "must be from 1 to the limit of {} samples of a run, got {samples}",
                    limits::MAX_TOTAL_SAMPLES
                ),
            ));
        }
    }
    for (field, value) in [
        ("timing.acceleration", t.acceleration),
        ("timing.travel_acceleration", t.travel_acceleration),
    ] {
        if let Some(value) = value {
            positive_at_most(field, value, limits::MAX_ACCELERATION_M_S2, " m/s^2")?;
        }
    }
    if by_speed && t.travel_rate.is_some() {
        return Err(invalid(
            "timing.travel_rate",
            "applies to per-segment timing only: with speed timing, pen-up moves are sampled at `rate`",
        ));
    }
    if !by_speed && t.travel_acceleration.is_some() {
        return Err(invalid(
            "timing.travel_acceleration",
            "applies to speed timing only (with speed, acceleration and rate)",
        ));
    }
    let timing = if by_speed {
        Timing::Speed {
            speed: t
                .speed
                .ok_or_else(|| invalid("timing.speed", "is needed with acceleration and rate"))?,
            acceleration: t.acceleration.unwrap_or(f64::INFINITY).min(1e12),
            rate: t.rate.unwrap_or(100.0),
        }
    } else {
        Timing::PerSegment {
            durations: t
                .durations
                .clone()
                .unwrap_or_else(|| vec![t.segment_duration.unwrap_or(40.0)]),
            samples: t
                .samples
                .clone()
                .unwrap_or_else(|| vec![t.samples_per_segment.unwrap_or(1000)]),
        }
    };
    let travel = TravelTiming {
        speed: t.travel_speed,
        acceleration: t.travel_acceleration,
        rate: t.travel_rate,
    };
    // The timing names its lists; the file may have given one value for every segment.
    timing.schedule_with_travel(path, &travel).map_err(|e| match e {
        Error::InvalidScenario { field, problem } => {
            let field = match field.as_str() {
                "timing.durations" if t.durations.is_none() => "timing.segment_duration".to_string(),
                "timing.samples" if t.samples.is_none() => "timing.samples_per_segment".to_string(),
                _ => field,
            };
            Error::InvalidScenario { field, problem }
        }
        other => other,
    })
}

/// Start joints, the wall, and where the pen starts relative to the drawing (see the
/// module docs); `first_point` is the start of the file's first stroke.
fn start_and_wall(
    model: &Model,
    start: &StartFile,
    wall: &WallFile,
    strokes: &[Vec<Segment>],
    notes: &mut Vec<String>,
) -> Result<(Vec<f64>, Wall, PenStart)> {
    let first_point = strokes[0][0].start();
    if let Some(point) = wall.point {
        for x in point {
            in_range(
                "wall.point",
                x,
                -limits::MAX_COORDINATE_M,
                limits::MAX_COORDINATE_M,
                " m",
            )?;
        }
    }
    let normal = Vec3::from(wall.normal.unwrap_or([1.0, 0.0, 0.0]));
    let up = Vec3::from(wall.up.unwrap_or([0.0, 0.0, 1.0]));
    let on_wall = start.on_wall.unwrap_or(false);
    if on_wall && (start.joints.is_some() || start.joints_deg.is_some()) {
        return Err(invalid(
            "start",
            "give joints (or joints_deg) or on_wall = true, not both",
        ));
    }
    if start.joints.is_some() && start.joints_deg.is_some() {
        return Err(invalid("start", "give joints or joints_deg, not both"));
    }
    if on_wall {
        let point = wall
            .point
            .ok_or_else(|| invalid("wall.point", "is needed with start.on_wall = true"))?;
        let wall = Wall::new(Vec3::from(point), normal, up)?;
        wall_faces_base(model, &wall, true)?;
        // Before the inverse kinematics, whose failure would say less.
        crate::task::wall::reach::check_reach_of_strokes(model, &wall, strokes)?;
        let q = start_on_wall(model, start, &wall, first_point, notes)?;
        Ok((q, wall, PenStart::FirstStroke))
    } else {
        let q = start_joints(model, start)?;
        let mut data = Data::new(model);
        let tip = algorithm::forward_kinematics(model, &mut data, &q).translation;
        match wall.point {
            // The wall through the start pen tip, drawing origin placed so the drawing starts there.
            None => {
                let probe = Wall::new(tip, normal, up)?;
                let wall = Wall::new(tip - probe.direction_to_base(first_point), normal, up)?;
                wall_faces_base(model, &wall, false)?;
                Ok((q, wall, PenStart::FirstStroke))
            }
            Some(point) => {
                let wall = Wall::new(Vec3::from(point), normal, up)?;
                wall_faces_base(model, &wall, true)?;
                let pen_start = pen_start_on_wall(&wall, &tip, first_point, notes)?;
                Ok((q, wall, pen_start))
            }
        }
    }
}

/// The robot's base must stand in front of the wall: on the side its normal points to (the
/// pen's side), farther from the plane than the first link's radius unless the plane is the
/// surface it stands on (normal within 5 degrees of the first joint's axis), like a table the
/// arm is mounted on. `point_given`: the wall's point is the file's `wall.point` (else it
/// went through the start pen tip).
fn wall_faces_base(model: &Model, wall: &Wall, point_given: bool) -> Result<()> {
    let base = wall.distance(&Vec3::zeros());
    let radius = crate::task::wall::clearance::link_radius(model, 0);
    let through = if point_given {
        "wall.point"
    } else {
        "wall.point (here the wall through the start pen tip)"
    };
    let n = wall.normal;
    // A micrometre of slack: a wall through a computed pen tip carries rounding.
    if base < -1e-6 {
        return Err(invalid(
            "wall.normal",
            format!(
                "the wall faces away from the robot: its normal ({:.4}, {:.4}, {:.4}) points away from the \
                 base, which is {:.1} mm behind the wall; the normal points out of the wall towards the pen \
                 and the robot: flip its sign",
                n.x,
                n.y,
                n.z,
                -base * 1e3
            ),
        ));
    }
    // The surface the robot stands on (normal along its first joint's axis, the base on the
    // plane) is a real work surface, not a wall through the base.
    let first_axis = model.joints()[0].parent_from_joint.rotation * Vec3::z();
    let mounting_surface = n.dot(&first_axis) > (5f64).to_radians().cos();
    if base <= radius && !mounting_surface {
        return Err(invalid(
            through,
            format!(
                "the wall passes through the robot's base: the base origin is {:.1} mm from the wall, \
                 within the first link's radius of {:.1} mm: move the wall away from the base",
                base * 1e3,
                radius * 1e3
            ),
        ));
    }
    Ok(())
}

/// Start joints solved by IK: the pen tip at the first point, along `-normal`.
fn start_on_wall(
    model: &Model,
    start: &StartFile,
    wall: &Wall,
    first_point: Point2,
    notes: &mut Vec<String>,
) -> Result<Vec<f64>> {
    let guess = match (&start.guess, &start.guess_deg) {
        (Some(g), None) => {
            model.check_dimension("start.guess", g)?;
            joint_values("start.guess", g, 1.0)?;
            g.clone()
        }
        (None, Some(g)) => {
            let q = degrees_to_joints(model, "start.guess_deg", g)?;
            joint_values("start.guess_deg", g, 1.0f64.to_degrees())?;
            q
        }
        (None, None) => model.home(),
        _ => return Err(invalid("start", "give guess or guess_deg, not both")),
    };
    let target = IkTarget {
        position: wall.to_base(first_point),
        tool_axis: -wall.normal,
    };
    let q =
        ik::solve_position_and_axis(model, &target, &guess).map_err(|e| Error::at_key("start.on_wall", e))?;
    notes.push(format!(
        "start joints solved by inverse kinematics: [{}] deg",
        q.iter()
            .map(|v| format!("{:.3}", v.to_degrees()))
            .collect::<Vec<_>>()
            .join(", ")
    ));
    Ok(q)
}

/// Start joints given in the file (or the report's, for a 6-joint arm).
fn start_joints(model: &Model, start: &StartFile) -> Result<Vec<f64>> {
    let q = match (&start.joints, &start.joints_deg) {
        (Some(q), None) => {
            model.check_dimension("start.joints", q)?;
            q.clone()
        }
        (None, Some(q)) => degrees_to_joints(model, "start.joints_deg", q)?,
        _ => {
            if model.dof() != 6 {
                return Err(invalid("start", "give joints, joints_deg or on_wall = true"));
            }
            report_start().to_vec()
        }
    };
    match (&start.joints, &start.joints_deg) {
        (Some(given), None) => joint_values("start.joints", given, 1.0)?,
        (None, Some(given)) => joint_values("start.joints_deg", given, 1.0f64.to_degrees())?,
        _ => {}
    }
    let field = if start.joints_deg.is_some() {
        "start.joints_deg"
    } else {
        "start.joints"
    };
    inside_joint_limits(model, field, &q)?;
    Ok(q)
}

/// Joint values as given (`per_unit` values a rad or m: 1, or 57.3 for `_deg` keys) must be
/// finite and at most [`limits::MAX_JOINT_VALUE`] in magnitude.
fn joint_values(field: &str, given: &[f64], per_unit: f64) -> Result<()> {
    let high = limits::MAX_JOINT_VALUE * per_unit;
    for (k, &v) in given.iter().enumerate() {
        limits::check_range(v, -high, high, "")
            .map_err(|problem| invalid(field, format!("joint {}: {problem}", k + 1)))?;
    }
    Ok(())
}

/// A start pose outside the joint limits is an error: the run would start by breaking them.
fn inside_joint_limits(model: &Model, field: &str, q: &[f64]) -> Result<()> {
    for (k, (joint, &v)) in model.joints().iter().zip(q).enumerate() {
        let Some([lower, upper]) = joint.limits else {
            continue;
        };
        if v >= lower && v <= upper {
            continue;
        }
        let problem = if joint.kind == JointKind::Revolute {
            format!(
                "joint {} is at {:.3} deg, outside its limits [{:.3}, {:.3}] deg",
                k + 1,
                v.to_degrees(),
                lower.to_degrees(),
                upper.to_degrees()
            )
        } else {
            format!(
                "joint {} is at {:.6} m, outside its limits [{:.6}, {:.6}] m",
                k + 1,
                v,
                lower,
                upper
            )
        };
        return Err(invalid(field, problem));
    }
    Ok(())
}

/// With given start joints and wall: the tip must be on the wall; if it is not on the first
/// stroke's start, a pen-up move takes it there.
fn pen_start_on_wall(
    wall: &Wall,
    tip: &Vec3,
    first_point: Point2,
    notes: &mut Vec<String>,
) -> Result<PenStart> {
    let first = wall.to_base(first_point);
    let off_wall = wall.distance(tip);
    if off_wall.abs() > 1e-6 {
        return Err(invalid(
            "start",
            format!(
                "the pen tip starts at ({:.4}, {:.4}, {:.4}) m, {:.1} mm off the wall (the drawing starts at \
                 ({:.4}, {:.4}, {:.4}) m): move wall.point or drawing.origin, or set start.on_wall = true",
                tip.x,
                tip.y,
                tip.z,
                off_wall * 1e3,
                first.x,
                first.y,
                first.z
            ),
        ));
    }
    if (first - tip).norm() <= CONNECT_TOLERANCE {
        return Ok(PenStart::FirstStroke);
    }
    let at = wall.to_wall(tip);
    notes.push(format!(
        "the pen starts on the wall at ({:.4}, {:.4}) m, away from the drawing: a pen-up move takes it to the first stroke",
        at[0], at[1]
    ));
    Ok(PenStart::At(at))
}

fn contact(file: &ContactFile) -> Result<Contact> {
    Ok(Contact {
        force: in_range(
            "contact.force",
            file.force.unwrap_or(5.0),
            0.0,
            limits::MAX_FORCE_N,
            " N",
        )?,
        friction: in_range(
            "contact.friction",
            file.friction.unwrap_or(0.0),
            0.0,
            limits::MAX_FRICTION,
            "",
        )?,
    })
}

/// The `[solver]` section: the damped solve, the integrator (its gains checked against the
/// smallest step of `schedule`) and the tracking tolerance.
fn solver(s: &SolverFile, schedule: &Schedule) -> Result<(DampedSolve, Integrator, f64)> {
    let defaults = DampedSolve::default();
    let cutoff = s.cutoff.unwrap_or(defaults.cutoff);
    if !(cutoff > 0.0 && cutoff < 1.0) {
        return Err(invalid(
            "solver.cutoff",
            format!(
                "must be a relative rank cutoff above 0 and below 1, got {}",
                limits::show(cutoff)
            ),
        ));
    }
    let solve = DampedSolve {
        cutoff,
        singular_threshold: in_range(
            "solver.singular_threshold",
            s.singular_threshold.unwrap_or(defaults.singular_threshold),
            0.0,
            limits::MAX_SINGULAR_VALUE,
            "",
        )?,
        damping: in_range(
            "solver.damping",
            s.damping.unwrap_or(defaults.damping),
            0.0,
            limits::MAX_SINGULAR_VALUE,
            "",
        )?,
    };
    let integrator = match s.method.as_deref().unwrap_or("closed-loop") {
        "euler" => Integrator::Euler,
        "rk4" => Integrator::Rk4,
        "closed-loop" => {
            let gain = |field: &str, value: Option<f64>| {
                in_range(field, value.unwrap_or(5.0), 0.0, limits::MAX_GAIN_PER_S, " 1/s")
            };
            let position_gain = gain("solver.position_gain", s.position_gain)?;
            let orientation_gain = gain("solver.orientation_gain", s.orientation_gain)?;
            let smallest_dt = schedule
                .segments
                .iter()
                .map(|seg| seg.dt())
                .fold(f64::INFINITY, f64::min);
            let gain = position_gain.max(orientation_gain);
            if gain * smallest_dt >= 1.0 {
                return Err(invalid(
                    "solver.position_gain",
                    format!(
                        "gain x step = {:.3} must stay below 1 for the discrete feedback to converge \
                         without overshoot (step {smallest_dt} s): lower the gains or sample faster",
                        gain * smallest_dt
                    ),
                ));
            }
            Integrator::ClosedLoop {
                position_gain,
                orientation_gain,
            }
        }
        other => {
            return Err(invalid(
                "solver.method",
                format!(
                    "expected \"euler\", \"closed-loop\" or \"rk4\", got \"{}\"",
                    limits::echo(other)
                ),
            ))
        }
    };
    if (s.position_gain.is_some() || s.orientation_gain.is_some())
        && !matches!(integrator, Integrator::ClosedLoop { .. })
    {
        return Err(invalid(
            "solver",
            "position_gain and orientation_gain apply to method = \"closed-loop\" only",
        ));
    }
    let tracking_tolerance = in_range(
        "solver.tracking_tolerance",
        s.tracking_tolerance.unwrap_or(1e-3),
        limits::MIN_TRACKING_TOLERANCE_M,
        limits::MAX_TRACKING_TOLERANCE_M,
        " m",
    )?;
    Ok((solve, integrator, tracking_tolerance))
}

/// The `[solver]` null-space keys: `None` when `null_space = false`; the gain checked
/// against the smallest step of `schedule` for arms of more than six joints.
fn null_space(s: &SolverFile, model: &Model, schedule: &Schedule) -> Result<Option<NullSpace>> {
    let defaults = NullSpace::default();
    let weight = |field: &str, value: Option<f64>, default: f64| {
        in_range(field, value.unwrap_or(default), 0.0, limits::MAX_WEIGHT, "")
    };
    let settings = NullSpace {
        gain: in_range(
            "solver.null_space_gain",
            s.null_space_gain.unwrap_or(defaults.gain),
            0.0,
            limits::MAX_GAIN_PER_S,
            " 1/s",
        )?,
        limit_weight: weight(
            "solver.null_space_limit_weight",
            s.null_space_limit_weight,
            defaults.limit_weight,
        )?,
        posture_weight: weight(
            "solver.null_space_posture_weight",
            s.null_space_posture_weight,
            defaults.posture_weight,
        )?,
    };
    if s.null_space == Some(false)
        && (s.null_space_gain.is_some()
            || s.null_space_limit_weight.is_some()
            || s.null_space_posture_weight.is_some())
    {
        return Err(invalid(
            "solver.null_space",
            "is false, so null_space_gain and the null_space weights would have no effect: remove them",
        ));
    }
    let null_space = s.null_space.unwrap_or(true).then_some(settings);
    if let Some(settings) = null_space.filter(|_| model.dof() > 6) {
        // The descent of H is a discrete gradient step: it overshoots once gain * dt times
        // H's largest curvature reaches 1.
        let curvature = settings.stiffness(model);
        let smallest_dt = schedule
            .segments
            .iter()
            .map(|seg| seg.dt())
            .fold(f64::INFINITY, f64::min);
        if settings.gain * curvature * smallest_dt >= 1.0 {
            return Err(invalid(
                "solver.null_space_gain",
                format!(
                    "gain x largest curvature x step = {:.3} must stay below 1 for the null-space descent \
                     to converge without overshoot (step {smallest_dt} s): lower the gain or sample faster",
                    settings.gain * curvature * smallest_dt
                ),
            ));
        }
    }
    Ok(null_space)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> Result<Scenario> {
        Scenario::from_str(text, "test.toml", FsPath::new("."), "test")
    }

    #[test]
    fn empty_file_is_the_report_setup_with_closed_loop() {
        let s = parse("").unwrap();
        let report = Scenario::report();
        assert_eq!(s.task.start, report.task.start);
        assert!((s.task.wall.point - report.task.wall.point).norm() < 1e-15);
        assert_eq!(s.task.schedule, report.task.schedule);
        assert!(matches!(s.task.integrator, Integrator::ClosedLoop { .. }));
    }

    #[test]
    fn unknown_keys_and_bad_values_name_the_field() {
        let err = parse("[contact]\nforce = 5\nfrcition = 0.2\n")
            .unwrap_err()
            .to_string();
        assert!(err.contains("test.toml") && err.contains("frcition"), "{err}");
        let err = parse("[contact]\nforce = -1.0\n").unwrap_err().to_string();
        assert!(err.contains("contact.force"), "{err}");
        let err = parse("[solver]\nmethod = \"newton\"\n").unwrap_err().to_string();
        assert!(err.contains("solver.method"), "{err}");
        let err = parse("[[drawing.shapes]]\nshape = \"circle\"\nradius = 0.0\n")
            .unwrap_err()
            .to_string();
        assert!(err.contains("drawing.shapes[0].radius"), "{err}");
        let err = parse("robot = \"no-such-arm\"\n").unwrap_err().to_string();
        assert!(err.contains("no-such-arm"), "{err}");
        let err = parse("[start]\njoints = [0.0, 1.0]\n").unwrap_err().to_string();
        assert!(
            err.contains("start.joints") && err.contains("expected 6"),
            "{err}"
        );
    }

    #[test]
    fn null_space_keys_are_read_and_checked() {
        let s = parse("").unwrap();
        assert_eq!(s.task.null_space, Some(NullSpace::default()));
        let s = parse("[solver]\nnull_space_gain = 2.0\nnull_space_posture_weight = 0.5\n").unwrap();
        let settings = s.task.null_space.unwrap();
        assert_eq!(
            (settings.gain, settings.limit_weight, settings.posture_weight),
            (2.0, 1.0, 0.5)
        );
        assert_eq!(
            parse("[solver]\nnull_space = false\n").unwrap().task.null_space,
            None
        );
        let err = parse("[solver]\nnull_space_gain = -1.0\n")
            .unwrap_err()
            .to_string();
        assert!(err.contains("solver.null_space_gain"), "{err}");
        let err = parse("[solver]\nnull_space = false\nnull_space_gain = 1.0\n")
            .unwrap_err()
            .to_string();
        assert!(
            err.contains("solver.null_space") && err.contains("no effect"),
            "{err}"
        );
    }

    #[test]
    fn on_wall_start_solves_ik_onto_the_first_point() {
        let text = "robot = \"ur5e\"\n[start]\non_wall = true\nguess_deg = [0, -90, 90, -90, -90, 0]\n\
                    [wall]\npoint = [-0.5, -0.1, 0.4]\n[[drawing.shapes]]\nshape = \"circle\"\nradius = 0.05\n";
        let s = parse(text).unwrap();
        let mut data = Data::new(&s.task.model);
        let tip = algorithm::forward_kinematics(&s.task.model, &mut data, &s.task.start).translation;
        let first = s.task.wall.to_base(s.task.path.segments[0].start());
        assert!((tip - first).norm() < 1e-8);
    }
}
