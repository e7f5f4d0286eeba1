//! The crate's one error enum.

/// Why a recording could not be written. Every variant names the file.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum RecordError {
    /// The file could not be created, written or flushed.
    #[error("{path}: {source}")]
    Io {
        /// The MCAP file.
        path: String,
        /// What the operating system said.
        #[source]
        source: std::io::Error,
    },
    /// A [`crate::RecordOptions`] rate is not a positive number; nothing was written.
    #[error("{path}: recording option {option} = {value}: must be a positive number (Hz)")]
    Option {
        /// The MCAP file.
        path: String,
        /// The option (`scene_rate`, `trail_rate`).
        option: &'static str,
        /// Its value.
        value: f64,
    },
    /// [`crate::McapRecorder::write_tree`] was given a wrong number of joint positions (or
    /// called on a recording of TORO's plant, which has no tree: `expected` 0); nothing written.
    #[error("{path}: {got} joint positions for a recording of a tree of {expected} joints")]
    JointCount {
        /// The MCAP file.
        path: String,
        /// Joints of the recording's tree.
        expected: usize,
        /// Positions given.
        got: usize,
    },
    /// The MCAP writer refused a record (not an I/O failure).
    #[error("{path}: MCAP: {source}")]
    Mcap {
        /// The MCAP file.
        path: String,
        /// What the `mcap` crate said.
        #[source]
        source: mcap::McapError,
    },
}

impl RecordError {
    /// The error of `source` while writing `path`: I/O failures inside the MCAP writer become
    /// [`RecordError::Io`].
    pub(crate) fn mcap(path: &str, source: mcap::McapError) -> Self {
        match source {
            mcap::McapError::Io(source) => Self::Io {
                path: path.to_string(),
                source,
            },
            source => Self::Mcap {
                path: path.to_string(),
                source,
            },
        }
    }
}
