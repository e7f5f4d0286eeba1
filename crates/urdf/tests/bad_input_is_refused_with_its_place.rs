//! Bad URDFs and robot descriptions are refused with the file, the line and column or the field,
//! and what is wrong; nothing is built from them.

mod common;

use std::path::{Path, PathBuf};

use common::SMALL;
use mcdcm_urdf::{
    DescriptionError, Tree, UrdfError, UrdfErrorKind, load_urdf_robot, locate_urdf, parse_urdf,
};

fn urdf_error(text: &str) -> UrdfError {
    parse_urdf(text, Path::new("bad.urdf")).expect_err("must be refused")
}

/// `SMALL` with `from` replaced by `to` (exactly once).
fn edited(from: &str, to: &str) -> String {
    assert_eq!(SMALL.matches(from).count(), 1, "{from}");
    SMALL.replace(from, to)
}

/// The 1-based line of the first occurrence of `needle` in `text`.
fn line_of(text: &str, needle: &str) -> u32 {
    text[..text.find(needle).unwrap()].matches('\n').count() as u32 + 1
}

#[test]
fn a_bad_number_names_its_line_element_and_attribute() {
    let text = edited(r#"<mass value="3"/>"#, r#"<mass value="three"/>"#);
    let e = urdf_error(&text);
    assert_eq!(e.line, Some(line_of(&text, "three")));
    assert!(
        matches!(
            e.kind,
            UrdfErrorKind::BadNumber {
                attribute: "value",
                ..
            }
        ),
        "{e:?}"
    );
    let msg = e.to_string();
    assert!(
        msg.starts_with(&format!("bad.urdf:{}:", line_of(&text, "three"))),
        "{msg}"
    );
    assert!(
        msg.contains("link \"thigh\" inertial mass") && msg.contains("\"three\""),
        "{msg}"
    );
}

#[test]
fn a_missing_attribute_and_a_missing_limit_are_named() {
    let text = edited(r#"<mass value="2"/>"#, "<mass/>");
    let msg = urdf_error(&text).to_string();
    assert!(msg.contains("has no attribute `value`"), "{msg}");
    let text = edited(
        r#"<limit lower="-0.1" upper="0.2" effort="500" velocity="1"/>"#,
        "",
    );
    let e = urdf_error(&text);
    assert_eq!(e.line, Some(line_of(&text, r#"<joint name="knee""#)));
    assert!(
        e.to_string()
            .contains("joint \"knee\" (prismatic): has no <limit>"),
        "{e}"
    );
}

#[test]
fn unknown_links_duplicates_and_types_are_refused() {
    let e = urdf_error(&edited(
        r#"<child link="wrist"/>"#,
        r#"<child link="wirst"/>"#,
    ));
    assert!(
        e.to_string()
            .contains("joint \"wrist_joint\": no link named \"wirst\""),
        "{e}"
    );
    let e = urdf_error(&edited(r#"<link name="sole"/>"#, r#"<link name="arm"/>"#));
    assert!(
        matches!(e.kind, UrdfErrorKind::Duplicate { what: "link", .. }),
        "{e:?}"
    );
    let e = urdf_error(&edited(
        r#"name="ankle" type="continuous""#,
        r#"name="ankle" type="planar""#,
    ));
    assert!(
        matches!(e.kind, UrdfErrorKind::UnknownJointType { .. }),
        "{e:?}"
    );
    let e = urdf_error("<robot><link name=\"a\"></robot>");
    assert!(
        matches!(e.kind, UrdfErrorKind::Xml { .. }) && e.line == Some(1),
        "{e:?}"
    );
    let e = urdf_error("<sdf/>");
    assert!(matches!(e.kind, UrdfErrorKind::NotARobot { .. }), "{e:?}");
}

#[test]
fn impossible_mass_properties_and_axes_are_refused() {
    let e = urdf_error(&edited(r#"<mass value="0.8"/>"#, r#"<mass value="-0.8"/>"#));
    assert!(e.to_string().contains("mass -0.8 kg is negative"), "{e}");
    // Principal moments 0.05, 0.05, 0.2: the third exceeds the sum of the others.
    let e = urdf_error(&edited(
        r#"<inertia ixx="0.03" ixy="0" ixz="0.001" iyy="0.03" iyz="0" izz="0.006"/>"#,
        r#"<inertia ixx="0.03" ixy="0" ixz="0" iyy="0.03" iyz="0" izz="0.2"/>"#,
    ));
    assert!(e.to_string().contains("are no rigid body's"), "{e}");
    let e = urdf_error(&edited(r#"<axis xyz="0 0 1"/>"#, r#"<axis xyz="0 0 0"/>"#));
    assert!(
        e.to_string()
            .contains("joint \"wrist_joint\": axis has zero length"),
        "{e}"
    );
}

#[test]
fn a_tree_needs_one_parent_per_link_and_a_base_that_floats() {
    // The foot given a second parent.
    let text = edited(
        r#"<joint name="wrist_joint" type="revolute">
    <parent link="arm"/>
    <child link="wrist"/>"#,
        r#"<joint name="wrist_joint" type="revolute">
    <parent link="arm"/>
    <child link="foot"/>"#,
    );
    let urdf = parse_urdf(&text, Path::new("bad.urdf")).unwrap();
    let e = Tree::new(&urdf, None, &[]).expect_err("two parents");
    assert!(
        e.to_string()
            .contains("is the child of joints \"ankle\" and \"wrist_joint\""),
        "{e}"
    );
    let urdf = parse_urdf(SMALL, Path::new("small.urdf")).unwrap();
    let e = Tree::new(&urdf, Some("thigh"), &[]).expect_err("thigh hangs from a revolute joint");
    assert!(matches!(e.kind, UrdfErrorKind::BadBase { .. }), "{e:?}");
    assert!(e.to_string().contains("not `floating`"), "{e}");
    let e = Tree::new(&urdf, Some("nope"), &[]).expect_err("no such link");
    assert!(
        e.to_string()
            .contains("base link \"nope\": the file has no such link"),
        "{e}"
    );
    let e = Tree::new(&urdf, None, &[("neck".into(), 0.0)]).expect_err("fixed");
    assert!(matches!(e.kind, UrdfErrorKind::BadLock { .. }), "{e:?}");
    let e = Tree::new(&urdf, None, &[("hip".into(), 2.0)]).expect_err("outside its limits");
    assert!(
        e.to_string().contains("outside its limits [-1.5, 1.5]"),
        "{e}"
    );
}

/// A trunk with four two-joint limbs (`<limb>_1`, `<limb>_2` revolute about y, then a fixed
/// `<limb>_tip`).
fn four_limbs() -> String {
    mcdcm_testkit::four_limb_urdf("0 1 0", true)
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("mcdcm-urdf-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("small.urdf"), SMALL).unwrap();
    std::fs::write(dir.join("four.urdf"), four_limbs()).unwrap();
    dir
}

const DESCRIPTION: &str = "name: Four
urdf: four.urdf
base_link: trunk
nominal_posture_deg: {foot_r_2: 10}
end_effectors:
  foot_r: {link: foot_r_tip, contact_frame: {xyz: [0, 0, 0]}, mu: 0.5, fz_min: 5, fz_max: 300, tau_z_max: 2, cop_min: [-0.05, -0.03], cop_max: [0.1, 0.03]}
  foot_l: {link: foot_l_tip, contact_frame: {xyz: [0, 0, -0.05]}, mu: 0.5, fz_min: 5, fz_max: 300, tau_z_max: 2, cop_min: [-0.05, -0.03], cop_max: [0.1, 0.03]}
  hand_r: {link: hand_r_2, contact_frame: {rpy_deg: [0, -90, 0]}, mu: 0.5, fz_min: 1, fz_max: 30, tau_z_max: 1, cop_min: [-0.01, -0.01], cop_max: [0.01, 0.01]}
  hand_l: {link: hand_l_tip, contact_frame: {}, mu: 0.5, fz_min: 1, fz_max: 30, tau_z_max: 1, cop_min: [-0.01, -0.01], cop_max: [0.01, 0.01]}
";

fn load(dir: &Path, text: &str) -> Result<mcdcm_urdf::UrdfRobot, DescriptionError> {
    let path = dir.join("robot.yaml");
    std::fs::write(&path, text).unwrap();
    load_urdf_robot(&path, &[])
}

#[test]
fn a_description_loads_with_its_chains_and_posture() {
    let dir = scratch("good");
    let robot = load(&dir, DESCRIPTION).unwrap();
    assert_eq!(robot.tree.joint_count(), 8);
    assert_eq!(robot.tree.merged.len(), 4);
    let k = robot.tree.bodies[1..]
        .iter()
        .position(|b| b.joint.as_ref().unwrap().name == "foot_r_2")
        .unwrap();
    assert!((robot.nominal[k] - 10f64.to_radians()).abs() < 1e-15);
    let chains: Vec<usize> = robot.end_effectors.iter().map(|e| e.chain.len()).collect();
    assert_eq!(chains, [2, 2, 2, 2]);
    assert!(robot.end_effectors.iter().all(|e| e.root == 0));
    let text = DESCRIPTION.replace(
        "link: foot_r_tip,",
        "link: foot_r_tip, root_joint: foot_r_2,",
    );
    let robot = load(&dir, &text).unwrap();
    assert_eq!(robot.end_effectors[0].root, 1);
    // A base link whose axes are not the body's: body_frame turns them (here half a turn about
    // z), and the derived model is then in the body's axes.
    let turned = DESCRIPTION.replace(
        "base_link: trunk\n",
        "base_link: trunk\nbody_frame: {rpy_deg: [0, 0, 180]}\n",
    );
    let robot = load(&dir, &turned).unwrap();
    let half_turn = nalgebra::UnitQuaternion::from_euler_angles(0.0, 0.0, std::f64::consts::PI);
    assert!(robot.upright.rotation.angle_to(&half_turn.inverse()) < 1e-12);
    let plain =
        mcdcm_urdf::derive_planning_model(&load(&dir, DESCRIPTION).unwrap(), &Default::default());
    let model = mcdcm_urdf::derive_planning_model(&robot, &Default::default());
    let (a, b) = (plain.limbs[0].joint_offset, model.limbs[0].joint_offset);
    assert!(
        (a.x + b.x).abs() < 1e-12 && (a.y + b.y).abs() < 1e-12 && (a.z - b.z).abs() < 1e-12,
        "{a} vs {b}"
    );
    // The tip is 0.3 m below the second joint: its contact frame sits in that body.
    let e = &robot.end_effectors[0];
    assert!(
        (e.placement.translation.vector - nalgebra::Vector3::new(0.0, 0.0, -0.3)).norm() < 1e-15
    );
}

#[test]
fn two_limbs_on_one_chain_are_refused() {
    let dir = scratch("shared");
    let text = DESCRIPTION.replace("link: foot_l_tip,", "link: foot_r_2,");
    let e = load(&dir, &text).unwrap_err().to_string();
    assert!(e.contains("end_effectors.foot_r.link: \"foot_r_tip\" has no joint of its own: every joint above it is also foot_l's"), "{e}");
}

#[test]
fn a_bad_description_names_its_field_or_line() {
    let dir = scratch("bad");
    let cases: [(&str, &str, &str); 8] = [
        (
            "link: foot_r_tip,",
            "link: soul,",
            "end_effectors.foot_r.link: \"soul\" is not a link",
        ),
        (
            "mu: 0.5, fz_min: 5, fz_max: 300, tau_z_max: 2, cop_min: [-0.05, -0.03], cop_max: [0.1, 0.03]}\n  foot_l",
            "mu: -1, fz_min: 5, fz_max: 300, tau_z_max: 2, cop_min: [-0.05, -0.03], cop_max: [0.1, 0.03]}\n  foot_l",
            "end_effectors.foot_r.mu: must be within",
        ),
        (
            "{foot_r_2: 10}",
            "{foot_r_2: 130}",
            "nominal_posture_deg.foot_r_2: 2.26",
        ),
        (
            "{foot_r_2: 10}",
            "{foot_r_3: 10}",
            "nominal_posture_deg.foot_r_3: is not a movable, unlocked joint",
        ),
        (
            "base_link: trunk",
            "base_link: foot_r_1",
            "base link \"foot_r_1\"",
        ),
        (
            "urdf: four.urdf",
            "urdf: big.urdf",
            "urdf: \"big.urdf\" not found; tried",
        ),
        (
            "name: Four",
            "name: Four\nmass: 3",
            "robot.yaml:2:1: unknown field `mass`",
        ),
        (
            "link: foot_r_tip,",
            "link: foot_r_tip, root_joint: hand_r_1,",
            "end_effectors.foot_r.root_joint: \"hand_r_1\" is not one of the limb's own joints",
        ),
    ];
    for (from, to, expected) in cases {
        assert_eq!(DESCRIPTION.matches(from).count(), 1, "{from}");
        let e = load(&dir, &DESCRIPTION.replace(from, to)).expect_err(to);
        let msg = e.to_string();
        assert!(msg.contains(expected), "{to}: {msg}");
        assert!(
            msg.contains("robot.yaml") || msg.contains("four.urdf"),
            "{msg}"
        );
    }
    let e = load(&dir, &DESCRIPTION.replace("  hand_l: {link: hand_l_tip, contact_frame: {}, mu: 0.5, fz_min: 1, fz_max: 30, tau_z_max: 1, cop_min: [-0.01, -0.01], cop_max: [0.01, 0.01]}\n", "")).unwrap_err();
    assert!(
        e.to_string().contains("end_effectors.hand_l: is missing"),
        "{e}"
    );
}

#[test]
fn package_urdfs_are_found_under_the_search_roots_in_order() {
    let a = scratch("root-a");
    let b = scratch("root-b");
    std::fs::create_dir_all(b.join("pkg")).unwrap();
    std::fs::write(b.join("pkg/small.urdf"), SMALL).unwrap();
    let description = a.join("robot.yaml");
    let found = locate_urdf(
        "package://pkg/small.urdf",
        &description,
        &[a.clone(), b.clone()],
    )
    .unwrap();
    assert_eq!(found, b.join("pkg/small.urdf"));
    let tried = locate_urdf(
        "package://pkg/none.urdf",
        &description,
        &[a.clone(), b.clone()],
    )
    .unwrap_err();
    assert_eq!(tried, [a.join("pkg/none.urdf"), b.join("pkg/none.urdf")]);
    // A plain path: beside the description first.
    assert_eq!(
        locate_urdf("small.urdf", &description, &[b]).unwrap(),
        a.join("small.urdf")
    );
}
