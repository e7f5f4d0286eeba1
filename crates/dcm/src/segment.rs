//! One reference trajectory segment with precomputed coefficients (Sec. IV-A).

use nalgebra::Vector3;

use crate::error::DcmError;
use crate::segment_spec::SegmentSpec;
use crate::state::DcmState;
use crate::vrp::{quintic_blend, quintic_point};

/// One reference trajectory segment (Sec. IV-A) on local time t ∈ [0, T], with precomputed
/// coefficients.
///
/// The segment is anchored at its *final* DCM ξ_d,T (the backward recursion (19)) and its
/// *initial* CoM x_d,0 (the forward chaining of (21)). The unstable homogeneous term of (16) is
/// stored as c_T = 2 γ3 e^{T/b} (from (18)), so evaluation only ever multiplies by the decaying
/// factors e^{−(T−t)/b} and e^{−t/b}; see the crate documentation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Segment {
    /// DCM time constant b (s).
    b: f64,
    /// Duration T (s).
    duration: f64,
    /// b_T = b / T (1).
    b_t: f64,
    /// e^{−T/b} (1).
    exp_neg_t: f64,
    /// ν_d,0 (m).
    nu_0: Vector3<f64>,
    /// ν_d,T (m).
    nu_t: Vector3<f64>,
    /// γ1 (m), eq. (17).
    gamma1: Vector3<f64>,
    /// γ2 (m), eq. (17).
    gamma2: Vector3<f64>,
    /// c_T = 2 γ3 e^{T/b} = ξ_d,T − ν_d,T − 2 γ1 − γ2 (m), eq. (18).
    c_t: Vector3<f64>,
    /// γ3 = ½ c_T e^{−T/b} (m), eq. (17).
    gamma3: Vector3<f64>,
    /// γ4 = γ1 − γ3 + (x_d,0 − ν_d,0) (m), eq. (20).
    gamma4: Vector3<f64>,
    /// ξ_d,0 (m), eq. (19).
    xi_0: Vector3<f64>,
    /// ξ_d,T (m).
    xi_t: Vector3<f64>,
    /// x_d,0 (m).
    x_0: Vector3<f64>,
    /// x_d,T (m), eq. (21).
    x_t: Vector3<f64>,
}

impl Segment {
    /// Builds a single segment from its VRP boundary values `spec`, its final DCM ξ_d,T = `xi_end`
    /// (m) and its initial CoM x_d,0 = `x0` (m); `b` is the DCM time constant (s).
    ///
    /// The initial DCM follows from (19). For a whole plan use [`crate::Trajectory`], which
    /// chains segments as in Sec. IV-B.
    pub fn new(
        b: f64,
        spec: &SegmentSpec,
        xi_end: Vector3<f64>,
        x0: Vector3<f64>,
    ) -> Result<Self, DcmError> {
        crate::trajectory::check_b(b)?;
        crate::trajectory::check_vec(&xi_end, "xi_end", None)?;
        crate::trajectory::check_vec(&x0, "x0", None)?;
        crate::trajectory::check_spec(spec, 0)?;
        let mut seg = Self::backward(b, spec.duration, spec.vrp_start, spec.vrp_end, xi_end);
        seg.set_com_start(x0);
        seg.check_finite(0)?;
        Ok(seg)
    }

    /// Backward step (19): the DCM-side coefficients of a segment from its final DCM ξ_d,T.
    /// The CoM side is filled in later by [`Segment::set_com_start`]. Inputs are assumed valid.
    pub(crate) fn backward(
        b: f64,
        duration: f64,
        nu_0: Vector3<f64>,
        nu_t: Vector3<f64>,
        xi_t: Vector3<f64>,
    ) -> Self {
        let b_t = b / duration;
        let b_t2 = b_t * b_t;
        let b_t3 = b_t2 * b_t;
        let dnu = nu_t - nu_0;
        let gamma1 = dnu * (360.0 * b_t2 * b_t2); // (17)
        let gamma2 = gamma1 * (2.0 * b_t - 1.0) + dnu * (60.0 * b_t3); // (17)
        let c_t = xi_t - nu_t - gamma1 * 2.0 - gamma2; // (18): 2 γ3 e^{T/b}
        let exp_neg_t = (-duration / b).exp();
        let xi_0 = nu_0 + gamma2 + c_t * exp_neg_t; // (19)
        Self {
            b,
            duration,
            b_t,
            exp_neg_t,
            nu_0,
            nu_t,
            gamma1,
            gamma2,
            c_t,
            gamma3: c_t * (0.5 * exp_neg_t),
            gamma4: Vector3::zeros(),
            xi_0,
            xi_t,
            x_0: Vector3::zeros(),
            x_t: Vector3::zeros(),
        }
    }

    /// Sets the initial CoM x_d,0 (m) and computes γ4 (20) and x_d,T (21).
    pub(crate) fn set_com_start(&mut self, x_0: Vector3<f64>) {
        self.x_0 = x_0;
        self.gamma4 = self.gamma1 - self.gamma3 + (x_0 - self.nu_0); // (20)
        // (21), with γ3 e^{T/b} = ½ c_T.
        self.x_t = self.nu_t + self.gamma1 + self.c_t * 0.5 + self.gamma4 * self.exp_neg_t;
    }

    /// Returns `NonFinite` if any coefficient overflowed (only for absurd inputs).
    pub(crate) fn check_finite(&self, index: usize) -> Result<(), DcmError> {
        let all = [
            self.gamma1,
            self.gamma2,
            self.c_t,
            self.gamma3,
            self.gamma4,
            self.xi_0,
            self.x_t,
        ];
        if all.iter().all(|v| v.iter().all(|c| c.is_finite())) {
            Ok(())
        } else {
            Err(DcmError::NonFinite {
                what: "segment coefficients",
                index: Some(index),
            })
        }
    }

    /// Duration T (s).
    pub fn duration(&self) -> f64 {
        self.duration
    }

    /// DCM time constant b (s).
    pub fn b(&self) -> f64 {
        self.b
    }

    /// Reference state at local time `t_local` (s) by the closed forms (15), (16), (20) with the
    /// rates from (9), (10), (12).
    ///
    /// `t_local` is clamped to [0, T]; NaN gives [`DcmState::nan`]. Allocates nothing.
    pub fn eval(&self, t_local: f64) -> DcmState {
        if t_local.is_nan() {
            return DcmState::nan();
        }
        let t = t_local.clamp(0.0, self.duration);
        let big_t = self.duration;
        let b = self.b;
        let t_t = t / big_t;
        let dnu = self.nu_t - self.nu_0;

        // (15) and its time derivatives.
        let blend = quintic_blend(t_t);
        let nu = quintic_point(t_t, &self.nu_0, &self.nu_t);
        let nu_dot = dnu * (blend.first / big_t);
        let nu_ddot = dnu * (blend.second / (big_t * big_t));

        // Decaying exponentials only: e^{−(T−t)/b} and e^{−t/b}.
        let decay_back = (-(big_t - t) / b).exp();
        let decay_fwd = (-t / b).exp();

        // (16), with 2 γ3 e^{t/b} = c_T e^{−(T−t)/b}.
        let xi = nu
            + nu_dot * b
            + nu_ddot * (b * b)
            + self.gamma1 * ((t_t / self.b_t) * (t_t + 2.0 * self.b_t - 1.0))
            + self.gamma2
            + self.c_t * decay_back;

        // (20), with γ3 e^{t/b} = ½ c_T e^{−(T−t)/b}.
        let x = nu
            + nu_ddot * (b * b)
            + self.gamma1 * (2.0 * t_t - 1.0)
            + self.c_t * (0.5 * decay_back)
            + self.gamma4 * decay_fwd;

        DcmState::from_positions(b, nu, nu_dot, nu_ddot, xi, x)
    }

    /// Initial DCM ξ_d,0 (m), from the backward recursion (19).
    pub fn dcm_start(&self) -> Vector3<f64> {
        self.xi_0
    }

    /// Final DCM ξ_d,T (m), the boundary condition of (19).
    pub fn dcm_end(&self) -> Vector3<f64> {
        self.xi_t
    }

    /// Initial CoM x_d,0 (m).
    pub fn com_start(&self) -> Vector3<f64> {
        self.x_0
    }

    /// Final CoM x_d,T (m), eq. (21).
    pub fn com_end(&self) -> Vector3<f64> {
        self.x_t
    }

    /// Initial VRP ν_d,0 (m).
    pub fn vrp_start(&self) -> Vector3<f64> {
        self.nu_0
    }

    /// Final VRP ν_d,T (m).
    pub fn vrp_end(&self) -> Vector3<f64> {
        self.nu_t
    }

    /// γ1 = 360 b_T⁴ (ν_d,T − ν_d,0) (m), eq. (17).
    pub fn gamma1(&self) -> Vector3<f64> {
        self.gamma1
    }

    /// γ2 = γ1 (2 b_T − 1) + 60 b_T³ (ν_d,T − ν_d,0) (m), eq. (17).
    pub fn gamma2(&self) -> Vector3<f64> {
        self.gamma2
    }

    /// γ3 = ½ (ξ_d,0 − ν_d,0 − γ2) (m), eq. (17), computed as ½ c_T e^{−T/b} from (18).
    ///
    /// For long segments this is tiny (it may underflow to zero); the evaluation never uses it
    /// multiplied by e^{t/b}.
    pub fn gamma3(&self) -> Vector3<f64> {
        self.gamma3
    }

    /// γ4 = γ1 − γ3 + (x_d,0 − ν_d,0) (m), eq. (20).
    pub fn gamma4(&self) -> Vector3<f64> {
        self.gamma4
    }
}
