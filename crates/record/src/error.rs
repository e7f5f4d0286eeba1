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
