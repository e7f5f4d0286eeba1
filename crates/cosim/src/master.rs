//! The fixed-step master: instantiation, parameter values, initialization until the
//! connections settle, Gauss–Seidel or Jacobi steps, the results rows and the timing.
//!
//! Value references are resolved once into per-component batches (one fmi2Get/SetReal,
//! Integer, Boolean call per batch); a step allocates nothing.

use std::ffi::CString;
use std::io::{Cursor, Write};
use std::time::{Duration, Instant};

use fmi::fmi2::Fmi2Error;
use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS};

use crate::archive::FmuFile;
use crate::error::{CosimError, Result};
use crate::fmu_log;
use crate::order::Order;
use crate::system::System;
use crate::value::{ScalarType, Value};

/// How the components exchange values at a communication point.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Scheme {
    /// Every input at t_k from its source's output at t_k, in the dependency order.
    GaussSeidel,
    /// Every output read at t_k before any input of t_k is set: direct-feedthrough paths lag
    /// one step.
    Jacobi,
}

/// What the run is asked for.
#[derive(Debug, Clone, PartialEq)]
pub struct Settings {
    /// Stop time (s); default: the SSD's DefaultExperiment, else the FMUs' (the latest).
    pub stop: Option<f64>,
    /// Communication step (s); default: the smallest FMU DefaultExperiment stepSize, else
    /// 1 ms.
    pub step: Option<f64>,
    /// Gauss–Seidel or Jacobi.
    pub scheme: Scheme,
    /// Signals `component.variable` that end the run, as an outcome, once non-zero (true).
    pub stop_on: Vec<String>,
    /// More signals to record besides the connected ones: `component.variable`, or
    /// `component.prefix*` for every output whose name starts with the prefix.
    pub record: Vec<String>,
    /// Passes over the connections in initialization mode before giving up.
    pub max_init_passes: usize,
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            stop: None,
            step: None,
            scheme: Scheme::GaussSeidel,
            stop_on: Vec::new(),
            record: Vec::new(),
            max_init_passes: 100,
        }
    }
}

/// How a run ended (not an error: the results are written).
#[derive(Debug, Clone, PartialEq)]
pub enum Outcome {
    /// Reached the stop time.
    Completed,
    /// A component answered fmi2Discard to doStep at `time`.
    Discarded {
        /// The component.
        component: String,
        /// The communication point of the refused step (s).
        time: f64,
        /// Its log messages.
        log: Vec<String>,
    },
    /// A `stop_on` signal became non-zero at `time`.
    Stopped {
        /// The signal.
        signal: String,
        /// When (s).
        time: f64,
    },
}

/// What a run did and what it cost.
#[derive(Debug, Clone, PartialEq)]
pub struct Report {
    /// How it ended.
    pub outcome: Outcome,
    /// Communication steps made.
    pub steps: usize,
    /// Rows written (communication points).
    pub rows: usize,
    /// Step size (s).
    pub h: f64,
    /// Start time (s).
    pub start: f64,
    /// Stop time asked for (s).
    pub stop: f64,
    /// The component order, `a -> b`.
    pub order: String,
    /// Delayed connections (algebraic loops cut), `from -> to`.
    pub delayed: Vec<String>,
    /// Passes over the connections in initialization mode.
    pub init_passes: usize,
    /// Wall time inside the FMUs' fmi2DoStep (s).
    pub do_step: Duration,
    /// Wall time inside the FMUs' fmi2Get/Set calls of the exchanges (s): part of the
    /// master's cost as counted here, although an FMU may compute there (a direct-feedthrough
    /// output evaluated when it is read).
    pub get_set: Duration,
    /// [`Report::get_set`] by component, in document order.
    pub get_set_by_component: Vec<(String, Duration)>,
    /// Wall time of the whole stepping loop (s): doStep, gets, sets, results rows, progress.
    pub total: Duration,
}

impl Report {
    /// The master's own share of the loop (everything but doStep), 0..1.
    pub fn master_share(&self) -> f64 {
        let t = self.total.as_secs_f64();
        if t > 0.0 {
            (t - self.do_step.as_secs_f64()).max(0.0) / t
        } else {
            0.0
        }
    }

    /// The master's share without the FMUs' get/set calls: its own bookkeeping and the
    /// results rows, 0..1.
    pub fn bookkeeping_share(&self) -> f64 {
        let t = self.total.as_secs_f64();
        if t > 0.0 {
            (t - self.do_step.as_secs_f64() - self.get_set.as_secs_f64()).max(0.0) / t
        } else {
            0.0
        }
    }

    /// Simulated time over wall time of the loop.
    pub fn real_time_factor(&self) -> f64 {
        self.steps as f64 * self.h / self.total.as_secs_f64().max(1e-12)
    }
}

/// Where a signal's value lives: the store of its kind and the index.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Slot {
    Real(usize),
    Int(usize),
    Bool(usize),
}

/// The values of every recorded signal, by kind.
#[derive(Debug, Clone, Default, PartialEq)]
struct Store {
    real: Vec<f64>,
    int: Vec<i32>,
    boolean: Vec<i32>,
}

/// A recorded signal: a source output (or a stop-on signal).
struct Signal {
    name: String,
    unit: usize,
    var: usize,
    slot: Slot,
    feedthrough: bool,
}

/// Value references and store indices of one kind, with a buffer for the FMI call.
#[derive(Default)]
struct Batch<T> {
    vrs: Vec<u32>,
    slots: Vec<usize>,
    buf: Vec<T>,
}

impl<T: Copy + Default> Batch<T> {
    fn push(&mut self, vr: u32, slot: usize) {
        self.vrs.push(vr);
        self.slots.push(slot);
        self.buf.push(T::default());
    }
}

/// Outputs or inputs of one component, by kind.
#[derive(Default)]
struct Batches {
    real: Batch<f64>,
    int: Batch<i32>,
    boolean: Batch<i32>,
}

impl Batches {
    fn push(&mut self, vr: u32, slot: Slot) {
        match slot {
            Slot::Real(i) => self.real.push(vr, i),
            Slot::Int(i) => self.int.push(vr, i),
            Slot::Bool(i) => self.boolean.push(vr, i),
        }
    }
}

/// One instantiated component. The instance is declared (so dropped) before the import, whose
/// temporary directory holds the FMU's binary and resources.
struct Runtime {
    inst: InstanceCS,
    _import: Fmi2Import,
    name: String,
    /// Direct-feedthrough-free outputs.
    free: Batches,
    /// Direct-feedthrough outputs.
    through: Batches,
    /// Connected inputs: value references and the store index of their source.
    inputs: Batches,
    /// Wall time inside this FMU's get/set calls of the exchanges.
    calls: Duration,
}

/// A system instantiated and initialized, at its start time.
pub struct Master {
    runtimes: Vec<Runtime>,
    order: Vec<usize>,
    order_text: String,
    delayed: Vec<String>,
    store: Store,
    signals: Vec<Signal>,
    stop_on: Vec<usize>,
    scheme: Scheme,
    start: f64,
    stop: f64,
    h: f64,
    steps: usize,
    init_passes: usize,
}

/// Runs `f`, adding its wall time to `acc`.
#[inline]
fn timed<T>(acc: &mut Duration, f: impl FnOnce() -> T) -> T {
    let t0 = Instant::now();
    let r = f();
    *acc += t0.elapsed();
    r
}

fn status(e: &Fmi2Error) -> &'static str {
    match e {
        Fmi2Error::Discard => "fmi2Discard",
        Fmi2Error::Fatal => "fmi2Fatal",
        _ => "fmi2Error",
    }
}

fn fmu_error(name: &str, call: impl Into<String>, time: f64, e: &Fmi2Error) -> CosimError {
    CosimError::Fmu {
        component: name.to_string(),
        call: call.into(),
        time,
        status: status(e),
        log: fmu_log::take(name),
    }
}

impl Runtime {
    /// Reads the `which` outputs into `store`; `timing` adds the call's time to `calls`.
    fn get(&mut self, which: Which, store: &mut Store, t: f64, timing: bool) -> Result<()> {
        let Runtime {
            inst,
            name,
            free,
            through,
            calls,
            ..
        } = self;
        let mut untimed = Duration::ZERO;
        let fmu = if timing { calls } else { &mut untimed };
        let b = match which {
            Which::Free => free,
            Which::Through => through,
        };
        if !b.real.vrs.is_empty() {
            timed(fmu, || inst.get_real(&b.real.vrs, &mut b.real.buf))
                .map_err(|e| fmu_error(name, "fmi2GetReal", t, &e))?;
            for (v, &s) in b.real.buf.iter().zip(&b.real.slots) {
                store.real[s] = *v;
            }
        }
        if !b.int.vrs.is_empty() {
            timed(fmu, || inst.get_integer(&b.int.vrs, &mut b.int.buf))
                .map_err(|e| fmu_error(name, "fmi2GetInteger", t, &e))?;
            for (v, &s) in b.int.buf.iter().zip(&b.int.slots) {
                store.int[s] = *v;
            }
        }
        if !b.boolean.vrs.is_empty() {
            timed(fmu, || inst.get_boolean(&b.boolean.vrs, &mut b.boolean.buf))
                .map_err(|e| fmu_error(name, "fmi2GetBoolean", t, &e))?;
            for (v, &s) in b.boolean.buf.iter().zip(&b.boolean.slots) {
                store.boolean[s] = i32::from(*v != 0);
            }
        }
        Ok(())
    }

    /// Sets the connected inputs from `store`, timed into `calls`.
    fn set_inputs(&mut self, store: &Store, t: f64) -> Result<()> {
        let Runtime {
            inst,
            name,
            inputs,
            calls,
            ..
        } = self;
        let fmu = calls;
        if !inputs.real.vrs.is_empty() {
            for (v, &s) in inputs.real.buf.iter_mut().zip(&inputs.real.slots) {
                *v = store.real[s];
            }
            timed(fmu, || inst.set_real(&inputs.real.vrs, &inputs.real.buf))
                .map_err(|e| fmu_error(name, "fmi2SetReal of the connected inputs", t, &e))?;
        }
        if !inputs.int.vrs.is_empty() {
            for (v, &s) in inputs.int.buf.iter_mut().zip(&inputs.int.slots) {
                *v = store.int[s];
            }
            timed(fmu, || inst.set_integer(&inputs.int.vrs, &inputs.int.buf))
                .map_err(|e| fmu_error(name, "fmi2SetInteger of the connected inputs", t, &e))?;
        }
        if !inputs.boolean.vrs.is_empty() {
            for (v, &s) in inputs.boolean.buf.iter_mut().zip(&inputs.boolean.slots) {
                *v = store.boolean[s];
            }
            timed(fmu, || {
                inst.set_boolean(&inputs.boolean.vrs, &inputs.boolean.buf)
            })
            .map_err(|e| fmu_error(name, "fmi2SetBoolean of the connected inputs", t, &e))?;
        }
        Ok(())
    }

    /// Sets only the inputs whose source has been read (initialization's first passes).
    fn set_known_inputs(&mut self, store: &Store, known: &Known, t: f64) -> Result<()> {
        let Runtime {
            inst, name, inputs, ..
        } = self;
        let pick = |vrs: &[u32], slots: &[usize], k: &[bool]| -> (Vec<u32>, Vec<usize>) {
            vrs.iter()
                .zip(slots)
                .filter(|(_, s)| k[**s])
                .map(|(v, s)| (*v, *s))
                .unzip()
        };
        let (vrs, slots) = pick(&inputs.real.vrs, &inputs.real.slots, &known.real);
        if !vrs.is_empty() {
            let vals: Vec<f64> = slots.iter().map(|&s| store.real[s]).collect();
            inst.set_real(&vrs, &vals)
                .map_err(|e| fmu_error(name, "fmi2SetReal of the connected inputs", t, &e))?;
        }
        let (vrs, slots) = pick(&inputs.int.vrs, &inputs.int.slots, &known.int);
        if !vrs.is_empty() {
            let vals: Vec<i32> = slots.iter().map(|&s| store.int[s]).collect();
            inst.set_integer(&vrs, &vals)
                .map_err(|e| fmu_error(name, "fmi2SetInteger of the connected inputs", t, &e))?;
        }
        let (vrs, slots) = pick(&inputs.boolean.vrs, &inputs.boolean.slots, &known.boolean);
        if !vrs.is_empty() {
            let vals: Vec<i32> = slots.iter().map(|&s| store.boolean[s]).collect();
            inst.set_boolean(&vrs, &vals)
                .map_err(|e| fmu_error(name, "fmi2SetBoolean of the connected inputs", t, &e))?;
        }
        Ok(())
    }

    fn mark(&self, which: Which, known: &mut Known) {
        let b = match which {
            Which::Free => &self.free,
            Which::Through => &self.through,
        };
        b.real.slots.iter().for_each(|&s| known.real[s] = true);
        b.int.slots.iter().for_each(|&s| known.int[s] = true);
        b.boolean
            .slots
            .iter()
            .for_each(|&s| known.boolean[s] = true);
    }
}

#[derive(Clone, Copy)]
enum Which {
    Free,
    Through,
}

/// Which store entries have been read (initialization).
struct Known {
    real: Vec<bool>,
    int: Vec<bool>,
    boolean: Vec<bool>,
}

impl Master {
    /// Instantiates every component of `system`, applies its parameter values, and
    /// initializes: in initialization mode the connections are propagated pass after pass
    /// (feedthrough-free outputs read, then each component in order has its inputs set from
    /// sources already read and its other outputs read) until a pass changes no value
    /// bit-wise. An input is never set before its source has been read, so no FMU sees a
    /// placeholder.
    pub fn new(system: &System, settings: &Settings) -> Result<Master> {
        fmu_log::install();
        let order = Order::of(system);
        let (start, stop, h, steps) = timing(system, settings)?;

        // Signals: every link source once, then the stop-on signals.
        let mut signals: Vec<Signal> = Vec::new();
        let mut store = Store::default();
        let mut slot_of = |unit: usize,
                           var: usize,
                           ft: bool,
                           signals: &mut Vec<Signal>|
         -> Result<usize> {
            if let Some(i) = signals.iter().position(|s| s.unit == unit && s.var == var) {
                return Ok(i);
            }
            let v = &system.units[unit].md.variables[var];
            let slot = match v.ty {
                ScalarType::Real => {
                    store.real.push(0.0);
                    Slot::Real(store.real.len() - 1)
                }
                ScalarType::Integer | ScalarType::Enumeration => {
                    store.int.push(0);
                    Slot::Int(store.int.len() - 1)
                }
                ScalarType::Boolean => {
                    store.boolean.push(0);
                    Slot::Bool(store.boolean.len() - 1)
                }
                ScalarType::String => {
                    return Err(CosimError::BadOption(format!(
                        "`{}` is a String: only Real, Integer and Boolean signals are exchanged",
                        system.signal_name(unit, var)
                    )));
                }
            };
            signals.push(Signal {
                name: system.signal_name(unit, var),
                unit,
                var,
                slot,
                feedthrough: ft,
            });
            Ok(signals.len() - 1)
        };
        for (l, &ft) in system.links.iter().zip(&order.feedthrough) {
            slot_of(l.from, l.from_var, ft, &mut signals)?;
        }
        let feedthrough_of = |unit: usize, var: usize| {
            system
                .links
                .iter()
                .filter(|l| l.to == unit)
                .any(|l| system.units[unit].md.depends_on(var, l.to_var))
        };
        let mut stop_on = Vec::new();
        for name in &settings.stop_on {
            let (unit, var) = resolve(system, name, "--stop-on")?;
            stop_on.push(slot_of(unit, var, feedthrough_of(unit, var), &mut signals)?);
        }
        for pattern in &settings.record {
            for (unit, var) in resolve_pattern(system, pattern)? {
                slot_of(unit, var, feedthrough_of(unit, var), &mut signals)?;
            }
        }

        let mut runtimes = Vec::with_capacity(system.units.len());
        for (ui, unit) in system.units.iter().enumerate() {
            let import: Fmi2Import = match &unit.fmu {
                FmuFile::Bytes(b) => fmi::import::new(Cursor::new(b.as_slice())),
                FmuFile::Path(p) => fmi::import::from_path(p),
            }
            .map_err(|e| CosimError::Import {
                component: unit.name.clone(),
                source_file: unit.source.clone(),
                message: e.to_string(),
            })?;
            let mut inst = import
                .instantiate_cs(&unit.name, false, false)
                .map_err(|e| CosimError::Import {
                    component: unit.name.clone(),
                    source_file: unit.source.clone(),
                    message: format!(
                        "fmi2Instantiate: {e}; the FMU logged: {:?}",
                        fmu_log::take(&unit.name)
                    ),
                })?;
            inst.setup_experiment(None, start, Some(stop))
                .map_err(|e| fmu_error(&unit.name, "fmi2SetupExperiment", start, &e))?;
            for (vi, value, origin) in &unit.parameters {
                let v = &unit.md.variables[*vi];
                let call = |f: &str| format!("{f} of parameter `{}` ({origin})", v.name);
                let r = match value {
                    Value::Real(x) => inst.set_real(&[v.vr], &[*x]).map(|_| ()),
                    Value::Integer(x) => inst.set_integer(&[v.vr], &[*x]).map(|_| ()),
                    Value::Boolean(x) => inst.set_boolean(&[v.vr], &[i32::from(*x)]).map(|_| ()),
                    Value::String(s) => {
                        let c = CString::new(s.as_str()).map_err(|_| {
                            CosimError::BadOption(format!(
                                "{origin}: `{}.{}`: the string holds a NUL byte",
                                unit.name, v.name
                            ))
                        })?;
                        inst.set_string(&[v.vr], &[c])
                    }
                };
                r.map_err(|e| {
                    fmu_error(
                        &unit.name,
                        call(&format!("fmi2Set{}", value.type_name())),
                        start,
                        &e,
                    )
                })?;
            }
            let mut rt = Runtime {
                inst,
                _import: import,
                name: unit.name.clone(),
                free: Batches::default(),
                through: Batches::default(),
                inputs: Batches::default(),
                calls: Duration::ZERO,
            };
            for s in signals.iter().filter(|s| s.unit == ui) {
                let vr = unit.md.variables[s.var].vr;
                if s.feedthrough {
                    rt.through.push(vr, s.slot);
                } else {
                    rt.free.push(vr, s.slot);
                }
            }
            for l in system.links.iter().filter(|l| l.to == ui) {
                let src = signals
                    .iter()
                    .find(|s| s.unit == l.from && s.var == l.from_var)
                    .expect("every link source has a signal");
                rt.inputs.push(unit.md.variables[l.to_var].vr, src.slot);
            }
            runtimes.push(rt);
        }
        for rt in &mut runtimes {
            rt.inst
                .enter_initialization_mode()
                .map_err(|e| fmu_error(&rt.name, "fmi2EnterInitializationMode", start, &e))?;
        }
        let mut master = Master {
            runtimes,
            order: order.components.clone(),
            order_text: order.describe(system),
            delayed: order
                .delayed
                .iter()
                .map(|&i| {
                    let l = &system.links[i];
                    format!(
                        "{} -> {}",
                        system.signal_name(l.from, l.from_var),
                        system.signal_name(l.to, l.to_var)
                    )
                })
                .collect(),
            store,
            signals,
            stop_on,
            scheme: settings.scheme,
            start,
            stop,
            h,
            steps,
            init_passes: 0,
        };
        master.settle(settings.max_init_passes)?;
        for rt in &mut master.runtimes {
            rt.inst
                .exit_initialization_mode()
                .map_err(|e| fmu_error(&rt.name, "fmi2ExitInitializationMode", start, &e))?;
        }
        Ok(master)
    }

    /// Initialization: passes over the connections until nothing changes.
    fn settle(&mut self, max_passes: usize) -> Result<()> {
        let t = self.start;
        let mut known = Known {
            real: vec![false; self.store.real.len()],
            int: vec![false; self.store.int.len()],
            boolean: vec![false; self.store.boolean.len()],
        };
        let mut previous: Option<Store> = None;
        for pass in 1..=max_passes.max(1) {
            for rt in &mut self.runtimes {
                rt.get(Which::Free, &mut self.store, t, false)?;
                rt.mark(Which::Free, &mut known);
            }
            for &c in &self.order {
                let rt = &mut self.runtimes[c];
                rt.set_known_inputs(&self.store, &known, t)?;
                rt.get(Which::Through, &mut self.store, t, false)?;
                rt.mark(Which::Through, &mut known);
            }
            let same = previous.as_ref().is_some_and(|p| same_bits(p, &self.store));
            if same {
                self.init_passes = pass;
                return Ok(());
            }
            previous = Some(self.store.clone());
        }
        let p = previous.expect("at least one pass");
        // Run one more pass to name a signal that still changes.
        let signal = self
            .signals
            .iter()
            .find(|s| !slot_same(&p, &self.store, s.slot))
            .map(|s| s.name.clone())
            .unwrap_or_default();
        let (before, after) = self
            .signals
            .iter()
            .find(|s| s.name == signal)
            .map(|s| (slot_text(&p, s.slot), slot_text(&self.store, s.slot)))
            .unwrap_or_default();
        Err(CosimError::NotSettled {
            iterations: max_passes,
            signal,
            before,
            after,
        })
    }

    /// The header of the results: `time` and every recorded signal.
    pub fn header(&self) -> String {
        let mut h = String::from("time");
        for s in &self.signals {
            h.push(',');
            h.push_str(&s.name);
        }
        h
    }

    /// The communication step (s).
    pub fn step_size(&self) -> f64 {
        self.h
    }

    /// The steps a complete run makes.
    pub fn steps(&self) -> usize {
        self.steps
    }

    /// The exchange at communication point `t`: every input set, every recorded output read.
    fn exchange(&mut self, t: f64) -> Result<()> {
        match self.scheme {
            Scheme::GaussSeidel => {
                for rt in &mut self.runtimes {
                    rt.get(Which::Free, &mut self.store, t, true)?;
                }
                for &c in &self.order {
                    let rt = &mut self.runtimes[c];
                    rt.set_inputs(&self.store, t)?;
                    rt.get(Which::Through, &mut self.store, t, true)?;
                }
            }
            Scheme::Jacobi => {
                for rt in &mut self.runtimes {
                    rt.get(Which::Free, &mut self.store, t, true)?;
                    rt.get(Which::Through, &mut self.store, t, true)?;
                }
                for &c in &self.order {
                    self.runtimes[c].set_inputs(&self.store, t)?;
                }
            }
        }
        Ok(())
    }

    fn write_row<W: Write>(
        &self,
        out: &mut W,
        t: f64,
        ryu: &mut ryu::Buffer,
    ) -> std::io::Result<()> {
        out.write_all(ryu.format(t).as_bytes())?;
        for s in &self.signals {
            out.write_all(b",")?;
            match s.slot {
                Slot::Real(i) => out.write_all(ryu.format(self.store.real[i]).as_bytes())?,
                Slot::Int(i) => write!(out, "{}", self.store.int[i])?,
                Slot::Bool(i) => write!(out, "{}", self.store.boolean[i])?,
            }
        }
        out.write_all(b"\n")
    }

    fn stopped(&self) -> Option<&str> {
        self.stop_on
            .iter()
            .map(|&i| &self.signals[i])
            .find_map(|s| {
                let on = match s.slot {
                    Slot::Real(i) => self.store.real[i] != 0.0,
                    Slot::Int(i) => self.store.int[i] != 0,
                    Slot::Bool(i) => self.store.boolean[i] != 0,
                };
                on.then_some(s.name.as_str())
            })
    }

    /// Runs from the start to the stop time, writing the header and one row per
    /// communication point (t_0 … t_N, the values exchanged there) to `out`, and calling
    /// `progress(t, stop)` about 200 times. An fmi2Discard from doStep or a stop-on signal
    /// ends the run as an [`Outcome`]; an fmi2Error is an error.
    pub fn run<W: Write>(
        mut self,
        out: &mut W,
        progress: &mut dyn FnMut(f64, f64),
    ) -> Result<Report> {
        let io = |e: std::io::Error| CosimError::Io {
            path: "results".into(),
            message: e.to_string(),
        };
        writeln!(out, "{}", self.header()).map_err(io)?;
        let mut ryu = ryu::Buffer::new();
        let every = (self.steps / 200).max(1);
        let mut do_step = Duration::ZERO;
        let clock = Instant::now();
        let mut outcome = Outcome::Completed;
        let mut steps = 0;
        let mut rows = 0;
        for k in 0..=self.steps {
            let t = self.start + k as f64 * self.h;
            self.exchange(t)?;
            self.write_row(out, t, &mut ryu).map_err(io)?;
            rows += 1;
            if let Some(signal) = self.stopped() {
                outcome = Outcome::Stopped {
                    signal: signal.to_string(),
                    time: t,
                };
                break;
            }
            if k == self.steps {
                break;
            }
            let mut discarded = None;
            for &c in &self.order {
                let rt = &mut self.runtimes[c];
                let t0 = Instant::now();
                let r = rt.inst.do_step(t, self.h, true);
                do_step += t0.elapsed();
                match r {
                    Ok(_) => {}
                    Err(Fmi2Error::Discard) => {
                        discarded = Some(c);
                        break;
                    }
                    Err(e) => return Err(fmu_error(&rt.name, "fmi2DoStep", t, &e)),
                }
            }
            if let Some(c) = discarded {
                let name = self.runtimes[c].name.clone();
                outcome = Outcome::Discarded {
                    log: fmu_log::take(&name),
                    component: name,
                    time: t,
                };
                break;
            }
            steps += 1;
            if k % every == 0 {
                progress(t + self.h, self.stop);
            }
        }
        let total = clock.elapsed();
        out.flush().map_err(io)?;
        for rt in &mut self.runtimes {
            // The run's result stands; a refusal to terminate is only reported in the log.
            let _ = rt.inst.terminate();
        }
        Ok(Report {
            outcome,
            steps,
            rows,
            h: self.h,
            start: self.start,
            stop: self.stop,
            order: self.order_text.clone(),
            delayed: self.delayed.clone(),
            init_passes: self.init_passes,
            do_step,
            get_set: self.runtimes.iter().map(|r| r.calls).sum(),
            get_set_by_component: self
                .runtimes
                .iter()
                .map(|r| (r.name.clone(), r.calls))
                .collect(),
            total,
        })
    }
}

/// `component.variable` as (unit, variable) indices; `flag` names the option in errors.
fn resolve(system: &System, name: &str, flag: &str) -> Result<(usize, usize)> {
    let bad = |m: String| CosimError::BadOption(format!("{flag} {name}: {m}"));
    let (c, v) = name
        .split_once('.')
        .ok_or_else(|| bad("expected COMPONENT.VARIABLE".to_string()))?;
    let unit = system
        .unit(c)
        .ok_or_else(|| bad(format!("no component `{c}`")))?;
    let (var, _) = system.units[unit]
        .md
        .variable(v)
        .ok_or_else(|| bad(format!("`{c}` has no variable `{v}`")))?;
    Ok((unit, var))
}

/// A `--record` pattern: one variable, or with a trailing `*` every output of the component
/// whose name starts with what precedes it (at least one).
fn resolve_pattern(system: &System, pattern: &str) -> Result<Vec<(usize, usize)>> {
    let Some(prefix) = pattern.strip_suffix('*') else {
        return Ok(vec![resolve(system, pattern, "--record")?]);
    };
    let bad = |m: String| CosimError::BadOption(format!("--record {pattern}: {m}"));
    let (c, v) = prefix
        .split_once('.')
        .ok_or_else(|| bad("expected COMPONENT.PREFIX*".to_string()))?;
    let unit = system
        .unit(c)
        .ok_or_else(|| bad(format!("no component `{c}`")))?;
    let found: Vec<(usize, usize)> = system.units[unit]
        .md
        .variables
        .iter()
        .enumerate()
        .filter(|(_, x)| {
            x.name.starts_with(v)
                && x.causality == crate::model_description::Causality::Output
                && x.ty != ScalarType::String
        })
        .map(|(i, _)| (unit, i))
        .collect();
    if found.is_empty() {
        return Err(bad(format!("`{c}` has no output starting with `{v}`")));
    }
    Ok(found)
}

fn same_bits(a: &Store, b: &Store) -> bool {
    a.real.len() == b.real.len()
        && a.real
            .iter()
            .zip(&b.real)
            .all(|(x, y)| x.to_bits() == y.to_bits())
        && a.int == b.int
        && a.boolean == b.boolean
}

fn slot_same(a: &Store, b: &Store, s: Slot) -> bool {
    match s {
        Slot::Real(i) => a.real[i].to_bits() == b.real[i].to_bits(),
        Slot::Int(i) => a.int[i] == b.int[i],
        Slot::Bool(i) => a.boolean[i] == b.boolean[i],
    }
}

fn slot_text(a: &Store, s: Slot) -> String {
    match s {
        Slot::Real(i) => format!("{:?}", a.real[i]),
        Slot::Int(i) => a.int[i].to_string(),
        Slot::Bool(i) => a.boolean[i].to_string(),
    }
}

/// Start, stop, step and step count of a run.
pub fn timing(system: &System, settings: &Settings) -> Result<(f64, f64, f64, usize)> {
    let start = system.start.unwrap_or(0.0);
    let stop = settings
        .stop
        .or(system.stop)
        .or_else(|| {
            system
                .units
                .iter()
                .filter_map(|u| u.md.stop_time)
                .reduce(f64::max)
        })
        .ok_or_else(|| {
            CosimError::BadOption(
                "no stop time: give --stop (neither the SSD nor the FMUs have a DefaultExperiment stopTime)"
                    .to_string(),
            )
        })?;
    let h = settings
        .step
        .or_else(|| {
            system
                .units
                .iter()
                .filter_map(|u| u.md.step_size)
                .reduce(f64::min)
        })
        .unwrap_or(1e-3);
    if !(h.is_finite() && h > 0.0) {
        return Err(CosimError::BadOption(format!(
            "step {h} s: the step must be positive"
        )));
    }
    if !(stop.is_finite() && stop >= start) {
        return Err(CosimError::BadOption(format!(
            "stop time {stop} s is before the start time {start} s"
        )));
    }
    let steps = ((stop - start) / h + 1e-9).floor() as usize;
    Ok((start, stop, h, steps))
}
