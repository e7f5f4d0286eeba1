//! # Reference solver: the wrench QP of Sec. V-C handed to clarabel (interior point)
//!
//! With K = `contacts.len()` contacts the unknown is the stacked contact wrench
//! `w = (w_1ᵀ … w_Kᵀ)ᵀ ∈ R^{6K}` (N, N·m, each `w_k` in its contact frame). The paper's QP
//! (Sec. V-C), with a tiny regularisation ε,
//!
//! ```text
//! min_w  ½ (G w − w_d)ᵀ Q (G w − w_d) + ½ ε |w|²   s.t.  A w ≤ b,
//! ```
//!
//! i.e. `P = Gᵀ Q G + ε I`, `q = −Gᵀ Q w_d` plus the constant `½ w_dᵀ Q w_d`, is handed to
//! clarabel in an equivalent *lifted* form that keeps the divergent wrench `e = w_div` as six
//! extra unknowns, x = (w, e) ∈ R^{6K+6}:
//!
//! ```text
//! min_x  ½ xᵀ blockdiag(ε I_{6K}, Q) x
//! s.t.   G w − e = w_d                  (ZeroConeT(6),          N and N·m)
//!        A w + s = b,  s ≥ 0            (NonnegativeConeT(12K), the contact limits)
//! ```
//!
//! where `G = (G_1 … G_K)` comes from [`grasp_block`] (6 × 6K, maps contact-frame wrenches to the
//! wrench at the CoM `x_d`, world axes) and `A = blockdiag(A_1 … A_K)`, `b = (b_1 … b_K)` are the
//! 12 rows per contact of [`contact_constraints`]. Eliminating `e` gives back exactly
//! `P = Gᵀ Q G + ε I`, `q = −Gᵀ Q w_d`.
//!
//! ## Why lifted
//! In the condensed form clarabel's cost is `J − ½ w_dᵀ Q w_d`, offset by ≈ 2.8·10⁷ for TORO's
//! weight (m g = 749 N, Q = 1e2), and its relative duality-gap test then accepts an absolute gap
//! of ≈ 3·10⁻³ in J. Measured on 8000 random 1–4-contact problems at tolerance 1e-10, the
//! condensed form left |w_div| up to 2.6e-5 where w_d is reachable, deviated by up to 1.9e-3
//! from the lifted optimum elsewhere, and stopped with `InsufficientProgress` in 8 cases. The
//! lifted cost is J itself (no offset); it costs 6 more unknowns and 6 equality rows, but P
//! becomes diagonal and the KKT system stays sparse.
//!
//! ## Regularisation ε
//! `Gᵀ Q G` has rank ≤ 6 while `w` has 6K entries, so for K ≥ 2 the optimal `w` is not unique.
//! `ε I` (default [`ClarabelSolver::DEFAULT_REGULARISATION`] = 1e-12, same units as Q) makes P
//! positive definite in w on paper; it is far too small to make clarabel return the least-norm
//! wrenches to any useful accuracy, so compare w_div or the objective, never `w`, between
//! solvers. Its effect on w_div is linear in ε: on 12 000 random 1–4-contact problems the worst
//! |w_div| where w_d is reachable was 4.2e-6 at ε = 1e-8, 4.2e-7 at 1e-9, 4.2e-8 at 1e-10 and
//! 2.3e-10 at 1e-12 (≈ 1e-10 at ε = 0: the solver's own floor). ε = 1e-11 … 1e-9 also made the
//! first attempt stall (MaxIterations, InsufficientProgress) in 3–11 of those 12 000 problems,
//! against 1 for ε ≤ 1e-12 or ε = 0; presumably because the ε-part of the cost (~1e-4) must then
//! be resolved to the 1e-10 gap tolerance along directions conditioned ~1e13. The test
//! `clarabel_regularisation_barely_moves_w_div.rs` compares ε = 1e-12 with ε = 0.
//!
//! ## Outputs
//! `w_div = G w − w_d` and `objective = ½ w_divᵀ Q w_div` are recomputed here from the returned
//! `w` (not taken from clarabel's `e` or cost), so they are consistent with the wrenches to the
//! last digits. ε's contribution is not part of `objective`.
//!
//! ## Tolerances, retry and status
//! Being the oracle for faster solvers, clarabel runs with `tol_gap_abs = tol_gap_rel =
//! tol_feas = 1e-10` (defaults 1e-8). If it stalls short of those it reports `AlmostSolved`
//! against the *reduced* tolerances, which are tightened here from 5e-5 to 1e-8 (clarabel's
//! default full tolerances), so `AlmostSolved` still means "converged to 1e-8" and maps to
//! [`SolveStatus::Solved`]. A numerical stall (iteration limit, insufficient progress, numerical
//! error, set-up error or panic) is retried once with `max_step_fraction` 0.95 instead of 0.99;
//! a certified infeasibility is not. Whatever the last attempt ends with other than
//! `Solved`/`AlmostSolved` maps to [`SolveStatus::Failed`], as does a non-finite iterate.
//! Measured on 100 000 random 1–4-contact problems (tilted and flat frames, TORO's limits): no
//! failure, 3 `AlmostSolved`, about 1 in 10⁴ retried, constraint violation ≤ 2e-8, |w_div| ≤
//! 2e-10 where w_d is reachable, and w_div within 1e-9 (relative) of an independent lifted
//! solve with ε = 0; 6–31 iterations (mean ≈ 11) without a retry.

use std::panic::{self, AssertUnwindSafe};

use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettings, DefaultSolver, IPSolver, SolverStatus, SupportedConeT};
use nalgebra::{Matrix6, Vector6};

use crate::problem::{
    CONSTRAINTS_PER_CONTACT, MAX_CONTACTS, SolveStatus, WrenchProblem, WrenchSolution,
    WrenchSolver, contact_constraints, grasp_block,
};

/// Entries of a wrench (f_x f_y f_z τ_x τ_y τ_z), also the number of lifted unknowns `e`.
const WRENCH_DIM: usize = 6;

/// Most contact-wrench unknowns of one QP: 6 per contact.
const MAX_WRENCH_VARIABLES: usize = WRENCH_DIM * MAX_CONTACTS;

/// Most unknowns of the lifted QP: the wrenches and `e`.
const MAX_VARIABLES: usize = MAX_WRENCH_VARIABLES + WRENCH_DIM;

/// Most constraint rows of the lifted QP: 6 equalities and 12 inequalities per contact.
const MAX_ROWS: usize = WRENCH_DIM + CONSTRAINTS_PER_CONTACT * MAX_CONTACTS;

/// The clarabel-backed reference solver of the wrench QP (Sec. V-C).
///
/// It keeps its settings and the buffers of the sparse P, A, q and b between calls (refilled in
/// place, so its own assembly allocates nothing once warm), but builds a new clarabel solver per
/// call: clarabel has no warm start, and in-place updates would save only about 20 %.
#[derive(Debug, Clone)]
pub struct ClarabelSolver {
    /// Clarabel settings of the first attempt, cloned into each solve.
    settings: DefaultSettings<f64>,
    /// Settings of the retry after a numerical stall: shorter steps (0.95 of the way to the cone
    /// boundary instead of 0.99).
    retry_settings: DefaultSettings<f64>,
    /// Regularisation ε of the wrench unknowns.
    epsilon: f64,
    /// P = blockdiag(ε I_{6K}, Q), diagonal, in CSC.
    p: CscMatrix<f64>,
    /// Linear cost, zero in the lifted form.
    q: Vec<f64>,
    /// Constraint matrix [[G, −I], [A, 0]] ((6 + 12K) × (6K + 6), structural zeros dropped).
    a: CscMatrix<f64>,
    /// Constraint right-hand side (w_d, b).
    b: Vec<f64>,
    /// Grasp blocks G_k of the last problem.
    g: [Matrix6<f64>; MAX_CONTACTS],
    /// Interior-point iterations of the last solve (0 if clarabel did not run).
    last_iterations: u32,
    /// Clarabel's own status of the last solve (`Unsolved` if clarabel did not run or panicked).
    last_status: SolverStatus,
}

impl ClarabelSolver {
    /// Default regularisation ε of the wrench unknowns (same units as Q).
    pub const DEFAULT_REGULARISATION: f64 = 1e-12;

    /// A solver with the default regularisation [`Self::DEFAULT_REGULARISATION`].
    pub fn new() -> Self {
        Self::with_regularisation(Self::DEFAULT_REGULARISATION)
    }

    /// A solver with regularisation `epsilon` ≥ 0 (same units as Q; 0 is allowed, clarabel
    /// handles a positive semidefinite P).
    pub fn with_regularisation(epsilon: f64) -> Self {
        let settings = DefaultSettings {
            verbose: false,
            tol_gap_abs: 1e-10,
            tol_gap_rel: 1e-10,
            tol_feas: 1e-10,
            reduced_tol_gap_abs: 1e-8,
            reduced_tol_gap_rel: 1e-8,
            reduced_tol_feas: 1e-8,
            ..DefaultSettings::default()
        };
        let retry_settings = DefaultSettings {
            max_step_fraction: 0.95,
            ..settings.clone()
        };
        let empty = || CscMatrix::new(0, 0, vec![0], Vec::new(), Vec::new());
        Self {
            settings,
            retry_settings,
            epsilon,
            p: empty(),
            q: Vec::with_capacity(MAX_VARIABLES),
            a: empty(),
            b: Vec::with_capacity(MAX_ROWS),
            g: [Matrix6::zeros(); MAX_CONTACTS],
            last_iterations: 0,
            last_status: SolverStatus::Unsolved,
        }
    }

    /// The regularisation ε in use.
    pub fn regularisation(&self) -> f64 {
        self.epsilon
    }

    /// Interior-point iterations of the last solve, summed over both attempts when the retry ran
    /// (0 if clarabel did not run).
    pub fn last_iterations(&self) -> u32 {
        self.last_iterations
    }

    /// Clarabel's own status of the last solve (of the retry when it ran), finer than
    /// [`SolveStatus`] (e.g. `AlmostSolved` or `MaxIterations`); `Unsolved` if clarabel did not
    /// run or panicked.
    pub fn last_clarabel_status(&self) -> SolverStatus {
        self.last_status
    }

    /// Fills G_k, P, q, A and b of the lifted QP for `problem` (K = `count` contacts).
    fn assemble(&mut self, problem: &WrenchProblem<'_>, count: usize) {
        let n_w = WRENCH_DIM * count;
        let n = n_w + WRENCH_DIM;
        let m = WRENCH_DIM + CONSTRAINTS_PER_CONTACT * count;

        for (g, contact) in self.g.iter_mut().zip(problem.contacts) {
            *g = grasp_block(contact, &problem.com);
        }

        // P = blockdiag(ε I, Q): one entry per column, kept even when ε = 0.
        let p = &mut self.p;
        p.m = n;
        p.n = n;
        p.colptr.clear();
        p.rowval.clear();
        p.nzval.clear();
        for col in 0..n {
            p.colptr.push(col);
            p.rowval.push(col);
            p.nzval.push(if col < n_w {
                self.epsilon
            } else {
                problem.q_diag[col - n_w]
            });
        }
        p.colptr.push(n);

        self.q.clear();
        self.q.resize(n, 0.0);

        // A: rows 0..6 are G w − e = w_d; rows 6 + 12k + r are A_k w_k ≤ b_k.
        let a = &mut self.a;
        a.m = m;
        a.n = n;
        a.colptr.clear();
        a.rowval.clear();
        a.nzval.clear();
        a.colptr.push(0);
        self.b.clear();
        self.b.extend(problem.w_d.iter());
        for (k, contact) in problem.contacts.iter().enumerate() {
            let (a_k, b_k) = contact_constraints(&contact.limits);
            let g_k = &self.g[k];
            for c in 0..WRENCH_DIM {
                for r in 0..WRENCH_DIM {
                    if g_k[(r, c)] != 0.0 {
                        a.rowval.push(r);
                        a.nzval.push(g_k[(r, c)]);
                    }
                }
                for (r, row) in a_k.iter().enumerate() {
                    if row[c] != 0.0 {
                        a.rowval.push(WRENCH_DIM + CONSTRAINTS_PER_CONTACT * k + r);
                        a.nzval.push(row[c]);
                    }
                }
                a.colptr.push(a.rowval.len());
            }
            self.b.extend_from_slice(&b_k);
        }
        for r in 0..WRENCH_DIM {
            a.rowval.push(r);
            a.nzval.push(-1.0);
            a.colptr.push(a.rowval.len());
        }
    }

    /// Runs clarabel on the assembled data and returns its status, iteration count and the
    /// wrench part of x. `None` if set-up failed or clarabel panicked.
    fn run_clarabel(
        &self,
        count: usize,
        settings: &DefaultSettings<f64>,
    ) -> Option<(SolverStatus, u32, [f64; MAX_WRENCH_VARIABLES])> {
        let cones = [
            SupportedConeT::ZeroConeT(WRENCH_DIM),
            SupportedConeT::NonnegativeConeT(CONSTRAINTS_PER_CONTACT * count),
        ];
        let settings = settings.clone();
        let run = || {
            let mut solver =
                DefaultSolver::new(&self.p, &self.q, &self.a, &self.b, &cones, settings).ok()?;
            solver.solve();
            let n_w = WRENCH_DIM * count;
            let mut w = [0.0; MAX_WRENCH_VARIABLES];
            w[..n_w].copy_from_slice(solver.solution.x.get(..n_w)?);
            Some((solver.solution.status, solver.solution.iterations, w))
        };
        // Clarabel is not expected to panic, but a panic must not reach the planner: the
        // closure only reads `self`, so nothing is left half-updated if it unwinds.
        panic::catch_unwind(AssertUnwindSafe(run)).ok().flatten()
    }
}

impl Default for ClarabelSolver {
    fn default() -> Self {
        Self::new()
    }
}

impl WrenchSolver for ClarabelSolver {
    fn name(&self) -> &'static str {
        "clarabel"
    }

    fn solve(&mut self, problem: &WrenchProblem<'_>) -> WrenchSolution {
        let count = problem.contacts.len();
        debug_assert!(
            (1..=MAX_CONTACTS).contains(&count),
            "a stance has 1..={MAX_CONTACTS} contacts, got {count}"
        );
        self.last_iterations = 0;
        self.last_status = SolverStatus::Unsolved;
        let mut solution = WrenchSolution {
            status: SolveStatus::Failed,
            wrenches: [Vector6::zeros(); MAX_CONTACTS],
            count,
            w_div: -problem.w_d,
            objective: 0.0,
        };
        if !(1..=MAX_CONTACTS).contains(&count) {
            // Release builds: a contract violation is a failed solve, not an out-of-bounds panic.
            solution.count = 0;
            solution.objective = half_weighted_square(&problem.q_diag, &solution.w_div);
            return solution;
        }

        self.assemble(problem, count);
        let mut attempt = self.run_clarabel(count, &self.settings);
        if attempt.is_none_or(|(status, _, _)| needs_retry(status)) {
            let first_iterations = attempt.map_or(0, |(_, iterations, _)| iterations);
            attempt = self
                .run_clarabel(count, &self.retry_settings)
                .map(|(status, iterations, w)| (status, iterations + first_iterations, w));
        }
        let (status, w) = match attempt {
            Some((status, iterations, w)) => {
                self.last_iterations = iterations;
                self.last_status = status;
                (status, w)
            }
            None => (SolverStatus::Unsolved, [0.0; MAX_WRENCH_VARIABLES]),
        };

        // Infeasibility certificates and broken iterates may hold NaN: keep w = 0 then.
        let finite = w.iter().all(|v| v.is_finite());
        if finite {
            let mut w_div = -problem.w_d;
            for k in 0..count {
                let w_k = Vector6::from_column_slice(&w[WRENCH_DIM * k..WRENCH_DIM * (k + 1)]);
                w_div += self.g[k] * w_k;
                solution.wrenches[k] = w_k;
            }
            solution.w_div = w_div;
        }
        solution.objective = half_weighted_square(&problem.q_diag, &solution.w_div);
        solution.status = match status {
            SolverStatus::Solved | SolverStatus::AlmostSolved if finite => SolveStatus::Solved,
            _ => SolveStatus::Failed,
        };
        solution
    }
}

/// Whether a first attempt ended in a numerical stall worth one retry with shorter steps (not
/// for a solution or an infeasibility certificate).
fn needs_retry(status: SolverStatus) -> bool {
    !matches!(
        status,
        SolverStatus::Solved
            | SolverStatus::AlmostSolved
            | SolverStatus::PrimalInfeasible
            | SolverStatus::DualInfeasible
    )
}

/// ½ vᵀ diag(q) v.
fn half_weighted_square(q_diag: &[f64; 6], v: &Vector6<f64>) -> f64 {
    0.5 * q_diag
        .iter()
        .zip(v.iter())
        .map(|(q, v)| q * v * v)
        .sum::<f64>()
}
