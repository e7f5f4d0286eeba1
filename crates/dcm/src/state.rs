//! The reference state returned by trajectory evaluation.

use nalgebra::Vector3;

/// Reference state at one instant (all world frame, SI units).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct DcmState {
    /// VRP position ν_d (m), eq. (15).
    pub vrp: Vector3<f64>,
    /// VRP velocity ν̇_d (m/s), derivative of eq. (15).
    pub vrp_vel: Vector3<f64>,
    /// VRP acceleration ν̈_d (m/s²), second derivative of eq. (15).
    pub vrp_acc: Vector3<f64>,
    /// DCM position ξ_d (m), eq. (16).
    pub dcm: Vector3<f64>,
    /// DCM velocity ξ̇_d = (ξ_d − ν_d) / b (m/s), eq. (10).
    pub dcm_vel: Vector3<f64>,
    /// CoM position x_d (m), eq. (20).
    pub com: Vector3<f64>,
    /// CoM velocity ẋ_d = (ξ_d − x_d) / b (m/s), eq. (9).
    pub com_vel: Vector3<f64>,
    /// CoM acceleration ẍ_d = (x_d − ν_d) / b² (m/s²), eq. (12).
    pub com_acc: Vector3<f64>,
}

impl DcmState {
    /// A state whose every component is NaN (returned for a NaN evaluation time).
    pub fn nan() -> Self {
        let n = Vector3::repeat(f64::NAN);
        Self {
            vrp: n,
            vrp_vel: n,
            vrp_acc: n,
            dcm: n,
            dcm_vel: n,
            com: n,
            com_vel: n,
            com_acc: n,
        }
    }

    /// Fills the derived rates from the positions ξ_d, x_d, ν_d: ξ̇_d by eq. (10), ẋ_d by eq. (9)
    /// and ẍ_d by eq. (12); `b` is the DCM time constant (s).
    pub(crate) fn from_positions(
        b: f64,
        vrp: Vector3<f64>,
        vrp_vel: Vector3<f64>,
        vrp_acc: Vector3<f64>,
        dcm: Vector3<f64>,
        com: Vector3<f64>,
    ) -> Self {
        let inv_b = 1.0 / b;
        Self {
            vrp,
            vrp_vel,
            vrp_acc,
            dcm,
            dcm_vel: (dcm - vrp) * inv_b, // (10)
            com,
            com_vel: (dcm - com) * inv_b,           // (9)
            com_acc: (com - vrp) * (inv_b * inv_b), // (12)
        }
    }
}
