//! Messages to the importer's logger, by log category (declared in modelDescription.xml).

use mcdcm_fmi2::LogCategory;

/// The log categories: name and description. Errors, warnings and fatal errors are always
/// reported; the others only when debug logging is on for their category.
pub const LOG_CATEGORIES: [(&str, &str); 6] = [
    (
        "logEvents",
        "Stance transitions, the end of the plan, a fall of the simulated robot",
    ),
    (
        "logPlanner",
        "Planner runs: scenario, durations, planning time",
    ),
    ("logStatusWarning", "Warnings"),
    (
        "logStatusError",
        "Errors, e.g. illegal call sequences, bad parameters, planner failures",
    ),
    ("logStatusFatal", "Fatal errors (a caught panic)"),
    (
        "logPlant",
        "Internal plant: building the closed loop, replaying ticks to restore an FMU state",
    ),
];

/// A log category, indexing [`LOG_CATEGORIES`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Category {
    /// `logEvents`.
    Events = 0,
    /// `logPlanner`.
    Planner = 1,
    /// `logStatusWarning`.
    Warning = 2,
    /// `logStatusError`.
    Error = 3,
    /// `logStatusFatal`.
    Fatal = 4,
    /// `logPlant`.
    Plant = 5,
}

impl LogCategory for Category {
    const TABLE: &'static [(&'static str, &'static str)] = &LOG_CATEGORIES;
    const WARNING: Self = Category::Warning;
    const ERROR: Self = Category::Error;
    const FATAL: Self = Category::Fatal;

    fn index(self) -> usize {
        self as usize
    }
}

/// The importer's logger with MultiContactDcm's categories ([`mcdcm_fmi2::Logger`]).
pub type Logger = mcdcm_fmi2::Logger<Category>;
