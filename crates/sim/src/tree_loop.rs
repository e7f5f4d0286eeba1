//! A URDF robot in the closed loop: its rapier multibody ([`TreePlant::with_world`]) with the
//! description's soles and palms as contact boxes, the tree balance controller
//! ([`mcdcm_control::TreeBalanceController`]) reading the plant's measured base and joint state.

use mcdcm_control::TreeMeasured;
use mcdcm_plant::{Environment, TreeContactBox, TreePlant, TreeWorldSettings};
use mcdcm_urdf::UrdfRobot;
use nalgebra::{Isometry3, Translation3};

use crate::error::SimError;

/// Thickness of the contact boxes of a URDF robot's soles and palms (m): they lie on the +z
/// side of the contact frame, inside the link's own volume.
pub const CONTACT_BOX_THICKNESS: f64 = 0.01;

/// The simulated `robot` among `env`'s colliders: one contact box per end effector (its
/// rectangle, [`CONTACT_BOX_THICKNESS`] deep), joints with `settings`.
pub fn tree_plant(
    robot: &UrdfRobot,
    env: &Environment,
    settings: TreeWorldSettings,
) -> Result<TreePlant, SimError> {
    let boxes: Vec<TreeContactBox> = robot
        .end_effectors
        .iter()
        .map(|ee| TreeContactBox::of(ee, CONTACT_BOX_THICKNESS))
        .collect();
    Ok(TreePlant::with_world(
        &robot.tree,
        robot.gravity,
        &boxes,
        env,
        settings,
    )?)
}

/// The base pose that stands `robot` at joint positions `q` upright with its feet's contact
/// frames at height `ground` (their mean; m).
pub fn standing_base(robot: &UrdfRobot, q: &[f64], ground: f64) -> Isometry3<f64> {
    let poses = robot.tree.body_poses(&robot.upright, q);
    let feet: Vec<f64> = robot
        .end_effectors
        .iter()
        .filter(|ee| ee.limb.starts_with("foot"))
        .map(|ee| (poses[ee.body] * ee.placement).translation.z)
        .collect();
    let z = feet.iter().sum::<f64>() / feet.len().max(1) as f64;
    Translation3::new(0.0, 0.0, ground - z) * robot.upright
}

/// Writes the plant's measured state into `m` (whose vectors have one entry per joint),
/// allocating nothing.
pub fn measure(plant: &TreePlant, m: &mut TreeMeasured) {
    m.base = plant.base_pose();
    let (v, w) = plant.base_twist();
    m.base_linear_velocity = v;
    m.base_angular_velocity = w;
    plant.joint_positions_into(&mut m.q);
    plant.joint_velocities_into(&mut m.q_dot);
}
