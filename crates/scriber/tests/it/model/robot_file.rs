//! Robot files round trip: writing a description and reading it back gives an equal
//! description and an equal model, for the test files, every built-in and shipped robot, and
//! awkward floats.

use super::dh_conventions::{standard_to_modified, ur3_generalized};
use crate::common::physics::G0;
use crate::common::robots::{description, read_text, rpr_description, ur3_description};
use scriber::catalog;
use scriber::model::dh::{Convention, DhRobot};
use scriber::model::robot_file;
use std::f64::consts::PI;
use std::path::PathBuf;

fn robots_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("robots")
}

fn check_round_trip(what: &str, robot: &DhRobot) {
    let text = robot_file::to_toml(robot);
    let back = robot_file::parse(&text, what).unwrap_or_else(|e| panic!("{what}: {e}\n{text}"));
    assert_eq!(&back, robot, "{what}: description after the round trip\n{text}");
    let model = robot.to_model().unwrap_or_else(|e| panic!("{what}: {e}"));
    let model_back = back.to_model().unwrap();
    assert_eq!(model_back, model, "{what}: model after the round trip");
    assert_eq!(model_back.description(), Some(robot));
}

#[test]
fn robot_files_round_trip_to_equal_descriptions_and_models() {
    for file in ["ur3.toml", "puma_mdh.toml"] {
        check_round_trip(file, &description(file));
    }
    let names: Vec<&str> = catalog::names().collect();
    assert!(!names.is_empty());
    for name in names {
        let model = catalog::load(name).unwrap();
        let robot = model
            .description()
            .expect("a built-in model keeps its DH description")
            .clone();
        check_round_trip(name, &robot);
        let back =
            robot_file::model_from_str(&robot_file::to_toml(&robot), &format!("built-in {name}")).unwrap();
        assert_eq!(back, model, "{name}: catalog model after the round trip");
    }
    // Every shipped robot file, built in or not.
    let mut files: Vec<PathBuf> = std::fs::read_dir(robots_dir())
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    files.sort();
    assert!(!files.is_empty());
    for path in files {
        let what = path.display().to_string();
        check_round_trip(&what, &robot_file::parse(&read_text(&path), &what).unwrap());
    }
    // Models built in code: prismatic joints, tools, and floats without short decimals.
    check_round_trip("rpr standard", &rpr_description(Convention::Standard));
    check_round_trip("rpr modified", &rpr_description(Convention::Modified));
    check_round_trip("generalized ur3", &ur3_generalized());
    check_round_trip("ur3 modified", &standard_to_modified(&ur3_description()));
    let mut awkward = rpr_description(Convention::Modified);
    awkward.gravity = [0.1 + 0.2, -1.0 / 3.0, -G0 * PI];
    awkward.joints[0].a = 1e-300;
    awkward.joints[0].d = 5e-324;
    awkward.joints[1].theta = -0.0;
    awkward.joints[2].mass = 1.0 / 7.0;
    // Extreme but inside scriber::limits (joint values within 1000, torques up to 1e7).
    awkward.joints[2].limits = Some([-(1000.0 - 1e-12), 2.0_f64.sqrt()]);
    awkward.joints[2].max_velocity = Some(f64::MIN_POSITIVE);
    awkward.joints[2].max_torque = Some(1e7 * (1.0 - f64::EPSILON));
    awkward.joints[1].max_acceleration = Some(1.0 / 3.0);
    check_round_trip("awkward floats", &awkward);
    // The acceleration limit is written, and reaches the model's joint.
    let text = robot_file::to_toml(&awkward);
    assert!(text.contains("max_acceleration = 0.3333333333333333"), "{text}");
    let model = robot_file::model_from_str(&text, "awkward").unwrap();
    assert_eq!(model.joints()[1].max_acceleration, Some(1.0 / 3.0));
    assert_eq!(model.joints()[0].max_acceleration, None);
}

/// An acceleration limit must be a finite number > 0 and at most 10^5 rad/s^2; the error
/// names the joint and the key.
#[test]
fn acceleration_limits_are_checked() {
    for (value, says) in [
        ("-1.0", "finite number > 0"),
        ("0.0", "finite number > 0"),
        ("2e5", "at most 100000"),
    ] {
        let mut robot = rpr_description(Convention::Standard);
        robot.joints[1].max_acceleration = Some(1.0);
        let text = robot_file::to_toml(&robot)
            .replace("max_acceleration = 1.0", &format!("max_acceleration = {value}"));
        let e = robot_file::model_from_str(&text, "arm.toml")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("max_acceleration") && e.contains("joint 2") && e.contains(says),
            "{value}: {e}"
        );
    }
}
