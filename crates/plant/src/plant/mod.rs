//! The rapier plant: one reduced-coordinate multibody (torso floating, four 6-joint limbs) among
//! fixed environment colliders, driven by joint torques.

use nalgebra::{Isometry3, Point3, Vector3};
use rapier3d_f64::prelude::*;

use crate::config::{JOINTS_PER_LIMB, LimbKind, NUM_JOINTS, NUM_LIMBS, PlantConfig};
use crate::convert::{pose_to_glam, pose_to_na, to_glam, to_na};
use crate::error::PlantError;
use crate::kinematics::{JointKind, LIMB_JOINTS};
use crate::wrench::{ContactWrench, contact_wrench};

mod build;
mod dynamics;
mod loose_box;

pub(crate) use build::{GROUND_HALF, add_environment};
pub use dynamics::JointSpaceDynamics;
pub(crate) use dynamics::assembled_mass;

/// The simulated robot and its world. See the crate docs for the joint order and units.
pub struct Plant {
    config: PlantConfig,
    torso_com: Vector3<f64>,
    gravity: Vector,
    params: IntegrationParameters,
    pipeline: PhysicsPipeline,
    islands: IslandManager,
    broad_phase: BroadPhaseBvh,
    narrow_phase: NarrowPhase,
    bodies: RigidBodySet,
    colliders: ColliderSet,
    impulse_joints: ImpulseJointSet,
    multibody_joints: MultibodyJointSet,
    soft_bodies: SoftBodySet,
    ccd: CCDSolver,
    torso: RigidBodyHandle,
    /// Rigid bodies of the limb links, `links[l][k]` the child of joint `6 l + k`.
    links: [[RigidBodyHandle; JOINTS_PER_LIMB]; NUM_LIMBS],
    /// Index of each joint's first DoF in the multibody's generalized coordinates.
    dof: [usize; NUM_JOINTS],
    /// Multibody link id of each joint's child link.
    link_ids: [usize; NUM_JOINTS],
    /// External force on the torso CoM (N), e.g. a push; zero by default.
    base_force: Vector3<f64>,
    ee_colliders: [ColliderHandle; NUM_LIMBS],
    env_colliders: Vec<ColliderHandle>,
    /// Whether `env_colliders[0]` is the ground plane.
    has_ground: bool,
    /// Free boxes added with [`Plant::add_loose_box`].
    loose: Vec<RigidBodyHandle>,
    multibody: MultibodyIndex,
    last_dt: f64,
    time: f64,
}

impl Clone for Plant {
    /// A copy of the world that steps on exactly as the original would: every set, the
    /// islands, the broad and narrow phases (with their contact manifolds and warm-start
    /// impulses) and the CCD state are cloned; only the [`PhysicsPipeline`], which holds
    /// scratch buffers and no state, is made afresh. Tested bit for bit through the closed loop
    /// (`crates/sim/tests/a_fall_keeps_every_value_finite.rs`, `checkpoints_restore_bit_identically.rs`).
    fn clone(&self) -> Self {
        Self {
            config: self.config.clone(),
            torso_com: self.torso_com,
            gravity: self.gravity,
            params: self.params,
            pipeline: PhysicsPipeline::new(),
            islands: self.islands.clone(),
            broad_phase: self.broad_phase.clone(),
            narrow_phase: self.narrow_phase.clone(),
            bodies: self.bodies.clone(),
            colliders: self.colliders.clone(),
            impulse_joints: self.impulse_joints.clone(),
            multibody_joints: self.multibody_joints.clone(),
            soft_bodies: self.soft_bodies.clone(),
            ccd: self.ccd.clone(),
            torso: self.torso,
            links: self.links,
            dof: self.dof,
            link_ids: self.link_ids,
            base_force: self.base_force,
            ee_colliders: self.ee_colliders,
            env_colliders: self.env_colliders.clone(),
            has_ground: self.has_ground,
            loose: self.loose.clone(),
            multibody: self.multibody,
            last_dt: self.last_dt,
            time: self.time,
        }
    }
}

impl Plant {
    /// Puts the robot at rest in a configuration: base pose (torso frame, origin at the planning
    /// CoM, in the world) and joint positions (rad; m for each limb's `d`). Velocities are zeroed.
    pub fn set_configuration(
        &mut self,
        base: &Isometry3<f64>,
        q: &[f64; NUM_JOINTS],
    ) -> Result<(), PlantError> {
        if let Some((joint, value)) = q.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return Err(PlantError::NonFiniteInput {
                joint,
                value: *value,
            });
        }
        if let Some(rb) = self.bodies.get_mut(self.torso) {
            rb.set_position(pose_to_glam(base), true);
        }
        let Some(mb) = self.multibody_joints.get_multibody_mut(self.multibody) else {
            return Ok(());
        };
        let mut disp = vec![0.0; mb.ndofs()];
        for (j, kind) in LIMB_JOINTS.iter().cycle().take(NUM_JOINTS).enumerate() {
            let current = mb
                .link(self.link_ids[j])
                .map_or(0.0, |link| coordinate(link.joint().coords(), *kind));
            disp[self.dof[j]] = q[j] - current;
        }
        mb.apply_displacements(&disp);
        mb.generalized_velocity_mut().fill(0.0);
        mb.forward_kinematics(&self.bodies, true);
        mb.update_rigid_bodies(&mut self.bodies, true);
        for h in std::iter::once(self.torso).chain(self.links.iter().flatten().copied()) {
            if let Some(rb) = self.bodies.get_mut(h) {
                rb.set_linvel(Vector::ZERO, true);
                rb.set_angvel(Vector::ZERO, true);
            }
        }
        Ok(())
    }

    /// Sets a constant external force on the torso CoM (N, world frame), applied every step until
    /// changed; zero to remove it.
    pub fn set_base_external_force(&mut self, force: Vector3<f64>) {
        self.base_force = force;
    }

    /// Advances the world by `dt` (s) under joint torques `tau` (N·m for revolute joints, N for
    /// each prismatic `d`; positive increases the joint coordinate), held over the step.
    ///
    /// rapier has no joint-torque input: each torque is applied as an equal and opposite body
    /// torque (revolute) or force pair on one line of action (prismatic) to the joint's child and
    /// parent links, which the multibody maps through Jᵀ onto exactly that joint's coordinate.
    pub fn step(&mut self, tau: &[f64; NUM_JOINTS], dt: f64) -> Result<(), PlantError> {
        if !(dt.is_finite() && dt > 0.0) {
            return Err(PlantError::InvalidTimeStep { dt });
        }
        if let Some((joint, value)) = tau.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return Err(PlantError::NonFiniteInput {
                joint,
                value: *value,
            });
        }
        for h in std::iter::once(self.torso).chain(self.links.iter().flatten().copied()) {
            if let Some(rb) = self.bodies.get_mut(h) {
                rb.reset_forces(false);
                rb.reset_torques(false);
            }
        }
        if let Some(rb) = self.bodies.get_mut(self.torso) {
            rb.add_force(to_glam(&self.base_force), true);
        }
        for (j, kind) in LIMB_JOINTS.iter().cycle().take(NUM_JOINTS).enumerate() {
            let (l, k) = (j / JOINTS_PER_LIMB, j % JOINTS_PER_LIMB);
            let child = self.links[l][k];
            let parent = if k == 0 {
                self.torso
            } else {
                self.links[l][k - 1]
            };
            let Some(rb) = self.bodies.get(child) else {
                continue;
            };
            let rot = rb.position().rotation;
            match kind {
                JointKind::Revolute(axis) => {
                    let torque = rot * unit(*axis) * tau[j];
                    if let Some(rb) = self.bodies.get_mut(child) {
                        rb.add_torque(torque, true);
                    }
                    if let Some(rb) = self.bodies.get_mut(parent) {
                        rb.add_torque(-torque, true);
                    }
                }
                JointKind::PrismaticDown => {
                    let force = rot * Vector::new(0.0, 0.0, -tau[j]);
                    let point = rb.center_of_mass();
                    if let Some(rb) = self.bodies.get_mut(child) {
                        rb.add_force_at_point(force, point, true);
                    }
                    if let Some(rb) = self.bodies.get_mut(parent) {
                        rb.add_force_at_point(-force, point, true);
                    }
                }
            }
        }
        self.params.dt = dt;
        self.pipeline.step(
            self.gravity,
            &self.params,
            &mut self.islands,
            &mut self.broad_phase,
            &mut self.narrow_phase,
            &mut self.bodies,
            &mut self.colliders,
            &mut self.impulse_joints,
            &mut self.multibody_joints,
            &mut self.soft_bodies,
            &mut self.ccd,
            &(),
            &(),
        );
        self.last_dt = dt;
        self.time += dt;
        Ok(())
    }

    /// The configuration this plant was built from.
    pub fn config(&self) -> &PlantConfig {
        &self.config
    }

    /// Simulated time since construction (s).
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Pose of the base frame (torso, origin at the planning CoM in the nominal posture) in the
    /// world.
    pub fn base_pose(&self) -> Isometry3<f64> {
        self.bodies
            .get(self.torso)
            .map_or_else(Isometry3::identity, |rb| pose_to_na(rb.position()))
    }

    /// Twist of the base frame in the world frame: velocity of its origin (m/s) and angular
    /// velocity (rad/s).
    pub fn base_twist(&self) -> (Vector3<f64>, Vector3<f64>) {
        self.bodies.get(self.torso).map_or_else(
            || (Vector3::zeros(), Vector3::zeros()),
            |rb| {
                let origin = rb.position().translation;
                (to_na(rb.velocity_at_point(origin)), to_na(rb.angvel()))
            },
        )
    }

    /// Joint positions (rad; m for each `d`), joint `6 l + k` = joint `k` of limb `l`.
    pub fn joint_positions(&self) -> [f64; NUM_JOINTS] {
        let mut q = [0.0; NUM_JOINTS];
        if let Some(mb) = self.multibody_joints.get_multibody(self.multibody) {
            for (j, kind) in LIMB_JOINTS.iter().cycle().take(NUM_JOINTS).enumerate() {
                q[j] = mb
                    .link(self.link_ids[j])
                    .map_or(0.0, |link| coordinate(link.joint().coords(), *kind));
            }
        }
        q
    }

    /// Joint velocities (rad/s; m/s for each `d`), same order as [`Self::joint_positions`].
    pub fn joint_velocities(&self) -> [f64; NUM_JOINTS] {
        let mut qd = [0.0; NUM_JOINTS];
        if let Some(mb) = self.multibody_joints.get_multibody(self.multibody) {
            let v = mb.generalized_velocity();
            for j in 0..NUM_JOINTS {
                qd[j] = v[self.dof[j]];
            }
        }
        qd
    }

    /// Iterates (mass (kg), rigid body) over the torso and every limb link.
    fn masses(&self) -> impl Iterator<Item = (f64, Vector3<f64>, &RigidBody)> {
        let torso = (self.config.torso_mass(), self.torso_com, self.torso);
        let limbs = self
            .config
            .limbs
            .iter()
            .enumerate()
            .flat_map(move |(l, limb)| {
                limb.links
                    .iter()
                    .enumerate()
                    .map(move |(k, link)| (link.mass, link.com, self.links[l][k]))
            });
        std::iter::once(torso)
            .chain(limbs)
            .filter_map(|(m, c, h)| self.bodies.get(h).map(|rb| (m, c, rb)))
    }

    /// Whole-body mass as rapier sees it (kg): the sum of the link bodies' masses.
    pub fn total_mass(&self) -> f64 {
        self.masses().map(|(_, _, rb)| rb.mass()).sum()
    }

    /// The torso body's centre of mass in the world (m) and its principal inertia (kg·m²), as
    /// rapier's body carries them.
    pub fn torso_mass_properties(&self) -> (Vector3<f64>, Vector3<f64>) {
        self.bodies
            .get(self.torso)
            .map_or((Vector3::zeros(), Vector3::zeros()), |rb| {
                let inertia = rb.mass_properties().local_mprops.principal_inertia();
                (to_na(rb.center_of_mass()), to_na(inertia))
            })
    }

    /// Whole-body centre of mass in the world (m), from the link poses and the configured masses.
    pub fn com(&self) -> Vector3<f64> {
        let mut moment = Vector3::zeros();
        for (m, c, rb) in self.masses() {
            moment += m * (pose_to_na(rb.position()) * Point3::from(c)).coords;
        }
        moment / self.config.total_mass
    }

    /// Whole-body CoM velocity in the world (m/s).
    pub fn com_velocity(&self) -> Vector3<f64> {
        let mut momentum = Vector3::zeros();
        for (m, c, rb) in self.masses() {
            let p = pose_to_na(rb.position()) * Point3::from(c);
            momentum += m * to_na(rb.velocity_at_point(to_glam(&p.coords)));
        }
        momentum / self.config.total_mass
    }

    /// Pose of end effector `limb` (0 = foot_r, 1 = foot_l, 2 = hand_r, 3 = hand_l) in the world:
    /// origin at the ankle/wrist point on the contact face z = 0; the box lies on the +z side, so
    /// the face's outward normal is −z. Panics if `limb >= NUM_LIMBS`.
    pub fn end_effector_pose(&self, limb: usize) -> Isometry3<f64> {
        self.bodies
            .get(self.links[limb][JOINTS_PER_LIMB - 1])
            .map_or_else(Isometry3::identity, |rb| pose_to_na(rb.position()))
    }

    /// Contact wrench of the environment on end effector `limb` during the last step, world frame,
    /// torque about the end-effector point. Panics if `limb >= NUM_LIMBS`.
    pub fn contact_wrench(&self, limb: usize) -> ContactWrench {
        let point = self.end_effector_pose(limb).translation.vector;
        contact_wrench(
            &self.narrow_phase,
            &self.colliders,
            self.ee_colliders[limb],
            &point,
            self.last_dt,
            self.params.num_solver_iterations,
        )
    }

    /// Sum of the normal forces on the two feet during the last step (N).
    pub fn foot_normal_force(&self) -> f64 {
        (0..NUM_LIMBS)
            .filter(|&l| self.config.limbs[l].kind == LimbKind::Foot)
            .map(|l| self.contact_wrench(l).normal_force)
            .sum()
    }

    /// Smallest distance (m) between the contact box of end effector `limb` and the environment
    /// objects other than the ground (boxes, then spheres, in [`crate::Environment`] order), with
    /// the index of the nearest one; 0 when they touch or overlap. `None` when there are no such
    /// objects. Panics if `limb >= NUM_LIMBS`.
    pub fn end_effector_clearance(&self, limb: usize) -> Option<(f64, usize)> {
        let skip = usize::from(self.has_ground);
        clearance(
            &self.colliders,
            self.ee_colliders[limb],
            &self.env_colliders[skip..],
        )
    }

    /// Number of fixed environment colliders (ground, boxes, spheres).
    pub fn num_environment_colliders(&self) -> usize {
        self.env_colliders.len()
    }
}

/// Smallest distance (m) between collider `ee` and the colliders `objects`, with the index of
/// the nearest; 0 when they touch or overlap; `None` without objects.
pub(crate) fn clearance(
    colliders: &ColliderSet,
    ee: ColliderHandle,
    objects: &[ColliderHandle],
) -> Option<(f64, usize)> {
    let ee = colliders.get(ee)?;
    let mut best: Option<(f64, usize)> = None;
    for (i, h) in objects.iter().enumerate() {
        let Some(obj) = colliders.get(*h) else {
            continue;
        };
        let Ok(d) = rapier3d_f64::parry::query::distance(
            ee.position(),
            ee.shape(),
            obj.position(),
            obj.shape(),
        ) else {
            continue;
        };
        if best.is_none_or(|(b, _)| d.distance < b) {
            best = Some((d.distance, i));
        }
    }
    best
}

/// The generalized coordinate of one joint from rapier's 6-slot joint coordinates.
fn coordinate(coords: [f64; 6], kind: JointKind) -> f64 {
    match kind {
        JointKind::Revolute(axis) => coords[3 + axis],
        JointKind::PrismaticDown => coords[2],
    }
}

/// Unit vector along axis 0 (x), 1 (y) or 2 (z).
fn unit(axis: usize) -> Vector {
    [Vector::X, Vector::Y, Vector::Z][axis]
}
