//! # MCAP recordings of closed-loop runs, for Foxglove
//!
//! [`McapRecorder`] writes the [`mcdcm_sim::Sample`]s of a [`mcdcm_sim::ClosedLoop`] run to an
//! [MCAP](https://mcap.dev) file that Foxglove opens with no configuration: a 3D scene of the
//! robot (links on a `/tf` tree from `world` through `base` to every link frame), the
//! environment, the contact points and force arrows f_k (1 mm/N), the reference and measured
//! CoM x, DCM ξ = x + b ẋ (1) and VRP ν with their trails and planned paths (15-21), and plot
//! channels of the `trajectory.csv` signal groups. A run on a URDF robot's own tree is recorded
//! the same way by [`McapRecorder::create_tree`] and [`McapRecorder::write_tree`]: the robot is
//! then its tree ([`TreeShape`]: a frame per body, named after its URDF link; each body drawn
//! as its inertia box), and `/joints` stays empty.
//!
//! Encoding: the signal channels are protobuf (MCAP schema encoding `protobuf`, a
//! `FileDescriptorSet` of `mcdcm/signals.proto` built by hand, [`SIGNALS_PROTO`]), one message
//! per sample, every f64 a `double` bit for bit (scalars at their proto3 default left out); the
//! plan and the 3D topics are JSON with JSON
//! Schemas, the 3D ones under Foxglove's well-known schema names `foxglove.SceneUpdate` and
//! `foxglove.FrameTransforms`, at a display rate ([`RecordOptions::scene_rate`], 50 Hz by
//! default). Units are SI (m, s, N, N·m, rad); log times are the simulated time t_k in
//! nanoseconds, round(t_k · 10⁹). Messages are written into reused buffers (the JSON by hand,
//! drawing numbers to 10⁻⁶ from a digit table), chunks uncompressed by default (zstd on the
//! caller's thread if chosen);
//! [`BackgroundRecorder`] moves all of that to a worker thread, so a real-time loop only copies
//! each sample into a queue.
//!
//! ```no_run
//! # fn demo(plan: mcdcm_sim::ExecutionPlan, plan_json: serde_json::Value)
//! #     -> Result<(), Box<dyn std::error::Error>> {
//! use mcdcm_record::McapRecorder;
//! use mcdcm_sim::{ClosedLoop, SimOptions};
//! let config = mcdcm_plant::PlantConfig::toro();
//! let mut rec = McapRecorder::create("run.mcap".as_ref(), &plan, &plan_json, &config)?;
//! let mut sim = ClosedLoop::new(plan, SimOptions::default())?;
//! while !sim.finished() {
//!     rec.write(sim.step()?)?;
//! }
//! let stats = rec.finish()?;
//! # let _ = stats; Ok(()) }
//! ```

mod background;
mod descriptor;
mod error;
mod frames;
mod json;
mod protobuf;
mod recorder;
mod scene;
mod schemas;
mod signals;
mod tree;

pub use background::{BATCH_SAMPLES, BackgroundRecorder, QUEUE_SAMPLES};
pub use descriptor::SIGNALS_PROTO;
pub use error::RecordError;
pub use frames::{BASE_FRAME, JOINT_NAMES, WORLD_FRAME, link_frame_id};
pub use recorder::{Compression, DEFAULT_SCENE_RATE, McapRecorder, RecordOptions, RecordStats};
pub use tree::TreeShape;
