//! Model validation: impossible DH tables and robot files are refused, naming the file, the
//! joint and the field.

use crate::common::robots::{data_dir, puma_description, read_text, ur3_description};
use scriber::model::dh::DhRobot;
use scriber::model::robot_file;
use scriber::Error;

fn expect_error(robot: &DhRobot, what: &str, needles: &[&str]) -> Error {
    let err = match robot.to_model() {
        Ok(_) => panic!("{what}: the model was accepted"),
        Err(e) => e,
    };
    let message = err.to_string();
    for needle in needles {
        assert!(
            message.contains(needle),
            "{what}: message {message:?} should contain {needle:?}"
        );
    }
    err
}

#[test]
fn invalid_models_are_rejected_naming_joint_and_field() {
    let base = ur3_description();
    let with = |change: &dyn Fn(&mut DhRobot)| {
        let mut robot = base.clone();
        change(&mut robot);
        robot
    };

    let err = expect_error(
        &with(&|r| r.joints[2].mass = -1.0),
        "negative mass",
        &["joint 3", "mass"],
    );
    assert!(
        matches!(
            err,
            Error::InvalidJoint {
                joint: 3,
                field: "mass",
                ..
            }
        ),
        "{err:?}"
    );
    expect_error(
        &with(&|r| r.joints[2].mass = f64::NAN),
        "NaN mass",
        &["joint 3", "mass"],
    );
    let err = expect_error(
        &with(&|r| r.joints[2].inertia = [1e-3, 1e-3, 3e-3, 0.0, 0.0, 0.0]),
        "triangle inequality",
        &["joint 3", "inertia", "triangle"],
    );
    assert!(
        matches!(
            err,
            Error::InvalidJoint {
                joint: 3,
                field: "inertia",
                ..
            }
        ),
        "{err:?}"
    );
    expect_error(
        &with(&|r| r.joints[1].inertia = [-1e-3, 1e-3, 1e-3, 0.0, 0.0, 0.0]),
        "negative moment",
        &["joint 2", "inertia", "positive semi-definite"],
    );
    let err = expect_error(&with(&|r| r.joints[1].a = f64::NAN), "NaN a", &["joint 2", "`a`"]);
    assert!(
        matches!(
            err,
            Error::InvalidJoint {
                joint: 2,
                field: "a",
                ..
            }
        ),
        "{err:?}"
    );
    expect_error(
        &with(&|r| r.joints[4].d = f64::INFINITY),
        "infinite d",
        &["joint 5", "`d`"],
    );
    expect_error(
        &with(&|r| r.joints[0].alpha = f64::NEG_INFINITY),
        "infinite alpha",
        &["joint 1", "`alpha`"],
    );
    expect_error(
        &with(&|r| r.joints[5].theta = f64::NAN),
        "NaN theta",
        &["joint 6", "`theta`"],
    );
    expect_error(
        &with(&|r| r.joints[0].com = [0.0, f64::NAN, 0.0]),
        "NaN com",
        &["joint 1", "com"],
    );
    let err = expect_error(
        &with(&|r| r.joints[3].limits = Some([1.0, -1.0])),
        "lower > upper",
        &["joint 4", "limits"],
    );
    assert!(
        matches!(
            err,
            Error::InvalidJoint {
                joint: 4,
                field: "limits",
                ..
            }
        ),
        "{err:?}"
    );
    expect_error(
        &with(&|r| r.joints[1].max_velocity = Some(0.0)),
        "zero speed",
        &["joint 2", "max_velocity"],
    );
    expect_error(
        &with(&|r| r.joints[5].max_torque = Some(-1.0)),
        "negative torque",
        &["joint 6", "max_torque"],
    );
    let err = expect_error(&with(&|r| r.joints.clear()), "no joints", &["no joints"]);
    assert!(matches!(err, Error::NoJoints), "{err:?}");

    // The tool's own fields.
    let puma = puma_description();
    let mut robot = puma.clone();
    robot.tool.as_mut().unwrap().mass = -0.05;
    expect_error(&robot, "negative tool mass", &["tool", "mass"]);
    let mut robot = puma.clone();
    robot.tool.as_mut().unwrap().inertia = [1e-5, 1e-5, 3e-5, 0.0, 0.0, 0.0];
    expect_error(&robot, "tool inertia", &["tool", "inertia"]);

    // Valid limits with lower == upper and the unchanged files are accepted.
    assert!(with(&|r| r.joints[3].limits = Some([0.5, 0.5]))
        .to_model()
        .is_ok());
    assert!(base.to_model().is_ok() && puma.to_model().is_ok());
}

/// Robot file text with the first occurrence of `from` replaced, and the 1-based line of the
/// replacement.
fn edited_file(file: &str, from: &str, to: &str) -> (String, usize) {
    let text = read_text(&data_dir().join(file));
    let at = text
        .find(from)
        .unwrap_or_else(|| panic!("{file} has no {from:?}"));
    let line = text[..at].lines().count() + 1;
    (text.replacen(from, to, 1), line)
}

#[test]
fn invalid_robot_files_are_rejected_naming_file_joint_and_field() {
    // A value error inside a file: the file, the joint and the field.
    let (text, _) = edited_file("ur3.toml", "mass = 1.26", "mass = -1.26");
    let message = robot_file::model_from_str(&text, "arm.toml")
        .unwrap_err()
        .to_string();
    for needle in ["arm.toml", "joint 3", "mass"] {
        assert!(message.contains(needle), "{message:?} should contain {needle:?}");
    }
    let (text, _) = edited_file(
        "ur3.toml",
        "inertia = [0.001, 0.001, 0.001",
        "inertia = [0.001, 0.001, 0.003",
    );
    let message = robot_file::model_from_str(&text, "arm.toml")
        .unwrap_err()
        .to_string();
    for needle in ["arm.toml", "joint 1", "inertia"] {
        assert!(message.contains(needle), "{message:?} should contain {needle:?}");
    }
    // A misspelt key in joint 3: the file, the line and the key (serde reports the position
    // in the file, not the index of the [[joints]] table).
    let (text, line) = edited_file("ur3.toml", "mass = 1.26", "masss = 1.26");
    let message = robot_file::model_from_str(&text, "arm.toml")
        .unwrap_err()
        .to_string();
    for needle in [
        "arm.toml".to_string(),
        format!("line {line}"),
        "masss".to_string(),
    ] {
        assert!(message.contains(&needle), "{message:?} should contain {needle:?}");
    }
    let (text, line) = edited_file(
        "puma_mdh.toml",
        "rpy = [0.0, 0.0, 0.0]",
        "rpy = [0.0, 0.0, 0.0]\ncolour = 1",
    );
    let message = robot_file::parse(&text, "pen.toml").unwrap_err().to_string();
    for needle in [
        "pen.toml".to_string(),
        format!("line {}", line + 1),
        "colour".to_string(),
    ] {
        assert!(message.contains(&needle), "{message:?} should contain {needle:?}");
    }
    let message = robot_file::model_from_str("name = \"x\"\njoints = []\n", "empty.toml")
        .unwrap_err()
        .to_string();
    assert!(
        message.contains("empty.toml") && message.contains("no joints"),
        "{message:?}"
    );
}

#[test]

fn last_link_is_validated_on_its_own_when_a_tool_is_attached() {
    // puma_mdh.toml has a 0.05 kg tool. Joint 6 alone is impossible in both cases below, but
    // `DhRobot::to_model` validates `bodies[5]` after merging the tool into it.
    let mut robot = puma_description();
    robot.joints[5].mass = -0.01; // merged with the tool: 0.04 kg, accepted
    expect_error(
        &robot,
        "negative last-link mass under a tool",
        &["joint 6", "mass"],
    );
    let mut robot = puma_description();
    robot.joints[5].inertia = [0.0, 0.0, 1e-4, 0.0, 0.0, 0.0]; // 0 + 0 < 1e-4; the tool's parallel-axis terms hide it
    expect_error(
        &robot,
        "triangle-breaking last-link inertia under a tool",
        &["joint 6", "inertia"],
    );
}
