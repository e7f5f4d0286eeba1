//! The C types of the FMI 2.0 standard headers (`fmi2TypesPlatform.h`, `fmi2FunctionTypes.h`),
//! written out here so an exported library links nothing else that exports symbols.

use std::ffi::{c_char, c_int, c_uint, c_void};

/// `fmi2Component`: the instance pointer handed to the importer.
pub type Fmi2Component = *mut c_void;
/// `fmi2ComponentEnvironment`: the importer's pointer, passed back to its logger.
pub type Fmi2ComponentEnvironment = *mut c_void;
/// `fmi2FMUstate`: a saved FMU state.
pub type Fmi2FmuState = *mut c_void;
/// `fmi2ValueReference`.
pub type Fmi2ValueReference = c_uint;
/// `fmi2Real`.
pub type Fmi2Real = f64;
/// `fmi2Integer`.
pub type Fmi2Integer = c_int;
/// `fmi2Boolean` (0 false, anything else true).
pub type Fmi2Boolean = c_int;
/// `fmi2String`.
pub type Fmi2String = *const c_char;
/// `fmi2Byte`.
pub type Fmi2Byte = c_char;

/// `fmi2Status`.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Status {
    /// fmi2OK.
    Ok = 0,
    /// fmi2Warning.
    Warning = 1,
    /// fmi2Discard.
    Discard = 2,
    /// fmi2Error.
    Error = 3,
    /// fmi2Fatal.
    Fatal = 4,
    /// fmi2Pending.
    Pending = 5,
}

/// `fmi2Status` as the C ABI passes it.
pub type Fmi2Status = c_int;

/// `fmi2Type`: fmi2ModelExchange.
pub const FMI2_MODEL_EXCHANGE: c_int = 0;
/// `fmi2Type`: fmi2CoSimulation.
pub const FMI2_CO_SIMULATION: c_int = 1;

/// `fmi2StatusKind` values.
pub mod status_kind {
    /// fmi2DoStepStatus.
    pub const DO_STEP_STATUS: i32 = 0;
    /// fmi2PendingStatus.
    pub const PENDING_STATUS: i32 = 1;
    /// fmi2LastSuccessfulTime.
    pub const LAST_SUCCESSFUL_TIME: i32 = 2;
    /// fmi2Terminated.
    pub const TERMINATED: i32 = 3;
}

/// `fmi2CallbackLogger` (C-variadic: the message is a printf format).
pub type Fmi2CallbackLogger = Option<
    unsafe extern "C" fn(
        Fmi2ComponentEnvironment,
        Fmi2String,
        Fmi2Status,
        Fmi2String,
        Fmi2String,
        ...
    ),
>;

/// `fmi2CallbackFunctions`. The FMU copies it at instantiation.
#[repr(C)]
#[derive(Clone, Copy)]
pub struct Fmi2CallbackFunctions {
    /// The importer's logger.
    pub logger: Fmi2CallbackLogger,
    /// `calloc`-like allocator (unused: Rust's allocator serves the FMU).
    pub allocate_memory: Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>,
    /// `free`-like deallocator (unused).
    pub free_memory: Option<unsafe extern "C" fn(*mut c_void)>,
    /// Asynchronous step notification (unused: steps are synchronous).
    pub step_finished: Option<unsafe extern "C" fn(Fmi2ComponentEnvironment, Fmi2Status)>,
    /// Passed back to the logger.
    pub component_environment: Fmi2ComponentEnvironment,
}

impl Fmi2CallbackFunctions {
    /// Callbacks with only `logger` set (`None`: no logging) and a null component
    /// environment: what an in-process host (tests, a probe) hands an instance.
    pub fn with_logger(logger: Fmi2CallbackLogger) -> Self {
        Self {
            logger,
            allocate_memory: None,
            free_memory: None,
            step_finished: None,
            component_environment: std::ptr::null_mut(),
        }
    }
}
