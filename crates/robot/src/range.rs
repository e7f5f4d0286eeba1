//! Physically meaningful ranges of the numbers in configuration files.
//!
//! Every number a scenario or robot file gives must be finite and lie in a closed range
//! [lo, hi] documented beside its field (`docs/scenario-format.md`). The ranges are generous
//! (far beyond any robot this model describes) but keep every intermediate of the planner
//! finite: e.g. durations in [10⁻³, 10³] s with b = √(Δz_vrp/g) in [10⁻², 32] s bound the
//! coefficients (17) by 360 (b/T)⁴ |Δν| < 10²⁴ m.

use crate::error::ConfigError;

/// A closed range [`lo`, `hi`] with the unit of its values.
///
/// [`lo`]: Range::lo
/// [`hi`]: Range::hi
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Range {
    /// Smallest accepted value.
    pub lo: f64,
    /// Largest accepted value.
    pub hi: f64,
    /// Unit, for messages (empty for pure numbers).
    pub unit: &'static str,
}

impl Range {
    /// [`lo`, `hi`] in `unit`.
    ///
    /// [`lo`]: Range::lo
    /// [`hi`]: Range::hi
    pub const fn new(lo: f64, hi: f64, unit: &'static str) -> Range {
        Range { lo, hi, unit }
    }

    /// Whether `v` is finite and in the range.
    pub fn contains(&self, v: f64) -> bool {
        v.is_finite() && v >= self.lo && v <= self.hi
    }
}

impl std::fmt::Display for Range {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "[{}, {}]", number(self.lo), number(self.hi))?;
        if !self.unit.is_empty() {
            write!(f, " {}", self.unit)?;
        }
        Ok(())
    }
}

/// A number as people read it: plain for moderate magnitudes, in exponent form otherwise.
pub(crate) fn number(v: f64) -> String {
    let a = v.abs();
    if v == 0.0 || !v.is_finite() || (1e-3..1e6).contains(&a) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

/// Checks that every value of `field` is finite and in `range`; `bad` makes the error.
pub fn check_range(
    bad: &dyn Fn(&str, String) -> ConfigError,
    field: &str,
    values: &[f64],
    range: Range,
) -> Result<(), ConfigError> {
    for &v in values {
        if !v.is_finite() {
            return Err(bad(field, format!("must be finite, got {v}")));
        }
        if !range.contains(v) {
            return Err(bad(
                field,
                format!("must be within {range}, got {}", number(v)),
            ));
        }
    }
    Ok(())
}
