//! Cholesky factorisation `H = L Lᵀ` of the leading n × n block of a fixed-size array, and the
//! triangular solves built on it. L is stored row-major in the lower triangle.

use super::rows::N_MAX;

/// In-place Cholesky `H = L Lᵀ` of the leading `n × n` block of a row-major symmetric matrix
/// (only the lower triangle is read and overwritten). Returns `false` when `H` is not
/// numerically positive definite (or holds a NaN).
pub(super) fn cholesky(h: &mut [[f64; N_MAX]; N_MAX], n: usize) -> bool {
    for j in 0..n {
        let (done, rest) = h.split_at_mut(j + 1);
        let row_j = &mut done[j];
        let s = row_j[j] - dot(&row_j[..j], &row_j[..j]);
        if !(s > 0.0 && s.is_finite()) {
            return false;
        }
        let l_jj = s.sqrt();
        row_j[j] = l_jj;
        let row_j = &done[j];
        for row_i in rest[..n - j - 1].iter_mut() {
            row_i[j] = (row_i[j] - dot(&row_i[..j], &row_j[..j])) / l_jj;
        }
    }
    true
}

/// `aᵀ b` of two equally long slices.
#[inline]
pub(super) fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// `x += α y`.
#[inline]
pub(super) fn axpy(alpha: f64, y: &[f64], x: &mut [f64]) {
    for (xi, yi) in x.iter_mut().zip(y) {
        *xi += alpha * yi;
    }
}

/// Solves `L y = b` (forward substitution) in place: `x` holds b on entry, y on exit.
pub(super) fn solve_lower(l: &[[f64; N_MAX]; N_MAX], n: usize, x: &mut [f64; N_MAX]) {
    for i in 0..n {
        x[i] = (x[i] - dot(&l[i][..i], &x[..i])) / l[i][i];
    }
}

/// Solves `Lᵀ x = y` (back substitution) in place, reading L by rows.
pub(super) fn solve_upper_t(l: &[[f64; N_MAX]; N_MAX], n: usize, x: &mut [f64; N_MAX]) {
    for k in (0..n).rev() {
        x[k] /= l[k][k];
        let xk = x[k];
        axpy(-xk, &l[k][..k], &mut x[..k]);
    }
}
