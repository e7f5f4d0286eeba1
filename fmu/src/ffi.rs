//! The 34 FMI 2.0 functions (common and co-simulation): a thin `extern "C"` layer over
//! [`Instance`]. Each one turns the C arguments into Rust values and calls the instance inside
//! `catch_unwind`, so a panic becomes fmi2Fatal with a logged message instead of crossing the
//! boundary (which would abort the importer).
#![allow(unsafe_code)]

use std::ffi::{CStr, c_char, c_int};
use std::panic::{AssertUnwindSafe, catch_unwind};

use crate::fmi2_types::*;
use crate::instance::Instance;
use crate::logger::Logger;
use crate::model_description::guid;
use crate::resource::resource_dir;
use crate::snapshot::{SNAPSHOT_MAGIC, Snapshot};

fn panic_message(p: &(dyn std::any::Any + Send)) -> String {
    p.downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| p.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic payload".into())
}

/// Runs `f` on the instance `c` with panics caught: a NULL instance is fmi2Error, a panic
/// fmi2Fatal (logged, and the instance enters the Fatal state).
pub fn guard(
    c: Fmi2Component,
    function: &str,
    f: impl FnOnce(&mut Instance) -> Status,
) -> Fmi2Status {
    if c.is_null() {
        return Status::Error as Fmi2Status;
    }
    // SAFETY: a non-NULL component is a pointer this library returned from fmi2Instantiate
    // (FMI 2.0 §2.1.5: the importer passes it back unchanged until fmi2FreeInstance).
    let inst = unsafe { &mut *(c as *mut Instance) };
    match catch_unwind(AssertUnwindSafe(|| f(inst))) {
        Ok(s) => s as Fmi2Status,
        Err(p) => {
            let msg = panic_message(&*p);
            let _ = catch_unwind(AssertUnwindSafe(|| inst.on_panic(function, &msg)));
            Status::Fatal as Fmi2Status
        }
    }
}

/// A C string argument, `None` for NULL.
unsafe fn opt_str<'a>(s: Fmi2String) -> Option<&'a CStr> {
    // SAFETY: the caller passes NULL or a NUL-terminated string (FMI 2.0 §2.1.2).
    if s.is_null() {
        None
    } else {
        Some(unsafe { CStr::from_ptr(s) })
    }
}

/// A C array argument as a slice (empty for n = 0 or NULL).
unsafe fn slice<'a, T>(p: *const T, n: usize) -> Option<&'a [T]> {
    if n == 0 {
        Some(&[])
    } else if p.is_null() {
        None
    } else {
        // SAFETY: the importer passes arrays of n elements (FMI 2.0 §2.1.7).
        Some(unsafe { std::slice::from_raw_parts(p, n) })
    }
}

unsafe fn slice_mut<'a, T>(p: *mut T, n: usize) -> Option<&'a mut [T]> {
    if n == 0 {
        Some(&mut [])
    } else if p.is_null() {
        None
    } else {
        // SAFETY: as `slice`.
        Some(unsafe { std::slice::from_raw_parts_mut(p, n) })
    }
}

fn null_array(inst: &mut Instance, function: &str) -> Status {
    inst.unsupported(function, 0xff, "NULL array argument with a non-zero count")
}

/// fmi2GetTypesPlatform.
#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
    c"default".as_ptr()
}

/// fmi2GetVersion.
#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetVersion() -> *const c_char {
    c"2.0".as_ptr()
}

/// fmi2Instantiate: NULL on a NULL or empty instance name, a type other than co-simulation, a
/// wrong GUID, NULL callbacks or a NULL logger.
///
/// # Safety
/// Pointers as FMI 2.0 §2.1.5 requires.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2Instantiate(
    instance_name: Fmi2String,
    fmu_type: c_int,
    fmu_guid: Fmi2String,
    fmu_resource_location: Fmi2String,
    functions: *const Fmi2CallbackFunctions,
    _visible: Fmi2Boolean,
    logging_on: Fmi2Boolean,
) -> Fmi2Component {
    let r = catch_unwind(AssertUnwindSafe(|| {
        if functions.is_null() {
            return std::ptr::null_mut();
        }
        // SAFETY: non-NULL, points to the importer's callback struct; copied here.
        let callbacks = unsafe { *functions };
        if callbacks.logger.is_none() {
            return std::ptr::null_mut();
        }
        let name = unsafe { opt_str(instance_name) }
            .map(|s| s.to_owned())
            .unwrap_or_default();
        let log = Logger::new(callbacks, name.clone(), logging_on != 0);
        let reject = |why: String| {
            log.log(
                Status::Error,
                crate::logger::Category::Error,
                &format!("fmi2Instantiate: {why}"),
            );
            std::ptr::null_mut()
        };
        if name.as_bytes().iter().all(|b| b.is_ascii_whitespace()) {
            return reject("the instance name is NULL or empty".into());
        }
        if fmu_type != FMI2_CO_SIMULATION {
            return reject(format!(
                "fmuType {fmu_type} requested, but MultiContactDcm is a co-simulation FMU only \
                 (fmi2CoSimulation = 1)"
            ));
        }
        let g = unsafe { opt_str(fmu_guid) }.map(|s| s.to_string_lossy().into_owned());
        if g.as_deref() != Some(guid()) {
            return reject(format!(
                "GUID {} does not match this binary's {}",
                g.as_deref().unwrap_or("NULL"),
                guid()
            ));
        }
        let loc =
            unsafe { opt_str(fmu_resource_location) }.map(|s| s.to_string_lossy().into_owned());
        let resources = match resource_dir(loc.as_deref()) {
            Ok(r) => r,
            Err(why) => {
                log.log(
                    Status::Warning,
                    crate::logger::Category::Warning,
                    &format!("fmi2Instantiate: {why}; only absolute scenario paths will work"),
                );
                None
            }
        };
        let inst = Box::new(Instance::new(log, resources));
        Box::into_raw(inst) as Fmi2Component
    }));
    r.unwrap_or(std::ptr::null_mut())
}

/// fmi2FreeInstance: NULL is a no-op; allowed in every state.
///
/// # Safety
/// `c` is NULL or from fmi2Instantiate, not yet freed.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2FreeInstance(c: Fmi2Component) {
    if c.is_null() {
        return;
    }
    let _ = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: from Box::into_raw in fmi2Instantiate.
        drop(unsafe { Box::from_raw(c as *mut Instance) });
    }));
}

/// fmi2SetDebugLogging.
///
/// # Safety
/// FMI 2.0 pointers.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetDebugLogging(
    c: Fmi2Component,
    logging_on: Fmi2Boolean,
    n: usize,
    categories: *const Fmi2String,
) -> Fmi2Status {
    guard(c, "fmi2SetDebugLogging", |inst| {
        let Some(cats) = (unsafe { slice(categories, n) }) else {
            return null_array(inst, "fmi2SetDebugLogging");
        };
        let names: Vec<String> = cats
            .iter()
            .map(|&p| {
                unsafe { opt_str(p) }
                    .map(|s| s.to_string_lossy().into_owned())
                    .unwrap_or_default()
            })
            .collect();
        inst.set_debug_logging(logging_on != 0, &names)
    })
}

/// fmi2SetupExperiment.
///
/// # Safety
/// FMI 2.0 pointers.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetupExperiment(
    c: Fmi2Component,
    _tolerance_defined: Fmi2Boolean,
    _tolerance: Fmi2Real,
    start_time: Fmi2Real,
    stop_time_defined: Fmi2Boolean,
    stop_time: Fmi2Real,
) -> Fmi2Status {
    guard(c, "fmi2SetupExperiment", |inst| {
        inst.setup_experiment(start_time, (stop_time_defined != 0).then_some(stop_time))
    })
}

/// fmi2EnterInitializationMode.
///
/// # Safety
/// FMI 2.0 pointers.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2EnterInitializationMode(c: Fmi2Component) -> Fmi2Status {
    guard(c, "fmi2EnterInitializationMode", |i| {
        i.enter_initialization_mode()
    })
}

/// fmi2ExitInitializationMode: the planner runs here (unless an output was read in
/// initialization mode already).
///
/// # Safety
/// FMI 2.0 pointers.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2ExitInitializationMode(c: Fmi2Component) -> Fmi2Status {
    guard(c, "fmi2ExitInitializationMode", |i| {
        i.exit_initialization_mode()
    })
}

/// fmi2Terminate.
///
/// # Safety
/// FMI 2.0 pointers.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2Terminate(c: Fmi2Component) -> Fmi2Status {
    guard(c, "fmi2Terminate", |i| i.terminate())
}

/// fmi2Reset.
///
/// # Safety
/// FMI 2.0 pointers.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2Reset(c: Fmi2Component) -> Fmi2Status {
    guard(c, "fmi2Reset", |i| i.reset())
}

macro_rules! getter {
    ($name:ident, $cty:ty, $method:ident, $conv:expr, $rty:ty, $init:expr) => {
        /// FMI 2.0 getter.
        ///
        /// # Safety
        /// FMI 2.0 pointers.
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $name(
            c: Fmi2Component,
            vr: *const Fmi2ValueReference,
            n: usize,
            value: *mut $cty,
        ) -> Fmi2Status {
            guard(c, stringify!($name), |inst| {
                let (Some(vrs), Some(out)) =
                    (unsafe { slice(vr, n) }, unsafe { slice_mut(value, n) })
                else {
                    return null_array(inst, stringify!($name));
                };
                let mut tmp: Vec<$rty> = vec![$init; n];
                let s = inst.$method(vrs, &mut tmp);
                if s <= Status::Warning {
                    for (o, t) in out.iter_mut().zip(tmp) {
                        *o = $conv(t);
                    }
                }
                s
            })
        }
    };
}

getter!(fmi2GetInteger, Fmi2Integer, get_integer, |v: i32| v, i32, 0);
getter!(
    fmi2GetBoolean,
    Fmi2Boolean,
    get_boolean,
    |v: bool| v as Fmi2Boolean,
    bool,
    false
);

/// fmi2GetReal (written out: the closed loop calls it every step, so it allocates nothing).
///
/// # Safety
/// FMI 2.0 pointers.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetReal(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    n: usize,
    value: *mut Fmi2Real,
) -> Fmi2Status {
    guard(c, "fmi2GetReal", |inst| {
        let (Some(vrs), Some(out)) = (unsafe { slice(vr, n) }, unsafe { slice_mut(value, n) })
        else {
            return null_array(inst, "fmi2GetReal");
        };
        inst.get_real(vrs, out)
    })
}

/// fmi2GetString: the strings stay valid until that variable is set again, fmi2Reset or
/// fmi2FreeInstance.
///
/// # Safety
/// FMI 2.0 pointers.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetString(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    n: usize,
    value: *mut Fmi2String,
) -> Fmi2Status {
    guard(c, "fmi2GetString", |inst| {
        let (Some(vrs), Some(out)) = (unsafe { slice(vr, n) }, unsafe { slice_mut(value, n) })
        else {
            return null_array(inst, "fmi2GetString");
        };
        inst.get_string(vrs, out)
    })
}

/// fmi2SetReal.
///
/// # Safety
/// FMI 2.0 pointers.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetReal(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    n: usize,
    value: *const Fmi2Real,
) -> Fmi2Status {
    guard(c, "fmi2SetReal", |inst| {
        let (Some(vrs), Some(v)) = (unsafe { slice(vr, n) }, unsafe { slice(value, n) }) else {
            return null_array(inst, "fmi2SetReal");
        };
        inst.set_real(vrs, v)
    })
}

/// fmi2SetInteger.
///
/// # Safety
/// FMI 2.0 pointers.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetInteger(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    n: usize,
    value: *const Fmi2Integer,
) -> Fmi2Status {
    guard(c, "fmi2SetInteger", |inst| {
        let (Some(vrs), Some(v)) = (unsafe { slice(vr, n) }, unsafe { slice(value, n) }) else {
            return null_array(inst, "fmi2SetInteger");
        };
        inst.set_integer(vrs, v)
    })
}

/// fmi2SetBoolean.
///
/// # Safety
/// FMI 2.0 pointers.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetBoolean(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    n: usize,
    value: *const Fmi2Boolean,
) -> Fmi2Status {
    guard(c, "fmi2SetBoolean", |inst| {
        let (Some(vrs), Some(v)) = (unsafe { slice(vr, n) }, unsafe { slice(value, n) }) else {
            return null_array(inst, "fmi2SetBoolean");
        };
        let b: Vec<bool> = v.iter().map(|&x| x != 0).collect();
        inst.set_boolean(vrs, &b)
    })
}

/// fmi2SetString: the values are copied.
///
/// # Safety
/// FMI 2.0 pointers.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetString(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    n: usize,
    value: *const Fmi2String,
) -> Fmi2Status {
    guard(c, "fmi2SetString", |inst| {
        let (Some(vrs), Some(v)) = (unsafe { slice(vr, n) }, unsafe { slice(value, n) }) else {
            return null_array(inst, "fmi2SetString");
        };
        let s: Vec<Option<&[u8]>> = v
            .iter()
            .map(|&p| unsafe { opt_str(p) }.map(|c| c.to_bytes()))
            .collect();
        inst.set_string(vrs, &s)
    })
}

/// A snapshot pointer, checked for our magic number.
unsafe fn snapshot<'a>(p: Fmi2FmuState) -> Option<&'a mut Snapshot> {
    if p.is_null() {
        return None;
    }
    // SAFETY: a non-NULL FMU state is one this library handed out (Box<Snapshot>); the magic
    // number guards against stray pointers as far as that is possible.
    let s = unsafe { &mut *(p as *mut Snapshot) };
    (s.magic == SNAPSHOT_MAGIC).then_some(s)
}

/// fmi2GetFMUstate: a new state, or the one `*state` points to overwritten.
///
/// # Safety
/// FMI 2.0 pointers.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetFMUstate(c: Fmi2Component, state: *mut Fmi2FmuState) -> Fmi2Status {
    guard(c, "fmi2GetFMUstate", |inst| {
        if state.is_null() {
            return inst.unsupported("fmi2GetFMUstate", 0xff, "NULL FMUstate pointer");
        }
        // SAFETY: non-NULL out pointer.
        let reuse = unsafe { snapshot(*state) };
        match inst.get_fmu_state(reuse) {
            Ok(Some(snap)) => {
                unsafe { *state = Box::into_raw(Box::new(snap)) as Fmi2FmuState };
                Status::Ok
            }
            Ok(None) => Status::Ok,
            Err(s) => s,
        }
    })
}

/// fmi2SetFMUstate.
///
/// # Safety
/// FMI 2.0 pointers.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetFMUstate(c: Fmi2Component, state: Fmi2FmuState) -> Fmi2Status {
    guard(c, "fmi2SetFMUstate", |inst| {
        match unsafe { snapshot(state) } {
            Some(s) => inst.set_fmu_state(s),
            None => inst.unsupported("fmi2SetFMUstate", 0xff, "NULL or foreign FMUstate"),
        }
    })
}

/// fmi2FreeFMUstate: frees `*state` and sets it to NULL; NULL is a no-op.
///
/// # Safety
/// FMI 2.0 pointers.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2FreeFMUstate(
    c: Fmi2Component,
    state: *mut Fmi2FmuState,
) -> Fmi2Status {
    guard(c, "fmi2FreeFMUstate", |inst| {
        inst.state_function("fmi2FreeFMUstate", || {
            if state.is_null() || unsafe { (*state).is_null() } {
                return Ok(());
            }
            let p = unsafe { *state };
            if unsafe { snapshot(p) }.is_none() {
                return Err("foreign FMUstate".into());
            }
            // SAFETY: from Box::into_raw in fmi2GetFMUstate / fmi2DeSerializeFMUstate.
            drop(unsafe { Box::from_raw(p as *mut Snapshot) });
            unsafe { *state = std::ptr::null_mut() };
            Ok(())
        })
    })
}

/// fmi2SerializedFMUstateSize.
///
/// # Safety
/// FMI 2.0 pointers.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
    c: Fmi2Component,
    state: Fmi2FmuState,
    size: *mut usize,
) -> Fmi2Status {
    guard(c, "fmi2SerializedFMUstateSize", |inst| {
        inst.state_function("fmi2SerializedFMUstateSize", || {
            let s = unsafe { snapshot(state) }.ok_or("NULL or foreign FMUstate")?;
            if size.is_null() {
                return Err("NULL size pointer".into());
            }
            s.check_serializable()?;
            unsafe { *size = s.serialize().len() };
            Ok(())
        })
    })
}

/// fmi2SerializeFMUstate.
///
/// # Safety
/// FMI 2.0 pointers.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SerializeFMUstate(
    c: Fmi2Component,
    state: Fmi2FmuState,
    bytes: *mut Fmi2Byte,
    size: usize,
) -> Fmi2Status {
    guard(c, "fmi2SerializeFMUstate", |inst| {
        inst.state_function("fmi2SerializeFMUstate", || {
            let s = unsafe { snapshot(state) }.ok_or("NULL or foreign FMUstate")?;
            s.check_serializable()?;
            let data = s.serialize();
            if data.len() > size {
                return Err(format!(
                    "buffer of {size} bytes, the state needs {}",
                    data.len()
                ));
            }
            let out = unsafe { slice_mut(bytes as *mut u8, data.len()) }.ok_or("NULL buffer")?;
            out.copy_from_slice(&data);
            Ok(())
        })
    })
}

/// fmi2DeSerializeFMUstate: a new state (or `*state` overwritten).
///
/// # Safety
/// FMI 2.0 pointers.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
    c: Fmi2Component,
    bytes: *const Fmi2Byte,
    size: usize,
    state: *mut Fmi2FmuState,
) -> Fmi2Status {
    guard(c, "fmi2DeSerializeFMUstate", |inst| {
        inst.state_function("fmi2DeSerializeFMUstate", || {
            if state.is_null() {
                return Err("NULL FMUstate pointer".into());
            }
            let data = unsafe { slice(bytes as *const u8, size) }.ok_or("NULL buffer")?;
            let snap = Snapshot::deserialize(data)?;
            match unsafe { snapshot(*state) } {
                Some(old) => *old = snap,
                None => unsafe { *state = Box::into_raw(Box::new(snap)) as Fmi2FmuState },
            }
            Ok(())
        })
    })
}

/// fmi2GetDirectionalDerivative: not provided (providesDirectionalDerivative = false).
///
/// # Safety
/// FMI 2.0 pointers.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
    c: Fmi2Component,
    _v_unknown: *const Fmi2ValueReference,
    _n_unknown: usize,
    _v_known: *const Fmi2ValueReference,
    _n_known: usize,
    _dv_known: *const Fmi2Real,
    _dv_unknown: *mut Fmi2Real,
) -> Fmi2Status {
    guard(c, "fmi2GetDirectionalDerivative", |inst| {
        inst.unsupported(
            "fmi2GetDirectionalDerivative",
            Instance::GETTER_MASK,
            "directional derivatives are not provided (providesDirectionalDerivative=\"false\")",
        )
    })
}

/// fmi2SetRealInputDerivatives: not supported (canInterpolateInputs = false).
///
/// # Safety
/// FMI 2.0 pointers.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
    c: Fmi2Component,
    _vr: *const Fmi2ValueReference,
    _n: usize,
    _order: *const Fmi2Integer,
    _value: *const Fmi2Real,
) -> Fmi2Status {
    guard(c, "fmi2SetRealInputDerivatives", |inst| {
        inst.unsupported(
            "fmi2SetRealInputDerivatives",
            Instance::SETTER_MASK,
            "input derivatives are not supported (canInterpolateInputs=\"false\")",
        )
    })
}

/// fmi2GetRealOutputDerivatives: not supported (maxOutputDerivativeOrder = 0).
///
/// # Safety
/// FMI 2.0 pointers.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
    c: Fmi2Component,
    _vr: *const Fmi2ValueReference,
    _n: usize,
    _order: *const Fmi2Integer,
    _value: *mut Fmi2Real,
) -> Fmi2Status {
    guard(c, "fmi2GetRealOutputDerivatives", |inst| {
        inst.unsupported(
            "fmi2GetRealOutputDerivatives",
            Instance::OUTPUT_DERIVATIVE_MASK,
            "output derivatives are not provided (maxOutputDerivativeOrder=\"0\")",
        )
    })
}

/// fmi2DoStep.
///
/// # Safety
/// FMI 2.0 pointers.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2DoStep(
    c: Fmi2Component,
    current_communication_point: Fmi2Real,
    communication_step_size: Fmi2Real,
    _no_set_fmu_state_prior: Fmi2Boolean,
) -> Fmi2Status {
    guard(c, "fmi2DoStep", |i| {
        i.do_step(current_communication_point, communication_step_size)
    })
}

/// fmi2CancelStep: there is never a step in progress, so every call is an illegal sequence.
///
/// # Safety
/// FMI 2.0 pointers.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2CancelStep(c: Fmi2Component) -> Fmi2Status {
    guard(c, "fmi2CancelStep", |i| i.cancel_step())
}

/// fmi2GetStatus.
///
/// # Safety
/// FMI 2.0 pointers.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetStatus(
    c: Fmi2Component,
    kind: c_int,
    _value: *mut Fmi2Status,
) -> Fmi2Status {
    guard(c, "fmi2GetStatus", |i| {
        i.get_status_discard("fmi2GetStatus", kind)
    })
}

/// fmi2GetRealStatus: fmi2LastSuccessfulTime.
///
/// # Safety
/// FMI 2.0 pointers.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetRealStatus(
    c: Fmi2Component,
    kind: c_int,
    value: *mut Fmi2Real,
) -> Fmi2Status {
    guard(c, "fmi2GetRealStatus", |i| {
        let mut v = 0.0;
        let s = i.get_real_status(kind, &mut v);
        if s == Status::Ok && !value.is_null() {
            unsafe { *value = v };
        }
        s
    })
}

/// fmi2GetIntegerStatus: no integer status exists in FMI 2.0 (fmi2Discard).
///
/// # Safety
/// FMI 2.0 pointers.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetIntegerStatus(
    c: Fmi2Component,
    kind: c_int,
    _value: *mut Fmi2Integer,
) -> Fmi2Status {
    guard(c, "fmi2GetIntegerStatus", |i| {
        i.get_status_discard("fmi2GetIntegerStatus", kind)
    })
}

/// fmi2GetBooleanStatus: fmi2Terminated.
///
/// # Safety
/// FMI 2.0 pointers.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetBooleanStatus(
    c: Fmi2Component,
    kind: c_int,
    value: *mut Fmi2Boolean,
) -> Fmi2Status {
    guard(c, "fmi2GetBooleanStatus", |i| {
        let mut v = false;
        let s = i.get_boolean_status(kind, &mut v);
        if s == Status::Ok && !value.is_null() {
            unsafe { *value = v as Fmi2Boolean };
        }
        s
    })
}

/// fmi2GetStringStatus: fmi2PendingStatus is never available (fmi2Discard).
///
/// # Safety
/// FMI 2.0 pointers.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetStringStatus(
    c: Fmi2Component,
    kind: c_int,
    _value: *mut Fmi2String,
) -> Fmi2Status {
    guard(c, "fmi2GetStringStatus", |i| {
        i.get_status_discard("fmi2GetStringStatus", kind)
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::Mutex;

    static LOGGED: Mutex<Vec<(Fmi2Status, String)>> = Mutex::new(Vec::new());

    /// A logger with the fixed arguments plus the one argument of the "%s" format the FMU
    /// always passes. On x86-64 System V a call through the variadic pointer type passes these
    /// six pointer/integer arguments in the same registers, so it receives them unchanged.
    unsafe extern "C" fn record(
        _env: Fmi2ComponentEnvironment,
        _name: Fmi2String,
        status: Fmi2Status,
        _category: Fmi2String,
        _format: Fmi2String,
        message: Fmi2String,
    ) {
        let m = unsafe { CStr::from_ptr(message) }
            .to_string_lossy()
            .into_owned();
        LOGGED.lock().unwrap().push((status, m));
    }

    #[test]
    #[cfg(all(target_os = "linux", target_arch = "x86_64"))]
    fn a_panic_becomes_fmi2_fatal_with_a_log_line() {
        type Fixed = unsafe extern "C" fn(
            Fmi2ComponentEnvironment,
            Fmi2String,
            Fmi2Status,
            Fmi2String,
            Fmi2String,
            Fmi2String,
        );
        type Variadic = unsafe extern "C" fn(
            Fmi2ComponentEnvironment,
            Fmi2String,
            Fmi2Status,
            Fmi2String,
            Fmi2String,
            ...
        );
        // SAFETY: see `record`.
        let logger: Fmi2CallbackLogger =
            Some(unsafe { std::mem::transmute::<Fixed, Variadic>(record) });
        let cb = Fmi2CallbackFunctions {
            logger,
            allocate_memory: None,
            free_memory: None,
            step_finished: None,
            component_environment: std::ptr::null_mut(),
        };
        let log = Logger::new(cb, std::ffi::CString::new("p").unwrap(), true);
        let c = Box::into_raw(Box::new(Instance::new(log, None))) as Fmi2Component;
        let s = guard(c, "fmi2Test", |_| panic!("boom {}", 42));
        assert_eq!(s, Status::Fatal as Fmi2Status);
        let logged = LOGGED.lock().unwrap().clone();
        assert!(logged.contains(&(
            Status::Fatal as Fmi2Status,
            "fmi2Test: internal error (panic caught at the FMI boundary): boom 42".to_string()
        )));
        // Fatal is final: every further call is an illegal call sequence.
        let s = guard(c, "fmi2Reset", |i| i.reset());
        assert_eq!(s, Status::Error as Fmi2Status);
        assert!(
            LOGGED
                .lock()
                .unwrap()
                .last()
                .unwrap()
                .1
                .contains("got Fatal")
        );
        unsafe { fmi2FreeInstance(c) };
        assert_eq!(
            guard(std::ptr::null_mut(), "x", |_| Status::Ok),
            Status::Error as Fmi2Status
        );
    }
}
