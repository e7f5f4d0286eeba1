//! The controller half of the closed loop: at t_k it maps the measured state (base pose and
//! twist, joint positions and velocities) to joint torques — the schedule's limb tasks (approach,
//! force ramps, impedance, retreat), the whole-body balance controller on the plan's CoM
//! reference (DCM force (13)/(14), force observer, torso PD, wrench QP, τ = −Σ J_kᵀ F_k − Q_g),
//! fall detection and, after a fall, the safe fallback. It reads nothing from a simulator: the
//! whole-body CoM is the controller's own function of the measured state
//! ([`mcdcm_control::WholeBodyCom`]), and contact comes from the schedule (no contact sensing).
//! [`crate::ClosedLoop`] is this plus the rapier plant; the FMU's `plant = joints` is this alone.

use mcdcm_control::{
    BalanceController, BalanceData, ComReference, MeasuredState, RobotState, WholeBodyCom,
};
use mcdcm_plant::{JOINTS_PER_LIMB, NUM_JOINTS, NUM_LIMBS, PlantConfig, Posture};
use mcdcm_robot::Limb;
use nalgebra::Vector3;

use crate::calibration::Calibration;
use crate::closed_loop::{SimOptions, plant_config};
use crate::error::SimError;
use crate::initial::initial_posture;
use crate::plan::ExecutionPlan;
use crate::retime::{Retimer, gates};
use crate::sample::Sample;
use crate::schedule::{LimbCommand, Schedule};

/// The state a [`PlanController`] carries from tick to tick: the balance controller's data
/// (observer, warm start, fallback) and when the robot was found fallen. Fixed-size: copying it
/// allocates nothing.
#[derive(Debug, Clone)]
pub struct ControllerMemory {
    data: BalanceData,
    fell_at: Option<f64>,
    retimer: Retimer,
    calibration: Calibration,
}

impl ControllerMemory {
    /// The number of re-timing events up to this copy.
    pub fn retime_events(&self) -> usize {
        self.retimer.events().len()
    }
}

/// The plan's controller on a measured state. A clone continues bit-identically.
#[derive(Clone)]
pub struct PlanController {
    plan: ExecutionPlan,
    schedule: Schedule,
    config: PlantConfig,
    com_model: WholeBodyCom,
    controller: BalanceController,
    options: SimOptions,
    posture: Posture,
    b: f64,
    fell_at: Option<f64>,
    commands: [LimbCommand; NUM_LIMBS],
    retimer: Retimer,
    calibration: Calibration,
}

impl PlanController {
    /// The controller of `plan` with `options` (the schedule, gains with the robot's b and
    /// Δt = `options.dt`, joint limits of the robot file, the starting posture of
    /// [`initial_posture`] as the free limbs' posture reference).
    pub fn new(plan: ExecutionPlan, options: SimOptions) -> Result<Self, SimError> {
        options.validate()?;
        let robot = &plan.scenario.robot;
        let config = plant_config(robot);
        let schedule = Schedule::new(&plan, options.schedule);
        let posture = initial_posture(&config, &schedule, &plan.scenario.x0)?;
        let mut gains = options.gains;
        gains.b = robot.time_constant();
        gains.dt = options.dt;
        let mut controller = BalanceController::new(&config, gains)?;
        controller.set_posture_reference(&posture.q);
        let mut lower = [f64::NEG_INFINITY; NUM_JOINTS];
        let mut upper = [f64::INFINITY; NUM_JOINTS];
        for limb in Limb::ALL {
            let p = robot.limb(limb);
            let base = JOINTS_PER_LIMB * limb.index();
            lower[base..base + 3].copy_from_slice(&p.q_min);
            upper[base..base + 3].copy_from_slice(&p.q_max);
        }
        controller.set_joint_limits(&lower, &upper)?;
        let commands = Limb::ALL.map(|limb| schedule.command(limb, 0.0));
        let b = robot.time_constant();
        let gate_list = if options.retime.enabled {
            gates(&plan, &schedule, &gains, &options.retime, &options.schedule)
        } else {
            Vec::new()
        };
        let retimer = Retimer::new(options.retime, gate_list);
        Ok(Self {
            com_model: WholeBodyCom::new(&config),
            plan,
            schedule,
            config,
            controller,
            options,
            posture,
            b,
            fell_at: None,
            commands,
            retimer,
            calibration: Calibration::default(),
        })
    }

    /// The plan.
    pub fn plan(&self) -> &ExecutionPlan {
        &self.plan
    }

    /// The schedule of every limb.
    pub fn schedule(&self) -> &Schedule {
        &self.schedule
    }

    /// The robot model (the plant configuration of [`plant_config`]).
    pub fn config(&self) -> &PlantConfig {
        &self.config
    }

    /// The whole-body CoM model of the robot.
    pub fn com_model(&self) -> &WholeBodyCom {
        &self.com_model
    }

    /// The options.
    pub fn options(&self) -> &SimOptions {
        &self.options
    }

    /// The posture the robot starts from, at rest: base pose (torso frame) and joint positions.
    pub fn initial_posture(&self) -> &Posture {
        &self.posture
    }

    /// The whole-body balance controller.
    pub fn controller(&self) -> &BalanceController {
        &self.controller
    }

    /// The limb commands of the schedule at the last tick (at t = 0 before the first).
    pub fn commands(&self) -> &[LimbCommand; NUM_LIMBS] {
        &self.commands
    }

    /// The plan's clock (re-timing at the lift-offs, [`Retimer`]).
    pub fn retimer(&self) -> &Retimer {
        &self.retimer
    }

    /// The standing calibration's state ([`crate::CalibrationOptions`]; its result once solved).
    pub fn calibration(&self) -> &Calibration {
        &self.calibration
    }

    /// Plan time at which a tick first found the robot fallen, if one did.
    pub fn fell_at(&self) -> Option<f64> {
        self.fell_at
    }

    /// A copy of what carries over to the next tick.
    pub fn memory(&self) -> ControllerMemory {
        ControllerMemory {
            data: self.controller.data().clone(),
            fell_at: self.fell_at,
            retimer: self.retimer.snapshot(),
            calibration: self.calibration,
        }
    }

    /// Copies what carries over to the next tick into `memory` (a [`Self::memory`] of this
    /// controller or of a clone of it), reusing its storage: allocates nothing.
    pub fn memory_into(&self, memory: &mut ControllerMemory) {
        memory.data.clone_from(self.controller.data());
        memory.fell_at = self.fell_at;
        memory.retimer.restore_from(&self.retimer);
        memory.calibration = self.calibration;
    }

    /// Goes back to a [`Self::memory`] of this controller: the next tick is then the one that
    /// followed the copy. Allocates nothing.
    pub fn restore(&mut self, memory: &ControllerMemory) {
        self.controller.restore_data(&memory.data);
        self.fell_at = memory.fell_at;
        self.retimer.restore_from(&memory.retimer);
        self.calibration = memory.calibration;
    }

    /// One tick at plan time `t` (s) on the measured state `m`: the joint torques τ (N·m; N for
    /// each `d`), and the controller's part of `sample` (time, stance, references, measured CoM,
    /// DCM, base, torso, joints, τ, commanded wrenches, |w_div|, planned contacts); the
    /// simulator's measurements in it (contact wrenches, normal forces, measured contacts,
    /// end-effector points, VRP) are left as they are.
    ///
    /// From the tick after a fall (torso tilt above `fall_tilt` or CoM farther than
    /// `fall_com_error` from x_d) on, the controller runs its safe fallback (joint
    /// spring-dampers about the posture measured then). A non-finite measured state or torque
    /// is [`SimError::NonFinite`]. Allocates nothing.
    pub fn tick(
        &mut self,
        t: f64,
        m: &MeasuredState,
        sample: &mut Sample,
    ) -> Result<[f64; NUM_JOINTS], SimError> {
        if let Some(what) = non_finite_measurement(m) {
            return Err(SimError::NonFinite { t, what });
        }
        let state = RobotState::from_measured(&self.com_model, m);
        if !(state.com.iter().chain(state.com_velocity.iter())).all(|v| v.is_finite()) {
            return Err(SimError::NonFinite { t, what: "CoM" });
        }
        if self.fell_at.is_some() && !self.controller.in_fallback() {
            self.controller.enter_fallback(&state.q)?;
        }
        let plan = &self.plan;
        // With the standing calibration (crate::calibration) the plan's clock starts its
        // duration later; before that the reference is x_d(0) at rest and the torso bows.
        let calibration = self.options.calibration;
        let clock = calibration.clocked(t, &self.retimer, self.b, plan);
        let (t_plan, calibrating) = (clock.t_plan, clock.calibrating);
        let (tau, reference) = (clock.tau, clock.state);
        if calibrating {
            // Upright again (the identity) from 3.6 s on, so the plan's ticks keep it.
            self.controller
                .set_torso_reference(Calibration::torso_reference(t, calibration.tilt));
        }
        // While the clock waits, the DCM error decays at K_hold instead of K_ξ.
        let boost = self
            .retimer
            .recovery_gain(self.controller.model().gains.k_xi.x, self.b);
        self.controller.set_recovery_gain(boost);
        let s = sample;
        for limb in Limb::ALL {
            let l = limb.index();
            let command = self.schedule.command(limb, tau);
            self.controller.set_limb_task(l, command.task)?;
            s.planned_contact[l] = command.holding;
            self.commands[l] = command;
        }
        let tau_cmd = *self
            .controller
            .tick(&state, &ComReference::from_dcm_state(&reference));
        s.t = t;
        s.plan_time = tau;
        s.stance = self.plan.stance_at(tau.min(self.plan.total));
        s.com_ref = reference.com;
        s.com_vel_ref = reference.com_vel;
        s.com_acc_ref = reference.com_acc;
        s.com = state.com;
        s.com_vel = state.com_velocity;
        if calibrating {
            let axis = state.base.rotation * Vector3::z();
            let measured = self.controller.com_offset_estimate().measured;
            if let Some(z) = self.calibration.tick(t, measured, &axis) {
                self.controller.set_vertical_com_offset(z);
            }
        }
        let estimate = *self.controller.com_offset_estimate();
        s.com_offset_estimate = estimate.offset;
        s.com_shift = estimate.shift;
        s.com_true = state.com;
        s.force_estimate = self.controller.disturbance_estimate();
        s.dcm_ref = reference.dcm;
        s.dcm = state.com + self.b * state.com_velocity; // (1)
        s.vrp_ref = reference.vrp;
        s.base_position = state.base.translation.vector;
        s.torso = state.base.rotation;
        s.torso_tilt = (state.base.rotation * Vector3::z())
            .z
            .clamp(-1.0, 1.0)
            .acos();
        s.q = state.q;
        s.tau = tau_cmd;
        for l in 0..NUM_LIMBS {
            // Zero for limbs that do not support (the controller commands only QP contacts).
            s.wrench_cmd[l] = self.controller.commanded_limb_wrench(l);
        }
        s.w_div = self
            .controller
            .last_solution()
            .map_or(0.0, |sol| sol.w_div_norm());
        if self.fell_at.is_none() && self.options.finds_fallen(s) {
            self.fell_at = Some(t);
        }
        if self.fell_at.is_none() && !calibrating {
            // The measured DCM against the re-timed one, as the DCM law sees it: the model CoM
            // plus the reference shift of the CoM-offset estimate.
            let xi = state.com
                + estimate.shift
                + self.b * (state.com_velocity + estimate.shift_velocity);
            self.retimer
                .advance(t_plan, &(xi - reference.dcm), self.options.dt);
        }
        if tau_cmd.iter().any(|v| !v.is_finite()) {
            return Err(SimError::NonFinite {
                t,
                what: "joint torque command",
            });
        }
        Ok(tau_cmd)
    }
}

/// Which part of a measured state is not finite, if any.
fn non_finite_measurement(s: &MeasuredState) -> Option<&'static str> {
    let finite = |v: &[f64]| v.iter().all(|x| x.is_finite());
    if !(finite(s.base.translation.vector.as_slice()) && finite(s.base.rotation.coords.as_slice()))
    {
        Some("base pose")
    } else if !(finite(s.base_linear_velocity.as_slice())
        && finite(s.base_angular_velocity.as_slice()))
    {
        Some("base twist")
    } else if !(finite(&s.q) && finite(&s.q_dot)) {
        Some("joint state")
    } else {
        None
    }
}
