//! Shared setup: a real closed-loop run of `scenarios/wall_lean.yaml` recorded to MCAP, and
//! the file read back with the `mcap` crate.

#![allow(dead_code)]

pub mod protobuf;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use mcdcm_planner::{PlanOptions, load_scenario, plan};
use mcdcm_plant::PlantConfig;
use mcdcm_record::{McapRecorder, RecordOptions, RecordStats};
use mcdcm_sim::{ClosedLoop, ExecutionPlan, Sample, SimOptions};

/// Simulated time of the recorded runs (s).
pub const RUN_TIME: f64 = 1.0;

/// `scenarios/NAME.yaml` planned with its own seed, and its plan file as JSON.
pub fn planned(name: &str) -> (ExecutionPlan, serde_json::Value) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenarios")
        .join(format!("{name}.yaml"));
    let scenario = load_scenario(&path).expect("scenario loads");
    let outcome = plan(&scenario, &PlanOptions::default(), &mut |_| {});
    assert!(outcome.feasible, "{name} is feasible");
    let json = serde_json::to_value(outcome.to_json(&scenario)).expect("plan serializes");
    (
        ExecutionPlan::from_outcome(scenario, &outcome).expect("executable"),
        json,
    )
}

/// A fresh path under the system temp dir.
pub fn temp_file(tag: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("mcdcm-record-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir.join("run.mcap")
}

/// A recorded run: the samples written and what the recorder reported.
pub struct Recording {
    pub path: PathBuf,
    pub samples: Vec<Sample>,
    pub stats: RecordStats,
    pub write_seconds: Vec<f64>,
    pub tick_seconds: Vec<f64>,
}

/// Runs wall_lean closed loop for `seconds` of simulated time, writing every sample.
pub fn record(tag: &str, seconds: f64, options: &RecordOptions) -> Recording {
    let (plan, plan_json) = planned("wall_lean");
    let config = PlantConfig::toro();
    let path = temp_file(tag);
    let mut rec =
        McapRecorder::create_with(&path, &plan, &plan_json, &config, options).expect("recorder");
    let sim_options = SimOptions::default();
    let ticks = (seconds / sim_options.dt).round() as usize;
    let mut sim = ClosedLoop::new(plan, sim_options).expect("closed loop");
    let mut samples = Vec::with_capacity(ticks);
    let mut write_seconds = Vec::with_capacity(ticks);
    let mut tick_seconds = Vec::with_capacity(ticks);
    for _ in 0..ticks {
        let start = std::time::Instant::now();
        let s = *sim.step().expect("tick");
        tick_seconds.push(start.elapsed().as_secs_f64());
        let start = std::time::Instant::now();
        rec.write(&s).expect("write");
        write_seconds.push(start.elapsed().as_secs_f64());
        samples.push(s);
    }
    let stats = rec.finish().expect("finish");
    Recording {
        path,
        samples,
        stats,
        write_seconds,
        tick_seconds,
    }
}

/// One message read back, decoded by its channel's schema: JSON as it is, protobuf by the
/// channel's FileDescriptorSet ([`protobuf::decode`]).
pub struct Read {
    pub log_time: u64,
    pub publish_time: u64,
    pub sequence: u32,
    pub json: serde_json::Value,
    /// The message as written.
    pub data: Vec<u8>,
}

/// A channel read back: schema name, schema encoding, schema, message encoding.
pub struct ChannelInfo {
    pub schema_name: String,
    pub schema_encoding: String,
    /// The JSON Schema (`jsonschema` channels), else `Null`.
    pub schema: serde_json::Value,
    /// The parsed FileDescriptorSet (`protobuf` channels).
    pub descriptors: Option<protobuf::Descriptors>,
    pub message_encoding: String,
}

/// Every channel and every message of the file, by topic, in file order.
pub fn read_back(path: &Path) -> (BTreeMap<String, ChannelInfo>, BTreeMap<String, Vec<Read>>) {
    let bytes = std::fs::read(path).expect("file reads");
    let mut channels = BTreeMap::new();
    let mut messages: BTreeMap<String, Vec<Read>> = BTreeMap::new();
    for m in mcap::MessageStream::new(&bytes).expect("mcap parses") {
        let m = m.expect("message parses");
        let topic = m.channel.topic.clone();
        let info = channels.entry(topic.clone()).or_insert_with(|| {
            let schema = m
                .channel
                .schema
                .as_ref()
                .expect("every channel has a schema");
            let (json, descriptors) = match schema.encoding.as_str() {
                "jsonschema" => (
                    serde_json::from_slice(&schema.data).expect("schema is JSON"),
                    None,
                ),
                "protobuf" => (
                    serde_json::Value::Null,
                    Some(
                        protobuf::parse_descriptor_set(&schema.data)
                            .unwrap_or_else(|e| panic!("{topic}: FileDescriptorSet: {e}")),
                    ),
                ),
                other => panic!("{topic}: schema encoding {other}"),
            };
            ChannelInfo {
                schema_name: schema.name.clone(),
                schema_encoding: schema.encoding.clone(),
                schema: json,
                descriptors,
                message_encoding: m.channel.message_encoding.clone(),
            }
        });
        let json = match info.message_encoding.as_str() {
            "json" => serde_json::from_slice(&m.data).expect("message is JSON"),
            "protobuf" => {
                let d = info.descriptors.as_ref().expect("protobuf schema");
                protobuf::decode(d, &info.schema_name, &m.data)
                    .unwrap_or_else(|e| panic!("{topic}: message does not decode: {e}"))
            }
            other => panic!("{topic}: message encoding {other}"),
        };
        messages.entry(topic).or_default().push(Read {
            log_time: m.log_time,
            publish_time: m.publish_time,
            sequence: m.sequence,
            json,
            data: m.data.to_vec(),
        });
    }
    (channels, messages)
}

/// The topics with one message per sample.
pub const PER_SAMPLE: [&str; 7] = [
    "/com",
    "/dcm",
    "/vrp",
    "/contact_wrenches",
    "/joints",
    "/stance",
    "/estimate",
];

/// The topics of the 3D scene at `RecordOptions::scene_rate`.
pub const SCENE: [&str; 2] = ["/tf", "/scene"];

/// Indices of the samples that get a message on a channel at `rate` Hz: the first, and each
/// one with a multiple of the period 1/rate in (t_{k−1}, t_k] (times in integer ns).
pub fn decimated(samples: &[Sample], rate: f64) -> Vec<usize> {
    let period = (1e9 / rate).round() as u64;
    let ns: Vec<u64> = samples.iter().map(|s| (s.t * 1e9).round() as u64).collect();
    (0..ns.len())
        .filter(|&k| k == 0 || ns[k] / period > ns[k - 1] / period)
        .collect()
}
