//! The FMUs' log messages. The fmi crate hands each message an FMU sends to its logger callback
//! to the `log` facade, with the instance name as target; the master installs a logger that
//! keeps the most recent messages of each instance, so an fmi2Error can be reported with what
//! the FMU said. Installing fails quietly when the process already has a logger (then errors
//! are reported without the FMU's messages).

use std::collections::{HashMap, VecDeque};
use std::sync::Mutex;

/// Messages kept per instance.
const KEPT: usize = 50;

struct Capture {
    messages: Mutex<HashMap<String, VecDeque<String>>>,
}

static CAPTURE: std::sync::OnceLock<Capture> = std::sync::OnceLock::new();

fn capture() -> &'static Capture {
    CAPTURE.get_or_init(|| Capture {
        messages: Mutex::new(HashMap::new()),
    })
}

/// The fmi crate's FMU-logger records carry this module path.
const FMU_LOGGER: &str = "logger";

impl log::Log for Capture {
    fn enabled(&self, _: &log::Metadata) -> bool {
        true
    }

    fn log(&self, record: &log::Record) {
        if record.module_path() != Some(FMU_LOGGER) {
            return;
        }
        let Ok(mut map) = self.messages.lock() else {
            return;
        };
        let q = map.entry(record.target().to_string()).or_default();
        if q.len() == KEPT {
            q.pop_front();
        }
        q.push_back(format!("[{}] {}", record.level(), record.args()));
    }

    fn flush(&self) {}
}

/// Installs the capturing logger (once per process; later calls do nothing).
pub fn install() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        if log::set_logger(capture()).is_ok() {
            log::set_max_level(log::LevelFilter::Trace);
        }
    });
}

/// Takes the messages instance `name` logged since the last call.
pub fn take(name: &str) -> Vec<String> {
    match capture().messages.lock() {
        Ok(mut map) => map.remove(name).map(Vec::from).unwrap_or_default(),
        Err(_) => Vec::new(),
    }
}
