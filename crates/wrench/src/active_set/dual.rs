//! The Goldfarb–Idnani iteration (steps 1–3 of the module doc), from any dual-feasible start.

use super::{ActiveSetSolver, DEP_TOL, Data, equality_minimum, remove_active};
use crate::problem::SolveStatus;

impl ActiveSetSolver {
    /// Runs the dual active-set iteration from the current pair (x, active set, λ), which must
    /// be dual feasible: x minimises the objective with the active rows as equalities and λ ≥ 0.
    ///
    /// Two safeguards beyond the textbook method keep rounding from steering it:
    /// * a violated row that depends linearly on the active rows (`d₂ = 0`) and holds wherever
    ///   they hold (`a_p = Σ r_j a_j` with `Σ r_j b_j ≤ b_p`) is violated only by rounding drift
    ///   of the active rows (typically the opposite row of a zero-width CoP box or f_z range).
    ///   Rather than take a dual step of size drift / 0, x and λ are recomputed from the
    ///   factorisation and the row is set aside until the active set changes;
    /// * on termination x is recomputed once from the factorisation (removing drift, so the
    ///   active rows hold to rounding) and checked again.
    pub(super) fn iterate(&mut self, n: usize) -> SolveStatus {
        let data = &mut self.data;
        let m = self.rows.len();
        let mut steps = 0;
        // x recomputed from the factorisation since the active set last changed.
        let mut refreshed = false;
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
                if !refreshed && data.factor.q() > 0 {
                    refresh(data, &self.rows, n);
                    refreshed = true;
                    continue 'outer;
                }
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
                    let on_face: f64 = (0..q)
                        .map(|j| data.r[j] * self.rows.row(data.active[j] as usize).b)
                        .sum::<f64>()
                        - row_p.b;
                    if on_face * row_p.inv_norm <= data.feas_tol {
                        // Implied by the active rows: the violation is drift (and any dual
                        // steps taken for p so far are undone by the recomputation).
                        refresh(data, &self.rows, n);
                        refreshed = true;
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
                if TRACE.load(std::sync::atomic::Ordering::Relaxed) {
                    eprintln!("step {steps} p {p} res {:e} q {q} t1 {t1:e} k {} t2 {t2:e} indep {independent} d2 {d2:e} lam_p {lambda_p:e} active {:?} lam {:?}", row_p.residual(&data.x), if k_drop < q { data.active[k_drop] as i64 } else { -1 }, &data.active[..q], &data.lambda[..q]);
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
                refreshed = false;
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

/// Recomputes x and λ of the current active set from the factorisation ([`equality_minimum`]),
/// clamping rounding-level negative multipliers to zero.
fn refresh(data: &mut Data, rows: &super::ConstraintRows, n: usize) {
    equality_minimum(data, rows, n);
    let q = data.factor.q();
    for l in &mut data.lambda[..q] {
        *l = l.max(0.0);
    }
}

/// debug
pub static TRACE: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);
