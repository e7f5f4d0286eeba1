//! # MultiContactDcm: an FMI 2.0 co-simulation FMU of the multi-contact DCM planner and controller
//!
//! At initialization the FMU plans the scenario given by the `scenario` parameter (Mesesan et
//! al., Sec. V: randomized search and Algorithm 2). The Enumeration parameter `plant` chooses
//! what it closes the loop with. With `plant = internal` (the default) it runs the plan closed
//! loop on the built-in rapier TORO with the whole-body controller ([`internal_plant`], the loop
//! of `mcdcm run`) and outputs each tick's record: references, the simulated robot's CoM, DCM,
//! VRP, torso, joints, torques and measured contact wrenches, and whether it fell. With
//! `plant = joints` it is the whole-body controller of an external plant ([`joints_plant`]): the
//! measured torso pose and twist and joint state in, the joint torques of the same controller
//! out. With `plant = com` the plant is external at the CoM level and the FMU is a sampled-data
//! controller with period `controlPeriod`: at each tick t_k it outputs the reference
//! x_d, ẋ_d, ẍ_d, ξ_d, ν_d (eqs. 15-21), reads the measured CoM x, ẋ (inputs), and outputs the
//! measured DCM ξ = x + b ẋ (1), the error e_ξ = ξ − ξ_d, the CoM force of the DCM controller
//!
//! ```text
//! f = K_c (x_d − x) + D_c (ẋ_d − ẋ) + m ẍ_d,   K_c = (m/b) K_ξ,   D_c = (m/b)(I + b K_ξ)   (13), (14)
//! ```
//!
//! which makes ė_ξ = −K_ξ e_ξ (8) for a point mass m ẍ = f, and the distribution of
//! w_des = (f − m g, 0) over the active contacts by the planner's wrench QP (Sec. V-C), each
//! contact's wrench given in world axes as a force and a torque about the contact point.
//! Per limb it also outputs the end-effector reference p_d (22) and whether the limb is in
//! contact; further the active stance, the plan's duration and a status.
//!
//! Layers: [`ffi`] (the 34 `extern "C"` functions of the shared crate `mcdcm-fmi2`, panics
//! caught, exported for [`instance::Instance`]) over [`instance::Instance`]
//! (state machine, getters and setters through [`variables`]), [`plan_data`] (the plan),
//! [`controller`] (the CoM-level plant's tick), [`internal_plant`] (the closed loop on the
//! built-in plant), [`joints_plant`] (the joint-level plant's controller), [`snapshot`] (FMU states), [`model_description`] (the XML and
//! GUID, from the same variable table), [`package`] (the `.fmu` archive).
#![allow(non_snake_case)] // the crate is named after the model identifier, as FMI requires

pub mod controller;
pub mod ffi;
pub mod fmi2_types;
pub mod instance;
pub mod internal_plant;
pub mod joints_plant;
pub mod logger;
pub mod model_description;
pub mod package;
pub mod plan_data;
/// The resource location of fmi2Instantiate ([`mcdcm_fmi2::resource`]).
pub use mcdcm_fmi2::resource;
pub mod snapshot;
pub mod ssp;
pub mod variables;
