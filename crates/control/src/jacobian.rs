//! Limb kinematics for the controller: link frames in the world, the end-effector Jacobian from
//! the base to the end effector, and the generalized gravity force of the limb's links.

use nalgebra::{Isometry3, Matrix6, Point3, Vector3, Vector6};

use mcdcm_plant::{JOINTS_PER_LIMB, LimbSpec, limb_link_frames};

/// The joint axes of every limb in the joint's parent frame, in the plant's order
/// (α about y, β about the rotated x, d along −z, γ₁ about x, γ₂ about y, γ₃ about z);
/// `true` marks a revolute joint. Mirrors the plant's chain (checked against finite differences
/// of [`limb_link_frames`] in `tests/jacobian_matches_finite_differences.rs`).
const AXES: [(bool, [f64; 3]); JOINTS_PER_LIMB] = [
    (true, [0.0, 1.0, 0.0]),
    (true, [1.0, 0.0, 0.0]),
    (false, [0.0, 0.0, -1.0]),
    (true, [1.0, 0.0, 0.0]),
    (true, [0.0, 1.0, 0.0]),
    (true, [0.0, 0.0, 1.0]),
];

/// Kinematic quantities of one limb at one configuration, all in the world frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LimbKinematics {
    /// Link frames in the world, `frames[5]` the end-effector frame.
    pub frames: [Isometry3<f64>; JOINTS_PER_LIMB],
    /// Geometric Jacobian J (6 × 6): column k maps q̇_k to the end-effector twist
    /// (linear velocity of the end-effector point (m/s), angular velocity (rad/s)), world axes.
    pub jacobian: Matrix6<f64>,
    /// Generalized gravity force on the limb's joints, Q_g,k = Σ_{i ≥ k} (∂c_i/∂q_k)ᵀ m_i g
    /// (N·m; N for `d`), g = (0, 0, −g).
    pub gravity: Vector6<f64>,
}

impl LimbKinematics {
    /// Frames, Jacobian and gravity force of `limb` for joint positions `q` (rad, m) with the base
    /// at `base` (world pose of the torso frame) and gravity `gravity` (m/s², along −z).
    pub fn new(
        limb: &LimbSpec,
        q: [f64; JOINTS_PER_LIMB],
        base: &Isometry3<f64>,
        gravity: f64,
    ) -> Self {
        let local = limb_link_frames(limb, q);
        let mut frames = local;
        for (w, l) in frames.iter_mut().zip(local.iter()) {
            *w = base * l;
        }
        let ee = frames[JOINTS_PER_LIMB - 1].translation.vector;
        let g = Vector3::new(0.0, 0.0, -gravity);
        let mut jacobian = Matrix6::zeros();
        let mut gravity_force = Vector6::zeros();
        for (k, (revolute, axis)) in AXES.iter().enumerate() {
            // A joint turns (or slides) about its parent's axis; the child frame shares that axis
            // and, for a revolute joint, its origin.
            let a = frames[k].rotation * Vector3::from(*axis);
            let origin = frames[k].translation.vector;
            let mut q_g = 0.0;
            for i in k..JOINTS_PER_LIMB {
                let link = &limb.links[i];
                let c = (frames[i] * Point3::from(link.com)).coords;
                let fg = link.mass * g;
                q_g += if *revolute {
                    a.dot(&(c - origin).cross(&fg))
                } else {
                    a.dot(&fg)
                };
            }
            gravity_force[k] = q_g;
            let (lin, ang) = if *revolute {
                (a.cross(&(ee - origin)), a)
            } else {
                (a, Vector3::zeros())
            };
            jacobian.fixed_view_mut::<3, 1>(0, k).copy_from(&lin);
            jacobian.fixed_view_mut::<3, 1>(3, k).copy_from(&ang);
        }
        Self {
            frames,
            jacobian,
            gravity: gravity_force,
        }
    }

    /// World pose of the end-effector frame.
    pub fn end_effector(&self) -> Isometry3<f64> {
        self.frames[JOINTS_PER_LIMB - 1]
    }
}
