//! The error type of this crate.

/// Invalid input to a trajectory or controller constructor.
///
/// Every variant carries the offending value and, where it belongs to a segment, the index of
/// that segment in the input slice.
#[non_exhaustive]
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
pub enum DcmError {
    /// The segment list is empty; a trajectory needs at least one segment.
    #[error("a trajectory needs at least one segment, got none")]
    NoSegments,
    /// A segment duration is zero or negative.
    #[error("segment {index}: duration must be positive, got {value} s")]
    NonPositiveDuration {
        /// Index of the segment in the input slice.
        index: usize,
        /// The rejected duration (s).
        value: f64,
    },
    /// An input contains NaN or an infinity, or a computed coefficient overflowed.
    #[error("non-finite value in {what}{}", index.map(|i| format!(" of segment {i}")).unwrap_or_default())]
    NonFinite {
        /// Which input (e.g. `"x0"`, `"vrp_end"`, `"b"`) or computed quantity.
        what: &'static str,
        /// Index of the segment, if the value belongs to one.
        index: Option<usize>,
    },
    /// The time constant b is zero or negative.
    #[error("time constant b must be positive, got {b} s")]
    NonPositiveTimeConstant {
        /// The rejected time constant (s).
        b: f64,
    },
    /// A segment does not start where the previous one ends: ν_d,0,i ≠ ν_d,T,i−1 (Sec. IV-B).
    #[error("segment {index}: vrp_start is {gap} m away from the previous segment's vrp_end")]
    DiscontinuousVrp {
        /// Index of the segment whose start does not match.
        index: usize,
        /// Euclidean distance |ν_d,0,i − ν_d,T,i−1| (m).
        gap: f64,
    },
    /// The robot mass is zero, negative or not finite.
    #[error("mass must be positive and finite, got {mass} kg")]
    NonPositiveMass {
        /// The rejected mass (kg).
        mass: f64,
    },
    /// A diagonal entry of K_ξ is not positive or not finite (eq. (7) needs K_ξ ≻ 0).
    #[error("DCM gain K_xi[{axis}] must be positive and finite, got {value} 1/s")]
    InvalidGain {
        /// Axis (0 = x, 1 = y, 2 = z).
        axis: usize,
        /// The rejected gain (1/s).
        value: f64,
    },
}

/// Tolerance on |ν_d,0,i − ν_d,T,i−1| (m) below which consecutive VRPs count as equal.
pub(crate) const VRP_CONTINUITY_TOL: f64 = 1e-12;
