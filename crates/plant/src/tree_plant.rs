//! A rapier multibody built from any rigid-body tree of a URDF (`mcdcm_urdf::Tree`): the base
//! as the floating root, one link per tree body with the tree's mass properties, a revolute or
//! prismatic multibody joint per tree joint (its frames turned so that rapier's free x axis is
//! the URDF axis, its limits the URDF's), no armature and no damping (a URDF has neither).
//!
//! Today it serves the model checks: rapier's own mass, CoM, joint-space gravity torques and
//! mass matrix at a configuration, compared with Pinocchio's on G1, Talos and TORO
//! (`tests/fmu/test_urdf_robots.py`). Stepping, contacts and torques come with the controller
//! for these robots.

use mcdcm_urdf::{Motion, Tree};
use nalgebra::{DMatrix, DVector, Isometry3, UnitQuaternion, Vector3};
use rapier3d_f64::prelude::*;

use crate::convert::{pose_to_glam, rot_to_glam, to_glam, to_na};
use crate::error::PlantError;

/// The rapier multibody of a [`Tree`].
pub struct TreePlant {
    bodies: RigidBodySet,
    multibody_joints: MultibodyJointSet,
    multibody: MultibodyIndex,
    /// Rigid body of each tree body.
    links: Vec<RigidBodyHandle>,
    /// The multibody link id of each tree joint's body.
    link_ids: Vec<usize>,
    /// rapier's generalized-coordinate index of each tree joint.
    dof: Vec<usize>,
    /// Revolute (true) or prismatic, per tree joint.
    revolute: Vec<bool>,
    gravity: f64,
}

/// A body's principal axes (as a rotation from the body frame) and moments (kg·m², ≥ 0), by
/// nalgebra's symmetric eigensolver (machine precision; parry's `with_inertia_matrix`
/// diagonalizes less exactly: 1e-5 relative on G1's hips). A body with mass and a zero moment is
/// [`PlantError::DegenerateInertia`].
pub(crate) fn principal_inertia(
    body: &mcdcm_urdf::Body,
) -> Result<(UnitQuaternion<f64>, Vector3<f64>), PlantError> {
    let eigen = body.inertia.symmetric_eigen();
    if body.mass > 0.0 && eigen.eigenvalues.min() <= 1e-12 * body.mass {
        return Err(PlantError::DegenerateInertia {
            link: body.link.clone(),
            mass: body.mass,
            moments: [
                eigen.eigenvalues[0],
                eigen.eigenvalues[1],
                eigen.eigenvalues[2],
            ],
        });
    }
    let mut axes = eigen.eigenvectors;
    let mut moments = eigen.eigenvalues;
    if axes.determinant() < 0.0 {
        axes.swap_columns(1, 2);
        moments.swap_rows(1, 2);
    }
    let frame =
        UnitQuaternion::from_rotation_matrix(&nalgebra::Rotation3::from_matrix_unchecked(axes));
    Ok((frame, moments.map(|m| m.max(0.0))))
}

/// The rotation taking x to `axis` (a half turn about z for −x).
fn x_to(axis: &Vector3<f64>) -> UnitQuaternion<f64> {
    UnitQuaternion::rotation_between(&Vector3::x(), axis).unwrap_or_else(|| {
        UnitQuaternion::from_axis_angle(&Vector3::z_axis(), std::f64::consts::PI)
    })
}

impl TreePlant {
    /// Builds the multibody of `tree` under gravity `gravity` (m/s², along −z), every joint at 0
    /// and the base at the origin.
    pub fn new(tree: &Tree, gravity: f64) -> Result<TreePlant, PlantError> {
        let mut bodies = RigidBodySet::new();
        let colliders = ColliderSet::new();
        let mut multibody_joints = MultibodyJointSet::new();
        let mut links = Vec::with_capacity(tree.bodies.len());
        for body in &tree.bodies {
            let (frame, moments) = principal_inertia(body)?;
            let props = MassProperties::with_principal_inertia_frame(
                to_glam(&body.com),
                body.mass,
                to_glam(&moments),
                rot_to_glam(&frame),
            );
            links.push(
                bodies.insert(
                    RigidBodyBuilder::dynamic()
                        .can_sleep(false)
                        .additional_mass_properties(props)
                        .build(),
                ),
            );
        }
        let mut revolute = Vec::with_capacity(tree.joint_count());
        for (k, body) in tree.bodies.iter().enumerate().skip(1) {
            let (Some(parent), Some(joint)) = (body.parent, &body.joint) else {
                return Err(PlantError::JointRejected {
                    link: body.link.clone(),
                });
            };
            let align = x_to(&joint.axis);
            let free = match joint.motion {
                Motion::Revolute => JointAxesMask::ANG_X,
                Motion::Prismatic => JointAxesMask::LIN_X,
            };
            let frame1 =
                Isometry3::from_parts(joint.origin.translation, joint.origin.rotation * align);
            let frame2 = Isometry3::from_parts(nalgebra::Translation3::identity(), align);
            let mut builder = GenericJointBuilder::new(JointAxesMask::all() - free)
                .local_frame1(pose_to_glam(&frame1))
                .local_frame2(pose_to_glam(&frame2));
            if joint.lower.is_finite() && joint.upper.is_finite() {
                let axis = match joint.motion {
                    Motion::Revolute => JointAxis::AngX,
                    Motion::Prismatic => JointAxis::LinX,
                };
                builder = builder.limits(axis, [joint.lower, joint.upper]);
            }
            multibody_joints
                .insert(links[parent], links[k], builder.build(), true)
                .ok_or_else(|| PlantError::JointRejected {
                    link: body.link.clone(),
                })?;
            revolute.push(joint.motion == Motion::Revolute);
        }
        let rejected = || PlantError::JointRejected {
            link: tree.bodies[0].link.clone(),
        };
        let root = *multibody_joints
            .rigid_body_link(links[0])
            .ok_or_else(rejected)?;
        let mut link_ids = Vec::with_capacity(revolute.len());
        let mut dof = Vec::with_capacity(revolute.len());
        {
            let mb = multibody_joints
                .get_multibody_mut(root.multibody)
                .ok_or_else(rejected)?;
            mb.set_self_contacts_enabled(false);
            let n = mb.ndofs();
            mb.armature_mut().copy_from_slice(&vec![0.0; n]);
            mb.damping_mut().copy_from_slice(&vec![0.0; n]);
        }
        for (k, body) in tree.bodies.iter().enumerate().skip(1) {
            let bad = || PlantError::JointRejected {
                link: body.link.clone(),
            };
            let id = multibody_joints
                .rigid_body_link(links[k])
                .ok_or_else(bad)?
                .id;
            let mb = multibody_joints
                .get_multibody(root.multibody)
                .ok_or_else(bad)?;
            dof.push(mb.link(id).ok_or_else(bad)?.assembly_id());
            link_ids.push(id);
        }
        for h in &links {
            if let Some(rb) = bodies.get_mut(*h) {
                rb.recompute_mass_properties_from_colliders(&colliders);
            }
        }
        let mut plant = TreePlant {
            bodies,
            multibody_joints,
            multibody: root.multibody,
            links,
            link_ids,
            dof,
            revolute,
            gravity,
        };
        plant.set_configuration(&Isometry3::identity(), &vec![0.0; tree.joint_count()])?;
        Ok(plant)
    }

    /// Puts the base at `base` and the joints at `q` (rad or m, tree order), at rest.
    pub fn set_configuration(
        &mut self,
        base: &Isometry3<f64>,
        q: &[f64],
    ) -> Result<(), PlantError> {
        if let Some((joint, value)) = q.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return Err(PlantError::NonFiniteInput {
                joint,
                value: *value,
            });
        }
        assert_eq!(q.len(), self.dof.len(), "one position per joint");
        if let Some(rb) = self.bodies.get_mut(self.links[0]) {
            rb.set_position(pose_to_glam(base), true);
        }
        let Some(mb) = self.multibody_joints.get_multibody_mut(self.multibody) else {
            return Ok(());
        };
        let mut displacement = vec![0.0; mb.ndofs()];
        for (j, &value) in q.iter().enumerate() {
            let slot = if self.revolute[j] { 3 } else { 0 };
            let current = mb
                .link(self.link_ids[j])
                .map_or(0.0, |link| link.joint().coords()[slot]);
            displacement[self.dof[j]] = value - current;
        }
        mb.apply_displacements(&displacement);
        mb.generalized_velocity_mut().fill(0.0);
        mb.forward_kinematics(&self.bodies, true);
        mb.update_rigid_bodies(&mut self.bodies, true);
        Ok(())
    }

    /// The joint positions rapier holds (tree order).
    pub fn joint_positions(&self) -> Vec<f64> {
        let Some(mb) = self.multibody_joints.get_multibody(self.multibody) else {
            return Vec::new();
        };
        (0..self.dof.len())
            .map(|j| {
                let slot = if self.revolute[j] { 3 } else { 0 };
                mb.link(self.link_ids[j])
                    .map_or(f64::NAN, |link| link.joint().coords()[slot])
            })
            .collect()
    }

    /// The total mass rapier's bodies carry (kg).
    pub fn total_mass(&self) -> f64 {
        self.links
            .iter()
            .filter_map(|h| self.bodies.get(*h))
            .map(|rb| rb.mass())
            .sum()
    }

    /// The whole-body CoM from rapier's bodies (world, m).
    pub fn com(&self) -> Vector3<f64> {
        let mut moment = Vector3::zeros();
        let mut mass = 0.0;
        for rb in self.links.iter().filter_map(|h| self.bodies.get(*h)) {
            moment += rb.mass() * to_na(rb.center_of_mass());
            mass += rb.mass();
        }
        moment / mass
    }

    /// The joint-space mass matrix M_qq (n × n, tree order) and gravity torques g_q (the torques
    /// that hold the robot still) from rapier's multibody at the current configuration.
    pub fn joint_space_dynamics(&self) -> Option<(DMatrix<f64>, DVector<f64>)> {
        let (mb, full) = crate::plant::assembled_mass(
            self.multibody_joints.get_multibody(self.multibody)?,
            &self.bodies,
        )?;
        let nj = self.dof.len();
        let m = DMatrix::from_fn(nj, nj, |i, j| full[(self.dof[i], self.dof[j])]);
        let mut g = DVector::zeros(nj);
        for link in mb.links() {
            let mass = self.bodies.get(link.rigid_body_handle())?.mass();
            let jacobian = mb.body_jacobian(link.link_id());
            for j in 0..nj {
                // Row 2: the z velocity of the link's CoM per unit joint velocity.
                g[j] += jacobian[(2, self.dof[j])] * mass * self.gravity;
            }
        }
        Some((m, g))
    }
}
