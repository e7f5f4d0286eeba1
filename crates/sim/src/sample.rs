//! One record of the closed loop at a control instant t_k.

use mcdcm_plant::{NUM_JOINTS, NUM_LIMBS};
use nalgebra::{UnitQuaternion, Vector3, Vector6};

/// Everything the closed loop knows at t_k: references, the measured state, the contact
/// wrenches measured over the step that ended at t_k, and the torques applied from t_k on.
/// World frame, SI units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    /// Time t_k = k Δt (s).
    pub t: f64,
    /// Plan time τ at t_k (s): t_k less the delay of the re-timing (`crate::Retimer`); the
    /// references, the stance and the limbs' schedule are the plan's at τ.
    pub plan_time: f64,
    /// Index of the planned stance active at τ (the last one after the plan ends).
    pub stance: usize,
    /// Reference CoM x_d (m).
    pub com_ref: Vector3<f64>,
    /// Reference CoM velocity ẋ_d (m/s).
    pub com_vel_ref: Vector3<f64>,
    /// Reference CoM acceleration ẍ_d (m/s²).
    pub com_acc_ref: Vector3<f64>,
    /// Measured CoM x (m).
    pub com: Vector3<f64>,
    /// Measured CoM velocity ẋ (m/s).
    pub com_vel: Vector3<f64>,
    /// The plant's own whole-body CoM, from its true mass distribution (with its model errors)
    /// (m): what the tracking metrics judge. The built-in plant sets it; where the simulator does
    /// not say (an external plant) it is the measured `com`.
    pub com_true: Vector3<f64>,
    /// The controller's CoM-offset estimate δ̂ (m; z = 0, `mcdcm_control::ComOffsetEstimate`).
    pub com_offset_estimate: Vector3<f64>,
    /// The shift s of the CoM reference that follows δ̂ (m).
    pub com_shift: Vector3<f64>,
    /// The force observer's estimate d̂ of the force on the CoM besides the commanded contact
    /// forces and the model's weight (N).
    pub force_estimate: Vector3<f64>,
    /// Reference DCM ξ_d (m).
    pub dcm_ref: Vector3<f64>,
    /// Measured DCM ξ = x + b ẋ (m), eq. (1).
    pub dcm: Vector3<f64>,
    /// Reference VRP ν_d (m).
    pub vrp_ref: Vector3<f64>,
    /// VRP of the measured contact forces, ν = x − b² ẍ with m ẍ = Σ f_k + m g (m).
    pub vrp: Vector3<f64>,
    /// Base (torso) frame position in the world (m); its origin is the planning CoM in the
    /// nominal posture.
    pub base_position: Vector3<f64>,
    /// Torso orientation.
    pub torso: UnitQuaternion<f64>,
    /// Angle between the torso's z axis and the world's (rad).
    pub torso_tilt: f64,
    /// Joint positions (rad; m for each `d`).
    pub q: [f64; NUM_JOINTS],
    /// Joint torques applied from t_k on (N·m; N for each `d`).
    pub tau: [f64; NUM_JOINTS],
    /// Measured contact wrench on each end effector (force N, torque about its point N·m).
    pub wrench: [Vector6<f64>; NUM_LIMBS],
    /// Measured normal force of each end effector (N).
    pub normal_force: [f64; NUM_LIMBS],
    /// The wrench the controller asks the environment to exert on each end effector (same
    /// layout as `wrench`).
    pub wrench_cmd: [Vector6<f64>; NUM_LIMBS],
    /// End-effector points (m).
    pub ee_position: [Vector3<f64>; NUM_LIMBS],
    /// Whether the plan has each limb holding a contact.
    pub planned_contact: [bool; NUM_LIMBS],
    /// Whether each end effector measures a normal force above the contact threshold.
    pub measured_contact: [bool; NUM_LIMBS],
    /// Norm of the divergent wrench of the controller's QP (N, N·m mixed as in Sec. V-C).
    pub w_div: f64,
}

impl Default for Sample {
    fn default() -> Self {
        Self {
            t: 0.0,
            plan_time: 0.0,
            stance: 0,
            com_ref: Vector3::zeros(),
            com_vel_ref: Vector3::zeros(),
            com_acc_ref: Vector3::zeros(),
            com: Vector3::zeros(),
            com_vel: Vector3::zeros(),
            com_true: Vector3::zeros(),
            com_offset_estimate: Vector3::zeros(),
            com_shift: Vector3::zeros(),
            force_estimate: Vector3::zeros(),
            dcm_ref: Vector3::zeros(),
            dcm: Vector3::zeros(),
            vrp_ref: Vector3::zeros(),
            vrp: Vector3::zeros(),
            base_position: Vector3::zeros(),
            torso: UnitQuaternion::identity(),
            torso_tilt: 0.0,
            q: [0.0; NUM_JOINTS],
            tau: [0.0; NUM_JOINTS],
            wrench: [Vector6::zeros(); NUM_LIMBS],
            normal_force: [0.0; NUM_LIMBS],
            wrench_cmd: [Vector6::zeros(); NUM_LIMBS],
            ee_position: [Vector3::zeros(); NUM_LIMBS],
            planned_contact: [false; NUM_LIMBS],
            measured_contact: [false; NUM_LIMBS],
            w_div: 0.0,
        }
    }
}

impl Sample {
    /// Records limb `l`'s measured contact: the wrench `w` (world; torque about the end-effector
    /// point), its normal force, whether that exceeds `threshold` (N), and the point `position`.
    pub fn set_measured_contact(
        &mut self,
        l: usize,
        w: &mcdcm_plant::ContactWrench,
        position: Vector3<f64>,
        threshold: f64,
    ) {
        self.wrench[l] = Vector6::new(
            w.force.x, w.force.y, w.force.z, w.torque.x, w.torque.y, w.torque.z,
        );
        self.normal_force[l] = w.normal_force;
        self.measured_contact[l] = w.normal_force > threshold;
        self.ee_position[l] = position;
    }

    /// Sets [`Sample::vrp`] from the measured contact forces: with a = Σ f / m − g the CoM
    /// acceleration they give, ν = x − b² a (the VRP of x's dynamics ẍ = (x − ν) / b²), for
    /// time constant `b` (s), mass `mass` (kg) and gravity `gravity` (m/s², downwards).
    pub fn set_measured_vrp(&mut self, b: f64, mass: f64, gravity: f64) {
        let total_force: Vector3<f64> = self
            .wrench
            .iter()
            .map(|w| w.fixed_rows::<3>(0).into_owned())
            .sum();
        let com_acc = total_force / mass - Vector3::new(0.0, 0.0, gravity);
        self.vrp = self.com - b * b * com_acc;
    }
}
