//! The experiment's clock: startTime and stopTime of fmi2SetupExperiment and the current
//! communication point, with the checks of both calls that move it.
//!
//! Times are compared with a relative tolerance ε = 1e-9:
//!
//! ```text
//! close(a, b)  ⇔  |a − b| ≤ ε · max(|a|, |b|, 1)
//! ```
//!
//! fmi2DoStep(t, h) is accepted when h > 0 is finite, t is close to the current point and
//! t + h is not past stopTime (closer than ε counts as at it).

/// Relative tolerance of time comparisons (communication points, stop time, step multiples).
pub const TIME_EPS: f64 = 1e-9;

/// Whether two times are equal within [`TIME_EPS`] relative (absolute below 1 s).
pub fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= TIME_EPS * a.abs().max(b.abs()).max(1.0)
}

/// The time and stop time of the experiment.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Clock {
    /// startTime of fmi2SetupExperiment (s).
    pub start_time: f64,
    /// stopTime, when defined (s).
    pub stop_time: Option<f64>,
    /// The current communication point (s).
    pub time: f64,
}

impl Default for Clock {
    fn default() -> Self {
        Clock {
            start_time: 0.0,
            stop_time: None,
            time: 0.0,
        }
    }
}

impl Clock {
    /// The clock of fmi2SetupExperiment(startTime, stopTime), at startTime; a non-finite
    /// startTime or a stopTime before it (or NaN) is an error.
    pub fn setup(start_time: f64, stop_time: Option<f64>) -> Result<Clock, String> {
        if !start_time.is_finite() {
            return Err(format!("startTime {start_time} s is not finite"));
        }
        if let Some(stop) = stop_time {
            if stop.is_nan() || stop < start_time {
                return Err(format!(
                    "stopTime {stop} s is before startTime {start_time} s"
                ));
            }
        }
        Ok(Clock {
            start_time,
            stop_time,
            time: start_time,
        })
    }

    /// Checks fmi2DoStep(t, h) against the clock and gives its end t + h (the clock is not
    /// moved).
    pub fn check_step(&self, t: f64, h: f64) -> Result<f64, String> {
        if !(h > 0.0 && h.is_finite()) {
            return Err(format!(
                "communication step size h = {h} s must be positive"
            ));
        }
        if !close(t, self.time) {
            return Err(format!(
                "currentCommunicationPoint = {t} s, but the FMU is at {} s",
                self.time
            ));
        }
        let end = t + h;
        if let Some(stop) = self.stop_time {
            if end > stop && !close(end, stop) {
                return Err(format!(
                    "a step from {t} s by {h} s ends past stopTime = {stop} s"
                ));
            }
        }
        Ok(end)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn setup_and_step_checks() {
        assert!(Clock::setup(f64::NAN, None).is_err());
        assert!(Clock::setup(1.0, Some(0.5)).is_err());
        assert!(Clock::setup(1.0, Some(f64::NAN)).is_err());
        let c = Clock::setup(1.0, Some(2.0)).unwrap();
        assert_eq!(c.time, 1.0);
        assert_eq!(c.check_step(1.0, 0.5), Ok(1.5));
        // At stopTime within the tolerance is not past it.
        assert_eq!(c.check_step(1.0, 1.0 + 1e-12), Ok(2.0 + 1e-12));
        assert!(c.check_step(1.0, 1.5).is_err());
        assert!(c.check_step(1.1, 0.5).is_err());
        assert!(c.check_step(1.0, 0.0).is_err());
        assert!(c.check_step(1.0, f64::INFINITY).is_err());
        assert!(close(1e9, 1e9 + 0.5) && !close(0.0, 2e-9));
    }
}
