//! Link frames of one limb in the base frame: the RRP chain of eq. (23) and the end-effector
//! rotations, the same chain the rapier multibody is built from.

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

use crate::config::{JOINTS_PER_LIMB, LimbSpec};

/// What one joint does to its child link.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum JointKind {
    /// Rotation about the parent-frame axis with this index (0 = x, 1 = y, 2 = z).
    Revolute(usize),
    /// Translation along the parent frame's −z by the coordinate `d`.
    PrismaticDown,
}

/// The joint kinds of every limb: α about y, β about the rotated x, d along the resulting −z,
/// then γ₁ about x, γ₂ about y, γ₃ about z at the end effector.
pub(crate) const LIMB_JOINTS: [JointKind; JOINTS_PER_LIMB] = [
    JointKind::Revolute(1),
    JointKind::Revolute(0),
    JointKind::PrismaticDown,
    JointKind::Revolute(0),
    JointKind::Revolute(1),
    JointKind::Revolute(2),
];

/// Frames of the six links of `limb` in the base frame for joint positions `q`
/// (rad, rad, m, rad, rad, rad). Link 0 and 1 sit at the hip/shoulder, links 2-5 at the end
/// effector, so `frames[5]` is the end-effector frame and, for β = 0,
/// p = Δp + (−d sin α, 0, −d cos α) as in eq. (23).
pub fn limb_link_frames(
    limb: &LimbSpec,
    q: [f64; JOINTS_PER_LIMB],
) -> [Isometry3<f64>; JOINTS_PER_LIMB] {
    let mut frames = [Isometry3::identity(); JOINTS_PER_LIMB];
    let mut parent = Isometry3::from_parts(
        Translation3::from(limb.joint_offset),
        UnitQuaternion::identity(),
    );
    for (k, kind) in LIMB_JOINTS.iter().enumerate() {
        let local = match kind {
            JointKind::Revolute(axis) => {
                let mut e = Vector3::zeros();
                e[*axis] = 1.0;
                Isometry3::rotation(e * q[k])
            }
            JointKind::PrismaticDown => Isometry3::translation(0.0, 0.0, -q[k]),
        };
        parent *= local;
        frames[k] = parent;
    }
    frames
}

/// Joint positions (α, β, d, γ₁, γ₂, γ₃) that put the end effector of `limb` at `target`, a pose
/// in the base frame: the inverse of eq. (23) for the position,
///
/// r = p − Δp,  d = |r|,  β = asin(r_y / d),  α = atan2(−r_x, −r_z),
///
/// and the x-y-z angles of M = (R_y(α) R_x(β))ᵀ R for the orientation,
/// M = R_x(γ₁) R_y(γ₂) R_z(γ₃): γ₂ = asin(M₀₂), γ₁ = atan2(−M₁₂, M₂₂), γ₃ = atan2(−M₀₁, M₀₀).
/// `None` when the point is at the hip/shoulder (d = 0) or γ₂ is within 10⁻⁶ of ±90° (the x-y-z
/// angles are singular there). Joint limits are not checked.
pub fn limb_inverse_kinematics(
    limb: &LimbSpec,
    target: &Isometry3<f64>,
) -> Option<[f64; JOINTS_PER_LIMB]> {
    let r = target.translation.vector - limb.joint_offset;
    let d = r.norm();
    if d.is_nan() || d <= 1e-9 {
        return None;
    }
    let beta = (r.y / d).clamp(-1.0, 1.0).asin();
    let alpha = (-r.x).atan2(-r.z);
    let limb_rotation = UnitQuaternion::from_axis_angle(&Vector3::y_axis(), alpha)
        * UnitQuaternion::from_axis_angle(&Vector3::x_axis(), beta);
    let m = (limb_rotation.inverse() * target.rotation)
        .to_rotation_matrix()
        .into_inner();
    let s = m[(0, 2)].clamp(-1.0, 1.0);
    if s.abs() > 1.0 - 1e-6 {
        return None;
    }
    let g2 = s.asin();
    let g1 = (-m[(1, 2)]).atan2(m[(2, 2)]);
    let g3 = (-m[(0, 1)]).atan2(m[(0, 0)]);
    Some([alpha, beta, d, g1, g2, g3])
}
