//! Orthonormal bases of one contact's active rows and of their null space.
//!
//! The rows of different contacts act on disjoint 6-vectors, so `A_S` is block diagonal and its
//! null space is spanned by the per-contact null spaces. For contact k with active rows
//! `A_k` (q_k × 6) a Householder QR `A_kᵀ = Q_k (R_k; 0)` gives the range basis `Q_k,1`
//! (6 × q_k), the null-space basis `Z_k = Q_k,2` (6 × (6 − q_k)), the least-norm solution
//! `x_p = Q_k,1 R_k⁻ᵀ b_k` of `A_k x = b_k` and the multipliers `λ_k = −R_k⁻¹ Q_k,1ᵀ ρ_k` of a
//! stationarity residual `ρ_k ∈ range(A_kᵀ)`.

use nalgebra::{Matrix6, Vector6};

/// A diagonal entry of R below this fraction of its column's norm marks a dependent row.
const RANK_TOL: f64 = 1e-10;

/// The QR factorisation of one contact's active rows.
#[derive(Debug, Clone, Copy)]
pub(super) struct ContactBasis {
    /// The orthogonal `Q_k`: columns `0..q` span the active rows, `q..6` their null space.
    pub q_mat: Matrix6<f64>,
    /// Upper-triangular `R_k` in its leading `q × q` block.
    r: Matrix6<f64>,
    /// Number of active rows q_k.
    pub q: usize,
}

impl ContactBasis {
    /// The basis of an empty active set (`Q = I`).
    pub fn new() -> Self {
        Self {
            q_mat: Matrix6::identity(),
            r: Matrix6::zeros(),
            q: 0,
        }
    }

    /// Factors the `q` columns `a[..q]` (the active rows as 6-vectors). Returns `false` if they
    /// are (numerically) linearly dependent.
    pub fn factor(&mut self, a: &[Vector6<f64>]) -> bool {
        let q = a.len();
        self.q = q;
        let mut b = Matrix6::zeros();
        for (c, col) in a.iter().enumerate() {
            b.set_column(c, col);
        }
        let mut reflectors = [Vector6::zeros(); 6];
        for j in 0..q {
            let col_norm = b.column(j).norm();
            let x0 = b[(j, j)];
            let tail2: f64 = (j + 1..6).map(|i| b[(i, j)] * b[(i, j)]).sum();
            let norm = (x0 * x0 + tail2).sqrt();
            if norm.is_nan() || norm <= RANK_TOL * col_norm {
                return false;
            }
            // H = I − 2 v vᵀ / vᵀv maps x = b[j.., j] to (α, 0, …) with α = −sign(x0) |x|.
            let alpha = if x0 >= 0.0 { -norm } else { norm };
            let mut v = Vector6::zeros();
            for i in j..6 {
                v[i] = b[(i, j)];
            }
            v[j] -= alpha;
            let v_norm2 = v.norm_squared();
            for c in j..q {
                let s = 2.0 * v.dot(&b.column(c)) / v_norm2;
                for i in j..6 {
                    b[(i, c)] -= s * v[i];
                }
            }
            reflectors[j] = v;
        }
        self.r = b;
        // Q = H_0 H_1 … H_{q−1}: apply the reflectors to I in reverse order.
        let mut qm = Matrix6::identity();
        for v in reflectors[..q].iter().rev() {
            let v_norm2 = v.norm_squared();
            for c in 0..6 {
                let s = 2.0 * v.dot(&qm.column(c)) / v_norm2;
                for i in 0..6 {
                    qm[(i, c)] -= s * v[i];
                }
            }
        }
        self.q_mat = qm;
        true
    }

    /// The least-norm solution `x_p = Q₁ R⁻ᵀ b` of `A_k x = b` (b in `b[..q]`).
    pub fn particular(&self, b: &[f64]) -> Vector6<f64> {
        let q = self.q;
        // y = R⁻ᵀ b: forward substitution with Rᵀ.
        let mut y = [0.0; 6];
        for i in 0..q {
            let s: f64 = (0..i).map(|j| self.r[(j, i)] * y[j]).sum();
            y[i] = (b[i] - s) / self.r[(i, i)];
        }
        let mut x = Vector6::zeros();
        for c in 0..q {
            x += self.q_mat.column(c) * y[c];
        }
        x
    }

    /// The multipliers `λ = −R⁻¹ Q₁ᵀ ρ` that balance a stationarity residual `ρ` (written to
    /// `out[..q]`).
    pub fn multipliers(&self, rho: &Vector6<f64>, out: &mut [f64]) {
        let q = self.q;
        for c in 0..q {
            out[c] = -self.q_mat.column(c).dot(rho);
        }
        for i in (0..q).rev() {
            let s: f64 = (i + 1..q).map(|j| self.r[(i, j)] * out[j]).sum();
            out[i] = (out[i] - s) / self.r[(i, i)];
        }
    }
}
