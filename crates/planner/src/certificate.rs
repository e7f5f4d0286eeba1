//! Certificates: known constraint-satisfying contact wrenches that bound the optimum of the
//! wrench QP from above, so a sample (or a corner of the margin's square) can be found feasible
//! without solving the QP.
//!
//! If w̃ satisfies every row A w̃ ≤ b of the stance, the QP's optimum w* has
//! ‖G w* − w_d‖_Q ≤ ‖G w̃ − w_d‖_Q; with ‖·‖₂ ≤ ‖·‖_Q / √λ_min(Q), a bound
//! ‖G w̃ − w_d‖²_Q ≤ λ_min(Q) w²_div,max proves the sample feasible by the planner's criterion
//! (and by the corner criterion of [`crate::margin`]). The rows are checked to
//! [`CERTIFICATE_ROW_TOLERANCE`], the solvers' own primal tolerance.
//!
//! Three sources of w̃, tried in this order by [`crate::checker`]: an earlier optimum as it is
//! (plain), the same with its divergence shared among the contacts ([`corrected_certificate`],
//! closed form), and a Newton step of the corner's own solver on its last active set
//! (`mcdcm_wrench::WrenchSolver::certify`). Which one certifies never changes a verdict: each
//! is feasible, so each only bounds the optimum; a QP decides whatever none certifies.

use mcdcm_wrench::{
    CONSTRAINTS_PER_CONTACT, ContactLimits, MAX_CONTACTS, WrenchContact, contact_constraints,
};
use nalgebra::{Vector3, Vector6};

/// The 12 rows A_k w_k ≤ b_k of one contact ([`contact_constraints`]) with their nonzero
/// entries only (each row has one or two): a row is evaluated as the sum of its nonzero
/// products in index order, which is the dense sum's value exactly (the skipped products are
/// zeros). Rows with at most two nonzeros (all of today's) are stored as exactly two, a single
/// nonzero padded with a zero coefficient on the same entry (adding that zero product changes
/// no finite sum), so a row costs two multiply-adds without a loop.
#[derive(Debug, Clone, Copy)]
pub struct SparseRows {
    /// Per row: the column indices and coefficients of its nonzeros (unused slots 0).
    entries: [[(usize, f64); 6]; CONSTRAINTS_PER_CONTACT],
    /// Per row: the number of nonzeros.
    counts: [usize; CONSTRAINTS_PER_CONTACT],
    /// Per row: the bound b.
    bounds: [f64; CONSTRAINTS_PER_CONTACT],
    /// Whether every row has at most two nonzeros (then `entries[r][..2]` is the row).
    pairs: bool,
}

impl SparseRows {
    /// The rows of a contact with limits `limits`.
    pub fn new(limits: &ContactLimits) -> Self {
        let (a, b) = contact_constraints(limits);
        let mut entries = [[(0, 0.0); 6]; CONSTRAINTS_PER_CONTACT];
        let mut counts = [0; CONSTRAINTS_PER_CONTACT];
        for (r, row) in a.iter().enumerate() {
            for (i, &v) in row.iter().enumerate() {
                if v != 0.0 {
                    entries[r][counts[r]] = (i, v);
                    counts[r] += 1;
                }
            }
            if counts[r] == 1 {
                entries[r][1] = (entries[r][0].0, 0.0);
            }
        }
        SparseRows {
            entries,
            counts,
            bounds: b,
            pairs: counts.iter().all(|&c| c <= 2),
        }
    }

    /// Whether `w` (finite) meets every row to [`CERTIFICATE_ROW_TOLERANCE`].
    pub fn hold(&self, w: &Vector6<f64>) -> bool {
        if self.pairs {
            return self.entries.iter().zip(&self.bounds).all(|(e, &b)| {
                let (i, u) = e[0];
                let (j, v) = e[1];
                u * w[i] + v * w[j] <= b + CERTIFICATE_ROW_TOLERANCE
            });
        }
        (0..CONSTRAINTS_PER_CONTACT).all(|r| {
            let lhs: f64 = self.entries[r][..self.counts[r]]
                .iter()
                .map(|&(i, v)| v * w[i])
                .sum();
            lhs <= self.bounds[r] + CERTIFICATE_ROW_TOLERANCE
        })
    }
}

/// The resultant of contact wrenches about the world origin,
///
/// ```text
/// F = Σ_k R_k f_k,    T = Σ_k (p_k × R_k f_k + R_k τ_k),
/// ```
///
/// which is all a certificate's divergence depends on: about the CoM x the contacts exert
/// (F, T − x × F), so G w̃ − w_d = (F − w_d,f, T − x × F − w_d,τ) ([`Resultant::divergence`],
/// a dozen multiply-adds per sample instead of a pass over the contacts). The map w ↦ (F, T)
/// is linear, so the resultant of a convex combination (1 − θ) w_a + θ w_b of two
/// distributions is the same combination of their resultants ([`Resultant::lerp`]); and when
/// w_a and w_b satisfy the stance's rows A w ≤ b, so does every such combination (the rows are
/// a convex set). That is what lets [`crate::checker`] certify the samples between two
/// certified samples with the interpolated distribution.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Resultant {
    /// F (N), world frame.
    pub force: Vector3<f64>,
    /// T (N·m) about the world origin.
    pub torque: Vector3<f64>,
}

impl Resultant {
    /// The resultant of wrenches `w` (contact frames) at `contacts`.
    pub fn of(contacts: &[WrenchContact], w: &[Vector6<f64>; MAX_CONTACTS]) -> Self {
        let mut force = Vector3::zeros();
        let mut torque = Vector3::zeros();
        for (c, wk) in contacts.iter().zip(w) {
            let fk = c.rotation * wk.fixed_rows::<3>(0);
            force += fk;
            torque += c.position.cross(&fk) + c.rotation * wk.fixed_rows::<3>(3);
        }
        Resultant { force, torque }
    }

    /// G w̃ − w_d at the CoM `com`: (F − w_d,f, T − com × F − w_d,τ).
    pub fn divergence(&self, com: &Vector3<f64>, w_d: &Vector6<f64>) -> Vector6<f64> {
        let t = self.torque - com.cross(&self.force);
        Vector6::new(
            self.force.x - w_d[0],
            self.force.y - w_d[1],
            self.force.z - w_d[2],
            t.x - w_d[3],
            t.y - w_d[4],
            t.z - w_d[5],
        )
    }

    /// (1 − θ) self + θ other: the resultant of the same combination of the distributions.
    pub fn lerp(&self, other: &Resultant, theta: f64) -> Resultant {
        Resultant {
            force: self.force + (other.force - self.force) * theta,
            torque: self.torque + (other.torque - self.torque) * theta,
        }
    }
}

/// G w̃ − w_d for contact wrenches `w` (contact frames) at the CoM `com` (Sec. V-C): the
/// divergence a known constraint-satisfying distribution leaves.
pub fn certificate_divergence(
    contacts: &[WrenchContact],
    com: &Vector3<f64>,
    w: &[Vector6<f64>; MAX_CONTACTS],
    w_d: &Vector6<f64>,
) -> Vector6<f64> {
    let mut f = Vector3::zeros();
    let mut tau = Vector3::zeros();
    for (c, wk) in contacts.iter().zip(w) {
        let fk = c.rotation * wk.fixed_rows::<3>(0);
        f += fk;
        tau += (c.position - com).cross(&fk) + c.rotation * wk.fixed_rows::<3>(3);
    }
    Vector6::new(f.x, f.y, f.z, tau.x, tau.y, tau.z) - w_d
}

/// Rows may be exceeded by this much (N, N·m) in a corrected certificate: the size of the
/// solvers' own primal tolerance, so the certificate is no looser than a solve.
pub const CERTIFICATE_ROW_TOLERANCE: f64 = 1e-9;

/// Bound (N, N·m) on each component of the divergence G w' − w_d that a corrected certificate
/// leaves. In exact arithmetic the correction cancels the divergence (see
/// [`corrected_certificate`]); in floating point each corrected entry carries a rounding error
/// of a few ulps of the wrenches (≤ 10³ N, so ≈ 10⁻¹² N) and the lever arms (≤ a few metres)
/// multiply it by at most ten: 10⁻⁶ is five orders above that and eight below w_div,max.
pub const CORRECTION_ROUNDING: f64 = 1e-6;

/// A second certificate: the divergence `d = G w − w_d` of the known wrenches `w` (from
/// [`certificate_divergence`]) is shared among the contacts in proportion to their normal
/// forces s_k = f_z,k / Σ f_z, force first, then the torque that remains about the CoM:
///
/// ```text
/// f'_k = f_k − s_k R_kᵀ d_f,                      (world forces change by −s_k d_f, Σ = −d_f)
/// d'_τ = d_τ − r̄ × d_f,   r̄ = Σ_k s_k (p_k − x),  (the torque the force change adds)
/// τ'_k = τ_k − s_k R_kᵀ d'_τ,                     (world torques change by −d'_τ in sum)
/// ```
///
/// so that G w' − w_d = 0 in exact arithmetic (Σ s_k = 1, R_k R_kᵀ = I); both remaining
/// divergences are written in closed form rather than recomputed from w'. If every w'_k still
/// satisfies its rows, w' is a feasible distribution with no divergence beyond rounding, and
/// the optimum can only do as well: returns a bound on the divergence of w' (each component
/// [`CORRECTION_ROUNDING`]), to be checked by the caller, and writes w' to `out` (entries past
/// the stance's contacts are copied from `w`). `None` when w' leaves a row (`out` then holds a
/// partial w' and must not be used).
pub fn corrected_certificate(
    contacts: &[WrenchContact],
    rows: &[SparseRows],
    com: &Vector3<f64>,
    w: &[Vector6<f64>; MAX_CONTACTS],
    d: &Vector6<f64>,
    out: &mut [Vector6<f64>; MAX_CONTACTS],
) -> Option<Vector6<f64>> {
    let n = contacts.len();
    let fz_sum: f64 = w.iter().take(n).map(|wk| wk[2]).sum();
    if fz_sum <= 0.0 {
        return None;
    }
    let inv = 1.0 / fz_sum;
    let d_f = d.fixed_rows::<3>(0).into_owned();
    let mut lever = Vector3::zeros();
    for (c, wk) in contacts.iter().zip(w) {
        lever += (c.position - com) * (wk[2] * inv);
    }
    let d_tau = d.fixed_rows::<3>(3) - lever.cross(&d_f);
    *out = *w;
    for (((c, wk), r), o) in contacts.iter().zip(w).zip(rows).zip(out.iter_mut()) {
        let share = wk[2] * inv;
        let rt = c.rotation.transpose();
        let f_local = rt * (-share * d_f);
        let t_local = rt * (-share * d_tau);
        let w2 = Vector6::new(
            wk[0] + f_local.x,
            wk[1] + f_local.y,
            wk[2] + f_local.z,
            wk[3] + t_local.x,
            wk[4] + t_local.y,
            wk[5] + t_local.z,
        );
        if !r.hold(&w2) {
            return None;
        }
        *o = w2;
    }
    Some(Vector6::repeat(CORRECTION_ROUNDING))
}

/// The support function σ_P(y) = max { yᵀ G w : A w ≤ b } of the stance's realisable wrenches
/// P = {G w : A w ≤ b} at the CoM `com`, in closed form.
///
/// It separates over the contacts, σ_P(y) = Σ_k max { c_kᵀ w_k : A_k w_k ≤ b_k } with
/// c_k = G_kᵀ y: in contact k's frame, with r_k = p_k − x, c_f = R_kᵀ (y_f + y_τ × r_k) and
/// c_τ = R_kᵀ y_τ. The rows of [`mcdcm_wrench::contact_constraints`] say that for a normal
/// force f_z ∈ [f_z,min, f_z,max] the other five components range over a box: |f_x|, |f_y| ≤
/// μ f_z, τ_x ∈ [c_y,min f_z, c_y,max f_z], τ_y ∈ [−c_x,max f_z, −c_x,min f_z], |τ_z| ≤ τ_z,max.
/// The maximum over the box is s f_z + τ_z,max |c_τz| with
///
/// ```text
/// s = c_fz + μ (|c_fx| + |c_fy|) + max(c_τx c_y,min, c_τx c_y,max) + max(−c_τy c_x,max, −c_τy c_x,min),
/// ```
///
/// linear in f_z, so the contact's maximum is at f_z,max when s > 0 and at f_z,min otherwise.
pub fn support(contacts: &[WrenchContact], com: &Vector3<f64>, y: &Vector6<f64>) -> f64 {
    let y_f = Vector3::new(y[0], y[1], y[2]);
    let y_t = Vector3::new(y[3], y[4], y[5]);
    contacts
        .iter()
        .map(|c| {
            let rt = c.rotation.transpose();
            let r = c.position - com;
            let cf = rt * (y_f + y_t.cross(&r));
            let ct = rt * y_t;
            let l = &c.limits;
            let s = cf.z
                + l.mu * (cf.x.abs() + cf.y.abs())
                + (ct.x * l.cop_min[1]).max(ct.x * l.cop_max[1])
                + (-ct.y * l.cop_max[0]).max(-ct.y * l.cop_min[0]);
            let fz = if s > 0.0 { l.fz_max } else { l.fz_min };
            s * fz + l.tau_z_max * ct.z.abs()
        })
        .sum()
}

/// A lower bound on the Q-distance D(w_d) = min { ‖G w − w_d‖_Q : A w ≤ b } from any direction
/// `y` ≠ 0: for every realisable z, yᵀ (w_d − z) ≤ ‖y‖_{Q⁻¹} ‖w_d − z‖_Q (Cauchy–Schwarz in
/// the Q metric) and yᵀ z ≤ σ_P(y) ([`support`]), so
///
/// ```text
/// D(w_d) ≥ (yᵀ w_d − σ_P(y)) / ‖y‖_{Q⁻¹},   ‖y‖²_{Q⁻¹} = Σ y_i² / q_i,
/// ```
///
/// with equality at y = Q (w_d − G w*) for the optimum w* (weak duality is tight there). The QP's
/// divergence w_div = G w* − w_d therefore has ‖w_div‖_Q ≥ this bound: when it exceeds
/// √λ_min(Q) w_div,max, the corner criterion fails without a QP. Negative when `y` proves
/// nothing.
pub fn divergence_lower_bound(
    contacts: &[WrenchContact],
    com: &Vector3<f64>,
    w_d: &Vector6<f64>,
    y: &Vector6<f64>,
    q_diag: &[f64; 6],
) -> f64 {
    let dual_norm = (0..6).map(|i| y[i] * y[i] / q_diag[i]).sum::<f64>().sqrt();
    if dual_norm == 0.0 || !dual_norm.is_finite() {
        return f64::NEG_INFINITY;
    }
    (y.dot(w_d) - support(contacts, com, y)) / dual_norm
}
