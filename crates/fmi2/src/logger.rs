//! Messages to the importer's logger, by log category. A model declares its categories (the
//! modelDescription's LogCategories) as a type implementing [`LogCategory`].

use std::ffi::CString;
use std::marker::PhantomData;

use crate::types::{Fmi2CallbackFunctions, Status};

/// A model's log categories: the table of names and descriptions, and which of them carry the
/// warnings, errors and fatal errors of the shared plumbing.
pub trait LogCategory: Copy {
    /// Every category: name and description, in the order of [`LogCategory::index`].
    const TABLE: &'static [(&'static str, &'static str)];
    /// The category of warnings.
    const WARNING: Self;
    /// The category of errors (illegal call sequences, bad arguments).
    const ERROR: Self;
    /// The category of fatal errors (a caught panic).
    const FATAL: Self;
    /// The position of this category in [`LogCategory::TABLE`].
    fn index(self) -> usize;
}

/// The importer's logger with the instance's name and the enabled categories. Errors, warnings
/// and fatal errors are always reported; the others only when debug logging is on for their
/// category.
pub struct Logger<C: LogCategory> {
    callbacks: Fmi2CallbackFunctions,
    instance_name: CString,
    logging_on: bool,
    enabled: Vec<bool>,
    category: PhantomData<C>,
}

impl<C: LogCategory> Logger<C> {
    /// A logger for instance `instance_name`; `logging_on` enables every category.
    pub fn new(callbacks: Fmi2CallbackFunctions, instance_name: CString, logging_on: bool) -> Self {
        Logger {
            callbacks,
            instance_name,
            logging_on,
            enabled: vec![logging_on; C::TABLE.len()],
            category: PhantomData,
        }
    }

    /// fmi2SetDebugLogging: `categories` empty means all of them. An unknown category is an
    /// error naming it (nothing changes then).
    pub fn set_debug_logging(&mut self, on: bool, categories: &[String]) -> Result<(), String> {
        let mut idx = Vec::with_capacity(categories.len());
        for c in categories {
            match C::TABLE.iter().position(|(n, _)| n == c) {
                Some(i) => idx.push(i),
                None => {
                    let names: Vec<&str> = C::TABLE.iter().map(|(n, _)| *n).collect();
                    return Err(format!(
                        "unknown log category '{c}'; the declared ones are {}",
                        names.join(", ")
                    ));
                }
            }
        }
        self.logging_on = on;
        if idx.is_empty() {
            self.enabled.iter_mut().for_each(|e| *e = on);
        } else {
            for i in idx {
                self.enabled[i] = on;
            }
        }
        Ok(())
    }

    /// Whether a message of `category` with `status` would reach the importer (so callers can
    /// skip formatting it).
    pub fn enabled(&self, status: Status, category: C) -> bool {
        status >= Status::Warning || (self.logging_on && self.enabled[category.index()])
    }

    /// Sends `message` to the importer's logger when [`Logger::enabled`].
    pub fn log(&self, status: Status, category: C, message: &str) {
        if !self.enabled(status, category) {
            return;
        }
        let Some(logger) = self.callbacks.logger else {
            return;
        };
        let category_name = CString::new(C::TABLE[category.index()].0).unwrap_or_default();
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
