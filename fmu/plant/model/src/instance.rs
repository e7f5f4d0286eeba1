//! One ToroPlant instance: the checked state machine of [`mcdcm_fmi2::state`] around a
//! [`Simulation`].
//!
//! **When the plant is built.** At fmi2ExitInitializationMode, or at the first getter of an
//! output in initialization mode (so a master that propagates values during initialization
//! reads the initial state: the robot at rest in the initial posture); setting `scenario` to
//! another value in initialization mode builds it again at the next need.
//!
//! **Steps.** fmi2DoStep(t, h) runs n = round(h / `step`) ≥ 1 plant steps of `step` under the
//! torques set before it (held over the whole step); h must equal n `step` within 1e-9
//! relative, t the current communication point. The outputs after it are the state at t + h.
//! The torques are checked when set: a NaN or infinite `tau.*` is fmi2Error naming the
//! variable and changes nothing.
//!
//! **Errors** put the instance in the Error state (Reset or SetFMUstate lead on); a failing
//! call changes nothing before it fails, except a plant step that fails inside fmi2DoStep (a
//! non-finite state), which leaves the plant where it failed.

use std::ffi::{CString, c_char};
use std::path::PathBuf;
use std::time::Instant;

use mcdcm_fmi2::state::{ANY_BUT_FATAL, GETTERS, INIT, INST, SETTERS, STEP};
use mcdcm_fmi2::{Guarded, Model, State, Status};
use mcdcm_plant::NUM_JOINTS;

use crate::logger::{Category, Logger};
use crate::model_description::{MODEL_IDENTIFIER, guid};
use crate::simulation::Simulation;
use crate::snapshot::Snapshot;
use crate::variables::{DEFAULT_SCENARIO, DEFAULT_STEP, Slot, Var, VarType, by_vr, out};

/// The parameter values.
#[derive(Debug, Clone, PartialEq)]
pub struct Params {
    /// `scenario` (a C string, so fmi2GetString can hand out a pointer into it).
    pub scenario: CString,
    /// `step` (s).
    pub step: f64,
}

impl Default for Params {
    fn default() -> Self {
        Params {
            scenario: CString::new(DEFAULT_SCENARIO).expect("no NUL"),
            step: DEFAULT_STEP,
        }
    }
}

/// The clock of the experiment (shared with the other model).
pub use mcdcm_fmi2::clock::Clock;
use mcdcm_fmi2::clock::TIME_EPS;

type Res = Result<Status, String>;

/// Plant steps of torque history reserved at most at initialization (24 × 8 bytes each, so
/// 25 MB): 131 s at 1 kHz.
pub const MAX_RESERVED_STEPS: usize = 1 << 17;

/// One FMU instance.
pub struct Instance {
    pub(crate) log: Logger,
    resources: Option<PathBuf>,
    pub(crate) state: State,
    pub(crate) params: Params,
    pub(crate) tau: [f64; NUM_JOINTS],
    pub(crate) clock: Clock,
    /// The plant, once built, and the scenario parameter it was built from.
    pub(crate) sim: Option<(CString, Simulation)>,
    /// The torques of every plant step so far (what a serialized state replays).
    pub(crate) history: Vec<[f64; NUM_JOINTS]>,
    outputs: [f64; out::COUNT],
    outputs_valid: bool,
}

impl Instance {
    /// A new instance in the Instantiated state.
    pub fn new(log: Logger, resources: Option<PathBuf>) -> Instance {
        Instance {
            log,
            resources,
            state: State::Instantiated,
            params: Params::default(),
            tau: [0.0; NUM_JOINTS],
            clock: Clock::default(),
            sim: None,
            history: Vec::new(),
            outputs: [0.0; out::COUNT],
            outputs_valid: false,
        }
    }

    /// The state.
    pub fn state(&self) -> State {
        self.state
    }

    /// The simulation, once built.
    pub fn simulation(&self) -> Option<&Simulation> {
        self.sim.as_ref().map(|(_, s)| s)
    }

    /// The plant of the current `scenario`, built when missing or made from another value.
    fn ensure_sim(&mut self) -> Result<&mut Simulation, String> {
        let fits = matches!(&self.sim, Some((s, _)) if *s == self.params.scenario);
        if !fits {
            self.sim = Some((self.params.scenario.clone(), self.build()?));
            self.history.clear();
            self.outputs_valid = false;
        }
        Ok(&mut self.sim.as_mut().expect("built above").1)
    }

    /// A fresh plant of the current `scenario`.
    pub(crate) fn build(&self) -> Result<Simulation, String> {
        let text = self.params.scenario.to_string_lossy().into_owned();
        let path =
            mcdcm_fmi2::resource::resource_path("scenario", &text, self.resources.as_deref())?;
        let start = Instant::now();
        let sim = Simulation::build(&path)?;
        if self.log.enabled(Status::Ok, Category::Plant) {
            let msg = format!(
                "built the plant of '{}' in {:.3} s (the scenario planned for its initial posture)",
                path.display(),
                start.elapsed().as_secs_f64()
            );
            self.log.log(Status::Ok, Category::Plant, &msg);
        }
        Ok(sim)
    }

    /// Marks the outputs as to be computed again.
    pub(crate) fn invalidate_outputs(&mut self) {
        self.outputs_valid = false;
    }

    fn ensure_outputs(&mut self) -> Result<(), String> {
        if self.outputs_valid {
            return Ok(());
        }
        let sim = if self.state == State::InitializationMode {
            self.ensure_sim()?
        } else {
            match &self.sim {
                Some((_, s)) => s,
                None => return Err("the plant is not built yet (no communication point)".into()),
            }
        };
        let mut o = [0.0; out::COUNT];
        sim.outputs(&mut o);
        self.outputs = o;
        self.outputs_valid = true;
        Ok(())
    }

    fn var(vr: u32, ty: VarType) -> Result<&'static Var, String> {
        let v = by_vr(vr).ok_or_else(|| format!("unknown value reference {vr}"))?;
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

    fn settable(&self, v: &Var) -> Result<(), String> {
        match v.slot {
            Slot::Scenario | Slot::Step if self.state == State::StepComplete => Err(format!(
                "parameter '{}' is fixed after initialization; set it before \
                 fmi2ExitInitializationMode",
                v.name
            )),
            Slot::Scenario | Slot::Step | Slot::Tau(_) => Ok(()),
            _ => Err(format!("'{}' is an output; outputs cannot be set", v.name)),
        }
    }

    fn experiment_step(&mut self, t: f64, h: f64) -> Res {
        let end = self.clock.check_step(t, h)?;
        let dt = self.params.step;
        let n = (h / dt).round();
        if n < 1.0 || (n * dt - h).abs() > TIME_EPS * h {
            return Err(format!(
                "communication step size h = {h} s is not a whole multiple of step = {dt} s \
                 (h / step = {})",
                h / dt
            ));
        }
        let tau = self.tau;
        let (_, sim) = self.sim.as_mut().expect("built at initialization");
        let was_fallen = sim.fallen();
        for _ in 0..n as u64 {
            sim.step(&tau, dt)?;
            self.history.push(tau);
        }
        if !was_fallen && sim.fallen() && self.log.enabled(Status::Ok, Category::Events) {
            let msg = format!("the torso tilted past the fall threshold in ({t} s, {end} s]");
            self.log.log(Status::Ok, Category::Events, &msg);
        }
        self.clock.time = end;
        self.outputs_valid = false;
        Ok(Status::Ok)
    }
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

    fn check_guid(given: Option<&str>, _resources: Option<&std::path::Path>) -> Result<(), String> {
        mcdcm_fmi2::model::same_guid(given, guid())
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
            s.state = State::InitializationMode;
            s.outputs_valid = false;
            Ok(Status::Ok)
        })
    }

    fn exit_initialization_mode(&mut self) -> Status {
        self.call("fmi2ExitInitializationMode", INIT, |s| {
            s.ensure_sim()?;
            // A known stop time sizes the torque history once (up to MAX_RESERVED_STEPS):
            // no allocation per step then; beyond it the history grows by doubling.
            if let Some(stop) = s.clock.stop_time {
                let n = ((stop - s.clock.start_time) / s.params.step).ceil() as usize + 1;
                s.history.reserve(n.min(MAX_RESERVED_STEPS));
            }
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
            s.params = Params::default();
            s.tau = [0.0; NUM_JOINTS];
            s.clock = Clock::default();
            s.sim = None;
            s.history = Vec::new();
            s.outputs_valid = false;
            Ok(Status::Ok)
        })
    }

    fn get_real(&mut self, vrs: &[u32], values: &mut [f64]) -> Status {
        self.call("fmi2GetReal", GETTERS, |s| {
            for &vr in vrs {
                if let Slot::Real(_) = Self::var(vr, VarType::Real)?.slot {
                    s.ensure_outputs()?;
                    break;
                }
            }
            for (&vr, o) in vrs.iter().zip(values.iter_mut()) {
                *o = match Self::var(vr, VarType::Real)?.slot {
                    Slot::Step => s.params.step,
                    Slot::Tau(i) => s.tau[i],
                    Slot::Real(i) => s.outputs[i],
                    _ => unreachable!("the table gives Real variables only these slots"),
                };
            }
            Ok(Status::Ok)
        })
    }

    fn get_integer(&mut self, vrs: &[u32], _values: &mut [i32]) -> Status {
        self.call("fmi2GetInteger", GETTERS, |_| match vrs.first() {
            Some(&vr) => Err(format!(
                "value reference {vr}: ToroPlant has no Integer variables"
            )),
            None => Ok(Status::Ok),
        })
    }

    fn get_boolean(&mut self, vrs: &[u32], values: &mut [bool]) -> Status {
        self.call("fmi2GetBoolean", GETTERS, |s| {
            for (&vr, o) in vrs.iter().zip(values.iter_mut()) {
                Self::var(vr, VarType::Boolean)?;
                s.ensure_outputs()?;
                *o = s.simulation().is_some_and(Simulation::fallen);
            }
            Ok(Status::Ok)
        })
    }

    fn get_string(&mut self, vrs: &[u32], values: &mut [*const c_char]) -> Status {
        self.call("fmi2GetString", GETTERS, |s| {
            for (&vr, o) in vrs.iter().zip(values.iter_mut()) {
                Self::var(vr, VarType::String)?;
                *o = s.params.scenario.as_ptr();
            }
            Ok(Status::Ok)
        })
    }

    fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Status {
        self.call("fmi2SetReal", SETTERS, |s| {
            // Every value is checked before any is set: a rejected call changes nothing.
            for (&vr, &x) in vrs.iter().zip(values) {
                let v = Self::var(vr, VarType::Real)?;
                s.settable(v)?;
                if !x.is_finite() {
                    return Err(format!("'{}' = {x} is not finite", v.name));
                }
                if v.slot == Slot::Step && x <= 0.0 {
                    return Err(format!("step = {x} s must be positive"));
                }
            }
            for (&vr, &x) in vrs.iter().zip(values) {
                match Self::var(vr, VarType::Real)?.slot {
                    Slot::Step => s.params.step = x,
                    Slot::Tau(i) => s.tau[i] = x,
                    _ => unreachable!("settable() admits only these slots"),
                }
            }
            Ok(Status::Ok)
        })
    }

    fn set_integer(&mut self, vrs: &[u32], _values: &[i32]) -> Status {
        self.call("fmi2SetInteger", SETTERS, |_| match vrs.first() {
            Some(&vr) => Err(format!(
                "value reference {vr}: ToroPlant has no Integer variables"
            )),
            None => Ok(Status::Ok),
        })
    }

    fn set_boolean(&mut self, vrs: &[u32], values: &[bool]) -> Status {
        self.call("fmi2SetBoolean", SETTERS, |s| {
            for &vr in vrs.iter().take(values.len()) {
                let v = Self::var(vr, VarType::Boolean)?;
                s.settable(v)?;
            }
            Ok(Status::Ok)
        })
    }

    fn set_string(&mut self, vrs: &[u32], values: &[Option<&[u8]>]) -> Status {
        self.call("fmi2SetString", SETTERS, |s| {
            let mut new = None;
            for (&vr, x) in vrs.iter().zip(values) {
                let v = Self::var(vr, VarType::String)?;
                s.settable(v)?;
                let bytes = x.ok_or_else(|| format!("'{}' set to a NULL string", v.name))?;
                std::str::from_utf8(bytes).map_err(|_| format!("'{}' is not UTF-8", v.name))?;
                if bytes.is_empty() {
                    return Err(format!("'{}' set to an empty string", v.name));
                }
                new = Some(CString::new(bytes).expect("a C string has no NUL"));
            }
            if let Some(value) = new {
                s.params.scenario = value;
                s.outputs_valid = false;
            }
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
            snap.restore_into(s)?;
            Ok(Status::Ok)
        })
    }
}
