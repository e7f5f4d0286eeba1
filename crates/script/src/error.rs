//! Errors of loading a scenario through a script: every script error carries the file, line
//! and column and the script's call stack.

use std::fmt::Write as _;
use std::path::PathBuf;

use mcdcm_robot::ConfigError;

/// What kind of script error happened.
#[non_exhaustive]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ErrorKind {
    /// The script does not parse.
    Syntax,
    /// A value has the wrong type, or no function takes these argument types.
    Type,
    /// A runtime error: an API function rejected its arguments, an unknown variable, ...
    Runtime,
    /// A resource limit stopped the script (operations, call depth, sizes, time, plans).
    Limit,
    /// An `import` outside the sandbox (only scripts of the same folder, by bare name).
    Sandbox,
    /// The scenario the script built failed validation (the same checks as a YAML file).
    Scenario,
    /// The script did not end with a `Scenario` value.
    Result,
    /// A bug: a panic inside the engine or the planner, caught at the script boundary.
    Internal,
}

/// One frame of the script's call stack: a function call (or import) and where it was made.
#[derive(Debug, Clone, PartialEq)]
pub struct Frame {
    /// The function called (or `import "name"`).
    pub function: String,
    /// The file the call is in.
    pub file: PathBuf,
    /// Line of the call (1-based), if known.
    pub line: Option<usize>,
    /// Column of the call (1-based), if known.
    pub column: Option<usize>,
}

/// A scenario or script could not be loaded.
#[non_exhaustive]
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ScriptError {
    /// A file could not be read.
    #[error("{}: cannot read: {message}", file.display())]
    Io {
        /// The file.
        file: PathBuf,
        /// The operating system's message.
        message: String,
    },
    /// A scenario YAML file is malformed or invalid.
    #[error(transparent)]
    Config(#[from] ConfigError),
    /// A `--param NAME=VALUE` is malformed or not used by the script.
    #[error("parameter {name}: {message}")]
    Param {
        /// The parameter (or the text given).
        name: String,
        /// What is wrong.
        message: String,
    },
    /// The script failed, at a position.
    #[error("{}", render(file, *line, *column, message, stack))]
    Script {
        /// What kind of error.
        kind: ErrorKind,
        /// The file in which the error happened (the script or a script it imports).
        file: PathBuf,
        /// Line (1-based), if known.
        line: Option<usize>,
        /// Column (1-based), if known.
        column: Option<usize>,
        /// What went wrong.
        message: String,
        /// The call stack, innermost call first.
        stack: Vec<Frame>,
    },
}

impl ScriptError {
    /// The kind of a script error (`None` for I/O, YAML and parameter errors).
    pub fn kind(&self) -> Option<ErrorKind> {
        match self {
            ScriptError::Script { kind, .. } => Some(*kind),
            _ => None,
        }
    }
}

fn at(file: &std::path::Path, line: Option<usize>, column: Option<usize>) -> String {
    match (line, column) {
        (Some(l), Some(c)) => format!("{}:{l}:{c}", file.display()),
        (Some(l), None) => format!("{}:{l}", file.display()),
        _ => file.display().to_string(),
    }
}

fn render(
    file: &std::path::Path,
    line: Option<usize>,
    column: Option<usize>,
    message: &str,
    stack: &[Frame],
) -> String {
    let mut s = format!("{}: {message}", at(file, line, column));
    for f in stack {
        let _ = write!(
            s,
            "\n  in {} called at {}",
            f.function,
            at(&f.file, f.line, f.column)
        );
    }
    s
}
