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
//! # tilt_deg = 0.0                   # placement about `point` (needs it): lean the top
//! # yaw_deg = 0.0                    # back by tilt_deg, turn about base z by yaw_deg,
//! # distance = 0.0                   # then move along the normal (+: towards the arm), m
//!
//! [drawing]
//! origin = [0.0, 0.0]                # m, wall coordinates of the drawing's origin
//! scale = 1.0
//! clearance = 0.01                   # m, pen-up height between strokes
//! order = "shortest"                 # or "file": keep the file's stroke order
//! [[drawing.shapes]]
//! shape = "arch"                     # line, polyline, arc, circle, rectangle, polygon, arch,
//! center = [0.0, -0.05]              # svg, text, fill (see drawing::Shape for every key)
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
//! # corners = "blend"                # speed timing only: through corners of small turn
//! # corner_tolerance = 0.0001        # m the blend arc may pass from a vertex
//! # corner_max_turn_deg = 45.0       # sharper corners stop (default "stop": every one)
//! # fastest = true                   # the fastest timing within the joint speed,
//! # safety = 1.0                     # acceleration and rated-torque limits times safety,
//! # max_pen_speed = 0.5              # along the joint path of the timing above (see
//! # max_pen_acceleration = 2.0       # task::fastest); optional pen caps, m/s and m/s^2
//!
//! [limits]                           # optional: limits over the robot file's
//! # max_acceleration = [15, 7.5, 10, 12.5, 15, 20, 20]   # rad/s^2, one a joint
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
//!
//! Where things are: [`file`](self) structs in `file.rs` (the format as written), one reader
//! a section (`robot.rs`, `start.rs` for `[start]` and `[wall]`, `drawing.rs`, `timing.rs`,
//! `solver.rs` for `[contact]` and `[solver]`), the shared checks in `check.rs`; this file
//! puts them together and places errors in the file.

use crate::algorithm;
use crate::catalog;
use crate::error::{Error, Result, ScenarioError};
use crate::math::Vec3;
use crate::model::Data;
use crate::task::drawing::{Path, Shape};
use crate::task::fastest::{fastest, Fastest};
use crate::task::ik::DampedSolve;
use crate::task::redundancy::NullSpace;
use crate::task::report_replica::{report_arch, report_start};
use crate::task::simulate::{Contact, Dynamics, Integrator, Task};
use crate::task::timing::Timing;
use crate::task::wall::reach::WallPlacement;
use crate::task::Wall;
use serde::Deserialize;
use std::path::Path as FsPath;

mod check;
mod drawing;
mod file;
mod overrides;
mod robot;
mod solver;
mod start;
mod timing;

use file::ScenarioFile;
pub use overrides::Override;

/// A loaded scenario: the task and a name for it.
#[derive(Debug, Clone)]
pub struct Scenario {
    /// A name for reports.
    pub name: String,
    /// The task, ready for [`simulate`](super::simulate::simulate).
    pub task: Task,
    /// Notes about how the scenario was set up (e.g. the solved start joints).
    pub notes: Vec<String>,
    /// With `timing.fastest = true`: how the task's timing was found (the task's schedule
    /// is [`Fastest::schedule`]).
    pub fastest: Option<Fastest>,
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
            fastest: None,
        }
    }

    /// Reads a scenario file. Robot files named in it are looked up relative to its folder.
    ///
    /// # Errors
    /// [`Error::Read`] when the file cannot be read, and the errors of [`Scenario::from_str`].
    pub fn load(path: &FsPath) -> Result<Scenario> {
        Scenario::load_with(path, &[])
    }

    /// [`Scenario::load`] with `overrides` applied to the file's keys (`--set KEY=VALUE`; see
    /// [`Override`]).
    ///
    /// # Errors
    /// As [`Scenario::load`]; an error about an overridden key names its override.
    pub fn load_with(path: &FsPath, overrides: &[Override]) -> Result<Scenario> {
        let name = path.display().to_string();
        let text = crate::io::read_text_file(path, "scenario", crate::io::MAX_SCENARIO_BYTES)?;
        let base = path.parent().unwrap_or(FsPath::new("."));
        let default_name = path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default();
        Scenario::from_str_with(&text, &name, base, &default_name, overrides)
    }

    /// The scenario file's `text` with `overrides` written into it (everything else as
    /// written): a file that runs as `text` with the overrides does.
    ///
    /// # Errors
    /// [`Error::InvalidScenario`] when the text is not TOML or an override's key does not fit
    /// it (an index past an array's end).
    pub fn overridden_text(text: &str, overrides: &[Override]) -> Result<String> {
        overrides::apply(text, overrides)
    }

    /// [`Scenario::from_str`] with `overrides` applied to the text's keys.
    ///
    /// # Errors
    /// As [`Scenario::from_str`]; an error about an overridden key names its override, as
    /// does an override whose key does not fit the file (an index past an array's end).
    pub fn from_str_with(
        text: &str,
        source_name: &str,
        base: &FsPath,
        default_name: &str,
        overrides: &[Override],
    ) -> Result<Scenario> {
        if overrides.is_empty() {
            return Scenario::from_str(text, source_name, base, default_name);
        }
        let edited = match overrides::apply(text, overrides) {
            Ok(edited) => edited,
            // Not TOML: the file's own syntax error says where.
            Err(e) if text.parse::<toml_edit::DocumentMut>().is_err() => {
                return Scenario::from_str(text, source_name, base, default_name).and(Err(e))
            }
            Err(e) => return Err(placed_in_file(e, text, source_name)),
        };
        Scenario::from_str(&edited, source_name, base, default_name)
            .map_err(|e| overrides::placed(e, text, overrides))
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

/// The scenario, section by section: robot, dynamics, the drawing's strokes, start pose and
/// wall (which fix where the pen starts), the path with its pen-up moves, timing, contact,
/// solver.
fn build(file: ScenarioFile, base: &FsPath, default_name: &str) -> Result<Scenario> {
    let model = robot::robot(&file, base)?;
    let mut notes: Vec<String> = model.notes().to_vec();
    notes.extend(robot::pen_tilt_note(&model));
    let dynamics = dynamics(file.dynamics.as_deref())?;
    let strokes = drawing::drawing_strokes(&file.drawing, base)?;
    let (start, wall, pen_start) =
        start::start_and_wall(&model, &file.start, &file.wall, &strokes, &mut notes)?;
    let path = drawing::drawing_path(&file.drawing, strokes, pen_start)?;
    let path = timing::traced_path(&file.timing, path)?;
    let placement = if file.wall.point.is_some() {
        WallPlacement::Given
    } else {
        WallPlacement::ThroughStart
    };
    crate::task::wall::reach::check_reach(&model, &wall, &path, placement)?;
    let schedule = timing::timing(&file.timing, &path)?;
    let contact = solver::contact(&file.contact)?;
    let (solve, integrator, tracking_tolerance) = solver::solver(&file.solver, &schedule)?;
    let null_space = solver::null_space(&file.solver, &model, &schedule)?;
    let fastest_settings = timing::fastest(&file.timing)?;
    let mut scenario = Scenario {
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
        fastest: None,
    };
    if let Some(settings) = fastest_settings {
        // A fast motion's torques are mostly inertia: the fastest timing is found and
        // checked with full dynamics whatever the file says.
        if scenario.task.dynamics == Dynamics::QuasiStatic {
            scenario.task.dynamics = Dynamics::Full;
            scenario.notes.push(
                "timing.fastest: torques with full dynamics (the file's quasi-static model leaves out the \
                 inertia that limits a fast motion)"
                    .into(),
            );
        }
        let found = fastest(&scenario.task, &settings)?;
        scenario.task.schedule = found.schedule.clone();
        scenario.fastest = Some(found);
    }
    Ok(scenario)
}

fn dynamics(name: Option<&str>) -> Result<Dynamics> {
    let choices = Dynamics::ALL.map(|d| (d, d.name()));
    check::choice("dynamics", name, Dynamics::QuasiStatic, &choices)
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

    /// A tool turned by a quarter turn about y sticks the pen out sideways: the scenario
    /// says so, with the angle and the axis, and says nothing of a pen along the flange or
    /// one tilted by less than the threshold.
    #[test]
    fn a_sideways_pen_is_noted() {
        let tool = |rpy: &str| format!("robot = \"ur5e\"\n[tool]\nxyz = [0.0, 0.0, 0.12]\nrpy = {rpy}\n");
        let tilted = |text: &str| {
            let s = parse(text).unwrap();
            s.notes
                .iter()
                .filter(|n| n.contains("deg away from the last joint's axis"))
                .cloned()
                .collect::<Vec<_>>()
        };
        let sideways = tilted(&tool("[3.141592653589793, 1.5707963267948966, 0.0]"));
        assert_eq!(sideways.len(), 1, "{sideways:?}");
        assert!(
            sideways[0].contains("points 90.0 deg") && sideways[0].contains("[tool] rpy"),
            "{sideways:?}"
        );
        assert!(tilted(&tool("[0.0, 0.0, 0.0]")).is_empty());
        assert!(
            tilted(&tool("[0.0, 0.5, 0.0]")).is_empty(),
            "28.6 deg is below the threshold"
        );
        assert_eq!(tilted(&tool("[0.0, 0.55, 0.0]")).len(), 1, "31.5 deg is above it");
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
