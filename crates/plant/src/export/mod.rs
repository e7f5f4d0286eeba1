//! The plant's TORO as files: MJCF for MuJoCo ([`to_mjcf`]) and URDF ([`to_urdf`]), written
//! from the one [`PlantConfig`] the rapier multibody is built from (`docs/robot-export.md`).
//!
//! Both files carry the same tree: the torso (floating base, frame origin at the planning CoM,
//! CoM at [`PlantConfig::torso_com`]) and per limb l ∈ (`foot_r`, `foot_l`, `hand_r`,
//! `hand_l`) six links in a chain, link k the child of joint `<limb>_<joint>` with
//! joint ∈ ([`JOINT_NAMES`]): α about y, β about x, d along −z (prismatic), γ₁, γ₂, γ₃ about
//! x, y, z. A link's frame is the plant's ([`crate::limb_link_frames`]): the α joint sits at
//! the limb's `joint_offset` in the torso frame, every other joint at its parent link's origin,
//! so with all joints at 0 every frame of a limb has the torso's orientation. Each link's
//! inertia is written as its principal moments along the link axes about the link CoM, as
//! rapier gets them (`MassProperties::new(com, mass, principal_inertia)`); every number is
//! written in its shortest round-trip decimal form, so the files carry the f64 values exactly.
//! The contact box of each limb hangs on the last link (γ₃), spanning the sole rectangle in x,
//! y and z ∈ [0, thickness].

mod mjcf;
mod tree_mjcf;
mod urdf;
mod xml;

pub use mjcf::to_mjcf;
pub use tree_mjcf::{ContactBox, TreeMjcfOptions, tree_to_mjcf};
pub use urdf::{EFFORT_LIMIT, VELOCITY_LIMIT, to_urdf};

use nalgebra::Vector3;

use crate::config::{JOINTS_PER_LIMB, NUM_JOINTS, PlantConfig, Posture};
use crate::environment::Environment;
use crate::error::PlantError;
use crate::kinematics::{JointKind, LIMB_JOINTS};

/// Names of a limb's joints, in joint order `k` = 0…5.
pub const JOINT_NAMES: [&str; JOINTS_PER_LIMB] =
    ["alpha", "beta", "d", "gamma1", "gamma2", "gamma3"];

/// The physics time step written into the MJCF (s): the plant's 1 kHz.
pub const TIMESTEP: f64 = 1e-3;

/// Joint ranges (rad; m for each `d`), joint order `6 l + k`; ±∞ where the robot file gives
/// none (the γ joints).
#[derive(Debug, Clone, PartialEq)]
pub struct JointRanges {
    /// Lower bounds.
    pub lower: [f64; NUM_JOINTS],
    /// Upper bounds.
    pub upper: [f64; NUM_JOINTS],
}

impl Default for JointRanges {
    /// No ranges at all.
    fn default() -> Self {
        Self {
            lower: [f64::NEG_INFINITY; NUM_JOINTS],
            upper: [f64::INFINITY; NUM_JOINTS],
        }
    }
}

/// Everything one export writes.
#[derive(Debug, Clone, Copy)]
pub struct RobotExport<'a> {
    /// Model name (the MJCF `model`, the URDF `robot` name).
    pub name: &'a str,
    /// The plant's parameters.
    pub config: &'a PlantConfig,
    /// Fixed environment objects (MJCF only).
    pub environment: &'a Environment,
    /// The initial posture (the MJCF keyframe `init`; the torso body's pose in the MJCF).
    pub posture: &'a Posture,
    /// Joint ranges (the planning model's, from the robot file).
    pub ranges: &'a JointRanges,
}

/// Name of joint `j` = `6 l + k`: `<limb>_<joint>`, e.g. `foot_r_alpha`, also the name of its
/// MJCF motor. Panics if `j >= NUM_JOINTS`.
pub fn joint_name(config: &PlantConfig, j: usize) -> String {
    format!(
        "{}_{}",
        config.limbs[j / JOINTS_PER_LIMB].name,
        JOINT_NAMES[j % JOINTS_PER_LIMB]
    )
}

/// Name of the child link (MJCF body, URDF link) of joint `j`: `<limb>_<joint>_link`.
pub fn link_name(config: &PlantConfig, j: usize) -> String {
    format!("{}_link", joint_name(config, j))
}

/// Name of the contact box of limb `l` (an MJCF geom, a URDF collision): `<limb>_sole`.
pub fn sole_name(config: &PlantConfig, l: usize) -> String {
    format!("{}_sole", config.limbs[l].name)
}

/// The joint's axis in its parent link's frame and whether it is prismatic.
fn joint_axis(k: usize) -> (Vector3<f64>, bool) {
    match LIMB_JOINTS[k] {
        JointKind::Revolute(axis) => {
            let mut e = Vector3::zeros();
            e[axis] = 1.0;
            (e, false)
        }
        JointKind::PrismaticDown => (Vector3::new(0.0, 0.0, -1.0), true),
    }
}

/// Checks what is written: the config's ranges, finite environment values, a finite posture
/// and ranges that are not inverted or NaN.
fn validate(export: &RobotExport<'_>) -> Result<(), PlantError> {
    export.config.validate()?;
    export.environment.validate()?;
    let p = export.posture;
    if let Some((joint, value)) = p.q.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        return Err(PlantError::NonFiniteInput {
            joint,
            value: *value,
        });
    }
    let base_finite = p.base.translation.vector.iter().all(|v| v.is_finite())
        && p.base.rotation.coords.iter().all(|v| v.is_finite());
    if !base_finite {
        return Err(PlantError::InvalidConfig {
            field: "posture.base".into(),
            value: f64::NAN,
            reason: "the base pose must be finite",
        });
    }
    let r = export.ranges;
    for j in 0..NUM_JOINTS {
        if r.lower[j].is_nan() || r.upper[j].is_nan() || r.lower[j] > r.upper[j] {
            return Err(PlantError::InvalidConfig {
                field: format!("ranges[{}]", joint_name(export.config, j)),
                value: r.lower[j],
                reason: "lower bound must not exceed the upper bound (nor be NaN)",
            });
        }
    }
    if export.name.is_empty() {
        return Err(PlantError::InvalidConfig {
            field: "name".into(),
            value: f64::NAN,
            reason: "the model name must not be empty",
        });
    }
    Ok(())
}
