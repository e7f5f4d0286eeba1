//! The controller half of a plan on a URDF robot: at t_k it maps the measured state (base pose
//! and twist, joint positions and velocities, [`TreeMeasured`]) to joint torques — the
//! schedule's limb tasks, the plan's CoM reference on the re-timed clock, the tree balance
//! controller ([`TreeBalanceController`]), fall detection and, after a fall, the fallback. It
//! reads nothing from a simulator: [`crate::TreePlanLoop`] is this plus the robot's rapier
//! multibody, and the robot FMU (`fmu/robot/`) is this alone on an external simulator's state.

use mcdcm_control::{
    ComReference, TreeBalanceController, TreeControllerMemory, TreeJointGains, TreeMeasured,
    TreeRobot,
};
use mcdcm_plant::NUM_LIMBS;
use mcdcm_robot::Limb;
use mcdcm_urdf::UrdfRobot;
use nalgebra::{Isometry3, Vector3};

use crate::calibration::Calibration;
use crate::closed_loop::SimOptions;
use crate::error::SimError;
use crate::plan::ExecutionPlan;
use crate::retime::{Retimer, gates};
use crate::sample::Sample;
use crate::schedule::{LimbCommand, Schedule};
use crate::tree_initial::tree_initial_posture;
use crate::tree_run::tree_gains;

/// What a [`TreePlanController`] carries from tick to tick: the balance controller's memory,
/// the plan's clock and when the robot was found fallen.
#[derive(Debug, Clone)]
pub struct TreePlanMemory {
    controller: TreeControllerMemory,
    fell_at: Option<f64>,
    retimer: Retimer,
    calibration: Calibration,
}

/// The plan's controller for a URDF robot on a measured state. A clone continues
/// bit-identically.
#[derive(Clone)]
pub struct TreePlanController {
    plan: ExecutionPlan,
    schedule: Schedule,
    options: SimOptions,
    controller: TreeBalanceController,
    base0: Isometry3<f64>,
    q0: Vec<f64>,
    tau: Vec<f64>,
    retimer: Retimer,
    commands: [LimbCommand; NUM_LIMBS],
    fell_at: Option<f64>,
    b: f64,
    calibration: Calibration,
}

impl TreePlanController {
    /// The controller of `plan` on `robot` (its description; the plan's robot model is the one
    /// derived from it) with `options`: the gains adapted to the tree ([`tree_gains`]), the
    /// starting posture of [`tree_initial_posture`] as the posture reference.
    pub fn new(
        plan: ExecutionPlan,
        options: SimOptions,
        robot: &UrdfRobot,
    ) -> Result<Self, SimError> {
        options.validate()?;
        let schedule = Schedule::new(&plan, options.schedule);
        let (base0, q0) = tree_initial_posture(robot, &schedule, &plan.scenario.x0)?;
        let b = plan.scenario.robot.time_constant();
        let gains = tree_gains(robot, options.gains, b, options.dt);
        let mut controller = TreeBalanceController::new(
            TreeRobot::from_urdf(robot),
            gains,
            TreeJointGains::default(),
        )?;
        controller.set_posture_reference(&q0)?;
        let commands = Limb::ALL.map(|limb| schedule.command(limb, 0.0));
        let gate_list = if options.retime.enabled {
            gates(&plan, &schedule, &gains, &options.retime, &options.schedule)
        } else {
            Vec::new()
        };
        let retimer = Retimer::new(options.retime, gate_list);
        Ok(Self {
            tau: vec![0.0; q0.len()],
            plan,
            schedule,
            options,
            controller,
            base0,
            q0,
            retimer,
            commands,
            fell_at: None,
            b,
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

    /// The options.
    pub fn options(&self) -> &SimOptions {
        &self.options
    }

    /// The pose of the base and the joint positions (rad, m; tree order) the robot starts
    /// from, at rest.
    pub fn initial_posture(&self) -> (&Isometry3<f64>, &[f64]) {
        (&self.base0, &self.q0)
    }

    /// The tree balance controller.
    pub fn controller(&self) -> &TreeBalanceController {
        &self.controller
    }

    /// The limb commands of the schedule at the last tick (at t = 0 before the first).
    pub fn commands(&self) -> &[LimbCommand; NUM_LIMBS] {
        &self.commands
    }

    /// The plan's clock.
    pub fn retimer(&self) -> &Retimer {
        &self.retimer
    }

    /// The DCM time constant b of the plan's robot model (s).
    pub fn time_constant(&self) -> f64 {
        self.b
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
    pub fn memory(&self) -> TreePlanMemory {
        TreePlanMemory {
            controller: self.controller.memory(),
            fell_at: self.fell_at,
            retimer: self.retimer.snapshot(),
            calibration: self.calibration,
        }
    }

    /// Copies what carries over to the next tick into `memory` (a [`Self::memory`] of this
    /// controller or of a clone of it), reusing its storage: allocates nothing.
    pub fn memory_into(&self, memory: &mut TreePlanMemory) {
        self.controller.memory_into(&mut memory.controller);
        memory.fell_at = self.fell_at;
        memory.retimer.restore_from(&self.retimer);
        memory.calibration = self.calibration;
    }

    /// Goes back to a [`Self::memory`] of this controller: the next tick is then the one that
    /// followed the copy. Allocates nothing.
    pub fn restore(&mut self, memory: &TreePlanMemory) {
        self.controller.restore(&memory.controller);
        self.fell_at = memory.fell_at;
        self.retimer.restore_from(&memory.retimer);
        self.calibration = memory.calibration;
    }

    /// The torques of the last tick (N·m; N for prismatic joints), tree order.
    pub fn torques(&self) -> &[f64] {
        &self.tau
    }

    /// One tick at time `t` (s) on the measured state `m`: the joint torques (tree order), and
    /// the controller's part of `sample` (time, stance, references, the model CoM and DCM,
    /// estimates, base, torso, commanded wrenches, |w_div|, planned contacts). The plant's
    /// measurements in it (contact wrenches and points, the true CoM, the measured VRP) are
    /// left as they are. From the tick after a fall on, the controller runs its fallback. A
    /// non-finite measured state or torque is [`SimError::NonFinite`]. Allocates nothing.
    pub fn tick(
        &mut self,
        t: f64,
        m: &TreeMeasured,
        sample: &mut Sample,
    ) -> Result<&[f64], SimError> {
        let finite = m.q.iter().chain(&m.q_dot).all(|v| v.is_finite())
            && m.base.translation.vector.iter().all(|v| v.is_finite())
            && m.base.rotation.coords.iter().all(|v| v.is_finite())
            && m.base_linear_velocity.iter().all(|v| v.is_finite())
            && m.base_angular_velocity.iter().all(|v| v.is_finite());
        if !finite {
            return Err(SimError::NonFinite {
                t,
                what: "measured state",
            });
        }
        if self.fell_at.is_some() && !self.controller.in_fallback() {
            self.controller.enter_fallback(&m.q)?;
        }
        let plan = &self.plan;
        // With the standing calibration (crate::calibration) the plan's clock starts its
        // duration later; before that the reference is x_d(0) at rest and the torso bows.
        let calibration = self.options.calibration;
        let clock = calibration.clocked(t, &self.retimer, self.b, plan);
        let (t_plan, calibrating) = (clock.t_plan, clock.calibrating);
        let (tau_plan, reference) = (clock.tau, clock.state);
        if calibrating {
            // Upright again from 3.6 s on, so the plan's ticks keep it.
            let upright = self.controller.robot().upright;
            self.controller
                .set_torso_reference(Calibration::torso_reference(t, calibration.tilt) * upright);
        }
        let boost = self
            .retimer
            .recovery_gain(self.controller.gains().k_xi.x, self.b);
        self.controller.set_recovery_gain(boost);
        let s = sample;
        for limb in Limb::ALL {
            let l = limb.index();
            let command = self.schedule.command(limb, tau_plan);
            self.controller.set_limb_task(l, command.task)?;
            s.planned_contact[l] = command.holding;
            self.commands[l] = command;
        }
        let tau = self
            .controller
            .tick(m, &ComReference::from_dcm_state(&reference));
        self.tau.copy_from_slice(tau);
        if self.tau.iter().any(|v| !v.is_finite()) {
            return Err(SimError::NonFinite {
                t,
                what: "joint torque command",
            });
        }
        if calibrating {
            // The base link's axis that is vertical when upright.
            let axis = m.base.rotation * self.controller.robot().upright.inverse() * Vector3::z();
            let measured = self.controller.com_offset_estimate().measured;
            if let Some(z) = self.calibration.tick(t, measured, &axis) {
                self.controller.set_vertical_com_offset(z);
            }
        }
        let c = &self.controller;
        let (com, com_vel) = (c.com(), c.com_velocity());
        let estimate = *c.com_offset_estimate();
        s.t = t;
        s.plan_time = tau_plan;
        s.stance = self.plan.stance_at(tau_plan.min(self.plan.total));
        s.com_ref = reference.com;
        s.com_vel_ref = reference.com_vel;
        s.com_acc_ref = reference.com_acc;
        s.com = com;
        s.com_vel = com_vel;
        s.com_offset_estimate = estimate.offset;
        s.com_shift = estimate.shift;
        s.force_estimate = c.disturbance_estimate();
        s.dcm_ref = reference.dcm;
        s.dcm = com + self.b * com_vel; // (1)
        s.vrp_ref = reference.vrp;
        s.base_position = m.base.translation.vector;
        s.torso = m.base.rotation;
        s.torso_tilt = (m.base.rotation * c.robot().upright.inverse() * Vector3::z())
            .z
            .clamp(-1.0, 1.0)
            .acos();
        for l in 0..NUM_LIMBS {
            s.wrench_cmd[l] = c.commanded_limb_wrench(l);
        }
        s.w_div = c.last_solution().map_or(0.0, |sol| sol.w_div_norm());
        if self.fell_at.is_none() && self.options.finds_fallen(s) {
            self.fell_at = Some(t);
        }
        if self.fell_at.is_none() && !calibrating {
            let xi = com + estimate.shift + self.b * (com_vel + estimate.shift_velocity);
            self.retimer
                .advance(t_plan, &(xi - reference.dcm), self.options.dt);
        }
        Ok(&self.tau)
    }
}
