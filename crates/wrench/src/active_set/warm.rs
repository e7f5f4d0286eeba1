//! Warm start from the active set S of the previous solve (see the module doc).
//!
//! Two paths, both exact in the sense that a wrong S costs time, never the answer:
//!
//! * [`try_remembered_optimum`](ActiveSetSolver::try_remembered_optimum): the cheap check. It
//!   solves the equality-constrained problem on S through the Schur complement
//!   `S_c = A_S H⁻¹ A_Sᵀ = Yᵀ Y`, `Y = L⁻¹ A_Sᵀ` (sparse right-hand sides), and accepts the point
//!   only if it satisfies the KKT conditions of the full QP: every multiplier ≥ 0 and every row
//!   within tolerance. Then no Goldfarb–Idnani factorisation is needed at all.
//! * [`start_from_memory`](ActiveSetSolver::start_from_memory): otherwise, factor S into
//!   `J̃`, `R`, drop rows with negative multipliers until the equality-constrained minimum is
//!   dual feasible, and let the dual iteration continue from there.

use super::cholesky::{axpy, cholesky, dot, solve_lower, solve_lower_sparse, solve_upper_t};
use super::{ActiveSetSolver, DEP_TOL, FEAS_TOL, remove_active};

/// Rounds of iterative refinement of the Schur-complement solve.
const REFINEMENT_ROUNDS: usize = 3;

impl ActiveSetSolver {
    /// Checks whether the remembered active set is optimal for the current problem; if so,
    /// installs its point and multipliers and returns `true`. Needs `data.l = L` and
    /// `data.x = −H⁻¹ g`.
    pub(super) fn try_remembered_optimum(&mut self, n: usize) -> bool {
        let data = &mut self.data;
        let q = self.memory.len;
        let active = &self.memory.active[..q];
        // Y = L⁻¹ A_Sᵀ, column by column.
        for (c, &i) in active.iter().enumerate() {
            solve_lower_sparse(&data.l, n, self.rows.row(i as usize), &mut data.y[c]);
        }
        // S_c = Yᵀ Y (lower triangle) and its Cholesky factor.
        for a in 0..q {
            for b in 0..=a {
                data.schur[a][b] = dot(&data.y[a][..n], &data.y[b][..n]);
            }
        }
        if !cholesky(&mut data.schur, q) {
            return false;
        }
        // λ = S_c⁻¹ (A_S x_u − b_S) and x = x_u − H⁻¹ A_Sᵀ λ = x_u − L⁻ᵀ (Y λ), with x_u = −H⁻¹ g
        // the unconstrained minimum. S_c inherits cond(H) ≈ 1/ε_rel, so the first solve leaves
        // A_S x − b_S at up to 10⁻² N; iterative refinement (solve again for the residual) removes
        // it in one or two rounds.
        data.d[..n].copy_from_slice(&data.x[..n]);
        data.lambda[..q].fill(0.0);
        for round in 0..=REFINEMENT_ROUNDS {
            let mut worst = 0.0f64;
            for (c, &i) in active.iter().enumerate() {
                let row = self.rows.row(i as usize);
                let residual = row.residual(&data.d);
                worst = worst.max((residual * row.inv_norm).abs());
                data.v[c] = residual;
            }
            if worst <= 0.1 * FEAS_TOL {
                break;
            }
            if round == REFINEMENT_ROUNDS {
                DBG[1].fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                return false;
            }
            solve_lower(&data.schur, q, &mut data.v);
            solve_upper_t(&data.schur, q, &mut data.v);
            data.z[..n].fill(0.0);
            for c in 0..q {
                data.lambda[c] += data.v[c];
                axpy(data.v[c], &data.y[c][..n], &mut data.z[..n]);
            }
            solve_upper_t(&data.l, n, &mut data.z);
            for i in 0..n {
                data.d[i] -= data.z[i];
            }
        }
        if data.lambda[..q].iter().any(|&l| !(l >= 0.0)) {
            DBG[0].fetch_add(1, std::sync::atomic::Ordering::Relaxed);
            return false;
        }
        // Primal feasibility of every row (the active ones hold as equalities up to rounding).
        let m = self.rows.len();
        let mask = active.iter().fold(0u64, |mask, &i| mask | (1 << i));
        for i in 0..m {
            let row = self.rows.row(i);
            let distance = row.residual(&data.d) * row.inv_norm;
            // Inactive rows must hold; active rows must hold as equalities (complementarity:
            // the Schur solve is only as accurate as S_c is well conditioned).
            let ok = if mask & (1 << i) != 0 {
                distance.abs() <= FEAS_TOL
            } else {
                distance <= FEAS_TOL
            };
            if !ok {
                let worst = if mask & (1 << i) != 0 { 1 } else { 2 };
                DBG[worst].fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                if worst == 1 {
                    let mut w = DBGMAX.lock().unwrap();
                    if distance.abs() > *w {
                        *w = distance.abs();
                    }
                }
                return false;
            }
        }
        data.x[..n].copy_from_slice(&data.d[..n]);
        data.active[..q].copy_from_slice(active);
        data.is_active = mask;
        true
    }

    /// Factors the remembered active set and makes the start dual feasible. Needs the
    /// factorisation reset to the empty active set and `data.x = −H⁻¹ g`.
    pub(super) fn start_from_memory(&mut self, n: usize) {
        let data = &mut self.data;
        for &i in &self.memory.active[..self.memory.len] {
            let row = self.rows.row(i as usize);
            let d_norm2 = data.factor.project(row, &mut data.d);
            let q = data.factor.q();
            let d2: f64 = data.d[q..n].iter().map(|v| v * v).sum();
            if d2 > DEP_TOL * DEP_TOL * d_norm2 {
                data.factor.add(&mut data.d);
                data.active[q] = i;
                data.is_active |= 1 << i;
            }
        }
        loop {
            let q = data.factor.q();
            if q == 0 {
                // x is still the unconstrained minimum.
                return;
            }
            // With x = J̃ v: v₁ = R⁻ᵀ b_S, v₂ = −J₂ᵀ g, λ = −R⁻¹ (v₁ + J₁ᵀ g).
            data.factor.project_dense(&data.g, &mut data.d);
            for j in 0..q {
                data.z[j] = self.rows.row(data.active[j] as usize).b;
            }
            data.factor.solve_rt(&data.z, &mut data.v);
            for j in 0..q {
                data.z[j] = data.v[j] + data.d[j];
            }
            data.factor.solve_r(&data.z, &mut data.r);
            let mut worst = None;
            let mut worst_lambda = 0.0;
            for j in 0..q {
                let lambda = -data.r[j];
                data.lambda[j] = lambda;
                if lambda < worst_lambda {
                    worst_lambda = lambda;
                    worst = Some(j);
                }
            }
            match worst {
                Some(k) => remove_active(data, k),
                None => {
                    for c in q..n {
                        data.v[c] = -data.d[c];
                    }
                    data.factor.combine(&data.v, &mut data.x);
                    return;
                }
            }
        }
    }
}

/// debug
pub static DBG: [std::sync::atomic::AtomicUsize; 3] = [
    std::sync::atomic::AtomicUsize::new(0),
    std::sync::atomic::AtomicUsize::new(0),
    std::sync::atomic::AtomicUsize::new(0),
];
/// debug
pub static DBGMAX: std::sync::Mutex<f64> = std::sync::Mutex::new(0.0);
