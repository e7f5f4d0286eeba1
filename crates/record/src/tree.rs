//! A URDF robot in a recording ([`TreeShape`]): its bodies as frames on `/tf` and as boxes in
//! the static scene. The base body's frame is [`BASE_FRAME`] (`world → base` is the measured
//! base pose); every other body's frame is named after its URDF link and given relative to its
//! parent body's: the joint's origin times its motion at q (a rotation about the axis, or a
//! translation along it), to 10⁻⁶ (drawing only).
//!
//! Each body is drawn as its inertia box — the box of the body's mass m and principal moments
//! I_i, edge_i² = 6/m (I_j + I_k − I_i), at its CoM along its principal axes — so the drawing
//! is what the dynamics see, without meshes; each end effector's sole or palm as the 1 cm box
//! the plant simulates ([`mcdcm_sim::CONTACT_BOX_THICKNESS`]).

use mcdcm_sim::{CONTACT_BOX_THICKNESS, Sample};
use mcdcm_urdf::{TreeJoint, UrdfRobot};
use nalgebra::{Isometry3, Matrix3, Rotation3, UnitQuaternion, Vector3};

use crate::frames::{BASE_FRAME, WORLD_FRAME, transform};

/// The drawing of one body: its inertia box in its frame.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct BodyBox {
    pub body: usize,
    pub centre: Vector3<f64>,
    pub rotation: UnitQuaternion<f64>,
    pub size: Vector3<f64>,
}

/// What a recording needs of a URDF robot: frames, joints, boxes.
#[derive(Debug, Clone, PartialEq)]
pub struct TreeShape {
    /// Frame id of each body: [`BASE_FRAME`], then the URDF link names.
    pub(crate) frame_ids: Vec<String>,
    /// Parent body of each body.
    pub(crate) parents: Vec<Option<usize>>,
    /// The joint that moves each body (none for the base).
    pub(crate) joints: Vec<Option<TreeJoint>>,
    /// The inertia boxes.
    pub(crate) bodies: Vec<BodyBox>,
    /// The soles and palms: body, box centre and axes in its frame, size (m).
    pub(crate) contacts: Vec<(usize, Isometry3<f64>, Vector3<f64>)>,
    /// The end effectors' limb names, in the robot's order.
    pub(crate) limbs: Vec<&'static str>,
}

impl TreeShape {
    /// The shape of `robot`'s tree.
    pub fn of(robot: &UrdfRobot) -> TreeShape {
        let tree = &robot.tree;
        let frame_ids = tree
            .bodies
            .iter()
            .enumerate()
            .map(|(k, b)| {
                if k == 0 {
                    BASE_FRAME.to_string()
                } else {
                    b.link.clone()
                }
            })
            .collect();
        let bodies = tree
            .bodies
            .iter()
            .enumerate()
            .filter(|(_, b)| b.mass > 0.0)
            .map(|(k, b)| {
                let (rotation, moments) = principal_axes(&b.inertia);
                BodyBox {
                    body: k,
                    centre: b.com,
                    rotation,
                    size: inertia_box(b.mass, &moments),
                }
            })
            .collect();
        let t = CONTACT_BOX_THICKNESS;
        let contacts = robot
            .end_effectors
            .iter()
            .map(|e| {
                let centre = Vector3::new(
                    0.5 * (e.cop_min[0] + e.cop_max[0]),
                    0.5 * (e.cop_min[1] + e.cop_max[1]),
                    0.5 * t,
                );
                let size =
                    Vector3::new(e.cop_max[0] - e.cop_min[0], e.cop_max[1] - e.cop_min[1], t);
                (
                    e.body,
                    e.placement * Isometry3::translation(centre.x, centre.y, centre.z),
                    size,
                )
            })
            .collect();
        TreeShape {
            frame_ids,
            parents: tree.bodies.iter().map(|b| b.parent).collect(),
            joints: tree.bodies.iter().map(|b| b.joint.clone()).collect(),
            bodies,
            contacts,
            limbs: robot.end_effectors.iter().map(|e| e.limb).collect(),
        }
    }

    /// Number of joints (the length of q).
    pub fn joint_count(&self) -> usize {
        self.joints.iter().filter(|j| j.is_some()).count()
    }
}

/// The rotation to the principal axes of a symmetric inertia (right-handed) and the moments.
fn principal_axes(inertia: &Matrix3<f64>) -> (UnitQuaternion<f64>, Vector3<f64>) {
    let eig = inertia.symmetric_eigen();
    let mut axes = eig.eigenvectors;
    if axes.determinant() < 0.0 {
        axes.column_mut(2).neg_mut();
    }
    // The eigenvectors of a symmetric matrix are orthonormal: the columns are a rotation.
    let rotation = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(axes));
    (rotation, eig.eigenvalues)
}

/// Edges of the box of mass `m` with principal moments `i`: edge_a² = 6/m (I_b + I_c − I_a),
/// 2 cm where that is not a positive number (a point mass, a rod).
pub(crate) fn inertia_box(m: f64, i: &Vector3<f64>) -> Vector3<f64> {
    let edge = |a: f64, b: f64, c: f64| {
        let e2 = 6.0 / m * (b + c - a);
        if e2.is_finite() && e2 > 0.0 {
            e2.sqrt()
        } else {
            0.02
        }
    };
    Vector3::new(
        edge(i.x, i.y, i.z),
        edge(i.y, i.z, i.x),
        edge(i.z, i.x, i.y),
    )
}

/// Writes the `/tf` message of `s` with joint positions `q` (tree order) at `time`: `world →
/// base` in f64, every other body relative to its parent to 10⁻⁶.
pub(crate) fn write_tree_tf(
    out: &mut String,
    time: &str,
    s: &Sample,
    shape: &TreeShape,
    q: &[f64],
) {
    out.push_str("{\"transforms\":[");
    let base = Isometry3::from_parts(s.base_position.into(), s.torso);
    transform(out, time, WORLD_FRAME, BASE_FRAME, &base, true);
    let mut j = 0;
    for (k, joint) in shape.joints.iter().enumerate() {
        let (Some(joint), Some(parent)) = (joint, shape.parents[k]) else {
            continue;
        };
        let local = joint.origin * joint.motion_at(q.get(j).copied().unwrap_or(0.0));
        j += 1;
        out.push(',');
        transform(
            out,
            time,
            &shape.frame_ids[parent],
            &shape.frame_ids[k],
            &local,
            false,
        );
    }
    out.push_str("]}");
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_inertia_box_of_a_box_is_the_box() {
        // A 2 kg box 0.1 × 0.2 × 0.3 m: I_x = m (b² + c²) / 12, ….
        let (m, a, b, c) = (2.0, 0.1, 0.2, 0.3);
        let i = Vector3::new(
            m * (b * b + c * c) / 12.0,
            m * (a * a + c * c) / 12.0,
            m * (a * a + b * b) / 12.0,
        );
        let e = inertia_box(m, &i);
        assert!((e - Vector3::new(a, b, c)).norm() < 1e-12, "{e}");
        assert_eq!(inertia_box(1.0, &Vector3::zeros()), Vector3::repeat(0.02));
    }

    #[test]
    fn principal_axes_diagonalise_the_inertia() {
        let r = UnitQuaternion::from_euler_angles(0.3, -0.2, 0.7);
        let d = Matrix3::from_diagonal(&Vector3::new(0.01, 0.02, 0.04));
        let inertia = r.to_rotation_matrix() * d * r.to_rotation_matrix().transpose();
        let (q, moments) = principal_axes(&inertia);
        let back = q.to_rotation_matrix().transpose() * inertia * q.to_rotation_matrix();
        let diag = Matrix3::from_diagonal(&moments);
        assert!((back - diag).norm() < 1e-12);
    }
}
