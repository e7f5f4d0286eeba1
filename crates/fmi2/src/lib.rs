//! # mcdcm-fmi2: the FMI 2.0 co-simulation plumbing of the project's FMUs
//!
//! `MultiContactDcm` (the planner and whole-body controller, `fmu/`), `ToroPlant` (the
//! rapier plant, `fmu/plant/`) and `RobotDcm` (a URDF robot's planner and controller,
//! `fmu/robot/`; its interface read from its resources at instantiation,
//! [`Model::check_guid`]) share everything that is FMI rather than model:
//!
//! - [`types`]: the C types of the standard headers;
//! - [`model::Model`]: one safe method per FMI function, which a model implements, and
//!   [`ffi`]: the 34 functions as generic functions over it — C arguments to slices and
//!   strings, `catch_unwind` around every call (a panic is fmi2Fatal with a log line, never an
//!   unwind into the importer), FMU-state pointers checked for the model's magic number;
//!   [`export_fmi2!`] exports them under their C names for one model type;
//! - [`state`]: the co-simulation state machine as bit masks and its illegal-sequence message;
//! - [`guard`]: the check of that state machine around every call ([`Guarded::call`]: the
//!   mask, the body, an `Err` to fmi2Error and the Error state), which [`Model`]'s shared
//!   functions build on;
//! - [`logger`]: the importer's logger with the model's log categories;
//! - [`resource`]: the resource location URI of fmi2Instantiate;
//! - [`variable`]: a model's variable table, `Var<Slot, Deps>` generic over the model's slot
//!   type, and its lookups by value reference and name;
//! - [`xml`]: modelDescription.xml pieces (escaping, the GUID as a hash of the interface, the
//!   header, unit and log-category elements, the default experiment, ModelVariables of a
//!   variable table, ModelStructure);
//! - [`bytes`]: the reader of serialized FMU states;
//! - [`clock`]: the experiment's clock and the checks of fmi2SetupExperiment and fmi2DoStep;
//! - [`archive`]: the `.fmu` zip (modelDescription.xml, binaries/linux64/, resources/).
//!
//! The GUID of a model is a 128-bit FNV-1a hash
//!
//! ```text
//! h_0 = 0x6c62272e07bb014262b821756295c58d,   h_{i+1} = (h_i XOR b_i) · 0x0000000001000000000000000000013B  (mod 2^128)
//! ```
//!
//! over the bytes b_i of its modelDescription written with an empty GUID and without the
//! DefaultExperiment, so it changes exactly when the interface does.
#![allow(non_snake_case)] // the exported functions carry the standard's names

pub mod archive;
pub mod bytes;
pub mod clock;
pub mod ffi;
pub mod guard;
pub mod logger;
pub mod model;
pub mod outputs;
pub mod resource;
pub mod state;
pub mod types;
pub mod variable;
pub mod xml;

pub use guard::Guarded;
pub use logger::{LogCategory, Logger};
pub use model::{Model, ModelSnapshot};
pub use state::State;
pub use types::Status;
