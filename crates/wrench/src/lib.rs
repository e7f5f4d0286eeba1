//! # Contact-wrench feasibility (Sec. V-C of Mesesan et al.)
//!
//! A stance σ has K contacts. Contact k sits at `p_k` (m, world) with orientation `R_k` (its z
//! axis is the surface normal) and carries a wrench `w_k = (f_x f_y f_z τ_x τ_y τ_z)` expressed in
//! its own frame (N, N·m). The wrench it exerts on the CoM `x_d` is `G_k w_k` with
//!
//! ```text
//!        ⎡ R_k                 0  ⎤
//! G_k =  ⎣ [(p_k − x_d)×] R_k  R_k⎦ ,          G = (G_1 … G_K).
//! ```
//!
//! Given the reference wrench `w_d = (m ẍ_d − m g, 0)` we solve the QP
//!
//! ```text
//! min_w  ½ (G w − w_d)ᵀ Q (G w − w_d)   s.t. every w_k is a feasible contact wrench,
//! ```
//!
//! where a contact wrench is feasible when (the paper's list, written as 12 linear inequalities
//! `A_k w_k ≤ b_k` per contact, see [`contact_constraints`]):
//! unilateral `f_z ≥ f_z,min > 0`, `f_z ≤ f_z,max`; friction pyramid `|f_x| ≤ μ f_z`,
//! `|f_y| ≤ μ f_z`; `|τ_z| ≤ τ_z,max`; centre of pressure `(−τ_y/f_z, τ_x/f_z)` inside the box
//! `[cop_min, cop_max]` (m).
//!
//! The divergent wrench is `w_div = G w* − w_d`; `w_d` is *feasible* for σ when
//! `|w_div| ≤ w_div,max` (Euclidean norm of the 6-vector, as in the paper).
//!
//! Solvers implement [`WrenchSolver`]: [`ClarabelSolver`] is the reference (interior point),
//! [`ActiveSetSolver`] the fast dense dual active-set path.

mod active_set;
mod clarabel_solver;
mod problem;

pub use active_set::ActiveSetSolver;
pub use clarabel_solver::ClarabelSolver;
pub use problem::{
    CONSTRAINTS_PER_CONTACT, ContactLimits, MAX_CONTACTS, SolveStatus, WrenchContact,
    WrenchProblem, WrenchSolution, WrenchSolver, contact_constraints, grasp_block,
};
