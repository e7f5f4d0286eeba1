//! The whole planning model: the point mass and its four limbs.

use crate::limb::{LIMB_COUNT, Limb, LimbParams};

/// The simplified robot (Sec. V): a point mass with four massless RRP limbs.
#[derive(Debug, Clone, PartialEq)]
pub struct RobotModel {
    /// Name of the robot, for reports.
    pub name: String,
    /// Total mass m (kg).
    pub mass: f64,
    /// Gravitational acceleration g (m/s²), acting along −z.
    pub gravity: f64,
    /// Δz_vrp, the average CoM height above the VRP (m); b = √(Δz_vrp / g).
    pub dz_vrp: f64,
    /// Limb parameters indexed by [`Limb::index`].
    pub limbs: [LimbParams; LIMB_COUNT],
}

impl RobotModel {
    /// Parameters of one limb.
    pub fn limb(&self, limb: Limb) -> &LimbParams {
        &self.limbs[limb.index()]
    }

    /// The DCM time constant b = √(Δz_vrp / g) (s), eq. (1).
    pub fn time_constant(&self) -> f64 {
        (self.dz_vrp / self.gravity).sqrt()
    }

    /// Weight m g (N).
    pub fn weight(&self) -> f64 {
        self.mass * self.gravity
    }
}
