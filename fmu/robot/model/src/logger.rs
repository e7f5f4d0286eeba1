//! RobotDcm's log categories (declared in modelDescription.xml).

use mcdcm_fmi2::LogCategory;

/// The log categories: name and description.
pub const LOG_CATEGORIES: [(&str, &str); 5] = [
    (
        "logEvents",
        "A fall found by the controller (torso tilt or CoM error past the thresholds)",
    ),
    (
        "logPlanner",
        "Loading the robot and planning the scenario at initialization",
    ),
    ("logStatusWarning", "Warnings"),
    (
        "logStatusError",
        "Errors, e.g. illegal call sequences, bad parameters or inputs, infeasible plans",
    ),
    ("logStatusFatal", "Fatal errors (a caught panic)"),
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
