//! ToroPlant's log categories (declared in modelDescription.xml).

use mcdcm_fmi2::LogCategory;

/// The log categories: name and description.
pub const LOG_CATEGORIES: [(&str, &str); 5] = [
    ("logEvents", "The torso tilting past the fall threshold"),
    ("logStatusWarning", "Warnings"),
    (
        "logStatusError",
        "Errors, e.g. illegal call sequences, bad parameters or torques",
    ),
    ("logStatusFatal", "Fatal errors (a caught panic)"),
    (
        "logPlant",
        "Building the plant from the scenario, replaying steps to restore a serialized FMU state",
    ),
];

/// A log category, indexing [`LOG_CATEGORIES`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Category {
    /// `logEvents`.
    Events = 0,
    /// `logStatusWarning`.
    Warning = 1,
    /// `logStatusError`.
    Error = 2,
    /// `logStatusFatal`.
    Fatal = 3,
    /// `logPlant`.
    Plant = 4,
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

/// The importer's logger with these categories.
pub type Logger = mcdcm_fmi2::Logger<Category>;
