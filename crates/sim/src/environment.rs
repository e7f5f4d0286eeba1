//! The scenario's environment objects as the plant's fixed colliders.

use mcdcm_planner::EnvObject;
use mcdcm_plant::{EnvBox, EnvSphere, Environment};
use nalgebra::{Rotation3, UnitQuaternion};

use crate::error::SimError;

/// The plant environment of a scenario: its ground plane (at most one), boxes and spheres, in
/// the scenario's order. A scenario without a ground object gets none.
pub fn plant_environment(objects: &[EnvObject]) -> Result<Environment, SimError> {
    let mut env = Environment {
        ground_height: None,
        boxes: Vec::new(),
        spheres: Vec::new(),
    };
    for (index, object) in objects.iter().enumerate() {
        match object {
            EnvObject::Ground { height } => {
                if env.ground_height.is_some() {
                    return Err(SimError::Environment {
                        index,
                        reason: "a second ground plane (the plant has one)".into(),
                    });
                }
                env.ground_height = Some(*height);
            }
            EnvObject::Box {
                center,
                size,
                rotation,
                ..
            } => env.boxes.push(EnvBox {
                center: *center,
                size: *size,
                rotation: UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(
                    *rotation,
                )),
            }),
            EnvObject::Sphere { center, radius, .. } => env.spheres.push(EnvSphere {
                center: *center,
                radius: *radius,
            }),
        }
    }
    Ok(env)
}
