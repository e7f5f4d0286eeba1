//! [`McapRecorder`]: the channels, their schemas, and one message per sample on each.

use std::collections::BTreeMap;
use std::fs::File;
use std::io::BufWriter;
use std::path::Path;

use mcap::records::{MessageHeader, Metadata};
use mcap::{WriteOptions, Writer};
use mcdcm_plant::{JOINTS_PER_LIMB, PlantConfig};
use mcdcm_sim::{ExecutionPlan, Sample};

use crate::error::RecordError;
use crate::frames::{link_frame_ids, write_tf};
use crate::json::nanos;
use crate::scene::{DynamicScene, Trails, static_scene};
use crate::schemas;
use crate::signals;

/// Chunk compression of the MCAP file.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum Compression {
    /// Uncompressed chunks.
    None,
    /// zstd (no worker threads). LZ4, the other MCAP compression, was measured at the same
    /// write cost with twice the file size (3.2 MB against 1.5 MB for 1 s), so it is not built.
    Zstd,
}

/// How a recording is written. SI units.
#[derive(Debug, Clone, PartialEq)]
pub struct RecordOptions {
    /// Chunk compression.
    pub compression: Compression,
    /// zstd level; 0 is the library default (3).
    pub compression_level: u32,
    /// Target uncompressed chunk size (bytes): a chunk is compressed when it grows past this,
    /// so it bounds the longest `write` call.
    pub chunk_size: u64,
    /// `/tf` and `/scene` get a message every this many samples (1: every sample). Foxglove
    /// draws at most at the display rate, so 10 (100 Hz at Δt = 1 ms) looks the same and
    /// halves the cost of `write`; the signal channels always get every sample.
    pub visual_every: usize,
    /// Length of a force arrow per newton of force (m/N).
    pub force_scale: f64,
    /// `/scene/trails` gets a message every this many samples …
    pub trail_every: usize,
    /// … with the last this many points of each trail.
    pub trail_len: usize,
}

impl Default for RecordOptions {
    /// zstd level 1, 256 KiB chunks, `/tf` and `/scene` every sample, 1 mm/N arrows, trails of 2 s at 20 ms (at Δt = 1 ms).
    fn default() -> Self {
        Self {
            compression: Compression::Zstd,
            compression_level: 1,
            chunk_size: 256 * 1024,
            visual_every: 1,
            force_scale: 1e-3,
            trail_every: 20,
            trail_len: 100,
        }
    }
}

/// What a finished recording holds.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RecordStats {
    /// Messages per topic.
    pub messages: BTreeMap<String, u64>,
    /// Uncompressed message payload per topic (bytes).
    pub message_bytes: BTreeMap<String, u64>,
    /// Size of the MCAP file (bytes).
    pub file_bytes: u64,
}

/// Index of each channel in [`McapRecorder::channels`] (and order of creation).
mod ch {
    pub const PLAN: usize = 0;
    pub const SCENE_STATIC: usize = 1;
    pub const TF: usize = 2;
    pub const SCENE: usize = 3;
    pub const TRAILS: usize = 4;
    pub const COM: usize = 5;
    pub const DCM: usize = 6;
    pub const VRP: usize = 7;
    pub const WRENCHES: usize = 8;
    pub const JOINTS: usize = 9;
    pub const STANCE: usize = 10;
    pub const COUNT: usize = 11;
}

/// Topic, schema name and schema of each channel, in [`ch`] order.
fn channel_specs(limbs: &[&str]) -> [(&'static str, &'static str, serde_json::Value); ch::COUNT] {
    [
        ("/plan", "mcdcm.Plan", schemas::plan()),
        (
            "/scene/static",
            schemas::SCENE_UPDATE,
            schemas::scene_update(),
        ),
        (
            "/tf",
            schemas::FRAME_TRANSFORMS,
            schemas::frame_transforms(),
        ),
        ("/scene", schemas::SCENE_UPDATE, schemas::scene_update()),
        (
            "/scene/trails",
            schemas::SCENE_UPDATE,
            schemas::scene_update(),
        ),
        ("/com", "mcdcm.Com", schemas::com()),
        ("/dcm", "mcdcm.Dcm", schemas::dcm()),
        ("/vrp", "mcdcm.Vrp", schemas::vrp()),
        (
            "/contact_wrenches",
            "mcdcm.ContactWrenches",
            schemas::contact_wrenches(limbs),
        ),
        (
            "/joints",
            "mcdcm.Joints",
            schemas::joints(limbs, &crate::frames::JOINT_NAMES),
        ),
        ("/stance", "mcdcm.Stance", schemas::stance()),
    ]
}

#[derive(Debug)]
struct Channel {
    id: u16,
    topic: &'static str,
    messages: u64,
    bytes: u64,
}

/// Writes a closed-loop run as an MCAP file that Foxglove opens with no configuration.
///
/// Every message is JSON (`message_encoding = "json"`) with a JSON Schema in the file
/// (`encoding = "jsonschema"`); the 3D topics use Foxglove's well-known schema names, which
/// Foxglove recognises by name. Units are SI; log and publish times are the sample's simulated
/// time, round(t · 10⁹) ns.
///
/// | topic | schema | messages |
/// |---|---|---|
/// | `/plan` | `mcdcm.Plan` | the plan file, once at t = 0 |
/// | `/scene/static` | `foxglove.SceneUpdate` | environment, robot links, planned paths, once at t = 0 |
/// | `/tf` | `foxglove.FrameTransforms` | `world → base`, `base → limb/joint`, per sample |
/// | `/scene` | `foxglove.SceneUpdate` | contacts, force arrows, CoM/DCM/VRP, per sample |
/// | `/scene/trails` | `foxglove.SceneUpdate` | measured CoM/DCM/VRP trails, every `trail_every` samples |
/// | `/com`, `/dcm`, `/vrp` | `mcdcm.Com`, … | reference and measured, per sample |
/// | `/contact_wrenches` | `mcdcm.ContactWrenches` | per limb, per sample |
/// | `/joints` | `mcdcm.Joints` | q and τ by joint name, per sample |
/// | `/stance` | `mcdcm.Stance` | stance, torso tilt and pose, ‖w_div‖, per sample |
pub struct McapRecorder {
    writer: Writer<BufWriter<File>>,
    path: String,
    channels: Vec<Channel>,
    config: PlantConfig,
    limbs: Vec<String>,
    frame_ids: Vec<[String; JOINTS_PER_LIMB]>,
    scene: DynamicScene,
    trails: Trails,
    buf: String,
    time: String,
    visual_every: usize,
    samples: u64,
}

impl McapRecorder {
    /// Creates (truncates) `path` with [`RecordOptions::default`] and writes the schemas, the
    /// channels, the `/plan` message (`plan_json`, the plan file's JSON) and the static scene
    /// at t = 0. `config` is the plant the run uses (its links and contact boxes are drawn).
    pub fn create(
        path: &Path,
        plan: &ExecutionPlan,
        plan_json: &serde_json::Value,
        config: &PlantConfig,
    ) -> Result<Self, RecordError> {
        Self::create_with(path, plan, plan_json, config, &RecordOptions::default())
    }

    /// [`Self::create`] with `options`.
    pub fn create_with(
        path: &Path,
        plan: &ExecutionPlan,
        plan_json: &serde_json::Value,
        config: &PlantConfig,
        options: &RecordOptions,
    ) -> Result<Self, RecordError> {
        let name = path.display().to_string();
        let file = File::create(path).map_err(|source| RecordError::Io {
            path: name.clone(),
            source,
        })?;
        let compression = match options.compression {
            Compression::None => None,
            Compression::Zstd => Some(mcap::Compression::Zstd),
        };
        // No compression threads: the recording stays on the caller's thread, deterministic.
        let mut writer = WriteOptions::new()
            .compression(compression)
            .compression_threads(0)
            .compression_level(options.compression_level)
            .chunk_size(Some(options.chunk_size))
            .library(format!("mcdcm-record/{}", env!("CARGO_PKG_VERSION")))
            .create(BufWriter::new(file))
            .map_err(|e| RecordError::mcap(&name, e))?;
        let limb_names: Vec<&str> = config.limbs.iter().map(|l| l.name.as_str()).collect();
        let mut channels = Vec::with_capacity(ch::COUNT);
        for (topic, schema_name, schema) in channel_specs(&limb_names) {
            let data = serde_json::to_vec(&schema).expect("a JSON value serializes");
            let schema_id = writer
                .add_schema(schema_name, "jsonschema", &data)
                .map_err(|e| RecordError::mcap(&name, e))?;
            let id = writer
                .add_channel(schema_id, topic, "json", &BTreeMap::new())
                .map_err(|e| RecordError::mcap(&name, e))?;
            channels.push(Channel {
                id,
                topic,
                messages: 0,
                bytes: 0,
            });
        }
        let metadata = Metadata {
            name: "mcdcm".into(),
            metadata: BTreeMap::from([
                ("scenario".into(), plan.scenario.name.clone()),
                ("seed".into(), plan.seed.to_string()),
                ("plan_duration_s".into(), plan.total.to_string()),
                ("units".into(), "SI; log time = simulated time in ns".into()),
            ]),
        };
        writer
            .write_metadata(&metadata)
            .map_err(|e| RecordError::mcap(&name, e))?;
        let frame_ids = link_frame_ids(config);
        let mut recorder = Self {
            writer,
            path: name,
            channels,
            config: config.clone(),
            limbs: limb_names.iter().map(|s| s.to_string()).collect(),
            scene: DynamicScene::new(options.force_scale),
            trails: Trails::new(options.trail_every, options.trail_len),
            buf: String::with_capacity(16 * 1024),
            time: String::with_capacity(32),
            visual_every: options.visual_every.max(1),
            samples: 0,
            frame_ids,
        };
        let plan_text = serde_json::to_string(plan_json).expect("a JSON value serializes");
        recorder.publish(ch::PLAN, 0, plan_text.as_bytes())?;
        let scene = static_scene(plan, config, &recorder.frame_ids);
        recorder.publish(ch::SCENE_STATIC, 0, scene.as_bytes())?;
        Ok(recorder)
    }

    fn publish(&mut self, channel: usize, ns: u64, data: &[u8]) -> Result<(), RecordError> {
        let c = &mut self.channels[channel];
        let header = MessageHeader {
            channel_id: c.id,
            sequence: c.messages as u32,
            log_time: ns,
            publish_time: ns,
        };
        c.messages += 1;
        c.bytes += data.len() as u64;
        self.writer
            .write_to_known_channel(&header, data)
            .map_err(|e| RecordError::mcap(&self.path, e))
    }

    /// Writes one message for `sample` on every per-sample channel (`/tf` and `/scene` every
    /// `visual_every` samples, `/scene/trails` every `trail_every`), at log time
    /// round(t · 10⁹) ns.
    pub fn write(&mut self, sample: &Sample) -> Result<(), RecordError> {
        let ns = nanos(sample.t);
        let mut buf = std::mem::take(&mut self.buf);
        let result = self.write_all(&mut buf, ns, sample);
        self.buf = buf;
        result
    }

    fn write_all(&mut self, buf: &mut String, ns: u64, s: &Sample) -> Result<(), RecordError> {
        self.time.clear();
        crate::json::time(&mut self.time, ns);
        if self.samples % self.visual_every as u64 == 0 {
            buf.clear();
            write_tf(buf, &self.time, s, &self.config, &self.frame_ids);
            self.publish(ch::TF, ns, buf.as_bytes())?;
            buf.clear();
            self.scene.write(buf, &self.time, s);
            self.publish(ch::SCENE, ns, buf.as_bytes())?;
        }
        self.samples += 1;
        buf.clear();
        if self.trails.write(buf, &self.time, s) {
            self.publish(ch::TRAILS, ns, buf.as_bytes())?;
        }
        buf.clear();
        signals::write_com(buf, s);
        self.publish(ch::COM, ns, buf.as_bytes())?;
        buf.clear();
        signals::write_dcm(buf, s);
        self.publish(ch::DCM, ns, buf.as_bytes())?;
        buf.clear();
        signals::write_vrp(buf, s);
        self.publish(ch::VRP, ns, buf.as_bytes())?;
        buf.clear();
        signals::write_contact_wrenches(buf, s, &self.limbs);
        self.publish(ch::WRENCHES, ns, buf.as_bytes())?;
        buf.clear();
        signals::write_joints(buf, s, &self.limbs);
        self.publish(ch::JOINTS, ns, buf.as_bytes())?;
        buf.clear();
        signals::write_stance(buf, s);
        self.publish(ch::STANCE, ns, buf.as_bytes())
    }

    /// Finishes the file (last chunk, summary, footer), flushes it and says what it holds.
    pub fn finish(mut self) -> Result<RecordStats, RecordError> {
        self.writer
            .finish()
            .map_err(|e| RecordError::mcap(&self.path, e))?;
        let path = self.path.clone();
        let io = |source| RecordError::Io {
            path: path.clone(),
            source,
        };
        let file = self
            .writer
            .into_inner()
            .into_inner()
            .map_err(|e| io(e.into_error()))?;
        file.sync_all().map_err(io)?;
        let file_bytes = file.metadata().map_err(io)?.len();
        Ok(RecordStats {
            messages: self
                .channels
                .iter()
                .map(|c| (c.topic.to_string(), c.messages))
                .collect(),
            message_bytes: self
                .channels
                .iter()
                .map(|c| (c.topic.to_string(), c.bytes))
                .collect(),
            file_bytes,
        })
    }
}
