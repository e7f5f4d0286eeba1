//! The closed loop: at each t_k = k Δt the schedule gives every limb its task, the balance
//! controller computes joint torques from the measured state and the reference CoM of the plan,
//! and the plant advances by Δt under them.

use mcdcm_control::{BalanceGains, MeasuredState, WholeBodyCom};
use mcdcm_plant::{ModelError, NUM_LIMBS, Plant, PlantConfig};
use mcdcm_robot::{Limb, RobotModel};
use nalgebra::Vector3;

use crate::calibration::CalibrationOptions;
use crate::environment::plant_environment;
use crate::error::SimError;
use crate::metrics::{Metrics, PushRecord, RetimingSummary, Summary};
use crate::plan::ExecutionPlan;
use crate::plan_controller::PlanController;
use crate::push::Push;
use crate::retime::RetimeOptions;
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
    /// How the simulated robot differs from the model the planner and the controller use
    /// (friction, mass scale, torso CoM offset); only the plant is built with it. None by
    /// default.
    pub model_error: ModelError,
    /// The plan's clock: whether and how it waits at a lift-off for the measured DCM
    /// ([`RetimeOptions`]; on by default).
    pub retime: RetimeOptions,
    /// The standing calibration before the plan ([`CalibrationOptions`]; off by default).
    pub calibration: CalibrationOptions,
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
            model_error: ModelError::default(),
            retime: RetimeOptions::default(),
            calibration: CalibrationOptions::default(),
        }
    }
}

impl SimOptions {
    /// Whether the controller's part of a tick's sample `s` finds the robot fallen: the torso
    /// tilted more than `fall_tilt`, or the CoM gravity is estimated to act on
    /// (x + δ̂) farther than `fall_com_error` from x_d.
    pub fn finds_fallen(&self, s: &Sample) -> bool {
        s.torso_tilt > self.fall_tilt
            || (s.com + s.com_offset_estimate - s.com_ref).norm() > self.fall_com_error
    }

    /// The last tick of a run of a plan of `plan_total` seconds before any re-timing delay:
    /// round((plan_total + settle_time + the calibration's duration) / Δt).
    pub(crate) fn last_tick(&self, plan_total: f64) -> u64 {
        ((plan_total + self.settle_time + self.calibration.duration()) / self.dt).round() as u64
    }

    pub(crate) fn validate(&self) -> Result<(), SimError> {
        if let Some(push) = &self.push {
            push.validate()?;
        }
        self.model_error.validate()?;
        self.calibration.validate()?;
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
        if let Some(push) = &self.push {
            push.validate_ticks(self.dt)?;
        }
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

/// A plan executed on the rapier plant: the controller half ([`PlanController`]) on the
/// plant's measured state, then the plant half — the measured contact wrenches, the metrics, the
/// push, one rapier step. A clone is a checkpoint: it continues bit-identically to the original
/// (the rapier world is cloned with its contact and solver state).
#[derive(Clone)]
pub struct ClosedLoop {
    control: PlanController,
    plant: Plant,
    b: f64,
    mass: f64,
    gravity: f64,
    k: u64,
    last_tick: u64,
    sample: Sample,
    metrics: Metrics,
    fz_max: [f64; NUM_LIMBS],
    plant_seconds: f64,
    /// A force on the torso set from outside for the next ticks (N, world frame).
    extra_force: Option<Vector3<f64>>,
    /// The plant's own mass distribution (with its model errors): its true CoM for the metrics.
    true_com: WholeBodyCom,
}

impl ClosedLoop {
    /// Builds the plant with the scenario's environment, puts the robot at its starting posture
    /// (CoM at x₀, at rest), and sets up the controller. The controller gets the nominal model
    /// ([`plant_config`]); the plant is that with [`SimOptions::model_error`].
    pub fn new(plan: ExecutionPlan, options: SimOptions) -> Result<Self, SimError> {
        options.validate()?;
        let env = plant_environment(&plan.scenario.environment)?;
        let model_error = options.model_error;
        let control = PlanController::new(plan, options)?;
        let plant_config = model_error.apply(control.config())?;
        let mut plant = Plant::new(&plant_config, &env)?;
        let true_com = WholeBodyCom::new(&plant_config);
        let posture = control.initial_posture();
        plant.set_configuration(&posture.base, &posture.q)?;
        let plan = control.plan();
        let robot = &plan.scenario.robot;
        let mut fz_max = [0.0; NUM_LIMBS];
        for limb in Limb::ALL {
            fz_max[limb.index()] = robot.limb(limb).fz_max;
        }
        let initial = control.commands().map(|c| c.holding);
        let (b, mass, gravity) = (robot.time_constant(), robot.mass, robot.gravity);
        let last_tick = control.options().last_tick(plan.total);
        Ok(Self {
            control,
            plant,
            b,
            mass,
            gravity,
            k: 0,
            last_tick,
            sample: Sample::default(),
            metrics: Metrics::new(initial),
            fz_max,
            plant_seconds: 0.0,
            true_com,
            extra_force: None,
        })
    }

    /// The plan.
    pub fn plan(&self) -> &ExecutionPlan {
        self.control.plan()
    }

    /// The schedule of every limb.
    pub fn schedule(&self) -> &Schedule {
        self.control.schedule()
    }

    /// The controller half of the loop.
    pub fn controller(&self) -> &PlanController {
        &self.control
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
        self.control.options()
    }

    /// Time of the next tick t_k = k Δt (s).
    pub fn time(&self) -> f64 {
        self.k as f64 * self.options().dt
    }

    /// Ticks run so far.
    pub fn ticks(&self) -> u64 {
        self.k
    }

    /// Number of ticks a full run takes: until `settle_time` after the plan's end, plus the
    /// delay of the re-timing so far ([`crate::Retimer::delay`]).
    pub fn total_ticks(&self) -> u64 {
        self.last_tick + (self.control.retimer().delay() / self.control.options().dt).ceil() as u64
    }

    /// Whether the run is over: all ticks done, or the robot fell.
    pub fn finished(&self) -> bool {
        self.k >= self.total_ticks() || self.metrics.fallen()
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

    /// The metrics of the ticks run so far.
    pub fn metrics(&self) -> &Metrics {
        &self.metrics
    }

    /// Sets a force on the torso's CoM (N, world frame) that every following tick applies over
    /// its step, added to [`SimOptions::push`] (`None`: none; the FMU's `push.*` inputs).
    pub fn set_external_force(&mut self, force: Option<Vector3<f64>>) {
        if force.is_none() && self.extra_force.is_some() {
            self.plant.set_base_external_force(Vector3::zeros());
        }
        self.extra_force = force;
    }

    /// The force set by [`Self::set_external_force`].
    pub fn external_force(&self) -> Option<Vector3<f64>> {
        self.extra_force
    }

    /// One tick at t_k: read the plant, run the controller half ([`PlanController::tick`]:
    /// the limbs' tasks, the balance controller, fall detection), record the plant's contact
    /// wrenches and the metrics, step the plant by Δt. Returns the record of t_k. Ticks past
    /// the end or after a fall still run (the plan's last stance stays active);
    /// [`Self::finished`] says when a run is over.
    ///
    /// From the tick after a fall on, the controller runs its safe fallback
    /// ([`BalanceController::enter_fallback`]): every joint a spring-damper about the posture
    /// measured at that tick, no balance task, so the commands stay finite and the robot comes
    /// to rest wherever it fell. A non-finite measured state or command is
    /// [`SimError::NonFinite`] (and the plant is not stepped), never a NaN in a sample.
    ///
    /// [`BalanceController::enter_fallback`]: mcdcm_control::BalanceController::enter_fallback
    pub fn step(&mut self) -> Result<&Sample, SimError> {
        let t = self.time();
        let measured = MeasuredState::from_plant(&self.plant);
        let s = &mut self.sample;
        for l in 0..NUM_LIMBS {
            let position = self.plant.end_effector_pose(l).translation.vector;
            let threshold = self.control.options().contact_threshold;
            s.set_measured_contact(l, &self.plant.contact_wrench(l), position, threshold);
        }
        let was_fallen = self.control.fell_at().is_some();
        let tau = self.control.tick(t, &measured, s)?;
        s.com_true = self.true_com.com(&measured).0;
        let mut normals = [None; NUM_LIMBS];
        let mut clearance: Option<f64> = None;
        for (l, command) in self.control.commands().iter().enumerate() {
            normals[l] = command.contact_normal;
            if command.swinging
                && let Some((d, _)) = self.plant.end_effector_clearance(l)
            {
                clearance = Some(clearance.map_or(d, |c: f64| c.min(d)));
            }
        }
        s.set_measured_vrp(self.b, self.mass, self.gravity);
        self.metrics.add(s, &normals, &self.fz_max, clearance);
        if !was_fallen && let Some(at) = self.control.fell_at() {
            self.metrics.fell(at);
        }
        let dt = self.control.options().dt;
        match (&self.control.options().push, self.extra_force) {
            (Some(push), None) => self
                .plant
                .set_base_external_force(push.force_on_tick(self.k, dt)),
            (Some(push), Some(f)) => self
                .plant
                .set_base_external_force(push.force_on_tick(self.k, dt) + f),
            (None, Some(f)) => self.plant.set_base_external_force(f),
            (None, None) => {}
        }
        let start = std::time::Instant::now();
        self.plant.step(&tau, self.control.options().dt)?;
        self.plant_seconds += start.elapsed().as_secs_f64();
        self.k += 1;
        Ok(&self.sample)
    }

    /// The metrics of the run so far; `wall_s` is the wall-clock time it took (s).
    pub fn summary(&self, wall_s: f64) -> Summary {
        let c = &self.control;
        run_summary(
            &self.metrics,
            c.plan(),
            c.schedule(),
            c.options(),
            c.retimer(),
            c.calibration(),
            wall_s,
        )
    }
}

/// summary.json of a run (TORO's loop or a tree's): `metrics` over `plan` and `schedule`, with
/// the run's perturbations (push, friction, mass scale, CoM offset of `options`), the
/// re-timing of `retimer` and what `calibration` found, the parts the metrics do not know;
/// `wall_s` the run's wall clock (s).
pub(crate) fn run_summary(
    metrics: &crate::Metrics,
    plan: &ExecutionPlan,
    schedule: &crate::Schedule,
    options: &SimOptions,
    retimer: &crate::Retimer,
    calibration: &crate::Calibration,
    wall_s: f64,
) -> Summary {
    let summary = metrics.summary(
        &plan.scenario.name,
        plan.seed,
        schedule,
        options.dt,
        plan.total,
        wall_s,
        options.contact_threshold,
    );
    let e = options.model_error;
    Summary {
        push: options.push.map(|p| PushRecord {
            start_s: p.start,
            force_n: p.force,
            duration_s: p.duration,
        }),
        friction: e.friction,
        mass_scale: e.mass_scale,
        com_offset_m: [e.com_offset.x, e.com_offset.y, e.com_offset.z],
        retiming: RetimingSummary::from_retimer(retimer),
        calibration: calibration.result().copied(),
        ..summary
    }
}
