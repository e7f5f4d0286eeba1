//! A 1 s wall_lean recording has the expected channels with their schema names and
//! encodings (protobuf for the signal channels, JSON for the plan and the 3D scene), one
//! message per sample on every signal channel, `/tf` and `/scene` at the scene rate (50 Hz:
//! 50 of the 1000 samples), one `/plan` and one `/scene/static` message at t = 0, and log
//! times equal to round(t · 1e9) ns, non-decreasing per channel, with sequences counting from 0.

mod common;

use common::{PER_SAMPLE, RUN_TIME, SCENE, decimated, read_back, record};
use mcdcm_record::RecordOptions;

#[test]
fn channels_carry_foxglove_schemas() {
    let options = RecordOptions::default();
    let rec = record("channels", RUN_TIME, &options);
    let (channels, messages) = read_back(&rec.path);
    let expected = [
        ("/plan", "mcdcm.Plan"),
        ("/scene/static", "foxglove.SceneUpdate"),
        ("/tf", "foxglove.FrameTransforms"),
        ("/scene", "foxglove.SceneUpdate"),
        ("/scene/trails", "foxglove.SceneUpdate"),
        ("/com", "mcdcm.Com"),
        ("/dcm", "mcdcm.Dcm"),
        ("/vrp", "mcdcm.Vrp"),
        ("/contact_wrenches", "mcdcm.ContactWrenches"),
        ("/joints", "mcdcm.Joints"),
        ("/stance", "mcdcm.Stance"),
        ("/estimate", "mcdcm.Estimate"),
    ];
    let topics: Vec<&str> = channels.keys().map(String::as_str).collect();
    let mut want: Vec<&str> = expected.iter().map(|(t, _)| *t).collect();
    want.sort();
    assert_eq!(topics, want);
    for (topic, schema) in expected {
        let c = &channels[topic];
        assert_eq!(c.schema_name, schema, "{topic}");
        if PER_SAMPLE.contains(&topic) {
            assert_eq!(c.schema_encoding, "protobuf", "{topic}");
            assert_eq!(c.message_encoding, "protobuf", "{topic}");
            let d = c.descriptors.as_ref().expect("descriptors");
            assert!(
                d.messages.contains_key(schema),
                "{topic}: {schema} described"
            );
            assert_eq!(
                d.files,
                [(
                    mcdcm_record::SIGNALS_PROTO.to_string(),
                    "mcdcm".to_string(),
                    "proto3".to_string()
                )]
            );
        } else {
            assert_eq!(c.schema_encoding, "jsonschema", "{topic}");
            assert_eq!(c.message_encoding, "json", "{topic}");
            assert_eq!(c.schema["title"], schema, "{topic}: schema title");
        }
    }

    let n = rec.samples.len();
    assert_eq!(n, 1000);
    let every: Vec<usize> = (0..n).collect();
    let scene = decimated(&rec.samples, options.scene_rate);
    assert_eq!(scene.len(), 50, "50 Hz over 1 s");
    assert!(scene.iter().all(|k| k % 20 == 0), "every 20th 1 ms sample");
    for (topic, chosen) in PER_SAMPLE
        .iter()
        .map(|t| (*t, &every))
        .chain(SCENE.iter().map(|t| (*t, &scene)))
    {
        let m = &messages[topic];
        assert_eq!(m.len(), chosen.len(), "{topic}: message count");
        for (k, (msg, &i)) in m.iter().zip(chosen).enumerate() {
            let ns = (rec.samples[i].t * 1e9).round() as u64;
            assert_eq!(msg.log_time, ns, "{topic}[{k}]");
            assert_eq!(msg.publish_time, ns, "{topic}[{k}]");
            assert_eq!(msg.sequence as usize, k, "{topic}[{k}]");
        }
        assert!(
            m.windows(2).all(|w| w[0].log_time <= w[1].log_time),
            "{topic}"
        );
        assert_eq!(
            rec.stats.messages[topic],
            chosen.len() as u64,
            "{topic}: stats"
        );
    }
    for topic in ["/plan", "/scene/static"] {
        assert_eq!(messages[topic].len(), 1, "{topic}");
        assert_eq!(messages[topic][0].log_time, 0, "{topic}");
    }
    let trails = &messages["/scene/trails"];
    let chosen = decimated(&rec.samples, options.trail_rate);
    assert_eq!(chosen.len(), 25, "25 Hz over 1 s");
    assert_eq!(trails.len(), chosen.len());
    for (m, &i) in trails.iter().zip(&chosen) {
        assert_eq!(m.log_time, (rec.samples[i].t * 1e9).round() as u64);
    }

    // The summary section agrees.
    let bytes = std::fs::read(&rec.path).expect("read");
    let summary = mcap::Summary::read(&bytes)
        .expect("summary parses")
        .expect("summary present");
    let stats = summary.stats.expect("statistics");
    assert_eq!(stats.channel_count as usize, expected.len());
    let total: u64 = rec.stats.messages.values().sum();
    assert_eq!(stats.message_count, total);
    assert_eq!(rec.stats.file_bytes, bytes.len() as u64);
    assert_eq!(stats.message_start_time, 0);
    assert_eq!(
        stats.message_end_time,
        (rec.samples[n - 1].t * 1e9).round() as u64
    );
}
