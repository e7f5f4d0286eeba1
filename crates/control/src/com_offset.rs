//! The CoM-offset estimator: where gravity acts, relative to the model's whole-body CoM.
//!
//! The controller computes the CoM x_m from its own model of the mass distribution
//! ([`crate::WholeBodyCom`]). A real robot's CoM c differs from it by an offset δ = c − x_m (a
//! payload, a battery, cables, a wrong link mass). A force observer cannot see δ: it changes no
//! force, only the moment gravity exerts about the point the controller balances about. The
//! estimator finds it from that moment.
//!
//! **Moment balance.** The wrench QP is asked for a torque τ_d about the estimated CoM
//! ĉ = x_m + δ̂ and returns contact wrenches whose moment about ĉ is
//! M = τ_d + w_div,τ (the QP's achieved wrench, `WrenchSolution::w_div`). Gravity, −F_z e_z with
//! F_z the vertical contact force that carries the weight, acts at c, so with the error
//! e = δ − δ̂ the centroidal angular momentum L obeys
//!
//! L̇ = M + e × (−F_z e_z) = M + F_z (−e_y, e_x, 0),
//!
//! so at every instant e_x = (L̇_y − M_y) / F_z and e_y = (M_x − L̇_x) / F_z. L̇ is the model's
//! own: the angular momentum about its CoM from the measured base twist and joint rates
//! ([`crate::Centroidal`], the torso's rotation and every link's motion), differenced over the
//! tick, ΔL = L_k − L_{k−1}. The estimate integrates the error,
//!
//! δ̂_{k+1} = clamp(δ̂_k + λ (ΔL_y − Δt M_y, Δt M_x − ΔL_x) / F_z, ±δ_max)  (per axis),
//!
//! with λ = [`BalanceGains::com_offset_rate`] and δ_max = [`BalanceGains::com_offset_max`]; the
//! clamp is the anti-windup (the state itself is bounded, so it leaves saturation as soon as the
//! error changes sign). On a plant that is the model but for δ this is δ̂̇ = λ (δ − δ̂): first
//! order, 90 % in ln 10 / λ = 1.15 s at λ = 2 1/s, whatever the torso PD or the limbs do; with
//! a mass error the model's L̇ is off by that factor, and what is left of the limbs' reactions
//! moves δ̂ by as much. Taking L̇ = 0 instead (the estimate's first form) reads the swing leg's
//! reaction as an offset: δ̂ wandered ±6 mm on nominal step_over (0.6 mm with L̇), its CoM RMS
//! was 1.9 mm (1.53; 1.45 with the estimator off), and a 2.1 N·s push in σ3 fell (it stands).
//! The update runs only while the contacts carry at least half the model's weight
//! (F_z ≥ m g / 2): in the air, or touching down, the moment says nothing about δ. The vertical
//! component of δ changes no moment of an upright robot and the update leaves δ̂_z alone (0
//! unless set): it is found only by bowing the torso, which turns part of it horizontal
//! ([`crate::VerticalOffsetFit`], the standing calibration of `mcdcm_sim`), and then set with
//! [`ComOffsetEstimate::set_vertical`]; the shift below carries it like the horizontal part.
//! Left unknown, the true CoM runs δ_z above or below the plan (the DCM time constant b changes
//! slightly, which the DCM law (13) absorbs).
//!
//! **Moving the CoM.** Knowing δ̂, the controller wants the true CoM on the plan, i.e. the model
//! CoM at x_d − δ̂. Fed into the DCM error, the correction would decay at K_ξ only (0.3 1/s:
//! 3.3 s), far slower than a stance lasts. Instead the reference is shifted by s, a smooth copy
//! of δ̂ with its own derivatives, and the DCM law (13) runs on the model CoM with the reference
//! (x_d − s, ẋ_d − ṡ, ẍ_d − s̈): the feed-forward m ẍ_d of (13) then moves the CoM with s
//! instead of waiting for the error to decay. s follows δ̂ through a critically damped
//! second-order filter,
//!
//! s̈ = ω² (δ̂ − s) − 2 ω ṡ,  ω = [`BalanceGains::com_shift_rate`],
//!
//! integrated semi-implicitly (ṡ first, then s) each tick. A step of δ̂ reaches 90 % of s in
//! 3.9 / ω (0.98 s at ω = 4 rad/s), with a peak acceleration ω² δ̂ (0.32 m/s² for 2 cm) the
//! double support carries easily. Every quantity is in metres, world frame, SI units.

use nalgebra::Vector3;

use crate::gains::BalanceGains;

/// The estimate δ̂ and the reference shift s of the CoM-offset estimator (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ComOffsetEstimate {
    /// Estimated offset δ̂ of the CoM gravity acts on from the model's CoM (m, world; z only as
    /// set by [`Self::set_vertical`], else 0).
    pub offset: Vector3<f64>,
    /// Reference shift s, the filtered δ̂ (m).
    pub shift: Vector3<f64>,
    /// Its velocity ṡ (m/s).
    pub shift_velocity: Vector3<f64>,
    /// Its acceleration s̈ (m/s²) in the last tick.
    pub shift_acceleration: Vector3<f64>,
    /// The offset the last update measured, δ̂ + e (m, world; z = 0), before the gain and the
    /// clamp: the instantaneous measurement the vertical fit uses
    /// ([`crate::VerticalOffsetFit`]). `None` when the last update measured nothing (in the
    /// air, touching down, λ = 0).
    pub measured: Option<Vector3<f64>>,
}

impl ComOffsetEstimate {
    /// One estimator step from the moment `moment` (N·m, world) the contacts were asked for
    /// about the estimated CoM in the last tick, the vertical contact force `f_z` (N) they
    /// carried and the change ΔL (kg·m²/s, world) of the model's angular momentum about its CoM
    /// over that tick; `weight` = m g (N) of the model. Then one filter step of the shift. Δt,
    /// λ, δ_max and ω from `gains`; λ = 0 freezes δ̂, ω = 0 freezes the shift.
    pub fn update(
        &mut self,
        moment: &Vector3<f64>,
        momentum_change: &Vector3<f64>,
        f_z: f64,
        weight: f64,
        gains: &BalanceGains,
    ) {
        let dt = gains.dt;
        self.measured = None;
        if gains.com_offset_rate > 0.0 && f_z >= 0.5 * weight && f_z.is_finite() {
            // e = ((L̇_y − M_y) / F_z, (M_x − L̇_x) / F_z), L̇ = ΔL / Δt.
            let l_dot = momentum_change / dt;
            let error = Vector3::new((l_dot.y - moment.y) / f_z, (moment.x - l_dot.x) / f_z, 0.0);
            let step = gains.com_offset_rate * dt;
            let max = gains.com_offset_max;
            if error.x.is_finite() && error.y.is_finite() {
                self.measured = Some(Vector3::new(
                    self.offset.x + error.x,
                    self.offset.y + error.y,
                    0.0,
                ));
            }
            for i in 0..2 {
                if error[i].is_finite() {
                    self.offset[i] = (self.offset[i] + step * error[i]).clamp(-max, max);
                }
            }
        }
        let w = gains.com_shift_rate;
        if w > 0.0 {
            let acc = w * w * (self.offset - self.shift) - 2.0 * w * self.shift_velocity;
            self.shift_velocity += dt * acc;
            self.shift += dt * self.shift_velocity;
            self.shift_acceleration = acc;
        } else {
            self.shift_acceleration = Vector3::zeros();
        }
    }
}

impl ComOffsetEstimate {
    /// Sets the vertical offset δ̂_z (m), clamped to ±`gains.com_offset_max`; the update never
    /// changes it, the shift follows it through its filter. Found by the calibration's bow
    /// ([`crate::VerticalOffsetFit`]); a non-finite value leaves δ̂_z as it is.
    pub fn set_vertical(&mut self, z: f64, gains: &BalanceGains) {
        if z.is_finite() {
            self.offset.z = z.clamp(-gains.com_offset_max, gains.com_offset_max);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A rigid body standing on a point contact that the estimator drives: gravity at c, the
    /// contacts asked for the moment of a PD on the tilt, the estimate moving the balance point.
    /// The moment the contacts exert about ĉ at rest is F_z (e_y, −e_x): fed back, δ̂ → δ.
    #[test]
    fn converges_to_a_known_offset() {
        let gains = BalanceGains::default();
        let weight = 750.0;
        let delta = Vector3::new(0.012, -0.021, 0.0);
        let mut est = ComOffsetEstimate::default();
        // Quasi-static: the moment that holds gravity's about ĉ.
        let mut t = 0.0;
        let mut t90 = None;
        while t < 5.0 {
            let e = delta - est.offset;
            let moment = Vector3::new(weight * e.y, -weight * e.x, 0.0);
            est.update(&moment, &Vector3::zeros(), weight, weight, &gains);
            t += gains.dt;
            if t90.is_none() && (delta - est.offset).norm() < 0.1 * delta.norm() {
                t90 = Some(t);
            }
        }
        // After 5 s the first-order error is |δ| e^{−5 λ}.
        let residual = delta.norm() * (-5.0 * gains.com_offset_rate).exp();
        assert!(
            (est.offset - delta).norm() < 1.5 * residual,
            "{:?}",
            est.offset
        );
        assert!(
            (est.shift - delta).norm() < 1e-3 * delta.norm(),
            "{:?}",
            est.shift
        );
        assert_eq!(est.offset.z, 0.0);
        // First order at λ: 90 % at ln 10 / λ.
        let expected = 10f64.ln() / gains.com_offset_rate;
        let t90 = t90.unwrap();
        assert!((t90 - expected).abs() < 0.01, "t90 {t90} s vs {expected} s");
    }

    /// Saturation: an offset beyond δ_max leaves δ̂ at δ_max, and the estimate leaves the bound
    /// as soon as the moment changes sign (no windup beyond the clamp).
    #[test]
    fn windup_is_bounded() {
        let gains = BalanceGains::default();
        let weight = 750.0;
        let mut est = ComOffsetEstimate::default();
        // A huge constant moment for 10 s.
        for _ in 0..10_000 {
            est.update(
                &Vector3::new(-200.0, 300.0, 0.0),
                &Vector3::zeros(),
                weight,
                weight,
                &gains,
            );
        }
        let max = gains.com_offset_max;
        assert_eq!(est.offset.x, -max);
        assert_eq!(est.offset.y, -max);
        // Reverse it: one tick later the estimate is already inside the bound.
        est.update(
            &Vector3::new(200.0, -300.0, 0.0),
            &Vector3::zeros(),
            weight,
            weight,
            &gains,
        );
        assert!(
            est.offset.x > -max && est.offset.y > -max,
            "{:?}",
            est.offset
        );
    }

    /// Nothing to estimate in the air or when the moment is zero: the estimate does not move.
    #[test]
    fn no_moment_or_no_support_changes_nothing() {
        let gains = BalanceGains::default();
        let mut est = ComOffsetEstimate::default();
        for _ in 0..1000 {
            est.update(&Vector3::zeros(), &Vector3::zeros(), 750.0, 750.0, &gains);
        }
        // It measured a zero offset every tick and moved nothing.
        assert_eq!(est.measured, Some(Vector3::zeros()));
        assert_eq!(
            ComOffsetEstimate {
                measured: None,
                ..est
            },
            ComOffsetEstimate::default()
        );
        for _ in 0..1000 {
            est.update(
                &Vector3::new(50.0, 50.0, 0.0),
                &Vector3::zeros(),
                100.0,
                750.0,
                &gains,
            );
        }
        assert_eq!(est.offset, Vector3::zeros());
        assert_eq!(est.measured, None);
    }

    /// The shift filter for a step of δ̂ against the closed-form step response of a critically
    /// damped second-order filter, s(t) = δ (1 − (1 + ω t) e^{−ω t}).
    #[test]
    fn the_shift_follows_the_closed_form() {
        let gains = BalanceGains {
            com_offset_rate: 0.0, // δ̂ held
            ..BalanceGains::default()
        };
        let w = gains.com_shift_rate;
        let mut est = ComOffsetEstimate {
            offset: Vector3::new(0.02, 0.0, 0.0),
            ..Default::default()
        };
        let mut worst: f64 = 0.0;
        for k in 1..=3000 {
            est.update(&Vector3::zeros(), &Vector3::zeros(), 750.0, 750.0, &gains);
            let t = k as f64 * gains.dt;
            let exact = 0.02 * (1.0 - (1.0 + w * t) * (-w * t).exp());
            worst = worst.max((est.shift.x - exact).abs());
        }
        // Semi-implicit Euler at 1 ms: first-order error, ≈ ω Δt of the amplitude.
        assert!(worst < 0.02 * w * gains.dt, "worst {worst}");
        assert!(worst > 0.0);
    }
}
