//! The balance controller on any URDF tree (`mcdcm_urdf::Tree`): the same law as
//! [`crate::BalanceController`] — the centroidal part is shared ([`crate::centroidal_law`]) —
//! with the joint torques from the tree's own kinematics and gravity.
//!
//! With g(q) the tree's generalized gravity (6 + n; its joint part g_q is, for each joint, the
//! torque its subtree's weight exerts about it) and J_k the 6 × n Jacobian of contact frame k
//! with respect to the joints on its path from the base (world axes, the frame's origin), the
//! torques are
//!
//! τ = g_q − Σ_{k supporting} J_kᵀ (F_k + D v_k) + Σ_{k tracking} J̃_kᵀ W_imp,k
//!     + Σ_{free joints} K_p (q_ref − q) − K_d q̇ + τ_limits,
//!
//! F_k the wrench the ground is to exert on end effector k (the QP's, world axes, torque about
//! the frame's origin), D v_k a damper on its world twist, W_imp the Cartesian impedance of a
//! tracking limb applied through J̃_k, the Jacobian on the limb's own joints only (a swing does
//! not drive a waist the other limbs share), and the joint PD on every joint no supporting or
//! tracking limb owns: free limbs' chains and the posture joints (waist, head, grippers). In
//! static balance with Σ F_k = m g the base rows of g = Σ J_kᵀ F_k + Sᵀ τ hold by the QP and the
//! joint rows by this τ; the law is Henze et al.'s τ = g − Jᵀ F on a tree.
//!
//! The whole-body CoM, its velocity and the angular momentum about it are computed from the
//! measured base pose and twist and joint state by propagating body twists down the tree:
//! ω_k = ω_λ + â_k q̇_k (revolute), v_k = v_λ + ω_λ × (o_k − o_λ) (+ â_k q̇_k, prismatic), with
//! v the velocity of a body frame's origin, all in the world. A tick allocates nothing: every
//! buffer is sized by [`TreeBalanceController::new`].

use mcdcm_dcm::DcmController;
use mcdcm_plant::{LimbKind, NUM_LIMBS};
use mcdcm_urdf::{BASE_DOF, Tree, UrdfRobot};
use mcdcm_wrench::{MAX_CONTACTS, WrenchContact, WrenchSolution};
use nalgebra::{DMatrix, DVector, Isometry3, Point3, UnitQuaternion, Vector3, Vector6};

use crate::centroidal_law::{CentroidalInput, CentroidalLaw};
use crate::com_offset::ComOffsetEstimate;
use crate::controller::{
    ComReference, LimbTask, checked_task, impedance_wrench, ramped_contact, unused_contact,
};
use crate::error::ControlError;
use crate::gains::BalanceGains;

/// One end effector of a tree robot, as the controller needs it.
#[derive(Debug, Clone, PartialEq)]
pub struct TreeLimb {
    /// Foot or hand (which free-limb and impedance gains it gets).
    pub kind: LimbKind,
    /// The tree body its contact frame is fixed to.
    pub body: usize,
    /// The contact frame in that body's frame (z the surface normal in contact).
    pub placement: Isometry3<f64>,
    /// Every joint on the path from the base to the body, base side first.
    pub path: Vec<usize>,
    /// The limb's own joints (no other limb's path has them), base side first.
    pub chain: Vec<usize>,
}

/// A tree robot for the controller: its tree, gravity, four end effectors in
/// (foot_r, foot_l, hand_r, hand_l) order, joint limits and the upright base orientation.
#[derive(Debug, Clone)]
pub struct TreeRobot {
    /// The rigid-body tree.
    pub tree: Tree,
    /// Gravity (m/s², along −z).
    pub gravity: f64,
    /// The end effectors.
    pub limbs: [TreeLimb; NUM_LIMBS],
    /// Lower and upper joint limits (rad or m; ±∞ where the URDF gives none).
    pub q_min: Vec<f64>,
    /// Upper joint limits.
    pub q_max: Vec<f64>,
    /// The nominal posture (rad or m).
    pub nominal: Vec<f64>,
    /// The base orientation that is upright (the planning model's body axes on the world's).
    pub upright: UnitQuaternion<f64>,
}

impl TreeRobot {
    /// The controller's view of a loaded robot description.
    pub fn from_urdf(robot: &UrdfRobot) -> Self {
        let tree = robot.tree.clone();
        let limbs = std::array::from_fn(|l| {
            let ee = &robot.end_effectors[l];
            let mut path = Vec::new();
            let mut b = ee.body;
            while b != 0 {
                path.push(b - 1);
                b = tree.bodies[b].parent.unwrap_or(0);
            }
            path.reverse();
            TreeLimb {
                kind: if ee.limb.starts_with("foot") {
                    LimbKind::Foot
                } else {
                    LimbKind::Hand
                },
                body: ee.body,
                placement: ee.placement,
                path,
                chain: ee.chain.clone(),
            }
        });
        let joints = || tree.bodies.iter().skip(1).filter_map(|b| b.joint.as_ref());
        let q_min = joints().map(|j| j.lower).collect();
        let q_max = joints().map(|j| j.upper).collect();
        Self {
            limbs,
            q_min,
            q_max,
            nominal: robot.nominal.clone(),
            upright: robot.upright.rotation,
            gravity: robot.gravity,
            tree,
        }
    }

    /// Number of joints.
    pub fn joint_count(&self) -> usize {
        self.tree.joint_count()
    }
}

/// The planner's contact limits of end effector `ee` (μ, f_z range, τ_z,max, its sole or palm
/// rectangle), as a supporting task takes them.
pub fn end_effector_limits(ee: &mcdcm_urdf::EndEffector) -> mcdcm_wrench::ContactLimits {
    mcdcm_wrench::ContactLimits {
        mu: ee.mu,
        fz_min: ee.fz_min,
        fz_max: ee.fz_max,
        tau_z_max: ee.tau_z_max,
        cop_min: ee.cop_min,
        cop_max: ee.cop_max,
    }
}

/// Joint PD gains of the tree controller (N·m/rad and N·m·s/rad; N/m and N·s/m for a
/// prismatic joint): free limbs' joints and the posture joints. Scaled per joint by the mass
/// the joint carries would be finer; one value per class is what the runs use.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TreeJointGains {
    /// A free foot's joints.
    pub kp_foot: f64,
    /// Their damping.
    pub kd_foot: f64,
    /// A free hand's joints.
    pub kp_hand: f64,
    /// Their damping.
    pub kd_hand: f64,
    /// Joints no end effector owns (waist, torso, head, grippers).
    pub kp_posture: f64,
    /// Their damping.
    pub kd_posture: f64,
}

impl Default for TreeJointGains {
    /// 300 / 10 for a free foot, 60 / 2 for a free hand, 400 / 20 for posture joints (a waist
    /// carries the whole upper body; its gravity is compensated, the PD only holds it).
    fn default() -> Self {
        Self {
            kp_foot: 300.0,
            kd_foot: 10.0,
            kp_hand: 60.0,
            kd_hand: 2.0,
            kp_posture: 400.0,
            kd_posture: 20.0,
        }
    }
}

/// The measured state of a tree robot (world frame, SI): base pose, the velocity of the base
/// frame's origin and the base's angular velocity (world axes), joint positions and rates.
#[derive(Debug, Clone, PartialEq)]
pub struct TreeMeasured {
    /// Base pose.
    pub base: Isometry3<f64>,
    /// Velocity of the base frame's origin (m/s).
    pub base_linear_velocity: Vector3<f64>,
    /// Angular velocity of the base (rad/s).
    pub base_angular_velocity: Vector3<f64>,
    /// Joint positions (tree order).
    pub q: Vec<f64>,
    /// Joint rates.
    pub q_dot: Vec<f64>,
}

impl TreeMeasured {
    /// The robot at rest at base pose `base` and joints `q`.
    pub fn at_rest(base: Isometry3<f64>, q: Vec<f64>) -> Self {
        let n = q.len();
        Self {
            base,
            base_linear_velocity: Vector3::zeros(),
            base_angular_velocity: Vector3::zeros(),
            q,
            q_dot: vec![0.0; n],
        }
    }
}

/// Who drives a joint in a tick.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Owner {
    /// The joint PD with these gains (free limb or posture joint).
    Pd(f64, f64),
    /// A supporting or tracking limb's task.
    Task,
}

/// What a [`TreeBalanceController`] carries from one tick to the next
/// ([`TreeBalanceController::memory`]); everything else a tick computes afresh.
#[derive(Debug, Clone)]
pub struct TreeControllerMemory {
    law: CentroidalLaw,
    tasks: [LimbTask; NUM_LIMBS],
    fallback: Vec<f64>,
    in_fallback: bool,
}

/// The balance controller on a tree. See the module docs for the law.
#[derive(Debug, Clone)]
pub struct TreeBalanceController {
    robot: TreeRobot,
    gains: BalanceGains,
    joint_gains: TreeJointGains,
    dcm: DcmController,
    /// The tree's total mass (kg).
    mass: f64,
    q_ref: Vec<f64>,
    torso_ref: UnitQuaternion<f64>,
    /// Limb owning each joint (its chain), if any.
    chain_of: Vec<Option<usize>>,
    law: CentroidalLaw,
    tasks: [LimbTask; NUM_LIMBS],
    contacts: [WrenchContact; MAX_CONTACTS],
    contact_limb: [usize; MAX_CONTACTS],
    limb_wrench: [Vector6<f64>; NUM_LIMBS],
    poses: Vec<Isometry3<f64>>,
    /// World velocity of each body frame's origin and its angular velocity.
    twists: Vec<(Vector3<f64>, Vector3<f64>)>,
    gravity: DVector<f64>,
    subtree_mass: Vec<f64>,
    subtree_moment: Vec<Vector3<f64>>,
    jacobians: [DMatrix<f64>; NUM_LIMBS],
    ee_pose: [Isometry3<f64>; NUM_LIMBS],
    ee_twist: [(Vector3<f64>, Vector3<f64>); NUM_LIMBS],
    owner: Vec<Owner>,
    tau: Vec<f64>,
    fallback: Vec<f64>,
    in_fallback: bool,
    com: Vector3<f64>,
    com_velocity: Vector3<f64>,
    angular_momentum: Vector3<f64>,
}

impl TreeBalanceController {
    /// A controller for `robot` with `gains` (b, K_ξ, torso, impedance, QP, observers) and
    /// `joint_gains`, every limb free, the posture reference the nominal posture, the torso
    /// reference upright.
    pub fn new(
        robot: TreeRobot,
        gains: BalanceGains,
        joint_gains: TreeJointGains,
    ) -> Result<Self, ControlError> {
        gains.validate()?;
        for (name, value) in [
            ("kp_foot", joint_gains.kp_foot),
            ("kd_foot", joint_gains.kd_foot),
            ("kp_hand", joint_gains.kp_hand),
            ("kd_hand", joint_gains.kd_hand),
            ("kp_posture", joint_gains.kp_posture),
            ("kd_posture", joint_gains.kd_posture),
        ] {
            if !(value.is_finite() && value >= 0.0) {
                return Err(ControlError::InvalidGain { name, value });
            }
        }
        let mass = robot.tree.mass();
        let dcm = DcmController::try_new(mass, gains.b, gains.k_xi).map_err(|_| {
            ControlError::InvalidGain {
                name: "total_mass",
                value: mass,
            }
        })?;
        let n = robot.joint_count();
        let bodies = robot.tree.bodies.len();
        let mut chain_of = vec![None; n];
        for (l, limb) in robot.limbs.iter().enumerate() {
            for &j in &limb.chain {
                chain_of[j] = Some(l);
            }
        }
        let unused = unused_contact();
        let jacobians = std::array::from_fn(|l| DMatrix::zeros(6, robot.limbs[l].path.len()));
        Ok(Self {
            q_ref: robot.nominal.clone(),
            torso_ref: robot.upright,
            law: CentroidalLaw::new(&gains),
            gains,
            joint_gains,
            dcm,
            mass,
            chain_of,
            tasks: [LimbTask::Posture; NUM_LIMBS],
            contacts: [unused; MAX_CONTACTS],
            contact_limb: [0; MAX_CONTACTS],
            limb_wrench: [Vector6::zeros(); NUM_LIMBS],
            poses: vec![Isometry3::identity(); bodies],
            twists: vec![(Vector3::zeros(), Vector3::zeros()); bodies],
            gravity: DVector::zeros(BASE_DOF + n),
            subtree_mass: vec![0.0; bodies],
            subtree_moment: vec![Vector3::zeros(); bodies],
            jacobians,
            ee_pose: [Isometry3::identity(); NUM_LIMBS],
            ee_twist: [(Vector3::zeros(), Vector3::zeros()); NUM_LIMBS],
            owner: vec![Owner::Task; n],
            tau: vec![0.0; n],
            fallback: vec![0.0; n],
            in_fallback: false,
            com: Vector3::zeros(),
            com_velocity: Vector3::zeros(),
            angular_momentum: Vector3::zeros(),
            robot,
        })
    }

    /// The robot.
    pub fn robot(&self) -> &TreeRobot {
        &self.robot
    }

    /// The gains.
    pub fn gains(&self) -> &BalanceGains {
        &self.gains
    }

    /// Sets what `limb` does from the next tick on (as [`crate::BalanceController::set_limb_task`]:
    /// a contact's limits made conservative, its scale clamped). Rejects a limb out of range and
    /// non-finite references, and then changes nothing.
    pub fn set_limb_task(&mut self, limb: usize, task: LimbTask) -> Result<(), ControlError> {
        if limb >= NUM_LIMBS {
            return Err(ControlError::NoSuchLimb {
                limb,
                limbs: NUM_LIMBS,
            });
        }
        let hand = self.robot.limbs[limb].kind == LimbKind::Hand;
        self.tasks[limb] = checked_task(task, &self.gains, hand)?;
        Ok(())
    }

    /// Sets the joint positions free limbs and posture joints hold (rad or m, tree order).
    /// Rejects a wrong length or non-finite values, and then changes nothing.
    pub fn set_posture_reference(&mut self, q_ref: &[f64]) -> Result<(), ControlError> {
        if q_ref.len() != self.q_ref.len() || q_ref.iter().any(|v| !v.is_finite()) {
            return Err(ControlError::NonFiniteReference {
                what: "posture reference (one finite value per joint)",
            });
        }
        self.q_ref.copy_from_slice(q_ref);
        Ok(())
    }

    /// Sets the extra horizontal DCM gain ΔK (1/s) while the plan's clock waits; see
    /// [`crate::BalanceController::set_recovery_gain`].
    pub fn set_recovery_gain(&mut self, gain: f64) {
        self.law.recovery_gain = if gain.is_finite() { gain.max(0.0) } else { 0.0 };
    }

    /// Sets the desired orientation of the base link in the world (the robot's `upright` by
    /// default; the standing calibration bows it).
    pub fn set_torso_reference(&mut self, orientation: UnitQuaternion<f64>) {
        self.torso_ref = orientation;
    }

    /// Sets the CoM-offset estimate's vertical part δ̂_z (m); see
    /// [`crate::BalanceController::set_vertical_com_offset`].
    pub fn set_vertical_com_offset(&mut self, z: f64) {
        let gains = self.gains;
        self.law.com_offset.set_vertical(z, &gains);
    }

    /// From the next tick on every joint is a spring-damper about `q_hold` with the joint gains
    /// of its class and nothing else (the fallen robot comes to rest). Rejects a wrong length or
    /// non-finite values.
    pub fn enter_fallback(&mut self, q_hold: &[f64]) -> Result<(), ControlError> {
        if q_hold.len() != self.fallback.len() || q_hold.iter().any(|v| !v.is_finite()) {
            return Err(ControlError::NonFiniteReference {
                what: "fallback posture",
            });
        }
        self.fallback.copy_from_slice(q_hold);
        self.in_fallback = true;
        Ok(())
    }

    /// Whether the fallback runs.
    pub fn in_fallback(&self) -> bool {
        self.in_fallback
    }

    /// A copy of what carries over from tick to tick (the centroidal law's observer, estimates
    /// and QP warm start, the limb tasks, the fallback), for [`Self::restore`].
    pub fn memory(&self) -> TreeControllerMemory {
        TreeControllerMemory {
            law: self.law.clone(),
            tasks: self.tasks,
            fallback: self.fallback.clone(),
            in_fallback: self.in_fallback,
        }
    }

    /// Copies what carries over into `memory` (a [`Self::memory`] of this controller or of a
    /// clone of it), reusing its storage: allocates nothing.
    pub fn memory_into(&self, memory: &mut TreeControllerMemory) {
        memory.law.clone_from(&self.law);
        memory.tasks = self.tasks;
        memory.fallback.clone_from(&self.fallback);
        memory.in_fallback = self.in_fallback;
    }

    /// Goes back to a [`Self::memory`] of this controller: the next tick is then the one that
    /// followed the copy. Allocates nothing.
    pub fn restore(&mut self, memory: &TreeControllerMemory) {
        self.law.clone_from(&memory.law);
        self.tasks = memory.tasks;
        self.fallback.clone_from(&memory.fallback);
        self.in_fallback = memory.in_fallback;
    }

    /// The whole-body CoM of the last tick (m, world).
    pub fn com(&self) -> Vector3<f64> {
        self.com
    }

    /// Its velocity (m/s).
    pub fn com_velocity(&self) -> Vector3<f64> {
        self.com_velocity
    }

    /// Angular momentum about the CoM at the last tick (kg·m²/s, world).
    pub fn angular_momentum(&self) -> Vector3<f64> {
        self.angular_momentum
    }

    /// World pose of end effector `limb`'s contact frame at the last tick. Panics if
    /// `limb >= NUM_LIMBS`.
    pub fn end_effector_pose(&self, limb: usize) -> Isometry3<f64> {
        self.ee_pose[limb]
    }

    /// The wrench the ground is to exert on `limb` (world; torque about its contact point) of
    /// the last tick; zero for a limb that does not support.
    pub fn commanded_limb_wrench(&self, limb: usize) -> Vector6<f64> {
        self.limb_wrench[limb]
    }

    /// Desired wrench at the CoM of the last tick (N, N·m).
    pub fn desired_wrench(&self) -> Vector6<f64> {
        self.law.w_desired
    }

    /// The QP's solution of the last tick.
    pub fn last_solution(&self) -> Option<&WrenchSolution> {
        self.law.solution.as_ref()
    }

    /// The observer's force estimate d̂ (N).
    pub fn disturbance_estimate(&self) -> Vector3<f64> {
        self.law.disturbance
    }

    /// The CoM-offset estimate.
    pub fn com_offset_estimate(&self) -> &ComOffsetEstimate {
        &self.law.com_offset
    }

    /// Body poses and twists, CoM, CoM velocity, angular momentum, contact frames, their twists
    /// and Jacobians, and the gravity at the measured state `m`.
    pub fn update_kinematics(&mut self, m: &TreeMeasured) {
        let tree = &self.robot.tree;
        tree.body_poses_into(&m.base, &m.q, &mut self.poses);
        self.twists[0] = (m.base_linear_velocity, m.base_angular_velocity);
        for k in 1..tree.bodies.len() {
            let body = &tree.bodies[k];
            let (Some(p), Some(joint)) = (body.parent, &body.joint) else {
                continue;
            };
            let (vp, wp) = self.twists[p];
            let axis = self.poses[k].rotation * joint.axis.into_inner();
            let lever = self.poses[k].translation.vector - self.poses[p].translation.vector;
            let rate = m.q_dot[k - 1];
            self.twists[k] = match joint.motion {
                mcdcm_urdf::Motion::Revolute => (vp + wp.cross(&lever), wp + axis * rate),
                mcdcm_urdf::Motion::Prismatic => (vp + wp.cross(&lever) + axis * rate, wp),
            };
        }
        let mass = self.mass;
        let mut h = Vector3::zeros();
        let mut p = Vector3::zeros();
        for (k, b) in tree.bodies.iter().enumerate() {
            let o = self.poses[k].translation.vector;
            let c = (self.poses[k] * Point3::from(b.com)).coords;
            let (v, w) = self.twists[k];
            h += b.mass * c;
            p += b.mass * (v + w.cross(&(c - o)));
        }
        self.com = h / mass;
        self.com_velocity = p / mass;
        let mut l = Vector3::zeros();
        for (k, b) in tree.bodies.iter().enumerate() {
            let o = self.poses[k].translation.vector;
            let c = (self.poses[k] * Point3::from(b.com)).coords;
            let (v, w) = self.twists[k];
            let vc = v + w.cross(&(c - o)) - self.com_velocity;
            let r = self.poses[k].rotation.to_rotation_matrix();
            let inertia = r.matrix() * b.inertia * r.matrix().transpose();
            l += b.mass * (c - self.com).cross(&vc) + inertia * w;
        }
        self.angular_momentum = l;
        for (l, limb) in self.robot.limbs.iter().enumerate() {
            let pose = self.poses[limb.body] * limb.placement;
            let (vb, wb) = self.twists[limb.body];
            let lever = pose.translation.vector - self.poses[limb.body].translation.vector;
            self.ee_pose[l] = pose;
            self.ee_twist[l] = (vb + wb.cross(&lever), wb);
            tree.frame_jacobian(
                &self.poses,
                limb.body,
                &limb.placement,
                &limb.path,
                &mut self.jacobians[l],
            );
        }
        tree.gravity_into(
            &self.poses,
            self.robot.gravity,
            &mut self.gravity,
            &mut self.subtree_mass,
            &mut self.subtree_moment,
        );
    }

    /// One tick: joint torques (tree order; N·m, N for a prismatic joint) for the measured
    /// state `m` and the CoM reference. Allocates nothing.
    pub fn tick(&mut self, m: &TreeMeasured, reference: &ComReference) -> &[f64] {
        self.update_kinematics(m);
        if self.in_fallback {
            return self.fallback_tick(m);
        }
        let mass = self.mass;
        let (w, com_hat) = self.law.desired_wrench(
            &self.gains,
            &self.dcm,
            mass,
            self.robot.gravity,
            &self.torso_ref,
            CentroidalInput {
                com: &self.com,
                com_velocity: &self.com_velocity,
                angular_momentum: &self.angular_momentum,
                base_rotation: &m.base.rotation,
                base_angular_velocity: &m.base_angular_velocity,
            },
            reference,
        );
        let mut count = 0;
        for l in 0..NUM_LIMBS {
            if let LimbTask::Contact { limits, scale } = self.tasks[l]
                && scale > 0.0
            {
                self.contacts[count] = ramped_contact(&self.ee_pose[l], limits, scale);
                self.contact_limb[count] = l;
                count += 1;
            }
        }
        self.limb_wrench = [Vector6::zeros(); NUM_LIMBS];
        let mut wrenches = [Vector6::zeros(); MAX_CONTACTS];
        self.law.distribute(
            &self.contacts[..count],
            &com_hat,
            &w,
            self.gains.q_diag,
            &mut wrenches,
        );
        for i in 0..count {
            self.limb_wrench[self.contact_limb[i]] = wrenches[i];
        }

        // Gravity of every subtree, then who drives each joint.
        let n = self.tau.len();
        for j in 0..n {
            self.tau[j] = self.gravity[BASE_DOF + j];
            self.owner[j] = match self.chain_of[j] {
                Some(l) => match (self.tasks[l], self.robot.limbs[l].kind) {
                    (LimbTask::Posture, LimbKind::Foot) => {
                        Owner::Pd(self.joint_gains.kp_foot, self.joint_gains.kd_foot)
                    }
                    (LimbTask::Posture, LimbKind::Hand) => {
                        Owner::Pd(self.joint_gains.kp_hand, self.joint_gains.kd_hand)
                    }
                    _ => Owner::Task,
                },
                None => Owner::Pd(self.joint_gains.kp_posture, self.joint_gains.kd_posture),
            };
        }
        for l in 0..NUM_LIMBS {
            let limb = &self.robot.limbs[l];
            let (v, wv) = self.ee_twist[l];
            let jac = &self.jacobians[l];
            match &self.tasks[l] {
                LimbTask::Contact { .. } => {
                    // −Jᵀ (F_k + D v): the limb pushes with −F_k, damped on its twist.
                    let dl = self.gains.d_contact_linear * v;
                    let da = self.gains.d_contact_angular * wv;
                    let f = self.limb_wrench[l] + Vector6::new(dl.x, dl.y, dl.z, da.x, da.y, da.z);
                    for (c, &j) in limb.path.iter().enumerate() {
                        self.tau[j] -= jac.column(c).dot(&f);
                    }
                }
                LimbTask::Track(r) => {
                    let gains = match limb.kind {
                        LimbKind::Foot => &self.gains.foot,
                        LimbKind::Hand => &self.gains.hand,
                    };
                    let wrench = impedance_wrench(gains, r, &self.ee_pose[l], &v, &wv);
                    for (c, &j) in limb.path.iter().enumerate() {
                        if self.chain_of[j] == Some(l) {
                            self.tau[j] += jac.column(c).dot(&wrench);
                        }
                    }
                }
                LimbTask::Posture => {}
            }
        }
        let margin = self.gains.joint_limit_margin_angular;
        for j in 0..n {
            if let Owner::Pd(kp, kd) = self.owner[j] {
                self.tau[j] += kp * (self.q_ref[j] - m.q[j]) - kd * m.q_dot[j];
            }
            let supporting =
                self.chain_of[j].is_some_and(|l| matches!(self.tasks[l], LimbTask::Contact { .. }));
            if !supporting {
                // A one-sided spring inside the margin of each limit.
                let (q, lo, hi) = (m.q[j], self.robot.q_min[j], self.robot.q_max[j]);
                let stiffness = self.joint_gains.kp_foot * self.gains.joint_limit_stiffness;
                if q < lo + margin {
                    self.tau[j] += stiffness * (lo + margin - q);
                } else if q > hi - margin {
                    self.tau[j] -= stiffness * (q - (hi - margin));
                }
            }
        }
        &self.tau
    }

    fn fallback_tick(&mut self, m: &TreeMeasured) -> &[f64] {
        self.law.clear();
        self.limb_wrench = [Vector6::zeros(); NUM_LIMBS];
        for j in 0..self.tau.len() {
            let (kp, kd) = match self.chain_of[j].map(|l| self.robot.limbs[l].kind) {
                Some(LimbKind::Foot) => (self.joint_gains.kp_foot, self.joint_gains.kd_foot),
                Some(LimbKind::Hand) => (self.joint_gains.kp_hand, self.joint_gains.kd_hand),
                None => (self.joint_gains.kp_posture, self.joint_gains.kd_posture),
            };
            self.tau[j] = kp * (self.fallback[j] - m.q[j]) - kd * m.q_dot[j];
        }
        &self.tau
    }
}
