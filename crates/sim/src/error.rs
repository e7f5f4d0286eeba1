//! Errors of setting up or running the closed loop. A fall is an outcome, not an error.

use thiserror::Error;

/// Why a closed loop could not be set up or run.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum SimError {
    /// The plan to execute is infeasible or inconsistent with its scenario.
    #[error("cannot execute the plan: {0}")]
    Plan(String),
    /// An environment object the plant cannot represent.
    #[error("environment object {index}: {reason}")]
    Environment {
        /// Index in the scenario's `environment` list.
        index: usize,
        /// What is wrong.
        reason: String,
    },
    /// The plant rejected its configuration or an input.
    #[error("plant: {0}")]
    Plant(#[from] mcdcm_plant::PlantError),
    /// The controller rejected its configuration or an input.
    #[error("controller: {0}")]
    Control(#[from] mcdcm_control::ControlError),
    /// The initial posture cannot be reached (a contact out of reach).
    #[error("initial posture: limb {limb} cannot reach its first pose {target:?} (m)")]
    Unreachable {
        /// Limb name.
        limb: &'static str,
        /// Target end-effector point in the world (m).
        target: [f64; 3],
    },
    /// A simulation option is out of range.
    #[error("option {name} = {value}: {reason}")]
    Option {
        /// Which option.
        name: &'static str,
        /// Its value.
        value: f64,
        /// The allowed range.
        reason: &'static str,
    },
    /// The measured state or the controller's command became NaN or infinite at plan time
    /// `t`: the tick is refused instead of recording or applying it.
    #[error("at plan time {t} s the {what} is not finite")]
    NonFinite {
        /// Plan time of the tick (s).
        t: f64,
        /// Which quantity.
        what: &'static str,
    },
    /// The sample consumer of [`crate::run_with`] (a recorder) failed.
    #[error("recording: {0}")]
    Sink(String),
    /// Writing a result file failed.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// The I/O error.
        source: std::io::Error,
    },
}
