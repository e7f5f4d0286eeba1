//! Kinematics and rigid-body dynamics of a [`Tree`] on a floating base: body poses, total mass,
//! CoM, the generalized gravity vector and the joint-space mass matrix.
//!
//! **Coordinates.** A configuration is the base pose T_b = (R_b, o_b) in the world and the joint
//! positions q (rad or m, in body order: joint j moves body j + 1). Velocities are
//! ν = (v_b, ω_b, q̇), v_b and ω_b the base origin's linear and the base's angular velocity,
//! both in the **base frame** (Pinocchio's free-flyer convention), then the joint rates.
//!
//! **Poses.** T_k = T_{λ(k)} · O_k · Φ_k(q_k), O_k the joint's origin in the parent body frame,
//! Φ_k a rotation about (revolute) or a translation along (prismatic) the joint axis a_k.
//! Joint k's axis in the world is â_k = R_k a_k through the point o_k (T_k's origin).
//!
//! **Jacobians.** For body k's CoM c_k = T_k c̄_k, the columns of J_v,k (velocity of c_k) and
//! J_ω,k (angular velocity) are
//! - base linear: J_v = R_b, J_ω = 0; base angular: J_v = −[c_k − o_b]_× R_b, J_ω = R_b;
//! - an ancestor revolute joint j: J_v = â_j × (c_k − o_j), J_ω = â_j; prismatic: J_v = â_j,
//!   J_ω = 0; all other columns are zero.
//!
//! **Mass matrix.** The kinetic energy ½ νᵀ M ν with
//!
//! M = Σ_k m_k J_v,kᵀ J_v,k + J_ω,kᵀ (R_k Ī_k R_kᵀ) J_ω,k,
//!
//! Ī_k the body's inertia about its CoM in the body frame.
//!
//! **Gravity.** The potential V = Σ_k m_k g e_zᵀ c_k (gravity −g e_z, g > 0) gives the
//! generalized gravity g(q) = ∂V/∂q, the force that holds the robot still (M ν̇ + g = τ at rest):
//! with m_S and h_S = Σ_{k∈S} m_k c_k the mass and first moment of the subtree S of joint j,
//!
//! g_j = â_j · ((h_S − m_S o_j) × g e_z)   (revolute),   g_j = â_j · (m_S g e_z)   (prismatic),
//!
//! and for the base g_v = R_bᵀ (m g e_z), g_ω = R_bᵀ ((h − m o_b) × g e_z). The gravity is
//! found from subtree sums, not from the Jacobians, so the two are independent checks of each
//! other (`tests/`).

use nalgebra::{DMatrix, DVector, Isometry3, Matrix3, Point3, Vector3};

use crate::tree::{Motion, Tree};

/// Size of the base's velocity block.
pub const BASE_DOF: usize = 6;

impl Tree {
    /// Number of movable joints (the tree's bodies but the base).
    pub fn joint_count(&self) -> usize {
        self.bodies.len() - 1
    }

    /// Total mass (kg).
    pub fn mass(&self) -> f64 {
        self.bodies.iter().map(|b| b.mass).sum()
    }

    /// Every body's pose in the world for base pose `base` and joint positions `q`
    /// (`q.len()` = [`Tree::joint_count`]).
    pub fn body_poses(&self, base: &Isometry3<f64>, q: &[f64]) -> Vec<Isometry3<f64>> {
        let mut poses = vec![Isometry3::identity(); self.bodies.len()];
        self.body_poses_into(base, q, &mut poses);
        poses
    }

    /// [`Tree::body_poses`] into `poses` (one per body), allocating nothing.
    pub fn body_poses_into(&self, base: &Isometry3<f64>, q: &[f64], poses: &mut [Isometry3<f64>]) {
        assert_eq!(q.len(), self.joint_count(), "one position per joint");
        assert_eq!(poses.len(), self.bodies.len(), "one pose per body");
        for (k, body) in self.bodies.iter().enumerate() {
            poses[k] = match (body.parent, &body.joint) {
                (Some(p), Some(j)) => poses[p] * j.origin * j.motion_at(q[k - 1]),
                _ => *base,
            };
        }
    }

    /// Whole-body CoM in the world (m) at `poses` (from [`Tree::body_poses`]).
    pub fn com(&self, poses: &[Isometry3<f64>]) -> Vector3<f64> {
        let mut h = Vector3::zeros();
        for (b, pose) in self.bodies.iter().zip(poses) {
            h += (pose * Point3::from(b.com)).coords * b.mass;
        }
        h / self.mass()
    }

    /// The generalized gravity g(q) (6 + n: base force and moment in the base frame, then the
    /// joints' N·m or N) at `poses` for gravity `gravity` (m/s², downwards).
    pub fn gravity(&self, poses: &[Isometry3<f64>], gravity: f64) -> DVector<f64> {
        let n = self.bodies.len();
        let mut g = DVector::zeros(BASE_DOF + n - 1);
        let mut mass = vec![0.0; n];
        let mut moment = vec![Vector3::zeros(); n];
        self.gravity_into(poses, gravity, &mut g, &mut mass, &mut moment);
        g
    }

    /// [`Tree::gravity`] into `g` (6 + n), with `mass` and `moment` (one per body) as scratch
    /// for the subtree sums; allocates nothing.
    pub fn gravity_into(
        &self,
        poses: &[Isometry3<f64>],
        gravity: f64,
        g: &mut DVector<f64>,
        mass: &mut [f64],
        moment: &mut [Vector3<f64>],
    ) {
        let n = self.bodies.len();
        assert_eq!(g.len(), BASE_DOF + n - 1, "6 + one entry per joint");
        assert!(
            mass.len() == n && moment.len() == n,
            "scratch: one entry per body"
        );
        // Subtree mass and first moment, leaves first (parents have smaller indices).
        mass.fill(0.0);
        moment.fill(Vector3::zeros());
        for k in (0..n).rev() {
            let b = &self.bodies[k];
            mass[k] += b.mass;
            moment[k] += (poses[k] * Point3::from(b.com)).coords * b.mass;
            if let Some(p) = b.parent {
                mass[p] += mass[k];
                let m = moment[k];
                moment[p] += m;
            }
        }
        let up = Vector3::new(0.0, 0.0, gravity);
        let rb = poses[0].rotation.to_rotation_matrix();
        let ob = poses[0].translation.vector;
        g.fixed_rows_mut::<3>(0)
            .copy_from(&(rb.transpose() * (up * mass[0])));
        g.fixed_rows_mut::<3>(3)
            .copy_from(&(rb.transpose() * (moment[0] - ob * mass[0]).cross(&up)));
        for k in 1..n {
            let j = self.bodies[k]
                .joint
                .as_ref()
                .expect("every body but the base has a joint");
            let axis = poses[k].rotation * j.axis.into_inner();
            let o = poses[k].translation.vector;
            g[BASE_DOF + k - 1] = match j.motion {
                Motion::Revolute => axis.dot(&(moment[k] - o * mass[k]).cross(&up)),
                Motion::Prismatic => axis.dot(&(up * mass[k])),
            };
        }
    }

    /// The mass matrix M (6 + n square, symmetric) at `poses`, in the coordinates of the module
    /// docs.
    pub fn mass_matrix(&self, poses: &[Isometry3<f64>]) -> DMatrix<f64> {
        let dof = BASE_DOF + self.joint_count();
        let mut m = DMatrix::zeros(dof, dof);
        let rb = *poses[0].rotation.to_rotation_matrix().matrix();
        let ob = poses[0].translation.vector;
        // Nonzero columns of one body's Jacobian: (column, J_v column, J_ω column).
        let mut cols: Vec<(usize, Vector3<f64>, Vector3<f64>)> = Vec::with_capacity(dof);
        for (k, body) in self.bodies.iter().enumerate() {
            if body.mass == 0.0 && body.inertia == Matrix3::zeros() {
                continue;
            }
            let c = (poses[k] * Point3::from(body.com)).coords;
            let r = poses[k].rotation.to_rotation_matrix();
            let inertia = r.matrix() * body.inertia * r.matrix().transpose();
            cols.clear();
            for i in 0..3 {
                let e = rb.column(i).into_owned();
                cols.push((i, e, Vector3::zeros()));
                cols.push((3 + i, e.cross(&(c - ob)), e));
            }
            let mut a = k;
            while let (Some(p), Some(j)) = (self.bodies[a].parent, &self.bodies[a].joint) {
                let axis = poses[a].rotation * j.axis.into_inner();
                let col = BASE_DOF + a - 1;
                match j.motion {
                    Motion::Revolute => {
                        let o = poses[a].translation.vector;
                        cols.push((col, axis.cross(&(c - o)), axis));
                    }
                    Motion::Prismatic => cols.push((col, axis, Vector3::zeros())),
                }
                a = p;
            }
            for (ia, va, wa) in &cols {
                let iwa = inertia * wa;
                for (ib, vb, wb) in &cols {
                    m[(*ia, *ib)] += body.mass * va.dot(vb) + iwa.dot(wb);
                }
            }
        }
        m
    }
}
