//! One RobotDcm instance: the checked state machine of [`mcdcm_fmi2::state`] around a
//! [`TreePlanController`].
//!
//! **When the plan is made.** At fmi2ExitInitializationMode, or at the first getter of an
//! output in initialization mode: the `scenario` (with `scriptParams`) is loaded and planned on
//! the robot's derived model, which must weigh what the robot's tree weighs; the controller is
//! built with `K_xi` and `controlPeriod`. Changing a parameter in initialization mode builds
//! again at the next need. The plan depends on `scenario`, `scriptParams` and `seed` only and
//! is made again only when one of them changed, also across fmi2Reset (a sweep resets between
//! cases and plans once; the other parameters rebuild the controller and the internal tree
//! from it). An infeasible plan is an error naming its first failure.
//!
//! **Ticks.** Tick k runs at time k Δt from the start (Δt = `controlPeriod`) on the inputs set
//! at the communication point t_0 + k Δt, when an output is first read there or at the doStep
//! that leaves it; fmi2DoStep(t, Δt) commits it. Setting an input again at the same point
//! computes the tick again from the state the previous doStep committed, so only the inputs
//! present at doStep enter the future. A doStep's h must equal `controlPeriod` within 1e-9
//! relative and t be the current communication point. Inputs are checked when set (a NaN or
//! infinite value is fmi2Error naming the variable and changes nothing) and at the tick (the
//! base quaternion must be unit within [`QUATERNION_TOLERANCE`]).
//!
//! **`plant`.** With `joints` (3) the tick reads the `sensor.*` inputs; with `internal` (1, the
//! default, as MultiContactDcm's) it reads the robot's own rapier tree inside the FMU
//! (`mcdcm_sim::tree_plant`, started at `init.*`), which each doStep advances by
//! `controlPeriod` under the tick's torques: the loop of `mcdcm run --urdf-robot`, bit for bit
//! (`tests/the_fmu_tick_is_the_tree_loop.rs`); the `sensor.*` inputs are then not read. The
//! model error `plant.*` (`mcdcm_plant::ModelError::apply_to_tree`, its friction) builds the
//! internal tree, and the `push.*` set before a doStep pushes its base body over that step, as
//! `mcdcm run --urdf-robot --mass-scale … --push …` does; the controller is not told.
//!
//! **Errors** put the instance in the Error state (Reset or SetFMUstate lead on); a failing
//! call changes nothing before it fails, except an internal plant step that fails inside
//! fmi2DoStep (a non-finite state), which leaves the tick committed and the plant where it
//! failed.

use std::ffi::{CString, c_char};
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::Instant;

use mcdcm_control::{BalanceGains, TreeMeasured};
use mcdcm_fmi2::state::{ANY_BUT_FATAL, GETTERS, INIT, INST, SETTERS, STEP};
use mcdcm_fmi2::{Guarded, Model, State, Status};
use mcdcm_plant::{ModelError, TreePlant, TreeWorldSettings};
use mcdcm_robot::Limb;
use mcdcm_sim::{
    ExecutionPlan, Metrics, Sample, SimOptions, TreePlanController, TreePlanMemory,
    TreeTickAccount, measure, plant_environment, tree_plant,
};
use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion, Vector3};

use crate::logger::{Category, Logger};
use crate::model_description::MODEL_IDENTIFIER;
use crate::robot::{RobotInfo, from_resources};
use crate::snapshot::Snapshot;
use crate::variables::{
    DEFAULT_CONTROL_PERIOD, DEFAULT_K_XI, DEFAULT_SEED, Layout, MAX_PUSH, METRICS_NAMES,
    PLANT_INTERNAL, PLANT_ITEMS, Slot, VECTORS, Var, VarType,
};

pub use mcdcm_fmi2::clock::Clock;
use mcdcm_fmi2::clock::TIME_EPS;

/// Largest |‖q‖ − 1| accepted for `sensor.base.q` (−).
pub const QUATERNION_TOLERANCE: f64 = 1e-6;

/// Largest `controlPeriod` accepted (s).
pub const MAX_CONTROL_PERIOD: f64 = 0.01;

type Res = Result<Status, String>;

/// The parameter values.
#[derive(Debug, Clone, PartialEq)]
pub struct Params {
    /// `scenario` (a C string, so fmi2GetString can hand out a pointer into it).
    pub scenario: CString,
    /// `scriptParams`.
    pub script_params: CString,
    /// `seed`: −1 for the scenario's own.
    pub seed: i32,
    /// `K_xi` (1/s).
    pub k_xi: f64,
    /// `controlPeriod` (s).
    pub control_period: f64,
    /// `plant`: [`PLANT_INTERNAL`] or [`crate::variables::PLANT_JOINTS`].
    pub plant: i32,
    /// `plant.friction`, `plant.massScale`, `plant.comOffset.*`: the internal plant's model
    /// error.
    pub model_error: ModelError,
    /// `calibrate`: the standing calibration before the plan.
    pub calibrate: bool,
}

impl Params {
    /// The start values of `robot`'s FMU.
    pub fn defaults(robot: &RobotInfo) -> Params {
        Params::with_scenario(CString::new(robot.scenario.as_str()).unwrap_or_default())
    }

    /// The start values with `scenario` (empty for an instance whose resources give no robot).
    fn with_scenario(scenario: CString) -> Params {
        Params {
            scenario,
            script_params: CString::default(),
            seed: DEFAULT_SEED,
            k_xi: DEFAULT_K_XI,
            control_period: DEFAULT_CONTROL_PERIOD,
            plant: PLANT_INTERNAL,
            model_error: ModelError::default(),
            calibrate: false,
        }
    }
}

/// The plan and the controller of a set of parameters.
#[derive(Clone)]
pub struct Built {
    /// The parameters it was made from.
    pub params: Params,
    /// The controller, after the tick computed last.
    pub control: TreePlanController,
    /// The controller's state after the last committed tick.
    pub committed: TreePlanMemory,
    /// The measured state of the tick (scratch).
    pub measured: TreeMeasured,
    /// The tick's sample (scratch).
    pub sample: Sample,
    /// Whether the robot was found fallen by a committed tick.
    pub fallen: bool,
    /// `plant = internal`: the robot's rapier tree, at the pending tick's state.
    pub plant: Option<Box<TreePlant>>,
    /// `plant = internal`: what a tick adds to the sample and the metrics.
    pub account: TreeTickAccount,
    /// The run's metrics over the committed ticks and the pending one (`plant = internal`).
    pub metrics: Metrics,
    /// The run's metrics over the committed ticks.
    pub committed_metrics: Metrics,
}

/// A plan kept across fmi2Reset (a sweep resets between cases and plans once): the
/// `scenario`, `scriptParams` and `seed` it was made from, the plan and the planner's log line.
/// The planner is deterministic, so a plan made again from the same three is this one.
#[derive(Clone)]
pub struct CachedPlan {
    key: (CString, CString, i32),
    plan: ExecutionPlan,
    line: String,
}

/// One FMU instance.
pub struct Instance {
    pub(crate) log: Logger,
    resources: Option<PathBuf>,
    /// The robot, or why the resources do not give one.
    robot: Result<Arc<RobotInfo>, String>,
    pub(crate) state: State,
    pub(crate) params: Params,
    pub(crate) inputs: Vec<f64>,
    pub(crate) clock: Clock,
    /// Ticks committed (the pending tick's index).
    pub(crate) ticks: u64,
    pub(crate) built: Option<Box<Built>>,
    pub(crate) outputs: Vec<f64>,
    pub(crate) outputs_valid: bool,
    pub(crate) active: [bool; 4],
    pub(crate) stance: i32,
    /// The last plan made, kept across fmi2Reset (not part of an FMU state: a cache).
    plan_cache: Option<Box<CachedPlan>>,
}

fn default_inputs(layout: &Layout) -> Vec<f64> {
    let mut v = vec![0.0; layout.inputs()];
    v[Layout::BASE_Q] = 1.0;
    v
}

impl Instance {
    /// A new instance in the Instantiated state, its robot read from `resources`.
    pub fn new(log: Logger, resources: Option<PathBuf>) -> Instance {
        let robot = match resources.as_deref() {
            Some(r) => from_resources(r).map(Arc::new),
            None => Err("no resources folder: a RobotDcm FMU reads its robot from it".into()),
        };
        let (params, inputs, outputs) = match &robot {
            Ok(r) => (
                Params::defaults(r),
                default_inputs(&r.layout),
                vec![0.0; r.layout.outputs()],
            ),
            Err(_) => (
                Params::with_scenario(CString::default()),
                Vec::new(),
                Vec::new(),
            ),
        };
        Instance {
            log,
            resources,
            robot,
            state: State::Instantiated,
            params,
            inputs,
            clock: Clock::default(),
            ticks: 0,
            built: None,
            outputs,
            outputs_valid: false,
            active: [false; 4],
            stance: 0,
            plan_cache: None,
        }
    }

    /// The state.
    pub fn state(&self) -> State {
        self.state
    }

    /// The robot.
    pub fn robot(&self) -> Result<&Arc<RobotInfo>, String> {
        self.robot.as_ref().map_err(|e| e.clone())
    }

    fn var(&self, vr: u32, ty: VarType) -> Result<&Var, String> {
        let robot = self.robot.as_ref().map_err(|e| e.clone())?;
        let v = mcdcm_fmi2::variable::by_vr(&robot.table, vr)
            .ok_or_else(|| format!("unknown value reference {vr}"))?;
        if v.ty != ty {
            return Err(format!(
                "'{}' (value reference {vr}) is a {}, not a {}",
                v.name,
                v.ty.name(),
                ty.name()
            ));
        }
        Ok(v)
    }

    /// The Integer or Enumeration variable of `vr` (both set and got as fmi2Integer).
    fn integer_var(&self, vr: u32) -> Result<&Var, String> {
        match self.var(vr, VarType::Enumeration) {
            Ok(v) => Ok(v),
            Err(_) => self.var(vr, VarType::Integer),
        }
    }

    fn settable(&self, v: &Var) -> Result<(), String> {
        match v.slot {
            Slot::Input(_) => Ok(()),
            _ if v.causality == "output" => {
                Err(format!("'{}' is an output; outputs cannot be set", v.name))
            }
            _ if self.state == State::StepComplete => Err(format!(
                "parameter '{}' is fixed after initialization; set it before \
                 fmi2ExitInitializationMode",
                v.name
            )),
            _ => Ok(()),
        }
    }

    /// The plan and controller of the current parameters, made when missing or made from
    /// other values.
    fn ensure_built(&mut self) -> Result<&mut Built, String> {
        let fits = matches!(&self.built, Some(b) if b.params == self.params);
        if !fits {
            let start = Instant::now();
            let (built, line) = build(
                self.robot.as_ref().map_err(|e| e.clone())?,
                &self.params,
                self.resources.as_deref(),
                &mut self.plan_cache,
            )?;
            if self.log.enabled(Status::Ok, Category::Planner) {
                let msg = format!(
                    "{line}; controller built in {:.3} s",
                    start.elapsed().as_secs_f64()
                );
                self.log.log(Status::Ok, Category::Planner, &msg);
            }
            self.built = Some(Box::new(built));
            self.ticks = 0;
            self.outputs_valid = false;
        }
        Ok(self.built.as_mut().expect("built above"))
    }

    /// Computes the pending tick's outputs when they are not current.
    fn ensure_outputs(&mut self) -> Result<(), String> {
        if self.outputs_valid {
            return Ok(());
        }
        if self.state == State::InitializationMode {
            self.ensure_built()?;
        }
        let robot = Arc::clone(self.robot.as_ref().map_err(|e| e.clone())?);
        let l = robot.layout;
        let t = self.ticks as f64 * self.params.control_period;
        let b = self
            .built
            .as_mut()
            .ok_or("the plan is not made yet (no communication point)")?;
        match &b.plant {
            Some(plant) => {
                measure(plant, &mut b.measured);
                b.account.before(plant, &mut b.sample);
            }
            None => measured_state(&robot, &self.inputs, &mut b.measured)?,
        }
        b.control.restore(&b.committed);
        let was_fallen = b.control.fell_at().is_some();
        if let Err(e) = b.control.tick(t, &b.measured, &mut b.sample) {
            b.control.restore(&b.committed);
            return Err(format!("tick at t = {t} s: {e}"));
        }
        let o = &mut self.outputs;
        if let Some(plant) = &b.plant {
            // The metrics of the committed ticks and this one: `mcdcm run`'s summary.json
            // after the same ticks.
            b.metrics.copy_from(&b.committed_metrics);
            b.account
                .after(plant, &b.control, was_fallen, &mut b.sample, &mut b.metrics);
            o[l.metrics()..l.metrics() + METRICS_NAMES.len()]
                .copy_from_slice(&b.metrics.fmu_outputs());
        } else {
            o[l.metrics()..l.metrics() + METRICS_NAMES.len()].fill(0.0);
            o[l.metrics() + METRICS_NAMES.len() - 1] = -1.0;
        }
        o[l.retiming()] = b.sample.plan_time;
        o[l.retiming() + 1] = b.control.retimer().delay();
        o[l.tau()..l.tau() + l.joints].copy_from_slice(b.control.torques());
        let (base, q0) = b.control.initial_posture();
        put(o, l.init_p(), &base.translation.vector);
        let r = base.rotation.quaternion();
        o[l.init_q_base()..l.init_q_base() + 4].copy_from_slice(&[r.w, r.i, r.j, r.k]);
        o[l.init_q()..l.init_q() + l.joints].copy_from_slice(q0);
        let s = &b.sample;
        let vectors = [
            s.com,
            s.com_vel,
            s.com_ref,
            s.dcm,
            s.dcm_ref,
            s.vrp_ref,
            s.com_offset_estimate,
            s.force_estimate,
        ];
        debug_assert_eq!(vectors.len(), VECTORS.len());
        for (k, v) in vectors.iter().enumerate() {
            put(o, l.vector(k), v);
        }
        o[l.tilt()] = s.torso_tilt;
        o[l.plan_time()] = s.plan_time;
        o[l.total()] = b.control.plan().total;
        self.active = s.planned_contact;
        self.stance = s.stance as i32;
        self.outputs_valid = true;
        Ok(())
    }

    fn experiment_step(&mut self, t: f64, h: f64) -> Res {
        let end = self.clock.check_step(t, h)?;
        let dt = self.params.control_period;
        if (h - dt).abs() > TIME_EPS * dt {
            return Err(format!(
                "communication step size h = {h} s is not controlPeriod = {dt} s: RobotDcm ticks once per doStep"
            ));
        }
        self.ensure_outputs()?;
        let b = self.built.as_mut().expect("ensure_outputs needs the plan");
        b.control.memory_into(&mut b.committed);
        std::mem::swap(&mut b.metrics, &mut b.committed_metrics);
        if let Some(plant) = b.plant.as_mut() {
            // The tick's torques held over the step, as the loop of `mcdcm run --urdf-robot`,
            // and the push set before it.
            let at = self.robot.as_ref().map_err(|e| e.clone())?.layout.push();
            let i = &self.inputs;
            plant.set_base_external_force(Vector3::new(i[at], i[at + 1], i[at + 2]));
            plant
                .step(b.control.torques(), dt)
                .map_err(|e| format!("plant = internal: step at t = {t} s: {e}"))?;
        }
        if !b.fallen && b.control.fell_at().is_some() {
            b.fallen = true;
            if self.log.enabled(Status::Ok, Category::Events) {
                let msg = format!(
                    "the robot fell at t = {t} s (plan time {:.3} s): the controller holds the posture it fell in",
                    b.sample.plan_time
                );
                self.log.log(Status::Ok, Category::Events, &msg);
            }
        }
        self.ticks += 1;
        self.clock.time = end;
        self.outputs_valid = false;
        Ok(Status::Ok)
    }
}

/// Sets the model-error field of `slot` to `x`.
fn set_model_error(e: &mut ModelError, slot: Slot, x: f64) {
    match slot {
        Slot::Friction => e.friction = x,
        Slot::MassScale => e.mass_scale = x,
        Slot::ComOffset(i) => e.com_offset[i] = x,
        _ => unreachable!("called for the model-error slots only"),
    }
}

fn put(out: &mut [f64], at: usize, v: &Vector3<f64>) {
    out[at] = v.x;
    out[at + 1] = v.y;
    out[at + 2] = v.z;
}

/// The plan of `params` on `robot` and its controller, and the planner's log line; the plan
/// is `cache`'s when that was made from the same scenario, scriptParams and seed, and is kept
/// there otherwise.
fn build(
    robot: &RobotInfo,
    params: &Params,
    resources: Option<&Path>,
    cache: &mut Option<Box<CachedPlan>>,
) -> Result<(Built, String), String> {
    let key = (
        params.scenario.clone(),
        params.script_params.clone(),
        params.seed,
    );
    let (plan, line) = match cache.as_deref() {
        Some(c) if c.key == key => (
            c.plan.clone(),
            format!("reused the plan made before ({}): no planning", c.line),
        ),
        _ => {
            let (plan, line) = plan_scenario(robot, params, resources)?;
            *cache = Some(Box::new(CachedPlan {
                key,
                plan: plan.clone(),
                line: line.clone(),
            }));
            (plan, line)
        }
    };
    Ok((controller(robot, params, plan)?, line))
}

/// The plan of `params`' scenario on `robot`'s derived model, and the planner's log line.
fn plan_scenario(
    robot: &RobotInfo,
    params: &Params,
    resources: Option<&Path>,
) -> Result<(ExecutionPlan, String), String> {
    let text = params.scenario.to_string_lossy().into_owned();
    let path = mcdcm_fmi2::resource::resource_path("scenario", &text, resources)?;
    let script = mcdcm_script::parse_param_list(&params.script_params.to_string_lossy())?;
    let scenario =
        mcdcm_script::load_any(&path, &script).map_err(|e| format!("scenario error: {e}"))?;
    let (tree_mass, model_mass) = (robot.robot.tree.mass(), scenario.robot.mass);
    if ((tree_mass - model_mass) / tree_mass).abs() > 1e-9 {
        return Err(format!(
            "scenario '{}' ({}) is planned on a robot model of {model_mass} kg, but {}'s tree weighs {tree_mass} kg: use a scenario on its derived model ({})",
            scenario.name,
            path.display(),
            robot.robot.name,
            robot.description
        ));
    }
    let options = mcdcm_planner::PlanOptions {
        seed: u64::try_from(params.seed).ok(),
        ..mcdcm_planner::PlanOptions::default()
    };
    let outcome = mcdcm_planner::plan(&scenario, &options, &mut |_| {});
    if !outcome.feasible {
        let why = outcome
            .failure
            .map(|f| f.to_string())
            .unwrap_or_else(|| "no failure recorded".into());
        return Err(format!(
            "scenario '{}' ({}) is infeasible: {why}",
            scenario.name,
            path.display()
        ));
    }
    let line = format!(
        "planned scenario '{}' ({}) for {}, seed {}: total {:.4} s over {} stances in {:.3} s",
        scenario.name,
        path.display(),
        robot.robot.name,
        outcome.seed,
        outcome.total,
        scenario.stance_count(),
        outcome.wall_s
    );
    let plan = ExecutionPlan::from_outcome(scenario, &outcome).map_err(|e| e.to_string())?;
    Ok((plan, line))
}

/// The controller of `plan` on `robot` with `params`' gains and period, and with
/// `plant = internal` the robot's tree (with `params`' model error) at the plan's start.
fn controller(robot: &RobotInfo, params: &Params, plan: ExecutionPlan) -> Result<Built, String> {
    let options = SimOptions {
        dt: params.control_period,
        gains: BalanceGains::with_k_xi(params.k_xi),
        calibration: mcdcm_sim::CalibrationOptions::with_enabled(params.calibrate),
        ..SimOptions::default()
    };
    let control = TreePlanController::new(plan, options, &robot.robot)
        .map_err(|e| format!("controller: {e}"))?;
    let (base, q) = control.initial_posture();
    let measured = TreeMeasured::at_rest(*base, q.to_vec());
    let plant = if params.plant == PLANT_INTERNAL {
        let env = plant_environment(&control.plan().scenario.environment)
            .map_err(|e| format!("plant = internal: {e}"))?;
        let e = &params.model_error;
        let simulated = mcdcm_urdf::UrdfRobot {
            tree: e
                .apply_to_tree(&robot.robot.tree)
                .map_err(|e| format!("plant = internal: {e}"))?,
            ..robot.robot.clone()
        };
        let settings = TreeWorldSettings {
            friction: e.friction,
            ..TreeWorldSettings::default()
        };
        let mut plant =
            tree_plant(&simulated, &env, settings).map_err(|e| format!("plant = internal: {e}"))?;
        plant
            .set_configuration(base, q)
            .map_err(|e| format!("plant = internal: {e}"))?;
        Some(Box::new(plant))
    } else {
        None
    };
    let committed = control.memory();
    let (account, metrics) = TreeTickAccount::new(&control);
    Ok(Built {
        params: params.clone(),
        control,
        committed,
        measured,
        sample: Sample::default(),
        fallen: false,
        plant,
        account,
        committed_metrics: metrics.clone(),
        metrics,
    })
}

/// The duration (s) of the plan of `params` on `robot`, scenario paths relative to `root`.
pub fn plan_total(robot: &RobotInfo, params: &Params, root: &Path) -> Result<f64, String> {
    Ok(build(robot, params, Some(root), &mut None)?
        .0
        .control
        .plan()
        .total)
}

/// The measured state the inputs give, into `m`; a quaternion that is not unit is an error
/// naming the variable. Allocates nothing.
fn measured_state(robot: &RobotInfo, inputs: &[f64], m: &mut TreeMeasured) -> Result<(), String> {
    let l = robot.layout;
    let v3 = |at: usize| Vector3::new(inputs[at], inputs[at + 1], inputs[at + 2]);
    let q = &inputs[Layout::BASE_Q..Layout::BASE_Q + 4];
    let quat = Quaternion::new(q[0], q[1], q[2], q[3]);
    if (quat.norm() - 1.0).abs() > QUATERNION_TOLERANCE {
        return Err(format!(
            "sensor.base.q = ({}, {}, {}, {}) is not a unit quaternion (|q| = {}; tolerance {QUATERNION_TOLERANCE})",
            q[0],
            q[1],
            q[2],
            q[3],
            quat.norm()
        ));
    }
    // As given (within the tolerance): normalizing again would change the last bits of a
    // simulator's own unit quaternion, and the tick with them.
    m.base = Isometry3::from_parts(
        Translation3::from(v3(Layout::BASE_P)),
        UnitQuaternion::new_unchecked(quat),
    );
    m.base_linear_velocity = v3(Layout::BASE_V);
    m.base_angular_velocity = v3(Layout::BASE_OMEGA);
    m.q.copy_from_slice(&inputs[l.q()..l.q() + l.joints]);
    m.q_dot.copy_from_slice(&inputs[l.qd()..l.qd() + l.joints]);
    Ok(())
}

impl Guarded for Instance {
    type Category = Category;

    fn state_mut(&mut self) -> &mut State {
        &mut self.state
    }

    fn logger(&self) -> &Logger {
        &self.log
    }
}

impl Model for Instance {
    type Snapshot = Snapshot;
    const MODEL_IDENTIFIER: &'static str = MODEL_IDENTIFIER;

    fn check_guid(given: Option<&str>, resources: Option<&Path>) -> Result<(), String> {
        let resources = resources.ok_or(
            "no resources folder: a RobotDcm FMU reads its robot (and the GUID of its interface) from it",
        )?;
        let robot = from_resources(resources)?;
        mcdcm_fmi2::model::same_guid(given, &robot.guid).map_err(|e| {
            format!(
                "{e} (the interface of {} from {})",
                robot.robot.name,
                resources.display()
            )
        })
    }

    fn new(log: Logger, resources: Option<PathBuf>) -> Self {
        Instance::new(log, resources)
    }

    fn set_debug_logging(&mut self, on: bool, categories: &[String]) -> Status {
        self.call("fmi2SetDebugLogging", ANY_BUT_FATAL, |s| {
            s.log.set_debug_logging(on, categories).map(|_| Status::Ok)
        })
    }

    fn setup_experiment(&mut self, start_time: f64, stop_time: Option<f64>) -> Status {
        self.call("fmi2SetupExperiment", INST, |s| {
            s.clock = Clock::setup(start_time, stop_time)?;
            Ok(Status::Ok)
        })
    }

    fn enter_initialization_mode(&mut self) -> Status {
        self.call("fmi2EnterInitializationMode", INST, |s| {
            s.robot()?;
            s.state = State::InitializationMode;
            s.outputs_valid = false;
            Ok(Status::Ok)
        })
    }

    fn exit_initialization_mode(&mut self) -> Status {
        self.call("fmi2ExitInitializationMode", INIT, |s| {
            s.ensure_built()?;
            s.state = State::StepComplete;
            Ok(Status::Ok)
        })
    }

    fn terminate(&mut self) -> Status {
        self.call("fmi2Terminate", STEP, |s| {
            s.state = State::Terminated;
            Ok(Status::Ok)
        })
    }

    fn reset(&mut self) -> Status {
        self.call("fmi2Reset", ANY_BUT_FATAL, |s| {
            s.state = State::Instantiated;
            if let Ok(r) = &s.robot {
                s.params = Params::defaults(r);
                s.inputs = default_inputs(&r.layout);
            }
            s.clock = Clock::default();
            s.ticks = 0;
            s.built = None;
            s.outputs_valid = false;
            Ok(Status::Ok)
        })
    }

    fn get_real(&mut self, vrs: &[u32], values: &mut [f64]) -> Status {
        self.call("fmi2GetReal", GETTERS, |s| {
            for &vr in vrs {
                if let Slot::Real(_) = s.var(vr, VarType::Real)?.slot {
                    s.ensure_outputs()?;
                    break;
                }
            }
            for (&vr, o) in vrs.iter().zip(values.iter_mut()) {
                *o = match s.var(vr, VarType::Real)?.slot {
                    Slot::Friction => s.params.model_error.friction,
                    Slot::MassScale => s.params.model_error.mass_scale,
                    Slot::ComOffset(i) => s.params.model_error.com_offset[i],
                    Slot::KXi => s.params.k_xi,
                    Slot::ControlPeriod => s.params.control_period,
                    Slot::Input(i) => s.inputs[i],
                    Slot::Real(i) => s.outputs[i],
                    _ => unreachable!("the table gives Real variables only these slots"),
                };
            }
            Ok(Status::Ok)
        })
    }

    fn get_integer(&mut self, vrs: &[u32], values: &mut [i32]) -> Status {
        self.call("fmi2GetInteger", GETTERS, |s| {
            for (&vr, o) in vrs.iter().zip(values.iter_mut()) {
                *o = match s.integer_var(vr)?.slot {
                    Slot::Plant => s.params.plant,
                    Slot::Seed => s.params.seed,
                    Slot::Stance => {
                        s.ensure_outputs()?;
                        s.stance
                    }
                    _ => unreachable!("the table gives Integer variables only these slots"),
                };
            }
            Ok(Status::Ok)
        })
    }

    fn get_boolean(&mut self, vrs: &[u32], values: &mut [bool]) -> Status {
        self.call("fmi2GetBoolean", GETTERS, |s| {
            for (&vr, o) in vrs.iter().zip(values.iter_mut()) {
                let slot = s.var(vr, VarType::Boolean)?.slot;
                if slot == Slot::Calibrate {
                    *o = s.params.calibrate;
                    continue;
                }
                s.ensure_outputs()?;
                *o = match slot {
                    Slot::Active(l) => s.active[l],
                    Slot::Fallen => s
                        .built
                        .as_ref()
                        .is_some_and(|b| b.control.fell_at().is_some()),
                    _ => unreachable!("the table gives Boolean variables only these slots"),
                };
            }
            Ok(Status::Ok)
        })
    }

    fn get_string(&mut self, vrs: &[u32], values: &mut [*const c_char]) -> Status {
        self.call("fmi2GetString", GETTERS, |s| {
            for (&vr, o) in vrs.iter().zip(values.iter_mut()) {
                *o = match s.var(vr, VarType::String)?.slot {
                    Slot::Scenario => s.params.scenario.as_ptr(),
                    Slot::ScriptParams => s.params.script_params.as_ptr(),
                    _ => unreachable!("the table gives String variables only these slots"),
                };
            }
            Ok(Status::Ok)
        })
    }

    fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Status {
        self.call("fmi2SetReal", SETTERS, |s| {
            // Every value is checked before any is set: a rejected call changes nothing.
            for (&vr, &x) in vrs.iter().zip(values) {
                let v = s.var(vr, VarType::Real)?;
                s.settable(v)?;
                if !x.is_finite() {
                    return Err(format!("'{}' = {x} is not finite", v.name));
                }
                match v.slot {
                    Slot::Friction | Slot::MassScale | Slot::ComOffset(_) => {
                        let mut e = s.params.model_error;
                        set_model_error(&mut e, v.slot, x);
                        e.validate()
                            .map_err(|err| format!("'{}' = {x}: {err}", v.name))?;
                    }
                    Slot::Input(i) if i >= s.robot()?.layout.push() && x.abs() > MAX_PUSH => {
                        return Err(format!(
                            "'{}' = {x} N: |value| must be <= {MAX_PUSH} N",
                            v.name
                        ));
                    }
                    Slot::KXi if x <= 0.0 => {
                        return Err(format!("K_xi = {x} 1/s must be positive"));
                    }
                    Slot::ControlPeriod if !(x > 0.0 && x <= MAX_CONTROL_PERIOD) => {
                        return Err(format!(
                            "controlPeriod = {x} s must be in (0, {MAX_CONTROL_PERIOD}]"
                        ));
                    }
                    _ => {}
                }
            }
            for (&vr, &x) in vrs.iter().zip(values) {
                match s.var(vr, VarType::Real)?.slot {
                    Slot::KXi => s.params.k_xi = x,
                    Slot::ControlPeriod => s.params.control_period = x,
                    slot @ (Slot::Friction | Slot::MassScale | Slot::ComOffset(_)) => {
                        set_model_error(&mut s.params.model_error, slot, x)
                    }
                    Slot::Input(i) => s.inputs[i] = x,
                    _ => unreachable!("settable() admits only these slots"),
                }
            }
            s.outputs_valid = false;
            Ok(Status::Ok)
        })
    }

    fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Status {
        self.call("fmi2SetInteger", SETTERS, |s| {
            // Every value is checked before any is set: a rejected call changes nothing.
            for (&vr, &x) in vrs.iter().zip(values) {
                let v = s.integer_var(vr)?;
                s.settable(v)?;
                if v.slot == Slot::Seed {
                    if x < -1 {
                        return Err(format!(
                            "seed = {x} must be -1 (the scenario's) or >= 0"
                        ));
                    }
                } else if !PLANT_ITEMS.iter().any(|(_, value, _)| *value == x) {
                    return Err(format!(
                        "plant = {x}: RobotDcm has 1 (internal, its rapier tree) and 3 (joints, an external plant); 2 (com) is MultiContactDcm's"
                    ));
                }
            }
            for (&vr, &x) in vrs.iter().zip(values) {
                match s.integer_var(vr)?.slot {
                    Slot::Plant => s.params.plant = x,
                    Slot::Seed => s.params.seed = x,
                    _ => {}
                }
            }
            s.outputs_valid = false;
            Ok(Status::Ok)
        })
    }

    fn set_boolean(&mut self, vrs: &[u32], values: &[bool]) -> Status {
        self.call("fmi2SetBoolean", SETTERS, |s| {
            // Checked first: a refused call changes nothing. `calibrate` is the one Boolean
            // parameter; settable() refuses the outputs.
            for &vr in vrs {
                let v = s.var(vr, VarType::Boolean)?;
                s.settable(v)?;
            }
            for (&vr, &x) in vrs.iter().zip(values) {
                if s.var(vr, VarType::Boolean)?.slot == Slot::Calibrate {
                    s.params.calibrate = x;
                }
            }
            Ok(Status::Ok)
        })
    }

    fn set_string(&mut self, vrs: &[u32], values: &[Option<&[u8]>]) -> Status {
        self.call("fmi2SetString", SETTERS, |s| {
            let mut new = Vec::new();
            for (&vr, x) in vrs.iter().zip(values) {
                let v = s.var(vr, VarType::String)?;
                s.settable(v)?;
                let bytes = x.ok_or_else(|| format!("'{}' set to a NULL string", v.name))?;
                std::str::from_utf8(bytes).map_err(|_| format!("'{}' is not UTF-8", v.name))?;
                if bytes.is_empty() && v.slot == Slot::Scenario {
                    return Err(format!("'{}' set to an empty string", v.name));
                }
                new.push((
                    v.slot,
                    CString::new(bytes).map_err(|_| format!("'{}' holds a NUL", v.name))?,
                ));
            }
            for (slot, value) in new {
                match slot {
                    Slot::Scenario => s.params.scenario = value,
                    Slot::ScriptParams => s.params.script_params = value,
                    _ => unreachable!("the table gives String variables only these slots"),
                }
            }
            s.outputs_valid = false;
            Ok(Status::Ok)
        })
    }

    fn do_step(&mut self, t: f64, h: f64) -> Status {
        self.call("fmi2DoStep", STEP, |s| s.experiment_step(t, h))
    }

    fn get_real_status(&mut self, kind: i32, value: &mut f64) -> Status {
        self.last_successful_time(kind, value, |s| s.clock.time)
    }

    fn get_fmu_state(&mut self, reuse: Option<&mut Snapshot>) -> Result<Option<Snapshot>, Status> {
        self.snapshot_into(reuse, |s| Snapshot::of(s))
    }

    fn set_fmu_state(&mut self, snap: &mut Snapshot) -> Status {
        self.call("fmi2SetFMUstate", ANY_BUT_FATAL, |s| {
            snap.restore_into(s);
            Ok(Status::Ok)
        })
    }
}

/// Unused limb names are a compile-time check that the table's four `active` flags are
/// [`Limb::ALL`]'s.
const _: () = assert!(Limb::ALL.len() == 4);
