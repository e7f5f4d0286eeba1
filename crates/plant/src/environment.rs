//! Environment objects of a scenario, as fixed colliders (plant-local, no planner dependency).

use nalgebra::{UnitQuaternion, Vector3};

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
