//! `scriber robots`, `robot show`, `robot export` (which loads back to the same numbers) and
//! `robot compare`.

use crate::common::{
    assert_input_error, assert_success, eval_json, examples_dir, numbers, path_arg, reference, run, scriber,
    single_json_object, stdout_of, temp_dir,
};
use serde_json::{Map, Value};

/// The built-in robot models, in the order `scriber robots` lists them.
const BUILT_IN: [&str; 8] = [
    "ur3-report",
    "ur3",
    "ur3e",
    "ur5",
    "ur5e",
    "ur10",
    "ur10e",
    "ur16e",
];

// ---------------------------------------------------------------------------------------------
// robots, robot show, robot export

#[test]
fn robots_lists_every_built_in_model() {
    let output = run(scriber().arg("robots"));
    assert_success(&output);
    let stdout = stdout_of(&output);
    let mut lines = stdout.lines();
    let header = lines.next().expect("a header line");
    assert!(header.starts_with("name"), "header: {header}");
    let names: Vec<&str> = lines.filter_map(|l| l.split_whitespace().next()).collect();
    assert_eq!(names, BUILT_IN);
}

#[test]
fn robot_show_prints_the_report_dh_table() {
    let output = run(scriber().args(["robot", "show", "ur3-report"]));
    assert_success(&output);
    let stdout = stdout_of(&output);
    assert!(stdout.contains("robot: ur3-report"), "{stdout}");
    assert!(stdout.contains("DH table"), "{stdout}");
    let half_pi = std::f64::consts::FRAC_PI_2;
    // theta, d, a, alpha of the report's table.
    let expected = [
        [half_pi, 0.1833, 0.0, half_pi],
        [half_pi, 0.0, 0.73731, 0.0],
        [0.0, 0.0, 0.3878, 0.0],
        [half_pi, -0.0955, 0.0, half_pi],
        [0.0, 0.1155, 0.0, half_pi],
        [0.0, 0.1218, 0.0, 0.0],
    ];
    let lines: Vec<&str> = stdout.lines().collect();
    let header = lines
        .iter()
        .position(|l| {
            l.split_whitespace().collect::<Vec<_>>() == ["joint", "kind", "theta", "d", "a", "alpha"]
        })
        .unwrap_or_else(|| panic!("no DH header line:\n{stdout}"));
    for (i, row) in expected.iter().enumerate() {
        let fields: Vec<&str> = lines[header + 1 + i].split_whitespace().collect();
        assert_eq!(fields.len(), 6, "DH row {}: {fields:?}", i + 1);
        assert_eq!(fields[0], (i + 1).to_string());
        assert_eq!(fields[1], "revolute");
        for (k, want) in row.iter().enumerate() {
            let got: f64 = fields[2 + k].parse().expect("a number");
            assert!(
                (got - want).abs() <= 5e-7,
                "DH row {}, column {}: {got} against {want}",
                i + 1,
                k + 1
            );
        }
    }
    assert!(stdout.contains("rated effort"), "{stdout}");
}

#[test]
fn robot_export_of_every_built_in_and_robot_file_loads_back_to_the_same_numbers() {
    let dir = temp_dir();
    let state = [
        "--q=0.3,-1.1,1.4,-0.7,0.9,-2.2",
        "--qd=0.5,-0.4,0.3,-0.2,0.1,-0.6",
        "--qdd=-1.5,1.4,-1.3,1.2,-1.1,1.0",
        "--wrench=3,-4,5,-0.3,0.2,-0.1",
    ];
    // Every built-in, and the reference files (one in modified DH, with a tool).
    let references = ["ur3.toml", "puma_mdh.toml"].map(|f| path_arg(&reference(f)));
    let sources: Vec<&str> = BUILT_IN
        .iter()
        .copied()
        .chain(references.iter().map(String::as_str))
        .collect();
    for (k, name) in sources.into_iter().enumerate() {
        let output = run(scriber().args(["robot", "export", name]));
        assert_success(&output);
        let exported = stdout_of(&output);
        toml::from_str::<toml::Value>(&exported)
            .unwrap_or_else(|e| panic!("{name}: export is not TOML: {e}"));
        let file = dir.path().join(format!("export-{k}.toml"));
        std::fs::write(&file, &exported).expect("the exported file");
        let file = path_arg(&file);

        let built_in = eval_json(["--robot", name].iter().chain(&state));
        let from_file = eval_json(["--robot", &file].iter().chain(&state));
        assert_eq!(
            built_in, from_file,
            "{name}: eval of the built-in against its export"
        );

        // Exporting the exported file gives the same file, and `show` prints the same.
        let again = run(scriber().args(["robot", "export", &file]));
        assert_success(&again);
        assert_eq!(stdout_of(&again), exported, "{name}: export of the export");
        let show_built_in = run(scriber().args(["robot", "show", name]));
        let show_file = run(scriber().args(["robot", "show", &file]));
        assert_success(&show_built_in);
        assert_eq!(stdout_of(&show_built_in), stdout_of(&show_file), "{name}: show");
    }
}

#[test]
fn robot_show_and_export_reject_an_unknown_robot() {
    for action in ["show", "export"] {
        let output = run(scriber().args(["robot", action, "ur7"]));
        assert_input_error(&output, &["unknown robot", "ur7"]);
    }
}

// ---------------------------------------------------------------------------------------------
// robot compare

/// `scriber robot compare ARGS --json`, which must succeed and print one JSON object.
fn compare_json(args: &[&str]) -> Map<String, Value> {
    let output = run(scriber().args(["robot", "compare"]).args(args).arg("--json"));
    assert_success(&output);
    single_json_object(&stdout_of(&output))
}

#[test]
fn robot_compare_of_a_model_with_itself_finds_no_difference() {
    let c = compare_json(&["ur3", "ur3"]);
    assert_eq!(c["joints"], 6);
    assert_eq!(c["samples"], 200, "the default number of samples");
    assert_eq!(c["raw"]["max_position_m"].as_f64(), Some(0.0));
    assert_eq!(c["raw"]["max_orientation_rad"].as_f64(), Some(0.0));
    let residual = &c["alignment"]["residual"];
    assert!(residual["max_position_m"].as_f64().unwrap() < 1e-12, "{residual}");
    assert!(
        residual["max_orientation_rad"].as_f64().unwrap() < 1e-12,
        "{residual}"
    );
    for key in ["base", "tool"] {
        assert!(c["alignment"][key]["angle_rad"].as_f64().unwrap() < 1e-12);
        assert!(numbers(&c["alignment"][key]["xyz"])
            .iter()
            .all(|x| x.abs() < 1e-12));
    }
    assert_eq!(c["hints"], Value::Array(Vec::new()));
    let inertials = &c["inertials"];
    assert_eq!(inertials["total_mass_a_kg"], inertials["total_mass_b_kg"]);
    assert_eq!(inertials["bodies"].as_array().unwrap().len(), 6);
    // The same seed gives the same samples.
    assert_eq!(compare_json(&["ur3", "ur3"]), c);
}

#[test]
fn robot_compare_finds_the_half_turn_between_ur_dh_and_urdf_base_frames() {
    // ROS's UR descriptions put base_link half a turn about z from the DH base frame (the
    // controller's `base`); tool0 is the DH flange frame.
    let urdf = path_arg(&examples_dir().join("urdf/ur3_robot.urdf"));
    let c = compare_json(&["ur3", &urdf, "--tip-b", "tool0", "--samples", "50"]);
    assert_eq!(c["samples"], 50);
    assert!(c["raw"]["max_position_m"].as_f64().unwrap() > 0.1);
    let base = &c["alignment"]["base"];
    assert!(
        (base["angle_rad"].as_f64().unwrap() - std::f64::consts::PI).abs() < 1e-9,
        "{base}"
    );
    let rpy = numbers(&base["rpy"]);
    assert!(rpy[0].abs() < 1e-9 && rpy[1].abs() < 1e-9, "about z: {rpy:?}");
    assert!(c["alignment"]["tool"]["angle_rad"].as_f64().unwrap() < 1e-9);
    assert!(c["alignment"]["residual"]["max_position_m"].as_f64().unwrap() < 1e-9);
    assert_eq!(c["hints"], Value::Array(Vec::new()));
}

#[test]
fn robot_compare_input_errors_name_what_is_wrong() {
    let panda = path_arg(&examples_dir().join("urdf/panda.urdf"));
    let output = run(scriber().args(["robot", "compare", "ur3", &panda, "--tip-b", "panda_hand_tcp"]));
    assert_input_error(&output, &["joints", "has 6", "has 7"]);
    let output = run(scriber().args(["robot", "compare", "ur3", "ur5", "--tip-a", "tool0"]));
    assert_input_error(&output, &["model A", "tip", "not a URDF"]);
    let output = run(scriber().args(["robot", "compare", "ur3", "ur5", "--samples", "1"]));
    assert_input_error(&output, &["--samples", "at least 2"]);
}

/// `robot show` of a URDF prints the chain from the root link to the tip as the file names
/// it: every joint on the way (fixed ones too; the chain is walked here from the file's
/// `<joint>` tags, child to parent, from `tool0` up), its type, the model joint a movable one
/// became, and the link it leads to, the tip marked.
#[test]
fn robot_show_prints_the_urdf_chain_from_the_root_to_the_tip() {
    let urdf_path = examples_dir().join("urdf/ur5_robot.urdf");
    let urdf = std::fs::read_to_string(&urdf_path).unwrap();
    let attribute = |tag: &str, name: &str| -> String {
        let start = tag.find(&format!("{name}=\"")).unwrap() + name.len() + 2;
        tag[start..].split('"').next().unwrap().to_string()
    };
    // child link -> (joint, type, parent link)
    let mut up = std::collections::HashMap::new();
    for block in urdf.split("<joint ").skip(1) {
        let head = block.split('>').next().unwrap();
        // A transmission's `<joint name=...>` has no type: not a joint of the tree.
        if !head.contains("type=\"") {
            continue;
        }
        let parent = attribute(&block[block.find("<parent").unwrap()..], "link");
        let child = attribute(&block[block.find("<child").unwrap()..], "link");
        up.insert(child, (attribute(head, "name"), attribute(head, "type"), parent));
    }
    let mut walked = Vec::new();
    let mut link = "tool0".to_string();
    while let Some((joint, kind, parent)) = up.get(&link) {
        walked.push((joint.clone(), kind.clone(), link.clone()));
        link = parent.clone();
    }
    let root = link;
    walked.reverse();
    let mut movable = 0;
    let mut expected: Vec<String> = walked
        .iter()
        .map(|(joint, kind, child)| {
            let number = if kind == "fixed" {
                String::new()
            } else {
                movable += 1;
                format!(", joint {movable}")
            };
            format!("  -> {joint} ({kind}{number}) -> {child}")
        })
        .collect();
    assert_eq!(movable, 6);
    let last = expected.len() - 1;
    expected[last].push_str("   <- the tip (TCP)");
    let output = run(scriber()
        .args(["robot", "show"])
        .arg(path_arg(&urdf_path))
        .args(["--tip", "tool0"]));
    assert_success(&output);
    let stdout = stdout_of(&output);
    let mut lines = stdout
        .lines()
        .skip_while(|l| !l.starts_with("Chain from the root link to the tip"))
        .skip(1);
    assert_eq!(lines.next(), Some(format!("  {root}").as_str()), "{stdout}");
    let chain: Vec<&str> = lines.take_while(|l| l.starts_with("  -> ")).collect();
    assert_eq!(chain, expected, "{stdout}");
}

/// A robot file's acceleration limits are shown in their own column (none is shown for a
/// robot without them) and exported with the file.
#[test]
fn robot_show_lists_acceleration_limits_when_the_file_gives_them() {
    let dir = temp_dir();
    let exported = run(scriber().args(["robot", "export", "ur5e"]));
    assert_success(&exported);
    let text = stdout_of(&exported);
    assert!(!text.contains("max_acceleration"));
    let shown = stdout_of(&run(scriber().args(["robot", "show", "ur5e"])));
    assert!(!shown.contains("max acceleration"), "{shown}");
    let with = text.replacen("max_torque", "max_acceleration = 12.5\nmax_torque", 1);
    let path = dir.path().join("arm.toml");
    std::fs::write(&path, &with).unwrap();
    let shown = run(scriber().args(["robot", "show"]).arg(&path));
    assert_success(&shown);
    let shown = stdout_of(&shown);
    assert!(shown.contains("max acceleration"), "{shown}");
    assert!(shown.contains("12.5000 rad/s^2"), "{shown}");
    assert!(
        shown.lines().filter(|l| l.ends_with("- rad/s^2")).count() == 5,
        "{shown}"
    );
    let again = stdout_of(&run(scriber().args(["robot", "export"]).arg(&path)));
    assert!(again.contains("max_acceleration = 12.5"), "{again}");
}
