//! Resource limits of a script run: a runaway script stops with a clear error instead of
//! hanging or exhausting memory.

/// Limits applied to every script run ([`Limits::default`] is what the CLI and FMU use).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limits {
    /// Most rhai operations (statements, expressions, calls) in one run.
    pub max_operations: u64,
    /// Deepest call stack of script functions.
    pub max_call_levels: usize,
    /// Longest string (bytes).
    pub max_string_size: usize,
    /// Largest array or BLOB (elements).
    pub max_array_size: usize,
    /// Largest object map (entries).
    pub max_map_size: usize,
    /// Most modules a run may import.
    pub max_modules: usize,
    /// Most `s.plan()` calls in one run.
    pub max_plans: usize,
    /// Wall-clock time all `s.plan()` calls of one run may take together (s). Checked before
    /// each call against the time spent so far plus the longest call so far, so a call that
    /// would likely pass the budget is not started (a call in progress runs to its end).
    pub max_plan_seconds: f64,
    /// Wall-clock limit of one run (s), checked between operations and, like
    /// `max_plan_seconds`, before each plan.
    pub max_seconds: f64,
    /// Largest script file, the main one or an imported one (bytes).
    pub max_script_bytes: u64,
}

impl Default for Limits {
    fn default() -> Self {
        Limits {
            max_operations: 20_000_000,
            max_call_levels: 64,
            max_string_size: 1 << 20,
            max_array_size: 100_000,
            max_map_size: 10_000,
            max_modules: 32,
            max_plans: 50,
            max_plan_seconds: 10.0,
            max_seconds: 30.0,
            max_script_bytes: 1 << 20,
        }
    }
}
