//! FMU states (fmi2GetFMUstate and friends): a copy of everything that makes the instance's
//! future — state machine, parameters, inputs, clock, plan and outputs — and its byte form.
//!
//! In memory a snapshot shares the built plan (`Arc`). Serialized, the plan is its scenario
//! parameter, seed, durations, transitions and total; a fresh instance rebuilds the trajectory
//! and timeline from them (closed forms, no planning) when the state is set. The controller has
//! no memory beyond that (its QP runs without warm start), so a restored instance continues
//! bit-identically.
//!
//! A state of `plant = joints` keeps the controller's committed state (observer, QP warm
//! start, fallback) and tick count, in memory only: it has no byte form.
//!
//! A state of the internal plant records only its tick count k (fmi2GetFMUstate also keeps a
//! checkpoint of the loop at k, in the instance, see [`crate::internal_plant`]). Setting the
//! state brings the instance's closed loop to tick k: it continues the loop it has when that
//! belongs to the same plan and parameters and is not past k; else it goes back to the loop's
//! latest checkpoint at or before k; else it builds the loop again and replays ticks 0..=k.
//! The loop is deterministic, so every path gives bit-identical samples.

use std::ffi::CString;
use std::sync::Arc;

use crate::controller::Outputs;
use crate::instance::{Clock, Instance, Params, State};
use crate::internal_plant::PushLog;
use crate::joints_plant::JointsState;
use crate::model_description::guid;
use crate::plan_data::{PlanData, PlanKey};
use crate::variables::{INPUT_COUNT, PlantInterface, bool_out, input, int_out, real_out};

/// A plan as saved in a snapshot.
#[derive(Clone)]
pub enum PlanRef {
    /// No plan yet.
    None,
    /// A built plan.
    Built(Arc<PlanData>),
    /// A deserialized plan, built at fmi2SetFMUstate.
    Saved(SavedPlan),
}

/// The data a plan is rebuilt from.
#[derive(Debug, Clone, PartialEq)]
pub struct SavedPlan {
    /// Scenario and seed.
    pub key: PlanKey,
    /// Segment durations (s).
    pub durations: Vec<f64>,
    /// Transition times (s).
    pub transitions: Vec<f64>,
    /// Total (s).
    pub total: f64,
}

/// Tells a pointer handed out as fmi2FMUstate from garbage.
pub const SNAPSHOT_MAGIC: u64 = 0x4d43_4443_4d53_5431; // "MCDCMST1"

/// A saved FMU state.
#[derive(Clone)]
pub struct Snapshot {
    /// [`SNAPSHOT_MAGIC`].
    pub magic: u64,
    state: State,
    params: Params,
    inputs: [f64; INPUT_COUNT],
    clock: Clock,
    /// The plan.
    pub plan: PlanRef,
    outputs: Outputs,
    outputs_valid: bool,
    /// The internal plant's last tick, when it has a closed loop.
    plant_tick: Option<u64>,
    /// Whether a measured input was set before the start.
    inputs_set_before_start: bool,
    /// The measured state the external plant's reference starts from.
    start_state: Option<[f64; input::COM_COUNT]>,
    /// With `plant = joints`: the controller's committed state and tick count (in memory only).
    joints: Option<JointsState>,
    /// The internal plant's `push.*` history up to its tick.
    pushes: PushLog,
}

impl Snapshot {
    /// The tick the internal plant was at, if the instance had one.
    pub fn plant_tick(&self) -> Option<u64> {
        self.plant_tick
    }

    /// The internal plant's push history.
    pub fn pushes(&self) -> &PushLog {
        &self.pushes
    }

    /// The joint-level controller's state, if the instance had one.
    pub fn joints(&self) -> Option<&JointsState> {
        self.joints.as_ref()
    }

    /// Whether this state has a byte form: not with `plant = joints` after initialization, whose
    /// controller state (the wrench QP's warm start among it) lives in memory only.
    pub fn check_serializable(&self) -> Result<(), String> {
        if self.joints.is_some() {
            return Err(
                "a state of plant = joints holds the whole-body controller's memory (force \
                        observer, wrench-QP warm start, fallback) in memory only: use \
                        fmi2GetFMUstate/fmi2SetFMUstate without serializing"
                    .into(),
            );
        }
        Ok(())
    }

    /// The state of `inst`.
    pub fn of(inst: &Instance) -> Snapshot {
        Snapshot {
            magic: SNAPSHOT_MAGIC,
            state: inst.state,
            params: inst.params.clone(),
            inputs: inst.inputs,
            clock: inst.clock,
            plan: inst.plan.clone().map_or(PlanRef::None, PlanRef::Built),
            outputs: inst.outputs,
            outputs_valid: inst.outputs_valid,
            plant_tick: inst.plant.as_ref().map(|p| p.last_tick()),
            inputs_set_before_start: inst.inputs_set_before_start,
            start_state: inst.start_state,
            joints: inst.joints.as_ref().map(|j| j.save()),
            pushes: inst
                .plant
                .as_ref()
                .map(|p| {
                    let k = p.last_tick();
                    p.pushes()
                        .iter()
                        .filter(|(j, _)| *j <= k)
                        .copied()
                        .collect()
                })
                .unwrap_or_default(),
        }
    }

    /// Puts this state into `inst`, with the plan already resolved.
    pub fn restore_into(&self, inst: &mut Instance, plan: Option<Arc<PlanData>>) {
        inst.state = self.state;
        inst.params = self.params.clone();
        inst.inputs = self.inputs;
        inst.clock = self.clock;
        inst.plan = plan;
        inst.outputs = self.outputs;
        inst.outputs_valid = self.outputs_valid;
        inst.inputs_set_before_start = self.inputs_set_before_start;
        inst.set_start_state(self.start_state);
    }

    /// The byte form (little endian).
    pub fn serialize(&self) -> Vec<u8> {
        let mut w = Writer(Vec::with_capacity(2048));
        w.0.extend_from_slice(b"MCDCMST1");
        w.str(guid());
        w.0.push(self.state as u8);
        w.str(self.params.scenario.to_str().unwrap_or(""));
        w.i32(self.params.seed);
        w.f64(self.params.k_xi);
        w.0.push(self.params.plant as u8);
        w.f64(self.params.control_period);
        w.str(self.params.record_path.to_str().unwrap_or(""));
        w.str(self.params.script_params.to_str().unwrap_or(""));
        w.f64(self.params.margin);
        let e = &self.params.model_error;
        for x in [
            e.friction,
            e.mass_scale,
            e.com_offset.x,
            e.com_offset.y,
            e.com_offset.z,
        ] {
            w.f64(x);
        }
        w.0.push(self.params.calibrate as u8);
        for x in self.inputs {
            w.f64(x);
        }
        w.f64(self.clock.start_time);
        w.0.push(self.clock.stop_time.is_some() as u8);
        w.f64(self.clock.stop_time.unwrap_or(0.0));
        w.f64(self.clock.time);
        let saved = match &self.plan {
            PlanRef::None => None,
            PlanRef::Built(p) => Some(SavedPlan {
                key: p.key.clone(),
                durations: p.durations.clone(),
                transitions: p.transitions.clone(),
                total: p.total,
            }),
            PlanRef::Saved(s) => Some(s.clone()),
        };
        w.0.push(saved.is_some() as u8);
        if let Some(s) = saved {
            w.str(&s.key.scenario);
            w.0.extend_from_slice(&s.key.seed.to_le_bytes());
            w.i32(s.key.requested_seed);
            w.str(&s.key.script_params);
            w.f64(s.key.requested_margin);
            w.vec(&s.durations);
            w.vec(&s.transitions);
            w.f64(s.total);
        }
        for x in self.outputs.reals {
            w.f64(x);
        }
        for x in self.outputs.ints {
            w.i32(x);
        }
        for x in self.outputs.bools {
            w.0.push(x as u8);
        }
        w.0.push(self.outputs_valid as u8);
        w.0.push(self.plant_tick.is_some() as u8);
        w.0.extend_from_slice(&self.plant_tick.unwrap_or(0).to_le_bytes());
        w.0.push(self.inputs_set_before_start as u8);
        w.0.push(self.start_state.is_some() as u8);
        for x in self.start_state.unwrap_or([0.0; input::COM_COUNT]) {
            w.f64(x);
        }
        w.0.extend_from_slice(&(self.pushes.len() as u64).to_le_bytes());
        for (k, f) in &self.pushes {
            w.0.extend_from_slice(&k.to_le_bytes());
            for x in f {
                w.f64(*x);
            }
        }
        w.0
    }

    /// Parses [`Snapshot::serialize`]'s bytes.
    pub fn deserialize(bytes: &[u8]) -> Result<Snapshot, String> {
        let mut r = Reader(mcdcm_fmi2::bytes::Reader::new(bytes));
        if r.take(8)? != b"MCDCMST1" {
            return Err("not a serialized MultiContactDcm state (bad header)".into());
        }
        let g = r.str()?;
        if g != guid() {
            return Err(format!(
                "serialized state of another FMU version (GUID {g}, this is {})",
                guid()
            ));
        }
        let state = State::from_bits(r.u8()?).ok_or("bad state byte")?;
        let scenario = CString::new(r.str()?).map_err(|_| "NUL in scenario")?;
        let params = Params {
            scenario,
            seed: r.i32()?,
            k_xi: r.f64()?,
            plant: PlantInterface::from_value(i32::from(r.u8()?)).ok_or("bad plant byte")?,
            control_period: r.f64()?,
            record_path: CString::new(r.str()?).map_err(|_| "NUL in recordPath")?,
            script_params: CString::new(r.str()?).map_err(|_| "NUL in scriptParams")?,
            margin: r.f64()?,
            model_error: mcdcm_plant::ModelError {
                friction: r.f64()?,
                mass_scale: r.f64()?,
                com_offset: nalgebra::Vector3::new(r.f64()?, r.f64()?, r.f64()?),
            },
            calibrate: r.u8()? != 0,
        };
        let mut inputs = [0.0; INPUT_COUNT];
        for x in &mut inputs {
            *x = r.f64()?;
        }
        let start_time = r.f64()?;
        let has_stop = r.u8()? != 0;
        let stop = r.f64()?;
        let time = r.f64()?;
        let clock = Clock {
            start_time,
            stop_time: has_stop.then_some(stop),
            time,
        };
        let plan = if r.u8()? != 0 {
            let scenario = r.str()?.to_string();
            let seed = u64::from_le_bytes(r.take(8)?.try_into().expect("8 bytes"));
            let requested_seed = r.i32()?;
            let script_params = r.str()?.to_string();
            let requested_margin = r.f64()?;
            PlanRef::Saved(SavedPlan {
                key: PlanKey {
                    scenario,
                    seed,
                    requested_seed,
                    script_params,
                    requested_margin,
                },
                durations: r.vec()?,
                transitions: r.vec()?,
                total: r.f64()?,
            })
        } else {
            PlanRef::None
        };
        let mut outputs = Outputs::default();
        for x in outputs.reals.iter_mut().take(real_out::COUNT) {
            *x = r.f64()?;
        }
        for x in outputs.ints.iter_mut().take(int_out::COUNT) {
            *x = r.i32()?;
        }
        for x in outputs.bools.iter_mut().take(bool_out::COUNT) {
            *x = r.u8()? != 0;
        }
        let outputs_valid = r.u8()? != 0;
        let has_plant = r.u8()? != 0;
        let tick = u64::from_le_bytes(r.take(8)?.try_into().expect("8 bytes"));
        let plant_tick = has_plant.then_some(tick);
        let inputs_set_before_start = r.u8()? != 0;
        let has_start = r.u8()? != 0;
        let mut start = [0.0; input::COM_COUNT];
        for x in &mut start {
            *x = r.f64()?;
        }
        let start_state = has_start.then_some(start);
        let n = u64::from_le_bytes(r.take(8)?.try_into().expect("8 bytes"));
        if n > (r.0.remaining() / 32) as u64 {
            return Err(format!("{n} push entries do not fit the state's bytes"));
        }
        let mut pushes = Vec::with_capacity(n as usize);
        for _ in 0..n {
            let k = u64::from_le_bytes(r.take(8)?.try_into().expect("8 bytes"));
            // The history is ordered by tick, as the plant logs it (it relies on that).
            if pushes.last().is_some_and(|(j, _)| *j >= k) {
                return Err(format!("push entry at tick {k} is out of tick order"));
            }
            pushes.push((k, [r.f64()?, r.f64()?, r.f64()?]));
        }
        if r.0.remaining() != 0 {
            return Err(format!(
                "{} trailing bytes after the state",
                r.0.remaining()
            ));
        }
        Ok(Snapshot {
            magic: SNAPSHOT_MAGIC,
            state,
            params,
            inputs,
            clock,
            plan,
            outputs,
            outputs_valid,
            plant_tick,
            inputs_set_before_start,
            start_state,
            joints: None,
            pushes,
        })
    }
}

struct Writer(Vec<u8>);

impl Writer {
    fn f64(&mut self, x: f64) {
        self.0.extend_from_slice(&x.to_le_bytes());
    }
    fn i32(&mut self, x: i32) {
        self.0.extend_from_slice(&x.to_le_bytes());
    }
    fn str(&mut self, s: &str) {
        self.0.extend_from_slice(&(s.len() as u32).to_le_bytes());
        self.0.extend_from_slice(s.as_bytes());
    }
    fn vec(&mut self, v: &[f64]) {
        self.0.extend_from_slice(&(v.len() as u32).to_le_bytes());
        for &x in v {
            self.f64(x);
        }
    }
}

/// The shared state reader, with this model's truncation message.
struct Reader<'a>(mcdcm_fmi2::bytes::Reader<'a>);

impl<'a> Reader<'a> {
    fn take(&mut self, n: usize) -> Result<&'a [u8], String> {
        self.0
            .take(n)
            .map_err(|t| format!("serialized state truncated at byte {} of {}", t.at, t.len))
    }
    fn u8(&mut self) -> Result<u8, String> {
        Ok(self.take(1)?[0])
    }
    fn u32(&mut self) -> Result<u32, String> {
        Ok(u32::from_le_bytes(
            self.take(4)?.try_into().expect("4 bytes"),
        ))
    }
    fn i32(&mut self) -> Result<i32, String> {
        Ok(i32::from_le_bytes(
            self.take(4)?.try_into().expect("4 bytes"),
        ))
    }
    fn f64(&mut self) -> Result<f64, String> {
        Ok(f64::from_le_bytes(
            self.take(8)?.try_into().expect("8 bytes"),
        ))
    }
    fn str(&mut self) -> Result<&'a str, String> {
        let n = self.u32()? as usize;
        std::str::from_utf8(self.take(n)?).map_err(|_| "string not UTF-8".to_string())
    }
    fn vec(&mut self) -> Result<Vec<f64>, String> {
        let n = self.u32()? as usize;
        if n > 1 << 20 {
            return Err(format!("implausible length {n}"));
        }
        (0..n).map(|_| self.f64()).collect()
    }
}

impl mcdcm_fmi2::ModelSnapshot for Snapshot {
    fn is_ours(&self) -> bool {
        self.magic == SNAPSHOT_MAGIC
    }
    fn check_serializable(&self) -> Result<(), String> {
        Snapshot::check_serializable(self)
    }
    fn serialize(&self) -> Vec<u8> {
        Snapshot::serialize(self)
    }
    fn deserialize(bytes: &[u8]) -> Result<Self, String> {
        Snapshot::deserialize(bytes)
    }
}
