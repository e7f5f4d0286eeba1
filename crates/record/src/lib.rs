//! # MCAP recordings of closed-loop runs, for Foxglove
//!
//! [`McapRecorder`] writes the [`mcdcm_sim::Sample`]s of a [`mcdcm_sim::ClosedLoop`] run to an
//! [MCAP](https://mcap.dev) file that Foxglove opens with no configuration: a 3D scene of the
//! robot (links on a `/tf` tree from `world` through `base` to every link frame), the
//! environment, the contact points and force arrows f_k (1 mm/N), the reference and measured
//! CoM x, DCM ξ = x + b ẋ (1) and VRP ν with their trails and planned paths (15-21), and plot
//! channels of the `trajectory.csv` signal groups.
//!
//! Encoding: JSON messages with JSON Schemas in the file; the 3D topics use Foxglove's
//! well-known schema names `foxglove.SceneUpdate` and `foxglove.FrameTransforms`. Units are SI
//! (m, s, N, N·m, rad); log times are the simulated time t_k in nanoseconds,
//! round(t_k · 10⁹). The JSON is written by hand into reused buffers (numbers through `ryu`),
//! and chunks are compressed on the caller's thread; [`BackgroundRecorder`] moves all of that
//! to a worker thread, so a real-time loop only copies each sample into a queue.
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
mod error;
mod frames;
mod json;
mod recorder;
mod scene;
mod schemas;
mod signals;

pub use background::{BackgroundRecorder, QUEUE_SAMPLES};
pub use error::RecordError;
pub use frames::{BASE_FRAME, JOINT_NAMES, WORLD_FRAME, link_frame_id};
pub use recorder::{Compression, McapRecorder, RecordOptions, RecordStats};
