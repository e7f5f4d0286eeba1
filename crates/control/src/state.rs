//! The measured robot state the controller reads each tick.

use nalgebra::{Isometry3, Vector3};

use mcdcm_plant::{NUM_JOINTS, Plant};

/// Measured state of the floating-base robot, world frame, SI units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RobotState {
    /// Pose of the base (torso) frame in the world.
    pub base: Isometry3<f64>,
    /// Velocity of the base frame's origin (m/s), world axes.
    pub base_linear_velocity: Vector3<f64>,
    /// Angular velocity of the base (rad/s), world axes.
    pub base_angular_velocity: Vector3<f64>,
    /// Joint positions (rad; m for each `d`), joint `6 l + k` = joint `k` of limb `l`.
    pub q: [f64; NUM_JOINTS],
    /// Joint velocities (rad/s; m/s for each `d`).
    pub q_dot: [f64; NUM_JOINTS],
    /// Whole-body CoM x (m).
    pub com: Vector3<f64>,
    /// Whole-body CoM velocity ẋ (m/s).
    pub com_velocity: Vector3<f64>,
}

impl RobotState {
    /// Reads the state of the simulated robot.
    pub fn from_plant(plant: &Plant) -> Self {
        let (v, w) = plant.base_twist();
        Self {
            base: plant.base_pose(),
            base_linear_velocity: v,
            base_angular_velocity: w,
            q: plant.joint_positions(),
            q_dot: plant.joint_velocities(),
            com: plant.com(),
            com_velocity: plant.com_velocity(),
        }
    }
}
