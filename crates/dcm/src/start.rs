//! Plans that start from the robot's measured state: the first segment's start VRP solved for.
//!
//! The backward recursion (19) fixes the DCM at the start of every segment from the final DCM
//! ξ_d,T,N, so with the VRPs of the stances alone the plan starts at some ξ_d,0,1 that is not
//! the robot's DCM: a robot at rest (ẋ = 0, ξ = x_0) then starts with a DCM error. The VRP at
//! the very start ν_d,0,1 is the one value that no stance prescribes (before t = 0 the robot
//! stands still, its VRP is at its CoM). Solving for it pins the DCM at both ends of the first
//! segment:
//!
//! ```text
//! ξ_d,0,1 = ν_d,T,1 + e^{−T/b}(ξ_d,T,1 − ν_d,T,1) + c Δν                 from (17), (19)
//!     Δν  = ν_d,T,1 − ν_d,0,1
//!     c   = a2 − 1 − e^{−T/b}(2 a1 + a2),  a1 = 360 b_T⁴,  a2 = a1(2 b_T − 1) + 60 b_T³
//! ```
//!
//! ξ_d,T,1 = ξ_d,0,2 comes from (19) over segments 2 … M and does not depend on ν_d,0,1, so
//! ξ_d,0,1 is affine in ν_d,0,1 and setting it to the wanted start DCM ξ_s is one division per
//! axis: Δν = (ξ_s − ν_d,T,1 − e^{−T/b}(ξ_d,T,1 − ν_d,T,1)) / c. For T ≥ 0.05 s (b = 0.3 s)
//! c lies in (−1, −0.07): it is −0.28 at the planner's T_min = 0.2 s and tends to −1 for long
//! segments, where ν_d,0,1 → ξ_s (a robot at rest starts with its VRP at its CoM). c < 0 for
//! every T > 0 because ξ_d,0,1 grows with ν_d,0,1 (a repellent point pushed forward moves the
//! DCM it repels forward), so the solve never divides by zero for a valid duration.
//!
//! The first segment becomes a transition-VRP segment ν_d,0,1 → ν_d,T,1 with the quintic (15);
//! the closed forms (15)-(21) hold unchanged, ξ_d, x_d and ẋ_d stay continuous across every
//! boundary, and with x_d,0 = x_0:
//!
//! ```text
//! ξ_d(0) = ξ_s,   ẋ_d(0) = (ξ_s − x_0) / b  (9),   ẍ_d(0) = (x_0 − ν_d,0,1) / b²  (12)
//! ```
//!
//! At rest (ξ_s = x_0) the plan starts with ẋ_d(0) = 0; its acceleration at t = 0 is not pinned
//! (one free value per axis is spent on the DCM), it is (x_0 − ν_d,0,1)/b² and small when the
//! first segment is long. One correction step with the closed form's own value of ξ_d(0) (16)
//! takes the rounding of the long cancellations in γ1, γ2 out, so ξ_d(0) = ξ_s to ≈ 1e-15 m.

use nalgebra::Vector3;

use crate::error::DcmError;
use crate::segment::Segment;
use crate::segment_spec::SegmentSpec;
use crate::trajectory::{check_b, check_vec};

/// The start VRP ν_d,0,1 (m) that makes the plan `segments`, built backwards from `xi_end` by
/// (19), start with the DCM ξ_d(0) = `xi_start` (m); `b` is the DCM time constant (s). See the
/// module documentation for the equations.
///
/// Only `segments[0].vrp_start` is replaced by the result; the other values are used as given.
/// For a robot at rest at the CoM x_0, `xi_start = x_0`.
pub fn start_vrp(
    b: f64,
    xi_start: Vector3<f64>,
    xi_end: Vector3<f64>,
    segments: &[SegmentSpec],
) -> Result<Vector3<f64>, DcmError> {
    check_b(b)?;
    check_vec(&xi_start, "xi_start", None)?;
    check_vec(&xi_end, "xi_end", None)?;
    let Some(first) = segments.first() else {
        return Err(DcmError::NoSegments);
    };
    for (i, s) in segments.iter().enumerate() {
        crate::trajectory::check_spec(s, i)?;
    }
    // ξ_d,T,1 = ξ_d,0,2 from (19) over segments 2 … M (ν_d,0,i = ν_d,T,i−1 as in the trajectory).
    let mut xi_t = xi_end;
    for i in (1..segments.len()).rev() {
        let seg = Segment::backward(
            b,
            segments[i].duration,
            segments[i - 1].vrp_end,
            segments[i].vrp_end,
            xi_t,
        );
        xi_t = seg.dcm_start();
    }
    let t = first.duration;
    let nu_t = first.vrp_end;
    let b_t = b / t;
    let a1 = 360.0 * b_t.powi(4);
    let a2 = a1 * (2.0 * b_t - 1.0) + 60.0 * b_t.powi(3);
    let e = (-t / b).exp();
    let c = a2 - 1.0 - e * (2.0 * a1 + a2);
    if !(c.is_finite() && c < 0.0) {
        return Err(DcmError::NonFinite {
            what: "start VRP",
            index: Some(0),
        });
    }
    let dnu = (xi_start - nu_t - (xi_t - nu_t) * e) / c;
    let mut nu_0 = nu_t - dnu;
    // One correction with the value the closed form (16) itself gives at t = 0.
    let xi_0 = Segment::backward(b, t, nu_0, nu_t, xi_t).eval(0.0).dcm;
    nu_0 -= (xi_start - xi_0) / c;
    if nu_0.iter().all(|v| v.is_finite()) {
        Ok(nu_0)
    } else {
        Err(DcmError::NonFinite {
            what: "start VRP",
            index: Some(0),
        })
    }
}

/// Replaces `segments[0].vrp_start` by [`start_vrp`]`(b, xi_start, xi_end, segments)`; on error
/// the segments are unchanged.
pub fn solve_start_vrp(
    b: f64,
    xi_start: Vector3<f64>,
    xi_end: Vector3<f64>,
    segments: &mut [SegmentSpec],
) -> Result<(), DcmError> {
    let nu_0 = start_vrp(b, xi_start, xi_end, segments)?;
    segments[0].vrp_start = nu_0;
    Ok(())
}
