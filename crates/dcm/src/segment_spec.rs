//! The input description of one trajectory segment.

use nalgebra::Vector3;

/// One reference trajectory segment as given to [`crate::Trajectory::new`]: the triple
/// (T_i, ν_d,0,i, ν_d,T,i) of Sec. IV-B.
///
/// A *fixed-VRP* segment has `vrp_start == vrp_end`, a *transition-VRP* segment moves the VRP
/// along the quintic (15).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SegmentSpec {
    /// Segment duration T_i (s), positive.
    pub duration: f64,
    /// VRP at the segment start ν_d,0,i (m); must equal the previous segment's `vrp_end`.
    pub vrp_start: Vector3<f64>,
    /// VRP at the segment end ν_d,T,i (m).
    pub vrp_end: Vector3<f64>,
}

impl SegmentSpec {
    /// A fixed-VRP segment of `duration` (s) holding the VRP at `vrp` (m).
    pub fn fixed(duration: f64, vrp: Vector3<f64>) -> Self {
        Self {
            duration,
            vrp_start: vrp,
            vrp_end: vrp,
        }
    }

    /// A transition-VRP segment of `duration` (s) moving the VRP from `from` to `to` (m).
    pub fn transition(duration: f64, from: Vector3<f64>, to: Vector3<f64>) -> Self {
        Self {
            duration,
            vrp_start: from,
            vrp_end: to,
        }
    }
}
