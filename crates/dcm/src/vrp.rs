//! The fifth-order blending polynomial of the VRP trajectory, eq. (15) (also used for the
//! end-effector trajectories, eq. (22)).

use nalgebra::Vector3;

/// Value and first two derivatives of the blend p(t_T) = 10 t_T³ − 15 t_T⁴ + 6 t_T⁵ with respect
/// to the normalised time t_T (all dimensionless).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct QuinticBlend {
    /// p(t_T); 0 at t_T = 0 and 1 at t_T = 1.
    pub value: f64,
    /// dp/dt_T = 30 t_T² (1 − t_T)².
    pub first: f64,
    /// d²p/dt_T² = 60 t_T (1 − t_T)(1 − 2 t_T).
    pub second: f64,
}

/// Evaluates the blend of eq. (15) at normalised time `t_t` = t / T ∈ [0, 1].
///
/// The value is computed from the nearer end (p(t_T) = 1 − p(1 − t_T) for t_T > ½), so it is
/// exactly 0 at t_T = 0 and exactly 1 at t_T = 1. A trajectory point is ν_0 + value · (ν_T − ν_0);
/// the time derivatives are `first / T` and `second / T²`.
pub fn quintic_blend(t_t: f64) -> QuinticBlend {
    let s = t_t;
    let r = 1.0 - s;
    // By symmetry 1 − p(s) = p(1 − s).
    let value = if s <= 0.5 { p_of(s) } else { 1.0 - p_of(r) };
    QuinticBlend {
        value,
        first: 30.0 * s * s * r * r,
        second: 60.0 * s * r * (r - s),
    }
}

/// The point of eq. (15) at normalised time `t_t` ∈ [0, 1]: `from + p(t_t) (to − from)` (m).
///
/// Evaluated from the nearer end, so it returns `from` exactly at t_T = 0 and `to` exactly at
/// t_T = 1; consecutive segments therefore join without a rounding gap.
pub fn quintic_point(t_t: f64, from: &Vector3<f64>, to: &Vector3<f64>) -> Vector3<f64> {
    let delta = to - from;
    if t_t <= 0.5 {
        from + delta * p_of(t_t)
    } else {
        to - delta * p_of(1.0 - t_t)
    }
}

/// p(u) = u³ (10 − 15 u + 6 u²), eq. (15).
fn p_of(u: f64) -> f64 {
    u * u * u * (10.0 + u * (-15.0 + 6.0 * u))
}

#[cfg(test)]
mod tests {
    use super::quintic_blend;

    #[test]
    fn ends_and_middle() {
        let a = quintic_blend(0.0);
        let b = quintic_blend(1.0);
        let m = quintic_blend(0.5);
        assert_eq!((a.value, a.first, a.second), (0.0, 0.0, 0.0));
        assert_eq!((b.value, b.first, b.second), (1.0, 0.0, 0.0));
        assert!((m.value - 0.5).abs() < 1e-15);
        // Peak rate 15/8 at the midpoint (the T_c,min bound of Sec. V-B).
        assert!((m.first - 15.0 / 8.0).abs() < 1e-15);
        assert!(m.second.abs() < 1e-15);
    }
}
