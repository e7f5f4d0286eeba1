//! Checkpoints of a closed loop: bounded in-memory copies of a [`ClosedLoop`] so that going
//! back to an earlier tick costs one clone and the ticks since the nearest copy, not a replay
//! from tick 0.
//!
//! The loop is deterministic, so every copy of one loop lies on the same trajectory whatever
//! happened since: a copy at tick c is valid for any later restore to a tick k ≥ c, and
//! restoring a copy and running k − c ticks gives the samples of the uninterrupted run bit for
//! bit. [`Checkpoints::offer`] keeps a copy every `every` ticks, [`Checkpoints::save`] one at a
//! chosen tick (an FMU state); at most `max` copies are kept, the ones at the earliest ticks
//! dropped first. A copy of the step_over loop allocates about 0.2 MB (205 kB measured by
//! `tests/checkpoints_restore_bit_identically.rs`) and takes 0.4-0.7 ms to make, so the defaults
//! (every 200 ticks, at most 16) hold about 3.3 MB, add under 1 % to a 1 kHz loop, and bound a
//! restore within the last 3.2 s of ticks (at 1 kHz) to one clone and at most 199 ticks.

use std::collections::VecDeque;

use crate::closed_loop::ClosedLoop;

/// Bounded copies of one closed loop, by tick.
#[derive(Clone)]
pub struct Checkpoints {
    every: u64,
    max: usize,
    /// Copies sorted by [`ClosedLoop::ticks`], no two at the same count.
    saved: VecDeque<ClosedLoop>,
}

impl Default for Checkpoints {
    /// [`Checkpoints::DEFAULT_EVERY`], [`Checkpoints::DEFAULT_MAX`].
    fn default() -> Self {
        Self::new(Self::DEFAULT_EVERY, Self::DEFAULT_MAX)
    }
}

impl Checkpoints {
    /// Default spacing of the periodic copies (ticks).
    pub const DEFAULT_EVERY: u64 = 200;
    /// Default number of copies kept.
    pub const DEFAULT_MAX: usize = 16;

    /// A copy every `every` ticks (at least 1), at most `max` kept (at least 1).
    pub fn new(every: u64, max: usize) -> Self {
        Self {
            every: every.max(1),
            max: max.max(1),
            saved: VecDeque::new(),
        }
    }

    /// Number of copies held.
    pub fn len(&self) -> usize {
        self.saved.len()
    }

    /// Whether no copy is held.
    pub fn is_empty(&self) -> bool {
        self.saved.is_empty()
    }

    /// Ticks run by each copy held, ascending.
    pub fn ticks(&self) -> impl Iterator<Item = u64> + '_ {
        self.saved.iter().map(ClosedLoop::ticks)
    }

    /// Keeps a copy of `sim` when its tick count is a multiple of the spacing. Call after
    /// each tick.
    pub fn offer(&mut self, sim: &ClosedLoop) {
        if sim.ticks() % self.every == 0 {
            self.save(sim);
        }
    }

    /// Keeps a copy of `sim` at its current tick count (nothing when one is held already).
    pub fn save(&mut self, sim: &ClosedLoop) {
        let n = sim.ticks();
        let at = self.saved.partition_point(|c| c.ticks() < n);
        if self.saved.get(at).is_some_and(|c| c.ticks() == n) {
            return;
        }
        self.saved.insert(at, sim.clone());
        while self.saved.len() > self.max {
            self.saved.pop_front();
        }
    }

    /// A copy of the latest checkpoint that has run at most `ticks` ticks, if any.
    pub fn latest_up_to(&self, ticks: u64) -> Option<ClosedLoop> {
        let at = self.saved.partition_point(|c| c.ticks() <= ticks);
        at.checked_sub(1).map(|i| self.saved[i].clone())
    }
}
