//! The C types of the FMI 2.0 standard headers, shared with the other FMU of the project:
//! [`mcdcm_fmi2::types`].

pub use mcdcm_fmi2::types::*;
