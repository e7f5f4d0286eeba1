//! Dense linear algebra of the dual active-set method: the Cholesky factor of H and the
//! Goldfarb–Idnani factorisation of the active constraints.
//!
//! With `H = L Lᵀ` and `J = L⁻ᵀ` we have `Jᵀ H J = I`. For the `q` active rows `N = A_Aᵀ`
//! (n × q) the method keeps an orthogonal `Qf` and an upper-triangular `R` (q × q) with
//!
//! ```text
//! J̃ = J Qf = (J₁ J₂),        J̃ᵀ N = ⎡R⎤ ,
//!                                  ⎣0⎦
//! ```
//!
//! so `J₂ J₂ᵀ` is the inverse Hessian restricted to the null space of the active rows and
//! `R⁻¹ J₁ᵀ` is the corresponding pseudo-inverse of `N` (Goldfarb & Idnani 1983, Sec. 3). Adding
//! a row applies Givens rotations to the columns `q..n` of `J̃`; dropping one restores `R` to
//! triangular form by rotations of neighbouring rows, applied to the same columns of `J̃`.
//!
//! Storage is column-major (`j[c]` is column `c`) because every update rotates or combines whole
//! columns.

use super::cholesky::{axpy, dot};
use super::rows::{N_MAX, SparseRow};

/// A plane rotation `(c, s)` with `c a + s b = h ≥ 0`, `−s a + c b = 0`.
#[derive(Debug, Clone, Copy)]
struct Givens {
    c: f64,
    s: f64,
}

impl Givens {
    /// The rotation zeroing `b` against `a`, and the resulting `h = √(a² + b²)`.
    #[inline]
    fn zeroing(a: f64, b: f64) -> (Self, f64) {
        // The entries are forces and inverse-Hessian factors of moderate size, far from
        // overflow, so the plain square root is safe and much cheaper than `hypot`.
        let h = (a * a + b * b).sqrt();
        (Self { c: a / h, s: b / h }, h)
    }

    /// Applies the rotation to the pair of vectors `(u, v)` element-wise.
    #[inline]
    fn apply(self, u: &mut [f64], v: &mut [f64]) {
        for (ui, vi) in u.iter_mut().zip(v.iter_mut()) {
            let (a, b) = (*ui, *vi);
            *ui = self.c * a + self.s * b;
            *vi = self.c * b - self.s * a;
        }
    }
}

/// Two distinct mutable columns `a < b` of a column-major array.
#[inline]
fn two_columns(
    m: &mut [[f64; N_MAX]; N_MAX],
    a: usize,
    b: usize,
) -> (&mut [f64; N_MAX], &mut [f64; N_MAX]) {
    debug_assert!(a < b);
    let (lo, hi) = m.split_at_mut(b);
    (&mut lo[a], &mut hi[0])
}

/// The factorisation `J̃ = (J₁ J₂)`, `R` of the active set (see the module doc).
#[derive(Debug, Clone)]
pub(super) struct Factor {
    /// Columns of `J̃` (n × n).
    j: [[f64; N_MAX]; N_MAX],
    /// Columns of the upper-triangular `R` (q × q).
    r: [[f64; N_MAX]; N_MAX],
    /// Number of variables.
    n: usize,
    /// Number of active rows.
    q: usize,
}

impl Factor {
    pub fn new() -> Self {
        Self {
            j: [[0.0; N_MAX]; N_MAX],
            r: [[0.0; N_MAX]; N_MAX],
            n: 0,
            q: 0,
        }
    }

    /// Forgets the factorisation (q = 0, n = 0).
    pub fn clear(&mut self) {
        self.n = 0;
        self.q = 0;
    }

    /// Number of active rows q.
    #[inline]
    pub fn q(&self) -> usize {
        self.q
    }

    /// Starts from an empty active set: `J̃ = J = L⁻ᵀ` (upper triangular), `q = 0`.
    pub fn reset(&mut self, l: &[[f64; N_MAX]; N_MAX], n: usize) {
        self.n = n;
        self.q = 0;
        // Column c of L⁻ᵀ solves Lᵀ y = e_c (back substitution, zero below row c).
        for c in 0..n {
            let y = &mut self.j[c];
            y[..n].fill(0.0);
            y[c] = 1.0;
            for k in (0..=c).rev() {
                y[k] /= l[k][k];
                let yk = y[k];
                axpy(-yk, &l[k][..k], &mut y[..k]);
            }
        }
    }

    /// `d = J̃ᵀ a` for a sparse row `a`. Returns `|d|²`.
    #[inline]
    pub fn project(&self, row: &SparseRow, d: &mut [f64; N_MAX]) -> f64 {
        let mut norm2 = 0.0;
        for c in 0..self.n {
            let col = &self.j[c];
            let v = row.dot_slice(col);
            d[c] = v;
            norm2 += v * v;
        }
        norm2
    }

    /// `d = J̃ᵀ v` for a dense vector `v`.
    pub fn project_dense(&self, v: &[f64; N_MAX], d: &mut [f64; N_MAX]) {
        let n = self.n;
        for c in 0..n {
            d[c] = dot(&self.j[c][..n], &v[..n]);
        }
    }

    /// The primal step direction `z = −J₂ d₂` per unit multiplier of the row with `d = J̃ᵀ a`.
    /// Returns `|d₂|²`.
    pub fn step_direction(&self, d: &[f64; N_MAX], z: &mut [f64; N_MAX]) -> f64 {
        let n = self.n;
        z[..n].fill(0.0);
        let mut d2 = 0.0;
        for c in self.q..n {
            let dc = d[c];
            d2 += dc * dc;
            if dc != 0.0 {
                axpy(-dc, &self.j[c][..n], &mut z[..n]);
            }
        }
        d2
    }

    /// `r = R⁻¹ d₁`: the rate at which the active multipliers fall per unit multiplier of the
    /// row being added.
    pub fn solve_r(&self, d: &[f64; N_MAX], out: &mut [f64; N_MAX]) {
        let q = self.q;
        out[..q].copy_from_slice(&d[..q]);
        for j in (0..q).rev() {
            out[j] /= self.r[j][j];
            let rj = out[j];
            axpy(-rj, &self.r[j][..j], &mut out[..j]);
        }
    }

    /// `v = R⁻ᵀ b` (forward substitution; `R` read by columns).
    pub fn solve_rt(&self, b: &[f64; N_MAX], out: &mut [f64; N_MAX]) {
        for i in 0..self.q {
            let col = &self.r[i];
            let s = b[i] - dot(&col[..i], &out[..i]);
            out[i] = s / col[i];
        }
    }

    /// `x = J₁ v₁ + J₂ v₂` for the stacked `v`.
    pub fn combine(&self, v: &[f64; N_MAX], x: &mut [f64; N_MAX]) {
        let n = self.n;
        x[..n].fill(0.0);
        for c in 0..n {
            let vc = v[c];
            if vc != 0.0 {
                axpy(vc, &self.j[c][..n], &mut x[..n]);
            }
        }
    }

    /// Appends the row with `d = J̃ᵀ a` (from [`project`](Self::project), overwritten) to the
    /// active set. The caller has checked that `d₂ ≠ 0` (the row is independent).
    pub fn add(&mut self, d: &mut [f64; N_MAX]) {
        let (n, q) = (self.n, self.q);
        // Rotate d₂ onto its first entry, bottom-up; only the columns q..n of J̃ change, so J₁
        // and R stay valid.
        for i in ((q + 1)..n).rev() {
            if d[i] == 0.0 {
                continue;
            }
            let (g, h) = Givens::zeroing(d[i - 1], d[i]);
            d[i - 1] = h;
            d[i] = 0.0;
            let (u, v) = two_columns(&mut self.j, i - 1, i);
            g.apply(&mut u[..n], &mut v[..n]);
        }
        let col = &mut self.r[q];
        col[..=q].copy_from_slice(&d[..=q]);
        self.q += 1;
    }

    /// Removes the active row at position `k` (0-based, in the order of addition).
    pub fn remove(&mut self, k: usize) {
        let (n, q) = (self.n, self.q);
        debug_assert!(k < q);
        // Delete column k of R: the columns after it shift left and R becomes upper
        // Hessenberg in columns k..q−1.
        for c in k..q - 1 {
            self.r[c] = self.r[c + 1];
        }
        // Zero each subdiagonal entry by rotating rows (j, j+1) of R and columns (j, j+1) of J̃.
        for j in k..q - 1 {
            if self.r[j][j + 1] == 0.0 {
                continue;
            }
            let (g, h) = Givens::zeroing(self.r[j][j], self.r[j][j + 1]);
            self.r[j][j] = h;
            self.r[j][j + 1] = 0.0;
            for c in j + 1..q - 1 {
                let col = &mut self.r[c];
                let (a, b) = (col[j], col[j + 1]);
                col[j] = g.c * a + g.s * b;
                col[j + 1] = g.c * b - g.s * a;
            }
            let (u, v) = two_columns(&mut self.j, j, j + 1);
            g.apply(&mut u[..n], &mut v[..n]);
        }
        self.q -= 1;
    }
}
