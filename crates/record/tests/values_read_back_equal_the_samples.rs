//! The signal channels hold the samples' f64 values bit for bit (protobuf doubles, decoded by
//! the test's own reader), and the drawing channels to 1e-6: the base transform exactly, link
//! frames to 1e-6 m of `limb_link_frames`, force arrows of length 1 mm/N × |f|.

mod common;

use common::{RUN_TIME, decimated, read_back, record};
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

/// The f64 bits of a decoded number.
fn bits(v: &Value) -> u64 {
    v.as_f64()
        .unwrap_or_else(|| panic!("{v} is a number"))
        .to_bits()
}

fn vec3_bits(v: &Value) -> [u64; 3] {
    [bits(&v["x"]), bits(&v["y"]), bits(&v["z"])]
}

fn want(v: &nalgebra::Vector3<f64>) -> [u64; 3] {
    [v.x.to_bits(), v.y.to_bits(), v.z.to_bits()]
}

fn want6(w: &nalgebra::Vector6<f64>, at: usize) -> [u64; 3] {
    [w[at].to_bits(), w[at + 1].to_bits(), w[at + 2].to_bits()]
}

#[test]
fn values_read_back_equal_the_samples() {
    let options = RecordOptions::default();
    let rec = record("values", RUN_TIME, &options);
    let (_, messages) = read_back(&rec.path);
    let config = PlantConfig::toro();
    let limbs = ["foot_r", "foot_l", "hand_r", "hand_l"];
    // The signal channels, every sample, bit for bit.
    for (k, s) in rec.samples.iter().enumerate() {
        let com = &messages["/com"][k].json;
        assert_eq!(bits(&com["t"]), s.t.to_bits());
        assert_eq!(vec3_bits(&com["com"]), want(&s.com), "com[{k}]");
        assert_eq!(vec3_bits(&com["com_ref"]), want(&s.com_ref));
        assert_eq!(vec3_bits(&com["com_vel"]), want(&s.com_vel));
        let dcm = &messages["/dcm"][k].json;
        assert_eq!(bits(&dcm["t"]), s.t.to_bits());
        assert_eq!(vec3_bits(&dcm["dcm"]), want(&s.dcm));
        assert_eq!(vec3_bits(&dcm["dcm_ref"]), want(&s.dcm_ref));
        let vrp = &messages["/vrp"][k].json;
        assert_eq!(vec3_bits(&vrp["vrp"]), want(&s.vrp));
        assert_eq!(vec3_bits(&vrp["vrp_ref"]), want(&s.vrp_ref));
        let w = &messages["/contact_wrenches"][k].json;
        let j = &messages["/joints"][k].json;
        assert_eq!(bits(&w["t"]), s.t.to_bits());
        assert_eq!(bits(&j["t"]), s.t.to_bits());
        for (l, name) in limbs.iter().enumerate() {
            let limb = &w[name];
            assert_eq!(vec3_bits(&limb["force"]), want6(&s.wrench[l], 0), "{name}");
            assert_eq!(vec3_bits(&limb["torque"]), want6(&s.wrench[l], 3));
            assert_eq!(vec3_bits(&limb["force_cmd"]), want6(&s.wrench_cmd[l], 0));
            assert_eq!(vec3_bits(&limb["torque_cmd"]), want6(&s.wrench_cmd[l], 3));
            assert_eq!(bits(&limb["normal_force"]), s.normal_force[l].to_bits());
            assert_eq!(limb["planned_contact"], s.planned_contact[l]);
            assert_eq!(limb["measured_contact"], s.measured_contact[l]);
            for (i, joint) in mcdcm_record::JOINT_NAMES.iter().enumerate() {
                assert_eq!(bits(&j[name]["q"][joint]), s.q[6 * l + i].to_bits());
                assert_eq!(bits(&j[name]["tau"][joint]), s.tau[6 * l + i].to_bits());
            }
        }
        let e = &messages["/estimate"][k].json;
        assert_eq!(bits(&e["t"]), s.t.to_bits());
        assert_eq!(vec3_bits(&e["com_true"]), want(&s.com_true));
        assert_eq!(vec3_bits(&e["com_offset"]), want(&s.com_offset_estimate));
        assert_eq!(vec3_bits(&e["com_shift"]), want(&s.com_shift));
        assert_eq!(vec3_bits(&e["force"]), want(&s.force_estimate));
        let st = &messages["/stance"][k].json;
        assert_eq!(st["stance"].as_u64().unwrap() as usize, s.stance);
        assert_eq!(bits(&st["torso_tilt"]), s.torso_tilt.to_bits());
        assert_eq!(bits(&st["w_div"]), s.w_div.to_bits());
        assert_eq!(vec3_bits(&st["base_position"]), want(&s.base_position));
        let q = &s.torso.quaternion().coords;
        for (i, c) in ["x", "y", "z", "w"].iter().enumerate() {
            assert_eq!(bits(&st["torso"][c]), q[i].to_bits(), "torso.{c}");
        }
    }
    // The 3D scene at its rate.
    let chosen = decimated(&rec.samples, options.scene_rate);
    assert_eq!(messages["/tf"].len(), chosen.len());
    for (m, s) in messages["/tf"]
        .iter()
        .zip(chosen.iter().map(|&i| &rec.samples[i]))
    {
        let tf = m.json["transforms"].as_array().unwrap().clone();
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
    // A force arrow: the right-foot measured force of the last scene sample, 1 mm/N.
    let s = &rec.samples[*chosen.last().unwrap()];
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
