//! What a model implements to be exported as an FMU by [`crate::export_fmi2`]: one method per
//! FMI 2.0 function, in safe Rust, with the C arguments already turned into slices and strings.
//! Each method checks the state machine itself ([`crate::state`]) and returns the status.

use std::ffi::c_char;
use std::path::PathBuf;

use crate::guard::Guarded;
use crate::logger::{LogCategory, Logger};
use crate::state::{ANY_BUT_FATAL, STEP, TERM};
use crate::types::{Status, status_kind};

/// A saved FMU state of a model (behind an fmi2FMUstate pointer).
pub trait ModelSnapshot: Sized {
    /// Whether this value is one of ours: the FFI layer casts an importer's pointer to the
    /// snapshot type and asks it (a magic number in the first field), so a stray pointer is
    /// refused as far as that is possible.
    fn is_ours(&self) -> bool;
    /// Whether the state can be serialized (an error says why not).
    fn check_serializable(&self) -> Result<(), String>;
    /// The bytes of fmi2SerializeFMUstate.
    fn serialize(&self) -> Vec<u8>;
    /// The state of fmi2DeSerializeFMUstate (an error names what is wrong with the bytes).
    fn deserialize(bytes: &[u8]) -> Result<Self, String>;
}

/// A co-simulation model behind the 34 exported functions; its log categories are
/// [`Guarded::Category`], and the functions whose work is the same in every model (the panic,
/// unsupported functions, fmi2CancelStep, the status functions but fmi2GetRealStatus, the
/// FMU-state checks) are provided on the guard.
pub trait Model: Guarded {
    /// Its saved FMU state.
    type Snapshot: ModelSnapshot;
    /// The modelIdentifier (the shared library's name), named in fmi2Instantiate's errors.
    const MODEL_IDENTIFIER: &'static str;

    /// Whether fmi2Instantiate accepts `guid` (NULL as `None`), given the unpacked resources/
    /// folder: `Err` says why not. A model with one interface compares with its own GUID
    /// ([`same_guid`]); one whose interface comes from its resources (a robot's joints) reads
    /// them.
    fn check_guid(guid: Option<&str>, resources: Option<&std::path::Path>) -> Result<(), String>;
    /// A new instance in the Instantiated state; `resources` is the unpacked resources/ folder
    /// when the importer gave one.
    fn new(log: Logger<Self::Category>, resources: Option<PathBuf>) -> Self;
    /// After a caught panic: log it and enter the Fatal state.
    fn on_panic(&mut self, function: &str, message: &str) {
        self.panicked(function, message);
    }
    /// An optional function the model does not provide: fmi2Error naming `why` when the state
    /// is in `mask` (an illegal call sequence otherwise).
    fn unsupported(&mut self, function: &str, mask: u8, why: &str) -> Status {
        let why = why.to_string();
        self.call(function, mask, move |_| Err(why))
    }

    /// fmi2SetDebugLogging.
    fn set_debug_logging(&mut self, on: bool, categories: &[String]) -> Status;
    /// fmi2SetupExperiment.
    fn setup_experiment(&mut self, start_time: f64, stop_time: Option<f64>) -> Status;
    /// fmi2EnterInitializationMode.
    fn enter_initialization_mode(&mut self) -> Status;
    /// fmi2ExitInitializationMode.
    fn exit_initialization_mode(&mut self) -> Status;
    /// fmi2Terminate.
    fn terminate(&mut self) -> Status;
    /// fmi2Reset.
    fn reset(&mut self) -> Status;

    /// fmi2GetReal.
    fn get_real(&mut self, vrs: &[u32], values: &mut [f64]) -> Status;
    /// fmi2GetInteger.
    fn get_integer(&mut self, vrs: &[u32], values: &mut [i32]) -> Status;
    /// fmi2GetBoolean.
    fn get_boolean(&mut self, vrs: &[u32], values: &mut [bool]) -> Status;
    /// fmi2GetString: the pointers stay valid until the variable is set again, Reset or
    /// FreeInstance.
    fn get_string(&mut self, vrs: &[u32], values: &mut [*const c_char]) -> Status;
    /// fmi2SetReal.
    fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Status;
    /// fmi2SetInteger.
    fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Status;
    /// fmi2SetBoolean.
    fn set_boolean(&mut self, vrs: &[u32], values: &[bool]) -> Status;
    /// fmi2SetString (`None` is a NULL string).
    fn set_string(&mut self, vrs: &[u32], values: &[Option<&[u8]>]) -> Status;

    /// fmi2DoStep.
    fn do_step(&mut self, t: f64, h: f64) -> Status;
    /// fmi2CancelStep: steps are synchronous, so there is never one to cancel (no state
    /// allows it).
    fn cancel_step(&mut self) -> Status {
        self.call("fmi2CancelStep", 0, |_| Ok(Status::Ok))
    }
    /// fmi2GetStatus, fmi2GetIntegerStatus, fmi2GetStringStatus: nothing is ever pending.
    fn get_status_discard(&mut self, function: &str, kind: i32) -> Status {
        self.call(function, STEP | TERM, |s| {
            s.logger().log(
                Status::Discard,
                <Self::Category as LogCategory>::WARNING,
                &format!("{function}: status kind {kind} is not available (no asynchronous steps)"),
            );
            Ok(Status::Discard)
        })
    }
    /// fmi2GetRealStatus.
    fn get_real_status(&mut self, kind: i32, value: &mut f64) -> Status;
    /// fmi2GetBooleanStatus.
    fn get_boolean_status(&mut self, kind: i32, value: &mut bool) -> Status {
        self.call("fmi2GetBooleanStatus", STEP | TERM, |_| {
            if kind != status_kind::TERMINATED {
                return Ok(Status::Discard);
            }
            *value = false;
            Ok(Status::Ok)
        })
    }

    /// fmi2GetFMUstate: a new snapshot, or `reuse` overwritten (then `Ok(None)`).
    fn get_fmu_state(
        &mut self,
        reuse: Option<&mut Self::Snapshot>,
    ) -> Result<Option<Self::Snapshot>, Status>;
    /// fmi2SetFMUstate.
    fn set_fmu_state(&mut self, snapshot: &mut Self::Snapshot) -> Status;
    /// The state checks of fmi2FreeFMUstate and the serialization functions around `body`,
    /// whose work needs no instance.
    fn state_function(
        &mut self,
        function: &str,
        body: impl FnOnce() -> Result<(), String>,
    ) -> Status {
        self.call(function, ANY_BUT_FATAL, |_| body().map(|_| Status::Ok))
    }
}

/// The check of [`Model::check_guid`] for a model whose GUID is `own`.
pub fn same_guid(given: Option<&str>, own: &str) -> Result<(), String> {
    if given == Some(own) {
        Ok(())
    } else {
        Err(format!(
            "GUID {} does not match this binary's {own}",
            given.unwrap_or("NULL")
        ))
    }
}
