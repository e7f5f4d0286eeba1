//! The rapier plant of the simplified TORO (Mesesan et al., Sec. V, Table I): the simulated robot
//! the controllers drive.
//!
//! One reduced-coordinate multibody: the torso is the floating base (6 DoF), each of the four
//! limbs l ∈ {foot_r, foot_l, hand_r, hand_l} is the planning model's RRP chain of eq. (23),
//!
//! p_l = x_base + Δp_l + R_y(α) R_x(β) (0, 0, −d)ᵀ        (m),
//!
//! followed by three end-effector rotations γ₁ (x), γ₂ (y), γ₃ (z); γ = (−β, −α, 0) keeps the end
//! effector level with the base. Joint `6 l + k` is joint `k` ∈ (α, β, d, γ₁, γ₂, γ₃) of limb `l`,
//! limbs in the order above (as in `scenarios/robots/toro.yaml`). Inputs are joint torques τ
//! (N·m, N for `d`); outputs are the base pose and twist, joint positions (rad, m) and velocities,
//! the whole-body CoM and its velocity, and the contact wrench (N, N·m about the end-effector
//! point) on each end effector. The base origin is the planning CoM: in the nominal posture
//! ([`PlantConfig::nominal_posture`]) the whole-body CoM coincides with it. SI units, world z up,
//! gravity along −z.
//!
//! The environment ([`Environment`]: ground, boxes, spheres) becomes fixed colliders with
//! friction μ. Contacts are rapier's soft contacts (≈ 0.5 mm penetration).
//!
//! [`TreePlant`] is the same kind of multibody built from any URDF's rigid-body tree
//! (`mcdcm_urdf::Tree`); today it gives rapier's mass, CoM, gravity torques and mass matrix of
//! G1, Talos and TORO for the checks against Pinocchio.

mod config;
mod convert;
mod environment;
mod error;
pub mod export;
mod kinematics;
mod model_error;
mod plant;
mod tree_plant;
mod wrench;

pub use config::{
    JOINTS_PER_LIMB, LimbKind, LimbSpec, LinkSpec, NUM_JOINTS, NUM_LIMBS, PlantConfig, Posture,
};
pub use environment::{EnvBox, EnvSphere, Environment};
pub use error::PlantError;
pub use kinematics::{limb_inverse_kinematics, limb_link_frames};
pub use model_error::{COM_OFFSET_MAX, FRICTION_RANGE, MASS_SCALE_RANGE, ModelError};
pub use plant::{JointSpaceDynamics, Plant};
pub use tree_plant::{TreeContactBox, TreePlant, TreeWorldSettings};
pub use wrench::ContactWrench;
