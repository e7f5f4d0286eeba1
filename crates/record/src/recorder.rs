//! [`McapRecorder`]: the channels, their schemas, and one message per sample on each.

use std::collections::BTreeMap;
use std::fs::File;
use std::io::BufWriter;
use std::path::Path;

use mcap::records::{MessageHeader, Metadata};
use mcap::{WriteOptions, Writer};
use mcdcm_plant::{JOINTS_PER_LIMB, PlantConfig};
use mcdcm_sim::{ExecutionPlan, Sample};

use crate::descriptor::file_descriptor_set;
use crate::error::RecordError;
use crate::frames::{link_frame_ids, write_tf};
use crate::json::nanos;
use crate::scene::{DynamicScene, Trails, static_scene, tree_static_scene};
use crate::schemas;
use crate::signals;
use crate::tree::{TreeShape, write_tree_tf};

/// Chunk compression of the MCAP file.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum Compression {
    /// Uncompressed chunks.
    None,
    /// zstd (no worker threads): about half the file, but compressing the ~2 kB a 1 kHz
    /// sample takes costs several times all the rest of recording together (≈ 50 000
    /// instructions a sample under callgrind, against ≈ 12 000), so it is not the default.
    /// LZ4, the other MCAP compression, was measured at about the same cost (≈ 40 000) with a
    /// larger file, so it is not built.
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
    /// Rate of the 3D scene, `/tf` and `/scene` (Hz): a sample gets them when its time reaches
    /// the next multiple of 1/`scene_rate` (the first sample always does; a rate above the
    /// sample rate gives every sample). Foxglove draws at the display rate, so 50 Hz looks much the
    /// same as 1 kHz at a twentieth of the cost; the signal channels always get every sample.
    pub scene_rate: f64,
    /// Length of a force arrow per newton of force (m/N).
    pub force_scale: f64,
    /// Rate of `/scene/trails` messages (Hz), and of the points of each trail …
    pub trail_rate: f64,
    /// … of which a trail keeps the last this many.
    pub trail_len: usize,
}

impl Default for RecordOptions {
    /// Uncompressed chunks (zstd level 1 when [`Compression::Zstd`] is chosen), 256 KiB
    /// chunks, `/tf` and `/scene` at 50 Hz, 1 mm/N arrows, trails of the last 2 s at 25 Hz.
    fn default() -> Self {
        Self {
            compression: Compression::None,
            compression_level: 1,
            chunk_size: 256 * 1024,
            scene_rate: DEFAULT_SCENE_RATE,
            force_scale: 1e-3,
            trail_rate: 25.0,
            trail_len: 50,
        }
    }
}

/// Default [`RecordOptions::scene_rate`] (Hz).
pub const DEFAULT_SCENE_RATE: f64 = 50.0;

/// The samples that get a message on a decimated channel: those whose time reaches the next
/// multiple of the period, counted in integer nanoseconds so the choice is exact.
#[derive(Debug)]
struct Every {
    period_ns: u64,
    next_ns: u64,
}

impl Every {
    /// `rate` in Hz, positive (checked by [`McapRecorder::create_with`]).
    fn new(rate: f64) -> Self {
        let period = (1e9 / rate).round();
        Self {
            period_ns: if period >= 1.0 { period as u64 } else { 1 },
            next_ns: 0,
        }
    }

    /// Whether the sample at `ns` gets a message (then the next one is due a period on).
    fn due(&mut self, ns: u64) -> bool {
        if ns < self.next_ns {
            return false;
        }
        self.next_ns = (ns / self.period_ns + 1).saturating_mul(self.period_ns);
        true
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
    pub const ESTIMATE: usize = 11;
    pub const COUNT: usize = 12;
}

/// Writes one signal message of a sample.
type Encoder = fn(&mut Vec<u8>, &Sample);

/// How a channel's messages are encoded.
enum Encoding {
    /// JSON messages, a JSON Schema (`jsonschema`).
    Json(serde_json::Value),
    /// protobuf messages of [`crate::descriptor`], schema `protobuf` (the FileDescriptorSet).
    Protobuf,
}

/// Topic, schema name and encoding of each channel, in [`ch`] order.
fn channel_specs() -> [(&'static str, &'static str, Encoding); ch::COUNT] {
    use Encoding::{Json, Protobuf};
    [
        ("/plan", "mcdcm.Plan", Json(schemas::plan())),
        (
            "/scene/static",
            schemas::SCENE_UPDATE,
            Json(schemas::scene_update()),
        ),
        (
            "/tf",
            schemas::FRAME_TRANSFORMS,
            Json(schemas::frame_transforms()),
        ),
        (
            "/scene",
            schemas::SCENE_UPDATE,
            Json(schemas::scene_update()),
        ),
        (
            "/scene/trails",
            schemas::SCENE_UPDATE,
            Json(schemas::scene_update()),
        ),
        ("/com", "mcdcm.Com", Protobuf),
        ("/dcm", "mcdcm.Dcm", Protobuf),
        ("/vrp", "mcdcm.Vrp", Protobuf),
        ("/contact_wrenches", "mcdcm.ContactWrenches", Protobuf),
        ("/joints", "mcdcm.Joints", Protobuf),
        ("/stance", "mcdcm.Stance", Protobuf),
        ("/estimate", "mcdcm.Estimate", Protobuf),
    ]
}

/// The robot drawn on `/tf` and `/scene/static`.
enum Robot {
    /// TORO's plant (the 24 joints of every sample).
    Toro {
        config: Box<PlantConfig>,
        frame_ids: Vec<[String; JOINTS_PER_LIMB]>,
    },
    /// A URDF robot and its joint positions of the sample being written.
    Tree { shape: TreeShape, q: Vec<f64> },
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
/// The signal channels are protobuf (`message_encoding = "protobuf"`, schema encoding
/// `protobuf`: the FileDescriptorSet of `mcdcm/signals.proto`, [`crate::SIGNALS_PROTO`]); the plan and
/// the 3D topics are JSON with a JSON Schema (`jsonschema`), the 3D ones under Foxglove's
/// well-known schema names, which Foxglove recognises by name. Units are SI; log and publish
/// times are the sample's simulated time, round(t · 10⁹) ns.
///
/// | topic | schema | messages |
/// |---|---|---|
/// | `/plan` | `mcdcm.Plan` | the plan file, once at t = 0 |
/// | `/scene/static` | `foxglove.SceneUpdate` | environment, robot links, planned paths, once at t = 0 |
/// | `/tf` | `foxglove.FrameTransforms` | `world → base`, `base → limb/joint`, at `scene_rate` |
/// | `/scene` | `foxglove.SceneUpdate` | contacts, force arrows, CoM/DCM/VRP, at `scene_rate` |
/// | `/scene/trails` | `foxglove.SceneUpdate` | measured CoM/DCM/VRP trails, at `trail_rate` |
/// | `/com`, `/dcm`, `/vrp` | `mcdcm.Com`, … | reference and measured, per sample |
/// | `/contact_wrenches` | `mcdcm.ContactWrenches` | per limb, per sample |
/// | `/joints` | `mcdcm.Joints` | q and τ by joint name, per sample |
/// | `/stance` | `mcdcm.Stance` | stance, torso tilt and pose, ‖w_div‖, per sample |
/// | `/estimate` | `mcdcm.Estimate` | the plant's own CoM, the controller's CoM-offset estimate, reference shift and force estimate, per sample |
pub struct McapRecorder {
    writer: Writer<BufWriter<File>>,
    path: String,
    channels: Vec<Channel>,
    robot: Robot,
    scene: DynamicScene,
    trails: Trails,
    /// JSON messages.
    buf: String,
    /// protobuf messages.
    bin: Vec<u8>,
    time: String,
    scene_due: Every,
    trails_due: Every,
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

    /// [`Self::create`] with `options`. A rate that is not a positive number is a
    /// [`RecordError::Option`], before the file is touched.
    pub fn create_with(
        path: &Path,
        plan: &ExecutionPlan,
        plan_json: &serde_json::Value,
        config: &PlantConfig,
        options: &RecordOptions,
    ) -> Result<Self, RecordError> {
        let robot = Robot::Toro {
            config: Box::new(config.clone()),
            frame_ids: link_frame_ids(config),
        };
        Self::open(path, plan, plan_json, robot, options)
    }

    /// A recording of a run on a URDF robot's own tree ([`TreeShape::of`]): as
    /// [`Self::create_with`], the robot drawn from its bodies; write its samples with
    /// [`Self::write_tree`]. The `/joints` channel stays empty (its schema holds TORO's 24
    /// joints; the tree's joints are in `trajectory.csv`).
    pub fn create_tree(
        path: &Path,
        plan: &ExecutionPlan,
        plan_json: &serde_json::Value,
        shape: TreeShape,
        options: &RecordOptions,
    ) -> Result<Self, RecordError> {
        let q = vec![0.0; shape.joint_count()];
        Self::open(path, plan, plan_json, Robot::Tree { shape, q }, options)
    }

    fn open(
        path: &Path,
        plan: &ExecutionPlan,
        plan_json: &serde_json::Value,
        robot: Robot,
        options: &RecordOptions,
    ) -> Result<Self, RecordError> {
        let name = path.display().to_string();
        for (option, value) in [
            ("scene_rate", options.scene_rate),
            ("trail_rate", options.trail_rate),
        ] {
            if value.is_nan() || value <= 0.0 {
                return Err(RecordError::Option {
                    path: name,
                    option,
                    value,
                });
            }
        }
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
            .calculate_chunk_crcs(options.compression != Compression::None)
            .library(format!("mcdcm-record/{}", env!("CARGO_PKG_VERSION")))
            .create(BufWriter::new(file))
            .map_err(|e| RecordError::mcap(&name, e))?;
        let limb_names: Vec<&str> = match &robot {
            Robot::Toro { config, .. } => config.limbs.iter().map(|l| l.name.as_str()).collect(),
            Robot::Tree { shape, .. } => shape.limbs.clone(),
        };
        let descriptors = file_descriptor_set(&limb_names);
        let mut channels = Vec::with_capacity(ch::COUNT);
        for (topic, schema_name, encoding) in channel_specs() {
            let (schema_id, message_encoding) = match encoding {
                Encoding::Json(schema) => {
                    let data = serde_json::to_vec(&schema).expect("a JSON value serializes");
                    let id = writer
                        .add_schema(schema_name, "jsonschema", &data)
                        .map_err(|e| RecordError::mcap(&name, e))?;
                    (id, "json")
                }
                Encoding::Protobuf => {
                    let id = writer
                        .add_schema(schema_name, "protobuf", &descriptors)
                        .map_err(|e| RecordError::mcap(&name, e))?;
                    (id, "protobuf")
                }
            };
            let id = writer
                .add_channel(schema_id, topic, message_encoding, &BTreeMap::new())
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
                ("scene_rate_hz".into(), options.scene_rate.to_string()),
            ]),
        };
        writer
            .write_metadata(&metadata)
            .map_err(|e| RecordError::mcap(&name, e))?;
        let scene = match &robot {
            Robot::Toro { config, frame_ids } => static_scene(plan, config, frame_ids),
            Robot::Tree { shape, .. } => tree_static_scene(plan, shape),
        };
        let mut recorder = Self {
            writer,
            path: name,
            channels,
            robot,
            scene: DynamicScene::new(options.force_scale),
            trails: Trails::new(options.trail_len),
            buf: String::with_capacity(16 * 1024),
            bin: Vec::with_capacity(4 * 1024),
            time: String::with_capacity(32),
            scene_due: Every::new(options.scene_rate),
            trails_due: Every::new(options.trail_rate),
        };
        let plan_text = serde_json::to_string(plan_json).expect("a JSON value serializes");
        recorder.publish(ch::PLAN, 0, plan_text.as_bytes())?;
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

    /// Writes one message for `sample` on every signal channel, and on `/tf`, `/scene` and
    /// `/scene/trails` when they are due, at log time round(t · 10⁹) ns.
    pub fn write(&mut self, sample: &Sample) -> Result<(), RecordError> {
        let ns = nanos(sample.t);
        let mut buf = std::mem::take(&mut self.buf);
        let mut bin = std::mem::take(&mut self.bin);
        let result = self
            .write_scene(&mut buf, ns, sample)
            .and_then(|()| self.write_signals(&mut bin, ns, sample));
        self.buf = buf;
        self.bin = bin;
        result
    }

    /// [`Self::write`] for a recording made by [`Self::create_tree`], with the tree's joint
    /// positions `q` (tree order; the sample's own `q` is TORO's). Allocates nothing. A `q` of
    /// another length, or a recording of TORO's plant, is [`RecordError::JointCount`].
    pub fn write_tree(&mut self, sample: &Sample, q: &[f64]) -> Result<(), RecordError> {
        match &mut self.robot {
            Robot::Tree { q: own, .. } if own.len() == q.len() => own.copy_from_slice(q),
            Robot::Tree { q: own, .. } => {
                return Err(RecordError::JointCount {
                    path: self.path.clone(),
                    expected: own.len(),
                    got: q.len(),
                });
            }
            Robot::Toro { .. } => {
                return Err(RecordError::JointCount {
                    path: self.path.clone(),
                    expected: 0,
                    got: q.len(),
                });
            }
        }
        self.write(sample)
    }

    fn write_scene(&mut self, buf: &mut String, ns: u64, s: &Sample) -> Result<(), RecordError> {
        let scene = self.scene_due.due(ns);
        let trails = self.trails_due.due(ns);
        if !(scene || trails) {
            return Ok(());
        }
        self.time.clear();
        crate::json::time(&mut self.time, ns);
        if scene {
            buf.clear();
            match &self.robot {
                Robot::Toro { config, frame_ids } => {
                    write_tf(buf, &self.time, s, config, frame_ids)
                }
                Robot::Tree { shape, q } => write_tree_tf(buf, &self.time, s, shape, q),
            }
            self.publish(ch::TF, ns, buf.as_bytes())?;
            buf.clear();
            self.scene.write(buf, &self.time, s);
            self.publish(ch::SCENE, ns, buf.as_bytes())?;
        }
        if trails {
            buf.clear();
            self.trails.write(buf, &self.time, s);
            self.publish(ch::TRAILS, ns, buf.as_bytes())?;
        }
        Ok(())
    }

    fn write_signals(&mut self, bin: &mut Vec<u8>, ns: u64, s: &Sample) -> Result<(), RecordError> {
        let encoders: [(usize, Encoder); 7] = [
            (ch::COM, signals::write_com),
            (ch::DCM, signals::write_dcm),
            (ch::VRP, signals::write_vrp),
            (ch::WRENCHES, signals::write_contact_wrenches),
            (ch::JOINTS, signals::write_joints),
            (ch::STANCE, signals::write_stance),
            (ch::ESTIMATE, signals::write_estimate),
        ];
        let tree = matches!(self.robot, Robot::Tree { .. });
        for (channel, encode) in encoders {
            if tree && channel == ch::JOINTS {
                continue;
            }
            bin.clear();
            encode(bin, s);
            self.publish(channel, ns, bin)?;
        }
        Ok(())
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
