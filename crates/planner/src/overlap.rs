//! Warnings at load time: contacts that the environment's objects overlap.
//!
//! The planner's feasibility ignores the environment (Sec. V), so a box or sphere placed over a
//! contact gives a feasible plan that the plant cannot execute (the robot starts inside the
//! object). Each contact of a stance stands for a slab on its surface: the box
//! [cop_min, cop_max] × [ε, ε + h] in the contact frame (the sole or palm box, h =
//! [`CONTACT_SLAB_HEIGHT`], ε = [`OVERLAP_TOLERANCE`] above the surface, so an object the
//! contact rests on does not count). A warning is given when the contact point lies more than
//! ε inside an object, or when the slab intersects an object (separating axis test for boxes,
//! closest point for spheres, lowest corner for the ground).

use mcdcm_robot::Contact;
use nalgebra::{Matrix3, Vector3};

use crate::scenario::EnvObject;

/// Thickness of the slab a contact stands for (m): the sole or palm above its surface.
pub const CONTACT_SLAB_HEIGHT: f64 = 0.05;

/// Penetration ignored (m): resting on an object's surface is no overlap.
pub const OVERLAP_TOLERANCE: f64 = 1e-3;

/// Something in a scenario that is valid but probably not what was meant.
#[derive(Debug, Clone, PartialEq)]
pub struct Warning {
    /// Path of the field concerned, e.g. `contacts.foot_l`.
    pub field: String,
    /// What is wrong.
    pub message: String,
}

impl std::fmt::Display for Warning {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}: {}", self.field, self.message)
    }
}

/// An oriented box: centre, half extents along its axes, axes as the columns of `rotation`.
struct Obb {
    center: Vector3<f64>,
    half: Vector3<f64>,
    rotation: Matrix3<f64>,
}

impl Obb {
    fn corners(&self) -> impl Iterator<Item = Vector3<f64>> + '_ {
        (0..8).map(move |i| {
            let s = Vector3::new(
                if i & 1 == 0 { -1.0 } else { 1.0 },
                if i & 2 == 0 { -1.0 } else { 1.0 },
                if i & 4 == 0 { -1.0 } else { 1.0 },
            );
            self.center + self.rotation * self.half.component_mul(&s)
        })
    }

    /// Depth of `p` inside the box (> 0 inside): the smallest distance to a face.
    fn depth(&self, p: &Vector3<f64>) -> f64 {
        let local = self.rotation.transpose() * (p - self.center);
        (0..3)
            .map(|i| self.half[i] - local[i].abs())
            .fold(f64::INFINITY, f64::min)
    }

    fn closest_point(&self, p: &Vector3<f64>) -> Vector3<f64> {
        let local = self.rotation.transpose() * (p - self.center);
        let clamped = Vector3::from_fn(|i, _| local[i].clamp(-self.half[i], self.half[i]));
        self.center + self.rotation * clamped
    }

    /// Separating axis test: whether the boxes overlap.
    fn intersects(&self, other: &Obb) -> bool {
        let mut axes: Vec<Vector3<f64>> = Vec::with_capacity(15);
        for i in 0..3 {
            axes.push(self.rotation.column(i).into_owned());
            axes.push(other.rotation.column(i).into_owned());
        }
        for i in 0..3 {
            for j in 0..3 {
                let c = self.rotation.column(i).cross(&other.rotation.column(j));
                if c.norm() > 1e-9 {
                    axes.push(c.normalize());
                }
            }
        }
        let d = other.center - self.center;
        axes.iter().all(|a| {
            let r = |b: &Obb| {
                (0..3)
                    .map(|i| b.half[i] * b.rotation.column(i).dot(a).abs())
                    .sum::<f64>()
            };
            d.dot(a).abs() <= r(self) + r(other)
        })
    }
}

/// The slab of contact `c` whose CoP box is [`cop_min`, `cop_max`] (m, contact frame).
fn contact_slab(c: &Contact, cop_min: [f64; 2], cop_max: [f64; 2]) -> Obb {
    let local = Vector3::new(
        0.5 * (cop_min[0] + cop_max[0]),
        0.5 * (cop_min[1] + cop_max[1]),
        OVERLAP_TOLERANCE + 0.5 * CONTACT_SLAB_HEIGHT,
    );
    Obb {
        center: c.position + c.rotation * local,
        half: Vector3::new(
            0.5 * (cop_max[0] - cop_min[0]),
            0.5 * (cop_max[1] - cop_min[1]),
            0.5 * CONTACT_SLAB_HEIGHT,
        ),
        rotation: c.rotation,
    }
}

/// The name of environment object `i` for messages: `'support' (environment[2])`.
fn object_name(object: &EnvObject, i: usize) -> String {
    match object {
        EnvObject::Ground { .. } => format!("the ground (environment[{i}])"),
        EnvObject::Box { name, .. } | EnvObject::Sphere { name, .. } if !name.is_empty() => {
            format!("'{name}' (environment[{i}])")
        }
        EnvObject::Box { .. } => format!("the box environment[{i}]"),
        EnvObject::Sphere { .. } => format!("the sphere environment[{i}]"),
    }
}

/// Warnings for the contacts (with their CoP boxes) that environment objects overlap.
pub fn overlap_warnings(
    contacts: &[(Contact, [f64; 2], [f64; 2])],
    environment: &[EnvObject],
) -> Vec<Warning> {
    let mut out = Vec::new();
    for (c, cop_min, cop_max) in contacts {
        let slab = contact_slab(c, *cop_min, *cop_max);
        for (i, object) in environment.iter().enumerate() {
            let (inside, hits) = match object {
                EnvObject::Ground { height } => {
                    let lowest = slab.corners().map(|p| p.z).fold(f64::INFINITY, f64::min);
                    (c.position.z < height - OVERLAP_TOLERANCE, lowest < *height)
                }
                EnvObject::Box {
                    center,
                    size,
                    rotation,
                    ..
                } => {
                    let b = Obb {
                        center: *center,
                        half: size * 0.5,
                        rotation: *rotation,
                    };
                    (
                        b.depth(&c.position) > OVERLAP_TOLERANCE,
                        b.intersects(&slab),
                    )
                }
                EnvObject::Sphere { center, radius, .. } => (
                    (c.position - center).norm() < radius - OVERLAP_TOLERANCE,
                    (slab.closest_point(center) - center).norm() < *radius,
                ),
            };
            let what = if inside {
                "the contact point lies inside"
            } else if hits {
                "the contact's sole/palm box intersects"
            } else {
                continue;
            };
            out.push(Warning {
                field: format!("contacts.{}", c.name),
                message: format!(
                    "{what} {}: the plan ignores the environment, so the robot would hit it \
                     (move the object or the contact)",
                    object_name(object, i)
                ),
            });
        }
    }
    out
}
