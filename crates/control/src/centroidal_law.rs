//! The part of a tick that does not depend on the robot's joints: the desired wrench at the CoM
//! (DCM force (13)/(14), the force observer, the CoM-offset estimate, the torso PD) and its
//! distribution over the contacts by the wrench QP (Sec. V-C). [`crate::BalanceController`]
//! (TORO's 4 × 6 joints) and [`crate::TreeBalanceController`] (any URDF tree) share it, so the
//! law is written once; see the crate docs for the equations.

use nalgebra::{UnitQuaternion, Vector3, Vector6};

use mcdcm_dcm::DcmController;
use mcdcm_wrench::{
    ActiveSetSolver, MAX_CONTACTS, WrenchContact, WrenchProblem, WrenchSolution, WrenchSolver,
};

use crate::com_offset::ComOffsetEstimate;
use crate::controller::ComReference;
use crate::gains::BalanceGains;

/// What the law reads of the measured state in one tick (world frame, SI).
#[derive(Debug, Clone, Copy)]
pub(crate) struct CentroidalInput<'a> {
    /// Whole-body CoM x (m) and its velocity ẋ (m/s) of the controller's model.
    pub com: &'a Vector3<f64>,
    pub com_velocity: &'a Vector3<f64>,
    /// The model's angular momentum about its CoM (kg·m²/s).
    pub angular_momentum: &'a Vector3<f64>,
    /// Base orientation and angular velocity (rad/s).
    pub base_rotation: &'a UnitQuaternion<f64>,
    pub base_angular_velocity: &'a Vector3<f64>,
}

/// The law's state from tick to tick and its last results. Fixed-size.
#[derive(Debug, Clone)]
pub(crate) struct CentroidalLaw {
    pub solver: ActiveSetSolver,
    /// Desired wrench at the CoM W = (f − m g − d̂, τ_torso) of the last tick (N, N·m).
    pub w_desired: Vector6<f64>,
    /// The last QP solution.
    pub solution: Option<WrenchSolution>,
    /// The observer's estimate d̂ of the force on the CoM besides contacts and gravity (N).
    pub disturbance: Vector3<f64>,
    /// The measured CoM velocity of the last tick (m/s), `None` before the first tick.
    pub last_com_velocity: Option<Vector3<f64>>,
    /// The sum of the contact forces commanded in the last tick (N, world).
    pub last_contact_force: Vector3<f64>,
    /// The moment about the estimated CoM the contacts were asked for in the last tick (N·m).
    pub last_contact_moment: Vector3<f64>,
    /// The CoM-offset estimate and the reference shift.
    pub com_offset: ComOffsetEstimate,
    /// The model's angular momentum about its CoM at the last tick (kg·m²/s, world).
    pub last_angular_momentum: Vector3<f64>,
    /// Extra horizontal DCM gain ΔK (1/s) on top of K_ξ; 0 normally.
    pub recovery_gain: f64,
}

impl CentroidalLaw {
    /// A law at rest, its QP regularised with `gains.eps_rel`.
    pub fn new(gains: &BalanceGains) -> Self {
        let mut solver = ActiveSetSolver::new();
        solver.set_regularisation(gains.eps_rel);
        Self {
            solver,
            w_desired: Vector6::zeros(),
            solution: None,
            disturbance: Vector3::zeros(),
            last_com_velocity: None,
            last_contact_force: Vector3::zeros(),
            last_contact_moment: Vector3::zeros(),
            com_offset: ComOffsetEstimate::default(),
            last_angular_momentum: Vector3::zeros(),
            recovery_gain: 0.0,
        }
    }

    /// Step 1 of a tick: updates the CoM-offset estimate and the observer, and returns the
    /// desired wrench W = (f − m g − d̂, τ_torso) (also kept in `w_desired`) and the estimated
    /// CoM ĉ = x + δ̂ about which the contacts' torques are taken.
    #[allow(clippy::too_many_arguments)]
    pub fn desired_wrench(
        &mut self,
        gains: &BalanceGains,
        dcm: &DcmController,
        mass: f64,
        gravity: f64,
        torso_ref: &UnitQuaternion<f64>,
        state: CentroidalInput<'_>,
        reference: &ComReference,
    ) -> (Vector6<f64>, Vector3<f64>) {
        // CoM-offset estimate from the last tick's contact moment about ĉ, and the shift of
        // the reference that moves the model CoM by it.
        if self.last_com_velocity.is_some() {
            self.com_offset.update(
                &self.last_contact_moment,
                &(state.angular_momentum - self.last_angular_momentum),
                self.last_contact_force.z,
                mass * gravity,
                gains,
            );
        }
        self.last_angular_momentum = *state.angular_momentum;
        let shift = self.com_offset;
        let com_hat = state.com + shift.offset; // ĉ = x_m + δ̂

        // (13) on the model CoM with the reference shifted by s.
        let x_ref = reference.position - shift.shift;
        let v_ref = reference.velocity - shift.shift_velocity;
        let mut f = dcm.force(
            state.com,
            state.com_velocity,
            &x_ref,
            &v_ref,
            &(reference.acceleration - shift.shift_acceleration),
        ); // (13)
        if self.recovery_gain > 0.0 {
            // (m/b) ΔK (ξ_d − ξ), horizontally: the DCM error decays at K_ξ + ΔK.
            let b = gains.b;
            let e = (x_ref + b * v_ref) - (state.com + b * state.com_velocity);
            let k = mass / b * self.recovery_gain;
            f.x += k * e.x;
            f.y += k * e.y;
        }
        // Force-disturbance observer: what moved the CoM besides the commanded contact forces
        // and gravity in the last tick.
        let weight = Vector3::new(0.0, 0.0, mass * gravity);
        if let Some(v_last) = self.last_com_velocity
            && gains.observer_rate > 0.0
        {
            let dt = gains.dt;
            let measured =
                mass * (state.com_velocity - v_last) / dt - (self.last_contact_force - weight);
            let alpha = (gains.observer_rate * dt).min(1.0);
            let alpha_z = (gains.observer_rate_vertical * dt).min(1.0);
            let step = measured - self.disturbance;
            self.disturbance += Vector3::new(alpha * step.x, alpha * step.y, alpha_z * step.z);
            // Horizontal and vertical channels bounded apart: a push or a contact-model force
            // horizontally, the weight actually carried vertically (anti-windup: the state
            // itself is clamped, so it leaves a saturation as soon as the input does).
            let d = &mut self.disturbance;
            let horizontal = d.xy().norm();
            if horizontal > gains.observer_max_force {
                let k = gains.observer_max_force / horizontal;
                d.x *= k;
                d.y *= k;
            }
            let d_z_max = gains.observer_max_vertical * mass * gravity;
            d.z = d.z.clamp(-d_z_max, d_z_max);
        }
        self.last_com_velocity = Some(*state.com_velocity);
        let f_contacts = f + weight - self.disturbance; // f − m g − d̂
        let error = (state.base_rotation * torso_ref.inverse()).scaled_axis();
        let tau_torso = -gains.k_torso * error - gains.d_torso * state.base_angular_velocity;
        let w = Vector6::new(
            f_contacts.x,
            f_contacts.y,
            f_contacts.z,
            tau_torso.x,
            tau_torso.y,
            tau_torso.z,
        );
        self.w_desired = w;
        (w, com_hat)
    }

    /// Step 2: distributes `w` over `contacts` (torques about `com_hat`) and writes each
    /// contact's world wrench (force, torque about its point) the ground is to exert into
    /// `wrenches[i]`; records what the next tick's observers need.
    pub fn distribute(
        &mut self,
        contacts: &[WrenchContact],
        com_hat: &Vector3<f64>,
        w: &Vector6<f64>,
        q_diag: [f64; 6],
        wrenches: &mut [Vector6<f64>; MAX_CONTACTS],
    ) {
        self.last_contact_force = Vector3::zeros();
        if contacts.is_empty() {
            self.last_contact_moment = Vector3::zeros();
            self.solution = None;
            return;
        }
        let solution = self.solver.solve(&WrenchProblem {
            contacts,
            com: *com_hat,
            w_d: *w,
            q_diag,
        });
        for (i, c) in contacts.iter().enumerate() {
            let r = c.rotation;
            let wc = solution.wrenches[i];
            let force = r * Vector3::new(wc[0], wc[1], wc[2]);
            let torque = r * Vector3::new(wc[3], wc[4], wc[5]);
            wrenches[i] = Vector6::new(force.x, force.y, force.z, torque.x, torque.y, torque.z);
            self.last_contact_force += force;
        }
        self.last_contact_moment = Vector3::new(
            w[3] + solution.w_div[3],
            w[4] + solution.w_div[4],
            w[5] + solution.w_div[5],
        );
        self.solution = Some(solution);
    }

    /// Clears the tick's results (the fallback commands no wrench).
    pub fn clear(&mut self) {
        self.w_desired = Vector6::zeros();
        self.solution = None;
    }
}
