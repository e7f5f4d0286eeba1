//! Entry points: run a `.rhai` script, or read a YAML scenario that names one (`script:`), or a
//! plain YAML scenario — all ending in a validated [`Scenario`].

use std::cell::RefCell;
use std::collections::{BTreeMap, BTreeSet};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::{Path, PathBuf};
use std::rc::Rc;
use std::sync::Arc;
use std::time::Instant;

use mcdcm_planner::{Scenario, parse_scenario};
use mcdcm_robot::ConfigError;
use rhai::{Dynamic, EvalAltResult, ParseError, Position, Scope};
use serde::Deserialize;

use crate::api::{self, RunState};
use crate::builder::ScenarioBuilder;
use crate::error::{ErrorKind, Frame, ScriptError};
use crate::limits::Limits;
use crate::sandbox;
use crate::{geometry, plan_result};

/// Script parameters by name (`--param NAME=VALUE`); values are parsed by the script's
/// `param(name, default)` as the default's type.
pub type Params = BTreeMap<String, String>;

/// Receives each line the script prints with `print(...)` or `debug(...)`.
pub type PrintSink = Rc<dyn Fn(&str)>;

/// Options of a script run.
#[derive(Clone, Default)]
pub struct ScriptOptions {
    /// Resource limits.
    pub limits: Limits,
    /// Where the script's `print(...)` and `debug(...)` go (discarded when `None`).
    pub on_print: Option<PrintSink>,
}

impl std::fmt::Debug for ScriptOptions {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ScriptOptions")
            .field("limits", &self.limits)
            .field("on_print", &self.on_print.is_some())
            .finish()
    }
}

/// A YAML file that names a script instead of listing the scenario.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ScriptRef {
    /// The script, relative to the YAML file's folder.
    script: String,
    /// Free text.
    #[serde(default)]
    #[allow(dead_code)]
    description: Option<String>,
    /// Parameter values (scalars); `--param` overrides them.
    #[serde(default)]
    params: BTreeMap<String, serde_yaml::Value>,
}

/// Parses `NAME=VALUE` (a `--param` argument).
pub fn parse_param(text: &str) -> Result<(String, String), ScriptError> {
    let (name, value) = text.split_once('=').ok_or_else(|| ScriptError::Param {
        name: text.to_string(),
        message: "expected NAME=VALUE".into(),
    })?;
    let name = name.trim();
    if !sandbox::is_bare_name(name) || name.contains('-') {
        return Err(ScriptError::Param {
            name: name.to_string(),
            message: "a parameter name has letters, digits and '_' only".into(),
        });
    }
    Ok((name.to_string(), value.trim().to_string()))
}

/// Parses a list of `NAME=VALUE` entries separated by `;` (the FMUs' `scriptParams`; empty
/// entries and surrounding spaces ignored), each as [`parse_param`]. A malformed entry or a
/// name given twice is the error message, naming the entry by its 1-based position.
pub fn parse_param_list(text: &str) -> Result<Params, String> {
    let mut params = Params::new();
    for (i, entry) in text.split(';').enumerate() {
        if entry.trim().is_empty() {
            continue;
        }
        let (name, value) = parse_param(entry)
            .map_err(|e| format!("scriptParams entry {} '{}': {e}", i + 1, entry.trim()))?;
        if params.contains_key(&name) {
            return Err(format!(
                "scriptParams entry {} '{}': parameter '{name}' given twice",
                i + 1,
                entry.trim()
            ));
        }
        params.insert(name, value);
    }
    Ok(params)
}

/// Loads a scenario from any entry point, with the default limits and `print` discarded:
/// a `.rhai` script, a YAML file with a `script:` key (its path relative to the YAML, its
/// optional `params:` overridden by `params`), or a plain scenario YAML. This is the function
/// the CLI and the FMU call.
pub fn load_any(path: &Path, params: &Params) -> Result<Scenario, ScriptError> {
    load_any_with(path, params, &ScriptOptions::default())
}

/// [`load_any`] with explicit options.
pub fn load_any_with(
    path: &Path,
    params: &Params,
    options: &ScriptOptions,
) -> Result<Scenario, ScriptError> {
    load_any_with_inputs(path, params, options).map(|(scenario, _)| scenario)
}

/// [`load_any_with`], also returning every file the scenario was read from: `path`, the script
/// a YAML names, the scripts imported, the robot file. The CLI refuses to write over them.
pub fn load_any_with_inputs(
    path: &Path,
    params: &Params,
    options: &ScriptOptions,
) -> Result<(Scenario, Vec<PathBuf>), ScriptError> {
    let mut inputs = vec![path.to_path_buf()];
    let scenario = load_collecting(path, params, options, &mut inputs)?;
    if !inputs.contains(&scenario.robot_path) {
        inputs.push(scenario.robot_path.clone());
    }
    Ok((scenario, inputs))
}

/// Reads a text file of at most `max_bytes` bytes (a larger one, or a device that never ends,
/// is an error before it is read into memory).
fn read_text(path: &Path, max_bytes: u64) -> Result<String, ScriptError> {
    use std::io::Read as _;
    let io = |message: String| ScriptError::Io {
        file: path.to_path_buf(),
        message,
    };
    let file = std::fs::File::open(path).map_err(|e| io(e.to_string()))?;
    let mut bytes = Vec::new();
    file.take(max_bytes + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| io(e.to_string()))?;
    if bytes.len() as u64 > max_bytes {
        return Err(io(format!(
            "larger than {max_bytes} bytes (limit max_script_bytes)"
        )));
    }
    String::from_utf8(bytes).map_err(|_| io("not UTF-8 text".into()))
}

fn load_collecting(
    path: &Path,
    params: &Params,
    options: &ScriptOptions,
    inputs: &mut Vec<PathBuf>,
) -> Result<Scenario, ScriptError> {
    if path.extension().and_then(|e| e.to_str()) == Some("rhai") {
        return run_script_collecting(path, params, options, inputs);
    }
    // Bounded read and nesting/alias pre-scan before any YAML parse.
    let text = mcdcm_robot::read_config_text(path)?;
    let names_script = serde_yaml::from_str::<serde_yaml::Value>(&text)
        .ok()
        .and_then(|v| v.as_mapping().map(|m| m.contains_key("script")))
        .unwrap_or(false);
    if !names_script {
        if let Some(name) = params.keys().next() {
            return Err(ScriptError::Param {
                name: name.clone(),
                message: format!(
                    "{} is a scenario file, not a script; parameters apply to scripts only",
                    path.display()
                ),
            });
        }
        return Ok(parse_scenario(&text, path)?);
    }
    let r: ScriptRef = serde_yaml::from_str(&text).map_err(|e| ConfigError::yaml(path, &e))?;
    let mut merged = Params::new();
    for (k, v) in &r.params {
        let s = match v {
            serde_yaml::Value::String(s) => s.clone(),
            serde_yaml::Value::Number(n) => n.to_string(),
            serde_yaml::Value::Bool(b) => b.to_string(),
            _ => {
                return Err(ConfigError::invalid(
                    path,
                    format!("params.{k}"),
                    "must be a number, a bool or a string",
                )
                .into());
            }
        };
        merged.insert(k.clone(), s);
    }
    merged.extend(params.iter().map(|(k, v)| (k.clone(), v.clone())));
    let base = path.parent().unwrap_or(Path::new("."));
    let script = base.join(&r.script);
    if script.extension().and_then(|e| e.to_str()) != Some("rhai") {
        return Err(ConfigError::invalid(path, "script", "must name a .rhai file").into());
    }
    inputs.push(script.clone());
    run_script_collecting(&script, &merged, options, inputs)
}

/// Runs the script at `path` with `params` and validates the scenario it ends with.
pub fn run_script(
    path: &Path,
    params: &Params,
    options: &ScriptOptions,
) -> Result<Scenario, ScriptError> {
    run_script_collecting(path, params, options, &mut Vec::new())
}

fn run_script_collecting(
    path: &Path,
    params: &Params,
    options: &ScriptOptions,
    inputs: &mut Vec<PathBuf>,
) -> Result<Scenario, ScriptError> {
    let text = read_text(path, options.limits.max_script_bytes)?;
    run_text_collecting(&text, path, params, options, inputs)
}

/// Runs script `text` as if it were the file `path` (which anchors imports and the robot
/// path and names the script in errors).
pub fn run_script_text(
    text: &str,
    path: &Path,
    params: &Params,
    options: &ScriptOptions,
) -> Result<Scenario, ScriptError> {
    run_text_collecting(text, path, params, options, &mut Vec::new())
}

fn run_text_collecting(
    text: &str,
    path: &Path,
    params: &Params,
    options: &ScriptOptions,
    inputs: &mut Vec<PathBuf>,
) -> Result<Scenario, ScriptError> {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let imports = sandbox::Imports::new(path, dir, options.limits.max_script_bytes);
    let result = catch_unwind(AssertUnwindSafe(|| {
        run_inner(text, path, dir, params, options, &imports)
    }));
    inputs.extend(imports.files());
    match result {
        Ok(r) => r,
        Err(panic) => {
            let what = panic
                .downcast_ref::<String>()
                .cloned()
                .or_else(|| panic.downcast_ref::<&str>().map(|s| s.to_string()))
                .unwrap_or_else(|| "unknown panic".into());
            Err(ScriptError::Script {
                kind: ErrorKind::Internal,
                file: path.to_path_buf(),
                line: None,
                column: None,
                message: format!("internal error (a bug; please report it): {what}"),
                stack: Vec::new(),
            })
        }
    }
}

fn run_inner(
    text: &str,
    path: &Path,
    dir: &Path,
    params: &Params,
    options: &ScriptOptions,
    imports: &Arc<sandbox::Imports>,
) -> Result<Scenario, ScriptError> {
    let state = Rc::new(RefCell::new(RunState {
        path: path.to_path_buf(),
        params: params.clone(),
        asked: BTreeSet::new(),
        plans: 0,
        plan_seconds: 0.0,
        longest_plan_seconds: 0.0,
        limits: options.limits,
        start: Instant::now(),
    }));
    let mut engine = sandbox::engine(imports.clone(), &options.limits);
    if let Some(p) = &options.on_print {
        let p1 = p.clone();
        engine.on_print(move |s| p1(s));
        let p2 = p.clone();
        engine.on_debug(move |s, _, pos| {
            p2(&match pos.line() {
                Some(l) => format!("[line {l}] {s}"),
                None => s.to_string(),
            })
        });
    }
    geometry::register(&mut engine);
    plan_result::register(&mut engine);
    api::register(&mut engine, &state);

    let mut ast = engine.compile(text).map_err(|e| parse_error(e, path))?;
    ast.set_source(path.to_string_lossy().as_ref());
    let mut scope = Scope::new();
    let value: Dynamic = engine
        .eval_ast_with_scope(&mut scope, &ast)
        .map_err(|e| script_error(*e, path, dir))?;

    let type_name = value.type_name().to_string();
    let Some(builder) = value.try_cast::<ScenarioBuilder>() else {
        // The script's value is that of its last statement: point at the last line.
        let last_line = text
            .lines()
            .enumerate()
            .filter(|(_, l)| !l.trim().is_empty())
            .map(|(i, _)| i + 1)
            .last();
        return Err(ScriptError::Script {
            kind: ErrorKind::Result,
            file: path.to_path_buf(),
            line: last_line,
            column: last_line.map(|_| 1),
            message: format!(
                "the script must end with the Scenario it built (e.g. a last line `s`), but it \
                 ended with a value of type {type_name}"
            ),
            stack: Vec::new(),
        });
    };
    {
        let st = state.borrow();
        if let Some(unused) = st.params.keys().find(|k| !st.asked.contains(*k)) {
            let asked: Vec<&str> = st.asked.iter().map(String::as_str).collect();
            return Err(ScriptError::Param {
                name: unused.clone(),
                message: format!(
                    "{} does not use it (its parameters: {})",
                    path.display(),
                    if asked.is_empty() {
                        "none".to_string()
                    } else {
                        asked.join(", ")
                    }
                ),
            });
        }
    }
    builder.build(path).map_err(|e| ScriptError::Script {
        kind: ErrorKind::Scenario,
        file: path.to_path_buf(),
        line: e.at.line(),
        column: e.at.position(),
        message: e.message,
        stack: Vec::new(),
    })
}

fn parse_error(e: ParseError, path: &Path) -> ScriptError {
    let ParseError(kind, pos) = e;
    ScriptError::Script {
        kind: ErrorKind::Syntax,
        file: path.to_path_buf(),
        line: pos.line(),
        column: pos.position(),
        message: format!("syntax error: {kind}"),
        stack: Vec::new(),
    }
}

fn line_col(pos: Position) -> (Option<usize>, Option<usize>) {
    (pos.line(), pos.position())
}

/// Turns a rhai error into a [`ScriptError`]: unwraps the nesting of function calls and
/// imports into the call stack, and reports the innermost error at its own file and position.
fn script_error(err: EvalAltResult, main: &Path, dir: &Path) -> ScriptError {
    let mut stack = Vec::new();
    let mut file: PathBuf = main.to_path_buf();
    let mut cur = err;
    loop {
        match cur {
            EvalAltResult::ErrorInFunctionCall(name, source, inner, pos) => {
                let (line, column) = line_col(pos);
                stack.push(Frame {
                    function: format!("function '{name}'"),
                    file: file.clone(),
                    line,
                    column,
                });
                if !source.is_empty() {
                    file = source_file(&source, dir);
                }
                cur = *inner;
            }
            EvalAltResult::ErrorInModule(name, inner, pos) => {
                let (line, column) = line_col(pos);
                stack.push(Frame {
                    function: format!("import \"{name}\""),
                    file: file.clone(),
                    line,
                    column,
                });
                file = source_file(&name, dir);
                cur = *inner;
            }
            other => return innermost(other, file, stack),
        }
    }
}

/// The innermost error, at its own file and position; `stack` is outermost first.
fn innermost(mut e: EvalAltResult, file: PathBuf, mut stack: Vec<Frame>) -> ScriptError {
    stack.reverse();
    let pos = e.take_position();
    let (line, column) = line_col(pos);
    let kind = classify(&e);
    let message = match &e {
        EvalAltResult::ErrorRuntime(d, _) if d.is_string() => d.to_string(),
        EvalAltResult::ErrorTerminated(d, _) if d.is_string() => d.to_string(),
        EvalAltResult::ErrorTooManyOperations(_) => {
            "the script exceeded its limit of operations (max_operations); an endless loop?".into()
        }
        EvalAltResult::ErrorStackOverflow(_) => {
            "the script's calls are nested too deeply (max_call_levels); endless recursion?".into()
        }
        EvalAltResult::ErrorDataTooLarge(what, _) => format!(
            "{what} is larger than the script limits allow (max_string_size, max_array_size, \
             max_map_size)"
        ),
        other => other.to_string(),
    };
    ScriptError::Script {
        kind,
        file,
        line,
        column,
        message,
        stack,
    }
}

/// A module or function source as a file: bare names are scripts of `dir`.
fn source_file(source: &str, dir: &Path) -> PathBuf {
    if sandbox::is_bare_name(source) {
        dir.join(format!("{source}.rhai"))
    } else {
        PathBuf::from(source)
    }
}

fn classify(e: &EvalAltResult) -> ErrorKind {
    use EvalAltResult as E;
    match e {
        E::ErrorParsing(..) => ErrorKind::Syntax,
        E::ErrorMismatchDataType(..)
        | E::ErrorMismatchOutputType(..)
        | E::ErrorFunctionNotFound(..)
        | E::ErrorIndexingType(..)
        | E::ErrorFor(..)
        | E::ErrorDotExpr(..) => ErrorKind::Type,
        E::ErrorTooManyOperations(..)
        | E::ErrorTooManyVariables(..)
        | E::ErrorTooManyModules(..)
        | E::ErrorStackOverflow(..)
        | E::ErrorDataTooLarge(..)
        | E::ErrorTerminated(..) => ErrorKind::Limit,
        E::ErrorRuntime(d, _) if d.to_string().contains("outside the sandbox") => {
            ErrorKind::Sandbox
        }
        _ => ErrorKind::Runtime,
    }
}
