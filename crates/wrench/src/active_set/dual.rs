//! The Goldfarb–Idnani iteration (steps 1–3 of the module doc), from any dual-feasible start.

use super::{ActiveSetSolver, DEP_TOL, FEAS_TOL, remove_active};
use crate::problem::SolveStatus;

impl ActiveSetSolver {
    /// Runs the dual active-set iteration from the current pair (x, active set, λ), which must
    /// be dual feasible: x minimises the objective with the active rows as equalities and λ ≥ 0.
    pub(super) fn iterate(&mut self, n: usize) -> SolveStatus {
        let data = &mut self.data;
        let m = self.rows.len();
        let mut steps = 0;
        loop {
            // Step 1: the most violated row, by distance.
            let mut p = usize::MAX;
            let mut worst = FEAS_TOL;
            for i in 0..m {
                if data.is_active & (1 << i) != 0 {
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
                // Partial step t₁: the first active multiplier to reach zero.
                let mut t1 = f64::INFINITY;
                let mut k_drop = usize::MAX;
                let r_max = data.r[..q].iter().fold(0.0f64, |a, v| a.max(v.abs()));
                for j in 0..q {
                    let rj = data.r[j];
                    if rj > 1e-14 * r_max {
                        let t = data.lambda[j] / rj;
                        if t < t1 {
                            t1 = t;
                            k_drop = j;
                        }
                    }
                }
                // Full step t₂: row p becomes active.
                let independent = d2 > DEP_TOL * DEP_TOL * d_norm2;
                let t2 = if independent {
                    (row_p.residual(&data.x) / d2).max(0.0)
                } else {
                    f64::INFINITY
                };
                if !t1.is_finite() && !t2.is_finite() {
                    // p depends on the active rows and no multiplier can give way: the rows
                    // cannot all hold (or the numbers are not finite).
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
