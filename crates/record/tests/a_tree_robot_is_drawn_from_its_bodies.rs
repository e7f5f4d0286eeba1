//! A run on a URDF robot's own tree (TORO from its exported URDF, `scenarios/wall_lean.yaml`,
//! 0.3 s) recorded with `McapRecorder::create_tree`: composing the `/tf` chain from `world`
//! gives every body's pose as the tree's own forward kinematics (`Tree::body_poses` at the
//! recorded joint positions) to 1e-5 m and 1e-5 rad; the static scene holds one inertia box per
//! body with mass and one box per sole and palm; `/joints` stays empty; a `q` of the wrong
//! length is an error naming the counts.

mod common;

use std::collections::BTreeMap;
use std::path::Path;

use common::{planned, read_back, temp_file};
use mcdcm_record::{McapRecorder, RecordError, RecordOptions, TreeShape};
use mcdcm_sim::{RunOutput, SimOptions, run_tree_with};
use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion};
use serde_json::Value;

fn iso(t: &Value) -> Isometry3<f64> {
    let v = |o: &Value, k: &str| o[k].as_f64().unwrap();
    let (p, r) = (&t["translation"], &t["rotation"]);
    Isometry3::from_parts(
        Translation3::new(v(p, "x"), v(p, "y"), v(p, "z")),
        UnitQuaternion::from_quaternion(Quaternion::new(
            v(r, "w"),
            v(r, "x"),
            v(r, "y"),
            v(r, "z"),
        )),
    )
}

#[test]
fn a_tree_robot_is_drawn_from_its_bodies() {
    let description =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/robots/toro_urdf.yaml");
    let robot = mcdcm_urdf::load_urdf_robot(&description, &[]).expect("TORO's URDF loads");
    let (plan, plan_json) = planned("wall_lean");
    let path = temp_file("tree");
    let shape = TreeShape::of(&robot);
    let n = shape.joint_count();
    assert_eq!(n, 24);
    let mut rec =
        McapRecorder::create_tree(&path, &plan, &plan_json, shape, &RecordOptions::default())
            .expect("recorder");
    // A wrong q is refused.
    let err = rec
        .write_tree(&mcdcm_sim::Sample::default(), &[0.0; 3])
        .unwrap_err();
    assert!(
        matches!(
            err,
            RecordError::JointCount {
                expected: 24,
                got: 3,
                ..
            }
        ),
        "{err}"
    );
    let options = SimOptions {
        settle_time: 0.0,
        ..SimOptions::default()
    };
    let mut recorded: BTreeMap<u64, (Isometry3<f64>, Vec<f64>)> = BTreeMap::new();
    let ticks_wanted = 300;
    let mut ticks = 0;
    let result = run_tree_with(
        plan,
        options,
        &robot,
        mcdcm_plant::TreeWorldSettings::default(),
        RunOutput {
            dir: None,
            keep_samples: false,
        },
        &mut |_, _| {},
        &mut |s, q| {
            ticks += 1;
            if ticks > ticks_wanted {
                return Err("enough".into());
            }
            let base = Isometry3::from_parts(s.base_position.into(), s.torso);
            recorded.insert((s.t * 1e9).round() as u64, (base, q.to_vec()));
            rec.write_tree(s, q).map_err(|e| e.to_string())
        },
    );
    assert!(result.is_err(), "the run ends where the test stops it");
    rec.finish().expect("finish");

    let (_, messages) = read_back(&path);
    assert!(!messages.contains_key("/joints"), "/joints stays empty");
    assert_eq!(messages["/com"].len(), ticks_wanted);
    // Every /tf message: the chain from `world` is the tree's forward kinematics.
    let frames: Vec<String> = std::iter::once("base".to_string())
        .chain(robot.tree.bodies[1..].iter().map(|b| b.link.clone()))
        .collect();
    let tfs = &messages["/tf"];
    assert!(tfs.len() >= 10, "{} /tf messages", tfs.len());
    let mut worst = (0.0f64, 0.0f64);
    for m in tfs {
        let (base, q) = &recorded[&m.log_time];
        let mut world: BTreeMap<String, Isometry3<f64>> = BTreeMap::new();
        world.insert("world".into(), Isometry3::identity());
        for t in m.json["transforms"].as_array().unwrap() {
            let parent = &world[t["parent_frame_id"].as_str().unwrap()];
            let child = parent * iso(t);
            world.insert(t["child_frame_id"].as_str().unwrap().to_string(), child);
        }
        let poses = robot.tree.body_poses(base, q);
        for (k, frame) in frames.iter().enumerate() {
            let got = world
                .get(frame)
                .unwrap_or_else(|| panic!("no frame {frame}"));
            let d = got.inv_mul(&poses[k]);
            worst.0 = worst.0.max(d.translation.vector.norm());
            worst.1 = worst.1.max(d.rotation.angle());
        }
    }
    assert!(worst.0 < 1e-5 && worst.1 < 1e-5, "{worst:?}");
    // The static scene: a box per body with mass, one per end effector.
    let scene = &messages["/scene/static"][0].json;
    let ids: Vec<&str> = scene["entities"]
        .as_array()
        .unwrap()
        .iter()
        .map(|e| e["id"].as_str().unwrap())
        .collect();
    let massive = robot.tree.bodies.iter().filter(|b| b.mass > 0.0).count();
    assert_eq!(
        ids.iter()
            .filter(|i| i.starts_with("robot/contact_"))
            .count(),
        4
    );
    assert_eq!(
        ids.iter()
            .filter(|i| i.starts_with("robot/") && !i.starts_with("robot/contact_"))
            .count(),
        massive
    );
    assert!(ids.contains(&"plan/reference_paths"));
}
