//! End-effector reference of a limb between two contacts, eq. (22), through via points.
//!
//! A swing from `p_ci` (left at `t_i`) to `p_cj` (reached at `t_j`) through via points
//! `v_1 … v_n` is a chain of n + 1 pieces, each the quintic (22) with zero velocity and
//! acceleration at its ends. Piece k has the least duration the speed limit allows,
//! `T_k,min = 15/8 · max_axis(|Δp_k,axis| / v_max,axis)` (Sec. V-B), and the swing's duration
//! `T_c = t_j − t_i` is shared among the pieces in proportion to their `T_k,min`, so every
//! piece is equally far from its speed limit. The swing is kinematically too fast when
//! `T_c < Σ T_k,min`. Without via points this is exactly the paper's single interpolation.

use nalgebra::Vector3;

/// Most pieces a swing may have (via points + 1).
pub const MAX_SWING_PIECES: usize = 8;

/// A planned swing of one limb.
#[derive(Debug, Clone, PartialEq)]
pub struct Swing {
    /// Corner points: the start contact, the via points, the end contact (m).
    pub points: Vec<Vector3<f64>>,
    /// Time the limb leaves the start contact (s).
    pub t_start: f64,
    /// Time it reaches the end contact (s).
    pub t_end: f64,
    /// Duration of each piece (s).
    pub piece_durations: Vec<f64>,
    /// Σ T_k,min: the shortest duration the speed limit allows (s).
    pub min_duration: f64,
}

/// The quintic s(τ) = 10τ³ − 15τ⁴ + 6τ⁵ of eqs. (15) and (22) and its first derivative in τ.
pub fn quintic(tau: f64) -> (f64, f64) {
    let t2 = tau * tau;
    let s = t2 * tau * (10.0 - 15.0 * tau + 6.0 * t2);
    let ds = 30.0 * t2 * (1.0 - 2.0 * tau + t2);
    (s, ds)
}

/// T_c,min of one straight piece: 15/8 · max_axis |Δp_axis| / v_max,axis (s), Sec. V-B.
pub fn min_piece_duration(from: &Vector3<f64>, to: &Vector3<f64>, v_max: &Vector3<f64>) -> f64 {
    let d = (to - from).abs();
    15.0 / 8.0 * (d.x / v_max.x).max(d.y / v_max.y).max(d.z / v_max.z)
}

impl Swing {
    /// A swing through `points` (start, via…, end) between `t_start` and `t_end`.
    pub fn new(points: Vec<Vector3<f64>>, t_start: f64, t_end: f64, v_max: &Vector3<f64>) -> Self {
        let mins: Vec<f64> = points
            .windows(2)
            .map(|w| min_piece_duration(&w[0], &w[1], v_max))
            .collect();
        let min_duration: f64 = mins.iter().sum();
        let total = t_end - t_start;
        let piece_durations = if min_duration > 0.0 {
            mins.iter().map(|m| total * m / min_duration).collect()
        } else {
            vec![total / mins.len() as f64; mins.len()]
        };
        Swing {
            points,
            t_start,
            t_end,
            piece_durations,
            min_duration,
        }
    }

    /// Whether the swing respects the speed limit v_max (Σ T_k,min ≤ T_c, to 1 ns).
    pub fn respects_speed_limit(&self) -> bool {
        self.t_end - self.t_start >= self.min_duration - 1e-9
    }

    /// Reference position p_d(t) (m) for t in [t_start, t_end]; clamped outside.
    pub fn position(&self, t: f64) -> Vector3<f64> {
        let (k, t0, tk) = self.piece(t);
        let tau = if tk > 0.0 {
            ((t - t0) / tk).clamp(0.0, 1.0)
        } else {
            1.0
        };
        let (s, _) = quintic(tau);
        self.points[k] + s * (self.points[k + 1] - self.points[k])
    }

    /// The piece that holds `t` (the last one past the end): its index, start time and
    /// duration.
    fn piece(&self, t: f64) -> (usize, f64, f64) {
        let mut t0 = self.t_start;
        let last = self.piece_durations.len() - 1;
        for (k, &tk) in self.piece_durations.iter().enumerate() {
            if t < t0 + tk || k == last {
                return (k, t0, tk);
            }
            t0 += tk;
        }
        (last, t0, 0.0)
    }

    /// Reference velocity ṗ_d(t) (m/s): s'(τ) / T_k · Δp_k; zero outside the swing.
    pub fn velocity(&self, t: f64) -> Vector3<f64> {
        let (k, t0, tk) = self.piece(t);
        if tk <= 0.0 || t < t0 || t > t0 + tk {
            return Vector3::zeros();
        }
        let (_, ds) = quintic((t - t0) / tk);
        ds / tk * (self.points[k + 1] - self.points[k])
    }

    /// Reference acceleration p̈_d(t) (m/s²): s''(τ) / T_k² · Δp_k with
    /// s''(τ) = 60τ − 180τ² + 120τ³; zero outside the swing.
    pub fn acceleration(&self, t: f64) -> Vector3<f64> {
        let (k, t0, tk) = self.piece(t);
        if tk <= 0.0 || t < t0 || t > t0 + tk {
            return Vector3::zeros();
        }
        let tau = (t - t0) / tk;
        let dds = tau * (60.0 - 180.0 * tau + 120.0 * tau * tau);
        dds / (tk * tk) * (self.points[k + 1] - self.points[k])
    }
}
