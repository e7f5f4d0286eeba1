//! The 34 FMI 2.0 functions (common and co-simulation) of MultiContactDcm: the generic
//! functions of [`mcdcm_fmi2::ffi`] (C arguments to Rust values, each call inside
//! `catch_unwind`, so a panic becomes fmi2Fatal with a logged message instead of crossing the
//! boundary) exported for [`crate::instance::Instance`] by [`mcdcm_fmi2::export_fmi2!`].
#![allow(unsafe_code)]

mcdcm_fmi2::export_fmi2!(crate::instance::Instance);

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fmi2_types::*;
    use crate::instance::Instance;
    use crate::logger::Logger;
    use mcdcm_fmi2::ffi::guard;
    use std::ffi::CStr;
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
        let cb = Fmi2CallbackFunctions::with_logger(logger);
        let log = Logger::new(cb, std::ffi::CString::new("p").unwrap(), true);
        let c = Box::into_raw(Box::new(Instance::new(log, None))) as Fmi2Component;
        let s = guard::<Instance>(c, "fmi2Test", |_| panic!("boom {}", 42));
        assert_eq!(s, Status::Fatal as Fmi2Status);
        let logged = LOGGED.lock().unwrap().clone();
        assert!(logged.contains(&(
            Status::Fatal as Fmi2Status,
            "fmi2Test: internal error (panic caught at the FMI boundary): boom 42".to_string()
        )));
        // Fatal is final: every further call is an illegal call sequence.
        let s = guard::<Instance>(c, "fmi2Reset", |i| i.reset());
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
            guard::<Instance>(std::ptr::null_mut(), "x", |_| Status::Ok),
            Status::Error as Fmi2Status
        );
    }
}
