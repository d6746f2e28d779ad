//! The URDF loader at the edges of what it accepts: joint limits and ratings at zero, at
//! infinity and not numbers; the element an error names (a duplicate link, an unreachable
//! one, a joint after a fixed one); the chain's numbering; gripper notes; a DTD; exact
//! principal axes; and which files are taken for URDF.

use scriber::error::Error;
use scriber::model::urdf;

/// base -> l1 (j1) -> l2 (jf, fixed) -> l3 (j2) -> tip, with j1's and j2's `<limit>`
/// attributes and j2's child link named as given.
fn arm(j1_limit: &str, j2_limit: &str, j2_child: &str) -> String {
    let inertial = r#"<inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>"#;
    format!(
        r#"<robot name="edges">
<link name="base"/>
<link name="l1">{inertial}</link>
<link name="l2">{inertial}</link>
<link name="{j2_child}">{inertial}</link>
<link name="tip"/>
<joint name="j1" type="revolute"><parent link="base"/><child link="l1"/><axis xyz="0 0 1"/><limit {j1_limit}/></joint>
<joint name="jf" type="fixed"><parent link="l1"/><child link="l2"/><origin xyz="0 0 0.1"/></joint>
<joint name="j2" type="revolute"><parent link="l2"/><child link="{j2_child}"/><origin xyz="0.2 0 0"/><axis xyz="0 1 0"/><limit {j2_limit}/></joint>
<joint name="tip_joint" type="fixed"><parent link="{j2_child}"/><child link="tip"/><origin xyz="0.1 0 0"/></joint>
</robot>"#
    )
}

const PLAIN: &str = r#"lower="-2" upper="2" effort="10" velocity="1""#;

fn load(text: &str) -> scriber::error::Result<scriber::Model> {
    urdf::model_from_str(text, "edges.urdf", Some("tip"))
}

/// A joint's `lower`/`upper` as the model reads them: both zero or both infinite is no
/// range (as urdf-rs writes a missing one), a range touching zero or of zero width is a
/// range, one infinite end or a bound that is not a number is refused.
#[test]
fn joint_ranges_read_at_their_edges() {
    let range = |lower: &str, upper: &str| {
        let limit = format!(r#"lower="{lower}" upper="{upper}" effort="10" velocity="1""#);
        load(&arm(PLAIN, &limit, "l3")).map(|m| m.joints()[1].limits)
    };
    assert_eq!(range("0", "0").unwrap(), None);
    assert_eq!(range("-inf", "inf").unwrap(), None);
    assert_eq!(range("-1", "0").unwrap(), Some([-1.0, 0.0]));
    assert_eq!(range("0", "1").unwrap(), Some([0.0, 1.0]));
    assert_eq!(range("0.5", "0.5").unwrap(), Some([0.5, 0.5]));
    for (lower, upper, says) in [
        ("-inf", "1", "both be finite"),
        ("-1", "inf", "both be finite"),
        ("nan", "1", "must be numbers"),
        ("-1", "nan", "must be numbers"),
        ("1", "-1", "must not exceed"),
    ] {
        let e = range(lower, upper).unwrap_err().to_string();
        assert!(
            e.contains("joint `j2`") && e.contains(says),
            "[{lower}, {upper}]: {e}"
        );
    }
}

/// A rating of zero or infinity is no rating (the joint is unrated), a negative one is
/// refused.
#[test]
fn ratings_of_zero_or_infinity_are_none() {
    let ratings = |effort: &str, velocity: &str| {
        let limit = format!(r#"lower="-2" upper="2" effort="{effort}" velocity="{velocity}""#);
        load(&arm(PLAIN, &limit, "l3")).map(|m| (m.joints()[1].max_torque, m.joints()[1].max_velocity))
    };
    assert_eq!(ratings("10", "1").unwrap(), (Some(10.0), Some(1.0)));
    assert_eq!(ratings("0", "0").unwrap(), (None, None));
    assert_eq!(ratings("inf", "inf").unwrap(), (None, None));
    for (effort, velocity) in [("-1", "1"), ("10", "-0.5")] {
        let e = ratings(effort, velocity).unwrap_err().to_string();
        assert!(e.contains("joint `j2`") && e.contains("must be >= 0"), "{e}");
    }
}

/// A rating the model refuses (a speed limit over 1000 rad/s) on the second movable joint,
/// behind a fixed joint: the error names that joint, `j2`, not the model's joint 2 counted
/// in the file's joints.
#[test]
fn a_model_error_names_the_movable_joint_behind_a_fixed_one() {
    let e = load(&arm(
        PLAIN,
        r#"lower="-2" upper="2" effort="10" velocity="5000""#,
        "l3",
    ))
    .unwrap_err()
    .to_string();
    assert!(e.contains("joint `j2`"), "{e}");
    let e = load(&arm(
        r#"lower="-2" upper="2" effort="10" velocity="5000""#,
        PLAIN,
        "l3",
    ))
    .unwrap_err()
    .to_string();
    assert!(e.contains("joint `j1`"), "{e}");
}

/// The chain as `robot show` lists it: each joint of the file, the movable ones numbered
/// as the model's joints.
#[test]
fn the_chain_numbers_the_movable_joints() {
    let model = load(&arm(PLAIN, PLAIN, "l3")).unwrap();
    let (root, steps) = model.chain().expect("a URDF model has a chain");
    assert_eq!(root, "base");
    let listed: Vec<(&str, Option<usize>)> =
        steps.iter().map(|s| (s.joint.as_str(), s.model_joint)).collect();
    assert_eq!(
        listed,
        [
            ("j1", Some(1)),
            ("jf", None),
            ("j2", Some(2)),
            ("tip_joint", None)
        ]
    );
}

/// A duplicate link is named, and so is a link the root cannot reach.
#[test]
fn errors_name_the_duplicate_and_the_unreachable_link() {
    let twice =
        arm(PLAIN, PLAIN, "l3").replace(r#"<link name="tip"/>"#, r#"<link name="tip"/><link name="l2"/>"#);
    let e = load(&twice).unwrap_err().to_string();
    assert!(e.contains("link `l2`") && e.contains("defined twice"), "{e}");
    // l4 and l5 hang from each other: neither is reached from the root.
    let cycle = arm(PLAIN, PLAIN, "l3").replace(
        "</robot>",
        r#"<link name="l4"/><link name="l5"/>
<joint name="a" type="fixed"><parent link="l4"/><child link="l5"/></joint>
<joint name="b" type="fixed"><parent link="l5"/><child link="l4"/></joint>
</robot>"#,
    );
    let e = load(&cycle).unwrap_err().to_string();
    assert!(
        (e.contains("link `l4`") || e.contains("link `l5`")) && e.contains("cycle"),
        "{e}"
    );
}

/// The gripper note comes when the chain's last movable joint, or the link it moves, is
/// named as a gripper's: here only the link.
#[test]
fn a_finger_link_at_the_end_of_the_chain_is_pointed_out() {
    let model = load(&arm(PLAIN, PLAIN, "left_finger")).unwrap();
    assert!(
        model
            .notes()
            .iter()
            .any(|n| n.contains("moves a gripper") && n.contains("tip = \"l2\"")),
        "{:?}",
        model.notes()
    );
    let model = load(&arm(PLAIN, PLAIN, "l3")).unwrap();
    assert!(
        !model.notes().iter().any(|n| n.contains("gripper")),
        "{:?}",
        model.notes()
    );
}

/// A URDF with an XML declaration and a document type declaration loads (ROS tools write
/// them).
#[test]
fn a_urdf_with_a_doctype_loads() {
    let text = format!(
        "<?xml version=\"1.0\"?>\n<!DOCTYPE robot [<!ENTITY pi \"3.14159\">]>\n{}",
        arm(PLAIN, PLAIN, "l3")
    );
    assert_eq!(load(&text).unwrap().dof(), 2);
}

/// What the catalog takes for URDF when the file is not named `.urdf`: text starting with
/// a tag, after any white space; a robot file's TOML is not.
#[test]
fn a_urdf_is_known_by_its_first_tag() {
    assert!(urdf::looks_like_urdf("<robot name=\"x\"/>"));
    assert!(urdf::looks_like_urdf("\n  <?xml version=\"1.0\"?><robot/>"));
    assert!(!urdf::looks_like_urdf("name = \"my-arm\"\n[[joints]]\n"));
    assert!(!urdf::looks_like_urdf(""));
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("urdf-edges");
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("arm.xml"), arm(PLAIN, PLAIN, "l3")).unwrap();
    let model = scriber::model::catalog::resolve_with("arm.xml", Some("tip"), &dir);
    assert_eq!(model.map(|m| m.dof()).map_err(|e: Error| e.to_string()), Ok(2));
}
