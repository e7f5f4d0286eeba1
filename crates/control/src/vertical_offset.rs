//! The vertical CoM offset, found by bowing the torso: a least-squares fit of the horizontal
//! offset measurements against the torso's axis.
//!
//! **Why a bow.** The CoM-offset estimator ([`crate::ComOffsetEstimate`]) measures the
//! horizontal offset δ_xy of the CoM gravity acts on from the model's, from the moment the
//! contacts exert about the model CoM. A vertical offset δ_z changes no moment of an upright
//! robot: gravity is parallel to it. Most of an unmodelled mass sits in the torso (a battery,
//! a payload, cables), so its offset is fixed in the torso frame, δ = R δ_T. Pitching the torso
//! by θ then moves the vertical part into the horizontal plane, by sin θ · δ_T,z, which the
//! horizontal measurement sees.
//!
//! **The fit.** Every sample is one tick's instantaneous horizontal measurement
//! m = δ̂ + e (m, world; the estimate before the tick plus the error that tick measured,
//! [`crate::ComOffsetEstimate::measured`]) and the torso's z axis a = R e_z. With the offset
//! fixed in the torso and the torso's x and y axes nearly horizontal during a small bow
//! (cos θ ≥ 0.997 at 4°),
//!
//!   m_x = c_x + a_x δ_z,   m_y = c_y + a_y δ_z,
//!
//! three unknowns: the horizontal offsets c_x, c_y and the vertical δ_z (the part of the offset
//! along the torso's z axis, the vertical offset of the upright robot). Weighted least squares
//! with weights w_k ∈ [0, 1]:
//!
//!   δ_z = Σ w (a − ā)·(m − m̄) / Σ w |a − ā|²,  ā = Σ w a / Σ w,  m̄ = Σ w m / Σ w
//!
//! (the normal equations of the three unknowns with c eliminated). The denominator is the
//! excitation: without a bow it is ~0 and the fit refuses to answer ([`MIN_EXCITATION`]).
//! The measurement noise σ_m becomes σ_m / (sin θ √N_eff) in δ_z; a bias that does not follow
//! the bow (a leg's mass error, the contact model) is absorbed by c. What follows the bow but is
//! not an offset (the model's L̇ wrong by a mass error while the torso accelerates) is kept out
//! by weighting only samples where the torso holds still (the calibration's weights).
//!
//! Units: metres, dimensionless axes; accumulates sums only (no allocation, `Copy`).

use nalgebra::{Vector2, Vector3};

/// The smallest excitation Σ w |a − ā|² / Σ w (the variance of the torso axis's horizontal
/// part) for which [`VerticalOffsetFit::solve`] answers: (sin 1°)² / 4, i.e. about a bow of
/// 1° held for half the samples. Below it δ_z is not observable.
pub const MIN_EXCITATION: f64 = 7.6e-5;

/// The running sums of the least-squares fit (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct VerticalOffsetFit {
    w: f64,
    a: Vector2<f64>,
    m: Vector2<f64>,
    aa: f64,
    am: f64,
}

impl VerticalOffsetFit {
    /// Adds one sample: the horizontal offset measurement `measured` (m, world; its z ignored),
    /// the torso's z axis `axis` (world, unit) and the weight `weight` ≥ 0. A non-finite sample
    /// or weight is left out.
    pub fn add(&mut self, measured: &Vector3<f64>, axis: &Vector3<f64>, weight: f64) {
        let (m, a) = (measured.xy(), axis.xy());
        let finite = m.iter().chain(a.iter()).all(|v| v.is_finite());
        if !(weight > 0.0 && weight.is_finite() && finite) {
            return;
        }
        self.w += weight;
        self.a += weight * a;
        self.m += weight * m;
        self.aa += weight * a.norm_squared();
        self.am += weight * a.dot(&m);
    }

    /// The summed weight of the samples so far.
    pub fn weight(&self) -> f64 {
        self.w
    }

    /// The excitation Σ w |a − ā|² / Σ w (dimensionless; 0 without samples).
    pub fn excitation(&self) -> f64 {
        if self.w > 0.0 {
            (self.aa - self.a.norm_squared() / self.w) / self.w
        } else {
            0.0
        }
    }

    /// δ_z (m): the offset along the torso's z axis, or `None` while the excitation is below
    /// [`MIN_EXCITATION`].
    pub fn solve(&self) -> Option<f64> {
        if self.w <= 0.0 {
            return None;
        }
        // Σ w |a − ā|², the excitation times Σ w.
        let den = self.aa - self.a.norm_squared() / self.w;
        if den / self.w < MIN_EXCITATION {
            return None;
        }
        let num = self.am - self.a.dot(&self.m) / self.w;
        Some(num / den).filter(|z| z.is_finite())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A torso that bows by θ(t) about y, the measurement the true offset (δ_x, δ_y, δ_z) in the
    /// torso frame gives, cos-exact, plus a deterministic ±0.2 mm noise: the fit finds δ_z to
    /// well within the noise over sin θ.
    #[test]
    fn finds_a_known_vertical_offset_from_a_bow() {
        let delta = Vector3::new(0.012, -0.007, 0.021);
        let mut fit = VerticalOffsetFit::default();
        let mut noise = 0.37_f64;
        for k in 0..3000 {
            let theta = if (1000..2000).contains(&k) {
                4f64.to_radians()
            } else {
                0.0
            };
            let r = nalgebra::Rotation3::from_axis_angle(&Vector3::y_axis(), theta);
            noise = (noise * 3.7 + 0.13).fract();
            let m = r * delta + Vector3::new(4e-4 * (noise - 0.5), 0.0, 0.0);
            fit.add(&m, &(r * Vector3::z()), 1.0);
        }
        let z = fit.solve().expect("a 4° bow excites the fit");
        // cos 4° · δ_x is absorbed by c to (1 − cos 4°) δ_x / sin 4° = 0.4 mm.
        assert!((z - delta.z).abs() < 1e-3, "δ_z {z} against {}", delta.z);
    }

    #[test]
    fn refuses_without_a_bow_and_ignores_bad_samples() {
        let mut fit = VerticalOffsetFit::default();
        assert_eq!(fit.solve(), None);
        for k in 0..1000 {
            let m = Vector3::new(0.01 + 1e-5 * k as f64, 0.0, 0.0);
            fit.add(&m, &Vector3::z(), 1.0);
        }
        assert_eq!(fit.excitation(), 0.0);
        assert_eq!(fit.solve(), None);
        let before = fit;
        fit.add(&Vector3::new(f64::NAN, 0.0, 0.0), &Vector3::x(), 1.0);
        fit.add(&Vector3::zeros(), &Vector3::x(), f64::INFINITY);
        fit.add(&Vector3::zeros(), &Vector3::x(), 0.0);
        assert_eq!(fit, before);
    }
}
