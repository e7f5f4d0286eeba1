//! # RobotDcm.so: the exported FMI 2.0 functions of the RobotDcm FMU
//!
//! The 34 `fmi2*` functions of [`mcdcm_fmi2::ffi`] for the model
//! [`mcdcm_robot_dcm::instance::Instance`] (the planner and the tree controller of a URDF
//! humanoid; its docs state what the FMU computes). The model lives in its own crate so the
//! packager can write the modelDescription without linking a second set of these symbols.
#![allow(non_snake_case)] // the exported functions carry the standard's names
#![allow(unsafe_code)] // the exported functions are the C ABI of FMI 2.0

pub use mcdcm_robot_dcm::*;

mcdcm_fmi2::export_fmi2!(mcdcm_robot_dcm::instance::Instance);
