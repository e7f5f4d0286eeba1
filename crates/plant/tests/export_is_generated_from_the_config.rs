//! `mcdcm_plant::export`: every joint, link, motor and contact box of the config is in the files
//! with the config's numbers (a changed mass or armature changes the file), the keyframe is the
//! posture in MuJoCo's qpos order, and bad input is an error naming the field.

use mcdcm_plant::export::{JointRanges, RobotExport, joint_name, to_mjcf, to_urdf};
use mcdcm_plant::{EnvBox, Environment, NUM_JOINTS, PlantConfig, PlantError};
use nalgebra::{UnitQuaternion, Vector3};

fn environment() -> Environment {
    Environment {
        ground_height: Some(0.0),
        boxes: vec![EnvBox {
            center: Vector3::new(0.5, 0.0, 0.4),
            size: Vector3::new(0.2, 0.6, 0.8),
            rotation: UnitQuaternion::identity(),
        }],
        spheres: Vec::new(),
    }
}

#[test]
fn the_files_carry_the_config() {
    let config = PlantConfig::toro();
    let env = environment();
    let posture = config.nominal_posture();
    let ranges = JointRanges::default();
    let export = RobotExport {
        name: "TORO <test> & co",
        config: &config,
        environment: &env,
        posture: &posture,
        ranges: &ranges,
    };
    let mjcf = to_mjcf(&export).expect("mjcf");
    let urdf = to_urdf(&export).expect("urdf");
    assert!(mjcf.contains("model=\"TORO &lt;test&gt; &amp; co\""));
    for j in 0..NUM_JOINTS {
        let name = joint_name(&config, j);
        assert!(mjcf.contains(&format!("<joint name=\"{name}\"")), "{name}");
        assert!(
            mjcf.contains(&format!("<motor name=\"{name}\" joint=\"{name}\"")),
            "{name}"
        );
        assert!(urdf.contains(&format!("<joint name=\"{name}\"")), "{name}");
        assert!(
            urdf.contains(&format!("<link name=\"{name}_link\">")),
            "{name}"
        );
    }
    for limb in ["foot_r", "foot_l", "hand_r", "hand_l"] {
        assert!(mjcf.contains(&format!("<geom name=\"{limb}_sole\" type=\"box\"")));
        assert!(urdf.contains(&format!("<collision name=\"{limb}_sole\">")));
    }
    assert!(
        mjcf.contains("<geom name=\"box_0\" type=\"box\" size=\"0.1 0.3 0.4\" pos=\"0.5 0 0.4\"")
    );
    assert!(mjcf.contains("<freejoint name=\"base\"/>"));
    // The keyframe: base position, quaternion w x y z, then the 24 joints in order.
    let key = mjcf
        .split("<key name=\"init\" qpos=\"")
        .nth(1)
        .and_then(|s| s.split('"').next())
        .expect("keyframe");
    let values: Vec<f64> = key.split(' ').map(|v| v.parse().expect("number")).collect();
    assert_eq!(values.len(), 7 + NUM_JOINTS);
    assert_eq!(values[..7], [0.03, 0.0, 0.9, 1.0, 0.0, 0.0, 0.0]);
    assert_eq!(values[7..], posture.q);

    // Generated from the config: a changed mass and armature change the files.
    let mut heavier = config.clone();
    heavier.limbs[1].links[1].mass = 4.25;
    heavier.armature_revolute = 0.0625;
    let export2 = RobotExport {
        config: &heavier,
        ..export
    };
    let (mjcf2, urdf2) = (to_mjcf(&export2).unwrap(), to_urdf(&export2).unwrap());
    assert!(mjcf2.contains("mass=\"4.25\"") && !mjcf.contains("mass=\"4.25\""));
    assert!(mjcf2.contains("armature=\"0.0625\"") && !mjcf.contains("armature=\"0.0625\""));
    assert!(urdf2.contains("<mass value=\"4.25\"/>"));
}

#[test]
fn bad_input_is_an_error_naming_it() {
    let config = PlantConfig::toro();
    let env = environment();
    let posture = config.nominal_posture();
    let ranges = JointRanges::default();
    let export = RobotExport {
        name: "TORO",
        config: &config,
        environment: &env,
        posture: &posture,
        ranges: &ranges,
    };
    let mut bad = config.clone();
    bad.limbs[2].links[3].mass = -1.0;
    let e = to_mjcf(&RobotExport {
        config: &bad,
        ..export
    })
    .unwrap_err();
    assert!(e.to_string().contains("limbs[2].links[3].mass"), "{e}");

    let mut nan_posture = posture.clone();
    nan_posture.q[5] = f64::NAN;
    let e = to_urdf(&RobotExport {
        posture: &nan_posture,
        ..export
    })
    .unwrap_err();
    assert!(
        matches!(e, PlantError::NonFiniteInput { joint: 5, .. }),
        "{e}"
    );

    let mut inverted = ranges.clone();
    inverted.lower[2] = 1.0;
    inverted.upper[2] = 0.5;
    let e = to_mjcf(&RobotExport {
        ranges: &inverted,
        ..export
    })
    .unwrap_err();
    assert!(e.to_string().contains("foot_r_d"), "{e}");

    let mut bad_env = env.clone();
    bad_env.boxes[0].size.x = 0.0;
    let e = to_mjcf(&RobotExport {
        environment: &bad_env,
        ..export
    })
    .unwrap_err();
    assert!(e.to_string().contains("box"), "{e}");
}
