//! Environment objects of a scenario, as fixed colliders (plant-local, no planner dependency).

use nalgebra::{UnitQuaternion, Vector3};

use crate::error::PlantError;

/// An axis-aligned-in-its-frame box: a wall, a table, a step.
#[derive(Debug, Clone, PartialEq)]
pub struct EnvBox {
    /// Centre in the world frame (m).
    pub center: Vector3<f64>,
    /// Full edge lengths along the box's own x, y, z axes (m).
    pub size: Vector3<f64>,
    /// Orientation of the box frame in the world frame.
    pub rotation: UnitQuaternion<f64>,
}

/// A sphere (a ball to lean on, a handle).
#[derive(Debug, Clone, PartialEq)]
pub struct EnvSphere {
    /// Centre in the world frame (m).
    pub center: Vector3<f64>,
    /// Radius (m).
    pub radius: f64,
}

/// Everything fixed around the robot. All objects get the configured friction μ.
#[derive(Debug, Clone, PartialEq)]
pub struct Environment {
    /// Height of the ground plane z = h (m); `None` for no ground.
    pub ground_height: Option<f64>,
    /// Boxes.
    pub boxes: Vec<EnvBox>,
    /// Spheres.
    pub spheres: Vec<EnvSphere>,
}

impl Default for Environment {
    /// A flat ground at z = 0 and nothing else.
    fn default() -> Self {
        Self {
            ground_height: Some(0.0),
            boxes: Vec::new(),
            spheres: Vec::new(),
        }
    }
}

impl Environment {
    /// Nothing at all, not even the ground.
    pub fn empty() -> Self {
        Self {
            ground_height: None,
            boxes: Vec::new(),
            spheres: Vec::new(),
        }
    }

    /// Checks every object: a finite ground height, boxes with positive sizes and finite centres
    /// and rotations, spheres with positive radii and finite centres. The first bad object is an
    /// [`PlantError::InvalidEnvironment`] naming its kind and index. The plant and the exported
    /// files ([`crate::export`]) both check with this.
    pub fn validate(&self) -> Result<(), PlantError> {
        if self.ground_height.is_some_and(|h| !h.is_finite()) {
            return Err(PlantError::InvalidEnvironment {
                index: 0,
                kind: "ground",
                reason: "height is not finite",
            });
        }
        for (index, b) in self.boxes.iter().enumerate() {
            let finite = b.center.iter().chain(b.size.iter()).all(|v| v.is_finite())
                && b.rotation.coords.iter().all(|v| v.is_finite());
            if !finite || b.size.iter().any(|&s| s <= 0.0) {
                return Err(PlantError::InvalidEnvironment {
                    index,
                    kind: "box",
                    reason: "size must be positive and every value finite",
                });
            }
        }
        for (index, s) in self.spheres.iter().enumerate() {
            if !(s.radius.is_finite() && s.radius > 0.0 && s.center.iter().all(|v| v.is_finite())) {
                return Err(PlantError::InvalidEnvironment {
                    index,
                    kind: "sphere",
                    reason: "radius must be positive and every value finite",
                });
            }
        }
        Ok(())
    }
}
