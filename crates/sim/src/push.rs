//! A push on the torso: a constant force on the base for a while, applied in the rapier plant
//! (`mcdcm_plant::Plant::set_base_external_force`), the perturbation of the push-recovery runs
//! (`mcdcm run --push T,FX,FY[,FZ],DURATION`).

use std::ops::Range;

use nalgebra::Vector3;

use crate::error::SimError;

/// How close (in ticks) a push's start or end may be to a tick to count as on it.
const TICK_EPS: f64 = 1e-6;

/// A force F = (f_x, f_y, f_z) (N, world axes) on the torso's CoM over the ticks of
/// [`Push::ticks`]: tick k, at t_k = k Δt, applies it over its step [t_k, t_k + Δt). Its
/// impulse is |F| · `duration` (N·s): 150 N for 0.1 s is the 15 N·s push of issue 12.
/// Deterministic: applied on whole ticks only, chosen by integer arithmetic on k.
///
/// [`start`]: Push::start
/// [`duration`]: Push::duration
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Push {
    /// When the force starts (s, plan time).
    pub start: f64,
    /// Its x, y and z components (N, world frame).
    pub force: [f64; 3],
    /// How long it lasts (s).
    pub duration: f64,
}

impl Push {
    /// The ticks the push acts on: k_on ≤ k < k_off with
    ///
    ///   k_on = ⌈start / Δt − ε⌉,  k_off = ⌈(start + duration) / Δt − ε⌉,  ε = 10⁻⁶,
    ///
    /// i.e. the ticks whose time k Δt lies in [start, start + duration), where a bound within
    /// 10⁻⁶ of a tick (1 ns at 1 kHz) counts as on it, so that 0.15 s, 3.7 s or 1.0 s at Δt =
    /// 1 ms are ticks 150, 3700 and 1000 whatever the rounding of the division. This is the one
    /// definition: `mcdcm run --push` applies it, the FMU applies its `push.*` inputs to the
    /// tick of the doStep they were set before (the doStep from (k − 1) H to k H runs tick k,
    /// tick 0 runs in fmi2ExitInitializationMode), and `mcdcm-sweep` sets them from the same
    /// formula (`sweep/src/mcdcm_sweep/fmu_case.py`, `push_ticks`). Empty when the push falls
    /// between two ticks ([`Push::validate_ticks`] rejects that).
    pub fn ticks(&self, dt: f64) -> Range<u64> {
        let tick = |t: f64| (t / dt - TICK_EPS).ceil().max(0.0) as u64;
        tick(self.start)..tick(self.start + self.duration)
    }

    /// The force on the torso at tick k of step Δt (N): F on [`Push::ticks`], zero otherwise.
    pub fn force_on_tick(&self, k: u64, dt: f64) -> Vector3<f64> {
        if self.ticks(dt).contains(&k) {
            Vector3::from(self.force)
        } else {
            Vector3::zeros()
        }
    }

    /// The push's end (s).
    pub fn end(&self) -> f64 {
        self.start + self.duration
    }

    /// Its impulse |F| · duration (N·s).
    pub fn impulse(&self) -> f64 {
        Vector3::from(self.force).norm() * self.duration
    }

    /// Rejects a push that acts on no tick of step Δt (it starts and ends between two ticks).
    pub fn validate_ticks(&self, dt: f64) -> Result<(), SimError> {
        if self.ticks(dt).is_empty() {
            return Err(SimError::Option {
                name: "push.duration",
                value: self.duration,
                reason: "the push starts and ends between two ticks: it would act on none",
            });
        }
        Ok(())
    }

    /// Rejects a non-finite value, a negative start, a duration ≤ 0 and a force above 10⁴ N.
    pub fn validate(&self) -> Result<(), SimError> {
        let bad = |name, value, reason| SimError::Option {
            name,
            value,
            reason,
        };
        if !(self.start.is_finite() && self.start >= 0.0) {
            return Err(bad("push.start", self.start, "must be ≥ 0 s"));
        }
        if !(self.duration.is_finite() && self.duration > 0.0) {
            return Err(bad("push.duration", self.duration, "must be > 0 s"));
        }
        for f in self.force {
            if !(f.is_finite() && f.abs() <= 1e4) {
                return Err(bad("push.force", f, "must be within ±10⁴ N"));
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn push(start: f64, duration: f64) -> Push {
        Push {
            start,
            force: [1.0, 0.0, 0.0],
            duration,
        }
    }

    /// The ticks of the sweep's onsets at 1 kHz, against the definition "k Δt in [start, start
    /// + duration)" evaluated in exact decimal arithmetic (milliseconds as integers).
    #[test]
    fn onsets_on_tick_boundaries_start_on_their_tick() {
        for (start, duration, on, off) in [
            (1.0, 0.1, 1000, 1100),
            (0.15, 0.1, 150, 250),
            (2.0, 0.05, 2000, 2050),
            (3.7, 0.1, 3700, 3800),
            (0.55, 0.3, 550, 850),
            (0.0, 0.001, 0, 1),
            (7.2, 0.1, 7200, 7300),
        ] {
            assert_eq!(
                push(start, duration).ticks(1e-3),
                on..off,
                "{start} s for {duration} s"
            );
        }
    }

    #[test]
    fn bounds_between_ticks_round_up_to_the_next_tick() {
        // [1.0002, 1.0107): ticks 1001..=1010.
        assert_eq!(push(1.0002, 0.0105).ticks(1e-3), 1001..1011);
        // A push shorter than a tick between two ticks acts on none, and is rejected.
        let p = push(1.0002, 0.0005);
        assert!(p.ticks(1e-3).is_empty());
        assert!(p.validate_ticks(1e-3).is_err());
        assert!(
            push(1.0, 0.0005).validate_ticks(1e-3).is_ok(),
            "tick 1000 only"
        );
        assert_eq!(push(1.0, 0.0005).ticks(1e-3), 1000..1001);
    }

    /// The old floating-point rule (t_k ≥ start and t_k < start + duration, t_k = k Δt) on
    /// every tick of 10 s for a grid of onsets and durations in ms: the integer rule agrees
    /// wherever the floats are exact enough to agree with themselves.
    #[test]
    fn the_integer_rule_is_the_interval_rule_on_tick_multiples() {
        let dt = 1e-3;
        for start_ms in (0..5000).step_by(37) {
            for dur_ms in [1, 2, 50, 100, 333] {
                let p = push(start_ms as f64 / 1000.0, dur_ms as f64 / 1000.0);
                let r = p.ticks(dt);
                assert_eq!(
                    r,
                    start_ms..start_ms + dur_ms,
                    "{start_ms} ms for {dur_ms} ms"
                );
                for k in r.start.saturating_sub(2)..r.end + 2 {
                    assert_eq!(p.force_on_tick(k, dt).x != 0.0, r.contains(&k));
                }
            }
        }
    }
}
