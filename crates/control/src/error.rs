//! Errors of the controller's configuration.

use thiserror::Error;

/// A rejected controller input. Falls and infeasible wrenches are outcomes, not errors.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum ControlError {
    /// A stance named a limb index outside `0..NUM_LIMBS`.
    #[error("limb index {limb} out of range (the robot has {limbs} limbs)")]
    NoSuchLimb {
        /// The index given.
        limb: usize,
        /// Number of limbs.
        limbs: usize,
    },
    /// A stance named the same limb twice.
    #[error("limb {limb} appears twice in the stance")]
    DuplicateLimb {
        /// The repeated limb index.
        limb: usize,
    },
    /// A stance with no contacts: the QP needs at least one.
    #[error("a stance needs at least one contact")]
    EmptyStance,
    /// A gain that must be positive and finite is not.
    #[error("gain {name} = {value} must be positive and finite")]
    InvalidGain {
        /// Which gain.
        name: &'static str,
        /// Its value.
        value: f64,
    },
    /// A reference or ramp factor given to a limb task is NaN or infinite.
    #[error("the {what} has a non-finite value")]
    NonFiniteReference {
        /// Which input.
        what: &'static str,
    },
    /// A joint range with NaN bounds or lower > upper.
    #[error("joint {joint}: limits [{lower}, {upper}] are not a range")]
    InvalidJointLimits {
        /// Joint index `6 l + k`.
        joint: usize,
        /// Lower bound given.
        lower: f64,
        /// Upper bound given.
        upper: f64,
    },
}
