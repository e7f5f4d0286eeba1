//! Frames on the tree and their Jacobians.
//!
//! A frame fixed in body k at placement P (in the body frame) has the world pose T_k P (body
//! poses from [`Tree::body_poses`]). Its
//! Jacobian with respect to a set of joints J (the base held) maps their rates to the frame's
//! linear and angular velocity in the world: for a joint j that is an ancestor of body k
//! (or k itself), with world axis â_j through o_j,
//!
//! revolute: (â_j × (p − o_j), â_j),   prismatic: (â_j, 0),
//!
//! and zero for any other joint (it does not move the frame).

use nalgebra::{DMatrix, Isometry3};

use crate::tree::{Motion, Tree};

impl Tree {
    /// Whether joint `joint` (index; it moves body `joint + 1`) moves body `body`.
    pub fn moves(&self, joint: usize, body: usize) -> bool {
        let mut b = body;
        loop {
            if b == joint + 1 {
                return true;
            }
            match self.bodies[b].parent {
                Some(p) => b = p,
                None => return false,
            }
        }
    }

    /// Writes into `jacobian` (6 × `joints.len()`: linear rows, then angular) the Jacobian of
    /// the frame at `placement` in body `body` with respect to `joints`, at `poses`.
    pub fn frame_jacobian(
        &self,
        poses: &[Isometry3<f64>],
        body: usize,
        placement: &Isometry3<f64>,
        joints: &[usize],
        jacobian: &mut DMatrix<f64>,
    ) {
        assert_eq!(
            jacobian.shape(),
            (6, joints.len()),
            "6 × one column per joint"
        );
        let p = (poses[body] * placement).translation.vector;
        for (c, &j) in joints.iter().enumerate() {
            let mut column = jacobian.column_mut(c);
            column.fill(0.0);
            if !self.moves(j, body) {
                continue;
            }
            let joint = self.bodies[j + 1]
                .joint
                .as_ref()
                .expect("every body but the base has a joint");
            let axis = poses[j + 1].rotation * joint.axis.into_inner();
            match joint.motion {
                Motion::Revolute => {
                    let o = poses[j + 1].translation.vector;
                    column
                        .fixed_rows_mut::<3>(0)
                        .copy_from(&axis.cross(&(p - o)));
                    column.fixed_rows_mut::<3>(3).copy_from(&axis);
                }
                Motion::Prismatic => column.fixed_rows_mut::<3>(0).copy_from(&axis),
            }
        }
    }
}
