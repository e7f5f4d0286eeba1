//! The signal channels hold the samples' f64 values exactly (shortest round-trip decimal
//! form), and the drawing channels within f32 precision: the base transform exactly, link
//! frames to 1e-6 m of `limb_link_frames`, force arrows of length 1 mm/N × |f|.

mod common;

use common::{RUN_TIME, read_back, record};
use mcdcm_plant::{PlantConfig, limb_link_frames};
use mcdcm_record::RecordOptions;
use serde_json::Value;

fn vec3(v: &Value) -> [f64; 3] {
    [
        v["x"].as_f64().unwrap(),
        v["y"].as_f64().unwrap(),
        v["z"].as_f64().unwrap(),
    ]
}

#[test]
fn values_read_back_equal_the_samples() {
    let rec = record("values", RUN_TIME, &RecordOptions::default());
    let (_, messages) = read_back(&rec.path);
    let config = PlantConfig::toro();
    let limbs = ["foot_r", "foot_l", "hand_r", "hand_l"];
    for (k, s) in rec.samples.iter().enumerate() {
        let com = &messages["/com"][k].json;
        assert_eq!(com["t"].as_f64().unwrap(), s.t);
        assert_eq!(vec3(&com["com"]), <[f64; 3]>::from(s.com), "com[{k}]");
        assert_eq!(vec3(&com["com_ref"]), <[f64; 3]>::from(s.com_ref));
        assert_eq!(vec3(&com["com_vel"]), <[f64; 3]>::from(s.com_vel));
        let dcm = &messages["/dcm"][k].json;
        assert_eq!(vec3(&dcm["dcm"]), <[f64; 3]>::from(s.dcm));
        assert_eq!(vec3(&dcm["dcm_ref"]), <[f64; 3]>::from(s.dcm_ref));
        let vrp = &messages["/vrp"][k].json;
        assert_eq!(vec3(&vrp["vrp"]), <[f64; 3]>::from(s.vrp));
        let w = &messages["/contact_wrenches"][k].json;
        let j = &messages["/joints"][k].json;
        for (l, name) in limbs.iter().enumerate() {
            let limb = &w[name];
            assert_eq!(
                limb["force"]["z"].as_f64().unwrap(),
                s.wrench[l][2],
                "{name} fz"
            );
            assert_eq!(limb["torque"]["x"].as_f64().unwrap(), s.wrench[l][3]);
            assert_eq!(limb["force_cmd"]["x"].as_f64().unwrap(), s.wrench_cmd[l][0]);
            assert_eq!(limb["normal_force"].as_f64().unwrap(), s.normal_force[l]);
            assert_eq!(limb["planned_contact"], s.planned_contact[l]);
            assert_eq!(limb["measured_contact"], s.measured_contact[l]);
            for (i, joint) in mcdcm_record::JOINT_NAMES.iter().enumerate() {
                assert_eq!(j[name]["q"][joint].as_f64().unwrap(), s.q[6 * l + i]);
                assert_eq!(j[name]["tau"][joint].as_f64().unwrap(), s.tau[6 * l + i]);
            }
        }
        let st = &messages["/stance"][k].json;
        assert_eq!(st["stance"].as_u64().unwrap() as usize, s.stance);
        assert_eq!(st["torso_tilt"].as_f64().unwrap(), s.torso_tilt);
        assert_eq!(st["w_div"].as_f64().unwrap(), s.w_div);

        let tf = messages["/tf"][k].json["transforms"]
            .as_array()
            .unwrap()
            .clone();
        assert_eq!(tf[0]["parent_frame_id"], "world");
        assert_eq!(tf[0]["child_frame_id"], "base");
        assert_eq!(
            vec3(&tf[0]["translation"]),
            <[f64; 3]>::from(s.base_position)
        );
        assert_eq!(tf[0]["rotation"]["w"].as_f64().unwrap(), s.torso.w);
        // hand_r (limb 2): composing the chain base → alpha → … → gamma3 gives the
        // end-effector frame of limb_link_frames, to the 1e-6 rounding of each link.
        let q: [f64; 6] = std::array::from_fn(|i| s.q[12 + i]);
        let frames = limb_link_frames(&config.limbs[2], q);
        let mut pose = nalgebra::Isometry3::identity();
        for joint in mcdcm_record::JOINT_NAMES {
            let id = format!("hand_r/{joint}");
            let t = tf
                .iter()
                .find(|t| t["child_frame_id"] == id.as_str())
                .unwrap();
            let [x, y, z] = vec3(&t["translation"]);
            let r = &t["rotation"];
            let q = nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(
                r["w"].as_f64().unwrap(),
                r["x"].as_f64().unwrap(),
                r["y"].as_f64().unwrap(),
                r["z"].as_f64().unwrap(),
            ));
            pose *= nalgebra::Isometry3::from_parts(nalgebra::Translation3::new(x, y, z), q);
        }
        let err = (pose.translation.vector - frames[5].translation.vector).norm();
        assert!(err < 1e-5, "chain error {err} m");
        assert!(pose.rotation.angle_to(&frames[5].rotation) < 1e-5);
    }
    // A force arrow: the last sample's right-foot measured force, 1 mm/N.
    let s = rec.samples.last().unwrap();
    let arrows = &messages["/scene"].last().unwrap().json["entities"][1]["arrows"];
    let first = &arrows[0];
    let len = first["shaft_length"].as_f64().unwrap() + first["head_length"].as_f64().unwrap();
    let f = s.wrench[0].fixed_rows::<3>(0).norm();
    assert!((len - 1e-3 * f).abs() < 1e-5, "arrow {len} m for {f} N");
    let tail = vec3(&first["pose"]["position"]);
    for i in 0..3 {
        assert!((tail[i] - s.ee_position[0][i]).abs() < 1e-6);
    }
}
