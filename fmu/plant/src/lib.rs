//! # ToroPlant.so: the exported FMI 2.0 functions of the ToroPlant FMU
//!
//! The 34 `fmi2*` functions of [`mcdcm_fmi2::ffi`] for the model
//! [`mcdcm_toro_plant::instance::Instance`] (the rapier TORO plant alone; its docs state what
//! the FMU computes). The model lives in its own crate so the packager can write the
//! modelDescription without linking a second set of these symbols.
#![allow(non_snake_case)] // the exported functions carry the standard's names
#![allow(unsafe_code)] // the exported functions are the C ABI of FMI 2.0

pub use mcdcm_toro_plant::*;

mcdcm_fmi2::export_fmi2!(mcdcm_toro_plant::instance::Instance);
