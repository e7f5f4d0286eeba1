//! Errors in configuration files (robot and scenario YAML).

use std::path::PathBuf;

/// A configuration file could not be used. Carries the file and, where known, the line and
/// column or the path of the offending field.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{}", self.render())]
pub struct ConfigError {
    /// The file at fault.
    pub file: PathBuf,
    /// What went wrong.
    pub kind: ConfigErrorKind,
}

/// What went wrong in a configuration file.
#[non_exhaustive]
#[derive(Debug, Clone, PartialEq)]
pub enum ConfigErrorKind {
    /// The file could not be read.
    Io {
        /// The operating system's message.
        message: String,
    },
    /// The YAML is malformed or a value has the wrong type, at a position (1-based).
    Syntax {
        /// Line (1-based), if known.
        line: Option<usize>,
        /// Column (1-based), if known.
        column: Option<usize>,
        /// The parser's message.
        message: String,
    },
    /// The file is larger than the formats allow; reading stopped at the limit.
    TooLarge {
        /// The limit (bytes).
        limit_bytes: u64,
    },
    /// A value is well-formed but not acceptable.
    Invalid {
        /// Path of the field, e.g. `stances[2].contacts[0].rotation`.
        field: String,
        /// Why it is not acceptable.
        message: String,
    },
}

impl ConfigError {
    /// An I/O error for `file`.
    pub fn io(file: impl Into<PathBuf>, err: &std::io::Error) -> Self {
        ConfigError {
            file: file.into(),
            kind: ConfigErrorKind::Io {
                message: err.to_string(),
            },
        }
    }

    /// A YAML parse or type error for `file`.
    pub fn yaml(file: impl Into<PathBuf>, err: &serde_yaml::Error) -> Self {
        let loc = err.location();
        // serde_yaml appends "at line L column C" to its messages; the position is reported
        // separately, so keep the message without it.
        let mut message = err.to_string();
        if let Some(i) = message.find(" at line ") {
            message.truncate(i);
        }
        ConfigError {
            file: file.into(),
            kind: ConfigErrorKind::Syntax {
                line: loc.as_ref().map(|l| l.line()),
                column: loc.as_ref().map(|l| l.column()),
                message,
            },
        }
    }

    /// An invalid value at `field` of `file`.
    pub fn invalid(
        file: impl Into<PathBuf>,
        field: impl Into<String>,
        message: impl Into<String>,
    ) -> Self {
        ConfigError {
            file: file.into(),
            kind: ConfigErrorKind::Invalid {
                field: field.into(),
                message: message.into(),
            },
        }
    }

    fn render(&self) -> String {
        let file = self.file.display();
        match &self.kind {
            ConfigErrorKind::Io { message } => format!("{file}: cannot read: {message}"),
            ConfigErrorKind::Syntax {
                line: Some(l),
                column: Some(c),
                message,
            } => {
                format!("{file}:{l}:{c}: {message}")
            }
            ConfigErrorKind::Syntax {
                line: Some(l),
                column: None,
                message,
            } => {
                format!("{file}:{l}: {message}")
            }
            ConfigErrorKind::Syntax { message, .. } => format!("{file}: {message}"),
            ConfigErrorKind::TooLarge { limit_bytes } => format!(
                "{file}: larger than {} MiB, the limit for scenario and robot files",
                limit_bytes / (1024 * 1024)
            ),
            ConfigErrorKind::Invalid { field, message } => format!("{file}: {field}: {message}"),
        }
    }
}
