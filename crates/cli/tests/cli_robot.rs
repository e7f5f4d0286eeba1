//! `mcdcm robot` end to end on a URDF written here (a trunk and four two-joint limbs): the table
//! names the tree, the mass and each limb; the dynamics JSON has the asked number of samples;
//! a bad description or URDF is exit 1 with the file and the field or line, and nothing is
//! written. (G1, Talos, TORO and iCub against Pinocchio: tests/fmu/test_urdf_robots.py.)

mod common;

use common::{mcdcm, scratch};

fn four_limbs() -> String {
    let mut s = String::from(
        r#"<robot name="four"><link name="trunk"><inertial><mass value="10"/><inertia ixx="0.3" ixy="0" ixz="0" iyy="0.3" iyz="0" izz="0.2"/></inertial></link>"#,
    );
    for (limb, y, z) in [
        ("foot_r", -0.1, -0.2),
        ("foot_l", 0.1, -0.2),
        ("hand_r", -0.2, 0.3),
        ("hand_l", 0.2, 0.3),
    ] {
        let mut parent = "trunk".to_string();
        for k in 1..=2 {
            let link = format!("{limb}_{k}");
            s += &format!(
                r#"<link name="{link}"><inertial><origin xyz="0 0 -0.15"/><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.002"/></inertial></link>
<joint name="{link}" type="revolute"><parent link="{parent}"/><child link="{link}"/><origin xyz="0 {y} {z}"/><axis xyz="0 1 0"/><limit lower="-2" upper="2" effort="100" velocity="5"/></joint>"#
            );
            parent = link;
        }
    }
    s + "</robot>"
}

fn description(urdf: &str) -> String {
    let mut s = format!("name: Four\nurdf: {urdf}\nbase_link: trunk\nend_effectors:\n");
    for limb in ["foot_r", "foot_l", "hand_r", "hand_l"] {
        s += &format!(
            "  {limb}: {{link: {limb}_2, contact_frame: {{xyz: [0, 0, -0.3]}}, mu: 0.5, fz_min: 5, fz_max: 300, tau_z_max: 2, cop_min: [-0.05, -0.03], cop_max: [0.1, 0.03]}}\n"
        );
    }
    s
}

#[test]
fn a_description_prints_its_tree_and_writes_the_dynamics() {
    let dir = scratch("robot-ok");
    std::fs::create_dir_all(dir.join("pkg")).unwrap();
    std::fs::write(dir.join("pkg/four.urdf"), four_limbs()).unwrap();
    let yaml = dir.join("four.yaml");
    std::fs::write(&yaml, description("package://pkg/four.urdf")).unwrap();
    let json = dir.join("d.json");
    let out = mcdcm(&[
        "robot",
        yaml.to_str().unwrap(),
        "--robot-path",
        dir.to_str().unwrap(),
        "--dynamics-json",
        json.to_str().unwrap(),
        "--dynamics-samples",
        "7",
    ]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        stdout.contains("9 bodies below the base \"trunk\": 8 movable joints (8 revolute"),
        "{stdout}"
    );
    assert!(stdout.contains("mass      18.000 kg"), "{stdout}");
    for limb in ["foot_r", "foot_l", "hand_r", "hand_l"] {
        let row = stdout.lines().find(|l| l.starts_with(limb)).expect(limb);
        assert!(
            row.contains(&format!("{limb}_2")) && row.split_whitespace().nth(2) == Some("2"),
            "{row}"
        );
    }
    assert!(
        stdout.contains("posture-controlled joints (in no limb's chain): 0"),
        "{stdout}"
    );
    let d: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert_eq!(d["format"], "mcdcm robot dynamics 1");
    assert_eq!(d["samples"].as_array().unwrap().len(), 7);
    assert_eq!(
        d["samples"][0]["mass_matrix_full"]
            .as_array()
            .unwrap()
            .len(),
        14
    );
}

#[test]
fn bad_input_is_exit_1_with_its_place_and_writes_nothing() {
    let dir = scratch("robot-bad");
    std::fs::write(dir.join("four.urdf"), four_limbs()).unwrap();
    std::fs::write(
        dir.join("broken.urdf"),
        four_limbs().replacen(r#"<mass value="1"/>"#, r#"<mass value="1 2"/>"#, 1),
    )
    .unwrap();
    let json = dir.join("d.json");
    let cases = [
        (
            description("four.urdf").replace("link: hand_l_2", "link: hand_l_9"),
            "end_effectors.hand_l.link: \"hand_l_9\" is not a link",
        ),
        (
            description("four.urdf").replacen("mu: 0.5", "mu: .nan", 1),
            "end_effectors.foot_r.mu: must be finite",
        ),
        (description("gone.urdf"), "urdf: \"gone.urdf\" not found"),
        (description("broken.urdf"), "broken.urdf:1:"),
    ];
    for (text, expected) in cases {
        let yaml = dir.join("r.yaml");
        std::fs::write(&yaml, &text).unwrap();
        let out = mcdcm(&[
            "robot",
            yaml.to_str().unwrap(),
            "--dynamics-json",
            json.to_str().unwrap(),
        ]);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{expected}: {stderr}");
        assert!(stderr.contains(expected), "{expected}: {stderr}");
        assert!(
            !json.exists() && !dir.join("d.json.partial").exists(),
            "{expected}: a file was written"
        );
    }
    let out = mcdcm(&[
        "robot",
        dir.join("four.urdf").to_str().unwrap(),
        "--base-link",
        "foot_r_1",
    ]);
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("which is not `floating`"));
    // An input is not overwritten.
    let out = mcdcm(&[
        "robot",
        dir.join("four.urdf").to_str().unwrap(),
        "--dynamics-json",
        dir.join("four.urdf").to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("is an input of this command"));
}
