//! Errors keep their structure: the scenario key, its line and column, and the cause in a
//! file the key names, down to the I/O error; the expected places are found in the test's
//! own text, independently of the locator.

use scriber::error::{Location, ReadFailure};
use scriber::task::scenario::Scenario;
use scriber::Error;
use std::error::Error as _;
use std::path::Path;

fn parse(text: &str) -> Result<Scenario, Error> {
    Scenario::from_str(text, "test.toml", Path::new("."), "test")
}

/// 1-based line and column of byte `offset`, counted here by hand.
fn line_column(text: &str, offset: usize) -> (usize, usize) {
    let before = &text[..offset];
    let line = before.lines().count().max(1) + usize::from(before.ends_with('\n'));
    let column = before.len() - before.rfind('\n').map_or(0, |i| i + 1) + 1;
    (line, column)
}

fn scenario_error(error: Error) -> scriber::error::ScenarioError {
    match error {
        Error::Scenario(error) => *error,
        other => panic!("expected a scenario error, got {other:?}"),
    }
}

const TWO_JOINT_ROBOT: &str = "name = \"rp\"\nconvention = \"standard\"\n\
    [[joints]]\nkind = \"revolute\"\na = 0.3\nalpha = 0.0\nd = 0.1\ntheta = 0.0\nmass = 1.0\n\
    com = [0.0, 0.0, 0.0]\ninertia = [0.001, 0.001, 0.001, 0.0, 0.0, 0.0]\n\
    [[joints]]\nkind = \"revolute\"\na = 0.2\nalpha = 0.0\nd = 0.0\ntheta = 0.0\nmass = -0.5\n\
    com = [0.0, 0.0, 0.0]\ninertia = [0.001, 0.001, 0.001, 0.0, 0.0, 0.0]\n";

#[test]
fn a_bad_robot_file_is_reached_from_the_scenario_key_through_source() {
    let dir = tempdir();
    std::fs::write(dir.join("bad.toml"), TWO_JOINT_ROBOT).unwrap();
    let scenario = dir.join("scenario.toml");
    std::fs::write(&scenario, "robot = \"bad.toml\"\n[start]\njoints = [0.0, 0.0]\n").unwrap();
    let error = Scenario::load(&scenario).unwrap_err();
    let message = error.to_string();
    let bad = dir.join("bad.toml").display().to_string();
    let (line, column) = line_column(TWO_JOINT_ROBOT, TWO_JOINT_ROBOT.find("-0.5").unwrap());
    assert_eq!(
        message,
        format!(
            "{}:1:9: robot = \"bad.toml\": {bad}:{line}:{column}: joint 2: `mass` must be a finite number >= 0 kg, got -0.5",
            scenario.display()
        )
    );

    // scenario -> robot file -> joint field, as values.
    let Error::Scenario(top) = &error else {
        panic!("{error:?}")
    };
    assert_eq!(
        (top.key.as_str(), top.location),
        ("robot", Some(Location { line: 1, column: 9 }))
    );
    let robot_file = error
        .source()
        .and_then(|e| e.downcast_ref::<Error>())
        .expect("a robot file cause");
    let Error::RobotFile(file) = robot_file else {
        panic!("{robot_file:?}")
    };
    assert_eq!(file.source_name, bad);
    assert_eq!(file.key.as_deref(), Some("joints[1].mass"));
    assert_eq!(file.location, Some(Location { line, column }));
    let joint = robot_file
        .source()
        .and_then(|e| e.downcast_ref::<Error>())
        .expect("a joint cause");
    assert!(
        matches!(
            joint,
            Error::InvalidJoint {
                joint: 2,
                field: "mass",
                ..
            }
        ),
        "{joint:?}"
    );
    assert!(joint.source().is_none());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn an_unreadable_file_keeps_the_io_error_as_its_source() {
    let error = Scenario::load(Path::new("/no/such/scenario.toml")).unwrap_err();
    assert_eq!(
        error.to_string(),
        "/no/such/scenario.toml: cannot read the scenario: No such file or directory (os error 2)"
    );
    let Error::Read(read) = &error else {
        panic!("{error:?}")
    };
    assert_eq!(read.what, "scenario");
    assert!(matches!(read.failure, ReadFailure::Io(_)));
    let io = std::iter::successors(error.source(), |e| (*e).source())
        .find_map(|e| e.downcast_ref::<std::io::Error>())
        .expect("the I/O error in the chain");
    assert_eq!(io.kind(), std::io::ErrorKind::NotFound);

    let error = Scenario::load(Path::new("/")).unwrap_err();
    assert!(
        error
            .to_string()
            .ends_with("cannot read the scenario: it is a directory, not a regular file"),
        "{error}"
    );
}

#[test]
fn semantic_errors_give_the_key_path_line_and_column_of_the_value() {
    // The third [[drawing.shapes]] table: index 2, in the file's order.
    let text = "[[drawing.shapes]]\nshape = \"line\"\nfrom = [0.0, 0.0]\nto = [0.05, 0.0]\n\
                [[drawing.shapes]]\nshape = \"line\"\nfrom = [0.05, 0.0]\nto = [0.05, 0.05]\n\
                [[drawing.shapes]]\nshape = \"circle\"\nradius   =   -0.02\n";
    let error = scenario_error(parse(text).unwrap_err());
    let (line, column) = line_column(text, text.find("-0.02").unwrap());
    assert_eq!(error.key, "drawing.shapes[2].radius");
    assert_eq!(error.location, Some(Location { line, column }));
    assert!(
        error
            .to_string()
            .starts_with(&format!("test.toml:{line}:{column}: drawing.shapes[2].radius: ")),
        "{error}"
    );

    // Inline tables count the same way.
    let text = "[drawing]\nshapes = [\n  { shape = \"circle\", radius = 0.02 },\n  { shape = \"circle\", radius = 0.0 },\n]\n";
    let error = scenario_error(parse(text).unwrap_err());
    let (line, column) = line_column(text, text.rfind("0.0 }").unwrap());
    assert_eq!(
        (error.key.as_str(), error.location),
        ("drawing.shapes[1].radius", Some(Location { line, column }))
    );

    // A plain key of a table.
    let text = "[timing]\nsegment_duration = 1.0\n\n[contact]\nforce = -3.0\n";
    let error = scenario_error(parse(text).unwrap_err());
    let (line, column) = line_column(text, text.find("-3.0").unwrap());
    assert_eq!(
        error.to_string().split(": ").next().unwrap(),
        format!("test.toml:{line}:{column}")
    );
    assert_eq!(error.key, "contact.force");
}

#[test]
fn a_key_the_file_does_not_set_points_at_its_table() {
    let text = "name = \"x\"\n\n[timing]\nacceleration = 0.5\n";
    let error = scenario_error(parse(text).unwrap_err());
    assert_eq!(error.key, "timing.speed");
    assert!(!error.key_in_file);
    let (line, column) = line_column(text, text.find("[timing]").unwrap());
    assert_eq!(error.location, Some(Location { line, column }));
    assert_eq!(
        error.to_string(),
        format!("test.toml:{line}:{column}: timing.speed (not set): is needed with acceleration and rate")
    );
}

#[test]
fn unknown_keys_name_their_dotted_table_path() {
    let text = "[[drawing.shapes]]\nshape = \"circle\"\nradius = 0.02\n\
                [[drawing.shapes]]\nshape = \"circle\"\nradius = 0.02\nradus = 0.01\n";
    let error = parse(text).unwrap_err();
    let Error::Toml(toml) = &error else {
        panic!("{error:?}")
    };
    let (line, column) = line_column(text, text.find("radus").unwrap());
    assert_eq!(toml.key.as_deref(), Some("drawing.shapes[1].radus"));
    assert_eq!(toml.location, Some(Location { line, column }));
    assert!(toml.message.contains("unknown field `radus`"), "{error}");

    let error = parse("[solver]\nmethod = \"euler\"\ngain = 2.0\n").unwrap_err();
    assert!(
        error
            .to_string()
            .starts_with("test.toml:3:1: solver.gain: unknown field `gain`"),
        "{error}"
    );
}

#[test]
fn syntax_error_snippets_keep_their_lines_with_the_caret_under_the_culprit() {
    let text = "name = \"ok\"\n[contact]\nforce = 5.0 x\n";
    let message = parse(text).unwrap_err().to_string();
    let lines: Vec<&str> = message.lines().collect();
    assert!(lines.len() >= 4, "{message}");
    assert!(lines[0].starts_with("test.toml:3:13: "), "{message}");
    let source_line = lines
        .iter()
        .find(|l| l.starts_with("3 | "))
        .expect("the source line");
    let caret_line = lines
        .iter()
        .find(|l| l.trim_start().starts_with("| ^") || l.contains('^'))
        .unwrap();
    let caret = caret_line.find('^').unwrap();
    assert_eq!(&source_line[caret..caret + 1], "x", "{message}");

    // Robot files too.
    let message = scriber::model::robot_file::parse("name = \"x\"\njoints = [\n", "arm.toml")
        .unwrap_err()
        .to_string();
    assert!(message.starts_with("arm.toml:"), "{message}");
    assert!(message.lines().count() >= 4, "{message}");
}

fn tempdir() -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!(
        "scriber-errors-{}-{:?}",
        std::process::id(),
        std::thread::current().id()
    ));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn a_failed_start_solve_keeps_the_solver_error_as_its_source() {
    // Within reach, but the pen would have to point up at a point above the shoulder.
    let text = "robot = \"ur5e\"\n[start]\non_wall = true\n\
                [wall]\npoint = [0.0, 0.0, 0.9]\nnormal = [0.0, 0.0, -1.0]\nup = [1.0, 0.0, 0.0]\n\
                [[drawing.shapes]]\nshape = \"circle\"\nradius = 0.01\n";
    let error = scenario_error(parse(text).unwrap_err());
    let (line, column) = line_column(text, text.find("true").unwrap());
    assert_eq!(
        (error.key.as_str(), error.location),
        ("start.on_wall", Some(Location { line, column }))
    );
    let cause = error.source.as_deref().expect("the solver's error");
    let Error::Ik(ik) = cause else {
        panic!("the solver's structured error: {cause:?}")
    };
    // What was asked for, as fields: the circle's first point, 1 cm from the wall point
    // in the wall's plane, and the pen along -normal (pointing up).
    let offset = [ik.position[0], ik.position[1], ik.position[2] - 0.9];
    let distance = offset.iter().map(|x| x * x).sum::<f64>().sqrt();
    assert!(
        (distance - 0.01).abs() < 1e-12 && offset[2].abs() < 1e-12,
        "{ik:?}"
    );
    assert_eq!(ik.tool_axis, [0.0, 0.0, 1.0]);
    assert!(ik.starts >= 1 && ik.closest_index <= ik.starts, "{ik:?}");
    assert!(error.to_string().ends_with(&cause.to_string()), "{error}");
}

/// serde reports errors inside a drawing's shapes at the whole array: the shape at fault,
/// and the key within it, are found again.
#[test]
fn errors_inside_a_shape_name_that_shape_and_key() {
    let circle = "[[drawing.shapes]]\nshape = \"circle\"\nradius = 0.05\ncenter = [0.0, 0.0]\n";
    let toml_error = |text: &str| match parse(text).unwrap_err() {
        Error::Toml(error) => *error,
        other => panic!("expected a TOML error, got {other:?}"),
    };
    let place = |text: &str, needle: &str| {
        let (line, column) = line_column(text, text.rfind(needle).unwrap());
        Some(Location { line, column })
    };

    // A value of the wrong type in the second shape.
    let text = format!("{circle}[[drawing.shapes]]\nshape = \"circle\"\nradius = \"big\"\n");
    let error = toml_error(&text);
    assert_eq!(error.key.as_deref(), Some("drawing.shapes[1].radius"));
    assert_eq!(error.location, place(&text, "\"big\""));

    // `center` is a key of circles, not of lines: the third shape's is the culprit.
    let text = format!("{circle}{circle}[[drawing.shapes]]\nshape = \"line\"\nfrom = [0.0, 0.0]\nto = [0.1, 0.0]\ncenter = [0.1, 0.1]\n");
    let error = toml_error(&text);
    assert_eq!(error.key.as_deref(), Some("drawing.shapes[2].center"));
    assert_eq!(error.location, place(&text, "center"));

    // A missing key: the shape's table.
    let text = format!("{circle}[[drawing.shapes]]\nshape = \"circle\"\n");
    let error = toml_error(&text);
    assert_eq!(error.key.as_deref(), Some("drawing.shapes[1]"));
    assert_eq!(error.location, place(&text, "[[drawing.shapes]]"));
    assert!(
        error.message.contains("missing field `radius`"),
        "{}",
        error.message
    );

    // Two values the message could quote: the shape, not a guess between them.
    let text = format!("{circle}[[drawing.shapes]]\nshape = \"polygon\"\nsides = \"6\"\nradius = 0.05\ncenter = [0.0, 0.0]\nstart_deg = \"6\"\n");
    let error = toml_error(&text);
    assert_eq!(error.key.as_deref(), Some("drawing.shapes[1]"), "{error}");
    assert!(error.message.starts_with("invalid type: string \"6\""), "{error}");
}
