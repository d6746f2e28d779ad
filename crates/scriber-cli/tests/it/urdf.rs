//! URDF robots on the command line: `eval` matches Pinocchio, `robot show` lists joints,
//! axes, limits and notes, and input errors name the tip, the file and the key.

use crate::common::{
    assert_all_close, assert_input_error, assert_success, eval_json, examples_dir, key, list, matrix,
    numbers, path_arg, run, scriber, stdout_of, temp_dir,
};
use crate::eval::{assert_eval_contract, reference_samples};

/// `eval --json --robot X.urdf --tip TIP` at the first samples of the URDF Pinocchio
/// references (`crates/scriber/tests/data/urdf/NAME.ref.json`).
#[test]
fn eval_json_of_urdf_robots_matches_pinocchio() {
    for (name, file, tip) in [
        ("ur3", "ur3_robot.urdf", "tool0"),
        ("ur5", "ur5_robot.urdf", "tool0"),
        ("ur10", "ur10_robot.urdf", "tool0"),
        ("panda", "panda.urdf", "panda_hand_tcp"),
    ] {
        let samples = reference_samples(&format!("urdf/{name}"));
        let robot = path_arg(&examples_dir().join("urdf").join(file));
        for (s, sample) in samples.iter().take(2).enumerate() {
            let mut args = vec!["--robot".to_string(), robot.clone(), format!("--tip={tip}")];
            for k in ["q", "qd", "qdd", "wrench"] {
                args.push(format!("--{k}={}", list(&numbers(key(sample, k)))));
            }
            let out = eval_json(&args);
            let n = numbers(key(sample, "q")).len();
            assert_eval_contract(&out, n);
            for k in ["pose", "jacobian", "mass_matrix"] {
                for (r, (a, e)) in matrix(key(&out, k))
                    .iter()
                    .zip(&matrix(key(sample, k)))
                    .enumerate()
                {
                    assert_all_close(&format!("{name} sample {s}: {k}[{r}]"), a, e, 1e-9);
                }
            }
            for k in ["gravity", "tau"] {
                let (actual, expected) = (numbers(key(&out, k)), numbers(key(sample, k)));
                assert_all_close(&format!("{name} sample {s}: {k}"), &actual, &expected, 1e-9);
            }
        }
    }
}

#[test]
fn robot_show_of_a_urdf_lists_joints_axes_limits_and_notes() {
    let panda = path_arg(&examples_dir().join("urdf/panda.urdf"));
    let output = run(scriber().args(["robot", "show", &panda, "--tip", "panda_hand_tcp"]));
    assert_success(&output);
    let text = stdout_of(&output);
    for needle in [
        "joints: 7",
        "panda_joint7",
        "revolute",
        "[-2.8973, 2.8973] rad",
        "87.0 N m",
        "panda_finger_joint1",
        "locked at zero",
    ] {
        assert!(text.contains(needle), "`{needle}` missing from:\n{text}");
    }
    // Without a tip the longest chain of movable joints runs into a finger (8 joints).
    let output = run(scriber().args(["robot", "show", &panda]));
    assert_success(&output);
    assert!(stdout_of(&output).contains("joints: 8"), "{}", stdout_of(&output));
}

#[test]
fn urdf_input_errors_name_the_tip_file_and_key() {
    let ur5 = path_arg(&examples_dir().join("urdf/ur5_robot.urdf"));
    let output = run(scriber().args(["eval", "--robot", &ur5, "--tip", "nose", "--q", "0,0,0,0,0,0"]));
    assert_input_error(&output, &["ur5_robot.urdf", "tip `nose`", "not a link"]);
    let output = run(scriber().args(["eval", "--robot", "ur5e", "--tip", "tool0", "--q", "0,0,0,0,0,0"]));
    assert_input_error(&output, &["tip", "not a URDF"]);
    // A scenario: the URDF path is relative to the scenario file, the tool is checked.
    let dir = temp_dir();
    let urdf_dir = dir.path().join("urdf");
    std::fs::create_dir(&urdf_dir).unwrap();
    std::fs::copy(
        examples_dir().join("urdf/ur5_robot.urdf"),
        urdf_dir.join("ur5.urdf"),
    )
    .unwrap();
    let scenario = dir.path().join("bad-tool.toml");
    std::fs::write(
        &scenario,
        "robot = \"urdf/ur5.urdf\"\ntip = \"tool0\"\n[tool]\nxyz = [0.0, 0.0, 0.1]\nmass = -1.0\n",
    )
    .unwrap();
    let output = run(scriber()
        .arg("draw")
        .arg(&scenario)
        .args(["--no-plots", "--out"])
        .arg(dir.path().join("out")));
    assert_input_error(&output, &["bad-tool.toml", "tool", "mass"]);
}

/// `robot show` prints the TCP's placement with its rotation and where the pen points: along
/// the last joint's axis for the UR5's flange `tool0`, sideways for an end-effector frame
/// turned by `rpy = pi pi/2 0` on it (the Kinova's), with the angle; and it says which tip
/// it took when none is given.
#[test]
fn robot_show_prints_the_tcp_rotation_and_where_the_pen_points() {
    let dir = temp_dir();
    let urdf = std::fs::read_to_string(examples_dir().join("urdf/ur5_robot.urdf")).unwrap();
    let turned = urdf.replace(
        "</robot>",
        r#"<link name="end_effector"/>
  <joint name="tool0-end_effector" type="fixed">
    <parent link="tool0"/><child link="end_effector"/>
    <origin xyz="0 0 0" rpy="3.141592653589793 1.5707963267948966 0"/>
  </joint>
</robot>"#,
    );
    let path = dir.path().join("turned.urdf");
    std::fs::write(&path, turned).unwrap();
    let show = |tip: Option<&str>| {
        let mut command = scriber();
        command.args(["robot", "show", &path_arg(&path)]);
        if let Some(tip) = tip {
            command.args(["--tip", tip]);
        }
        let output = run(&mut command);
        assert_success(&output);
        stdout_of(&output)
    };
    let flange = show(Some("tool0"));
    assert!(
        flange.contains("TCP in the last joint's frame: xyz (0.00000, 0.00000, 0.08230) m, rpy (0.0000, "),
        "{flange}"
    );
    assert!(flange.contains("0.0 deg from the last joint's axis"), "{flange}");
    let sideways = show(Some("end_effector"));
    assert!(
        sideways.contains("rpy (3.1416, 1.5708, 0.0000) rad"),
        "{sideways}"
    );
    assert!(
        sideways.contains("90.0 deg from the last joint's axis"),
        "{sideways}"
    );
    // No tip: the child of the last movable joint of the longest chain, named with the reason.
    let default = show(None);
    assert!(
        default.contains("no tip given: the TCP is link `wrist_3_link`"),
        "{default}"
    );
}
