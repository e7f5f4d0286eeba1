//! # Dense dual active-set solver of the contact-wrench QP (Sec. V-C)
//!
//! The feasibility test of Sec. V-C solves, for a stance with K ≤ 4 contacts, the QP in the
//! stacked contact wrench `w = (w_1 … w_K)` (n = 6K variables, contact frames, N and N·m)
//!
//! ```text
//! min_w  ½ wᵀ H w + gᵀ w    s.t.  A w ≤ b          (12 K rows, [`contact_constraints`])
//! H = Gᵀ Q G + ε I,          g = −Gᵀ Q w_d,
//! ```
//!
//! which is the paper's `½ (G w − w_d)ᵀ Q (G w − w_d)` up to the constant `½ w_dᵀ Q w_d` and the
//! regularisation `½ ε |w|²`.
//!
//! ## Regularisation ε
//! `Gᵀ Q G` has rank 6, so for K ≥ 2 its null space (internal forces that cancel at the CoM) has
//! dimension 6K − 6 and the optimal `w` is not unique, although the divergent wrench
//! `w_div = G w* − w_d` is (it is the Q-projection of `w_d` onto the reachable wrench set). We
//! take `ε = ε_rel · tr(Gᵀ Q G) / n` with `ε_rel = 10⁻¹²` by default
//! ([`set_regularisation`](ActiveSetSolver::set_regularisation)): with Q from Table I the
//! diagonal of `Gᵀ Q G` is 10²…10³, so ε ≈ 10⁻¹⁰…10⁻⁹ (clarabel's reference uses 10⁻⁹). Among the
//! optimal wrench distributions it selects (to first order) the one of least norm, and it moves
//! `w_div` by `O(ε |w| / σ²)`, σ the smallest singular value of `Q^½ G` on the optimal face, i.e.
//! linearly in ε. Measured on 200,000 random instances against ε_rel = 10⁻¹⁴: |w_div| changes by
//! at most 4·10⁻⁶ N, and by at most 7·10⁻⁹ relative where |w_div| > 1 (ε_rel = 10⁻¹⁰ gave
//! 4·10⁻⁴ N and 7·10⁻⁷, ε_rel = 10⁻⁸ gave 4·10⁻² N and 7·10⁻⁵), far inside the 10⁻³ N / 10⁻⁶
//! relative agreement demanded of |w_div|. The price is cond H ≈ 1/ε_rel; the method stays
//! accurate because the ill-conditioned directions are exactly those that do not change `G w`,
//! and after the polish (step 4 below) the returned wrenches meet their rows within 10⁻¹²
//! (the tests demand 10⁻⁷).
//!
//! ## Algorithm (Goldfarb & Idnani 1983)
//! The dual method of D. Goldfarb and A. Idnani, "A numerically stable dual method for solving
//! strictly convex quadratic programs", Math. Programming 27 (1983) 1–33, written here from the
//! paper's mathematics:
//!
//! 0. Factor `H = L Lᵀ`, set `J = L⁻ᵀ` (so `Jᵀ H J = I`) and start from the unconstrained
//!    minimum `x = −H⁻¹ g` with no active rows. Every iterate is the minimum of the objective
//!    subject to its active rows held as equalities, with non-negative multipliers λ (dual
//!    feasible); the objective rises monotonically.
//! 1. Pick the most violated row p (largest `(a_pᵀ x − b_p)/|a_p|`). If none exceeds the
//!    tolerance, x is optimal.
//! 2. With `d = J̃ᵀ a_p` (see [`factor`]), the primal direction is `z = −J₂ d₂`, and the
//!    active multipliers change at the rate `−r`, `r = R⁻¹ d₁`, per unit multiplier `t` of row p.
//!    The full step `t₂ = (a_pᵀ x − b_p)/|d₂|²` makes p active; the partial step
//!    `t₁ = min_{r_j > 0} λ_j / r_j` drives an active multiplier to zero.
//! 3. If `t₁ < t₂` take the partial step, drop that row and go to 2; otherwise take the full
//!    step, add p (Givens update of `J̃`, new column of R) and go to 1. If p depends linearly on
//!    the active rows (`d₂ = 0`) only the dual part of the step is taken; if in addition no
//!    multiplier can fall (`t₁ = ∞`), the constraints are inconsistent.
//! 4. (Not in the paper.) Polish: recompute the minimum on the final active set by the
//!    null-space method of [`warm`] and keep it if it passes the KKT check. Over 200,000 random
//!    instances this cut the largest row violation of the returned wrenches from 1e-8 to 1e-12,
//!    because the Goldfarb–Idnani iterate drifts off its active rows when cond H ≈ 1e12.
//!
//! ## Structure
//! Each row touches at most two entries of one contact's 6-vector, so a violation test costs one
//! or two multiply-adds and `J̃ᵀ a_p` two strided loads per column ([`rows`]); H is assembled
//! from the 6 × 6 blocks `G_kᵀ Q G_l`. All scratch lives in the solver (sized for
//! [`MAX_CONTACTS`]): a solve does not allocate.
//!
//! ## Warm start
//! With [`set_warm_start`](ActiveSetSolver::set_warm_start) on (the default), a solve whose
//! contact count and limits equal the previous one's (so the rows are the same) starts from the
//! previous optimal active set S ([`warm`]):
//!
//! 1. First a cheap check: solve the equality-constrained problem on S by the null-space method
//!    (contact by contact, without forming H) and accept it if it satisfies the KKT conditions
//!    of the whole QP (all multipliers ≥ 0, every row within tolerance). Along a trajectory this
//!    confirms S in about four solves out of five, at a third of the cost of a cold solve.
//! 2. Otherwise factor the independent rows of S, drop rows with negative multipliers until the
//!    equality-constrained minimum is dual feasible, and continue with step 1 of the algorithm.
//!
//! Either way the start is a valid Goldfarb–Idnani starting pair (or already the KKT point), and
//! the strictly convex QP has one optimum: a wrong guess costs time, never the answer.
//!
//! ## Certificates without a solve
//! [`certify`](ActiveSetSolver::certify) offers a constraint-satisfying distribution for a new
//! problem (same contacts and limits; CoM and w_d may change) from what the last solve left:
//! its optimum x_S on the active set S and, from the null-space solve of S (warm start or
//! polish), the bases Z, `P_S = G_S Z` and the Cholesky factor of `ε I + P_Sᵀ Q P_S`. One
//! Newton step on S,
//!
//! ```text
//! d = G x_S − w_d,   u = −(ε I + P_Sᵀ Q P_S)⁻¹ P_Sᵀ Q d,   x = x_S + Z u,
//! ```
//!
//! keeps `A_S x = b_S` (Z spans their null space) and minimises the objective on that face
//! exactly when G is unchanged (w_d enters linearly: on a fixed active set the optimum is affine
//! in w_d); with a moved CoM the step uses the old `P_S`, so x is near, not at, the face's
//! minimum. Every row is checked to the solver's primal tolerance and `w_div = G x − w_d` is
//! computed with the new G: a feasible x, so `‖w_div‖_Q` bounds the optimal divergence from
//! above whatever S is. When S is optimal for the new problem too (its multipliers stay ≥ 0),
//! the step from an unchanged G is the new optimum itself. It costs two grasp products, two
//! triangular solves of size n − q and the row checks, no factorisation.
//!
//! ## Outcomes
//! [`SolveStatus::Solved`] with a large `|w_div|` is the normal answer when the stance cannot
//! produce `w_d`. [`SolveStatus::Failed`] is returned for non-finite input, more than
//! [`MAX_CONTACTS`] contacts, inconsistent limits (no feasible wrench at all), a Hessian that is
//! not positive definite (e.g. negative Q), a row of [`contact_constraints`] with more than two
//! nonzeros (not produced today; see [`rows`]) or when the iteration cap (a guard against cycling on
//! degenerate steps) is reached. No input makes the solver panic.

mod cholesky;
mod dual;
mod factor;
mod null_space;
mod rows;
mod warm;

use nalgebra::{Matrix6, Vector6};

#[cfg(doc)]
use crate::problem::contact_constraints;
use crate::problem::{
    MAX_CONTACTS, SolveStatus, WrenchProblem, WrenchSolution, WrenchSolver, grasp_block,
};

use cholesky::{cholesky, solve_lower, solve_upper_t};
use factor::Factor;
use null_space::ContactBasis;
use rows::{ConstraintRows, M_MAX, N_MAX};

const _: () = assert!(M_MAX <= 64, "the active-row mask is a u64");

/// Default relative regularisation ε_rel (see the module doc).
const DEFAULT_EPS_REL: f64 = 1e-12;
/// Default cap on Goldfarb–Idnani steps (adds plus drops) per solve. A typical solve takes
/// fewer than 2 n steps; the cap only guards against cycling.
const DEFAULT_MAX_ITERATIONS: usize = 500;
/// A row counts as violated when its distance `(a_iᵀ w − b_i)/|a_i|` exceeds
/// `FEAS_TOL · max(1, s / FEAS_SCALE)`, s the largest |b_i| or |w_d| entry (N or N·m). For TORO
/// (s ≤ 10³) that is 10⁻⁹: rounding in `a_iᵀ w` is about 10⁻¹³ for wrenches of 10³, so the
/// threshold is well clear of noise. (After the polish, step 4, the returned wrenches meet their
/// rows within about 10⁻¹²; larger problems scale the threshold.)
const FEAS_TOL: f64 = 1e-9;
/// Problem size (N) up to which [`FEAS_TOL`] is absolute.
const FEAS_SCALE: f64 = 1e3;
/// A row is linearly dependent on the active rows when `|d₂| ≤ DEP_TOL · |d|`.
const DEP_TOL: f64 = 1e-10;

/// The dense dual active-set solver of the wrench QP of Sec. V-C, the fast path of the planner's
/// feasibility test.
///
/// It solves `min ½ wᵀ (Gᵀ Q G + ε I) w − (Gᵀ Q w_d)ᵀ w` subject to the 12 rows per contact of
/// [`contact_constraints`](crate::contact_constraints) with the dual method of Goldfarb & Idnani
/// (1983), ε = 10⁻¹² · tr(Gᵀ Q G)/n, and warm-starts from the previous active set when the
/// contact count and limits are unchanged. All scratch is owned by the solver: a solve does not
/// allocate. Typical release-build cost on this project's 2-core machine: about 2, 7, 15 and
/// 30 µs cold and 1, 3, 6 and 10 µs warm (along a trajectory) for K = 1, 2, 3, 4.
///
/// ```
/// use mcdcm_wrench::{ActiveSetSolver, ContactLimits, WrenchContact, WrenchProblem, WrenchSolver};
/// use nalgebra::{Matrix3, Vector3, Vector6};
///
/// let foot = ContactLimits {
///     mu: 0.4, fz_min: 50.0, fz_max: 900.0, tau_z_max: 9.0,
///     cop_min: [-0.05, -0.035], cop_max: [0.11, 0.035],
/// };
/// let contacts = [-0.113, 0.113].map(|y| WrenchContact {
///     position: Vector3::new(0.0, y, 0.0),
///     rotation: Matrix3::identity(),
///     limits: foot,
/// });
/// let problem = WrenchProblem {
///     contacts: &contacts,
///     com: Vector3::new(0.03, 0.0, 0.9),
///     w_d: Vector6::new(0.0, 0.0, 76.4 * 9.81, 0.0, 0.0, 0.0),
///     q_diag: [1e2, 1e2, 1e2, 1e3, 1e3, 1e3],
/// };
/// let mut solver = ActiveSetSolver::new();
/// let solution = solver.solve(&problem);
/// assert!(solution.is_feasible(1.0)); // |w_div| ≤ w_div,max of Table I
/// ```
#[derive(Debug, Clone)]
pub struct ActiveSetSolver {
    /// Relative regularisation ε_rel.
    eps_rel: f64,
    /// Cap on steps per solve.
    max_iterations: usize,
    /// Whether to start from the previous active set when the stance's rows are unchanged.
    warm_start: bool,
    /// Model: the constraint rows of the current stance.
    rows: ConstraintRows,
    /// Data: factorisations and iterates.
    data: Data,
    /// The active set of the previous successful solve.
    memory: ActiveMemory,
    /// Counters of the last solve.
    stats: Stats,
    /// The last optimum found on the remembered active set, for [`ActiveSetSolver::certify`].
    newton: Option<warm::Newton>,
}

/// Preallocated scratch of one solve.
#[derive(Debug, Clone)]
struct Data {
    /// H, overwritten by its Cholesky factor L (row-major, lower triangle).
    l: [[f64; N_MAX]; N_MAX],
    /// Linear term g = −Gᵀ Q w_d.
    g: [f64; N_MAX],
    /// Primal iterate x (the stacked wrench).
    x: [f64; N_MAX],
    /// `J̃ᵀ a_p`, and other n-vectors.
    d: [f64; N_MAX],
    /// Primal step direction.
    z: [f64; N_MAX],
    /// Rates of change of the active multipliers.
    r: [f64; N_MAX],
    /// Scratch n-vector.
    v: [f64; N_MAX],
    /// Multipliers of the active rows, in `active` order.
    lambda: [f64; N_MAX],
    /// Indices of the active rows, in order of addition.
    active: [u8; N_MAX],
    /// Bit i set when row i is active.
    is_active: u64,
    /// Feasibility tolerance of this solve (see [`FEAS_TOL`]).
    feas_tol: f64,
    /// The Goldfarb–Idnani factorisation.
    factor: Factor,
    /// The blocks G_k.
    grasp: [Matrix6<f64>; MAX_CONTACTS],
    /// Q G_k (rows of G_k scaled by Q).
    qg: [Matrix6<f64>; MAX_CONTACTS],
    /// Warm-start check: per-contact bases of the active rows and their null spaces.
    basis: [ContactBasis; MAX_CONTACTS],
    /// Which ordered active rows each `basis` (and `x_p`) was factored from
    /// ([`warm::basis_key`]), 0 when none: the rows are constant while the limits are, so an
    /// equal key means the same basis, bit for bit.
    basis_key: [u64; MAX_CONTACTS],
    /// Warm-start check: the least-norm x_p of each contact's active rows.
    x_p: [Vector6<f64>; MAX_CONTACTS],
    /// Warm-start check: columns of `P = G Z` (world wrench per unit null-space coordinate).
    p_cols: [Vector6<f64>; N_MAX],
    /// Warm-start check: the reduced Hessian `Zᵀ H Z`, then its Cholesky factor.
    reduced: [[f64; N_MAX]; N_MAX],
}

/// What the warm start remembers.
#[derive(Debug, Clone, Copy)]
struct ActiveMemory {
    /// Whether `active[..len]` is the optimal active set of the last solve with the current rows.
    valid: bool,
    active: [u8; N_MAX],
    len: usize,
}

#[derive(Debug, Clone, Copy, Default)]
struct Stats {
    iterations: usize,
    active: usize,
    warm_started: bool,
    reused: bool,
}

impl Default for ActiveSetSolver {
    fn default() -> Self {
        Self::new()
    }
}

impl ActiveSetSolver {
    /// A solver with the default settings: ε_rel = 10⁻¹², warm start on.
    pub fn new() -> Self {
        Self {
            eps_rel: DEFAULT_EPS_REL,
            max_iterations: DEFAULT_MAX_ITERATIONS,
            warm_start: true,
            rows: ConstraintRows::new(),
            data: Data {
                l: [[0.0; N_MAX]; N_MAX],
                g: [0.0; N_MAX],
                x: [0.0; N_MAX],
                d: [0.0; N_MAX],
                z: [0.0; N_MAX],
                r: [0.0; N_MAX],
                v: [0.0; N_MAX],
                lambda: [0.0; N_MAX],
                active: [0; N_MAX],
                is_active: 0,
                feas_tol: FEAS_TOL,
                factor: Factor::new(),
                grasp: [Matrix6::zeros(); MAX_CONTACTS],
                qg: [Matrix6::zeros(); MAX_CONTACTS],
                basis: [ContactBasis::new(); MAX_CONTACTS],
                basis_key: [0; MAX_CONTACTS],
                x_p: [Vector6::zeros(); MAX_CONTACTS],
                p_cols: [Vector6::zeros(); N_MAX],
                reduced: [[0.0; N_MAX]; N_MAX],
            },
            memory: ActiveMemory {
                valid: false,
                active: [0; N_MAX],
                len: 0,
            },
            stats: Stats::default(),
            newton: None,
        }
    }

    /// Switches the warm start from the previous active set on or off. Switching it off also
    /// forgets the remembered set.
    pub fn set_warm_start(&mut self, on: bool) {
        self.warm_start = on;
        if !on {
            self.memory.valid = false;
        }
    }

    /// Whether the warm start is on.
    pub fn warm_start(&self) -> bool {
        self.warm_start
    }

    /// Sets the relative regularisation ε_rel (ε = ε_rel · tr(GᵀQG)/n); must be > 0 for a
    /// positive definite H when K ≥ 2. Default 10⁻¹².
    pub fn set_regularisation(&mut self, eps_rel: f64) {
        self.eps_rel = eps_rel;
    }

    /// The relative regularisation ε_rel.
    pub fn regularisation(&self) -> f64 {
        self.eps_rel
    }

    /// Sets the cap on Goldfarb–Idnani steps per solve (default 500).
    pub fn set_max_iterations(&mut self, cap: usize) {
        self.max_iterations = cap;
    }

    /// Steps (adds plus drops) taken by the last solve, warm-start factorisation not counted.
    pub fn last_iterations(&self) -> usize {
        self.stats.iterations
    }

    /// Number of active rows at the end of the last solve.
    pub fn last_active_count(&self) -> usize {
        self.stats.active
    }

    /// Whether the last solve started from the remembered active set.
    pub fn last_warm_started(&self) -> bool {
        self.stats.warm_started
    }

    /// Whether the last solve confirmed the remembered active set as optimal directly (the
    /// cheap warm-start path: no Goldfarb–Idnani factorisation or step).
    pub fn last_reused_active_set(&self) -> bool {
        self.stats.reused
    }

    /// The solution for the current iterate `x`.
    fn solution(&self, problem: &WrenchProblem<'_>, status: SolveStatus) -> WrenchSolution {
        let k_count = problem.contacts.len().min(MAX_CONTACTS);
        let mut wrenches = [Vector6::zeros(); MAX_CONTACTS];
        let mut w_div = -problem.w_d;
        for k in 0..k_count {
            let w = Vector6::from_column_slice(&self.data.x[6 * k..6 * k + 6]);
            w_div += self.data.grasp[k] * w;
            wrenches[k] = w;
        }
        let q = Vector6::from_column_slice(&problem.q_diag);
        let objective = 0.5 * w_div.dot(&q.component_mul(&w_div));
        let finite =
            objective.is_finite() && wrenches.iter().all(|w| w.iter().all(|v| v.is_finite()));
        WrenchSolution {
            status: if finite { status } else { SolveStatus::Failed },
            wrenches,
            count: k_count,
            w_div,
            objective,
        }
    }

    /// A failed solve: forget the warm start and report the current iterate.
    fn fail(&mut self, problem: &WrenchProblem<'_>) -> WrenchSolution {
        self.memory.valid = false;
        self.stats.active = self.data.factor.q();
        self.solution(problem, SolveStatus::Failed)
    }

    /// Computes the blocks G_k and Q G_k, the linear term g and the regularisation ε.
    /// Returns `(n, ε)`.
    fn prepare(&mut self, problem: &WrenchProblem<'_>) -> (usize, f64) {
        let contacts = problem.contacts;
        let n = 6 * contacts.len();
        let data = &mut self.data;
        let q = Vector6::from_column_slice(&problem.q_diag);
        let qw = q.component_mul(&problem.w_d);
        let mut trace = 0.0;
        for (k, c) in contacts.iter().enumerate() {
            let g_k = grasp_block(c, &problem.com);
            data.grasp[k] = g_k;
            // Q G_k: scale the rows of G_k.
            let mut m = g_k;
            for (i, mut row) in m.row_iter_mut().enumerate() {
                row *= q[i];
            }
            // tr(G_kᵀ Q G_k) = Σ_ij q_i G_k,ij².
            trace += m.component_mul(&g_k).sum();
            data.qg[k] = m;
            let gk = -(g_k.transpose() * qw);
            data.g[6 * k..6 * k + 6].copy_from_slice(gk.as_slice());
        }
        let scale = (0..self.rows.len())
            .map(|i| self.rows.row(i).b.abs())
            .chain(problem.w_d.iter().map(|v| v.abs()))
            .fold(0.0, f64::max);
        data.feas_tol = FEAS_TOL * (scale / FEAS_SCALE).max(1.0);
        (n, self.eps_rel * (trace / n as f64).max(1.0))
    }

    /// Builds `H = Gᵀ Q G + ε I` (lower triangle, row-major) in `data.l`.
    fn assemble_hessian(&mut self, n: usize, eps: f64) {
        let data = &mut self.data;
        let k_count = n / 6;
        for k in 0..k_count {
            for l in k..k_count {
                // H_lk = G_lᵀ Q G_k, l ≥ k.
                let block = data.grasp[l].transpose() * data.qg[k];
                for i in 0..6 {
                    data.l[6 * l + i][6 * k..6 * k + 6]
                        .copy_from_slice(block.row(i).transpose().as_slice());
                }
            }
        }
        for i in 0..n {
            data.l[i][i] += eps;
        }
    }
}

/// Drops the active row at position k from the factorisation and the bookkeeping.
fn remove_active(data: &mut Data, k: usize) {
    let q = data.factor.q();
    data.is_active &= !(1 << data.active[k]);
    data.factor.remove(k);
    data.active.copy_within(k + 1..q, k);
    data.lambda.copy_within(k + 1..q, k);
}

/// Sets x to the minimum of the objective with the active rows held as equalities and λ to their
/// multipliers, from the factorisation: with `x = J̃ v`, `v₁ = R⁻ᵀ b_S`, `v₂ = −J₂ᵀ g` and
/// `λ = −R⁻¹ (v₁ + J₁ᵀ g)`. Returns the position of the most negative multiplier, if any.
fn equality_minimum(data: &mut Data, rows: &ConstraintRows, n: usize) -> Option<usize> {
    let q = data.factor.q();
    data.factor.project_dense(&data.g, &mut data.d);
    for j in 0..q {
        data.z[j] = rows.row(data.active[j] as usize).b;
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
    for c in q..n {
        data.v[c] = -data.d[c];
    }
    data.factor.combine(&data.v, &mut data.x);
    worst
}

/// Whether every number of the problem is finite.
fn is_finite(problem: &WrenchProblem<'_>) -> bool {
    let limits_finite = |c: &crate::problem::WrenchContact| {
        let l = &c.limits;
        [
            l.mu,
            l.fz_min,
            l.fz_max,
            l.tau_z_max,
            l.cop_min[0],
            l.cop_min[1],
            l.cop_max[0],
            l.cop_max[1],
        ]
        .iter()
        .all(|v| v.is_finite())
    };
    problem.com.iter().all(|v| v.is_finite())
        && problem.w_d.iter().all(|v| v.is_finite())
        && problem.q_diag.iter().all(|v| v.is_finite())
        && problem.contacts.iter().all(|c| {
            c.position.iter().all(|v| v.is_finite())
                && c.rotation.iter().all(|v| v.is_finite())
                && limits_finite(c)
        })
}

impl WrenchSolver for ActiveSetSolver {
    fn name(&self) -> &'static str {
        "active-set"
    }

    fn last_reused(&self) -> bool {
        self.stats.reused
    }

    fn certify(&mut self, problem: &WrenchProblem<'_>) -> Option<WrenchSolution> {
        ActiveSetSolver::certify(self, problem)
    }

    fn solve(&mut self, problem: &WrenchProblem<'_>) -> WrenchSolution {
        self.stats = Stats::default();
        self.newton = None;
        self.data.x = [0.0; N_MAX];
        self.data.is_active = 0;
        self.data.factor.clear();
        let k_count = problem.contacts.len();
        if k_count > MAX_CONTACTS || !is_finite(problem) {
            self.rows.invalidate();
            self.data.basis_key = [0; MAX_CONTACTS];
            self.data.grasp = [Matrix6::zeros(); MAX_CONTACTS];
            return self.fail(problem);
        }
        if k_count == 0 {
            // No variables: nothing balances w_d.
            self.memory.valid = false;
            return self.solution(problem, SolveStatus::Solved);
        }
        let same_rows = self.rows.update(problem.contacts);
        if !same_rows {
            self.data.basis_key = [0; MAX_CONTACTS];
        }
        if !self.rows.supported() {
            self.rows.invalidate();
            return self.fail(problem);
        }
        let (n, eps) = self.prepare(problem);
        let warm = self.warm_start && same_rows && self.memory.valid;
        self.stats.warm_started = warm;
        if warm && self.try_remembered_optimum(problem, n, eps) {
            // The previous active set is still optimal: nothing else to do.
            self.stats.reused = true;
            self.stats.active = self.memory.len;
            let solution = self.solution(problem, SolveStatus::Solved);
            self.memory.valid = solution.status == SolveStatus::Solved;
            return solution;
        }
        self.assemble_hessian(n, eps);
        if !cholesky(&mut self.data.l, n) {
            return self.fail(problem);
        }
        // Step 0: the unconstrained minimum x = −H⁻¹ g.
        for i in 0..n {
            self.data.x[i] = -self.data.g[i];
        }
        solve_lower(&self.data.l, n, &mut self.data.x);
        solve_upper_t(&self.data.l, n, &mut self.data.x);
        self.data.is_active = 0;
        self.data.factor.reset(&self.data.l, n);
        if warm {
            self.start_from_memory(n);
        }
        let status = self.iterate(n);
        if status != SolveStatus::Solved {
            return self.fail(problem);
        }
        let q = self.data.factor.q();
        self.stats.active = q;
        self.memory.active[..q].copy_from_slice(&self.data.active[..q]);
        self.memory.len = q;
        self.memory.valid = true;
        // Polish: recompute the optimum on the final active set by the null-space method, which
        // holds the active rows exactly (the iterate drifts from them by up to 1e-8 with
        // cond H ≈ 1e12) and is the same computation as the warm start's check, so cold and
        // warm solves agree to rounding. Kept only if it passes the KKT check.
        self.try_remembered_optimum(problem, n, eps);
        let solution = self.solution(problem, SolveStatus::Solved);
        if solution.status != SolveStatus::Solved {
            self.memory.valid = false;
        }
        solution
    }
}
