//! A rapier multibody built from any rigid-body tree of a URDF (`mcdcm_urdf::Tree`): the base
//! as the floating root, one link per tree body with the tree's mass properties, a revolute or
//! prismatic multibody joint per tree joint (its frames turned so that rapier's free x axis is
//! the URDF axis, its limits the URDF's), no armature and no damping (a URDF has neither).
//!
//! [`TreePlant::new`] is the bare multibody the model checks read: rapier's own mass, CoM,
//! joint-space gravity torques and mass matrix at a configuration, compared with Pinocchio's on
//! G1, Talos and TORO (`tests/fmu/test_urdf_robots.py`). [`TreePlant::with_world`] is the
//! simulated robot: the same multibody with a contact box per end effector (the description's
//! sole or palm rectangle, lying on the +z side of its contact frame, so the rectangle is the
//! face the surface touches), joint armature and damping ([`TreeWorldSettings`]), among the
//! scenario's fixed colliders ([`Environment`]), driven by joint torques at 1 kHz. The URDF's own
//! collision shapes are not colliders: only the soles and palms touch the world.

use mcdcm_urdf::{Motion, Tree};
use nalgebra::{DMatrix, DVector, Isometry3, UnitQuaternion, Vector3};
use rapier3d_f64::prelude::*;

use crate::convert::{pose_to_glam, pose_to_na, rot_to_glam, to_glam, to_na};
use crate::environment::Environment;
use crate::error::PlantError;
use crate::plant::add_environment;
use crate::wrench::{ContactWrench, contact_wrench};

/// A contact box on a tree body: the rectangle [min, max] in the x, y of the contact frame at
/// `placement` in body `body`, `thickness` deep on its +z side (m).
#[derive(Debug, Clone, PartialEq)]
pub struct TreeContactBox {
    /// Tree body the box is fixed to.
    pub body: usize,
    /// The contact frame in the body frame (its z axis the surface normal in contact).
    pub placement: Isometry3<f64>,
    /// Lower corner of the rectangle in the contact frame (m).
    pub min: [f64; 2],
    /// Upper corner (m).
    pub max: [f64; 2],
    /// Depth of the box along the contact frame's +z (m).
    pub thickness: f64,
}

impl TreeContactBox {
    /// The box of end effector `ee`: its sole or palm rectangle, `thickness` deep (m).
    pub fn of(ee: &mcdcm_urdf::EndEffector, thickness: f64) -> Self {
        Self {
            body: ee.body,
            placement: ee.placement,
            min: ee.cop_min,
            max: ee.cop_max,
            thickness,
        }
    }
}

/// Joint and contact parameters of a simulated tree.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TreeWorldSettings {
    /// Armature (reflected rotor inertia) of every revolute joint (kg·m²) and prismatic one (kg).
    pub armature: f64,
    /// Viscous damping of every joint (N·m·s/rad or N·s/m), integrated implicitly by rapier.
    pub damping: f64,
    /// Coulomb friction μ of the contact boxes and the environment.
    pub friction: f64,
    /// rapier substeps per step.
    pub solver_iterations: usize,
}

impl Default for TreeWorldSettings {
    /// 0.02 kg·m² armature and 0.3 N·m·s/rad damping on every joint (the order of a geared
    /// humanoid motor's reflected inertia, and enough that a wrist link of 0.1 kg stays stable
    /// under the controller's joint gains at 1 kHz), μ = 0.4, one substep (as TORO's plant).
    fn default() -> Self {
        Self {
            armature: 0.02,
            damping: 0.3,
            friction: 0.4,
            solver_iterations: 1,
        }
    }
}

/// The rapier multibody of a [`Tree`], with its world when built by [`TreePlant::with_world`].
pub struct TreePlant {
    pipeline: PhysicsPipeline,
    soft_bodies: SoftBodySet,
    bodies: RigidBodySet,
    colliders: ColliderSet,
    multibody_joints: MultibodyJointSet,
    impulse_joints: ImpulseJointSet,
    islands: IslandManager,
    broad_phase: BroadPhaseBvh,
    narrow_phase: NarrowPhase,
    ccd: CCDSolver,
    params: IntegrationParameters,
    multibody: MultibodyIndex,
    /// Rigid body of each tree body.
    links: Vec<RigidBodyHandle>,
    /// The multibody link id of each tree joint's body.
    link_ids: Vec<usize>,
    /// rapier's generalized-coordinate index of each tree joint.
    dof: Vec<usize>,
    /// Revolute (true) or prismatic, per tree joint.
    revolute: Vec<bool>,
    /// Parent body and the joint axis in the child body's frame, per tree joint.
    joint_axes: Vec<(usize, Vector3<f64>)>,
    /// The collider and contact frame (body, placement) of each contact box.
    contacts: Vec<(ColliderHandle, usize, Isometry3<f64>)>,
    /// The environment's colliders, the ground first when there is one.
    env_colliders: Vec<ColliderHandle>,
    has_ground: bool,
    /// External force on the base's CoM (N, world), e.g. a push.
    base_force: Vector3<f64>,
    gravity: f64,
    last_dt: f64,
    time: f64,
}

impl Clone for TreePlant {
    /// A copy that steps on exactly as the original (every set, the phases with their contact
    /// manifolds, the CCD state; the pipeline, scratch only, made afresh), as TORO's plant.
    fn clone(&self) -> Self {
        Self {
            pipeline: PhysicsPipeline::new(),
            soft_bodies: self.soft_bodies.clone(),
            bodies: self.bodies.clone(),
            colliders: self.colliders.clone(),
            multibody_joints: self.multibody_joints.clone(),
            impulse_joints: self.impulse_joints.clone(),
            islands: self.islands.clone(),
            broad_phase: self.broad_phase.clone(),
            narrow_phase: self.narrow_phase.clone(),
            ccd: self.ccd.clone(),
            params: self.params,
            multibody: self.multibody,
            links: self.links.clone(),
            link_ids: self.link_ids.clone(),
            dof: self.dof.clone(),
            revolute: self.revolute.clone(),
            joint_axes: self.joint_axes.clone(),
            contacts: self.contacts.clone(),
            env_colliders: self.env_colliders.clone(),
            has_ground: self.has_ground,
            base_force: self.base_force,
            gravity: self.gravity,
            last_dt: self.last_dt,
            time: self.time,
        }
    }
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

/// The floating base's generalized coordinates, first in rapier's multibody.
const BASE_DOFS: usize = 6;

/// The rotation taking x to `axis` (a half turn about z for −x).
fn x_to(axis: &Vector3<f64>) -> UnitQuaternion<f64> {
    UnitQuaternion::rotation_between(&Vector3::x(), axis).unwrap_or_else(|| {
        UnitQuaternion::from_axis_angle(&Vector3::z_axis(), std::f64::consts::PI)
    })
}

impl TreePlant {
    /// Builds the multibody of `tree` under gravity `gravity` (m/s², along −z), every joint at 0
    /// and the base at the origin: no colliders, no armature, no damping (the model checks).
    pub fn new(tree: &Tree, gravity: f64) -> Result<TreePlant, PlantError> {
        let settings = TreeWorldSettings {
            armature: 0.0,
            damping: 0.0,
            ..TreeWorldSettings::default()
        };
        Self::with_world(tree, gravity, &[], &Environment::empty(), settings)
    }

    /// The simulated robot: the multibody of `tree` with the contact boxes `contacts` among the
    /// fixed colliders of `env`, joints with `settings`' armature and damping, every joint at 0
    /// and the base at the origin. Contact box `i` is end effector `i` of
    /// [`Self::contact_wrench`] and [`Self::contact_pose`].
    pub fn with_world(
        tree: &Tree,
        gravity: f64,
        contacts: &[TreeContactBox],
        env: &Environment,
        settings: TreeWorldSettings,
    ) -> Result<TreePlant, PlantError> {
        for (name, value) in [
            ("armature", settings.armature),
            ("damping", settings.damping),
            ("friction", settings.friction),
        ] {
            if !(value.is_finite() && value >= 0.0) {
                return Err(PlantError::InvalidConfig {
                    field: name.into(),
                    value,
                    reason: "must be finite and ≥ 0",
                });
            }
        }
        if settings.solver_iterations == 0 {
            return Err(PlantError::InvalidConfig {
                field: "solver_iterations".into(),
                value: 0.0,
                reason: "must be at least 1",
            });
        }
        let mut bodies = RigidBodySet::new();
        let mut colliders = ColliderSet::new();
        let env_colliders = add_environment(&mut colliders, env, settings.friction)?;
        let has_ground = env.ground_height.is_some();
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
        let mut joint_axes = Vec::with_capacity(tree.joint_count());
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
            joint_axes.push((parent, joint.axis.into_inner()));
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
            // The floating base's six DoFs first; rapier would give its angular ones damping.
            let mut armature = vec![0.0; n];
            let mut damping = vec![0.0; n];
            for i in BASE_DOFS..n {
                armature[i] = settings.armature;
                damping[i] = settings.damping;
            }
            mb.armature_mut().copy_from_slice(&armature);
            mb.damping_mut().copy_from_slice(&damping);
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
        let mut contact_handles = Vec::with_capacity(contacts.len());
        for (i, c) in contacts.iter().enumerate() {
            let size_ok = c.thickness.is_finite()
                && c.thickness > 0.0
                && (0..2)
                    .all(|a| c.min[a].is_finite() && c.max[a].is_finite() && c.max[a] > c.min[a]);
            if c.body >= links.len() || !size_ok {
                return Err(PlantError::InvalidConfig {
                    field: format!("contacts[{i}]"),
                    value: c.body as f64,
                    reason: "needs a tree body and a rectangle with max > min and a positive thickness",
                });
            }
            let centre = Vector3::new(
                0.5 * (c.min[0] + c.max[0]),
                0.5 * (c.min[1] + c.max[1]),
                0.5 * c.thickness,
            );
            let local = c.placement * nalgebra::Translation3::from(centre);
            let collider = ColliderBuilder::cuboid(
                0.5 * (c.max[0] - c.min[0]),
                0.5 * (c.max[1] - c.min[1]),
                0.5 * c.thickness,
            )
            .position(pose_to_glam(&local))
            .density(0.0)
            .friction(settings.friction)
            .build();
            let handle = colliders.insert_with_parent(collider, links[c.body], &mut bodies);
            contact_handles.push((handle, c.body, c.placement));
        }
        for h in &links {
            if let Some(rb) = bodies.get_mut(*h) {
                rb.recompute_mass_properties_from_colliders(&colliders);
            }
        }
        let mut params = IntegrationParameters {
            num_solver_iterations: settings.solver_iterations,
            ..Default::default()
        };
        params.dt = 1e-3;
        // As in TORO's plant: friction in the position-correction pass too, or loaded soles creep.
        params.friction_in_bias_pass = true;
        let mut plant = TreePlant {
            pipeline: PhysicsPipeline::new(),
            soft_bodies: SoftBodySet::new(),
            bodies,
            colliders,
            multibody_joints,
            impulse_joints: ImpulseJointSet::new(),
            islands: IslandManager::new(),
            broad_phase: BroadPhaseBvh::new(),
            narrow_phase: NarrowPhase::new(),
            ccd: CCDSolver::new(),
            params,
            multibody: root.multibody,
            links,
            link_ids,
            dof,
            revolute,
            joint_axes,
            contacts: contact_handles,
            env_colliders,
            has_ground,
            base_force: Vector3::zeros(),
            gravity,
            last_dt: 1e-3,
            time: 0.0,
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
        for h in &self.links {
            if let Some(rb) = self.bodies.get_mut(*h) {
                rb.set_linvel(Vector::ZERO, true);
                rb.set_angvel(Vector::ZERO, true);
            }
        }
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

    /// Writes the joint positions (tree order) into `q`, allocating nothing.
    pub fn joint_positions_into(&self, q: &mut [f64]) {
        let Some(mb) = self.multibody_joints.get_multibody(self.multibody) else {
            return;
        };
        for (j, out) in q.iter_mut().enumerate().take(self.dof.len()) {
            let slot = if self.revolute[j] { 3 } else { 0 };
            *out = mb
                .link(self.link_ids[j])
                .map_or(f64::NAN, |link| link.joint().coords()[slot]);
        }
    }

    /// Writes the joint velocities (rad/s or m/s, tree order) into `q_dot`, allocating nothing.
    pub fn joint_velocities_into(&self, q_dot: &mut [f64]) {
        let Some(mb) = self.multibody_joints.get_multibody(self.multibody) else {
            return;
        };
        let v = mb.generalized_velocity();
        for (j, out) in q_dot.iter_mut().enumerate().take(self.dof.len()) {
            *out = v[self.dof[j]];
        }
    }

    /// Pose of the base body in the world.
    pub fn base_pose(&self) -> Isometry3<f64> {
        self.bodies
            .get(self.links[0])
            .map_or_else(Isometry3::identity, |rb| pose_to_na(rb.position()))
    }

    /// Twist of the base in the world: velocity of its frame's origin (m/s) and its angular
    /// velocity (rad/s), world axes.
    pub fn base_twist(&self) -> (Vector3<f64>, Vector3<f64>) {
        self.bodies.get(self.links[0]).map_or_else(
            || (Vector3::zeros(), Vector3::zeros()),
            |rb| {
                let origin = rb.position().translation;
                (to_na(rb.velocity_at_point(origin)), to_na(rb.angvel()))
            },
        )
    }

    /// Number of contact boxes.
    pub fn contact_count(&self) -> usize {
        self.contacts.len()
    }

    /// World pose of contact box `i`'s contact frame. Panics if `i >= contact_count()`.
    pub fn contact_pose(&self, i: usize) -> Isometry3<f64> {
        let (_, body, placement) = &self.contacts[i];
        self.bodies
            .get(self.links[*body])
            .map_or_else(Isometry3::identity, |rb| {
                pose_to_na(rb.position()) * placement
            })
    }

    /// The wrench the environment exerted on contact box `i` during the last step (world axes,
    /// torque about its contact frame's origin). Panics if `i >= contact_count()`.
    pub fn contact_wrench(&self, i: usize) -> ContactWrench {
        let point = self.contact_pose(i).translation.vector;
        contact_wrench(
            &self.narrow_phase,
            &self.colliders,
            self.contacts[i].0,
            &point,
            self.last_dt,
            self.params.num_solver_iterations,
        )
    }

    /// Smallest distance (m) between contact box `i` and the environment's objects other than
    /// the ground, with the index of the nearest (boxes, then spheres); 0 when they touch;
    /// `None` without such objects. Panics if `i >= contact_count()`.
    pub fn contact_clearance(&self, i: usize) -> Option<(f64, usize)> {
        let skip = usize::from(self.has_ground);
        crate::plant::clearance(
            &self.colliders,
            self.contacts[i].0,
            &self.env_colliders[skip..],
        )
    }

    /// Sets a constant external force on the base body's CoM (N, world), applied every step
    /// until changed; zero removes it.
    pub fn set_base_external_force(&mut self, force: Vector3<f64>) {
        self.base_force = force;
    }

    /// Simulated time since construction (s).
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Advances the world by `dt` (s) under joint torques `tau` (tree order; N·m for a
    /// revolute joint, N for a prismatic one; positive increases the coordinate), held over
    /// the step. Each torque is an equal and opposite body torque (revolute) or force pair on
    /// one line of action (prismatic) on the joint's child and parent, which the multibody maps
    /// through Jᵀ onto that joint's coordinate alone. Rejects a non-positive `dt`, a torque
    /// count other than the joint count, and non-finite torques, and then changes nothing.
    pub fn step(&mut self, tau: &[f64], dt: f64) -> Result<(), PlantError> {
        if !(dt.is_finite() && dt > 0.0) {
            return Err(PlantError::InvalidTimeStep { dt });
        }
        if tau.len() != self.dof.len() {
            return Err(PlantError::InvalidConfig {
                field: "tau.len()".into(),
                value: tau.len() as f64,
                reason: "one torque per joint",
            });
        }
        if let Some((joint, value)) = tau.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return Err(PlantError::NonFiniteInput {
                joint,
                value: *value,
            });
        }
        for h in &self.links {
            if let Some(rb) = self.bodies.get_mut(*h) {
                rb.reset_forces(false);
                rb.reset_torques(false);
            }
        }
        if let Some(rb) = self.bodies.get_mut(self.links[0]) {
            rb.add_force(to_glam(&self.base_force), true);
        }
        for (j, &t) in tau.iter().enumerate() {
            let (parent, axis) = self.joint_axes[j];
            let (child, parent) = (self.links[j + 1], self.links[parent]);
            let Some(rb) = self.bodies.get(child) else {
                continue;
            };
            let world_axis = rb.position().rotation * to_glam(&axis);
            if self.revolute[j] {
                let torque = world_axis * t;
                if let Some(rb) = self.bodies.get_mut(child) {
                    rb.add_torque(torque, true);
                }
                if let Some(rb) = self.bodies.get_mut(parent) {
                    rb.add_torque(-torque, true);
                }
            } else {
                let force = world_axis * t;
                let point = rb.center_of_mass();
                if let Some(rb) = self.bodies.get_mut(child) {
                    rb.add_force_at_point(force, point, true);
                }
                if let Some(rb) = self.bodies.get_mut(parent) {
                    rb.add_force_at_point(-force, point, true);
                }
            }
        }
        self.params.dt = dt;
        self.pipeline.step(
            Vector::new(0.0, 0.0, -self.gravity),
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
