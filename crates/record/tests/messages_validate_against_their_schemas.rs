//! Every message of a 1 s wall_lean recording is valid against the schema its channel carries:
//! on the JSON channels against the JSON Schema (each schema itself a valid JSON Schema), on the
//! protobuf channels against the FileDescriptorSet (parsed and applied by the test's own
//! decoder, `common/protobuf.rs`: every declared field once, with its wire type, nothing else;
//! every message type a field names is in the set). The scene has what Foxglove's 3D panel
//! needs: entities with id, frame_id, timestamp, lifetime 0 and primitives with pose, size and
//! colour, in frames that `/tf` publishes.

mod common;

use std::collections::BTreeSet;

use common::{RUN_TIME, decimated, read_back, record};
use mcdcm_record::RecordOptions;

#[test]
fn messages_validate_against_their_schemas() {
    let options = RecordOptions::default();
    let rec = record("validate", RUN_TIME, &options);
    let (channels, messages) = read_back(&rec.path);
    for (topic, info) in &channels {
        if let Some(d) = &info.descriptors {
            // Each message was decoded against the set in read_back (a failure panics there).
            for (name, fields) in &d.messages {
                assert!(!fields.is_empty(), "{name} has fields");
                for f in fields {
                    assert_eq!(f.label, 1, "{name}.{}: singular", f.name);
                    if f.ty == 11 {
                        let t = f.type_name.as_deref().expect("type name");
                        assert!(
                            d.messages.contains_key(&t[1..]),
                            "{name}.{}: {t} resolves",
                            f.name
                        );
                    } else {
                        assert!(
                            [1, 4, 8].contains(&f.ty),
                            "{name}.{}: type {}",
                            f.name,
                            f.ty
                        );
                    }
                }
            }
            assert_eq!(messages[topic].len(), rec.samples.len(), "{topic}");
            continue;
        }
        jsonschema::meta::validate(&info.schema)
            .unwrap_or_else(|e| panic!("{topic}: schema is not a valid JSON Schema: {e}"));
        let validator = jsonschema::validator_for(&info.schema).expect("schema compiles");
        for (k, m) in messages[topic].iter().enumerate() {
            if let Err(e) = validator.validate(&m.json) {
                panic!(
                    "{topic}[{k}] does not validate: {e} at {}",
                    e.instance_path()
                );
            }
        }
    }

    // Frames: world → base → every link frame, each child once per message.
    let tf = &messages["/tf"][0].json["transforms"];
    let children: BTreeSet<&str> = tf
        .as_array()
        .expect("transforms")
        .iter()
        .map(|t| t["child_frame_id"].as_str().expect("child"))
        .collect();
    assert_eq!(children.len(), 1 + 24);
    assert!(children.contains("base") && children.contains("foot_r/alpha"));
    let parent = |child: &str| {
        tf.as_array()
            .unwrap()
            .iter()
            .find(|t| t["child_frame_id"] == child)
            .unwrap()["parent_frame_id"]
            .as_str()
            .unwrap()
            .to_string()
    };
    assert_eq!(parent("base"), "world");
    assert_eq!(parent("foot_r/alpha"), "base");
    assert_eq!(parent("foot_r/d"), "foot_r/beta");
    assert_eq!(parent("hand_l/gamma3"), "hand_l/gamma2");
    assert!(children.contains("hand_l/gamma3"));

    // The static scene: environment, torso and links, the planned paths; every entity
    // permanent and in a known frame; link entities follow their frames.
    let scene = &messages["/scene/static"][0].json;
    let entities = scene["entities"].as_array().expect("entities");
    let ids: BTreeSet<&str> = entities.iter().map(|e| e["id"].as_str().unwrap()).collect();
    for id in [
        "env/0/ground",
        "env/1/wall",
        "robot/torso",
        "robot/foot_r/beta",
        "robot/foot_r/d",
        "robot/foot_r/gamma3",
        "robot/hand_l/alpha",
        "plan/reference_paths",
    ] {
        assert!(ids.contains(id), "static scene has {id}: {ids:?}");
    }
    for e in entities {
        let frame = e["frame_id"].as_str().unwrap();
        assert!(
            frame == "world" || children.contains(frame),
            "{}: frame {frame} is on /tf",
            e["id"]
        );
        assert_eq!(e["lifetime"], serde_json::json!({"sec": 0, "nsec": 0}));
        assert_eq!(e["frame_locked"], frame != "world", "{}", e["id"]);
        let prims: usize = ["arrows", "cubes", "spheres", "lines"]
            .iter()
            .map(|k| e[k].as_array().unwrap().len())
            .sum();
        assert!(prims > 0, "{} draws something", e["id"]);
    }
    let wall = entities.iter().find(|e| e["id"] == "env/1/wall").unwrap();
    let cube = &wall["cubes"][0];
    let size: Vec<f64> = ["x", "y", "z"]
        .iter()
        .map(|k| cube["size"][k].as_f64().unwrap())
        .collect();
    assert_eq!(size, [0.2, 3.0, 2.0]);
    assert_eq!(cube["pose"]["position"]["x"].as_f64(), Some(0.72));

    // Per-sample scene: contacts, forces, com, dcm, vrp entities at the sample's time.
    let chosen = decimated(&rec.samples, options.scene_rate);
    assert_eq!(messages["/scene"].len(), chosen.len());
    for (m, s) in messages["/scene"]
        .iter()
        .zip(chosen.iter().map(|&i| &rec.samples[i]))
    {
        let ns = (s.t * 1e9).round() as u64;
        let ents = m.json["entities"].as_array().unwrap();
        let ids: Vec<&str> = ents.iter().map(|e| e["id"].as_str().unwrap()).collect();
        assert_eq!(ids, ["contacts", "forces", "com", "dcm", "vrp"]);
        for e in ents {
            assert_eq!(e["timestamp"]["sec"], ns / 1_000_000_000);
            assert_eq!(e["timestamp"]["nsec"], ns % 1_000_000_000);
            assert_eq!(e["frame_id"], "world");
        }
        let contacts = ents[0]["spheres"].as_array().unwrap().len();
        let expected = (0..4)
            .filter(|&l| s.planned_contact[l] || s.measured_contact[l])
            .count();
        assert_eq!(contacts, expected);
    }
    // Both feet stand during the first second: arrows for their measured forces.
    let last = &messages["/scene"].last().unwrap().json["entities"][1]["arrows"];
    assert!(last.as_array().unwrap().len() >= 2, "{last}");
}
