//! Messages to the importer's logger, by log category (declared in modelDescription.xml).

use std::ffi::CString;

use crate::fmi2_types::{Fmi2CallbackFunctions, Status};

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

/// The importer's logger with the instance's name and the enabled categories.
pub struct Logger {
    callbacks: Fmi2CallbackFunctions,
    instance_name: CString,
    logging_on: bool,
    enabled: [bool; LOG_CATEGORIES.len()],
}

impl Logger {
    /// A logger for instance `instance_name`; `logging_on` enables every category.
    pub fn new(callbacks: Fmi2CallbackFunctions, instance_name: CString, logging_on: bool) -> Self {
        Logger {
            callbacks,
            instance_name,
            logging_on,
            enabled: [logging_on; LOG_CATEGORIES.len()],
        }
    }

    /// fmi2SetDebugLogging: `categories` empty means all of them. An unknown category is an
    /// error naming it (nothing changes then).
    pub fn set_debug_logging(&mut self, on: bool, categories: &[String]) -> Result<(), String> {
        let mut idx = Vec::with_capacity(categories.len());
        for c in categories {
            match LOG_CATEGORIES.iter().position(|(n, _)| n == c) {
                Some(i) => idx.push(i),
                None => {
                    let names: Vec<&str> = LOG_CATEGORIES.iter().map(|(n, _)| *n).collect();
                    return Err(format!(
                        "unknown log category '{c}'; the declared ones are {}",
                        names.join(", ")
                    ));
                }
            }
        }
        self.logging_on = on;
        if idx.is_empty() {
            self.enabled = [on; LOG_CATEGORIES.len()];
        } else {
            for i in idx {
                self.enabled[i] = on;
            }
        }
        Ok(())
    }

    /// Whether a message of `category` with `status` would reach the importer (so callers can
    /// skip formatting it).
    pub fn enabled(&self, status: Status, category: Category) -> bool {
        status >= Status::Warning || (self.logging_on && self.enabled[category as usize])
    }

    /// Sends `message` to the importer's logger when [`Logger::enabled`].
    pub fn log(&self, status: Status, category: Category, message: &str) {
        if !self.enabled(status, category) {
            return;
        }
        let Some(logger) = self.callbacks.logger else {
            return;
        };
        let category_name = CString::new(LOG_CATEGORIES[category as usize].0).unwrap_or_default();
        let text = CString::new(message.replace('\0', " ")).unwrap_or_default();
        // SAFETY: the logger was checked non-NULL at instantiation and the importer keeps it
        // valid for the instance's lifetime (FMI 2.0 §2.1.5). The message goes through "%s" so
        // a '%' in it is never read as a format directive.
        #[allow(unsafe_code)]
        unsafe {
            logger(
                self.callbacks.component_environment,
                self.instance_name.as_ptr(),
                status as i32,
                category_name.as_ptr(),
                c"%s".as_ptr(),
                text.as_ptr(),
            );
        }
    }
}
