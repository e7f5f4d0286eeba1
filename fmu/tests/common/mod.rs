//! Shared setup of the FMU's Rust tests: an instance without a logger callback whose resources
//! are the repository (so `scenario` names resolve as in the packaged FMU), and value references
//! by variable name.
#![allow(dead_code)]

use std::ffi::CString;
use std::path::PathBuf;

use MultiContactDcm::fmi2_types::Fmi2CallbackFunctions;
use MultiContactDcm::instance::Instance;
use MultiContactDcm::logger::Logger;
use MultiContactDcm::variables::by_name;

/// A fresh instance named "t" with the repository as its resources.
pub fn instance() -> Instance {
    let callbacks = Fmi2CallbackFunctions {
        logger: None,
        allocate_memory: None,
        free_memory: None,
        step_finished: None,
        component_environment: std::ptr::null_mut(),
    };
    let log = Logger::new(callbacks, CString::new("t").unwrap(), false);
    Instance::new(
        log,
        Some(PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..")),
    )
}

/// The value reference of the variable `name` (panics on an unknown name).
pub fn vr(name: &str) -> u32 {
    by_name(name).unwrap_or_else(|| panic!("{name}")).vr
}
