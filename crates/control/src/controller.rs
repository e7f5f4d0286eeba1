//! The balance controller: one tick = DCM force (13) + torso PD → wrench QP → τ = −Σ J_kᵀ F_k.

use nalgebra::{UnitQuaternion, Vector3, Vector6};

use mcdcm_dcm::{DcmController, DcmState};
use mcdcm_plant::{JOINTS_PER_LIMB, LimbKind, NUM_JOINTS, NUM_LIMBS, PlantConfig};
use mcdcm_wrench::{ContactLimits, MAX_CONTACTS, WrenchContact, WrenchSolution};

use crate::centroidal_law::{CentroidalInput, CentroidalLaw};
use crate::com_offset::ComOffsetEstimate;
use crate::error::ControlError;
use crate::gains::{BalanceGains, LimbGains};
use crate::jacobian::LimbKinematics;
use crate::state::RobotState;

/// The CoM reference of one tick: x_d (m), ẋ_d (m/s), ẍ_d (m/s²).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ComReference {
    /// Reference CoM x_d (m).
    pub position: Vector3<f64>,
    /// Reference CoM velocity ẋ_d (m/s).
    pub velocity: Vector3<f64>,
    /// Reference CoM acceleration ẍ_d (m/s²).
    pub acceleration: Vector3<f64>,
}

impl ComReference {
    /// A constant reference at `position` (m), at rest.
    pub fn constant(position: Vector3<f64>) -> Self {
        Self {
            position,
            velocity: Vector3::zeros(),
            acceleration: Vector3::zeros(),
        }
    }

    /// The CoM part of a planned DCM state (`dcm::Trajectory::eval`).
    pub fn from_dcm_state(s: &DcmState) -> Self {
        Self {
            position: s.com,
            velocity: s.com_vel,
            acceleration: s.com_acc,
        }
    }
}

/// The pose reference of an end effector tracked by the Cartesian impedance (world frame).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PoseReference {
    /// Reference end-effector point p_d (m).
    pub position: Vector3<f64>,
    /// Its velocity ṗ_d (m/s).
    pub velocity: Vector3<f64>,
    /// Its acceleration p̈_d (m/s²).
    pub acceleration: Vector3<f64>,
    /// Reference end-effector orientation R_d (its z axis the normal of the surface it heads
    /// for).
    pub orientation: UnitQuaternion<f64>,
}

/// What one limb does in a tick.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LimbTask {
    /// Free: holds the joint posture reference with the free-limb joint PD.
    Posture,
    /// Supporting: its contact enters the wrench QP with `limits` (made conservative, see
    /// [`BalanceController::set_stance`]), the bounds on f_z and |τ_z| multiplied by `scale`
    /// ∈ [0, 1] — the force ramp that lets a contact take up or give away its load gradually.
    /// With `scale` = 0 the contact carries nothing and the limb only holds its place.
    Contact {
        /// The planner's limits of the contact.
        limits: ContactLimits,
        /// Ramp factor on the normal-force and torsion bounds (−).
        scale: f64,
    },
    /// Moving: Cartesian impedance towards a pose reference.
    Track(PoseReference),
}

/// What does not change while the controller runs (crocoddyl's "model"): robot parameters,
/// gains, the DCM law and the posture reference of free limbs.
#[derive(Debug, Clone)]
pub struct BalanceModel {
    /// Mass, kinematics and link masses of the robot (the plant's model of TORO).
    pub config: PlantConfig,
    /// Gains.
    pub gains: BalanceGains,
    /// The DCM controller (13), (14) with m, b and K_ξ from `gains`.
    pub dcm: DcmController,
    /// Joint positions free limbs hold (rad, m); the nominal posture by default.
    pub q_ref: [f64; NUM_JOINTS],
    /// Desired torso orientation (world); upright by default.
    pub torso_ref: UnitQuaternion<f64>,
    /// Lower joint limits kept by free and tracking limbs (rad, m); −∞ by default.
    pub q_min: [f64; NUM_JOINTS],
    /// Upper joint limits (rad, m); +∞ by default.
    pub q_max: [f64; NUM_JOINTS],
}

/// Preallocated scratch and the last tick's results (crocoddyl's "data").
#[derive(Debug, Clone)]
pub struct BalanceData {
    /// The centroidal law: observer, CoM-offset estimate, QP and its warm start.
    law: CentroidalLaw,
    /// The task of each limb; supporting limbs' limits are stored conservative.
    tasks: [LimbTask; NUM_LIMBS],
    /// Contact geometry of the last tick, stance limbs in limb order.
    contacts: [WrenchContact; MAX_CONTACTS],
    /// Limb index of each entry of `contacts`.
    contact_limb: [usize; MAX_CONTACTS],
    count: usize,
    /// World wrench (force, torque about the end-effector point) the ground is to exert on each
    /// limb in the last tick (N, N·m); zero for free limbs.
    limb_wrench: [Vector6<f64>; NUM_LIMBS],
    /// Frames, Jacobian and gravity force of each limb at the last tick's state.
    kinematics: [LimbKinematics; NUM_LIMBS],
    tau: [f64; NUM_JOINTS],
    /// The joint positions held after [`BalanceController::enter_fallback`] (rad, m).
    fallback: Option<[f64; NUM_JOINTS]>,
}

/// The passivity-based whole-body balance controller of Henze, Roa and Ott (2016) with the DCM
/// controller of Mesesan et al. Sec. IV. See the crate docs for the law.
#[derive(Debug, Clone)]
pub struct BalanceController {
    model: BalanceModel,
    data: BalanceData,
}

impl BalanceController {
    /// A controller for the robot `config` with `gains`, all four limbs free until
    /// [`Self::set_stance`], free limbs holding the nominal posture.
    pub fn new(config: &PlantConfig, gains: BalanceGains) -> Result<Self, ControlError> {
        gains.validate()?;
        // The gains are validated above, so the DCM controller can only reject the mass.
        let dcm = DcmController::try_new(config.total_mass, gains.b, gains.k_xi).map_err(|_| {
            ControlError::InvalidGain {
                name: "total_mass",
                value: config.total_mass,
            }
        })?;
        let unused = unused_contact();
        Ok(Self {
            model: BalanceModel {
                config: config.clone(),
                gains,
                dcm,
                q_ref: config.nominal_posture().q,
                torso_ref: UnitQuaternion::identity(),
                q_min: [f64::NEG_INFINITY; NUM_JOINTS],
                q_max: [f64::INFINITY; NUM_JOINTS],
            },
            data: BalanceData {
                law: CentroidalLaw::new(&gains),
                tasks: [LimbTask::Posture; NUM_LIMBS],
                contacts: [unused; MAX_CONTACTS],
                contact_limb: [0; MAX_CONTACTS],
                count: 0,
                limb_wrench: [Vector6::zeros(); NUM_LIMBS],
                kinematics: std::array::from_fn(|l| {
                    let mut q = [0.0; JOINTS_PER_LIMB];
                    q.copy_from_slice(
                        &config.nominal_posture().q[JOINTS_PER_LIMB * l..JOINTS_PER_LIMB * (l + 1)],
                    );
                    LimbKinematics::new(
                        &config.limbs[l],
                        q,
                        &nalgebra::Isometry3::identity(),
                        config.gravity,
                    )
                }),
                tau: [0.0; NUM_JOINTS],
                fallback: None,
            },
        })
    }

    /// Switches to the safe fallback for a robot that has fallen: from the next tick on every
    /// joint is a spring-damper about `q_hold` (rad; m for `d`),
    /// τ_j = K_p,j (q_hold,j − q_j) − K_d,j q̇_j, with the free-limb gains of its limb
    /// ([`BalanceGains::foot`], [`BalanceGains::hand`]) — no DCM force, no wrench QP, no gravity
    /// compensation, no contact task. A joint spring-damper only exchanges energy between the
    /// links and dissipates it, so the fallen robot comes to rest instead of being driven by a
    /// balance law whose CoM error and contacts no longer mean anything (which made the torques,
    /// then the rapier state, grow without bound). The tasks set afterwards are kept but not
    /// used. Rejects a non-finite `q_hold` and then changes nothing.
    pub fn enter_fallback(&mut self, q_hold: &[f64; NUM_JOINTS]) -> Result<(), ControlError> {
        if q_hold.iter().any(|v| !v.is_finite()) {
            return Err(ControlError::NonFiniteReference {
                what: "fallback posture",
            });
        }
        self.data.fallback = Some(*q_hold);
        Ok(())
    }

    /// What the controller carries from one tick to the next (the observer, the QP's warm start,
    /// the fallback, the last tick's results): a copy restored with [`Self::restore_data`] makes
    /// the next tick bit-identical to the one after the copy was taken. Fixed-size, so copying
    /// it allocates nothing.
    pub fn data(&self) -> &BalanceData {
        &self.data
    }

    /// Puts back a copy of [`Self::data`] of this controller (or of a clone of it). Allocates
    /// nothing.
    pub fn restore_data(&mut self, data: &BalanceData) {
        self.data.clone_from(data);
    }

    /// Whether the controller runs the fallback of [`Self::enter_fallback`].
    pub fn in_fallback(&self) -> bool {
        self.data.fallback.is_some()
    }

    /// The parameters.
    pub fn model(&self) -> &BalanceModel {
        &self.model
    }

    /// Sets the supporting limbs (index 0 = foot_r … 3 = hand_l) and their contact limits (the
    /// planner's, e.g. from `planner::stance_wrench_contacts`; made conservative for the plant
    /// by [`BalanceGains::friction_scale`], [`BalanceGains::tau_z_scale`] and
    /// [`BalanceGains::cop_margin`]). The contact frames are taken each tick from the measured
    /// end-effector poses (their z axis is the surface normal).
    pub fn set_stance(&mut self, contacts: &[(usize, ContactLimits)]) -> Result<(), ControlError> {
        if contacts.is_empty() {
            return Err(ControlError::EmptyStance);
        }
        let mut tasks = [LimbTask::Posture; NUM_LIMBS];
        let mut seen = [false; NUM_LIMBS];
        for &(limb, limits) in contacts {
            if limb >= NUM_LIMBS {
                return Err(ControlError::NoSuchLimb {
                    limb,
                    limbs: NUM_LIMBS,
                });
            }
            if seen[limb] {
                return Err(ControlError::DuplicateLimb { limb });
            }
            seen[limb] = true;
            tasks[limb] = LimbTask::Contact { limits, scale: 1.0 };
        }
        for (l, task) in tasks.iter().enumerate() {
            self.set_limb_task(l, *task)?;
        }
        Ok(())
    }

    /// Sets what `limb` does from the next tick on: hold a posture, support (with a force-ramp
    /// factor), or track a pose. A contact's limits are made conservative here (see
    /// [`Self::set_stance`]); `scale` is clamped to [0, 1]. Rejects a limb index out of range and
    /// non-finite references or scales, and then changes nothing. Allocates nothing.
    pub fn set_limb_task(&mut self, limb: usize, task: LimbTask) -> Result<(), ControlError> {
        if limb >= NUM_LIMBS {
            return Err(ControlError::NoSuchLimb {
                limb,
                limbs: NUM_LIMBS,
            });
        }
        let hand = self.model.config.limbs[limb].kind == LimbKind::Hand;
        let task = checked_task(task, &self.model.gains, hand)?;
        self.data.tasks[limb] = task;
        Ok(())
    }

    /// The task of `limb` (contact limits as made conservative). Panics if `limb >= NUM_LIMBS`.
    pub fn limb_task(&self, limb: usize) -> &LimbTask {
        &self.data.tasks[limb]
    }

    /// Sets the joint ranges (rad; m for `d`) that free and tracking limbs are kept inside by
    /// [`BalanceGains::joint_limit_stiffness`]; joint `6 l + k` as everywhere. Unlimited (±∞) by
    /// default. Rejects NaN and lower > upper.
    pub fn set_joint_limits(
        &mut self,
        lower: &[f64; NUM_JOINTS],
        upper: &[f64; NUM_JOINTS],
    ) -> Result<(), ControlError> {
        for j in 0..NUM_JOINTS {
            if lower[j].is_nan() || upper[j].is_nan() || lower[j] > upper[j] {
                return Err(ControlError::InvalidJointLimits {
                    joint: j,
                    lower: lower[j],
                    upper: upper[j],
                });
            }
        }
        self.model.q_min = *lower;
        self.model.q_max = *upper;
        Ok(())
    }

    /// Sets the joint positions free limbs hold (rad, m).
    pub fn set_posture_reference(&mut self, q_ref: &[f64; NUM_JOINTS]) {
        self.model.q_ref = *q_ref;
    }

    /// Frames, Jacobian and gravity force of `limb` computed in the last tick (world frame).
    /// Panics if `limb >= NUM_LIMBS`.
    pub fn limb_kinematics(&self, limb: usize) -> &LimbKinematics {
        &self.data.kinematics[limb]
    }

    /// Sets the desired torso (base) orientation in the world.
    pub fn set_torso_reference(&mut self, orientation: UnitQuaternion<f64>) {
        self.model.torso_ref = orientation;
    }

    /// The observer's estimate d̂ of the force on the CoM besides the commanded contact forces
    /// and gravity after the last tick (N, world; [`BalanceGains::observer_rate`]).
    pub fn disturbance_estimate(&self) -> Vector3<f64> {
        self.data.law.disturbance
    }

    /// Sets an extra horizontal DCM gain ΔK ≥ 0 (1/s) for the next ticks: the force (13) gets
    /// (m/b) ΔK (ξ_d − ξ) in x and y on top, so the DCM error decays at K_ξ + ΔK instead of K_ξ
    /// — used while the plan's clock waits for the DCM before a lift-off. 0 (the default)
    /// leaves (13) exactly as it is. A negative or non-finite gain is clamped to 0.
    pub fn set_recovery_gain(&mut self, gain: f64) {
        self.data.law.recovery_gain = if gain.is_finite() { gain.max(0.0) } else { 0.0 };
    }

    /// The CoM-offset estimate δ̂ and the reference shift after the last tick
    /// ([`ComOffsetEstimate`], [`BalanceGains::com_offset_rate`]).
    pub fn com_offset_estimate(&self) -> &ComOffsetEstimate {
        &self.data.law.com_offset
    }

    /// Sets the CoM-offset estimate's vertical part δ̂_z (m, clamped to ±
    /// [`BalanceGains::com_offset_max`]; [`ComOffsetEstimate::set_vertical`]), which the
    /// horizontal estimator cannot measure: the reference shift then moves the model CoM by
    /// −δ̂_z so that the CoM gravity acts on is at the reference height.
    pub fn set_vertical_com_offset(&mut self, z: f64) {
        let gains = self.model.gains;
        self.data.law.com_offset.set_vertical(z, &gains);
    }

    /// Desired wrench at the CoM W = (f − m g − d̂, τ_torso) of the last tick (N, N·m, world axes).
    pub fn desired_wrench(&self) -> Vector6<f64> {
        self.data.law.w_desired
    }

    /// The wrench QP's solution of the last tick (contact-frame wrenches, divergent wrench).
    pub fn last_solution(&self) -> Option<&WrenchSolution> {
        self.data.law.solution.as_ref()
    }

    /// The wrench (force (N), torque about the end-effector point (N·m), world axes) the ground
    /// is to exert on `limb` according to the last tick; zero for a free limb. Panics if
    /// `limb >= NUM_LIMBS`.
    pub fn commanded_limb_wrench(&self, limb: usize) -> Vector6<f64> {
        self.data.limb_wrench[limb]
    }

    /// One control tick: joint torques τ (N·m; N for each `d`) for the measured `state` and the
    /// CoM `reference`. Allocates nothing.
    ///
    /// 1. f from eq. (13) with K_c, D_c of eq. (14); W = (f − m g, τ_torso), g = (0, 0, −g),
    ///    τ_torso = −K_o log(R R_dᵀ) − D_o ω.
    /// 2. W distributed over the stance's contacts by the contact-wrench QP (Sec. V-C), torques
    ///    about the measured CoM.
    /// 3. Supporting limb k: τ_k = −Q_g,k − J_kᵀ F_k (F_k the wrench the ground exerts, so the
    ///    limb pushes with −F_k; Q_g,k the generalized gravity force of its links). Free limb:
    ///    τ_k = −Q_g,k + K_p (q_ref − q) − K_d q̇.
    ///
    /// After [`Self::enter_fallback`] the tick is that joint spring-damper instead, and the
    /// desired wrench, the QP solution and the limb wrenches are zero / none.
    pub fn tick(&mut self, state: &RobotState, reference: &ComReference) -> &[f64; NUM_JOINTS] {
        if let Some(q_hold) = self.data.fallback {
            return self.fallback_tick(state, &q_hold);
        }
        let model = &self.model;
        let data = &mut self.data;
        let gravity = model.config.gravity;
        let mass = model.config.total_mass;

        let (w, com_hat) = data.law.desired_wrench(
            &model.gains,
            &model.dcm,
            mass,
            gravity,
            &model.torso_ref,
            CentroidalInput {
                com: &state.com,
                com_velocity: &state.com_velocity,
                angular_momentum: &state.angular_momentum,
                base_rotation: &state.base.rotation,
                base_angular_velocity: &state.base_angular_velocity,
            },
            reference,
        );

        // Limb kinematics at the measured state.
        let mut count = 0;
        for (l, limb) in model.config.limbs.iter().enumerate() {
            let mut q = [0.0; JOINTS_PER_LIMB];
            q.copy_from_slice(&state.q[JOINTS_PER_LIMB * l..JOINTS_PER_LIMB * (l + 1)]);
            let k = LimbKinematics::new(limb, q, &state.base, gravity);
            if let LimbTask::Contact { limits, scale } = data.tasks[l]
                && scale > 0.0
            {
                data.contacts[count] = ramped_contact(&k.end_effector(), limits, scale);
                data.contact_limb[count] = l;
                count += 1;
            }
            data.kinematics[l] = k;
        }
        data.count = count;

        // 2. Wrench distribution.
        data.limb_wrench = [Vector6::zeros(); NUM_LIMBS];
        let mut wrenches = [Vector6::zeros(); MAX_CONTACTS];
        data.law.distribute(
            &data.contacts[..count],
            &com_hat,
            &w,
            model.gains.q_diag,
            &mut wrenches,
        );
        for i in 0..count {
            data.limb_wrench[data.contact_limb[i]] = wrenches[i];
        }

        // 3. Joint torques.
        for (l, limb) in model.config.limbs.iter().enumerate() {
            let k = &data.kinematics[l];
            let base = JOINTS_PER_LIMB * l;
            let mut q_dot = Vector6::zeros();
            q_dot
                .as_mut_slice()
                .copy_from_slice(&state.q_dot[base..base + JOINTS_PER_LIMB]);
            // World twist of the end effector: base motion plus J q̇.
            let ee = k.end_effector();
            let relative = k.jacobian * q_dot;
            let lever = ee.translation.vector - state.base.translation.vector;
            let v = state.base_linear_velocity
                + state.base_angular_velocity.cross(&lever)
                + relative.fixed_rows::<3>(0);
            let w = state.base_angular_velocity + relative.fixed_rows::<3>(3);
            let gains = match limb.kind {
                LimbKind::Foot => &model.gains.foot,
                LimbKind::Hand => &model.gains.hand,
            };
            let mut tau_l: Vector6<f64> = match &data.tasks[l] {
                LimbTask::Contact { .. } => {
                    let damping = -model.gains.d_contact_linear * v;
                    let damping_t = -model.gains.d_contact_angular * w;
                    let push = Vector6::new(
                        damping.x,
                        damping.y,
                        damping.z,
                        damping_t.x,
                        damping_t.y,
                        damping_t.z,
                    );
                    // The limb exerts −F_k on the ground, plus a damper on the end effector:
                    // τ = −Q_g − Jᵀ F_k + Jᵀ (−D v_ee).
                    -k.gravity - k.jacobian.transpose() * (data.limb_wrench[l] - push)
                }
                LimbTask::Track(r) => {
                    // τ = Jᵀ (F, M) − Q_g with the impedance wrench.
                    k.jacobian.transpose() * impedance_wrench(gains, r, &ee, &v, &w) - k.gravity
                }
                LimbTask::Posture => {
                    let mut pd = Vector6::zeros();
                    for j in 0..JOINTS_PER_LIMB {
                        pd[j] = gains.kp_joint[j] * (model.q_ref[base + j] - state.q[base + j])
                            - gains.kd_joint[j] * state.q_dot[base + j];
                    }
                    pd - k.gravity
                }
            };
            if !matches!(data.tasks[l], LimbTask::Contact { .. }) {
                // Joint-limit avoidance: a one-sided spring inside the margin of each limit.
                for j in 0..JOINTS_PER_LIMB {
                    let (q, lo, hi) = (
                        state.q[base + j],
                        model.q_min[base + j],
                        model.q_max[base + j],
                    );
                    let margin = if j == 2 {
                        model.gains.joint_limit_margin_linear
                    } else {
                        model.gains.joint_limit_margin_angular
                    };
                    let stiffness = gains.kp_joint[j].max(0.0) * model.gains.joint_limit_stiffness;
                    if q < lo + margin {
                        tau_l[j] += stiffness * (lo + margin - q);
                    } else if q > hi - margin {
                        tau_l[j] -= stiffness * (q - (hi - margin));
                    }
                }
            }
            data.tau[base..base + JOINTS_PER_LIMB].copy_from_slice(tau_l.as_slice());
        }
        &data.tau
    }

    /// The fallback of [`Self::enter_fallback`]: a joint spring-damper about `q_hold`.
    fn fallback_tick(
        &mut self,
        state: &RobotState,
        q_hold: &[f64; NUM_JOINTS],
    ) -> &[f64; NUM_JOINTS] {
        let model = &self.model;
        let data = &mut self.data;
        data.law.clear();
        data.count = 0;
        data.limb_wrench = [Vector6::zeros(); NUM_LIMBS];
        for (l, limb) in model.config.limbs.iter().enumerate() {
            let gains = match limb.kind {
                LimbKind::Foot => &model.gains.foot,
                LimbKind::Hand => &model.gains.hand,
            };
            for j in 0..JOINTS_PER_LIMB {
                let i = JOINTS_PER_LIMB * l + j;
                data.tau[i] = gains.kp_joint[j] * (q_hold[i] - state.q[i])
                    - gains.kd_joint[j] * state.q_dot[i];
            }
        }
        &data.tau
    }
}

/// The QP contact of an end effector at `pose` (its z axis the normal) with `limits`, the
/// bounds on f_z and |τ_z| multiplied by the force-ramp factor `scale`.
pub(crate) fn ramped_contact(
    pose: &nalgebra::Isometry3<f64>,
    mut limits: ContactLimits,
    scale: f64,
) -> WrenchContact {
    limits.fz_min *= scale;
    limits.fz_max *= scale;
    limits.tau_z_max *= scale;
    WrenchContact {
        position: pose.translation.vector,
        rotation: pose.rotation.to_rotation_matrix().into_inner(),
        limits,
    }
}

/// A placeholder for the unused entries of a fixed-size contact array.
pub(crate) fn unused_contact() -> WrenchContact {
    WrenchContact {
        position: Vector3::zeros(),
        rotation: nalgebra::Matrix3::identity(),
        limits: ContactLimits {
            mu: 0.0,
            fz_min: 0.0,
            fz_max: 0.0,
            tau_z_max: 0.0,
            cop_min: [0.0; 2],
            cop_max: [0.0; 2],
        },
    }
}

/// The Cartesian impedance wrench on an end effector at `pose` moving with (`v`, `w`) towards
/// `r`: F = K (p_d − p) + D (ṗ_d − v) + m_eff p̈_d, M = −K_R log(R R_dᵀ) − D_R ω (N, N·m,
/// world axes).
pub(crate) fn impedance_wrench(
    gains: &LimbGains,
    r: &PoseReference,
    pose: &nalgebra::Isometry3<f64>,
    v: &Vector3<f64>,
    w: &Vector3<f64>,
) -> Vector6<f64> {
    let force = gains.k_linear * (r.position - pose.translation.vector)
        + gains.d_linear * (r.velocity - v)
        + gains.effective_mass * r.acceleration;
    let error = (pose.rotation * r.orientation.inverse()).scaled_axis();
    let moment = -gains.k_angular * error - gains.d_angular * w;
    Vector6::new(force.x, force.y, force.z, moment.x, moment.y, moment.z)
}

/// `task` checked (finite references and scale) with a contact's limits made conservative
/// ([`conservative_limits`]) and its scale clamped to [0, 1]; `hand` for a hand's limb.
pub(crate) fn checked_task(
    task: LimbTask,
    gains: &BalanceGains,
    hand: bool,
) -> Result<LimbTask, ControlError> {
    Ok(match task {
        LimbTask::Posture => LimbTask::Posture,
        LimbTask::Contact { limits, scale } => {
            if !scale.is_finite() {
                return Err(ControlError::NonFiniteReference {
                    what: "contact scale",
                });
            }
            LimbTask::Contact {
                limits: conservative_limits(limits, gains, hand),
                scale: scale.clamp(0.0, 1.0),
            }
        }
        LimbTask::Track(r) => {
            let finite = r
                .position
                .iter()
                .chain(r.velocity.iter())
                .chain(r.acceleration.iter())
                .chain(r.orientation.coords.iter())
                .all(|v| v.is_finite());
            if !finite {
                return Err(ControlError::NonFiniteReference {
                    what: "pose reference",
                });
            }
            LimbTask::Track(r)
        }
    })
}

/// `limits` made safe for the plant: μ and τ_z,max scaled by [`BalanceGains::friction_scale`]
/// (a hand's μ also by [`BalanceGains::hand_friction_scale`]) and [`BalanceGains::tau_z_scale`], the CoP box shrunk by [`BalanceGains::cop_margin`] (m) on
/// every side, each side by at most 45 % of the box's extent along that axis; `hand` for a hand's
/// contact. The one place these margins are applied: the controller's contacts and the limit of
/// `mcdcm capture` (`mcdcm_planner::capture`) both go through it.
pub fn conservative_limits(
    mut limits: ContactLimits,
    gains: &BalanceGains,
    hand: bool,
) -> ContactLimits {
    limits.mu *= gains.friction_scale;
    if hand {
        limits.mu *= gains.hand_friction_scale;
    }
    limits.tau_z_max *= gains.tau_z_scale;
    let margin = gains.cop_margin;
    for i in 0..2 {
        let extent = limits.cop_max[i] - limits.cop_min[i];
        let m = margin.min(0.45 * extent.max(0.0));
        limits.cop_min[i] += m;
        limits.cop_max[i] -= m;
    }
    limits
}
