//! The safe instance type behind the `extern "C"` layer: a checked state machine (FMI 2.0
//! co-simulation, §4.2.4) holding the parameters, inputs, plan and controller.
//!
//! Every function names the states it is allowed in; any other state is an illegal call
//! sequence, answered with fmi2Error, a log line "illegal call sequence: expected X, got Y" and
//! the Error state. Every fmi2Error puts the instance in the Error state, from which Reset,
//! SetFMUstate, the getters, the FMU-state functions and FreeInstance lead on.
//!
//! **When the planner runs.** The plan is made when the outputs are first needed: at
//! fmi2ExitInitializationMode, or at a getter of an output during initialization mode. It
//! depends on `scenario`, `seed`, `scriptParams` and `margin` only, and is reused only when made
//! from the same values of the four (`seed` −1 and an explicit seed are different values, and so
//! are `margin` −1 and the scenario's margin given explicitly); changing one in initialization
//! mode plans again.
//!
//! **Start time.** Both plants start the plan at startTime: tick k runs at FMU time
//! startTime + k controlPeriod and plan time k controlPeriod.
//!
//! **After an error** the getters return the outputs of the last successful communication
//! point, computed: a failing call changes nothing before it fails, except fmi2DoStep with the
//! internal plant, which computes the current point's outputs before it advances the loop.
//! With no communication point before the error the output getters are fmi2Error.
//!
//! **Three plants.** With `plant = internal` (the default) the instance runs the plan
//! closed loop on the built-in rapier TORO ([`crate::internal_plant`]): tick k at
//! t_k = startTime + k controlPeriod (plan time k controlPeriod) reads the simulated robot,
//! runs the whole-body controller and advances the robot to t_{k+1}. Tick 0 runs at
//! fmi2ExitInitializationMode (or at an output getter in initialization mode), fmi2DoStep(t, h)
//! runs the ticks in (t, t + h], and the outputs are those of the last tick t_k ≤ t; the
//! measured-CoM inputs are ignored. A fall is no error: `fallen` turns true, the controller
//! switches to its safe fallback (joint spring-dampers about the fallen posture) and the loop
//! goes on with finite outputs. With `plant = joints` it runs only the controller half of that
//! loop on the measured `sensor.*` state ([`crate::joints_plant`]), one tick per fmi2DoStep of
//! `controlPeriod`. With `plant = com` the plant is external at the CoM level:
//!
//! **Sampled-data controller.** The controller ticks at t_k = startTime + k controlPeriod. The
//! outputs after a step to t are those of the last tick t_k ≤ t (zero-order hold), computed with
//! the inputs as they are at the first getter call after the step (so a plant that sets its
//! measured state at the communication point and then reads the wrenches closes the loop
//! without delay); setting an input recomputes them. Any step size h > 0 is accepted: steps that
//! are not multiples of controlPeriod simply end between ticks and keep the last tick's outputs.
//! Ticks strictly inside a step leave no trace, since a tick is a function of t_k and the
//! inputs alone.

use std::ffi::CString;
use std::path::PathBuf;
use std::sync::Arc;
use std::time::Instant;

use mcdcm_dcm::Trajectory;
use nalgebra::Vector3;

use crate::controller::{ControllerData, Outputs};
use crate::fmi2_types::Status;
use crate::internal_plant::{InternalPlant, PushLog};
use crate::joints_plant::JointsPlant;
use crate::logger::{Category, Logger};
use crate::plan_data::{PlanData, parse_script_params};
use crate::snapshot::{PlanRef, Snapshot};
use crate::variables::{
    DEFAULT_CONTROL_PERIOD, DEFAULT_K_XI, DEFAULT_MARGIN, DEFAULT_PLANT, DEFAULT_SCENARIO,
    DEFAULT_SEED, INPUT_COUNT, MAX_PUSH, PLANT_INTERFACE, Param, PlantInterface, Slot, VarType,
    by_vr, input, variables,
};

use mcdcm_fmi2::Guarded as _;
/// The co-simulation state machine's states and masks, shared with ToroPlant.
pub use mcdcm_fmi2::state::State;
use mcdcm_fmi2::state::{ANY_BUT_FATAL, GETTERS, INIT, INST, SETTERS, STEP};
use mcdcm_plant::ModelError;

/// The parameter values.
#[derive(Debug, Clone, PartialEq)]
pub struct Params {
    /// `scenario` (kept as a C string so fmi2GetString can hand out a pointer into it).
    pub scenario: CString,
    /// `seed`.
    pub seed: i32,
    /// `K_xi` (1/s).
    pub k_xi: f64,
    /// `plant`.
    pub plant: PlantInterface,
    /// `controlPeriod` (s).
    pub control_period: f64,
    /// `recordPath` (empty: no recording).
    pub record_path: CString,
    /// `scriptParams` (`name=value;...`, validated when set).
    pub script_params: CString,
    /// `margin` (m; −1: the scenario's `planner.margin`).
    pub margin: f64,
    /// `plant.friction`, `plant.massScale`, `plant.comOffset.*`: the internal plant's model
    /// error.
    pub model_error: ModelError,
    /// `calibrate`: the standing calibration before the plan.
    pub calibrate: bool,
}

impl Default for Params {
    fn default() -> Self {
        Params {
            scenario: CString::new(DEFAULT_SCENARIO).expect("no NUL"),
            seed: DEFAULT_SEED,
            k_xi: DEFAULT_K_XI,
            plant: DEFAULT_PLANT,
            control_period: DEFAULT_CONTROL_PERIOD,
            record_path: CString::default(),
            script_params: CString::default(),
            margin: DEFAULT_MARGIN,
            model_error: ModelError::default(),
            calibrate: false,
        }
    }
}

/// Start values of the inputs, as in modelDescription.xml.
pub fn input_start() -> [f64; INPUT_COUNT] {
    let mut u = [0.0; INPUT_COUNT];
    for v in variables() {
        if let (Slot::Input(i), Some(start)) = (v.slot, &v.start) {
            u[i] = start.parse().expect("a Real start value");
        }
    }
    u
}

/// Sets the field of `e` that the `plant.*` parameter `slot` holds to `x`.
fn set_model_error(e: &mut ModelError, slot: Slot, x: f64) {
    match slot {
        Slot::Param(Param::Friction) => e.friction = x,
        Slot::Param(Param::MassScale) => e.mass_scale = x,
        Slot::Param(Param::ComOffset(i)) => e.com_offset[i] = x,
        _ => {}
    }
}

/// The clock of the experiment (shared with the other model).
pub use mcdcm_fmi2::clock::Clock;
use mcdcm_fmi2::clock::close;

/// One FMU instance.
pub struct Instance {
    pub(crate) log: Logger,
    resources: Option<PathBuf>,
    pub(crate) state: State,
    pub(crate) params: Params,
    pub(crate) inputs: [f64; INPUT_COUNT],
    pub(crate) clock: Clock,
    pub(crate) plan: Option<Arc<PlanData>>,
    pub(crate) outputs: Outputs,
    /// Whether `outputs` belong to the current tick and inputs.
    pub(crate) outputs_valid: bool,
    controller: ControllerData,
    /// The closed loop on the built-in plant (`plant = internal`), once initialized.
    pub(crate) plant: Option<InternalPlant>,
    /// The whole-body controller of an external plant's joints (`plant = joints`).
    pub(crate) joints: Option<JointsPlant>,
    /// Whether `recordPath` has been opened since instantiation or Reset (a loop rebuilt for
    /// a state restore does not record again, so the file is never overwritten).
    pub(crate) recording_started: bool,
    /// Whether a measured-CoM input was set before fmi2ExitInitializationMode.
    pub(crate) inputs_set_before_start: bool,
    /// With an external plant: the measured state (x, ẋ) the reference starts from, taken at
    /// fmi2ExitInitializationMode when the importer set a measured input before it; `None`
    /// starts at the scenario's x_0 at rest (the plan's own reference).
    pub(crate) start_state: Option<[f64; input::COM_COUNT]>,
    /// The reference built from `start_state` (built again when missing, e.g. after a restore).
    start_reference: Option<Trajectory>,
    /// The push history of a restored state and its tick, for the next [`Self::sync_plant`].
    pub(crate) restored_pushes: Option<(PushLog, u64)>,
    /// Whether the plan in use was logged (made or reused) since instantiation or Reset.
    plan_logged: bool,
}

/// Largest magnitude of a measured-CoM input accepted (m, m/s): beyond it the DCM force (13)
/// and the QP's divergence overflow, so the call is rejected like a NaN.
pub const MAX_INPUT: f64 = 1e6;

impl Instance {
    /// A new instance in the Instantiated state.
    pub fn new(log: Logger, resources: Option<PathBuf>) -> Instance {
        Instance {
            log,
            resources,
            state: State::Instantiated,
            params: Params::default(),
            inputs: input_start(),
            clock: Clock::default(),
            plan: None,
            outputs: Outputs::default(),
            outputs_valid: false,
            controller: ControllerData::default(),
            plant: None,
            joints: None,
            recording_started: false,
            inputs_set_before_start: false,
            start_state: None,
            start_reference: None,
            restored_pushes: None,
            plan_logged: false,
        }
    }

    /// The state.
    pub fn state(&self) -> State {
        self.state
    }

    /// The resources folder, if the importer gave one.
    pub fn resources(&self) -> Option<&PathBuf> {
        self.resources.as_ref()
    }

    /// fmi2SetDebugLogging.
    pub fn set_debug_logging(&mut self, on: bool, categories: &[String]) -> Status {
        self.call("fmi2SetDebugLogging", ANY_BUT_FATAL, |s| {
            s.log.set_debug_logging(on, categories).map(|_| Status::Ok)
        })
    }

    /// fmi2SetupExperiment.
    pub fn setup_experiment(&mut self, start_time: f64, stop_time: Option<f64>) -> Status {
        self.call("fmi2SetupExperiment", INST, |s| {
            s.clock = Clock::setup(start_time, stop_time)?;
            Ok(Status::Ok)
        })
    }

    /// fmi2EnterInitializationMode.
    pub fn enter_initialization_mode(&mut self) -> Status {
        self.call("fmi2EnterInitializationMode", INST, |s| {
            s.state = State::InitializationMode;
            s.outputs_valid = false;
            Ok(Status::Ok)
        })
    }

    /// fmi2ExitInitializationMode: plans (when not done yet), with the internal plant builds
    /// the closed loop and runs tick 0, and enters StepComplete.
    pub fn exit_initialization_mode(&mut self) -> Status {
        self.call("fmi2ExitInitializationMode", INIT, |s| {
            s.ensure_plan()?;
            let recording = !s.params.record_path.as_bytes().is_empty();
            if recording && s.params.plant != PlantInterface::Internal {
                return Err(format!(
                    "recordPath records the internal plant's run; with plant = {} leave \
                     recordPath empty",
                    s.params.plant.name()
                ));
            }
            if s.params.calibrate && s.params.plant == PlantInterface::Com {
                return Err(
                    "calibrate bows the torso of a whole-body controlled robot; with plant = com \
                     leave it false"
                        .into(),
                );
            }
            if s.params.calibrate
                && let (Some(stop), Some(plan)) = (s.clock.stop_time, s.plan.as_ref())
            {
                let end = plan.total + mcdcm_sim::Calibration::DURATION;
                if stop < end {
                    let msg = format!(
                        "calibrate: the plan starts at {} s and ends at {end:.3} s, after the \
                         experiment's stopTime {stop} s (the DefaultExperiment's is the run \
                         without the calibration)",
                        mcdcm_sim::Calibration::DURATION
                    );
                    s.log.log(Status::Warning, Category::Warning, &msg);
                }
            }
            if s.params.plant == PlantInterface::Internal {
                s.joints = None;
                s.sync_plant(s.tick_index(s.clock.time))?;
                if recording && !s.recording_started {
                    s.start_recording()?;
                }
            } else if s.params.plant == PlantInterface::Joints {
                s.plant = None;
                s.ensure_joints()?;
            } else {
                s.plant = None;
                s.joints = None;
                // The reference starts from the measured state the importer set, if any.
                let mut start = [0.0; input::COM_COUNT];
                start.copy_from_slice(&s.inputs[..input::COM_COUNT]);
                s.start_state = s.inputs_set_before_start.then_some(start);
                s.start_reference = None;
                s.external_reference()?;
            }
            s.state = State::StepComplete;
            s.outputs_valid = false;
            Ok(Status::Ok)
        })
    }

    /// Checks the parameters and makes the plan unless the current one fits them.
    fn ensure_plan(&mut self) -> Result<(), String> {
        let scenario = self
            .params
            .scenario
            .to_str()
            .map_err(|_| "scenario is not UTF-8".to_string())?
            .to_string();
        let script_params = self
            .params
            .script_params
            .to_str()
            .map_err(|_| "scriptParams is not UTF-8".to_string())?
            .to_string();
        if let Some(p) = &self.plan {
            // Reused only when made from the same effective inputs (`seed` −1 is not seed 5).
            if p.key.made_from(
                &scenario,
                self.params.seed,
                &script_params,
                self.params.margin,
            ) {
                if !self.plan_logged {
                    self.plan_logged = true;
                    self.log.log(
                        Status::Ok,
                        Category::Planner,
                        &format!(
                            "reused the plan made before for {scenario} (seed {}): no planning",
                            p.key.seed
                        ),
                    );
                }
                return Ok(());
            }
        }
        self.plan = None;
        let start = Instant::now();
        let (data, line) = PlanData::plan(
            &scenario,
            self.resources.as_deref(),
            self.params.seed,
            &script_params,
            self.params.margin,
        )?;
        self.log.log(
            Status::Ok,
            Category::Planner,
            &format!(
                "{line}; planning call took {:.3} s",
                start.elapsed().as_secs_f64()
            ),
        );
        self.plan = Some(Arc::new(data));
        self.plan_logged = true;
        self.outputs_valid = false;
        Ok(())
    }

    /// Starts recording the internal plant's loop to `recordPath` (from its current tick).
    fn start_recording(&mut self) -> Result<(), String> {
        let path = self
            .params
            .record_path
            .to_str()
            .map_err(|_| "recordPath is not UTF-8".to_string())?
            .to_string();
        let Some(p) = self.plant.as_mut() else {
            return Err("no closed loop to record".into());
        };
        p.start_recording(&path)?;
        self.recording_started = true;
        let msg = format!("recording the closed loop to {path}");
        self.log.log(Status::Ok, Category::Plant, &msg);
        Ok(())
    }

    /// Finishes the recording of the released loop `p`, logging its size.
    fn finish_recording(&mut self, p: InternalPlant) -> Result<(), String> {
        if let Some(stats) = p.finish_recording()? {
            let msg = format!(
                "recording finished: {} bytes, {} messages",
                stats.file_bytes,
                stats.messages.values().sum::<u64>()
            );
            self.log.log(Status::Ok, Category::Plant, &msg);
        }
        Ok(())
    }

    /// fmi2Terminate: keeps the last outputs for the getters, finishes a recording and releases
    /// the internal plant.
    pub fn terminate(&mut self) -> Status {
        self.call("fmi2Terminate", STEP, |s| {
            s.ensure_outputs()?;
            if let Some(p) = s.plant.take() {
                s.finish_recording(p)?;
            }
            s.state = State::Terminated;
            Ok(Status::Ok)
        })
    }

    /// fmi2Reset: back to Instantiated with the start values and the start time. The plan made
    /// before is kept as a cache: the next initialization reuses it when it asks for the same
    /// scenario, seed, scriptParams and margin (and plans otherwise), so the outputs are those
    /// of a fresh instance.
    pub fn reset(&mut self) -> Status {
        self.call("fmi2Reset", ANY_BUT_FATAL, |s| {
            s.state = State::Instantiated;
            s.params = Params::default();
            s.inputs = input_start();
            s.clock = Clock::default();
            s.plant = None;
            s.restored_pushes = None;
            s.joints = None;
            s.recording_started = false;
            s.inputs_set_before_start = false;
            s.start_state = None;
            s.start_reference = None;
            s.plan_logged = false;
            s.outputs = Outputs::default();
            s.outputs_valid = false;
            Ok(Status::Ok)
        })
    }

    /// Sets the external plant's start state (a restored FMU state); its reference is built
    /// again at the next tick.
    pub(crate) fn set_start_state(&mut self, start: Option<[f64; input::COM_COUNT]>) {
        self.start_state = start;
        self.start_reference = None;
    }

    /// With an external plant that set its measured state before the start: builds the
    /// reference from it unless built. The plan's durations and VRPs are kept; the first
    /// segment's start VRP is solved so that ξ_d(0) = x + b ẋ and x_d(0) = x, the measured
    /// state (`mcdcm_dcm::start_vrp`), as the plan itself starts from x_0 at rest.
    fn external_reference(&mut self) -> Result<(), String> {
        let (Some(st), None, Some(plan)) = (self.start_state, &self.start_reference, &self.plan)
        else {
            return Ok(());
        };
        let x = Vector3::new(st[0], st[1], st[2]);
        let v = Vector3::new(st[3], st[4], st[5]);
        let scenario = &plan.scenario;
        let b = plan.trajectory.b();
        let mut segments = Vec::new();
        mcdcm_planner::vrp_segments(&scenario.vrps, &plan.durations, &mut segments);
        let built = mcdcm_dcm::solve_start_vrp(b, x + v * b, scenario.xi_end, &mut segments)
            .and_then(|()| Trajectory::new(b, x, scenario.xi_end, &segments))
            .map_err(|e| {
                format!("the reference from the measured state x = {x:?} m, ẋ = {v:?} m/s: {e}")
            })?;
        self.start_reference = Some(built);
        Ok(())
    }

    /// Index k of the tick whose outputs hold at `time`: the last
    /// t_k = startTime + k controlPeriod ≤ time.
    fn tick_index(&self, time: f64) -> u64 {
        let t0 = self.clock.start_time;
        let period = self.params.control_period;
        ((time - t0) / period + 1e-6).floor().max(0.0) as u64
    }

    /// Plan time of the tick whose outputs hold now: k controlPeriod, since both plants start
    /// the plan at startTime.
    fn tick_plan_time(&self) -> f64 {
        self.tick_index(self.clock.time) as f64 * self.params.control_period
    }

    /// With the internal plant: brings the closed loop to tick `k`. The loop is reused when it
    /// belongs to the current plan, K_xi and controlPeriod and is not past `k`; when it is past
    /// `k` it goes back to its latest checkpoint at or before `k`; otherwise it is built again
    /// (tick 0). The ticks up to `k` are then run, which gives the same samples bit for bit.
    pub(crate) fn sync_plant(&mut self, k: u64) -> Result<(), String> {
        let Some(plan) = self.plan.clone() else {
            return Err("no plan: initialization has not completed".into());
        };
        let (k_xi, dt) = (self.params.k_xi, self.params.control_period);
        let model_error = self.params.model_error;
        let fits = self
            .plant
            .as_ref()
            .is_some_and(|p| p.fits(&plan, k_xi, dt, &model_error, self.params.calibrate));
        let mut reusable = fits && self.plant.as_ref().is_some_and(|p| p.last_tick() <= k);
        if fits && !reusable {
            let recording = self.plant.as_ref().is_some_and(InternalPlant::recording);
            let p = self.plant.as_mut().expect("fits");
            if let Some(from) = p.rewind_to(k)? {
                reusable = true;
                if recording {
                    let msg = "the recording ends here: the loop went back to an earlier tick";
                    self.log.log(Status::Ok, Category::Plant, msg);
                }
                let msg = format!("the closed loop went back to its checkpoint at tick {from}");
                self.log.log(Status::Ok, Category::Plant, &msg);
            }
        }
        let start = Instant::now();
        let mut built = false;
        if !reusable {
            if self.plant.as_ref().is_some_and(InternalPlant::recording) {
                let msg = "the recording ends here: restoring this state replays the loop";
                self.log.log(Status::Ok, Category::Plant, msg);
            }
            self.plant = None; // release the old world (and finish its recording) first
            let restored = self.restored_pushes.take();
            self.plant = Some(InternalPlant::new(
                plan,
                k_xi,
                dt,
                model_error,
                self.params.calibrate,
                self.push(),
                restored,
            )?);
            built = true;
        }
        let push = self.push();
        let p = self.plant.as_mut().expect("present");
        if let Some((log, until)) = self.restored_pushes.take() {
            p.set_pushes(log, until);
        }
        let (from, was_fallen) = (p.last_tick(), p.fallen());
        let logged = p.retime_events().len();
        let fell_at = p.advance_to(k, push)?;
        if self.log.enabled(Status::Ok, Category::Events) {
            for e in p.retime_events().iter().skip(logged) {
                self.log
                    .log(Status::Ok, Category::Events, &retime_message(e));
            }
        }
        if built && self.log.enabled(Status::Ok, Category::Plant) {
            let msg = format!(
                "built the closed loop on the internal plant (K_xi = {k_xi} 1/s, controlPeriod \
                 = {dt} s) and ran ticks 0..={k} in {:.3} s",
                start.elapsed().as_secs_f64()
            );
            self.log.log(Status::Ok, Category::Plant, &msg);
        }
        if !was_fallen && let Some(t) = fell_at {
            let msg = format!(
                "the simulated robot fell at plan time {t} s (tick {}..={k}); the simulation goes \
                 on",
                from + 1
            );
            self.log.log(Status::Ok, Category::Events, &msg);
        }
        Ok(())
    }

    /// The `push.*` inputs (N).
    fn push(&self) -> [f64; 3] {
        let mut f = [0.0; 3];
        f.copy_from_slice(&self.inputs[input::PUSH..input::PUSH + 3]);
        f
    }

    /// With `plant = joints`: builds the controller unless the instance has one of the current
    /// plan, K_xi and controlPeriod (at tick 0 when built).
    fn ensure_joints(&mut self) -> Result<(), String> {
        let Some(plan) = self.plan.clone() else {
            return Err("no plan: initialization has not completed".into());
        };
        let (k_xi, dt) = (self.params.k_xi, self.params.control_period);
        if !self
            .joints
            .as_ref()
            .is_some_and(|j| j.fits(&plan, k_xi, dt, self.params.calibrate))
        {
            self.joints = Some(JointsPlant::new(plan, k_xi, dt, self.params.calibrate)?);
            self.outputs_valid = false;
        }
        Ok(())
    }

    /// Computes the outputs of the current tick unless they are up to date.
    fn ensure_outputs(&mut self) -> Result<(), String> {
        if self.outputs_valid {
            return Ok(());
        }
        // In the Error state the outputs are those of the last successful communication point
        // (computed before the failing call, see `keep_outputs`); there are none when the error
        // came before the first one.
        if self.state == State::Error {
            return Err(
                "no output values: the error came before any communication point's \
                        outputs were computed"
                    .into(),
            );
        }
        if self.state == State::InitializationMode {
            self.ensure_plan()?;
        }
        if self.params.plant == PlantInterface::Internal {
            self.sync_plant(self.tick_index(self.clock.time))?;
            let p = self.plant.as_ref().expect("synced");
            p.fill(&mut self.outputs);
            self.outputs_valid = true;
            return Ok(());
        }
        self.plant = None;
        if self.params.plant == PlantInterface::Joints {
            self.ensure_joints()?;
            let j = self.joints.as_mut().expect("ensured");
            j.tick(&self.inputs, &mut self.outputs)?;
            self.outputs_valid = true;
            return Ok(());
        }
        self.joints = None;
        let Some(plan) = self.plan.clone() else {
            return Err("no plan: initialization has not completed".into());
        };
        let x = Vector3::new(self.inputs[0], self.inputs[1], self.inputs[2]);
        let v = Vector3::new(self.inputs[3], self.inputs[4], self.inputs[5]);
        let t_k = self.tick_plan_time();
        if self.state != State::InitializationMode {
            self.external_reference()?;
        }
        let reference = match &self.start_reference {
            Some(r) if self.state != State::InitializationMode => r,
            _ => &plan.trajectory,
        };
        self.controller.tick(
            &plan,
            reference,
            self.params.k_xi,
            t_k,
            &x,
            &v,
            &mut self.outputs,
        );
        self.outputs_valid = true;
        let status = self.outputs.ints[crate::variables::int_out::STATUS];
        if status & crate::variables::STATUS_QP_FAILED != 0 {
            let msg = format!(
                "the wrench QP stopped without an optimum at plan time {t_k} s (status bit 4): \
                 the contact wrenches are zero for this tick"
            );
            self.log.log(Status::Warning, Category::Warning, &msg);
        }
        Ok(())
    }

    /// Computes the outputs of the current communication point before fmi2DoStep advances the
    /// internal plant (a later tick may fail), so that after an error the getters return the
    /// outputs of the last successful communication point, computed, not stale. (Other calls
    /// fail before they change anything, and [`Self::call`] computes the outputs then.) With
    /// the internal plant this is a copy of the last tick's sample.
    fn keep_outputs(&mut self) -> Result<(), String> {
        if self.state == State::StepComplete && self.params.plant == PlantInterface::Internal {
            self.ensure_outputs()?;
        }
        Ok(())
    }

    fn var_checked(vr: u32, ty: VarType) -> Result<&'static crate::variables::Var, String> {
        let v = by_vr(vr).ok_or_else(|| format!("unknown value reference {vr}"))?;
        // An Enumeration is set and got as an Integer (FMI 2.0, 2.1.7).
        let as_integer = ty == VarType::Integer && v.ty == VarType::Enumeration;
        if v.ty != ty && !as_integer {
            return Err(format!(
                "value reference {vr} ('{}') is a {}, not a {}",
                v.name,
                v.ty.name(),
                ty.name()
            ));
        }
        Ok(v)
    }

    fn needs_outputs(vrs: &[u32]) -> bool {
        vrs.iter().any(|&vr| {
            matches!(
                by_vr(vr).map(|v| v.slot),
                Some(Slot::RealOut(_) | Slot::IntOut(_) | Slot::BoolOut(_))
            )
        })
    }

    /// fmi2GetReal.
    pub fn get_real(&mut self, vrs: &[u32], values: &mut [f64]) -> Status {
        self.call("fmi2GetReal", GETTERS, |s| {
            if Self::needs_outputs(vrs) {
                s.ensure_outputs()?;
            }
            for (vr, out) in vrs.iter().zip(values.iter_mut()) {
                let v = Self::var_checked(*vr, VarType::Real)?;
                *out = match v.slot {
                    Slot::Param(Param::KXi) => s.params.k_xi,
                    Slot::Param(Param::ControlPeriod) => s.params.control_period,
                    Slot::Param(Param::Margin) => s.params.margin,
                    Slot::Param(Param::Friction) => s.params.model_error.friction,
                    Slot::Param(Param::MassScale) => s.params.model_error.mass_scale,
                    Slot::Param(Param::ComOffset(i)) => s.params.model_error.com_offset[i],
                    Slot::Input(i) => s.inputs[i],
                    Slot::RealOut(i) => s.outputs.reals[i],
                    _ => unreachable!("the table gives Real variables only these slots"),
                };
            }
            Ok(Status::Ok)
        })
    }

    /// fmi2GetInteger.
    pub fn get_integer(&mut self, vrs: &[u32], values: &mut [i32]) -> Status {
        self.call("fmi2GetInteger", GETTERS, |s| {
            if Self::needs_outputs(vrs) {
                s.ensure_outputs()?;
            }
            for (vr, out) in vrs.iter().zip(values.iter_mut()) {
                let v = Self::var_checked(*vr, VarType::Integer)?;
                *out = match v.slot {
                    Slot::Param(Param::Seed) => s.params.seed,
                    Slot::Param(Param::Plant) => s.params.plant as i32,
                    Slot::IntOut(i) => s.outputs.ints[i],
                    _ => unreachable!("the table gives Integer variables only these slots"),
                };
            }
            Ok(Status::Ok)
        })
    }

    /// fmi2GetBoolean.
    pub fn get_boolean(&mut self, vrs: &[u32], values: &mut [bool]) -> Status {
        self.call("fmi2GetBoolean", GETTERS, |s| {
            if Self::needs_outputs(vrs) {
                s.ensure_outputs()?;
            }
            for (vr, out) in vrs.iter().zip(values.iter_mut()) {
                let v = Self::var_checked(*vr, VarType::Boolean)?;
                *out = match v.slot {
                    Slot::Param(Param::Calibrate) => s.params.calibrate,
                    Slot::BoolOut(i) => s.outputs.bools[i],
                    _ => unreachable!("the table gives Boolean variables only these slots"),
                };
            }
            Ok(Status::Ok)
        })
    }

    /// fmi2GetString: the values stay valid until the string is set again, Reset or FreeInstance.
    pub fn get_string(&mut self, vrs: &[u32], values: &mut [*const std::ffi::c_char]) -> Status {
        self.call("fmi2GetString", GETTERS, |s| {
            for (vr, out) in vrs.iter().zip(values.iter_mut()) {
                let v = Self::var_checked(*vr, VarType::String)?;
                *out = match v.slot {
                    Slot::Param(Param::Scenario) => s.params.scenario.as_ptr(),
                    Slot::Param(Param::RecordPath) => s.params.record_path.as_ptr(),
                    Slot::Param(Param::ScriptParams) => s.params.script_params.as_ptr(),
                    _ => unreachable!("the table gives String variables only these slots"),
                };
            }
            Ok(Status::Ok)
        })
    }

    /// Whether variable `v` may be set in the current state.
    fn settable(&self, v: &crate::variables::Var) -> Result<(), String> {
        match v.slot {
            Slot::Param(_) if self.state == State::StepComplete => Err(format!(
                "parameter '{}' is fixed after initialization; set it before \
                 fmi2ExitInitializationMode",
                v.name
            )),
            Slot::Param(_) | Slot::Input(_) => Ok(()),
            _ => Err(format!("'{}' is an output; outputs cannot be set", v.name)),
        }
    }

    /// fmi2SetReal.
    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Status {
        self.call("fmi2SetReal", SETTERS, |s| {
            // Every value is checked before any is set: a rejected call changes nothing.
            for (&vr, &x) in vrs.iter().zip(values) {
                let v = Self::var_checked(vr, VarType::Real)?;
                s.settable(v)?;
                if !x.is_finite() {
                    return Err(format!("'{}' = {x} is not finite", v.name));
                }
                match v.slot {
                    Slot::Param(Param::KXi) if x <= 0.0 => {
                        return Err(format!("K_xi = {x} 1/s must be positive (eq. 8)"));
                    }
                    Slot::Param(Param::ControlPeriod) if x <= 0.0 => {
                        return Err(format!("controlPeriod = {x} s must be positive"));
                    }
                    Slot::Param(Param::Margin)
                        if x != -1.0 && !mcdcm_planner::scenario::MARGIN_RANGE.contains(x) =>
                    {
                        return Err(format!(
                            "margin = {x} m must be -1 (the scenario's planner.margin) or in {}",
                            mcdcm_planner::scenario::MARGIN_RANGE
                        ));
                    }
                    Slot::Input(i) if i >= input::PUSH && x.abs() > MAX_PUSH => {
                        return Err(format!("'{}' = {x} N is beyond ±{MAX_PUSH:e} N", v.name));
                    }
                    Slot::Param(Param::Friction)
                    | Slot::Param(Param::MassScale)
                    | Slot::Param(Param::ComOffset(_)) => {
                        let mut e = s.params.model_error;
                        set_model_error(&mut e, v.slot, x);
                        if e.validate().is_err() {
                            let allowed = match v.slot {
                                Slot::Param(Param::Friction) => "(0, 2]",
                                Slot::Param(Param::MassScale) => "[0.5, 2]",
                                _ => "[-0.1, 0.1] m",
                            };
                            return Err(format!(
                                "'{}' = {x} is outside its allowed range {allowed}",
                                v.name
                            ));
                        }
                    }
                    Slot::Input(_) if x.abs() > MAX_INPUT => {
                        return Err(format!(
                            "'{}' = {x} is beyond ±{MAX_INPUT:e} (m, m/s): a measured CoM state \
                             the controller cannot act on (its force would overflow)",
                            v.name
                        ));
                    }
                    _ => {}
                }
            }
            for (&vr, &x) in vrs.iter().zip(values) {
                let v = Self::var_checked(vr, VarType::Real)?;
                match v.slot {
                    Slot::Param(Param::KXi) => s.params.k_xi = x,
                    Slot::Param(Param::ControlPeriod) => s.params.control_period = x,
                    Slot::Param(Param::Margin) => s.params.margin = x,
                    Slot::Param(Param::Friction | Param::MassScale | Param::ComOffset(_)) => {
                        set_model_error(&mut s.params.model_error, v.slot, x);
                    }
                    Slot::Input(i) => {
                        s.inputs[i] = x;
                        if i < input::COM_COUNT
                            && matches!(s.state, State::Instantiated | State::InitializationMode)
                        {
                            s.inputs_set_before_start = true;
                        }
                    }
                    _ => unreachable!("settable() admits only these slots"),
                }
                s.outputs_valid = false;
            }
            Ok(Status::Ok)
        })
    }

    /// fmi2SetInteger.
    pub fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Status {
        self.call("fmi2SetInteger", SETTERS, |s| {
            for (&vr, &x) in vrs.iter().zip(values) {
                let v = Self::var_checked(vr, VarType::Integer)?;
                s.settable(v)?;
                match v.slot {
                    Slot::Param(Param::Plant) if PlantInterface::from_value(x).is_none() => {
                        let items: Vec<String> = PLANT_INTERFACE
                            .iter()
                            .enumerate()
                            .map(|(i, (name, _))| format!("{} {name}", i + 1))
                            .collect();
                        return Err(format!(
                            "plant = {x} is not an item of PlantInterface: {}",
                            items.join(", ")
                        ));
                    }
                    Slot::Param(Param::Seed) if x < -1 => {
                        return Err(format!("seed = {x} must be -1 (the scenario's) or >= 0"));
                    }
                    _ => {}
                }
            }
            for (&vr, &x) in vrs.iter().zip(values) {
                let v = Self::var_checked(vr, VarType::Integer)?;
                match v.slot {
                    Slot::Param(Param::Plant) => {
                        s.params.plant = PlantInterface::from_value(x).expect("checked above");
                    }
                    _ => s.params.seed = x,
                }
                s.outputs_valid = false;
            }
            Ok(Status::Ok)
        })
    }

    /// fmi2SetBoolean.
    pub fn set_boolean(&mut self, vrs: &[u32], values: &[bool]) -> Status {
        self.call("fmi2SetBoolean", SETTERS, |s| {
            // The one Boolean parameter is `calibrate`; settable() refuses the outputs.
            for &vr in vrs.iter().take(values.len()) {
                let v = Self::var_checked(vr, VarType::Boolean)?;
                s.settable(v)?;
            }
            for (&vr, &x) in vrs.iter().zip(values) {
                let v = Self::var_checked(vr, VarType::Boolean)?;
                if v.slot == Slot::Param(Param::Calibrate) {
                    s.params.calibrate = x;
                    s.outputs_valid = false;
                }
            }
            Ok(Status::Ok)
        })
    }

    /// fmi2SetString: the value is copied (`None` is a NULL pointer).
    pub fn set_string(&mut self, vrs: &[u32], values: &[Option<&[u8]>]) -> Status {
        self.call("fmi2SetString", SETTERS, |s| {
            for (&vr, x) in vrs.iter().zip(values) {
                let v = Self::var_checked(vr, VarType::String)?;
                s.settable(v)?;
                let bytes = x.ok_or_else(|| format!("'{}' set to a NULL string", v.name))?;
                let text =
                    std::str::from_utf8(bytes).map_err(|_| format!("'{}' is not UTF-8", v.name))?;
                let value = CString::new(bytes).expect("a C string has no NUL");
                match v.slot {
                    Slot::Param(Param::RecordPath) => s.params.record_path = value,
                    Slot::Param(Param::ScriptParams) => {
                        parse_script_params(text)?;
                        s.params.script_params = value;
                        s.outputs_valid = false;
                    }
                    _ => {
                        if bytes.is_empty() {
                            return Err(format!("'{}' set to an empty string", v.name));
                        }
                        s.params.scenario = value;
                        s.outputs_valid = false;
                    }
                }
            }
            Ok(Status::Ok)
        })
    }

    /// fmi2DoStep.
    pub fn do_step(&mut self, t: f64, h: f64) -> Status {
        self.call("fmi2DoStep", STEP, |s| {
            s.keep_outputs()?;
            let end = s.clock.check_step(t, h)?;
            match s.params.plant {
                PlantInterface::Internal => s.sync_plant(s.tick_index(end))?,
                PlantInterface::Joints => {
                    let dt = s.params.control_period;
                    if !close(h, dt) {
                        return Err(format!(
                            "communication step size h = {h} s: with plant = joints every doStep \
                             is one controller tick, h = controlPeriod = {dt} s (set sensor.*, \
                             doStep(controlPeriod), read tau.*)"
                        ));
                    }
                    // The tick of this point, on the inputs as they are now, is committed.
                    s.ensure_outputs()?;
                    let j = s.joints.as_mut().expect("ensured by the outputs");
                    let logged = j.committed_retime_events();
                    j.commit();
                    if s.log.enabled(Status::Ok, Category::Events) {
                        let j = s.joints.as_ref().expect("present");
                        for e in j.controller().retimer().events().iter().skip(logged) {
                            s.log.log(Status::Ok, Category::Events, &retime_message(e));
                        }
                    }
                }
                PlantInterface::Com => {}
            }
            if s.log.enabled(Status::Ok, Category::Events) {
                if let Some(p) = &s.plan {
                    // Plan time: both plants start the plan at startTime.
                    let (t, end) = (t - s.clock.start_time, end - s.clock.start_time);
                    let (a, b) = (p.stance_at(t.min(p.total)), p.stance_at(end.min(p.total)));
                    if a != b {
                        let msg = format!("stance {a} -> {b} in the step ({t} s, {end} s]");
                        s.log.log(Status::Ok, Category::Events, &msg);
                    }
                    if t <= p.total && end > p.total {
                        let msg = format!("the plan ends at {} s", p.total);
                        s.log.log(Status::Ok, Category::Events, &msg);
                    }
                }
            }
            s.clock.time = end;
            s.outputs_valid = false;
            Ok(Status::Ok)
        })
    }

    /// fmi2GetRealStatus.
    pub fn get_real_status(&mut self, kind: i32, value: &mut f64) -> Status {
        self.last_successful_time(kind, value, |s| s.clock.time)
    }

    /// fmi2GetFMUstate: `reuse` is a snapshot to overwrite.
    pub fn get_fmu_state(
        &mut self,
        reuse: Option<&mut Snapshot>,
    ) -> Result<Option<Snapshot>, Status> {
        self.snapshot_into(reuse, |s| {
            if let Some(p) = s.plant.as_mut() {
                p.checkpoint();
            }
            Snapshot::of(s)
        })
    }

    /// fmi2SetFMUstate.
    pub fn set_fmu_state(&mut self, snap: &mut Snapshot) -> Status {
        self.call("fmi2SetFMUstate", ANY_BUT_FATAL, |s| {
            let plan = match &snap.plan {
                PlanRef::None => None,
                PlanRef::Built(p) => Some(p.clone()),
                PlanRef::Saved(saved) => {
                    let p = Arc::new(PlanData::rebuild(
                        saved.key.clone(),
                        s.resources.as_deref(),
                        saved.durations.clone(),
                        saved.transitions.clone(),
                        saved.total,
                    )?);
                    snap.plan = PlanRef::Built(p.clone());
                    Some(p)
                }
            };
            snap.restore_into(s, plan);
            match snap.joints() {
                Some(js) => {
                    s.ensure_joints()?;
                    s.joints.as_mut().expect("ensured").restore(js);
                    s.outputs_valid = false;
                }
                None => s.joints = None,
            }
            match snap.plant_tick() {
                Some(k) => {
                    // The loop continues only on the same push history.
                    if s.plant
                        .as_ref()
                        .is_some_and(|p| !p.same_pushes_up_to(snap.pushes(), k.min(p.last_tick())))
                    {
                        s.plant = None;
                    }
                    s.restored_pushes = Some((snap.pushes().clone(), k));
                    let start = Instant::now();
                    let from = s.plant.as_ref().map(|p| p.last_tick());
                    s.sync_plant(k)?;
                    if s.log.enabled(Status::Ok, Category::Plant) {
                        let how = match from {
                            Some(f) if f <= k => format!("continued from tick {f}"),
                            Some(_) if s.plant.is_some() => {
                                "went back to a checkpoint (logged above)".to_string()
                            }
                            _ => "rebuilt the closed loop and replayed from tick 0".to_string(),
                        };
                        let msg = format!(
                            "fmi2SetFMUstate: internal plant at tick {k}: {how} in {:.3} s",
                            start.elapsed().as_secs_f64()
                        );
                        s.log.log(Status::Ok, Category::Plant, &msg);
                    }
                }
                None => s.plant = None,
            }
            Ok(Status::Ok)
        })
    }

    /// Mask of the functions that need an initialized instance for the getters.
    pub const GETTER_MASK: u8 = GETTERS;
    /// Mask of the setters.
    pub const SETTER_MASK: u8 = SETTERS;
    /// Mask for fmi2GetRealOutputDerivatives.
    pub const OUTPUT_DERIVATIVE_MASK: u8 = mcdcm_fmi2::state::OUTPUT_DERIVATIVES;
}

/// The FMI functions of [`mcdcm_fmi2::ffi`] on this instance: each the method of the same
/// name above.
impl mcdcm_fmi2::Guarded for Instance {
    type Category = Category;

    fn state_mut(&mut self) -> &mut State {
        &mut self.state
    }

    fn logger(&self) -> &Logger {
        &self.log
    }

    /// A failing call changes nothing it has not already made the outputs for (see
    /// `keep_outputs`), so the outputs computed now are those of the last successful
    /// communication point, which the getters return in the Error state.
    fn before_error(&mut self, before: State) {
        if before == State::StepComplete {
            let _ = self.ensure_outputs();
        }
    }
}

impl mcdcm_fmi2::Model for Instance {
    type Snapshot = Snapshot;
    const MODEL_IDENTIFIER: &'static str = crate::model_description::MODEL_IDENTIFIER;

    fn check_guid(given: Option<&str>, _resources: Option<&std::path::Path>) -> Result<(), String> {
        mcdcm_fmi2::model::same_guid(given, crate::model_description::guid())
    }
    fn new(log: Logger, resources: Option<PathBuf>) -> Self {
        Instance::new(log, resources)
    }
    fn set_debug_logging(&mut self, on: bool, categories: &[String]) -> Status {
        Instance::set_debug_logging(self, on, categories)
    }
    fn setup_experiment(&mut self, start_time: f64, stop_time: Option<f64>) -> Status {
        Instance::setup_experiment(self, start_time, stop_time)
    }
    fn enter_initialization_mode(&mut self) -> Status {
        Instance::enter_initialization_mode(self)
    }
    fn exit_initialization_mode(&mut self) -> Status {
        Instance::exit_initialization_mode(self)
    }
    fn terminate(&mut self) -> Status {
        Instance::terminate(self)
    }
    fn reset(&mut self) -> Status {
        Instance::reset(self)
    }
    fn get_real(&mut self, vrs: &[u32], values: &mut [f64]) -> Status {
        Instance::get_real(self, vrs, values)
    }
    fn get_integer(&mut self, vrs: &[u32], values: &mut [i32]) -> Status {
        Instance::get_integer(self, vrs, values)
    }
    fn get_boolean(&mut self, vrs: &[u32], values: &mut [bool]) -> Status {
        Instance::get_boolean(self, vrs, values)
    }
    fn get_string(&mut self, vrs: &[u32], values: &mut [*const std::ffi::c_char]) -> Status {
        Instance::get_string(self, vrs, values)
    }
    fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Status {
        Instance::set_real(self, vrs, values)
    }
    fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Status {
        Instance::set_integer(self, vrs, values)
    }
    fn set_boolean(&mut self, vrs: &[u32], values: &[bool]) -> Status {
        Instance::set_boolean(self, vrs, values)
    }
    fn set_string(&mut self, vrs: &[u32], values: &[Option<&[u8]>]) -> Status {
        Instance::set_string(self, vrs, values)
    }
    fn do_step(&mut self, t: f64, h: f64) -> Status {
        Instance::do_step(self, t, h)
    }
    fn get_real_status(&mut self, kind: i32, value: &mut f64) -> Status {
        Instance::get_real_status(self, kind, value)
    }
    fn get_fmu_state(&mut self, reuse: Option<&mut Snapshot>) -> Result<Option<Snapshot>, Status> {
        Instance::get_fmu_state(self, reuse)
    }
    fn set_fmu_state(&mut self, snapshot: &mut Snapshot) -> Status {
        Instance::set_fmu_state(self, snapshot)
    }
}

/// The log line of a re-timing event.
pub(crate) fn retime_message(e: &mcdcm_sim::RetimeEvent) -> String {
    let what = match e.kind {
        mcdcm_sim::RetimeKind::Hold => "the plan waits",
        mcdcm_sim::RetimeKind::Resume => "the plan goes on",
        mcdcm_sim::RetimeKind::GaveUp => "the plan goes on after the longest wait",
    };
    format!(
        "re-timing at t = {} s (plan time {} s): {what} before the lift-off of {} at plan time {} \
         s; |DCM error| {:.1} mm, allowed {:.1} mm",
        e.t_s,
        e.plan_time_s,
        e.limb,
        e.lift_off_s,
        1e3 * e.error_m,
        1e3 * e.allowed_m
    )
}
