//! Building the plant: the multibody, its joint parameters, the environment colliders.

use nalgebra::Vector3;
use rapier3d_f64::prelude::*;

use super::Plant;
use crate::config::{JOINTS_PER_LIMB, NUM_JOINTS, NUM_LIMBS, PlantConfig};
use crate::convert::{rot_to_glam, to_glam};
use crate::environment::Environment;
use crate::error::PlantError;
use crate::kinematics::{JointKind, LIMB_JOINTS};

/// Half-extent of the ground cuboid in x and y (m), and its half thickness (m).
pub(crate) const GROUND_HALF: [f64; 3] = [50.0, 50.0, 0.5];

impl Plant {
    /// Builds the robot in its nominal posture (see [`PlantConfig::nominal_posture`]) and the
    /// environment's fixed colliders.
    pub fn new(config: &PlantConfig, env: &Environment) -> Result<Self, PlantError> {
        config.validate()?;
        let torso_com = config.torso_com();
        let mut bodies = RigidBodySet::new();
        let mut colliders = ColliderSet::new();
        let mut multibody_joints = MultibodyJointSet::new();

        let env_colliders = add_environment(&mut colliders, env, config.friction)?;

        let ti = config.torso_inertia;
        let torso = bodies.insert(
            RigidBodyBuilder::dynamic()
                .can_sleep(false)
                .additional_mass_properties(MassProperties::new(
                    to_glam(&torso_com),
                    config.torso_mass(),
                    Vector::new(ti.x, ti.y, ti.z),
                ))
                .build(),
        );

        let mut links = [[torso; JOINTS_PER_LIMB]; NUM_LIMBS];
        let mut ee_colliders = [ColliderHandle::invalid(); NUM_LIMBS];
        for (l, limb) in config.limbs.iter().enumerate() {
            let mut parent = torso;
            for (k, (kind, link)) in LIMB_JOINTS.iter().zip(&limb.links).enumerate() {
                let child = bodies.insert(
                    RigidBodyBuilder::dynamic()
                        .can_sleep(false)
                        .additional_mass_properties(MassProperties::new(
                            to_glam(&link.com),
                            link.mass,
                            to_glam(&link.inertia),
                        ))
                        .build(),
                );
                let anchor = if k == 0 {
                    to_glam(&limb.joint_offset)
                } else {
                    Vector::ZERO
                };
                let joint = match kind {
                    JointKind::Revolute(axis) => {
                        let free = [
                            JointAxesMask::ANG_X,
                            JointAxesMask::ANG_Y,
                            JointAxesMask::ANG_Z,
                        ][*axis];
                        GenericJointBuilder::new(JointAxesMask::all() - free)
                            .local_frame1(Pose::from_translation(anchor))
                            .build()
                    }
                    JointKind::PrismaticDown => {
                        // Frames turned by π about x on both sides: the free local z is the
                        // parent's −z and the child keeps the parent's orientation.
                        let flip = rot_to_glam(&nalgebra::UnitQuaternion::from_axis_angle(
                            &Vector3::x_axis(),
                            std::f64::consts::PI,
                        ));
                        GenericJointBuilder::new(JointAxesMask::all() - JointAxesMask::LIN_Z)
                            .local_frame1(Pose::from_parts(anchor, flip))
                            .local_frame2(Pose::from_rotation(flip))
                            .build()
                    }
                };
                multibody_joints
                    .insert(parent, child, joint, true)
                    .ok_or_else(|| PlantError::JointRejected {
                        link: format!("{}[{k}]", limb.name),
                    })?;
                links[l][k] = child;
                parent = child;
            }
            let (min, max, h) = (limb.sole_min, limb.sole_max, limb.sole_thickness);
            let half = 0.5 * (max - min);
            let centre = 0.5 * (max + min);
            let collider = ColliderBuilder::cuboid(half.x, half.y, 0.5 * h)
                .translation(Vector::new(centre.x, centre.y, 0.5 * h))
                .density(0.0)
                .friction(config.friction)
                .build();
            ee_colliders[l] =
                colliders.insert_with_parent(collider, links[l][JOINTS_PER_LIMB - 1], &mut bodies);
        }

        let root =
            *multibody_joints
                .rigid_body_link(torso)
                .ok_or_else(|| PlantError::JointRejected {
                    link: "torso".into(),
                })?;
        let mb = multibody_joints
            .get_multibody_mut(root.multibody)
            .ok_or_else(|| PlantError::JointRejected {
                link: "torso".into(),
            })?;
        mb.set_self_contacts_enabled(false);
        let mut dof = [0; NUM_JOINTS];
        let mut link_ids = [0; NUM_JOINTS];
        for l in 0..NUM_LIMBS {
            for k in 0..JOINTS_PER_LIMB {
                let rejected = || PlantError::JointRejected {
                    link: format!("{}[{k}]", config.limbs[l].name),
                };
                let id = multibody_joints
                    .rigid_body_link(links[l][k])
                    .ok_or_else(rejected)?
                    .id;
                let mb = multibody_joints
                    .get_multibody(root.multibody)
                    .ok_or_else(rejected)?;
                dof[JOINTS_PER_LIMB * l + k] = mb.link(id).ok_or_else(rejected)?.assembly_id();
                link_ids[JOINTS_PER_LIMB * l + k] = id;
            }
        }

        let mut params = IntegrationParameters {
            num_solver_iterations: config.solver_iterations,
            ..Default::default()
        };
        params.dt = 1e-3;
        // Friction in both passes of each substep. With rapier's default (friction only in the
        // unbiased pass) the position-correction pass moves loaded contacts unresisted and a
        // sole or palm held well inside its friction cone creeps: step_over's hand on the table
        // crept 4.4 mm (14.2 mm with placed VRPs) at |f_t|/f_n ≈ 0.2, μ = 0.4; with friction
        // in the bias pass 1.6 mm (0.8 mm), the feet 3.3 → 0.2 mm.
        params.friction_in_bias_pass = true;
        let mut plant = Self {
            config: config.clone(),
            torso_com,
            gravity: Vector::new(0.0, 0.0, -config.gravity),
            params,
            pipeline: PhysicsPipeline::new(),
            islands: IslandManager::new(),
            broad_phase: BroadPhaseBvh::new(),
            narrow_phase: NarrowPhase::new(),
            bodies,
            colliders,
            impulse_joints: ImpulseJointSet::new(),
            multibody_joints,
            soft_bodies: SoftBodySet::new(),
            ccd: CCDSolver::new(),
            torso,
            links,
            dof,
            link_ids,
            base_force: Vector3::zeros(),
            ee_colliders,
            env_colliders,
            has_ground: env.ground_height.is_some(),
            loose: Vec::new(),
            multibody: root.multibody,
            last_dt: 1e-3,
            time: 0.0,
        };
        plant.set_joint_parameters();
        for h in std::iter::once(torso).chain(plant.links.iter().flatten().copied()) {
            if let Some(rb) = plant.bodies.get_mut(h) {
                rb.recompute_mass_properties_from_colliders(&plant.colliders);
            }
        }
        let nominal = config.nominal_posture();
        plant.set_configuration(&nominal.base, &nominal.q)?;
        Ok(plant)
    }

    /// Armature and damping: the configured values on every limb DoF, none on the floating base
    /// (rapier would otherwise give each angular DoF, the base's included, 0.1 damping).
    fn set_joint_parameters(&mut self) {
        let Some(mb) = self.multibody_joints.get_multibody_mut(self.multibody) else {
            return;
        };
        let n = mb.ndofs();
        let base_dofs = n - NUM_JOINTS;
        let c = &self.config;
        let mut armature = vec![0.0; n];
        let mut damping = vec![0.0; n];
        for (j, kind) in LIMB_JOINTS.iter().cycle().take(NUM_JOINTS).enumerate() {
            let i = self.dof[j];
            debug_assert!(i >= base_dofs);
            (armature[i], damping[i]) = match kind {
                JointKind::Revolute(_) => (c.armature_revolute, c.damping_revolute),
                JointKind::PrismaticDown => (c.armature_prismatic, c.damping_prismatic),
            };
        }
        mb.armature_mut().copy_from_slice(&armature);
        mb.damping_mut().copy_from_slice(&damping);
    }
}

/// Inserts the ground, boxes and spheres as fixed colliders with friction `mu`.
pub(crate) fn add_environment(
    colliders: &mut ColliderSet,
    env: &Environment,
    mu: f64,
) -> Result<Vec<ColliderHandle>, PlantError> {
    env.validate()?;
    let mut handles = Vec::new();
    if let Some(h) = env.ground_height {
        let [hx, hy, hz] = GROUND_HALF;
        handles.push(
            colliders.insert(
                ColliderBuilder::cuboid(hx, hy, hz)
                    .translation(Vector::new(0.0, 0.0, h - hz))
                    .friction(mu)
                    .build(),
            ),
        );
    }
    for b in &env.boxes {
        let half = 0.5 * b.size;
        handles.push(
            colliders.insert(
                ColliderBuilder::cuboid(half.x, half.y, half.z)
                    .position(Pose::from_parts(
                        to_glam(&b.center),
                        rot_to_glam(&b.rotation),
                    ))
                    .friction(mu)
                    .build(),
            ),
        );
    }
    for s in &env.spheres {
        handles.push(
            colliders.insert(
                ColliderBuilder::ball(s.radius)
                    .translation(to_glam(&s.center))
                    .friction(mu)
                    .build(),
            ),
        );
    }
    Ok(handles)
}
