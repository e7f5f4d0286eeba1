//! # ToroPlant: the model of the rapier TORO plant FMU
//!
//! The plant half of `mcdcm run`'s closed loop as an FMI 2.0 co-simulation model: joint
//! torques τ (`tau.<limb>.<joint>`, MultiContactDcm's output names) in; out, at each
//! communication point t, the state the controller measures — torso pose p, q and twist v, ω,
//! joint positions and velocities (`sensor.*`, MultiContactDcm's joint-mode input names) —
//! the whole-body CoM and its velocity
//!
//! ```text
//! x = (1/m) Σ_i m_i c_i(q_b, q),   ẋ = (1/m) Σ_i m_i ċ_i(q_b, q, v, ω, q̇)
//! ```
//!
//! (the controller's `WholeBodyCom` of the measured state), the contact wrench on each end
//! effector over the last plant step, the torso tilt and `fallen`.
//!
//! A doStep of h = n `step` runs n plant steps of `step` with τ held (the zero-order hold of
//! a sampled-data controller whose tick at t_k reads the state at t_k and writes the τ applied
//! over [t_k, t_k + h]): with `step` = h = 1 ms, MultiContactDcm (plant = joints) and this FMU
//! stepped Gauss–Seidel, plant outputs first, are `mcdcm run`'s closed loop bit for bit.
//!
//! Layers: [`variables`] (the one table), [`simulation`] (the plant), [`instance`] (state
//! machine, getters and setters; implements [`mcdcm_fmi2::Model`]), [`snapshot`] (FMU states),
//! [`model_description`] (the XML and GUID), [`package`] (the `.fmu` entries). The exported
//! library is the package `mcdcm-fmu-plant` (`fmu/plant/`), which only invokes
//! [`mcdcm_fmi2::export_fmi2!`] on [`instance::Instance`], so that this crate can be linked into
//! the packager beside MultiContactDcm without a second set of `fmi2*` symbols.

pub mod instance;
pub mod logger;
pub mod model_description;
pub mod package;
pub mod simulation;
pub mod snapshot;
pub mod variables;
