//! # Rhai scripting of stance sequences and scenarios
//!
//! A script builds a scenario — contacts p_c with frames R_c (m; the frame's z axis is the
//! surface normal), stances σ_1 … σ_N with their reference VRPs ν_{d,i} (m), swings' via
//! points, the environment, planner and robot overrides — as a few lines of rhai, and ends with
//! the `Scenario` value it built. The host validates it with
//! [`mcdcm_planner::build_scenario`], the same checks a YAML file gets. A script may also call
//! `s.plan()` and inspect the result (feasible, durations T_j (s), transition times (s), total,
//! the failing constraint), e.g. to raise a VRP until the plan is feasible.
//!
//! Entry point: [`load_any`] (a `.rhai` script, a YAML naming a `script:`, or a plain YAML).
//! Scripts run sandboxed ([`Limits`]; only `import "name"` of scripts of the same folder, no
//! import cycles) and
//! every error is a [`ScriptError`] with file:line:column and the script's call stack. The
//! API is documented, with an example per function, in `docs/scripting.md`.

mod api;
mod builder;
pub mod error;
pub mod geometry;
pub mod limits;
mod load;
mod plan_result;
mod sandbox;

pub use api::other_side;
pub use builder::{BuildError, RobotOverride, ScenarioBuilder};
pub use error::{ErrorKind, Frame, ScriptError};
pub use limits::Limits;
pub use load::{
    Params, PrintSink, ScriptOptions, load_any, load_any_with, load_any_with_inputs, parse_param,
    parse_param_list, run_script, run_script_text,
};
pub use plan_result::PlanResult;

/// Names of the functions, operators and properties the engine registers for scripts (sorted,
/// deduplicated; properties as `get$name`/`set$name`, as rhai names them). `docs/scripting.md`
/// documents each of them; a test keeps the two in sync.
pub fn api_names() -> Vec<String> {
    let limits = Limits::default();
    let state = std::rc::Rc::new(std::cell::RefCell::new(api::RunState {
        path: std::path::PathBuf::from("api.rhai"),
        params: Default::default(),
        asked: Default::default(),
        plans: 0,
        plan_seconds: 0.0,
        longest_plan_seconds: 0.0,
        limits,
        start: std::time::Instant::now(),
    }));
    let imports = sandbox::Imports::new(
        std::path::Path::new("api.rhai"),
        std::path::Path::new("."),
        limits.max_script_bytes,
    );
    let mut engine = sandbox::engine(imports, &limits);
    geometry::register(&mut engine);
    plan_result::register(&mut engine);
    api::register(&mut engine, &state);
    let mut names: Vec<String> = engine
        .gen_fn_signatures(false)
        .into_iter()
        .map(|s| s.split('(').next().unwrap_or_default().trim().to_string())
        .collect();
    names.sort();
    names.dedup();
    names
}
