//! FMU states: everything that makes an instance's future — state machine, parameters, the
//! torques set, the clock and the plant — and its byte form.
//!
//! In memory a snapshot holds a clone of the plant (the rapier world with its contact and
//! solver state), so restoring it continues bit-identically. Serialized, the plant is the
//! scenario it was built from and the torques of every plant step since: restoring rebuilds
//! the plant (planning the scenario for its initial posture) and replays those steps, which
//! gives the same state bit for bit because a plant is a deterministic function of its
//! scenario and its torques. The bytes are little-endian:
//!
//! ```text
//! magic u64 | version u32 | state u8 | scenario (u32 length, UTF-8) | step f64 | tau 24 × f64
//! | startTime f64 | stopTime defined u8, f64 | time f64
//! | built u8 [scenario built from (u32 length, UTF-8) | steps u64 | steps × 24 × f64]
//! ```

use std::ffi::CString;

use mcdcm_fmi2::{ModelSnapshot, State};
use mcdcm_plant::NUM_JOINTS;

use crate::instance::{Clock, Instance, Params};
use crate::simulation::Simulation;

/// Magic number of a ToroPlant FMU state ("TOROPST1").
pub const SNAPSHOT_MAGIC: u64 = 0x544f_524f_5053_5431;
const VERSION: u32 = 1;

/// A saved FMU state.
#[derive(Clone)]
pub struct Snapshot {
    /// [`SNAPSHOT_MAGIC`]: first, so a pointer can be checked.
    pub magic: u64,
    state: State,
    params: Params,
    tau: [f64; NUM_JOINTS],
    clock: Clock,
    /// The scenario the plant was built from, when it was.
    built: Option<CString>,
    /// The plant (in memory; `None` after deserializing until the first restore).
    sim: Option<Simulation>,
    history: Vec<[f64; NUM_JOINTS]>,
}

impl Snapshot {
    /// The state of `inst` now.
    pub fn of(inst: &Instance) -> Snapshot {
        Snapshot {
            magic: SNAPSHOT_MAGIC,
            state: inst.state,
            params: inst.params.clone(),
            tau: inst.tau,
            clock: inst.clock,
            built: inst.sim.as_ref().map(|(s, _)| s.clone()),
            sim: inst.sim.as_ref().map(|(_, s)| s.clone()),
            history: inst.history.clone(),
        }
    }

    /// Plant steps since the plant was built.
    pub fn steps(&self) -> usize {
        self.history.len()
    }

    /// Puts `inst` in this state (rebuilding and replaying the plant when only its torques
    /// are known, and keeping the plant built so for the next restore). On an error `inst` is
    /// unchanged.
    pub fn restore_into(&mut self, inst: &mut Instance) -> Result<(), String> {
        let sim = match (&self.built, &self.sim) {
            (None, _) => None,
            (Some(from), Some(sim)) => Some((from.clone(), sim.clone())),
            (Some(from), None) => {
                let saved = std::mem::replace(&mut inst.params.scenario, from.clone());
                let saved_step = std::mem::replace(&mut inst.params.step, self.params.step);
                let mut fresh = inst.build();
                if let Ok(sim) = fresh.as_mut() {
                    for tau in &self.history {
                        if let Err(e) = sim.step(tau, self.params.step) {
                            fresh = Err(e);
                            break;
                        }
                    }
                }
                inst.params.scenario = saved;
                inst.params.step = saved_step;
                let sim = fresh?;
                self.sim = Some(sim.clone());
                Some((from.clone(), sim))
            }
        };
        inst.state = self.state;
        inst.params = self.params.clone();
        inst.tau = self.tau;
        inst.clock = self.clock;
        inst.sim = sim;
        inst.history.clear();
        inst.history.extend_from_slice(&self.history);
        inst.invalidate_outputs();
        Ok(())
    }
}

fn put_str(b: &mut Vec<u8>, s: &CString) {
    let s = s.as_bytes();
    b.extend_from_slice(&(s.len() as u32).to_le_bytes());
    b.extend_from_slice(s);
}

/// The shared state reader, with the field being read named in a truncation's message.
struct Reader<'a>(mcdcm_fmi2::bytes::Reader<'a>);

impl<'a> Reader<'a> {
    fn take(&mut self, n: usize, what: &str) -> Result<&'a [u8], String> {
        self.0.take(n).map_err(|t| {
            format!(
                "FMU state of {} bytes ends inside {what} (at byte {})",
                t.len, t.at
            )
        })
    }
    fn u8(&mut self, what: &str) -> Result<u8, String> {
        Ok(self.take(1, what)?[0])
    }
    fn u32(&mut self, what: &str) -> Result<u32, String> {
        Ok(u32::from_le_bytes(
            self.take(4, what)?.try_into().expect("4 bytes"),
        ))
    }
    fn u64(&mut self, what: &str) -> Result<u64, String> {
        Ok(u64::from_le_bytes(
            self.take(8, what)?.try_into().expect("8 bytes"),
        ))
    }
    fn f64(&mut self, what: &str) -> Result<f64, String> {
        Ok(f64::from_bits(self.u64(what)?))
    }
    fn string(&mut self, what: &str) -> Result<CString, String> {
        let n = self.u32(what)? as usize;
        let s = self.take(n, what)?;
        std::str::from_utf8(s).map_err(|_| format!("FMU state: {what} is not UTF-8"))?;
        CString::new(s).map_err(|_| format!("FMU state: {what} holds a NUL byte"))
    }
}

impl ModelSnapshot for Snapshot {
    fn is_ours(&self) -> bool {
        self.magic == SNAPSHOT_MAGIC
    }

    fn check_serializable(&self) -> Result<(), String> {
        Ok(())
    }

    fn serialize(&self) -> Vec<u8> {
        let mut b = Vec::with_capacity(256 + self.history.len() * NUM_JOINTS * 8);
        b.extend_from_slice(&self.magic.to_le_bytes());
        b.extend_from_slice(&VERSION.to_le_bytes());
        b.push(self.state as u8);
        put_str(&mut b, &self.params.scenario);
        b.extend_from_slice(&self.params.step.to_bits().to_le_bytes());
        for t in self.tau {
            b.extend_from_slice(&t.to_bits().to_le_bytes());
        }
        b.extend_from_slice(&self.clock.start_time.to_bits().to_le_bytes());
        b.push(self.clock.stop_time.is_some() as u8);
        b.extend_from_slice(&self.clock.stop_time.unwrap_or(0.0).to_bits().to_le_bytes());
        b.extend_from_slice(&self.clock.time.to_bits().to_le_bytes());
        match &self.built {
            None => b.push(0),
            Some(from) => {
                b.push(1);
                put_str(&mut b, from);
                b.extend_from_slice(&(self.history.len() as u64).to_le_bytes());
                for tau in &self.history {
                    for t in tau {
                        b.extend_from_slice(&t.to_bits().to_le_bytes());
                    }
                }
            }
        }
        b
    }

    fn deserialize(bytes: &[u8]) -> Result<Snapshot, String> {
        let mut r = Reader(mcdcm_fmi2::bytes::Reader::new(bytes));
        let magic = r.u64("the magic number")?;
        if magic != SNAPSHOT_MAGIC {
            return Err(format!(
                "not a ToroPlant FMU state (magic {magic:#018x}, expected {SNAPSHOT_MAGIC:#018x})"
            ));
        }
        let version = r.u32("the version")?;
        if version != VERSION {
            return Err(format!(
                "ToroPlant FMU state version {version}, this FMU reads {VERSION}"
            ));
        }
        let bits = r.u8("the state")?;
        let state = State::from_bits(bits)
            .ok_or_else(|| format!("FMU state: {bits} is not a state of the state machine"))?;
        let scenario = r.string("scenario")?;
        let step = r.f64("step")?;
        let mut tau = [0.0; NUM_JOINTS];
        for t in &mut tau {
            *t = r.f64("tau")?;
        }
        let start_time = r.f64("startTime")?;
        let has_stop = r.u8("stopTime")? != 0;
        let stop = r.f64("stopTime")?;
        let time = r.f64("time")?;
        let (built, history) = match r.u8("the plant flag")? {
            0 => (None, Vec::new()),
            _ => {
                let from = r.string("the scenario the plant was built from")?;
                let n = r.u64("the step count")? as usize;
                let need = n.saturating_mul(NUM_JOINTS * 8);
                if need > r.0.remaining() {
                    return Err(format!(
                        "FMU state claims {n} plant steps but holds {} bytes after the count",
                        r.0.remaining()
                    ));
                }
                let mut h = Vec::with_capacity(n);
                for _ in 0..n {
                    let mut tau = [0.0; NUM_JOINTS];
                    for t in &mut tau {
                        *t = r.f64("the torque history")?;
                    }
                    h.push(tau);
                }
                (Some(from), h)
            }
        };
        if r.0.remaining() != 0 {
            return Err(format!(
                "FMU state has {} bytes after its end",
                r.0.remaining()
            ));
        }
        Ok(Snapshot {
            magic,
            state,
            params: Params { scenario, step },
            tau,
            clock: Clock {
                start_time,
                stop_time: has_stop.then_some(stop),
                time,
            },
            built,
            sim: None,
            history,
        })
    }
}
