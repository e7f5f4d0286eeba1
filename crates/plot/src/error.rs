//! The crate's error type.

use std::path::PathBuf;

/// Why a plot could not be drawn.
///
/// Bad input is reported before anything is drawn; a file that cannot be created is reported
/// before rendering, so a failed call never leaves a half-written image behind.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum PlotError {
    /// The image (or a plan file being read) could not be created, written or read.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The operating system's reason.
        #[source]
        source: std::io::Error,
    },
    /// A plan file is not valid plan JSON.
    #[error("{}: not a plan file: {message}", path.display())]
    Json {
        /// The file.
        path: PathBuf,
        /// serde_json's message, with line and column.
        message: String,
    },
    /// A series that the plot needs has no points.
    #[error("nothing to plot: `{series}` is empty")]
    EmptyData {
        /// The series, e.g. `samples` or `tracking.t`.
        series: String,
    },
    /// A series holds a NaN or an infinity.
    #[error("`{series}` is not finite at index {index}")]
    NonFinite {
        /// The series, e.g. `samples.dcm` or `tracking.tau`.
        series: String,
        /// Index of the first bad sample in that series.
        index: usize,
    },
    /// A series does not have one value per time sample.
    #[error("`{series}` has {found} values, expected {expected} (one per time sample)")]
    LengthMismatch {
        /// The series.
        series: String,
        /// Its length.
        found: usize,
        /// The number of time samples.
        expected: usize,
    },
    /// A contact's limb is not among the plan's robot limbs.
    #[error("contact `{contact}`: limb `{limb}` is not in the plan's robot")]
    UnknownLimb {
        /// The contact.
        contact: String,
        /// Its limb.
        limb: String,
    },
    /// plotters failed while drawing or encoding (the message is plotters').
    #[error("drawing failed: {0}")]
    Drawing(String),
}

/// Maps a plotters error to [`PlotError::Drawing`] (plotters' types stay out of the public API).
pub(crate) fn drawing<E: std::fmt::Display>(e: E) -> PlotError {
    PlotError::Drawing(e.to_string())
}
