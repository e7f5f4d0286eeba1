//! A fixed-step co-simulation master for FMI 2.0 co-simulation FMUs joined by an SSP
//! (`SystemStructure.ssd`), built on the `fmi` crate. Generic: it knows nothing of the FMUs it
//! runs beyond their model descriptions.
//!
//! # What a run does
//!
//! 1. **Load and check** ([`System::load`]): the SSD's components, connectors, connections,
//!    inline parameter values and default experiment; each FMU's `modelDescription.xml`.
//!    Every connector must name a variable of its FMU with the causality of its kind and
//!    (when declared) its type; a connection runs from an output to an input of the same
//!    type; an input has one source. Any error names the file, line and element, and nothing
//!    is instantiated or written.
//! 2. **Instantiate** each FMU (the fmi crate unpacks it), `fmi2SetupExperiment(t_0, t_end)`,
//!    set the parameter values (SSD bindings, then `--param` overrides),
//!    `fmi2EnterInitializationMode`.
//! 3. **Initialize until the values settle**: one pass reads every direct-feedthrough-free
//!    output, then visits the components in the order below, setting each one's connected
//!    inputs whose source has already been read and reading its other outputs. Passes repeat
//!    until one changes no value bit-wise (at most [`Settings::max_init_passes`], else
//!    [`CosimError::NotSettled`] naming a signal that still moves). An input is never set from
//!    a source not yet read, so no FMU sees a placeholder such as a zero quaternion.
//!    `fmi2ExitInitializationMode`.
//! 4. **Step** with fixed h from t_0 to t_N = t_0 + N h, N = ⌊(t_end − t_0)/h⌋ (t_k =
//!    t_0 + k h, not accumulated). At each communication point t_k the master *exchanges*,
//!    writes the row of t_k, then calls `fmi2DoStep(t_k, h)` on each component in order.
//!
//! # The exchange at t_k
//!
//! With y = f(x, u) at a communication point (outputs from the state and, for a
//! direct-feedthrough output, the inputs at that point), the inputs of t_k are what
//! `fmi2DoStep(t_k, h)` integrates over [t_k, t_k+1] (held constant: zero-order hold).
//!
//! - **Gauss–Seidel** (default): read every direct-feedthrough-free output (fixed once each
//!   FMU is at t_k); then for each component in the dependency order, set its inputs from
//!   their sources' current values and read its direct-feedthrough outputs. Every input at t_k
//!   then carries its source's value *at t_k*, and no step lags unless an algebraic loop had
//!   to be cut ([`Order::delayed`]). For a plant P whose state outputs are feedthrough-free
//!   and a controller C whose command depends on its measured inputs, this is exactly a
//!   sampled loop: C's tick at t_k reads P's state at t_k, its command acts over
//!   [t_k, t_k+1].
//! - **Jacobi**: read every output at t_k first (a direct-feedthrough output still computed
//!   from the inputs of t_{k−1}), then set every input: each FMU steps on the values of the
//!   previous communication point, and every direct-feedthrough path lags one step.
//!
//! # The order
//!
//! See [`order`]: a connection A.y → B.u whose y depends directly on a connected input of A
//! puts A before B; the order is the topological order of these edges (ties by document
//! order); a cycle is cut at its first component in document order and the connections into
//! it from the cycle are delayed by one step.
//!
//! # Results and cost
//!
//! [`run_to_dir`] writes `DIR/results.csv`: `time` and every connected signal, named by its
//! source `component.connector` (an input carries its source's value), Reals in the shortest
//! round-trip form (ryu), one row per communication point t_0 … t_N. It is written to
//! `results.csv.partial` and renamed at the end; on an error nothing stays. An fmi2Discard from
//! doStep or a `stop_on` signal turning non-zero ends the run as an [`Outcome`] with the rows up
//! to there. Value references are resolved once into batches (one get/set call per component
//! and type); a step allocates nothing. [`Report`] gives the time inside `fmi2DoStep` against
//! the whole loop (the master's own share: gets, sets, rows).

pub mod archive;
pub mod error;
pub mod fmu_log;
pub mod master;
pub mod model_description;
pub mod order;
pub mod ssd;
pub mod system;
pub mod value;
mod xml;

use std::io::BufWriter;
use std::path::Path;

pub use error::{CosimError, Pos, Result};
pub use master::{Master, Outcome, Report, Scheme, Settings};
pub use order::Order;
pub use system::{Link, System};

/// The results file's name in the output directory.
pub const RESULTS: &str = "results.csv";

/// Loads nothing itself: instantiates `system` with `settings`, runs it and writes
/// `dir/results.csv`. On an error no file (and no directory it created) remains.
pub fn run_to_dir(
    system: &System,
    settings: &Settings,
    dir: &Path,
    progress: &mut dyn FnMut(f64, f64),
) -> Result<Report> {
    let existed = dir.exists();
    let io = |p: &Path, e: std::io::Error| CosimError::Io {
        path: p.to_path_buf(),
        message: e.to_string(),
    };
    // Everything that can be checked before a file is written.
    let master = Master::new(system, settings)?;
    std::fs::create_dir_all(dir).map_err(|e| io(dir, e))?;
    let partial = dir.join(format!("{RESULTS}.partial"));
    let cleanup = |partial: &Path| {
        let _ = std::fs::remove_file(partial);
        if !existed {
            let _ = std::fs::remove_dir(dir);
        }
    };
    let file = match std::fs::File::create(&partial) {
        Ok(f) => f,
        Err(e) => {
            cleanup(&partial);
            return Err(io(&partial, e));
        }
    };
    let mut out = BufWriter::with_capacity(1 << 20, file);
    match master.run(&mut out, progress) {
        Ok(report) => {
            drop(out);
            let target = dir.join(RESULTS);
            std::fs::rename(&partial, &target).map_err(|e| {
                cleanup(&partial);
                io(&target, e)
            })?;
            Ok(report)
        }
        Err(e) => {
            drop(out);
            cleanup(&partial);
            Err(e)
        }
    }
}
