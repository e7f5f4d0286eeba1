//! # Whole-body balance control (Mesesan et al., Sec. IV, after Henze, Roa and Ott 2016)
//!
//! The passivity-based balancing controller of B. Henze, M. A. Roa and C. Ott, "Passivity-based
//! whole-body balancing for torque-controlled humanoid robots in multi-contact scenarios",
//! IJRR 35(12), 2016, with the CoM spring-damper replaced by the DCM controller of the paper.
//! One tick at 1 kHz:
//!
//! 1. Desired CoM force, eq. (13) with the gains (14),
//!    f = K_c (x_d − x) + D_c (ẋ_d − ẋ) + m ẍ_d,  K_c = (m/b) K_ξ,  D_c = (m/b)(I + b K_ξ) (N),
//!    and the desired wrench the contacts must exert at the CoM,
//!    W = (f − m g, τ_torso),  g = (0, 0, −g),  τ_torso = −K_o log(R R_dᵀ) − D_o ω (N·m),
//!    a PD keeping the torso (base) upright. The contacts are asked for f − m g − d̂, where d̂ is
//!    a first-order observer of the force on the CoM besides the commanded contact forces and
//!    gravity, from the CoM momentum: with F_{k−1} the contact forces commanded in the last tick,
//!    d̂_k = d̂_{k−1} + λ Δt (m (ẋ_k − ẋ_{k−1})/Δt − F_{k−1} − m g − d̂_{k−1}), clamped to
//!    |d̂_xy| ≤ d_max horizontally and |d̂_z| ≤ ρ m g vertically
//!    ([`BalanceGains::observer_rate`] λ = 10 1/s, d_max = 40 N, ρ = 0.35: the weight the robot
//!    actually carries, m' g with |m' − m| ≤ 0.35 m, is carried, the error in it decaying at λ). Without it a constant unmodelled
//!    force d leaves the DCM error b d / (m K_ξ) — 4 cm for d = 3 N at the paper's
//!    K_ξ = 0.3 1/s (measured in step_over: the supporting limbs' inertia as the swing leg moves
//!    the torso, and the soft contacts, gave 2–3.5 N); with it the error decays at K_ξ while d̂
//!    follows d at λ.
//!
//!    Where gravity acts is estimated too ([`ComOffsetEstimate`]): the offset δ̂ of the real CoM
//!    from the model's is integrated from the moment M the contacts exert about ĉ = x + δ̂ and
//!    the model's own rate of angular momentum L̇ about x ([`Centroidal`]),
//!    δ̂ ← clamp(δ̂ + λ Δt (L̇_y − M_y, M_x − L̇_x)/F_z, ±δ_max) (λ = 2 1/s, δ_max = 4 cm; z is
//!    not observable upright: [`VerticalOffsetFit`] finds it from a torso bow, and
//!    [`BalanceController::set_vertical_com_offset`] sets it), the QP takes its torques about ĉ, and (13) runs on x with the reference
//!    shifted by s, a critically damped copy of δ̂ (ω = 4 rad/s) with its derivatives as
//!    feed-forward, so the real CoM is brought onto x_d in about a second instead of at K_ξ.
//!    While the plan's clock waits before a lift-off (`mcdcm_sim`'s re-timing), an extra
//!    horizontal gain ΔK adds (m/b) ΔK (ξ_d − ξ) ([`BalanceController::set_recovery_gain`]).
//! 2. W is distributed over the active contacts by the contact-wrench QP of Sec. V-C
//!    (`mcdcm_wrench::ActiveSetSolver`: friction pyramid, f_z limits, |τ_z|, CoP box; weight Q;
//!    small regularisation), torques taken about the estimated CoM ĉ:
//!    min ½ (G F − W)ᵀ Q (G F − W) over feasible F = (F_1 … F_K). The planner's limits are made
//!    conservative for the simulated contacts (μ and τ_z,max scaled down, CoP box shrunk by a
//!    margin; [`BalanceGains`]); contact frames come from the measured end-effector poses.
//! 3. Joint torques, supporting limb k: τ_k = −Q_g,k(q) − J_kᵀ F_k, with F_k the wrench the
//!    ground exerts on the end effector (world axes, torque about the end-effector point), so the
//!    limb pushes on the ground with −F_k, J_k the 6 × 6 geometric Jacobian from the base to the
//!    end effector and Q_g,k the generalized gravity force of the limb's links; plus a damper
//!    τ += J_kᵀ (−D v_ee) on the end effector's world twist, zero while the contact holds.
//! 4. Each limb has a task ([`LimbTask`]), set per tick with
//!    [`BalanceController::set_limb_task`]: *support* — its contact enters the QP, the bounds on
//!    f_z and |τ_z| multiplied by a ramp factor s ∈ [0, 1] so that a contact takes up or gives
//!    away its load gradually; *track* — a Cartesian impedance to a pose reference,
//!    τ = Jᵀ (F, M) − Q_g with F = K (p_d − p) + D (ṗ_d − v) + m_eff p̈_d and
//!    M = −K_R log(R R_dᵀ) − D_R ω ([`LimbGains`]); *posture* — a joint PD to a reference
//!    posture. Tracking and free limbs meet a one-sided joint spring inside a margin of their
//!    joint limits ([`BalanceController::set_joint_limits`]).
//!
//! With the paper's K_ξ = 0.3 1/s the CoM returns from a 15 N·s push within 5 s (the slow
//! closed-loop pole is −K_ξ; the observer takes up the push force itself while it lasts); the
//! plant tests push with K_ξ = 2 1/s and with 0.3.
//!
//! The whole-body CoM x and ẋ the controller uses are its own, computed from the measured base
//! pose and twist and joint state ([`WholeBodyCom`], [`RobotState::from_measured`]), so the
//! controller acts the same on the built-in rapier plant and on any simulator that measures that
//! state.
//!
//! [`BalanceModel`] holds the parameters, [`BalanceData`] the preallocated scratch; a tick
//! allocates nothing. Joint order and units are the plant's (`mcdcm_plant`): joint `6 l + k` is
//! joint `k` ∈ (α, β, d, γ₁, γ₂, γ₃) of limb `l` ∈ (foot_r, foot_l, hand_r, hand_l); SI units.

mod centroidal_law;
mod com_offset;
mod controller;
mod error;
mod gains;
mod jacobian;
mod state;
mod tree_controller;
mod vertical_offset;
mod whole_body_com;

pub use com_offset::ComOffsetEstimate;
pub use controller::{
    BalanceController, BalanceData, BalanceModel, ComReference, LimbTask, PoseReference,
    conservative_limits,
};
pub use error::ControlError;
pub use gains::{BalanceGains, LimbGains};
pub use jacobian::LimbKinematics;
pub use state::RobotState;
pub use tree_controller::{
    TreeBalanceController, TreeControllerMemory, TreeJointGains, TreeLimb, TreeMeasured, TreeRobot,
    end_effector_limits,
};
pub use vertical_offset::{MIN_EXCITATION, VerticalOffsetFit};
pub use whole_body_com::{Centroidal, MeasuredState, WholeBodyCom};
