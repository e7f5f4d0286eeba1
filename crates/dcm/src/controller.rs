//! The DCM tracking controller, eqs. (7), (13) and (14).

use nalgebra::{Matrix3, Vector3};

use crate::error::DcmError;
use crate::trajectory::check_b;

/// DCM tracking controller (Sec. III–IV): the VRP law (7), which makes the DCM error obey
/// ė_ξ = −K_ξ e_ξ (8), and its equivalent CoM force law (13) with the spring-damper gains (14).
///
/// Parameters only (no state); every method is a handful of flops and allocates nothing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DcmController {
    /// Total robot mass m (kg).
    mass: f64,
    /// DCM time constant b (s).
    b: f64,
    /// Diagonal of K_ξ (1/s).
    k_xi: Vector3<f64>,
}

impl DcmController {
    /// Controller with total mass `mass` (kg), time constant `b` (s) and K_ξ = diag(`k_xi`) (1/s).
    ///
    /// The values are not checked; the paper requires m > 0, b > 0 and K_ξ positive definite.
    /// Use [`DcmController::try_new`] to validate them.
    pub fn new(mass: f64, b: f64, k_xi: Vector3<f64>) -> Self {
        Self { mass, b, k_xi }
    }

    /// Like [`DcmController::new`], but rejects a non-positive or non-finite mass or `b`, and a
    /// non-positive or non-finite gain.
    pub fn try_new(mass: f64, b: f64, k_xi: Vector3<f64>) -> Result<Self, DcmError> {
        if !(mass.is_finite() && mass > 0.0) {
            return Err(DcmError::NonPositiveMass { mass });
        }
        check_b(b)?;
        for (axis, &value) in k_xi.iter().enumerate() {
            if !(value.is_finite() && value > 0.0) {
                return Err(DcmError::InvalidGain { axis, value });
            }
        }
        Ok(Self::new(mass, b, k_xi))
    }

    /// Total robot mass m (kg).
    pub fn mass(&self) -> f64 {
        self.mass
    }

    /// DCM time constant b (s).
    pub fn b(&self) -> f64 {
        self.b
    }

    /// Diagonal of the DCM gain K_ξ (1/s).
    pub fn k_xi(&self) -> Vector3<f64> {
        self.k_xi
    }

    /// Commanded VRP (m), eq. (7): ν = ξ_d − b ξ̇_d + (I + b K_ξ)(ξ − ξ_d).
    ///
    /// `xi` is the measured DCM (m), `xi_d` and `xi_d_dot` the reference DCM (m) and its rate
    /// (m/s).
    pub fn vrp_command(
        &self,
        xi: &Vector3<f64>,
        xi_d: &Vector3<f64>,
        xi_d_dot: &Vector3<f64>,
    ) -> Vector3<f64> {
        let nu_d = xi_d - xi_d_dot * self.b;
        let gain = self.k_xi.map(|k| 1.0 + self.b * k);
        nu_d + gain.component_mul(&(xi - xi_d)) // (7)
    }

    /// CoM stiffness K_c = (m / b) K_ξ (N/m), eq. (14).
    pub fn stiffness(&self) -> Matrix3<f64> {
        Matrix3::from_diagonal(&(self.k_xi * (self.mass / self.b)))
    }

    /// CoM damping D_c = (m / b)(I + b K_ξ) (N·s/m), eq. (14).
    pub fn damping(&self) -> Matrix3<f64> {
        Matrix3::from_diagonal(&self.damping_diagonal())
    }

    /// Diagonal of D_c (N·s/m).
    fn damping_diagonal(&self) -> Vector3<f64> {
        let m_over_b = self.mass / self.b;
        self.k_xi.map(|k| m_over_b * (1.0 + self.b * k))
    }

    /// Total CoM force (N), eq. (13): f = K_c (x_d − x) + D_c (ẋ_d − ẋ) + m ẍ_d.
    ///
    /// `x`, `x_dot` are the measured CoM (m) and velocity (m/s); `x_d`, `x_d_dot`, `x_d_ddot`
    /// the reference CoM (m), velocity (m/s) and acceleration (m/s²). The force includes
    /// gravity compensation only through ẍ_d and the VRP height (it is the total force of (5)).
    pub fn force(
        &self,
        x: &Vector3<f64>,
        x_dot: &Vector3<f64>,
        x_d: &Vector3<f64>,
        x_d_dot: &Vector3<f64>,
        x_d_ddot: &Vector3<f64>,
    ) -> Vector3<f64> {
        let k_c = self.k_xi * (self.mass / self.b);
        let d_c = self.damping_diagonal();
        k_c.component_mul(&(x_d - x)) + d_c.component_mul(&(x_d_dot - x_dot)) + x_d_ddot * self.mass
    }
}
