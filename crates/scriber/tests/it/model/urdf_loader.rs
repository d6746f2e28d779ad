//! The URDF loader on hand-written files: joint axes that are not z give the same robot as
//! the same arm written with z axes, fixed joints and side branches fold into the right
//! bodies (checked against inertials merged by hand), and a tool on a URDF arm moves the TCP
//! and adds its mass. Its refusals are in `urdf_refusals.rs`.

use nalgebra::{Rotation3, Vector3};
use scriber::algorithm;
use scriber::model::urdf;
use scriber::spatial::Transform;
use scriber::{Data, Model};

type Mat3 = nalgebra::Matrix3<f64>;

pub(super) fn load(text: &str, tip: Option<&str>) -> scriber::model::Model {
    urdf::model_from_str(text, "test.urdf", tip).unwrap_or_else(|e| panic!("{e}"))
}

fn rpy_of(r: &Mat3) -> [f64; 3] {
    let (roll, pitch, yaw) = Rotation3::from_matrix_unchecked(*r).euler_angles();
    [roll, pitch, yaw]
}

fn triple(v: [f64; 3]) -> String {
    format!("{} {} {}", v[0], v[1], v[2])
}

/// One movable joint of a test arm and the link it moves.
struct Segment {
    kind: &'static str,
    /// Joint origin in the parent link frame.
    origin: Transform,
    axis: [f64; 3],
    mass: f64,
    /// Inertial origin in the link frame.
    inertial_origin: Transform,
    /// Inertia about the com, inertial-frame axes.
    inertia: [f64; 6],
}

fn origin_tag(t: &Transform) -> String {
    format!(
        r#"<origin xyz="{}" rpy="{}"/>"#,
        triple(t.translation.into()),
        triple(rpy_of(&t.rotation))
    )
}

/// A URDF of a chain `base -> link1 -> ... -> linkN -> tip` (the last joint fixed).
fn chain_urdf(segments: &[Segment], tip_origin: &Transform) -> String {
    let mut text = String::from("<robot name=\"test\">\n<link name=\"base\"/>\n");
    for (i, s) in segments.iter().enumerate() {
        let [ixx, iyy, izz, ixy, ixz, iyz] = s.inertia;
        text += &format!(
            "<link name=\"link{n}\"><inertial>{o}<mass value=\"{m}\"/>\
             <inertia ixx=\"{ixx}\" iyy=\"{iyy}\" izz=\"{izz}\" ixy=\"{ixy}\" ixz=\"{ixz}\" iyz=\"{iyz}\"/>\
             </inertial></link>\n",
            n = i + 1,
            o = origin_tag(&s.inertial_origin),
            m = s.mass
        );
        let parent = if i == 0 {
            "base".to_string()
        } else {
            format!("link{i}")
        };
        text += &format!(
            "<joint name=\"j{n}\" type=\"{kind}\"><parent link=\"{parent}\"/><child link=\"link{n}\"/>\
             {o}<axis xyz=\"{axis}\"/><limit lower=\"-2\" upper=\"2\" effort=\"10\" velocity=\"1\"/></joint>\n",
            n = i + 1,
            kind = s.kind,
            o = origin_tag(&s.origin),
            axis = triple(s.axis)
        );
    }
    text += &format!(
        "<link name=\"tip\"/><joint name=\"tip_joint\" type=\"fixed\"><parent link=\"link{}\"/>\
         <child link=\"tip\"/>{}</joint>\n</robot>\n",
        segments.len(),
        origin_tag(tip_origin)
    );
    text
}

fn rotation(r: Mat3) -> Transform {
    Transform {
        rotation: r,
        translation: Vector3::zeros(),
    }
}

fn rpy(r: f64, p: f64, y: f64) -> Mat3 {
    *Rotation3::from_euler_angles(r, p, y).matrix()
}

fn xyz_rpy(xyz: [f64; 3], r: [f64; 3]) -> Transform {
    Transform::from_xyz_rpy(xyz, r)
}

/// An arm with every axis along z: revolute, revolute, prismatic, revolute.
fn z_arm() -> Vec<Segment> {
    let seg = |kind, xyz, r, mass, com, inertia| Segment {
        kind,
        origin: xyz_rpy(xyz, r),
        axis: [0.0, 0.0, 1.0],
        mass,
        inertial_origin: xyz_rpy(com, [0.3, -0.2, 0.1]),
        inertia,
    };
    vec![
        seg(
            "revolute",
            [0.0, 0.0, 0.1],
            [0.0, 0.0, 0.0],
            2.0,
            [0.01, 0.02, 0.05],
            [0.02, 0.03, 0.04, 0.001, -0.002, 0.003],
        ),
        seg(
            "revolute",
            [0.05, 0.1, 0.2],
            [1.2, 0.3, -0.4],
            3.0,
            [0.2, 0.0, 0.01],
            [0.05, 0.06, 0.02, 0.0, 0.004, 0.0],
        ),
        seg(
            "prismatic",
            [0.3, 0.0, 0.0],
            [-0.5, 0.7, 0.2],
            1.5,
            [0.0, 0.05, 0.1],
            [0.01, 0.012, 0.008, 0.0, 0.0, 0.001],
        ),
        seg(
            "revolute",
            [0.0, 0.1, 0.15],
            [0.4, 1.1, -0.9],
            0.7,
            [0.0, 0.0, 0.03],
            [0.002, 0.003, 0.0015, 0.0, 0.0, 0.0],
        ),
    ]
}

/// The same arm with link `i`'s frame turned by `turns[i]`: every axis, origin and inertial
/// re-expressed in the turned frames, so the physical robot is the same.
fn turned_arm(arm: &[Segment], turns: &[Mat3]) -> Vec<Segment> {
    arm.iter()
        .enumerate()
        .map(|(i, s)| {
            let before = if i == 0 {
                Transform::identity()
            } else {
                rotation(turns[i - 1])
            };
            let turn = rotation(turns[i]);
            let axis = turns[i].transpose() * Vector3::from(s.axis);
            Segment {
                kind: s.kind,
                origin: before.inverse().compose(&s.origin).compose(&turn),
                axis: axis.into(),
                mass: s.mass,
                inertial_origin: turn.inverse().compose(&s.inertial_origin),
                inertia: s.inertia,
            }
        })
        .collect()
}

const STATES: [[f64; 4]; 3] = [
    [0.3, -0.7, 0.05, 1.1],
    [-1.2, 0.4, -0.08, -0.5],
    [2.0, 1.5, 0.12, 0.2],
];

fn assert_same_robot(a: &Model, b: &Model, tol: f64) {
    assert_eq!(a.dof(), b.dof());
    let (mut da, mut db) = (Data::new(a), Data::new(b));
    let close = |what: &str, x: &[f64], y: &[f64]| {
        for (k, (u, v)) in x.iter().zip(y).enumerate() {
            assert!((u - v).abs() <= tol, "{what}[{k}]: {u} vs {v}");
        }
    };
    for q in STATES {
        let qd = [0.4, -0.3, 0.2, 0.9];
        let qdd = [-0.2, 0.5, 0.3, -0.7];
        let wrench = [3.0, -2.0, 1.0, 0.3, -0.2, 0.1];
        let ta = algorithm::forward_kinematics(a, &mut da, &q).to_homogeneous_rows();
        let tb = algorithm::forward_kinematics(b, &mut db, &q).to_homogeneous_rows();
        close("pose", ta.as_flattened(), tb.as_flattened());
        let ja = algorithm::jacobian(a, &mut da, &q).clone();
        close(
            "jacobian",
            ja.as_slice(),
            algorithm::jacobian(b, &mut db, &q).as_slice(),
        );
        let ga = algorithm::gravity(a, &mut da, &q).clone();
        close(
            "gravity",
            ga.as_slice(),
            algorithm::gravity(b, &mut db, &q).as_slice(),
        );
        let ma = algorithm::mass_matrix(a, &mut da, &q).clone();
        close(
            "mass matrix",
            ma.as_slice(),
            algorithm::mass_matrix(b, &mut db, &q).as_slice(),
        );
        let ra = algorithm::rnea(a, &mut da, &q, &qd, &qdd, &wrench).clone();
        close(
            "tau",
            ra.as_slice(),
            algorithm::rnea(b, &mut db, &q, &qd, &qdd, &wrench).as_slice(),
        );
    }
}

#[test]
fn axes_that_are_not_z_give_the_same_robot_as_z_axes() {
    let tip = xyz_rpy([0.02, -0.01, 0.08], [0.1, 0.2, 0.3]);
    let arm = z_arm();
    let reference = load(&chain_urdf(&arm, &tip), Some("tip"));
    // Principal directions (x, -y, -z) and a general one.
    let turns = [
        rpy(0.0, std::f64::consts::FRAC_PI_2, 0.0),
        rpy(std::f64::consts::FRAC_PI_2, 0.0, 0.0),
        rpy(std::f64::consts::PI, 0.0, 0.0),
        rpy(0.7, -0.4, 1.9),
    ];
    let turned = turned_arm(&arm, &turns);
    let axes: Vec<[f64; 3]> = turned.iter().map(|s| s.axis).collect();
    assert!(
        axes.iter().all(|a| (a[2] - 1.0).abs() > 1e-3),
        "every axis must differ from z: {axes:?}"
    );
    let tip_turned = rotation(turns[3]).inverse().compose(&tip);
    let model = load(&chain_urdf(&turned, &tip_turned), Some("tip"));
    // The URDF text rounds nothing (shortest round-trip floats), so only the kernels'
    // round-off remains.
    assert_same_robot(&reference, &model, 1e-12);
    // Link frames are the URDF link frames: the turned arm's are the reference's, turned.
    let (mut dr, mut dm) = (Data::new(&reference), Data::new(&model));
    for q in STATES {
        algorithm::forward_kinematics(&reference, &mut dr, &q);
        algorithm::forward_kinematics(&model, &mut dm, &q);
        for (i, turn) in turns.iter().enumerate() {
            let expected = dr.base_from_link[i].compose(&rotation(*turn));
            let got = dm.base_from_link[i];
            assert!(
                (got.rotation - expected.rotation).norm() < 1e-12,
                "link {}",
                i + 1
            );
            assert!(
                (got.translation - expected.translation).norm() < 1e-12,
                "link {}",
                i + 1
            );
        }
    }
    assert_eq!(model.joints()[2].kind, scriber::JointKind::Prismatic);
    assert_eq!(model.joints()[1].name, "j2");
    assert_eq!(model.joints()[0].limits, Some([-2.0, 2.0]));
    assert_eq!(model.joints()[0].max_torque, Some(10.0));
    assert_eq!(model.joints()[0].max_velocity, Some(1.0));
}

/// Every principal direction written exactly (`-1 0 0`, `0 1 0`, ...: the loader's table of
/// principal turns, not the general rotation) gives the same robot as the z-axis arm: each
/// link frame turned by an exact quarter or half turn whose third row is the axis wanted.
#[test]
fn every_exact_principal_axis_gives_the_same_robot_as_z_axes() {
    let tip = xyz_rpy([0.02, -0.01, 0.08], [0.1, 0.2, 0.3]);
    let arm = z_arm();
    let reference = load(&chain_urdf(&arm, &tip), Some("tip"));
    // `turn^T z` is the turn's third row: the axis in the turned link frame.
    let minus_x = Mat3::new(0.0, 0.0, 1.0, 0.0, 1.0, 0.0, -1.0, 0.0, 0.0);
    let plus_x = Mat3::new(0.0, 0.0, -1.0, 0.0, 1.0, 0.0, 1.0, 0.0, 0.0);
    let plus_y = Mat3::new(1.0, 0.0, 0.0, 0.0, 0.0, -1.0, 0.0, 1.0, 0.0);
    let minus_y = Mat3::new(1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, -1.0, 0.0);
    let minus_z = Mat3::new(1.0, 0.0, 0.0, 0.0, -1.0, 0.0, 0.0, 0.0, -1.0);
    for turns in [
        [minus_x, plus_y, plus_x, minus_y],
        [plus_y, minus_x, minus_z, plus_x],
        [minus_y, minus_z, plus_y, minus_x],
    ] {
        for t in &turns {
            assert_eq!(t.determinant(), 1.0);
            assert_eq!(t * t.transpose(), Mat3::identity());
        }
        let turned = turned_arm(&arm, &turns);
        for (s, t) in turned.iter().zip(&turns) {
            let row = t.row(2);
            assert_eq!(s.axis, [row[0], row[1], row[2]], "an exact principal axis");
        }
        let tip_turned = rotation(turns[3]).inverse().compose(&tip);
        let model = load(&chain_urdf(&turned, &tip_turned), Some("tip"));
        // The origins' rpy text of the quarter turns rounds at 1e-16.
        assert_same_robot(&reference, &model, 1e-12);
    }
}

#[test]
fn a_non_unit_axis_is_normalised() {
    let tip = Transform::identity();
    let arm = z_arm();
    let mut long = z_arm();
    long[1].axis = [0.0, 0.0, 2.5];
    assert_same_robot(
        &load(&chain_urdf(&arm, &tip), Some("tip")),
        &load(&chain_urdf(&long, &tip), Some("tip")),
        1e-15,
    );
}

const ONE_JOINT_HEAD: &str = r#"<robot name="one">
  <link name="base"/>
  <joint name="j1" type="revolute">
    <parent link="base"/><child link="arm"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="5" velocity="2"/>
  </joint>
"#;

#[test]
fn a_fixed_joint_folds_into_the_body_as_merged_by_hand() {
    // arm: 1 kg at its origin, inertia diag(a, b, c); extra: 1 kg, 0.2 m along arm x,
    // turned a quarter about z, inertia diag(p, q, r) in its own axes.
    let (a, b, c, p, q, r) = (0.01, 0.02, 0.03, 0.004, 0.005, 0.006);
    let split = format!(
        r#"{ONE_JOINT_HEAD}
  <link name="arm"><inertial><mass value="1"/>
    <inertia ixx="{a}" iyy="{b}" izz="{c}" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="bolt" type="fixed"><parent link="arm"/><child link="extra"/>
    <origin xyz="0.2 0 0" rpy="0 0 1.5707963267948966"/></joint>
  <link name="extra"><inertial><mass value="1"/>
    <inertia ixx="{p}" iyy="{q}" izz="{r}" ixy="0" ixz="0" iyz="0"/></inertial></link>
</robot>"#
    );
    // By hand: mass 2 at x = 0.1; the quarter turn swaps p and q; each mass is 0.1 m from
    // the common centre along x, adding 2 * 1 kg * 0.01 m^2 about y and z.
    let merged = format!(
        r#"{ONE_JOINT_HEAD}
  <link name="arm"><inertial><origin xyz="0.1 0 0"/><mass value="2"/>
    <inertia ixx="{}" iyy="{}" izz="{}" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="bolt" type="fixed"><parent link="arm"/><child link="extra"/>
    <origin xyz="0.2 0 0" rpy="0 0 1.5707963267948966"/></joint>
  <link name="extra"/>
</robot>"#,
        a + q,
        b + p + 0.02,
        c + r + 0.02
    );
    let folded = load(&split, Some("extra"));
    let by_hand = load(&merged, Some("extra"));
    assert_eq!(folded.dof(), 1);
    let (x, y) = (folded.bodies()[0], by_hand.bodies()[0]);
    assert!((x.mass - 2.0).abs() < 1e-15);
    assert!((x.com - y.com).norm() < 1e-15, "{} vs {}", x.com, y.com);
    assert!(
        (x.inertia - y.inertia).norm() < 1e-15,
        "{} vs {}",
        x.inertia,
        y.inertia
    );
    assert!(folded.notes().is_empty());
    // The TCP is the extra link's frame: 0.2 m along x, a quarter turn.
    let tcp = folded.joint_from_tcp();
    assert!((tcp.translation - Vector3::new(0.2, 0.0, 0.0)).norm() < 1e-15);
    assert!((tcp.rotation - rpy(0.0, 0.0, std::f64::consts::FRAC_PI_2)).norm() < 1e-15);
}

#[test]
fn inertial_origin_rotation_turns_the_inertia() {
    // An inertia diag(1, 2, 3) turned a quarter about x by the inertial's rpy is diag(1, 3, 2).
    let text = format!(
        r#"{ONE_JOINT_HEAD}
  <link name="arm"><inertial><origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/><mass value="1"/>
    <inertia ixx="1" iyy="2" izz="3" ixy="0" ixz="0" iyz="0"/></inertial></link>
</robot>"#
    );
    let model = load(&text, None);
    let expected = Mat3::from_diagonal(&Vector3::new(1.0, 3.0, 2.0));
    assert!(
        (model.bodies()[0].inertia - expected).norm() < 1e-15,
        "{}",
        model.bodies()[0].inertia
    );
}

/// `base -> j1 -> link1 -> j2 -> link2 -> j3 -> link3`, with `branch` hanging from link2.
fn arm_with_branch(branch: &str) -> String {
    let link = |name: &str, mass: f64, com: &str| {
        format!(
            r#"<link name="{name}"><inertial><origin xyz="{com}" rpy="0.1 0.2 0.3"/><mass value="{mass}"/>
            <inertia ixx="0.01" iyy="0.02" izz="0.015" ixy="0.001" ixz="0" iyz="0"/></inertial></link>"#
        )
    };
    let joint = |name: &str, parent: &str, child: &str, xyz: &str, axis: &str| {
        format!(
            r#"<joint name="{name}" type="revolute"><parent link="{parent}"/><child link="{child}"/>
            <origin xyz="{xyz}" rpy="0 0.5 0"/><axis xyz="{axis}"/>
            <limit lower="-2" upper="2" effort="10" velocity="1"/></joint>"#
        )
    };
    [
        "<robot name=\"branchy\"><link name=\"base\"/>".to_string(),
        link("link1", 2.0, "0 0 0.1"),
        link("link2", 1.5, "0.2 0 0"),
        link("link3", 0.5, "0 0.05 0"),
        joint("j1", "base", "link1", "0 0 0.1", "0 0 1"),
        joint("j2", "link1", "link2", "0 0 0.2", "0 1 0"),
        joint("j3", "link2", "link3", "0.3 0 0", "1 0 0"),
        branch.to_string(),
        "</robot>".to_string(),
    ]
    .concat()
}

const MASSIVE: &str = r#"<inertial><origin xyz="0.01 0.02 0.03" rpy="0.3 0.2 0.1"/><mass value="0.4"/>
    <inertia ixx="0.001" iyy="0.002" izz="0.0025" ixy="0" ixz="0.0001" iyz="0"/></inertial>"#;

#[test]
fn side_branches_fold_into_their_chain_body_and_locked_joints_are_noted() {
    // A bracket bolted to link2 carrying a finger on a prismatic joint (off the chain) and a
    // camera on a fixed joint under the finger.
    let branched = arm_with_branch(&format!(
        r#"<link name="bracket">{MASSIVE}</link>
        <joint name="bolt" type="fixed"><parent link="link2"/><child link="bracket"/>
          <origin xyz="0 0.1 0" rpy="0 0 0"/></joint>
        <link name="finger">{MASSIVE}</link>
        <joint name="finger_joint" type="prismatic"><parent link="bracket"/><child link="finger"/>
          <origin xyz="0 0.05 0" rpy="0 0 0"/><axis xyz="0 1 0"/>
          <limit lower="0" upper="0.04" effort="20" velocity="0.2"/></joint>
        <link name="camera">{MASSIVE}</link>
        <joint name="mount" type="fixed"><parent link="finger"/><child link="camera"/>
          <origin xyz="0 0 0.02" rpy="0 0 0"/></joint>"#
    ));
    // The same masses bolted straight to link2 at the composed (translation-only) offsets.
    let direct = arm_with_branch(&format!(
        r#"<link name="bracket">{MASSIVE}</link>
        <joint name="bolt" type="fixed"><parent link="link2"/><child link="bracket"/>
          <origin xyz="0 0.1 0"/></joint>
        <link name="finger">{MASSIVE}</link>
        <joint name="f" type="fixed"><parent link="link2"/><child link="finger"/>
          <origin xyz="0 0.15 0"/></joint>
        <link name="camera">{MASSIVE}</link>
        <joint name="m" type="fixed"><parent link="link2"/><child link="camera"/>
          <origin xyz="0 0.15 0.02"/></joint>"#
    ));
    let bare = arm_with_branch("");
    let a = load(&branched, Some("link3"));
    let b = load(&direct, Some("link3"));
    let plain = load(&bare, Some("link3"));
    assert_eq!(a.dof(), 3);
    for k in 0..3 {
        assert!((a.bodies()[k].mass - b.bodies()[k].mass).abs() < 1e-15);
        assert!((a.bodies()[k].com - b.bodies()[k].com).norm() < 1e-15);
        assert!((a.bodies()[k].inertia - b.bodies()[k].inertia).norm() < 1e-15);
    }
    // Only link2's body gained the branch's 1.2 kg.
    assert!((a.bodies()[1].mass - plain.bodies()[1].mass - 1.2).abs() < 1e-12);
    assert_eq!(a.bodies()[0], plain.bodies()[0]);
    assert_eq!(a.bodies()[2], plain.bodies()[2]);
    assert_eq!(a.notes().len(), 1, "{:?}", a.notes());
    assert!(a.notes()[0].contains("finger_joint") && a.notes()[0].contains("locked at zero"));
    assert!(b.notes().is_empty());
    // Without a tip the chain ends at the last movable joint of the longest chain: link3
    // (three movable joints) beats the finger (three as well, but later in the file).
    assert_eq!(load(&branched, None).dof(), 3);
    // With the finger as tip, the prismatic finger joint is on the chain and j3 is locked.
    let to_finger = load(&branched, Some("camera"));
    assert_eq!(to_finger.dof(), 3);
    assert_eq!(to_finger.joints()[2].name, "finger_joint");
    assert_eq!(to_finger.joints()[2].kind, scriber::JointKind::Prismatic);
    assert!(to_finger.notes().iter().any(|n| n.contains("`j3`")));
}

/// The tip is never chosen in silence: without `tip` the model notes which link it took and
/// why; a chain whose last movable joint is, by its name, a gripper's says which link to give
/// as `tip` instead; an arm given its tip, ending in an arm joint, notes nothing of it.
#[test]
fn the_tip_is_named_when_chosen_by_default_and_a_gripper_joint_at_the_end_is_pointed_out() {
    let bare = arm_with_branch("");
    let default = load(&bare, None);
    assert_eq!(default.notes().len(), 1, "{:?}", default.notes());
    let note = &default.notes()[0];
    assert!(
        note.starts_with("no tip given: the TCP is link `link3`")
            && note.contains("(3)")
            && note.contains("`tip`"),
        "{note}"
    );
    assert!(load(&bare, Some("link3")).notes().is_empty());
    // A jaw on a prismatic joint at the end of the chain, as a gripper's URDF has it.
    let jaw = arm_with_branch(&format!(
        r#"<link name="gripper_jaw">{MASSIVE}</link>
        <joint name="jaw_joint" type="prismatic"><parent link="link3"/><child link="gripper_jaw"/>
          <origin xyz="0 0.05 0" rpy="0 0 0"/><axis xyz="0 1 0"/>
          <limit lower="0" upper="0.04" effort="20" velocity="0.2"/></joint>"#
    ));
    let with_jaw = load(&jaw, None);
    assert_eq!(with_jaw.dof(), 4, "the jaw is taken as a fourth joint");
    let warned: Vec<&String> = with_jaw
        .notes()
        .iter()
        .filter(|n| n.contains("ends in joint `jaw_joint`"))
        .collect();
    assert_eq!(warned.len(), 1, "{:?}", with_jaw.notes());
    assert!(warned[0].contains("tip = \"link3\""), "{}", warned[0]);
    // Given the link before it, the arm alone: three joints, the jaw locked, no warning.
    let arm = load(&jaw, Some("link3"));
    assert_eq!(arm.dof(), 3);
    assert!(
        arm.notes().iter().all(|n| !n.contains("ends in joint")),
        "{:?}",
        arm.notes()
    );
}

#[test]
fn continuous_joints_have_no_position_limits() {
    let text = r#"<robot name="c"><link name="base"/><link name="arm"/>
      <joint name="spin" type="continuous"><parent link="base"/><child link="arm"/>
        <axis xyz="0 0 1"/><limit effort="3" velocity="4"/></joint></robot>"#;
    let model = load(text, None);
    assert_eq!(model.joints()[0].limits, None);
    assert_eq!(model.joints()[0].max_torque, Some(3.0));
    assert_eq!(model.joints()[0].max_velocity, Some(4.0));
}

#[test]
fn a_tool_on_a_urdf_arm_moves_the_tcp_and_adds_its_mass() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/urdf/ur5_robot.urdf");
    let arm = urdf::load(std::path::Path::new(path), Some("tool0")).unwrap();
    let tool = scriber::model::dh::DhTool {
        xyz: [0.0, 0.0, 0.12],
        rpy: [0.0, 0.0, 0.5],
        mass: 0.06,
        com: [0.0, 0.0, -0.06],
        inertia: [7e-5, 7e-5, 2e-6, 0.0, 0.0, 0.0],
    };
    let with_pen = arm.with_tool(&tool).unwrap();
    let q = [0.3, -1.2, 1.4, -0.5, 0.8, 0.1];
    let (mut da, mut db) = (Data::new(&arm), Data::new(&with_pen));
    let flange = *algorithm::forward_kinematics(&arm, &mut da, &q);
    let pen = *algorithm::forward_kinematics(&with_pen, &mut db, &q);
    let expected = flange.compose(&Transform::from_xyz_rpy(tool.xyz, tool.rpy));
    assert!((pen.translation - expected.translation).norm() < 1e-14);
    assert!((pen.rotation - expected.rotation).norm() < 1e-14);
    assert!((with_pen.total_mass() - arm.total_mass() - 0.06).abs() < 1e-12);
    // The pen's weight at its centre of mass, 6 cm out of the flange: the extra gravity
    // torque is that of a point force at that point (its inertia does not matter at rest).
    let com_in_base = flange
        .compose(&Transform::from_xyz_rpy(tool.xyz, tool.rpy))
        .transform_point(&Vector3::new(0.0, 0.0, -0.06));
    let g_arm = algorithm::gravity(&arm, &mut da, &q).clone();
    let g_pen = algorithm::gravity(&with_pen, &mut db, &q).clone();
    // The point's Jacobian: columns z_i x (p - o_i) for revolute joints.
    algorithm::forward_kinematics(&arm, &mut da, &q);
    for i in 0..6 {
        let frame = da.base_from_joint[i];
        let axis = frame.rotation.column(2).into_owned();
        let lever = axis.cross(&(com_in_base - frame.translation));
        let weight = Vector3::new(0.0, 0.0, -9.81 * 0.06);
        // Holding torque = -J^T (m g).
        let expected = -lever.dot(&weight);
        assert!(
            (g_pen[i] - g_arm[i] - expected).abs() < 1e-12,
            "joint {}: {} vs {}",
            i + 1,
            g_pen[i] - g_arm[i],
            expected
        );
    }
    let bad = scriber::model::dh::DhTool { mass: -1.0, ..tool };
    assert!(arm.with_tool(&bad).unwrap_err().to_string().contains("mass"));
}

#[test]
fn scenario_robot_tip_and_tool_keys_build_the_tooled_urdf_model() {
    use scriber::task::scenario::Scenario;
    let examples = std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples"));
    let text = "robot = \"urdf/panda.urdf\"\ntip = \"panda_hand_tcp\"\n\
                [start]\njoints = [0.0, -0.5, 0.0, -2.0, 0.0, 1.6, 0.8]\n\
                [wall]\nnormal = [-1.0, 0.0, 0.0]\n\
                [tool]\nxyz = [0.0, 0.0, 0.1]\nrpy = [0.0, 0.0, 0.3]\nmass = 0.05\ncom = [0.0, 0.0, -0.05]\n";
    let scenario = Scenario::from_str(text, "pen.toml", examples, "pen").unwrap();
    let model = &scenario.task.model;
    let bare = urdf::load(&examples.join("urdf/panda.urdf"), Some("panda_hand_tcp")).unwrap();
    assert_eq!(model.dof(), 7);
    let expected = bare
        .joint_from_tcp()
        .compose(&Transform::from_xyz_rpy([0.0, 0.0, 0.1], [0.0, 0.0, 0.3]));
    assert!((model.joint_from_tcp().translation - expected.translation).norm() < 1e-15);
    assert!((model.joint_from_tcp().rotation - expected.rotation).norm() < 1e-15);
    assert!((model.total_mass() - bare.total_mass() - 0.05).abs() < 1e-12);
    // The locked fingers are reported with the scenario's notes.
    assert!(
        scenario.notes.iter().any(|n| n.contains("panda_finger_joint1")),
        "{:?}",
        scenario.notes
    );
    // A tip on a DH robot, an unknown key in [tool] and a missing URDF are errors naming them.
    let err = Scenario::from_str("robot = \"ur5e\"\ntip = \"tool0\"\n", "s.toml", examples, "s").unwrap_err();
    assert!(
        err.to_string().contains("s.toml") && err.to_string().contains("tip"),
        "{err}"
    );
    let err = Scenario::from_str("[tool]\nlength = 0.1\n", "s.toml", examples, "s").unwrap_err();
    assert!(err.to_string().contains("length"), "{err}");
    let err = Scenario::from_str("robot = \"urdf/nope.urdf\"\n", "s.toml", examples, "s").unwrap_err();
    assert!(
        err.to_string().contains("robot") && err.to_string().contains("nope.urdf"),
        "{err}"
    );
}
