//! Loose boxes: free rigid bodies (payloads, probes) beside the robot.

use nalgebra::Vector3;
use rapier3d_f64::prelude::*;

use super::Plant;
use crate::convert::{to_glam, to_na};
use crate::error::PlantError;

impl Plant {
    /// Adds a free box (a payload or a probe) of full edge lengths `size` (m) and `mass` (kg) at
    /// rest with its centre at `center` (m), axis-aligned, with the configured friction; returns
    /// its index for [`Self::loose_box_state`].
    pub fn add_loose_box(
        &mut self,
        center: &Vector3<f64>,
        size: &Vector3<f64>,
        mass: f64,
    ) -> Result<usize, PlantError> {
        let valid = size.iter().all(|&v| v.is_finite() && v > 0.0)
            && center.iter().all(|v| v.is_finite())
            && mass.is_finite()
            && mass > 0.0;
        if !valid {
            return Err(PlantError::InvalidEnvironment {
                index: self.loose.len(),
                kind: "loose box",
                reason: "size and mass must be positive and every value finite",
            });
        }
        let body = self.bodies.insert(
            RigidBodyBuilder::dynamic()
                .can_sleep(false)
                .translation(to_glam(center))
                .build(),
        );
        let half = 0.5 * size;
        let collider = ColliderBuilder::cuboid(half.x, half.y, half.z)
            .density(mass / (size.x * size.y * size.z))
            .friction(self.config.friction)
            .build();
        self.colliders
            .insert_with_parent(collider, body, &mut self.bodies);
        self.loose.push(body);
        Ok(self.loose.len() - 1)
    }

    /// Centre (m) and linear velocity (m/s) of loose box `index`, world frame.
    pub fn loose_box_state(&self, index: usize) -> Option<(Vector3<f64>, Vector3<f64>)> {
        let rb = self.bodies.get(*self.loose.get(index)?)?;
        Some((to_na(rb.position().translation), to_na(rb.linvel())))
    }
}
