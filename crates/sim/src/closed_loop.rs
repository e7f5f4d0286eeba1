//! The closed loop: at each t_k = k Δt the schedule gives every limb its task, the balance
//! controller computes joint torques from the measured state and the reference CoM of the plan,
//! and the plant advances by Δt under them.

use mcdcm_control::{BalanceController, BalanceGains, ComReference, RobotState};
use mcdcm_plant::{JOINTS_PER_LIMB, NUM_JOINTS, NUM_LIMBS, Plant, PlantConfig};
use mcdcm_robot::{Limb, RobotModel};
use nalgebra::{Vector3, Vector6};

use crate::environment::plant_environment;
use crate::error::SimError;
use crate::initial::place_robot;
use crate::metrics::{Metrics, Summary};
use crate::plan::ExecutionPlan;
use crate::push::Push;
use crate::sample::Sample;
use crate::schedule::{Schedule, ScheduleOptions};

/// K_ξ of the closed loop on the built-in plant (1/s): the paper's 0.3 1/s (Sec. VI).
///
/// It used to be 2 1/s because step_over fell with 0.3 (at 2.22 s, then at 3.20 s once plans
/// started at rest). The causes, measured in `trajectory.csv` (the sum of the measured contact
/// forces against the commanded ones and against the DCM law's force): (1) in σ2–σ5 the
/// contacts exerted 2–3.5 N less than commanded in x and y (the supporting limbs' inertia
/// as the swing leg moves the torso, and the soft contacts), a force the DCM law only answers
/// with a steady error b d / (m K_ξ) ≈ 4 cm at 0.3 1/s — the controller's force-disturbance
/// observer ([`BalanceGains::observer_rate`]) now estimates it from the CoM momentum and
/// cancels it; (2) σ3's VRP lies where, with the controller's conservative CoP boxes, the hand
/// may carry only 20–26 N, so a few mm of DCM error toward the swing side drove the foot's CoP to
/// its edge and the QP gave up the CoM force (the hand fell from 50 N to its f_z,min = 20 N and
/// the DCM ran away); with the observer the error stays below that; (3) the hand crept on the
/// table (19–30 mm) under tangential forces of 10–15 N at 50 N normal force: the hands now use
/// 0.6 of the feet's friction in the QP ([`BalanceGains::hand_friction_scale`]).
pub const DEFAULT_K_XI: f64 = 0.3;

/// Options of a closed-loop run. SI units.
#[derive(Debug, Clone, PartialEq)]
pub struct SimOptions {
    /// Control period and plant step Δt (s).
    pub dt: f64,
    /// Time simulated after the plan ends (s).
    pub settle_time: f64,
    /// Controller gains; `b` is replaced by the scenario robot's time constant.
    pub gains: BalanceGains,
    /// Approach, retreat and force ramps.
    pub schedule: ScheduleOptions,
    /// The robot counts as fallen when its torso tilts more than this (rad).
    pub fall_tilt: f64,
    /// … or when its CoM is farther than this from the reference (m).
    pub fall_com_error: f64,
    /// Normal force above which an end effector counts as in contact (N).
    pub contact_threshold: f64,
    /// A push on the torso during the run; none by default.
    pub push: Option<Push>,
}

impl Default for SimOptions {
    /// 1 kHz, 1 s of settling, the default gains with K_ξ = [`DEFAULT_K_XI`], the default
    /// schedule, falls at 30° tilt or 0.3 m CoM error, contact at 10 N.
    fn default() -> Self {
        Self {
            dt: 1e-3,
            settle_time: 1.0,
            gains: BalanceGains::with_k_xi(DEFAULT_K_XI),
            schedule: ScheduleOptions::default(),
            fall_tilt: 30f64.to_radians(),
            fall_com_error: 0.3,
            contact_threshold: 10.0,
            push: None,
        }
    }
}

impl SimOptions {
    fn validate(&self) -> Result<(), SimError> {
        if let Some(push) = &self.push {
            push.validate()?;
        }
        let check = |name, value: f64, ok: bool, reason| {
            if ok && value.is_finite() {
                Ok(())
            } else {
                Err(SimError::Option {
                    name,
                    value,
                    reason,
                })
            }
        };
        check(
            "dt",
            self.dt,
            self.dt > 0.0 && self.dt <= 0.01,
            "must be in (0, 0.01] s",
        )?;
        check(
            "settle_time",
            self.settle_time,
            self.settle_time >= 0.0,
            "must be ≥ 0 s",
        )?;
        check(
            "fall_tilt",
            self.fall_tilt,
            self.fall_tilt > 0.0,
            "must be > 0 rad",
        )?;
        check(
            "fall_com_error",
            self.fall_com_error,
            self.fall_com_error > 0.0,
            "must be > 0 m",
        )?;
        check(
            "contact_threshold",
            self.contact_threshold,
            self.contact_threshold > 0.0,
            "must be > 0 N",
        )?;
        let s = &self.schedule;
        check("standoff", s.standoff, s.standoff >= 0.0, "must be ≥ 0 m")?;
        check(
            "approach_time",
            s.approach_time,
            s.approach_time > 0.0,
            "must be > 0 s",
        )?;
        check(
            "retreat_time",
            s.retreat_time,
            s.retreat_time > 0.0,
            "must be > 0 s",
        )?;
        check(
            "force_ramp_time",
            s.force_ramp_time,
            s.force_ramp_time >= 0.0,
            "must be ≥ 0 s",
        )
    }
}

/// The plant the closed loop simulates for `robot`: the TORO of [`PlantConfig::toro`] with the
/// robot file's mass and gravity.
pub fn plant_config(robot: &RobotModel) -> PlantConfig {
    let mut config = PlantConfig::toro();
    config.total_mass = robot.mass;
    config.gravity = robot.gravity;
    config
}

/// A plan executed on the rapier plant. A clone is a checkpoint: it continues bit-identically
/// to the original (the rapier world is cloned with its contact and solver state).
#[derive(Clone)]
pub struct ClosedLoop {
    plan: ExecutionPlan,
    schedule: Schedule,
    plant: Plant,
    controller: BalanceController,
    options: SimOptions,
    b: f64,
    mass: f64,
    gravity: f64,
    k: u64,
    last_tick: u64,
    sample: Sample,
    metrics: Metrics,
    fz_max: [f64; NUM_LIMBS],
    plant_seconds: f64,
}

impl ClosedLoop {
    /// Builds the plant with the scenario's environment, puts the robot at its starting posture
    /// (CoM at x₀, at rest), and sets up the controller.
    pub fn new(plan: ExecutionPlan, options: SimOptions) -> Result<Self, SimError> {
        options.validate()?;
        let robot = &plan.scenario.robot;
        let config = plant_config(robot);
        let env = plant_environment(&plan.scenario.environment)?;
        let mut plant = Plant::new(&config, &env)?;
        let schedule = Schedule::new(&plan, options.schedule);
        let posture = place_robot(&mut plant, &config, &schedule, &plan.scenario.x0)?;
        let mut gains = options.gains;
        gains.b = robot.time_constant();
        gains.dt = options.dt;
        let mut controller = BalanceController::new(&config, gains)?;
        controller.set_posture_reference(&posture.q);
        let mut lower = [f64::NEG_INFINITY; NUM_JOINTS];
        let mut upper = [f64::INFINITY; NUM_JOINTS];
        let mut fz_max = [0.0; NUM_LIMBS];
        for limb in Limb::ALL {
            let p = robot.limb(limb);
            let base = JOINTS_PER_LIMB * limb.index();
            lower[base..base + 3].copy_from_slice(&p.q_min);
            upper[base..base + 3].copy_from_slice(&p.q_max);
            fz_max[limb.index()] = p.fz_max;
        }
        controller.set_joint_limits(&lower, &upper)?;
        let mut initial = [false; NUM_LIMBS];
        for limb in Limb::ALL {
            initial[limb.index()] = schedule.command(limb, 0.0).holding;
        }
        let b = robot.time_constant();
        let (mass, gravity) = (robot.mass, robot.gravity);
        let last_tick = ((plan.total + options.settle_time) / options.dt).round() as u64;
        Ok(Self {
            plan,
            schedule,
            plant,
            controller,
            options,
            b,
            mass,
            gravity,
            k: 0,
            last_tick,
            sample: Sample::default(),
            metrics: Metrics::new(initial),
            fz_max,
            plant_seconds: 0.0,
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

    /// The simulated robot.
    pub fn plant(&self) -> &Plant {
        &self.plant
    }

    /// The simulated robot, to push it or read more of it.
    pub fn plant_mut(&mut self) -> &mut Plant {
        &mut self.plant
    }

    /// The options.
    pub fn options(&self) -> &SimOptions {
        &self.options
    }

    /// Time of the next tick t_k = k Δt (s).
    pub fn time(&self) -> f64 {
        self.k as f64 * self.options.dt
    }

    /// Ticks run so far.
    pub fn ticks(&self) -> u64 {
        self.k
    }

    /// Number of ticks a full run takes: until `settle_time` after the plan's end.
    pub fn total_ticks(&self) -> u64 {
        self.last_tick
    }

    /// Whether the run is over: all ticks done, or the robot fell.
    pub fn finished(&self) -> bool {
        self.k >= self.last_tick || self.metrics.fallen()
    }

    /// Wall-clock time spent in the plant's steps so far (s); the rest of a tick is the
    /// controller, the schedule and the metrics.
    pub fn plant_seconds(&self) -> f64 {
        self.plant_seconds
    }

    /// Whether the robot fell.
    pub fn fallen(&self) -> bool {
        self.metrics.fallen()
    }

    /// The record of the last tick.
    pub fn last_sample(&self) -> &Sample {
        &self.sample
    }

    /// One tick at t_k: read the plant, set the limbs' tasks, run the controller, step the
    /// plant by Δt. Returns the record of t_k. Ticks past the end or after a fall still run
    /// (the plan's last stance stays active); [`Self::finished`] says when a run is over.
    ///
    /// From the tick after a fall on, the controller runs its safe fallback
    /// ([`BalanceController::enter_fallback`]): every joint a spring-damper about the posture
    /// measured at that tick, no balance task, so the commands stay finite and the robot comes
    /// to rest wherever it fell. A non-finite measured state or command is
    /// [`SimError::NonFinite`] (and the plant is not stepped), never a NaN in a sample.
    pub fn step(&mut self) -> Result<&Sample, SimError> {
        let t = self.time();
        let state = RobotState::from_plant(&self.plant);
        if let Some(what) = non_finite_state(&state) {
            return Err(SimError::NonFinite { t, what });
        }
        if self.metrics.fallen() && !self.controller.in_fallback() {
            self.controller.enter_fallback(&state.q)?;
        }
        let reference = self.plan.trajectory.eval(t);
        let mut normals = [None; NUM_LIMBS];
        let mut clearance: Option<f64> = None;
        let s = &mut self.sample;
        for limb in Limb::ALL {
            let l = limb.index();
            let command = self.schedule.command(limb, t);
            self.controller.set_limb_task(l, command.task)?;
            s.planned_contact[l] = command.holding;
            normals[l] = command.contact_normal;
            if command.swinging
                && let Some((d, _)) = self.plant.end_effector_clearance(l)
            {
                clearance = Some(clearance.map_or(d, |c: f64| c.min(d)));
            }
            let w = self.plant.contact_wrench(l);
            s.wrench[l] = Vector6::new(
                w.force.x, w.force.y, w.force.z, w.torque.x, w.torque.y, w.torque.z,
            );
            s.normal_force[l] = w.normal_force;
            s.measured_contact[l] = w.normal_force > self.options.contact_threshold;
            s.ee_position[l] = self.plant.end_effector_pose(l).translation.vector;
        }
        let tau = *self
            .controller
            .tick(&state, &ComReference::from_dcm_state(&reference));
        s.t = t;
        s.stance = self.plan.stance_at(t.min(self.plan.total));
        s.com_ref = reference.com;
        s.com_vel_ref = reference.com_vel;
        s.com_acc_ref = reference.com_acc;
        s.com = state.com;
        s.com_vel = state.com_velocity;
        s.dcm_ref = reference.dcm;
        s.dcm = state.com + self.b * state.com_velocity; // (1)
        s.vrp_ref = reference.vrp;
        let total_force: Vector3<f64> = s
            .wrench
            .iter()
            .map(|w| w.fixed_rows::<3>(0).into_owned())
            .sum();
        let com_acc = total_force / self.mass - Vector3::new(0.0, 0.0, self.gravity);
        s.vrp = state.com - self.b * self.b * com_acc;
        s.base_position = state.base.translation.vector;
        s.torso = state.base.rotation;
        s.torso_tilt = (state.base.rotation * Vector3::z())
            .z
            .clamp(-1.0, 1.0)
            .acos();
        s.q = state.q;
        s.tau = tau;
        for l in 0..NUM_LIMBS {
            // Zero for limbs that do not support (the controller commands only QP contacts).
            s.wrench_cmd[l] = self.controller.commanded_limb_wrench(l);
        }
        s.w_div = self
            .controller
            .last_solution()
            .map_or(0.0, |sol| sol.w_div_norm());
        self.metrics.add(s, &normals, &self.fz_max, clearance);
        if !self.metrics.fallen()
            && (s.torso_tilt > self.options.fall_tilt
                || (s.com - s.com_ref).norm() > self.options.fall_com_error)
        {
            self.metrics.fell(t);
        }
        if tau.iter().any(|v| !v.is_finite()) {
            return Err(SimError::NonFinite {
                t,
                what: "joint torque command",
            });
        }
        if let Some(push) = &self.options.push {
            self.plant.set_base_external_force(push.force_at(t));
        }
        let start = std::time::Instant::now();
        self.plant.step(&tau, self.options.dt)?;
        self.plant_seconds += start.elapsed().as_secs_f64();
        self.k += 1;
        Ok(&self.sample)
    }

    /// The metrics of the run so far; `wall_s` is the wall-clock time it took (s).
    pub fn summary(&self, wall_s: f64) -> Summary {
        self.metrics.summary(
            &self.plan.scenario.name,
            self.plan.seed,
            &self.schedule,
            self.options.dt,
            self.plan.total,
            wall_s,
            self.options.contact_threshold,
        )
    }
}

/// Which part of a measured state is not finite, if any.
fn non_finite_state(s: &RobotState) -> Option<&'static str> {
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
    } else if !(finite(s.com.as_slice()) && finite(s.com_velocity.as_slice())) {
        Some("CoM")
    } else {
        None
    }
}
