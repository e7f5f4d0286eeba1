//! The standing calibration: before the plan starts, the robot bows its torso once and back so
//! that the vertical part of the CoM offset becomes observable
//! ([`mcdcm_control::VerticalOffsetFit`]); the controller then carries it like the horizontal
//! part (the reference shift moves the model CoM by −δ̂_z).
//!
//! # Why it is needed and why it is off by default
//!
//! A CoM higher or lower than the model's changes no moment of an upright robot, so the
//! horizontal estimator cannot see it and the plant's CoM runs that far above or below the plan
//! (20.3 mm on TORO for 3 cm of torso offset, measured without the calibration). Nothing in the
//! paper's plans tilts the torso (at most 1.5° on step_over), so the plan cannot reveal it. The
//! calibration costs [`Calibration::DURATION`] seconds before the plan and tilts the torso by
//! [`CalibrationOptions::tilt`]; a run with it is a different run (every time from the start of
//! the run moves by the duration), so it is asked for: `mcdcm run --calibrate`, the FMU's
//! `calibrate` parameter, a sweep file's `calibrate: true`.
//!
//! # The motion (times from the start of the run, s)
//!
//! | phase | from | to | torso pitch θ | samples |
//! |---|---|---|---|---|
//! | settle | 0 | 0.2 | 0 | – |
//! | upright | 0.2 | 0.8 | 0 | weight 1 |
//! | bow | 0.8 | 1.6 | 0 → θ_m, smoothstep | – |
//! | settle | 1.6 | 2.0 | θ_m | – |
//! | bowed | 2.0 | 2.8 | θ_m | weight 1 |
//! | back | 2.8 | 3.6 | θ_m → 0, smoothstep | – |
//! | settle | 3.6 | 4.0 | 0 | – |
//!
//! On a URDF robot ([`crate::TreePlanController`]) the base link bows: its reference is
//! R_y(θ) · upright and the fit's axis R · upright⁻¹ · e_z, the base axis that is vertical when
//! the robot stands upright.
//!
//! θ is a rotation about the world y axis (the torso's z axis leans towards +x, forward),
//! smoothstep θ_m (3 s² − 2 s³), peak angular acceleration 6 θ_m / (0.8 s)² (0.65 rad/s² at
//! 4°). Samples are taken only while the torso holds still, so the model's angular momentum
//! rate, which a mass error makes wrong, does not enter them. At 2.8 s the fit is solved and
//! δ̂_z set; the shift filter (ω = 4 rad/s) has moved 90 % of it by 3.8 s, and the plan starts
//! at 4.0 s from the reference x_d(0) the robot stood on all along (the schedule at plan
//! time 0, the CoM reference static). The plan's clock is the run time less 4.0 s; pushes and
//! the run's times stay run times.
//!
//! Sensitivity: the fit sees sin θ_m · δ_z of horizontal offset, 1.4 mm for 2 cm at 4°; the
//! 0.8 s windows average 800 samples each.

use mcdcm_control::VerticalOffsetFit;
use mcdcm_dcm::DcmState;
use nalgebra::{UnitQuaternion, Vector3};
use serde::Serialize;

use crate::error::SimError;
use crate::plan::ExecutionPlan;
use crate::retime::Retimer;

/// Where a tick of the plan's controller reads the plan: the plan's clock and its reference.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Clocked {
    /// Run time less the calibration's duration (s): the time the re-timing runs on.
    pub t_plan: f64,
    /// Whether the tick is in the calibration.
    pub calibrating: bool,
    /// Plan time τ (s), 0 during the calibration.
    pub tau: f64,
    /// The reference: the re-timed plan's at τ, or x_d(0) at rest during the calibration.
    pub state: DcmState,
}

/// The standing calibration's options. Off by default.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CalibrationOptions {
    /// Whether the run starts with the calibration.
    pub enabled: bool,
    /// The bow's torso pitch θ_m (rad), in (0, 10°]; 4° by default (the torso tilt limit of the
    /// acceptance runs is 5°).
    pub tilt: f64,
}

impl Default for CalibrationOptions {
    fn default() -> Self {
        Self {
            enabled: false,
            tilt: 4f64.to_radians(),
        }
    }
}

impl CalibrationOptions {
    /// The default options, the calibration on if `enabled`.
    pub fn with_enabled(enabled: bool) -> Self {
        Self {
            enabled,
            ..Self::default()
        }
    }

    /// The plan's clock and reference at run time `t` (s) with `retimer`'s clock on `plan`, `b`
    /// the DCM time constant (s). Without the calibration t_plan = t exactly.
    pub(crate) fn clocked(
        &self,
        t: f64,
        retimer: &Retimer,
        b: f64,
        plan: &ExecutionPlan,
    ) -> Clocked {
        let t_plan = t - self.duration();
        let calibrating = self.enabled && t_plan < -1e-9;
        let (tau, state) = if calibrating {
            let mut rest = plan.trajectory.eval(0.0);
            rest.com_vel = Vector3::zeros();
            rest.com_acc = Vector3::zeros();
            rest.dcm = rest.com;
            rest.vrp = rest.com;
            (0.0, rest)
        } else {
            let retimed = retimer.reference(t_plan, b, |tau| plan.trajectory.eval(tau));
            (retimed.tau, retimed.state)
        };
        Clocked {
            t_plan,
            calibrating,
            tau,
            state,
        }
    }

    /// Seconds of calibration before the plan: [`Calibration::DURATION`] when enabled, else 0.
    pub fn duration(&self) -> f64 {
        if self.enabled {
            Calibration::DURATION
        } else {
            0.0
        }
    }

    pub(crate) fn validate(&self) -> Result<(), SimError> {
        if self.enabled && !(self.tilt > 0.0 && self.tilt <= 10f64.to_radians()) {
            return Err(SimError::Option {
                name: "calibration tilt",
                value: self.tilt,
                reason: "must be in (0, 10°] (radians)",
            });
        }
        Ok(())
    }
}

/// What the calibration found (`summary.json`'s `calibration`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CalibrationResult {
    /// The vertical CoM offset δ̂_z set in the controller (m); `None` if the fit had too little
    /// excitation (the torso did not bow, e.g. the robot fell) and δ̂_z stayed 0.
    pub vertical_offset_m: Option<f64>,
    /// The fit's excitation, the variance of the torso axis's horizontal part over the samples.
    pub excitation: f64,
    /// The summed sample weight (one per sampled tick).
    pub samples: f64,
    /// The run time the plan started at (s).
    pub plan_start_s: f64,
}

/// The calibration's state in a run: the fit so far and, once solved, its result. `Copy`,
/// fixed-size.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Calibration {
    fit: VerticalOffsetFit,
    result: Option<CalibrationResult>,
}

impl Calibration {
    /// Seconds from the start of the run to the plan's start.
    pub const DURATION: f64 = 4.0;
    /// When the fit is solved (s).
    pub const SOLVE_AT: f64 = 2.8;
    const UPRIGHT: (f64, f64) = (0.2, 0.8);
    const BOW: (f64, f64) = (0.8, 1.6);
    const BOWED: (f64, f64) = (2.0, 2.8);
    const BACK: (f64, f64) = (2.8, 3.6);

    /// The torso pitch at run time `t` for the bow θ_m = `tilt` (rad).
    pub fn pitch(t: f64, tilt: f64) -> f64 {
        let smooth = |s: f64| {
            let s = s.clamp(0.0, 1.0);
            s * s * (3.0 - 2.0 * s)
        };
        let ramp = |(a, b): (f64, f64)| smooth((t - a) / (b - a));
        tilt * (ramp(Self::BOW) - ramp(Self::BACK))
    }

    /// The torso reference at run time `t`: the pitch about the world y axis.
    pub fn torso_reference(t: f64, tilt: f64) -> UnitQuaternion<f64> {
        UnitQuaternion::from_axis_angle(&Vector3::y_axis(), Self::pitch(t, tilt))
    }

    /// The weight of a sample at run time `t`: 1 in the upright and bowed windows, else 0.
    pub fn weight(t: f64) -> f64 {
        let inside = |(a, b): (f64, f64)| t >= a && t < b;
        if inside(Self::UPRIGHT) || inside(Self::BOWED) {
            1.0
        } else {
            0.0
        }
    }

    /// Adds a tick's sample at run time `t` (before [`Self::SOLVE_AT`]): the horizontal offset
    /// measurement (`None` when the estimator measured nothing) and the torso's z axis.
    pub fn sample(&mut self, t: f64, measured: Option<Vector3<f64>>, torso_axis: &Vector3<f64>) {
        if self.result.is_none()
            && let Some(m) = measured
        {
            self.fit.add(&m, torso_axis, Self::weight(t));
        }
    }

    /// Solves the fit once, at the first tick at or after [`Self::SOLVE_AT`]; returns δ̂_z to set
    /// then (`Some(None)` if the fit refused), `None` at every other tick.
    pub fn solve_at(&mut self, t: f64) -> Option<Option<f64>> {
        if self.result.is_some() || t < Self::SOLVE_AT {
            return None;
        }
        let z = self.fit.solve();
        self.result = Some(CalibrationResult {
            vertical_offset_m: z,
            excitation: self.fit.excitation(),
            samples: self.fit.weight(),
            plan_start_s: Self::DURATION,
        });
        Some(z)
    }

    /// One calibrating tick at run time `t`: [`Self::sample`], then [`Self::solve_at`]; returns
    /// the δ̂_z (m) to set in the controller on the tick the fit is solved (0 if it refused).
    pub fn tick(
        &mut self,
        t: f64,
        measured: Option<Vector3<f64>>,
        torso_axis: &Vector3<f64>,
    ) -> Option<f64> {
        self.sample(t, measured, torso_axis);
        self.solve_at(t).map(|z| z.unwrap_or(0.0))
    }

    /// The result, once solved.
    pub fn result(&self) -> Option<&CalibrationResult> {
        self.result.as_ref()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_bow_is_smooth_and_back_upright_before_the_plan() {
        let tilt = 4f64.to_radians();
        assert_eq!(Calibration::pitch(0.0, tilt), 0.0);
        assert_eq!(Calibration::pitch(0.8, tilt), 0.0);
        assert_eq!(Calibration::pitch(1.6, tilt), tilt);
        assert_eq!(Calibration::pitch(2.4, tilt), tilt);
        assert_eq!(Calibration::pitch(3.6, tilt), 0.0);
        assert_eq!(
            Calibration::torso_reference(Calibration::DURATION, tilt),
            UnitQuaternion::identity()
        );
        // No step: consecutive 1 ms ticks differ by at most the peak rate 1.5 θ_m / 0.8 s.
        let mut last = 0.0;
        for k in 0..4000 {
            let p = Calibration::pitch(k as f64 * 1e-3, tilt);
            assert!((p - last).abs() <= 1.5 * tilt / 0.8 * 1e-3 + 1e-12);
            last = p;
        }
        // Samples only while the torso holds still.
        for t in [0.1, 0.9, 1.5, 1.8, 3.0, 3.9] {
            assert_eq!(Calibration::weight(t), 0.0, "t = {t}");
        }
        for t in [0.5, 2.5] {
            assert_eq!(Calibration::weight(t), 1.0, "t = {t}");
        }
    }

    #[test]
    fn solves_once_at_its_time() {
        let mut c = Calibration::default();
        let tilt = 4f64.to_radians();
        for k in 0..2800 {
            let t = k as f64 * 1e-3;
            let axis = Calibration::torso_reference(t, tilt) * Vector3::z();
            // A torso-fixed offset 15 mm along its z axis, seen horizontally.
            c.sample(t, Some(0.015 * Vector3::new(axis.x, axis.y, 0.0)), &axis);
            assert_eq!(c.solve_at(t), None);
        }
        let z = c.solve_at(2.8).unwrap().unwrap();
        assert!((z - 0.015).abs() < 1e-12, "{z}");
        assert_eq!(c.solve_at(2.801), None);
        // 600 upright and 800 bowed ticks, give or take a window edge's rounding.
        assert!((c.result().unwrap().samples - 1400.0).abs() <= 2.0);
    }
}
