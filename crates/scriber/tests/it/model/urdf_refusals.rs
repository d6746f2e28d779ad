//! The URDF loader's refusals on hand-written files: every refusal names the joint or link
//! and the attribute, and ill-formed XML is an error, not a panic.

use super::urdf_loader::load;
use scriber::model::urdf;
use scriber::Error;

fn refusal(text: &str, tip: Option<&str>) -> String {
    match urdf::model_from_str(text, "test.urdf", tip) {
        Ok(_) => panic!("loaded a URDF that should be refused:\n{text}"),
        Err(e) => e.to_string(),
    }
}

/// A chain `base -> a -> b` whose second joint is given by `joint2` (a full `<joint>`).
fn two_joints(joint2: &str, link_b: &str) -> String {
    format!(
        r#"<robot name="bad"><link name="base"/><link name="a"/>{link_b}
        <joint name="first" type="revolute"><parent link="base"/><child link="a"/>
          <axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
        {joint2}</robot>"#
    )
}

fn assert_names(message: &str, parts: &[&str]) {
    assert!(message.starts_with("test.urdf: "), "{message}");
    for part in parts {
        assert!(message.contains(part), "`{part}` missing from: {message}");
    }
}

#[test]
fn unsupported_joint_types_on_the_chain_are_refused() {
    for kind in ["floating", "planar"] {
        let text = two_joints(
            &format!(r#"<joint name="odd" type="{kind}"><parent link="a"/><child link="b"/></joint>"#),
            "<link name=\"b\"/>",
        );
        assert_names(&refusal(&text, Some("b")), &["joint `odd`", "`type`", kind]);
        // Off the chain (tip before it), it is locked and noted.
        let model = load(&text, Some("a"));
        assert!(model.notes()[0].contains("`odd`"), "{:?}", model.notes());
    }
    let mimic = two_joints(
        r#"<joint name="copy" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/>
           <limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="first" multiplier="2"/></joint>"#,
        "<link name=\"b\"/>",
    );
    assert_names(
        &refusal(&mimic, Some("b")),
        &["joint `copy`", "`mimic`", "`first`"],
    );
}

#[test]
fn files_that_are_not_trees_are_refused() {
    let joint = |name: &str, parent: &str, child: &str| {
        format!(
            r#"<joint name="{name}" type="revolute"><parent link="{parent}"/><child link="{child}"/>
            <axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>"#
        )
    };
    let links = r#"<link name="base"/><link name="a"/><link name="b"/>"#;
    let two_parents = format!(
        "<robot name=\"r\">{links}{}{}{}</robot>",
        joint("j1", "base", "a"),
        joint("j2", "base", "b"),
        joint("j3", "a", "b")
    );
    assert_names(
        &refusal(&two_parents, None),
        &["link `b`", "two parents", "`j2`", "`j3`"],
    );
    let several_roots = format!("<robot name=\"r\">{links}{}</robot>", joint("j1", "base", "a"));
    assert_names(
        &refusal(&several_roots, None),
        &["several root links", "`base`", "`b`"],
    );
    let cycle = format!(
        "<robot name=\"r\">{links}{}{}{}</robot>",
        joint("j1", "base", "a"),
        joint("j2", "a", "b"),
        joint("j3", "b", "a")
    );
    // `a` has two parents here; a pure cycle has every link a child.
    assert!(refusal(&cycle, None).contains("two parents"));
    let pure_cycle = format!(
        "<robot name=\"r\"><link name=\"a\"/><link name=\"b\"/>{}{}</robot>",
        joint("j1", "a", "b"),
        joint("j2", "b", "a")
    );
    assert_names(&refusal(&pure_cycle, None), &["no root link", "cycle"]);
    let detached_cycle = format!(
        "<robot name=\"r\">{links}<link name=\"c\"/>{}{}{}</robot>",
        joint("j1", "base", "a"),
        joint("j2", "b", "c"),
        joint("j3", "c", "b")
    );
    assert_names(&refusal(&detached_cycle, None), &["cannot be reached", "cycle"]);
    let missing_child = format!(
        "<robot name=\"r\">{links}{}</robot>",
        joint("j1", "base", "ghost")
    );
    assert_names(
        &refusal(&missing_child, None),
        &["joint `j1`", "`child link`", "`ghost`"],
    );
    let missing_parent = format!("<robot name=\"r\">{links}{}</robot>", joint("j1", "ghost", "a"));
    assert_names(
        &refusal(&missing_parent, None),
        &["joint `j1`", "`parent link`", "`ghost`"],
    );
}

#[test]
fn a_tip_that_does_not_exist_is_refused() {
    let text = two_joints(
        r#"<joint name="second" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 1 0"/>
           <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>"#,
        "<link name=\"b\"/>",
    );
    assert_eq!(load(&text, None).dof(), 2);
    assert_names(
        &refusal(&text, Some("tool0")),
        &["tip `tool0`", "not a link", "a, b, base"],
    );
    assert_names(&refusal(&text, Some("base")), &["tip `base`", "no movable joint"]);
}

#[test]
fn non_finite_and_non_physical_numbers_are_refused() {
    let second = |inner: &str| {
        format!(r#"<joint name="second" type="revolute"><parent link="a"/><child link="b"/>{inner}</joint>"#)
    };
    let limit = r#"<limit lower="-1" upper="1" effort="1" velocity="1"/>"#;
    let good_axis = r#"<axis xyz="0 1 0"/>"#;
    let cases: Vec<(String, String, Vec<&str>)> = vec![
        (
            second(&format!(r#"<origin xyz="0 nan 0"/>{good_axis}{limit}"#)),
            "<link name=\"b\"/>".into(),
            vec!["joint `second`", "`origin xyz`", "finite"],
        ),
        (
            second(&format!(r#"<origin rpy="0 inf 0"/>{good_axis}{limit}"#)),
            "<link name=\"b\"/>".into(),
            vec!["joint `second`", "`origin rpy`", "finite"],
        ),
        (
            second(&format!(r#"<axis xyz="0 0 0"/>{limit}"#)),
            "<link name=\"b\"/>".into(),
            vec!["joint `second`", "`axis xyz`", "zero"],
        ),
        (
            second(&format!(r#"{good_axis}<limit lower="1" upper="-1" effort="1" velocity="1"/>"#)),
            "<link name=\"b\"/>".into(),
            vec!["joint `second`", "`limit lower/upper`", "lower 1 must not exceed upper -1"],
        ),
        (
            second(&format!(r#"{good_axis}<limit lower="-1" upper="1" effort="-5" velocity="1"/>"#)),
            "<link name=\"b\"/>".into(),
            vec!["joint `second`", "`limit effort`", ">= 0"],
        ),
        (
            second(&format!("{good_axis}{limit}")),
            r#"<link name="b"><inertial><mass value="-2"/><inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial></link>"#.into(),
            vec!["link `b`", "`inertial mass value`", ">= 0"],
        ),
        (
            second(&format!("{good_axis}{limit}")),
            r#"<link name="b"><inertial><mass value="1"/><inertia ixx="-1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial></link>"#.into(),
            vec!["link `b`", "`inertial inertia`", "positive semi-definite"],
        ),
        (
            second(&format!("{good_axis}{limit}")),
            r#"<link name="b"><inertial><mass value="1"/><inertia ixx="1" iyy="1" izz="3" ixy="0" ixz="0" iyz="0"/></inertial></link>"#.into(),
            vec!["link `b`", "`inertial inertia`", "triangle"],
        ),
        (
            second(&format!("{good_axis}{limit}")),
            r#"<link name="b"><inertial><origin xyz="0 0 nan"/><mass value="1"/><inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial></link>"#.into(),
            vec!["link `b`", "`inertial origin xyz`", "finite"],
        ),
    ];
    for (joint, link_b, parts) in cases {
        let text = two_joints(&joint, &link_b);
        assert_names(&refusal(&text, Some("b")), &parts);
    }
}

#[test]
fn unreadable_files_name_the_path() {
    let err = urdf::load(std::path::Path::new("/no/such/arm.urdf"), None).unwrap_err();
    assert!(matches!(err, Error::Read(_)));
    assert!(err.to_string().contains("/no/such/arm.urdf"), "{err}");
    let err = urdf::model_from_str("<robot name=\"x\"><link", "broken.urdf", None).unwrap_err();
    assert!(err.to_string().starts_with("broken.urdf: "), "{err}");
}

/// Ill-formed XML that made urdf-rs's XML reader panic (found by fuzzing: an element with an
/// unbound namespace prefix) is an error naming the file, with line and column.
#[test]
fn ill_formed_xml_is_an_error_not_a_panic() {
    let message = refusal(r#"<robot name="r"><x:link name="a"/></robot>"#, None);
    assert!(message.contains("not well-formed XML"), "{message}");
    assert!(message.contains("1:18"), "{message}");
    let found = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../fuzz/regressions/urdf/panic-unbound-namespace-prefix.urdf");
    let bytes = std::fs::read(&found).unwrap();
    let text = String::from_utf8_lossy(&bytes);
    let message = urdf::model_from_str(&text, "found.urdf", None)
        .unwrap_err()
        .to_string();
    assert!(message.contains("found.urdf: not a valid URDF file"), "{message}");
}
