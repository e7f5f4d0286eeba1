//! The master's errors: each names the file, line, element or variable it is about.

use std::path::PathBuf;

/// Where in a file something was found: 1-based line and column.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Pos {
    /// Line (1-based).
    pub line: u32,
    /// Column (1-based).
    pub col: u32,
}

impl std::fmt::Display for Pos {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}:{}", self.line, self.col)
    }
}

/// Why a system could not be loaded, initialized or stepped.
#[derive(Debug, thiserror::Error)]
pub enum CosimError {
    /// A file or archive could not be read.
    #[error("{path}: {message}")]
    Io {
        /// The file.
        path: PathBuf,
        /// What went wrong.
        message: String,
    },
    /// Not well-formed XML.
    #[error("{file}:{pos}: bad XML: {message}")]
    Xml {
        /// The file (an SSD or a modelDescription.xml, possibly inside an archive).
        file: String,
        /// Where the parser stopped.
        pos: Pos,
        /// The parser's message.
        message: String,
    },
    /// Well-formed XML that is not a valid description (a missing attribute, a bad value, an
    /// unknown kind).
    #[error("{file}:{pos}: <{element}>: {message}")]
    Invalid {
        /// The file.
        file: String,
        /// The element's start.
        pos: Pos,
        /// The element's name.
        element: String,
        /// What is wrong with it.
        message: String,
    },
    /// A connection or binding names a component the system does not have.
    #[error("{file}:{pos}: unknown component `{component}` (the system has: {known})")]
    UnknownComponent {
        /// The SSD.
        file: String,
        /// The connection's or binding's start.
        pos: Pos,
        /// The name given.
        component: String,
        /// The components declared, comma separated.
        known: String,
    },
    /// A connection names a connector its component does not declare, or an SSD connector or
    /// a parameter names no variable of the FMU.
    #[error("{file}:{pos}: {what} `{component}.{connector}`{detail}")]
    MissingConnector {
        /// The SSD.
        file: String,
        /// The element that names it.
        pos: Pos,
        /// "no connector" or "no variable in the FMU for".
        what: &'static str,
        /// The component.
        component: String,
        /// The connector or variable name.
        connector: String,
        /// More context (the FMU's file), possibly empty.
        detail: String,
    },
    /// Two ends of a connection, or a connector and its FMU variable, have different types.
    #[error("{file}:{pos}: type mismatch: {message}")]
    TypeMismatch {
        /// The SSD.
        file: String,
        /// The connection or connector.
        pos: Pos,
        /// Which types met.
        message: String,
    },
    /// A connection starts at an input, ends at an output, or a connector's kind differs
    /// from its variable's causality.
    #[error("{file}:{pos}: causality mismatch: {message}")]
    CausalityMismatch {
        /// The SSD.
        file: String,
        /// The connection or connector.
        pos: Pos,
        /// Which causalities met.
        message: String,
    },
    /// Something the master does not support (named).
    #[error("{file}:{pos}: not supported: {message}")]
    Unsupported {
        /// The SSD or modelDescription.xml.
        file: String,
        /// Where.
        pos: Pos,
        /// What.
        message: String,
    },
    /// A `--param`, `--stop-on`, `--stop` or `--step` that cannot be used.
    #[error("{0}")]
    BadOption(String),
    /// The fmi crate could not import or instantiate an FMU.
    #[error("component `{component}` ({source_file}): {message}")]
    Import {
        /// The component.
        component: String,
        /// Its FMU.
        source_file: String,
        /// The importer's message.
        message: String,
    },
    /// An FMU answered fmi2Error or fmi2Fatal (fmi2Discard outside doStep too).
    #[error("component `{component}`: {call} at t = {time} s returned {status}{}", log_suffix(.log))]
    Fmu {
        /// The component.
        component: String,
        /// The FMI call, with the variable where one is concerned.
        call: String,
        /// The communication point.
        time: f64,
        /// "fmi2Error", "fmi2Fatal" or "fmi2Discard".
        status: &'static str,
        /// The FMU's log messages since the previous call.
        log: Vec<String>,
    },
    /// The connections did not reach a fixed point in initialization mode.
    #[error(
        "initialization did not settle after {iterations} passes over the connections: `{signal}` still changed ({before} -> {after})"
    )]
    NotSettled {
        /// Passes made.
        iterations: usize,
        /// A signal that still changed, `component.connector`.
        signal: String,
        /// Its value in the previous pass.
        before: String,
        /// Its value in the last pass.
        after: String,
    },
}

fn log_suffix(log: &[String]) -> String {
    if log.is_empty() {
        " (the FMU logged nothing)".to_string()
    } else {
        format!("; the FMU logged:\n  {}", log.join("\n  "))
    }
}

/// A result with [`CosimError`].
pub type Result<T> = std::result::Result<T, CosimError>;
