//! Warm start from the active set S of the previous solve (see the module doc).
//!
//! Two paths, both exact in the sense that a wrong S costs time, never the answer:
//!
//! * [`try_remembered_optimum`](ActiveSetSolver::try_remembered_optimum): the cheap check. It
//!   solves the equality-constrained problem on S by the null-space method, contact by contact
//!   (the rows are block diagonal), and accepts the point only if it satisfies the KKT
//!   conditions of the full QP: every multiplier ≥ 0 and every row within tolerance. The QP is
//!   strictly convex, so that point is its unique optimum; no Hessian of size n and no
//!   Goldfarb–Idnani factorisation is needed. (A range-space version through the Schur
//!   complement `A_S H⁻¹ A_Sᵀ` was tried first: it inherits cond(H) ≈ 1/ε_rel and left the active
//!   rows violated by up to 10⁻² N, so a third of the correct guesses were rejected.)
//! * [`start_from_memory`](ActiveSetSolver::start_from_memory): otherwise, factor S into
//!   `J̃`, `R`, drop rows with negative multipliers until the equality-constrained minimum is
//!   dual feasible, and let the dual iteration continue from there.

use nalgebra::{Matrix3, Vector3, Vector6};

use super::cholesky::{cholesky, solve_lower, solve_upper_t};
#[cfg(doc)]
use super::null_space::ContactBasis;
use super::{ActiveSetSolver, DEP_TOL, equality_minimum, remove_active};
use crate::problem::{CONSTRAINTS_PER_CONTACT, MAX_CONTACTS, WrenchProblem};

/// G x − w_d at the CoM `com` from the resultant (F, T) of x about the origin:
/// (F − w_d,f, T − com × F − w_d,τ).
fn divergence(
    (f, t): (Vector3<f64>, Vector3<f64>),
    com: &Vector3<f64>,
    w_d: &Vector6<f64>,
) -> Vector6<f64> {
    let t_c = t - com.cross(&f);
    Vector6::new(
        f.x - w_d[0],
        f.y - w_d[1],
        f.z - w_d[2],
        t_c.x - w_d[3],
        t_c.y - w_d[4],
        t_c.z - w_d[5],
    )
}

/// The key of one contact's ordered active rows `rows` (indices into the stance's rows, at
/// most 6, each < 64): 7 bits per row (a marker bit and the index) after a leading 1, so
/// different lists give different keys, and never 0.
pub(super) fn basis_key(rows: &[u8]) -> u64 {
    rows.iter()
        .fold(1u64, |key, &i| (key << 7) | 0x40 | u64::from(i & 0x3f))
}

/// What [`certify`](ActiveSetSolver::certify) needs of the last optimum found on the
/// remembered active set S: the point and the layout of its null-space coordinates (the
/// bases, `P` and the reduced factor themselves stay in the solver's data until the next
/// solve).
#[derive(Debug, Clone, Copy)]
pub(super) struct Newton {
    /// The optimum x_S (stacked contact wrenches).
    x: [f64; super::rows::N_MAX],
    /// Active rows per contact.
    count: [usize; MAX_CONTACTS],
    /// First null-space coordinate of each contact.
    offset: [usize; MAX_CONTACTS],
    /// Number of null-space coordinates.
    nr: usize,
    /// Number of variables.
    n: usize,
    /// The step as a map of the divergence, x = x_S + K d with K = −Z (ε I + P_Sᵀ Q P_S)⁻¹
    /// P_Sᵀ Q (row i of K is `k_x[i]`): built once per solve, so a certificate costs a 24 × 6
    /// product instead of two triangular solves.
    k_x: [[f64; 6]; super::rows::N_MAX],
    /// The resultant about the world origin of x_S, (F, T): d = (F − w_d,f, T − x × F − w_d,τ)
    /// at any CoM x.
    resultant: (Vector3<f64>, Vector3<f64>),
    /// The contact positions and frames these were built for.
    frames: [(Vector3<f64>, Matrix3<f64>); MAX_CONTACTS],
    /// Whether `k_x` and `m_o` are built (on the first certificate after the solve).
    mapped: bool,
    /// The weights Q of that solve.
    q_diag: [f64; 6],
}

/// The resultant about the world origin of stacked contact wrenches `x` (contact frames) at
/// `frames`: (Σ R_k f_k, Σ p_k × R_k f_k + R_k τ_k).
fn resultant(frames: &[(Vector3<f64>, Matrix3<f64>)], x: &[f64]) -> (Vector3<f64>, Vector3<f64>) {
    let mut f = Vector3::zeros();
    let mut t = Vector3::zeros();
    for (k, (p, r)) in frames.iter().enumerate() {
        let fk = r * Vector3::new(x[6 * k], x[6 * k + 1], x[6 * k + 2]);
        f += fk;
        t += p.cross(&fk) + r * Vector3::new(x[6 * k + 3], x[6 * k + 4], x[6 * k + 5]);
    }
    (f, t)
}

impl ActiveSetSolver {
    /// A constraint-satisfying distribution for `problem` (same contacts and limits as the
    /// last solve, any CoM and w_d), found without a solve: one Newton step from the last
    /// optimum x_S on its active set S with the factorisation of that solve,
    ///
    /// ```text
    /// d = G x_S − w_d,   u = −(ε I + P_Sᵀ Q P_S)⁻¹ P_Sᵀ Q d,   x = x_S + Z u,
    /// ```
    ///
    /// where G is the new problem's grasp matrix and P_S = G_S Z that of the last solve. x holds
    /// the rows of S as equalities (Z spans their null space); every row of the stance is then
    /// checked to the solver's primal tolerance and w_div = G x − w_d is computed with the new
    /// G. When S is still the optimal set and the CoM has not moved, x is the new optimum;
    /// otherwise it is only feasible, so ‖w_div‖_Q bounds the optimal divergence from above —
    /// a certificate: whether it is small enough is the caller's test. `None` when there is no
    /// last optimum, the rows differ, x leaves a row or the objective is not finite (input
    /// that is not finite ends here: a NaN fails every row test). Changes nothing the next
    /// solve uses.
    ///
    /// The step is linear in d: x = x_S + K d with K = −Z (ε I + P_Sᵀ Q P_S)⁻¹ P_Sᵀ Q. When the
    /// contact frames and Q are those of the last solve (the planner's case: one solver per
    /// stance), K is built on the first certificate after the solve and d comes from the
    /// resultant of x_S about the origin (d = (F − w_d,f, T − x × F − w_d,τ)), so a certificate
    /// costs a 24 × 6 product, the resultant of x and the row check; otherwise the step is
    /// formed from the factor directly.
    pub fn certify(&mut self, problem: &WrenchProblem<'_>) -> Option<crate::WrenchSolution> {
        let newton = self.newton.as_ref()?;
        let n = newton.n;
        if !self.warm_start
            || !self.memory.valid
            || problem.contacts.len() * 6 != n
            || !self.rows.matches(problem.contacts)
        {
            return None;
        }
        let k_count = n / 6;
        let same_frames = problem.q_diag == newton.q_diag
            && problem
                .contacts
                .iter()
                .zip(&newton.frames)
                .all(|(c, (p, r))| c.position == *p && c.rotation == *r);
        if same_frames {
            if !newton.mapped {
                self.map_newton_step();
            }
            return self.certify_precomputed(problem);
        }
        let data = &self.data;
        let q_diag = Vector6::from_column_slice(&problem.q_diag);
        let mut grasp = [nalgebra::Matrix6::zeros(); MAX_CONTACTS];
        let mut x = [Vector6::zeros(); MAX_CONTACTS];
        let mut d = -problem.w_d;
        for k in 0..k_count {
            grasp[k] = crate::problem::grasp_block(&problem.contacts[k], &problem.com);
            x[k] = Vector6::from_column_slice(&newton.x[6 * k..6 * k + 6]);
            d += grasp[k] * x[k];
        }
        let qd = q_diag.component_mul(&d);
        let mut u = [0.0; super::rows::N_MAX];
        for (a, ua) in u.iter_mut().enumerate().take(newton.nr) {
            *ua = -data.p_cols[a].dot(&qd);
        }
        solve_lower(&data.reduced, newton.nr, &mut u);
        solve_upper_t(&data.reduced, newton.nr, &mut u);
        let mut w_div = -problem.w_d;
        let mut stacked = [0.0; super::rows::N_MAX];
        for k in 0..k_count {
            for (j, c) in (newton.count[k]..6).enumerate() {
                x[k] += data.basis[k].q_mat.column(c) * u[newton.offset[k] + j];
            }
            w_div += grasp[k] * x[k];
            stacked[6 * k..6 * k + 6].copy_from_slice(x[k].as_slice());
        }
        let scale = problem
            .w_d
            .iter()
            .map(|v| v.abs())
            .fold(self.rows.max_abs_b(), f64::max);
        let tol = super::FEAS_TOL * (scale / super::FEAS_SCALE).max(1.0);
        let holds = (0..self.rows.len()).all(|i| {
            let row = self.rows.row(i);
            row.residual(&stacked) * row.inv_norm <= tol
        });
        let objective = 0.5 * w_div.dot(&q_diag.component_mul(&w_div));
        if !holds || !objective.is_finite() {
            return None;
        }
        Some(crate::WrenchSolution {
            status: crate::SolveStatus::Solved,
            wrenches: x,
            count: k_count,
            w_div,
            objective,
        })
    }

    /// Builds the step's map K of the last optimum from the factorisation the solve left in
    /// `data` (column i is the step for the divergence d = e_i).
    fn map_newton_step(&mut self) {
        let data = &self.data;
        let Some(newton) = self.newton.as_mut() else {
            return;
        };
        let (n, nr) = (newton.n, newton.nr);
        let k_count = n / 6;
        let q_diag = newton.q_diag;
        let mut k_x = [[0.0; 6]; super::rows::N_MAX];
        for i in 0..6 {
            let mut u = [0.0; super::rows::N_MAX];
            for (a, ua) in u.iter_mut().enumerate().take(nr) {
                *ua = -data.p_cols[a][i] * q_diag[i];
            }
            solve_lower(&data.reduced, nr, &mut u);
            solve_upper_t(&data.reduced, nr, &mut u);
            for k in 0..k_count {
                for (j, c) in (newton.count[k]..6).enumerate() {
                    let col = data.basis[k].q_mat.column(c);
                    for r in 0..6 {
                        k_x[6 * k + r][i] += col[r] * u[newton.offset[k] + j];
                    }
                }
            }
        }
        newton.k_x = k_x;
        newton.mapped = true;
    }

    /// [`certify`](ActiveSetSolver::certify) with the step precomputed for the same contact
    /// frames: d from the resultant of x_S, x = x_S + K d, w_div from the resultant of x.
    fn certify_precomputed(&self, problem: &WrenchProblem<'_>) -> Option<crate::WrenchSolution> {
        let newton = self.newton.as_ref()?;
        let n = newton.n;
        let k_count = n / 6;
        let com = problem.com;
        let w_d = &problem.w_d;
        let d = divergence(newton.resultant, &com, w_d);
        let mut stacked = [0.0; super::rows::N_MAX];
        for (i, (xi, ki)) in stacked.iter_mut().zip(&newton.k_x).enumerate().take(n) {
            *xi = newton.x[i] + ki.iter().zip(d.iter()).map(|(a, b)| a * b).sum::<f64>();
        }
        // w_div = G x − w_d from x itself (K's internal-force directions are ill-conditioned,
        // so the divergence is not taken from K d).
        let w_div = divergence(
            resultant(&newton.frames[..k_count], &stacked[..n]),
            &com,
            w_d,
        );
        let scale = w_d
            .iter()
            .map(|v| v.abs())
            .fold(self.rows.max_abs_b(), f64::max);
        let tol = super::FEAS_TOL * (scale / super::FEAS_SCALE).max(1.0);
        let holds = (0..self.rows.len()).all(|i| {
            let row = self.rows.row(i);
            row.residual(&stacked) * row.inv_norm <= tol
        });
        let q_diag = Vector6::from_column_slice(&problem.q_diag);
        let objective = 0.5 * w_div.dot(&q_diag.component_mul(&w_div));
        if !holds || !objective.is_finite() {
            return None;
        }
        let mut wrenches = [Vector6::zeros(); MAX_CONTACTS];
        for (k, w) in wrenches.iter_mut().enumerate().take(k_count) {
            *w = Vector6::from_column_slice(&stacked[6 * k..6 * k + 6]);
        }
        Some(crate::WrenchSolution {
            status: crate::SolveStatus::Solved,
            wrenches,
            count: k_count,
            w_div,
            objective,
        })
    }

    /// Checks whether the remembered active set S is optimal for the current problem; if so,
    /// installs its point and multipliers and returns `true`. Needs only the grasp blocks and
    /// the rows (no Hessian): with the per-contact bases of [`ContactBasis`], `x = x_p + Z u`
    /// satisfies `A_S x = b_S` exactly, `u` minimises the reduced objective with Hessian
    /// `Zᵀ H Z = ε I + Pᵀ Q P`, `P = G Z` (6 × (n − q), so assembling it costs O((n − q)²)), and
    /// the multipliers follow from the stationarity residual `ρ = ε x + Gᵀ Q w_div` contact by
    /// contact.
    pub(super) fn try_remembered_optimum(
        &mut self,
        problem: &WrenchProblem<'_>,
        n: usize,
        eps: f64,
    ) -> bool {
        if eps.is_nan() || eps <= 0.0 || problem.q_diag.iter().any(|&q| q.is_nan() || q <= 0.0) {
            return false;
        }
        let k_count = n / 6;
        let data = &mut self.data;
        let q_total = self.memory.len;
        let active = &self.memory.active[..q_total];
        // Group S by contact, remembering each row's position in S.
        let mut count = [0usize; MAX_CONTACTS];
        let mut position = [[0usize; 6]; MAX_CONTACTS];
        for (pos, &i) in active.iter().enumerate() {
            let k = i as usize / CONSTRAINTS_PER_CONTACT;
            if k >= k_count || count[k] == 6 {
                return false;
            }
            position[k][count[k]] = pos;
            count[k] += 1;
        }
        let q_diag = Vector6::from_column_slice(&problem.q_diag);
        // Per contact: QR of the active rows, x_p, and the columns of P = G Z.
        let mut x_p = [Vector6::zeros(); MAX_CONTACTS];
        let mut offset = [0usize; MAX_CONTACTS];
        let mut nr = 0;
        let mut e = -problem.w_d;
        for k in 0..k_count {
            let mut rows_k = [0u8; 6];
            for (r, &pos) in rows_k.iter_mut().zip(&position[k][..count[k]]) {
                *r = active[pos];
            }
            let key = basis_key(&rows_k[..count[k]]);
            if data.basis_key[k] != key {
                let mut a = [Vector6::zeros(); 6];
                let mut b = [0.0; 6];
                for s in 0..count[k] {
                    let row = self.rows.row(active[position[k][s]] as usize);
                    for (i, v) in row.entries() {
                        a[s][i - 6 * k] += v;
                    }
                    b[s] = row.b;
                }
                data.basis_key[k] = 0;
                if !data.basis[k].factor(&a[..count[k]]) {
                    return false;
                }
                data.x_p[k] = data.basis[k].particular(&b[..count[k]]);
                data.basis_key[k] = key;
            }
            let basis = &data.basis[k];
            x_p[k] = data.x_p[k];
            e += data.grasp[k] * x_p[k];
            offset[k] = nr;
            for c in count[k]..6 {
                data.p_cols[nr] = data.grasp[k] * basis.q_mat.column(c);
                nr += 1;
            }
        }
        // Reduced problem (ε I + Pᵀ Q P) u = −Pᵀ Q e, e = G x_p − w_d (Zᵀ x_p = 0 as x_p is
        // least-norm).
        for a in 0..nr {
            let qp = q_diag.component_mul(&data.p_cols[a]);
            for b in 0..=a {
                data.reduced[a][b] = qp.dot(&data.p_cols[b]);
            }
            data.reduced[a][a] += eps;
            data.v[a] = -qp.dot(&e);
        }
        if !cholesky(&mut data.reduced, nr) {
            return false;
        }
        solve_lower(&data.reduced, nr, &mut data.v);
        solve_upper_t(&data.reduced, nr, &mut data.v);
        // x = x_p + Z u, then w_div and the multipliers.
        let mut w_div = -problem.w_d;
        let mut x = [Vector6::zeros(); MAX_CONTACTS];
        for k in 0..k_count {
            let mut xk = x_p[k];
            for (j, c) in (count[k]..6).enumerate() {
                xk += data.basis[k].q_mat.column(c) * data.v[offset[k] + j];
            }
            w_div += data.grasp[k] * xk;
            x[k] = xk;
        }
        let qw = q_diag.component_mul(&w_div);
        let mut lambda_k = [0.0; 6];
        for k in 0..k_count {
            let rho = x[k] * eps + data.grasp[k].transpose() * qw;
            data.basis[k].multipliers(&rho, &mut lambda_k);
            for s in 0..count[k] {
                if lambda_k[s].is_nan() || lambda_k[s] < 0.0 {
                    return false;
                }
                data.lambda[position[k][s]] = lambda_k[s];
            }
            data.d[6 * k..6 * k + 6].copy_from_slice(x[k].as_slice());
        }
        // Primal feasibility: inactive rows hold, active rows hold as equalities.
        let mask = active.iter().fold(0u64, |mask, &i| mask | (1 << i));
        for i in 0..self.rows.len() {
            let row = self.rows.row(i);
            let distance = row.residual(&data.d) * row.inv_norm;
            let ok = if mask & (1 << i) != 0 {
                distance.abs() <= data.feas_tol
            } else {
                distance <= data.feas_tol
            };
            if !ok {
                return false;
            }
        }
        data.x[..n].copy_from_slice(&data.d[..n]);
        data.active[..q_total].copy_from_slice(active);
        data.is_active = mask;
        // The factorisation of S now in `data` (bases, P, the reduced factor) and this optimum
        // are what [`certify`](ActiveSetSolver::certify) steps from.
        let mut frames = [(Vector3::zeros(), Matrix3::identity()); MAX_CONTACTS];
        for (f, c) in frames.iter_mut().zip(problem.contacts) {
            *f = (c.position, c.rotation);
        }
        self.newton = Some(Newton {
            x: data.d,
            count,
            offset,
            nr,
            n,
            k_x: [[0.0; 6]; super::rows::N_MAX],
            resultant: resultant(&frames[..k_count], &data.d[..n]),
            frames,
            mapped: false,
            q_diag: problem.q_diag,
        });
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
        // Drop the most negative multiplier until the equality-constrained minimum is dual
        // feasible (each drop is a valid relaxation; with q = 0 it is the unconstrained minimum).
        while let Some(k) = equality_minimum(data, &self.rows, n) {
            remove_active(data, k);
        }
    }
}
