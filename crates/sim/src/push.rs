//! A push on the torso: a constant force on the base for a while, applied in the rapier plant
//! (`mcdcm_plant::Plant::set_base_external_force`), the perturbation of the push-recovery runs
//! (`mcdcm run --push T,FX,FY[,FZ],DURATION`).

use nalgebra::Vector3;

use crate::error::SimError;

/// A force F = (f_x, f_y, f_z) (N, world axes) on the torso's CoM over the ticks t_k ∈
/// [`start`, `start` + `duration`) (s): tick k applies it over its step [t_k, t_k + Δt). Its
/// impulse is |F| · `duration` (N·s): 150 N for 0.1 s is the 15 N·s push of issue 12.
/// Deterministic: applied on whole ticks only.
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
    /// The force on the torso at t (s): F during the push, zero otherwise.
    pub fn force_at(&self, t: f64) -> Vector3<f64> {
        if t >= self.start && t < self.start + self.duration {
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
