//! The Goldfarb–Idnani iteration (steps 1–3 of the module doc), from any dual-feasible start.

use super::{ActiveSetSolver, DEP_TOL, remove_active};
use crate::problem::SolveStatus;

/// Relative size below which an entry of r = R⁻¹ d₁ of a dependent row counts as rounding.
const R_NOISE: f64 = 1e-9;

impl ActiveSetSolver {
    /// Runs the dual active-set iteration from the current pair (x, active set, λ), which must
    /// be dual feasible: x minimises the objective with the active rows as equalities and λ ≥ 0.
    ///
    /// One safeguard beyond the textbook method keeps rounding from steering it: a violated row
    /// that depends linearly on the active rows (`d₂ = 0`) is often violated only by rounding
    /// drift of the active rows (typically the opposite row of a zero-width CoP box, f_z range or
    /// τ_z range). If it holds wherever the active rows hold (`a_p = Σ r_j a_j` with
    /// `Σ r_j b_j ≤ b_p`) it is set aside until the active set changes, instead of taking a dual
    /// step of size drift / 0. (Recomputing x from the factorisation instead was tried: with
    /// cond H ≈ 10¹² it is less accurate than the iterate itself.)
    pub(super) fn iterate(&mut self, n: usize) -> SolveStatus {
        let data = &mut self.data;
        let m = self.rows.len();
        let mut steps = 0;
        // Rows implied by the current active set (see above), skipped until it changes.
        let mut implied = 0u64;
        'outer: loop {
            // Step 1: the most violated row, by distance.
            let mut p = usize::MAX;
            let mut worst = data.feas_tol;
            let skip = data.is_active | implied;
            for i in 0..m {
                if skip & (1 << i) != 0 {
                    continue;
                }
                let row = self.rows.row(i);
                let v = row.residual(&data.x) * row.inv_norm;
                if v > worst {
                    worst = v;
                    p = i;
                }
            }
            if p == usize::MAX {
                self.stats.iterations = steps;
                return SolveStatus::Solved;
            }
            let row_p = *self.rows.row(p);
            let mut lambda_p = 0.0;
            loop {
                steps += 1;
                if steps > self.max_iterations {
                    self.stats.iterations = steps - 1;
                    return SolveStatus::Failed;
                }
                // Step 2: d = J̃ᵀ a_p, z = −J₂ d₂, r = R⁻¹ d₁.
                let d_norm2 = data.factor.project(&row_p, &mut data.d);
                let d2 = data.factor.step_direction(&data.d, &mut data.z);
                data.factor.solve_r(&data.d, &mut data.r);
                let q = data.factor.q();
                let independent = d2 > DEP_TOL * DEP_TOL * d_norm2;
                if !independent {
                    // a_p = Σ r_j a_j: on the face of the active rows a_pᵀx − b_p = Σ r_j b_j − b_p.
                    // r comes from an ill-conditioned R, so entries below R_NOISE · max|r| are
                    // rounding (typically 1e-11 where the exact r is a unit vector).
                    let r_tol = R_NOISE * data.r[..q].iter().fold(0.0f64, |a, v| a.max(v.abs()));
                    let mut on_face = -row_p.b;
                    for j in 0..q {
                        if data.r[j].abs() > r_tol {
                            on_face += data.r[j] * self.rows.row(data.active[j] as usize).b;
                        } else {
                            data.r[j] = 0.0;
                        }
                    }
                    // (Only before any dual step for p: after one, skipping p would drop its
                    // multiplier. In exact arithmetic that cannot happen, as x has not moved.)
                    if lambda_p == 0.0 && on_face * row_p.inv_norm <= data.feas_tol {
                        // Implied by the active rows: skip it until the active set changes.
                        implied |= 1 << p;
                        continue 'outer;
                    }
                }
                // Partial step t₁: the first active multiplier to reach zero.
                let mut t1 = f64::INFINITY;
                let mut k_drop = usize::MAX;
                let r_max = data.r[..q].iter().fold(0.0f64, |a, v| a.max(v.abs()));
                for j in 0..q {
                    let rj = data.r[j];
                    if rj > 1e-14 * r_max {
                        let t = (data.lambda[j] / rj).max(0.0);
                        if t < t1 {
                            t1 = t;
                            k_drop = j;
                        }
                    }
                }
                // Full step t₂: row p becomes active.
                let t2 = if independent {
                    (row_p.residual(&data.x) / d2).max(0.0)
                } else {
                    f64::INFINITY
                };
                if !t1.is_finite() && !t2.is_finite() {
                    // p depends on the active rows, cannot hold where they do, and no
                    // multiplier can give way: the rows are inconsistent (or not finite).
                    self.stats.iterations = steps;
                    return SolveStatus::Failed;
                }
                // Step 3: take the shorter step (only its dual part if p is dependent).
                let t = t1.min(t2);
                if independent {
                    for (xi, zi) in data.x[..n].iter_mut().zip(&data.z[..n]) {
                        *xi += t * zi;
                    }
                }
                for j in 0..q {
                    data.lambda[j] -= t * data.r[j];
                }
                lambda_p += t;
                implied = 0;
                if independent && t2 <= t1 {
                    data.factor.add(&mut data.d);
                    data.active[q] = p as u8;
                    data.lambda[q] = lambda_p;
                    data.is_active |= 1 << p;
                    break;
                }
                data.lambda[k_drop] = 0.0;
                remove_active(data, k_drop);
            }
        }
    }
}
