//! The 34 FMI 2.0 functions (common and co-simulation) as generic functions over a
//! [`Model`]: each turns the C arguments into Rust values and calls the model inside
//! `catch_unwind`, so a panic becomes fmi2Fatal with a logged message instead of crossing the
//! boundary (which would abort the importer). [`crate::export_fmi2`] exports them under their
//! C names for one model type; a cdylib invokes it once.
#![allow(unsafe_code)]

use std::ffi::{CStr, c_char, c_int};
use std::panic::{AssertUnwindSafe, catch_unwind};

use crate::logger::{LogCategory, Logger};
use crate::model::{Model, ModelSnapshot};
use crate::resource::resource_dir;
use crate::state as sm;
use crate::types::*;

fn panic_message(p: &(dyn std::any::Any + Send)) -> String {
    p.downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| p.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic payload".into())
}

/// Runs `f` on the instance `c` with panics caught: a NULL instance is fmi2Error, a panic
/// fmi2Fatal (logged, and the instance enters the Fatal state).
pub fn guard<M: Model>(
    c: Fmi2Component,
    function: &str,
    f: impl FnOnce(&mut M) -> Status,
) -> Fmi2Status {
    if c.is_null() {
        return Status::Error as Fmi2Status;
    }
    // SAFETY: a non-NULL component is a pointer this library returned from fmi2Instantiate
    // (FMI 2.0 §2.1.5: the importer passes it back unchanged until fmi2FreeInstance).
    let inst = unsafe { &mut *(c as *mut M) };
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

fn null_array<M: Model>(inst: &mut M, function: &str) -> Status {
    inst.unsupported(function, 0xff, "NULL array argument with a non-zero count")
}

/// fmi2GetTypesPlatform.
pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
    c"default".as_ptr()
}

/// fmi2GetVersion.
pub extern "C" fn fmi2GetVersion() -> *const c_char {
    c"2.0".as_ptr()
}

/// fmi2Instantiate: NULL on a NULL or empty instance name, a type other than co-simulation, a
/// wrong GUID, NULL callbacks or a NULL logger.
///
/// # Safety
/// Pointers as FMI 2.0 §2.1.5 requires.
pub unsafe fn fmi2Instantiate<M: Model>(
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
        let log = Logger::<M::Category>::new(callbacks, name.clone(), logging_on != 0);
        let reject = |why: String| {
            log.log(
                Status::Error,
                <M::Category as LogCategory>::ERROR,
                &format!("fmi2Instantiate: {why}"),
            );
            std::ptr::null_mut()
        };
        if name.as_bytes().iter().all(|b| b.is_ascii_whitespace()) {
            return reject("the instance name is NULL or empty".into());
        }
        if fmu_type != FMI2_CO_SIMULATION {
            return reject(format!(
                "fmuType {fmu_type} requested, but {} is a co-simulation FMU only \
                 (fmi2CoSimulation = 1)",
                M::MODEL_IDENTIFIER
            ));
        }
        let loc =
            unsafe { opt_str(fmu_resource_location) }.map(|s| s.to_string_lossy().into_owned());
        let (resources, location_problem) = match resource_dir(loc.as_deref()) {
            Ok(r) => (r, None),
            Err(why) => (None, Some(why)),
        };
        let g = unsafe { opt_str(fmu_guid) }.map(|s| s.to_string_lossy().into_owned());
        if let Err(why) = M::check_guid(g.as_deref(), resources.as_deref()) {
            return reject(why);
        }
        if let Some(why) = location_problem {
            log.log(
                Status::Warning,
                <M::Category as LogCategory>::WARNING,
                &format!("fmi2Instantiate: {why}; only absolute scenario paths will work"),
            );
        }
        let inst = Box::new(M::new(log, resources));
        Box::into_raw(inst) as Fmi2Component
    }));
    r.unwrap_or(std::ptr::null_mut())
}

/// fmi2FreeInstance: NULL is a no-op; allowed in every state.
///
/// # Safety
/// `c` is NULL or from fmi2Instantiate, not yet freed.
pub unsafe fn fmi2FreeInstance<M: Model>(c: Fmi2Component) {
    if c.is_null() {
        return;
    }
    let _ = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: from Box::into_raw in fmi2Instantiate.
        drop(unsafe { Box::from_raw(c as *mut M) });
    }));
}

/// fmi2SetDebugLogging.
///
/// # Safety
/// FMI 2.0 pointers.
pub unsafe fn fmi2SetDebugLogging<M: Model>(
    c: Fmi2Component,
    logging_on: Fmi2Boolean,
    n: usize,
    categories: *const Fmi2String,
) -> Fmi2Status {
    guard::<M>(c, "fmi2SetDebugLogging", |inst| {
        let Some(cats) = (unsafe { slice(categories, n) }) else {
            return null_array::<M>(inst, "fmi2SetDebugLogging");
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
pub unsafe fn fmi2SetupExperiment<M: Model>(
    c: Fmi2Component,
    _tolerance_defined: Fmi2Boolean,
    _tolerance: Fmi2Real,
    start_time: Fmi2Real,
    stop_time_defined: Fmi2Boolean,
    stop_time: Fmi2Real,
) -> Fmi2Status {
    guard::<M>(c, "fmi2SetupExperiment", |inst| {
        inst.setup_experiment(start_time, (stop_time_defined != 0).then_some(stop_time))
    })
}

/// fmi2EnterInitializationMode.
///
/// # Safety
/// FMI 2.0 pointers.
pub unsafe fn fmi2EnterInitializationMode<M: Model>(c: Fmi2Component) -> Fmi2Status {
    guard::<M>(c, "fmi2EnterInitializationMode", |i| {
        i.enter_initialization_mode()
    })
}

/// fmi2ExitInitializationMode: the planner runs here (unless an output was read in
/// initialization mode already).
///
/// # Safety
/// FMI 2.0 pointers.
pub unsafe fn fmi2ExitInitializationMode<M: Model>(c: Fmi2Component) -> Fmi2Status {
    guard::<M>(c, "fmi2ExitInitializationMode", |i| {
        i.exit_initialization_mode()
    })
}

/// fmi2Terminate.
///
/// # Safety
/// FMI 2.0 pointers.
pub unsafe fn fmi2Terminate<M: Model>(c: Fmi2Component) -> Fmi2Status {
    guard::<M>(c, "fmi2Terminate", |i| i.terminate())
}

/// fmi2Reset.
///
/// # Safety
/// FMI 2.0 pointers.
pub unsafe fn fmi2Reset<M: Model>(c: Fmi2Component) -> Fmi2Status {
    guard::<M>(c, "fmi2Reset", |i| i.reset())
}

macro_rules! getter {
    ($name:ident, $cty:ty, $method:ident, $conv:expr, $rty:ty, $init:expr) => {
        /// FMI 2.0 getter.
        ///
        /// # Safety
        /// FMI 2.0 pointers.
        pub unsafe fn $name<M: Model>(
            c: Fmi2Component,
            vr: *const Fmi2ValueReference,
            n: usize,
            value: *mut $cty,
        ) -> Fmi2Status {
            guard::<M>(c, stringify!($name), |inst| {
                let (Some(vrs), Some(out)) =
                    (unsafe { slice(vr, n) }, unsafe { slice_mut(value, n) })
                else {
                    return null_array::<M>(inst, stringify!($name));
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
pub unsafe fn fmi2GetReal<M: Model>(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    n: usize,
    value: *mut Fmi2Real,
) -> Fmi2Status {
    guard::<M>(c, "fmi2GetReal", |inst| {
        let (Some(vrs), Some(out)) = (unsafe { slice(vr, n) }, unsafe { slice_mut(value, n) })
        else {
            return null_array::<M>(inst, "fmi2GetReal");
        };
        inst.get_real(vrs, out)
    })
}

/// fmi2GetString: the strings stay valid until that variable is set again, fmi2Reset or
/// fmi2FreeInstance.
///
/// # Safety
/// FMI 2.0 pointers.
pub unsafe fn fmi2GetString<M: Model>(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    n: usize,
    value: *mut Fmi2String,
) -> Fmi2Status {
    guard::<M>(c, "fmi2GetString", |inst| {
        let (Some(vrs), Some(out)) = (unsafe { slice(vr, n) }, unsafe { slice_mut(value, n) })
        else {
            return null_array::<M>(inst, "fmi2GetString");
        };
        inst.get_string(vrs, out)
    })
}

/// fmi2SetReal.
///
/// # Safety
/// FMI 2.0 pointers.
pub unsafe fn fmi2SetReal<M: Model>(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    n: usize,
    value: *const Fmi2Real,
) -> Fmi2Status {
    guard::<M>(c, "fmi2SetReal", |inst| {
        let (Some(vrs), Some(v)) = (unsafe { slice(vr, n) }, unsafe { slice(value, n) }) else {
            return null_array::<M>(inst, "fmi2SetReal");
        };
        inst.set_real(vrs, v)
    })
}

/// fmi2SetInteger.
///
/// # Safety
/// FMI 2.0 pointers.
pub unsafe fn fmi2SetInteger<M: Model>(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    n: usize,
    value: *const Fmi2Integer,
) -> Fmi2Status {
    guard::<M>(c, "fmi2SetInteger", |inst| {
        let (Some(vrs), Some(v)) = (unsafe { slice(vr, n) }, unsafe { slice(value, n) }) else {
            return null_array::<M>(inst, "fmi2SetInteger");
        };
        inst.set_integer(vrs, v)
    })
}

/// fmi2SetBoolean.
///
/// # Safety
/// FMI 2.0 pointers.
pub unsafe fn fmi2SetBoolean<M: Model>(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    n: usize,
    value: *const Fmi2Boolean,
) -> Fmi2Status {
    guard::<M>(c, "fmi2SetBoolean", |inst| {
        let (Some(vrs), Some(v)) = (unsafe { slice(vr, n) }, unsafe { slice(value, n) }) else {
            return null_array::<M>(inst, "fmi2SetBoolean");
        };
        let b: Vec<bool> = v.iter().map(|&x| x != 0).collect();
        inst.set_boolean(vrs, &b)
    })
}

/// fmi2SetString: the values are copied.
///
/// # Safety
/// FMI 2.0 pointers.
pub unsafe fn fmi2SetString<M: Model>(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    n: usize,
    value: *const Fmi2String,
) -> Fmi2Status {
    guard::<M>(c, "fmi2SetString", |inst| {
        let (Some(vrs), Some(v)) = (unsafe { slice(vr, n) }, unsafe { slice(value, n) }) else {
            return null_array::<M>(inst, "fmi2SetString");
        };
        let s: Vec<Option<&[u8]>> = v
            .iter()
            .map(|&p| unsafe { opt_str(p) }.map(|c| c.to_bytes()))
            .collect();
        inst.set_string(vrs, &s)
    })
}

/// A snapshot pointer, checked for our magic number.
unsafe fn snapshot<'a, S: ModelSnapshot>(p: Fmi2FmuState) -> Option<&'a mut S> {
    if p.is_null() {
        return None;
    }
    // SAFETY: a non-NULL FMU state is one this library handed out (Box<Snapshot>); the magic
    // number guards against stray pointers as far as that is possible.
    let s = unsafe { &mut *(p as *mut S) };
    s.is_ours().then_some(s)
}

/// fmi2GetFMUstate: a new state, or the one `*state` points to overwritten.
///
/// # Safety
/// FMI 2.0 pointers.
pub unsafe fn fmi2GetFMUstate<M: Model>(c: Fmi2Component, state: *mut Fmi2FmuState) -> Fmi2Status {
    guard::<M>(c, "fmi2GetFMUstate", |inst| {
        if state.is_null() {
            return inst.unsupported("fmi2GetFMUstate", 0xff, "NULL FMUstate pointer");
        }
        // SAFETY: non-NULL out pointer.
        let reuse = unsafe { snapshot::<M::Snapshot>(*state) };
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
pub unsafe fn fmi2SetFMUstate<M: Model>(c: Fmi2Component, state: Fmi2FmuState) -> Fmi2Status {
    guard::<M>(c, "fmi2SetFMUstate", |inst| {
        match unsafe { snapshot::<M::Snapshot>(state) } {
            Some(s) => inst.set_fmu_state(s),
            None => inst.unsupported("fmi2SetFMUstate", 0xff, "NULL or foreign FMUstate"),
        }
    })
}

/// fmi2FreeFMUstate: frees `*state` and sets it to NULL; NULL is a no-op.
///
/// # Safety
/// FMI 2.0 pointers.
pub unsafe fn fmi2FreeFMUstate<M: Model>(c: Fmi2Component, state: *mut Fmi2FmuState) -> Fmi2Status {
    guard::<M>(c, "fmi2FreeFMUstate", |inst| {
        inst.state_function("fmi2FreeFMUstate", || {
            if state.is_null() || unsafe { (*state).is_null() } {
                return Ok(());
            }
            let p = unsafe { *state };
            if unsafe { snapshot::<M::Snapshot>(p) }.is_none() {
                return Err("foreign FMUstate".into());
            }
            // SAFETY: from Box::into_raw in fmi2GetFMUstate / fmi2DeSerializeFMUstate.
            drop(unsafe { Box::from_raw(p as *mut M::Snapshot) });
            unsafe { *state = std::ptr::null_mut() };
            Ok(())
        })
    })
}

/// fmi2SerializedFMUstateSize.
///
/// # Safety
/// FMI 2.0 pointers.
pub unsafe fn fmi2SerializedFMUstateSize<M: Model>(
    c: Fmi2Component,
    state: Fmi2FmuState,
    size: *mut usize,
) -> Fmi2Status {
    guard::<M>(c, "fmi2SerializedFMUstateSize", |inst| {
        inst.state_function("fmi2SerializedFMUstateSize", || {
            let s = unsafe { snapshot::<M::Snapshot>(state) }.ok_or("NULL or foreign FMUstate")?;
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
pub unsafe fn fmi2SerializeFMUstate<M: Model>(
    c: Fmi2Component,
    state: Fmi2FmuState,
    bytes: *mut Fmi2Byte,
    size: usize,
) -> Fmi2Status {
    guard::<M>(c, "fmi2SerializeFMUstate", |inst| {
        inst.state_function("fmi2SerializeFMUstate", || {
            let s = unsafe { snapshot::<M::Snapshot>(state) }.ok_or("NULL or foreign FMUstate")?;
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
pub unsafe fn fmi2DeSerializeFMUstate<M: Model>(
    c: Fmi2Component,
    bytes: *const Fmi2Byte,
    size: usize,
    state: *mut Fmi2FmuState,
) -> Fmi2Status {
    guard::<M>(c, "fmi2DeSerializeFMUstate", |inst| {
        inst.state_function("fmi2DeSerializeFMUstate", || {
            if state.is_null() {
                return Err("NULL FMUstate pointer".into());
            }
            let data = unsafe { slice(bytes as *const u8, size) }.ok_or("NULL buffer")?;
            let snap = M::Snapshot::deserialize(data)?;
            match unsafe { snapshot::<M::Snapshot>(*state) } {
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
pub unsafe fn fmi2GetDirectionalDerivative<M: Model>(
    c: Fmi2Component,
    _v_unknown: *const Fmi2ValueReference,
    _n_unknown: usize,
    _v_known: *const Fmi2ValueReference,
    _n_known: usize,
    _dv_known: *const Fmi2Real,
    _dv_unknown: *mut Fmi2Real,
) -> Fmi2Status {
    guard::<M>(c, "fmi2GetDirectionalDerivative", |inst| {
        inst.unsupported(
            "fmi2GetDirectionalDerivative",
            sm::GETTERS,
            "directional derivatives are not provided (providesDirectionalDerivative=\"false\")",
        )
    })
}

/// fmi2SetRealInputDerivatives: not supported (canInterpolateInputs = false).
///
/// # Safety
/// FMI 2.0 pointers.
pub unsafe fn fmi2SetRealInputDerivatives<M: Model>(
    c: Fmi2Component,
    _vr: *const Fmi2ValueReference,
    _n: usize,
    _order: *const Fmi2Integer,
    _value: *const Fmi2Real,
) -> Fmi2Status {
    guard::<M>(c, "fmi2SetRealInputDerivatives", |inst| {
        inst.unsupported(
            "fmi2SetRealInputDerivatives",
            sm::SETTERS,
            "input derivatives are not supported (canInterpolateInputs=\"false\")",
        )
    })
}

/// fmi2GetRealOutputDerivatives: not supported (maxOutputDerivativeOrder = 0).
///
/// # Safety
/// FMI 2.0 pointers.
pub unsafe fn fmi2GetRealOutputDerivatives<M: Model>(
    c: Fmi2Component,
    _vr: *const Fmi2ValueReference,
    _n: usize,
    _order: *const Fmi2Integer,
    _value: *mut Fmi2Real,
) -> Fmi2Status {
    guard::<M>(c, "fmi2GetRealOutputDerivatives", |inst| {
        inst.unsupported(
            "fmi2GetRealOutputDerivatives",
            sm::OUTPUT_DERIVATIVES,
            "output derivatives are not provided (maxOutputDerivativeOrder=\"0\")",
        )
    })
}

/// fmi2DoStep.
///
/// # Safety
/// FMI 2.0 pointers.
pub unsafe fn fmi2DoStep<M: Model>(
    c: Fmi2Component,
    current_communication_point: Fmi2Real,
    communication_step_size: Fmi2Real,
    _no_set_fmu_state_prior: Fmi2Boolean,
) -> Fmi2Status {
    guard::<M>(c, "fmi2DoStep", |i| {
        i.do_step(current_communication_point, communication_step_size)
    })
}

/// fmi2CancelStep: there is never a step in progress, so every call is an illegal sequence.
///
/// # Safety
/// FMI 2.0 pointers.
pub unsafe fn fmi2CancelStep<M: Model>(c: Fmi2Component) -> Fmi2Status {
    guard::<M>(c, "fmi2CancelStep", |i| i.cancel_step())
}

/// fmi2GetStatus.
///
/// # Safety
/// FMI 2.0 pointers.
pub unsafe fn fmi2GetStatus<M: Model>(
    c: Fmi2Component,
    kind: c_int,
    _value: *mut Fmi2Status,
) -> Fmi2Status {
    guard::<M>(c, "fmi2GetStatus", |i| {
        i.get_status_discard("fmi2GetStatus", kind)
    })
}

/// fmi2GetRealStatus: fmi2LastSuccessfulTime.
///
/// # Safety
/// FMI 2.0 pointers.
pub unsafe fn fmi2GetRealStatus<M: Model>(
    c: Fmi2Component,
    kind: c_int,
    value: *mut Fmi2Real,
) -> Fmi2Status {
    guard::<M>(c, "fmi2GetRealStatus", |i| {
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
pub unsafe fn fmi2GetIntegerStatus<M: Model>(
    c: Fmi2Component,
    kind: c_int,
    _value: *mut Fmi2Integer,
) -> Fmi2Status {
    guard::<M>(c, "fmi2GetIntegerStatus", |i| {
        i.get_status_discard("fmi2GetIntegerStatus", kind)
    })
}

/// fmi2GetBooleanStatus: fmi2Terminated.
///
/// # Safety
/// FMI 2.0 pointers.
pub unsafe fn fmi2GetBooleanStatus<M: Model>(
    c: Fmi2Component,
    kind: c_int,
    value: *mut Fmi2Boolean,
) -> Fmi2Status {
    guard::<M>(c, "fmi2GetBooleanStatus", |i| {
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
pub unsafe fn fmi2GetStringStatus<M: Model>(
    c: Fmi2Component,
    kind: c_int,
    _value: *mut Fmi2String,
) -> Fmi2Status {
    guard::<M>(c, "fmi2GetStringStatus", |i| {
        i.get_status_discard("fmi2GetStringStatus", kind)
    })
}

/// Exports the 34 FMI 2.0 functions (`fmi2GetTypesPlatform` … `fmi2GetStringStatus`) for the
/// model type given, each a call of the generic function of the same name in [`crate::ffi`].
/// Invoke it once, at the root of a cdylib whose lints allow `unsafe_code` and
/// `non_snake_case` there.
#[macro_export]
macro_rules! export_fmi2 {
    ($model:ty) => {
        /// fmi2GetTypesPlatform.
        #[unsafe(no_mangle)]
        pub extern "C" fn fmi2GetTypesPlatform() -> *const ::std::ffi::c_char {
            $crate::ffi::fmi2GetTypesPlatform()
        }
        /// fmi2GetVersion.
        #[unsafe(no_mangle)]
        pub extern "C" fn fmi2GetVersion() -> *const ::std::ffi::c_char {
            $crate::ffi::fmi2GetVersion()
        }
        /// fmi2Instantiate.
        ///
        /// # Safety
        /// Pointers as FMI 2.0 requires.
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2Instantiate(
            instance_name: $crate::types::Fmi2String,
            fmu_type: ::std::ffi::c_int,
            fmu_guid: $crate::types::Fmi2String,
            fmu_resource_location: $crate::types::Fmi2String,
            functions: *const $crate::types::Fmi2CallbackFunctions,
            _visible: $crate::types::Fmi2Boolean,
            logging_on: $crate::types::Fmi2Boolean,
        ) -> $crate::types::Fmi2Component {
            unsafe {
                $crate::ffi::fmi2Instantiate::<$model>(
                    instance_name,
                    fmu_type,
                    fmu_guid,
                    fmu_resource_location,
                    functions,
                    _visible,
                    logging_on,
                )
            }
        }
        /// fmi2FreeInstance.
        ///
        /// # Safety
        /// Pointers as FMI 2.0 requires.
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2FreeInstance(c: $crate::types::Fmi2Component) {
            unsafe { $crate::ffi::fmi2FreeInstance::<$model>(c) }
        }
        /// fmi2SetDebugLogging.
        ///
        /// # Safety
        /// Pointers as FMI 2.0 requires.
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2SetDebugLogging(
            c: $crate::types::Fmi2Component,
            logging_on: $crate::types::Fmi2Boolean,
            n: usize,
            categories: *const $crate::types::Fmi2String,
        ) -> $crate::types::Fmi2Status {
            unsafe { $crate::ffi::fmi2SetDebugLogging::<$model>(c, logging_on, n, categories) }
        }
        /// fmi2SetupExperiment.
        ///
        /// # Safety
        /// Pointers as FMI 2.0 requires.
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2SetupExperiment(
            c: $crate::types::Fmi2Component,
            _tolerance_defined: $crate::types::Fmi2Boolean,
            _tolerance: $crate::types::Fmi2Real,
            start_time: $crate::types::Fmi2Real,
            stop_time_defined: $crate::types::Fmi2Boolean,
            stop_time: $crate::types::Fmi2Real,
        ) -> $crate::types::Fmi2Status {
            unsafe {
                $crate::ffi::fmi2SetupExperiment::<$model>(
                    c,
                    _tolerance_defined,
                    _tolerance,
                    start_time,
                    stop_time_defined,
                    stop_time,
                )
            }
        }
        /// fmi2EnterInitializationMode.
        ///
        /// # Safety
        /// Pointers as FMI 2.0 requires.
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2EnterInitializationMode(
            c: $crate::types::Fmi2Component,
        ) -> $crate::types::Fmi2Status {
            unsafe { $crate::ffi::fmi2EnterInitializationMode::<$model>(c) }
        }
        /// fmi2ExitInitializationMode.
        ///
        /// # Safety
        /// Pointers as FMI 2.0 requires.
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2ExitInitializationMode(
            c: $crate::types::Fmi2Component,
        ) -> $crate::types::Fmi2Status {
            unsafe { $crate::ffi::fmi2ExitInitializationMode::<$model>(c) }
        }
        /// fmi2Terminate.
        ///
        /// # Safety
        /// Pointers as FMI 2.0 requires.
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2Terminate(
            c: $crate::types::Fmi2Component,
        ) -> $crate::types::Fmi2Status {
            unsafe { $crate::ffi::fmi2Terminate::<$model>(c) }
        }
        /// fmi2Reset.
        ///
        /// # Safety
        /// Pointers as FMI 2.0 requires.
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2Reset(
            c: $crate::types::Fmi2Component,
        ) -> $crate::types::Fmi2Status {
            unsafe { $crate::ffi::fmi2Reset::<$model>(c) }
        }
        /// fmi2GetReal.
        ///
        /// # Safety
        /// Pointers as FMI 2.0 requires.
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2GetReal(
            c: $crate::types::Fmi2Component,
            vr: *const $crate::types::Fmi2ValueReference,
            n: usize,
            value: *mut $crate::types::Fmi2Real,
        ) -> $crate::types::Fmi2Status {
            unsafe { $crate::ffi::fmi2GetReal::<$model>(c, vr, n, value) }
        }
        /// fmi2GetString.
        ///
        /// # Safety
        /// Pointers as FMI 2.0 requires.
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2GetString(
            c: $crate::types::Fmi2Component,
            vr: *const $crate::types::Fmi2ValueReference,
            n: usize,
            value: *mut $crate::types::Fmi2String,
        ) -> $crate::types::Fmi2Status {
            unsafe { $crate::ffi::fmi2GetString::<$model>(c, vr, n, value) }
        }
        /// fmi2SetReal.
        ///
        /// # Safety
        /// Pointers as FMI 2.0 requires.
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2SetReal(
            c: $crate::types::Fmi2Component,
            vr: *const $crate::types::Fmi2ValueReference,
            n: usize,
            value: *const $crate::types::Fmi2Real,
        ) -> $crate::types::Fmi2Status {
            unsafe { $crate::ffi::fmi2SetReal::<$model>(c, vr, n, value) }
        }
        /// fmi2SetInteger.
        ///
        /// # Safety
        /// Pointers as FMI 2.0 requires.
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2SetInteger(
            c: $crate::types::Fmi2Component,
            vr: *const $crate::types::Fmi2ValueReference,
            n: usize,
            value: *const $crate::types::Fmi2Integer,
        ) -> $crate::types::Fmi2Status {
            unsafe { $crate::ffi::fmi2SetInteger::<$model>(c, vr, n, value) }
        }
        /// fmi2SetBoolean.
        ///
        /// # Safety
        /// Pointers as FMI 2.0 requires.
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2SetBoolean(
            c: $crate::types::Fmi2Component,
            vr: *const $crate::types::Fmi2ValueReference,
            n: usize,
            value: *const $crate::types::Fmi2Boolean,
        ) -> $crate::types::Fmi2Status {
            unsafe { $crate::ffi::fmi2SetBoolean::<$model>(c, vr, n, value) }
        }
        /// fmi2SetString.
        ///
        /// # Safety
        /// Pointers as FMI 2.0 requires.
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2SetString(
            c: $crate::types::Fmi2Component,
            vr: *const $crate::types::Fmi2ValueReference,
            n: usize,
            value: *const $crate::types::Fmi2String,
        ) -> $crate::types::Fmi2Status {
            unsafe { $crate::ffi::fmi2SetString::<$model>(c, vr, n, value) }
        }
        /// fmi2GetFMUstate.
        ///
        /// # Safety
        /// Pointers as FMI 2.0 requires.
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2GetFMUstate(
            c: $crate::types::Fmi2Component,
            state: *mut $crate::types::Fmi2FmuState,
        ) -> $crate::types::Fmi2Status {
            unsafe { $crate::ffi::fmi2GetFMUstate::<$model>(c, state) }
        }
        /// fmi2SetFMUstate.
        ///
        /// # Safety
        /// Pointers as FMI 2.0 requires.
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2SetFMUstate(
            c: $crate::types::Fmi2Component,
            state: $crate::types::Fmi2FmuState,
        ) -> $crate::types::Fmi2Status {
            unsafe { $crate::ffi::fmi2SetFMUstate::<$model>(c, state) }
        }
        /// fmi2FreeFMUstate.
        ///
        /// # Safety
        /// Pointers as FMI 2.0 requires.
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2FreeFMUstate(
            c: $crate::types::Fmi2Component,
            state: *mut $crate::types::Fmi2FmuState,
        ) -> $crate::types::Fmi2Status {
            unsafe { $crate::ffi::fmi2FreeFMUstate::<$model>(c, state) }
        }
        /// fmi2SerializedFMUstateSize.
        ///
        /// # Safety
        /// Pointers as FMI 2.0 requires.
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
            c: $crate::types::Fmi2Component,
            state: $crate::types::Fmi2FmuState,
            size: *mut usize,
        ) -> $crate::types::Fmi2Status {
            unsafe { $crate::ffi::fmi2SerializedFMUstateSize::<$model>(c, state, size) }
        }
        /// fmi2SerializeFMUstate.
        ///
        /// # Safety
        /// Pointers as FMI 2.0 requires.
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2SerializeFMUstate(
            c: $crate::types::Fmi2Component,
            state: $crate::types::Fmi2FmuState,
            bytes: *mut $crate::types::Fmi2Byte,
            size: usize,
        ) -> $crate::types::Fmi2Status {
            unsafe { $crate::ffi::fmi2SerializeFMUstate::<$model>(c, state, bytes, size) }
        }
        /// fmi2DeSerializeFMUstate.
        ///
        /// # Safety
        /// Pointers as FMI 2.0 requires.
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
            c: $crate::types::Fmi2Component,
            bytes: *const $crate::types::Fmi2Byte,
            size: usize,
            state: *mut $crate::types::Fmi2FmuState,
        ) -> $crate::types::Fmi2Status {
            unsafe { $crate::ffi::fmi2DeSerializeFMUstate::<$model>(c, bytes, size, state) }
        }
        /// fmi2GetDirectionalDerivative.
        ///
        /// # Safety
        /// Pointers as FMI 2.0 requires.
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
            c: $crate::types::Fmi2Component,
            _v_unknown: *const $crate::types::Fmi2ValueReference,
            _n_unknown: usize,
            _v_known: *const $crate::types::Fmi2ValueReference,
            _n_known: usize,
            _dv_known: *const $crate::types::Fmi2Real,
            _dv_unknown: *mut $crate::types::Fmi2Real,
        ) -> $crate::types::Fmi2Status {
            unsafe {
                $crate::ffi::fmi2GetDirectionalDerivative::<$model>(
                    c,
                    _v_unknown,
                    _n_unknown,
                    _v_known,
                    _n_known,
                    _dv_known,
                    _dv_unknown,
                )
            }
        }
        /// fmi2SetRealInputDerivatives.
        ///
        /// # Safety
        /// Pointers as FMI 2.0 requires.
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
            c: $crate::types::Fmi2Component,
            _vr: *const $crate::types::Fmi2ValueReference,
            _n: usize,
            _order: *const $crate::types::Fmi2Integer,
            _value: *const $crate::types::Fmi2Real,
        ) -> $crate::types::Fmi2Status {
            unsafe {
                $crate::ffi::fmi2SetRealInputDerivatives::<$model>(c, _vr, _n, _order, _value)
            }
        }
        /// fmi2GetRealOutputDerivatives.
        ///
        /// # Safety
        /// Pointers as FMI 2.0 requires.
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
            c: $crate::types::Fmi2Component,
            _vr: *const $crate::types::Fmi2ValueReference,
            _n: usize,
            _order: *const $crate::types::Fmi2Integer,
            _value: *mut $crate::types::Fmi2Real,
        ) -> $crate::types::Fmi2Status {
            unsafe {
                $crate::ffi::fmi2GetRealOutputDerivatives::<$model>(c, _vr, _n, _order, _value)
            }
        }
        /// fmi2DoStep.
        ///
        /// # Safety
        /// Pointers as FMI 2.0 requires.
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2DoStep(
            c: $crate::types::Fmi2Component,
            current_communication_point: $crate::types::Fmi2Real,
            communication_step_size: $crate::types::Fmi2Real,
            _no_set_fmu_state_prior: $crate::types::Fmi2Boolean,
        ) -> $crate::types::Fmi2Status {
            unsafe {
                $crate::ffi::fmi2DoStep::<$model>(
                    c,
                    current_communication_point,
                    communication_step_size,
                    _no_set_fmu_state_prior,
                )
            }
        }
        /// fmi2CancelStep.
        ///
        /// # Safety
        /// Pointers as FMI 2.0 requires.
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2CancelStep(
            c: $crate::types::Fmi2Component,
        ) -> $crate::types::Fmi2Status {
            unsafe { $crate::ffi::fmi2CancelStep::<$model>(c) }
        }
        /// fmi2GetStatus.
        ///
        /// # Safety
        /// Pointers as FMI 2.0 requires.
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2GetStatus(
            c: $crate::types::Fmi2Component,
            kind: ::std::ffi::c_int,
            _value: *mut $crate::types::Fmi2Status,
        ) -> $crate::types::Fmi2Status {
            unsafe { $crate::ffi::fmi2GetStatus::<$model>(c, kind, _value) }
        }
        /// fmi2GetRealStatus.
        ///
        /// # Safety
        /// Pointers as FMI 2.0 requires.
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2GetRealStatus(
            c: $crate::types::Fmi2Component,
            kind: ::std::ffi::c_int,
            value: *mut $crate::types::Fmi2Real,
        ) -> $crate::types::Fmi2Status {
            unsafe { $crate::ffi::fmi2GetRealStatus::<$model>(c, kind, value) }
        }
        /// fmi2GetIntegerStatus.
        ///
        /// # Safety
        /// Pointers as FMI 2.0 requires.
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2GetIntegerStatus(
            c: $crate::types::Fmi2Component,
            kind: ::std::ffi::c_int,
            _value: *mut $crate::types::Fmi2Integer,
        ) -> $crate::types::Fmi2Status {
            unsafe { $crate::ffi::fmi2GetIntegerStatus::<$model>(c, kind, _value) }
        }
        /// fmi2GetBooleanStatus.
        ///
        /// # Safety
        /// Pointers as FMI 2.0 requires.
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2GetBooleanStatus(
            c: $crate::types::Fmi2Component,
            kind: ::std::ffi::c_int,
            value: *mut $crate::types::Fmi2Boolean,
        ) -> $crate::types::Fmi2Status {
            unsafe { $crate::ffi::fmi2GetBooleanStatus::<$model>(c, kind, value) }
        }
        /// fmi2GetStringStatus.
        ///
        /// # Safety
        /// Pointers as FMI 2.0 requires.
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2GetStringStatus(
            c: $crate::types::Fmi2Component,
            kind: ::std::ffi::c_int,
            _value: *mut $crate::types::Fmi2String,
        ) -> $crate::types::Fmi2Status {
            unsafe { $crate::ffi::fmi2GetStringStatus::<$model>(c, kind, _value) }
        }
        /// fmi2GetInteger.
        ///
        /// # Safety
        /// Pointers as FMI 2.0 requires.
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2GetInteger(
            c: $crate::types::Fmi2Component,
            vr: *const $crate::types::Fmi2ValueReference,
            n: usize,
            value: *mut $crate::types::Fmi2Integer,
        ) -> $crate::types::Fmi2Status {
            unsafe { $crate::ffi::fmi2GetInteger::<$model>(c, vr, n, value) }
        }
        /// fmi2GetBoolean.
        ///
        /// # Safety
        /// Pointers as FMI 2.0 requires.
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2GetBoolean(
            c: $crate::types::Fmi2Component,
            vr: *const $crate::types::Fmi2ValueReference,
            n: usize,
            value: *mut $crate::types::Fmi2Boolean,
        ) -> $crate::types::Fmi2Status {
            unsafe { $crate::ffi::fmi2GetBoolean::<$model>(c, vr, n, value) }
        }
    };
}
