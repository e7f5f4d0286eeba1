//! The joint-space dynamics of the rapier multibody, read from rapier itself: the actuated
//! joints' block of the mass matrix and their gravity torques.
//!
//! With generalized velocities v = (v_base, q̇) (6 + 24) the multibody's kinetic energy is
//! ½ vᵀ M(q) v, M = Σᵢ Jᵢᵀ diag(mᵢ I₃, Iᵢ) Jᵢ + diag(armature), Jᵢ the body Jacobian of link i
//! (velocity of its CoM and angular velocity, world frame). The block M_qq of the actuated
//! joints does not depend on how the floating base's velocity is parametrised: with v_base = 0
//! the torso is at rest whatever the parametrisation. Likewise the gravity torques
//!
//! g_q = −Σᵢ J_{v,i,q}ᵀ mᵢ g⃗,   g⃗ = (0, 0, −g),
//!
//! the joint torques that hold the limbs against gravity (MuJoCo's `qfrc_bias` at zero
//! velocity, Pinocchio's RNEA with zero velocity and acceleration).

use nalgebra::DMatrix;

use super::Plant;
use crate::config::NUM_JOINTS;

/// M_qq and g_q of the actuated joints at one configuration (joint order `6 l + k`).
#[derive(Debug, Clone, PartialEq)]
pub struct JointSpaceDynamics {
    /// Joint-space mass matrix block of the 24 actuated joints, armature included
    /// (kg·m², kg·m, kg by joint kind), row and column `6 l + k`.
    pub mass_matrix: [[f64; NUM_JOINTS]; NUM_JOINTS],
    /// Gravity torques (N·m; N for each `d`): the torques that hold the configuration against
    /// gravity when nothing moves.
    pub gravity_torques: [f64; NUM_JOINTS],
}

impl Plant {
    /// The joint-space mass matrix block and gravity torques of the actuated joints at the
    /// current configuration, from rapier's own multibody: a copy of it assembles its mass
    /// matrix with Δt = 0 (armature on the diagonal, no damping or spring terms; rapier's
    /// `Multibody::dof_inverse_inertia`), whose LU factors are multiplied back into M, and its
    /// body Jacobians give g_q. The plant itself is not changed.
    pub fn joint_space_dynamics(&self) -> Option<JointSpaceDynamics> {
        let (mb, full) = assembled_mass(
            self.multibody_joints.get_multibody(self.multibody)?,
            &self.bodies,
        )?;
        let mut mass_matrix = [[0.0; NUM_JOINTS]; NUM_JOINTS];
        for (i, row) in mass_matrix.iter_mut().enumerate() {
            for (j, value) in row.iter_mut().enumerate() {
                *value = full[(self.dof[i], self.dof[j])];
            }
        }
        let g = -self.config.gravity;
        let mut gravity_torques = [0.0; NUM_JOINTS];
        for link in mb.links() {
            let mass = self.bodies.get(link.rigid_body_handle())?.mass();
            let jacobian = mb.body_jacobian(link.link_id());
            for (j, tau) in gravity_torques.iter_mut().enumerate() {
                // Row 2: the z velocity of the link's CoM per unit joint velocity.
                *tau -= jacobian[(2, self.dof[j])] * mass * g;
            }
        }
        Some(JointSpaceDynamics {
            mass_matrix,
            gravity_torques,
        })
    }

    /// Makes rapier assemble the multibody's mass matrix over every column of each body Jacobian
    /// (`true`, rapier 0.36.1's code as released) instead of the columns of each link's ancestor
    /// joints only (`false`, the default; `third_party/rapier3d-f64/PATCHED.md`). Both give
    /// bitwise the same matrices and so the same motion; the dense path is the reference the
    /// default is tested against, and about twice as slow a step (`mcdcm bench` compares them).
    pub fn set_dense_mass_matrix(&mut self, dense: bool) {
        if let Some(mb) = self.multibody_joints.get_multibody_mut(self.multibody) {
            mb.set_dense_mass_matrix(dense);
        }
    }

    /// The multibody's mass matrix (6 base + 24 joint coordinates, rapier's order; armature and
    /// Δt·damping on the diagonal, no gyroscopic or Coriolis terms) as the last step assembled it.
    pub fn assembled_mass_matrix(&self) -> Option<&DMatrix<f64>> {
        self.multibody_joints
            .get_multibody(self.multibody)
            .map(|mb| mb.augmented_mass())
    }
}

/// A copy of `multibody` with its mass matrix assembled at Δt = 0 (armature on the diagonal, no
/// damping or spring terms; rapier's `Multibody::dof_inverse_inertia`), and that matrix (all its
/// DoFs, rapier's order) multiplied back from the LU factors rapier keeps.
pub(crate) fn assembled_mass(
    multibody: &rapier3d_f64::dynamics::Multibody,
    bodies: &rapier3d_f64::dynamics::RigidBodySet,
) -> Option<(rapier3d_f64::dynamics::Multibody, DMatrix<f64>)> {
    let mut mb = multibody.clone();
    // Runs forward kinematics and assembles M + armature into the LU of the copy.
    mb.dof_inverse_inertia(bodies);
    let n = mb.ndofs();
    let (p, l, u) = mb.inv_augmented_mass().clone().unpack();
    let mut full: DMatrix<f64> = l * u;
    p.inv_permute_rows(&mut full);
    (full.nrows() == n && full.ncols() == n).then_some((mb, full))
}
