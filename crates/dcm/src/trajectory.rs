//! A sequence of reference trajectory segments (Sec. IV-B).

use nalgebra::Vector3;

use crate::error::{DcmError, VRP_CONTINUITY_TOL};
use crate::segment::Segment;
use crate::segment_spec::SegmentSpec;
use crate::state::DcmState;

/// A sequence of reference trajectory segments (Sec. IV-B) on t ∈ [0, T], T = Σ T_i.
///
/// Built from the initial CoM x_d,0 = x_0, the final DCM ξ_d,T,N and the VRP plan. The DCM
/// boundary values of every segment come from the backward recursion (19) started at ξ_d,T,N
/// (numerically stable, it multiplies by e^{−T_i/b}); the CoM is chained forward with
/// x_d,0,i+1 = x_d,T,i from (21). The DCM at the end of the plan equals ξ_d,T,N to rounding
/// however long the plan is.
///
/// Model/data split: the segment coefficients are the model; [`Trajectory::rebuild`] rewrites
/// them in the existing storage, and [`Trajectory::eval`] allocates nothing.
#[derive(Debug, Clone)]
pub struct Trajectory {
    /// DCM time constant b (s).
    b: f64,
    /// The segments, in time order.
    segments: Vec<Segment>,
    /// Start time of each segment (s), `starts[0] = 0`.
    starts: Vec<f64>,
    /// Total duration T = Σ T_i (s).
    duration: f64,
    /// Scratch for building a new plan, swapped in on success so that a failed rebuild leaves
    /// the trajectory unchanged.
    spare_segments: Vec<Segment>,
    /// Scratch start times, see `spare_segments`.
    spare_starts: Vec<f64>,
}

impl Trajectory {
    /// Builds the reference trajectory of Sec. IV-B.
    ///
    /// * `b` — DCM time constant (s), positive (see [`crate::time_constant`]);
    /// * `x0` — initial CoM x_d,0 (m);
    /// * `xi_end` — DCM at the end of the last segment ξ_d,T,N (m), typically the last VRP;
    /// * `segments` — the plan (T_i, ν_d,0,i, ν_d,T,i); consecutive VRPs must match within 1e-12 m
    ///   (the start of segment i is then taken to be exactly the end of segment i − 1).
    ///
    /// ξ_d,0,i follows from (19) applied backwards from the last segment.
    pub fn new(
        b: f64,
        x0: Vector3<f64>,
        xi_end: Vector3<f64>,
        segments: &[SegmentSpec],
    ) -> Result<Self, DcmError> {
        check_b(b)?;
        let mut traj = Self {
            b,
            segments: Vec::with_capacity(segments.len()),
            starts: Vec::with_capacity(segments.len()),
            duration: 0.0,
            spare_segments: Vec::with_capacity(segments.len()),
            spare_starts: Vec::with_capacity(segments.len()),
        };
        traj.rebuild(x0, xi_end, segments)?;
        Ok(traj)
    }

    /// Same as [`Trajectory::new`] with the same `b`, reusing the storage: once the capacity
    /// suffices, rebuilding allocates nothing. Gives bit-identical results to `new`.
    ///
    /// On error the trajectory is left unchanged.
    pub fn rebuild(
        &mut self,
        x0: Vector3<f64>,
        xi_end: Vector3<f64>,
        segments: &[SegmentSpec],
    ) -> Result<(), DcmError> {
        validate(x0, xi_end, segments)?;
        let b = self.b;
        let n = segments.len();

        // Backward pass, eq. (19): ξ_d,T,N = xi_end, ξ_d,T,i = ξ_d,0,i+1. Pushed last-first.
        let out = &mut self.spare_segments;
        out.clear();
        let mut xi_t = xi_end;
        for i in (0..n).rev() {
            // ν_d,0,i = ν_d,T,i−1 exactly (Sec. IV-B).
            let nu_0 = if i == 0 {
                segments[0].vrp_start
            } else {
                segments[i - 1].vrp_end
            };
            let seg = Segment::backward(b, segments[i].duration, nu_0, segments[i].vrp_end, xi_t);
            xi_t = seg.dcm_start();
            out.push(seg);
        }
        out.reverse();

        // Forward pass, eq. (21): x_d,0,1 = x0, x_d,0,i+1 = x_d,T,i.
        let mut x_0 = x0;
        for (i, seg) in out.iter_mut().enumerate() {
            seg.set_com_start(x_0);
            seg.check_finite(i)?;
            x_0 = seg.com_end();
        }

        let starts = &mut self.spare_starts;
        starts.clear();
        let mut t = 0.0;
        for seg in out.iter() {
            starts.push(t);
            t += seg.duration();
        }
        if !t.is_finite() {
            return Err(DcmError::NonFinite {
                what: "total duration",
                index: None,
            });
        }

        std::mem::swap(&mut self.segments, &mut self.spare_segments);
        std::mem::swap(&mut self.starts, &mut self.spare_starts);
        self.duration = t;
        Ok(())
    }

    /// DCM time constant b (s).
    pub fn b(&self) -> f64 {
        self.b
    }

    /// Total duration T = Σ T_i (s).
    pub fn duration(&self) -> f64 {
        self.duration
    }

    /// Number of segments N.
    pub fn segment_count(&self) -> usize {
        self.segments.len()
    }

    /// Segment `i` (panics if `i >= segment_count()`).
    pub fn segment(&self, i: usize) -> &Segment {
        &self.segments[i]
    }

    /// All segments in time order.
    pub fn segments(&self) -> &[Segment] {
        &self.segments
    }

    /// Start time of segment `i` (s) (panics if `i >= segment_count()`).
    pub fn segment_start_time(&self, i: usize) -> f64 {
        self.starts[i]
    }

    /// Index of the segment containing time `t` (s).
    ///
    /// A time exactly at a boundary belongs to the later segment; `t <= 0` (or NaN) gives 0 and
    /// `t >= duration()` gives the last index. Binary search, allocates nothing.
    pub fn segment_at(&self, t: f64) -> usize {
        let last = self.segments.len() - 1;
        if t.is_nan() || t <= 0.0 {
            0
        } else if t >= self.duration {
            last
        } else {
            // Number of segments starting at or before t; starts[0] = 0 < t so it is ≥ 1.
            (self.starts.partition_point(|&s| s <= t) - 1).min(last)
        }
    }

    /// Closed-form reference state at time `t` (s) from the segment containing it.
    ///
    /// * `t < 0` evaluates at 0;
    /// * `t > duration()` continues with a fixed-VRP segment at the last VRP: (16) and (20) with
    ///   ν constant, started from the final DCM and CoM, so a controller may run past the plan
    ///   (the DCM then diverges as e^{(t−T)/b} unless ξ_d,T,N equals the last VRP);
    /// * NaN gives [`DcmState::nan`].
    ///
    /// Allocates nothing: a binary search over the start times and a fixed number of flops.
    pub fn eval(&self, t: f64) -> DcmState {
        if t.is_nan() {
            return DcmState::nan();
        }
        let last = self.segments.len() - 1;
        if t >= self.duration {
            let seg = &self.segments[last];
            if t == self.duration {
                return seg.eval(seg.duration());
            }
            return self.eval_after_end(t - self.duration);
        }
        let i = self.segment_at(t);
        self.segments[i].eval((t - self.starts[i]).max(0.0))
    }

    /// Fixed-VRP continuation τ = t − T (s) after the end of the plan: (16) and (20) with
    /// γ1 = γ2 = 0, ν = ν_d,T,N, ξ(0) = ξ_d,T,N and x(0) = x_d,T,N.
    fn eval_after_end(&self, tau: f64) -> DcmState {
        let seg = &self.segments[self.segments.len() - 1];
        let b = self.b;
        let nu = seg.vrp_end();
        let grow = (tau / b).exp();
        let decay = (-tau / b).exp();
        let gamma3 = (seg.dcm_end() - nu) * 0.5; // (17) with γ2 = 0
        let gamma4 = -gamma3 + (seg.com_end() - nu); // (20) with γ1 = 0
        let xi = nu + gamma3 * (2.0 * grow); // (16)
        let x = nu + gamma3 * grow + gamma4 * decay; // (20)
        let zero = Vector3::zeros();
        DcmState::from_positions(b, nu, zero, zero, xi, x)
    }

    /// Initial DCM ξ_d,0,1 (m) of the plan, from (19).
    pub fn dcm_start(&self) -> Vector3<f64> {
        self.segments[0].dcm_start()
    }

    /// Final DCM ξ_d,T,N (m), the `xi_end` the plan was built with.
    pub fn dcm_end(&self) -> Vector3<f64> {
        self.segments[self.segments.len() - 1].dcm_end()
    }

    /// Initial CoM x_d,0,1 (m), the `x0` the plan was built with.
    pub fn com_start(&self) -> Vector3<f64> {
        self.segments[0].com_start()
    }

    /// Final CoM x_d,T,N (m), from (21).
    pub fn com_end(&self) -> Vector3<f64> {
        self.segments[self.segments.len() - 1].com_end()
    }

    /// Final VRP ν_d,T,N (m).
    pub fn vrp_end(&self) -> Vector3<f64> {
        self.segments[self.segments.len() - 1].vrp_end()
    }
}

/// Checks that `b` is finite and positive.
pub(crate) fn check_b(b: f64) -> Result<(), DcmError> {
    if !b.is_finite() {
        Err(DcmError::NonFinite {
            what: "b",
            index: None,
        })
    } else if b <= 0.0 {
        Err(DcmError::NonPositiveTimeConstant { b })
    } else {
        Ok(())
    }
}

/// Checks that every component of `v` is finite.
pub(crate) fn check_vec(
    v: &Vector3<f64>,
    what: &'static str,
    index: Option<usize>,
) -> Result<(), DcmError> {
    if v.iter().all(|c| c.is_finite()) {
        Ok(())
    } else {
        Err(DcmError::NonFinite { what, index })
    }
}

/// Checks one segment description: finite values and a positive duration.
pub(crate) fn check_spec(spec: &SegmentSpec, index: usize) -> Result<(), DcmError> {
    if !spec.duration.is_finite() {
        return Err(DcmError::NonFinite {
            what: "duration",
            index: Some(index),
        });
    }
    if spec.duration <= 0.0 {
        return Err(DcmError::NonPositiveDuration {
            index,
            value: spec.duration,
        });
    }
    check_vec(&spec.vrp_start, "vrp_start", Some(index))?;
    check_vec(&spec.vrp_end, "vrp_end", Some(index))
}

/// Validates the whole input of [`Trajectory::rebuild`] before anything is written.
fn validate(
    x0: Vector3<f64>,
    xi_end: Vector3<f64>,
    segments: &[SegmentSpec],
) -> Result<(), DcmError> {
    check_vec(&x0, "x0", None)?;
    check_vec(&xi_end, "xi_end", None)?;
    if segments.is_empty() {
        return Err(DcmError::NoSegments);
    }
    for (i, spec) in segments.iter().enumerate() {
        check_spec(spec, i)?;
        if i > 0 {
            let gap = (spec.vrp_start - segments[i - 1].vrp_end).norm();
            if gap > VRP_CONTINUITY_TOL {
                return Err(DcmError::DiscontinuousVrp { index: i, gap });
            }
        }
    }
    Ok(())
}
