//! The contact-wrench QP data shared by every solver.

use nalgebra::{Matrix3, Matrix6, Vector3, Vector6};

/// Most contacts a stance can have: one per limb of the four-limbed model.
pub const MAX_CONTACTS: usize = 4;

/// Linear inequalities per contact in [`contact_constraints`].
pub const CONSTRAINTS_PER_CONTACT: usize = 12;

/// Limits of one contact (Table I), all in the contact frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactLimits {
    /// Friction coefficient μ of the polyhedral (pyramid) friction cone (−).
    pub mu: f64,
    /// Minimum normal force f_z,min (N), > 0.
    pub fz_min: f64,
    /// Maximum normal force f_z,max (N).
    pub fz_max: f64,
    /// Maximum absolute torque about the normal τ_z,max (N·m).
    pub tau_z_max: f64,
    /// Lower corner of the CoP box (x, y) in the contact frame (m).
    pub cop_min: [f64; 2],
    /// Upper corner of the CoP box (x, y) in the contact frame (m).
    pub cop_max: [f64; 2],
}

/// One contact of a stance: where it is, how it is oriented and what it can carry.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WrenchContact {
    /// Contact point p_c in world coordinates (m).
    pub position: Vector3<f64>,
    /// Orientation R_c of the contact frame; its z axis is the surface normal.
    pub rotation: Matrix3<f64>,
    /// Limits of the contact wrench.
    pub limits: ContactLimits,
}

/// One instance of the wrench QP.
#[derive(Debug, Clone, Copy)]
pub struct WrenchProblem<'a> {
    /// The stance's contacts, 1 ..= [`MAX_CONTACTS`] of them.
    pub contacts: &'a [WrenchContact],
    /// Reference CoM position x_d (m): the point about which torques are taken.
    pub com: Vector3<f64>,
    /// Reference wrench w_d = (f_d,g, τ) at the CoM in world axes (N, N·m).
    pub w_d: Vector6<f64>,
    /// Diagonal of the weighting matrix Q (Table I: 1e2 ×3, 1e3 ×3).
    pub q_diag: [f64; 6],
}

/// How a solve ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SolveStatus {
    /// An optimal point was found to the solver's tolerance.
    Solved,
    /// The solver stopped without an optimal point (iteration limit, numerical trouble). The
    /// wrenches are its best iterate; callers treat the wrench as infeasible.
    Failed,
}

/// The result of one wrench QP.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WrenchSolution {
    /// How the solve ended.
    pub status: SolveStatus,
    /// Optimal contact wrenches w_k in their contact frames (N, N·m); entries ≥ `count` are zero.
    pub wrenches: [Vector6<f64>; MAX_CONTACTS],
    /// Number of contacts K.
    pub count: usize,
    /// Divergent wrench w_div = G w* − w_d (N, N·m).
    pub w_div: Vector6<f64>,
    /// Objective ½ w_divᵀ Q w_div.
    pub objective: f64,
}

impl WrenchSolution {
    /// |w_div|, the Euclidean norm of the divergent wrench.
    pub fn w_div_norm(&self) -> f64 {
        self.w_div.norm()
    }

    /// Feasibility in the paper's sense: solved and |w_div| ≤ `w_div_max`.
    pub fn is_feasible(&self, w_div_max: f64) -> bool {
        self.status == SolveStatus::Solved && self.w_div_norm() <= w_div_max
    }
}

/// A solver of the wrench QP. Implementations keep their scratch space between calls, so a
/// solve allocates nothing once the solver is warm.
pub trait WrenchSolver {
    /// A short name for reports ("clarabel", "active-set").
    fn name(&self) -> &'static str;
    /// Solves one instance. `problem.contacts.len()` must be in `1..=MAX_CONTACTS`.
    fn solve(&mut self, problem: &WrenchProblem<'_>) -> WrenchSolution;
    /// A constraint-satisfying distribution for `problem` found without a solve, from what the
    /// last solve left (`None` when the solver has none, the default): its `w_div` bounds the
    /// optimal divergence from above, so a small one proves the sample feasible. Changes
    /// nothing the next solve uses.
    fn certify(&mut self, _problem: &WrenchProblem<'_>) -> Option<WrenchSolution> {
        None
    }
    /// Whether the last solve confirmed a remembered active set directly, the cheap warm
    /// start (for profiles; `false` for solvers without one).
    fn last_reused(&self) -> bool {
        false
    }
}

/// The block G_k mapping a contact-frame wrench at `contact` to the equivalent wrench at `com`.
pub fn grasp_block(contact: &WrenchContact, com: &Vector3<f64>) -> Matrix6<f64> {
    let r = contact.rotation;
    let lever = (contact.position - com).cross_matrix() * r;
    let mut g = Matrix6::zeros();
    g.fixed_view_mut::<3, 3>(0, 0).copy_from(&r);
    g.fixed_view_mut::<3, 3>(3, 0).copy_from(&lever);
    g.fixed_view_mut::<3, 3>(3, 3).copy_from(&r);
    g
}

/// The 12 inequalities `A w ≤ b` of one contact wrench `w = (f_x f_y f_z τ_x τ_y τ_z)`.
///
/// Rows, in order: `−f_z ≤ −f_z,min`; `f_z ≤ f_z,max`; `±f_x − μ f_z ≤ 0`; `±f_y − μ f_z ≤ 0`;
/// `±τ_z ≤ τ_z,max`; CoP x = −τ_y/f_z ∈ [cx_min, cx_max] as `−τ_y − cx_max f_z ≤ 0` and
/// `τ_y + cx_min f_z ≤ 0`; CoP y = τ_x/f_z ∈ [cy_min, cy_max] as `τ_x − cy_max f_z ≤ 0` and
/// `−τ_x + cy_min f_z ≤ 0` (multiplying by f_z > 0 keeps them linear).
pub fn contact_constraints(
    l: &ContactLimits,
) -> (
    [[f64; 6]; CONSTRAINTS_PER_CONTACT],
    [f64; CONSTRAINTS_PER_CONTACT],
) {
    let [cx_min, cy_min] = l.cop_min;
    let [cx_max, cy_max] = l.cop_max;
    let a = [
        [0.0, 0.0, -1.0, 0.0, 0.0, 0.0],
        [0.0, 0.0, 1.0, 0.0, 0.0, 0.0],
        [1.0, 0.0, -l.mu, 0.0, 0.0, 0.0],
        [-1.0, 0.0, -l.mu, 0.0, 0.0, 0.0],
        [0.0, 1.0, -l.mu, 0.0, 0.0, 0.0],
        [0.0, -1.0, -l.mu, 0.0, 0.0, 0.0],
        [0.0, 0.0, 0.0, 0.0, 0.0, 1.0],
        [0.0, 0.0, 0.0, 0.0, 0.0, -1.0],
        [0.0, 0.0, -cx_max, 0.0, -1.0, 0.0],
        [0.0, 0.0, cx_min, 0.0, 1.0, 0.0],
        [0.0, 0.0, -cy_max, 1.0, 0.0, 0.0],
        [0.0, 0.0, cy_min, -1.0, 0.0, 0.0],
    ];
    let b = [
        -l.fz_min,
        l.fz_max,
        0.0,
        0.0,
        0.0,
        0.0,
        l.tau_z_max,
        l.tau_z_max,
        0.0,
        0.0,
        0.0,
        0.0,
    ];
    (a, b)
}
