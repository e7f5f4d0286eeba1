//! Certificates: known constraint-satisfying contact wrenches that bound the optimum of the
//! wrench QP from above, so a sample (or a corner of the margin's square) can be found feasible
//! without solving the QP.
//!
//! If w̃ satisfies every row A w̃ ≤ b of the stance, the QP's optimum w* has
//! ‖G w* − w_d‖_Q ≤ ‖G w̃ − w_d‖_Q; with ‖·‖₂ ≤ ‖·‖_Q / √λ_min(Q), a bound
//! ‖G w̃ − w_d‖²_Q ≤ λ_min(Q) w²_div,max proves the sample feasible by the planner's criterion
//! (and by the corner criterion of [`crate::margin`]). The rows are checked to
//! [`CERTIFICATE_ROW_TOLERANCE`], the solvers' own primal tolerance.

use mcdcm_wrench::{
    CONSTRAINTS_PER_CONTACT, ContactLimits, MAX_CONTACTS, WrenchContact, contact_constraints,
};
use nalgebra::{Vector3, Vector6};

/// The 12 rows A_k w_k ≤ b_k of one contact ([`contact_constraints`]) with their nonzero
/// entries only (each row has one or two): a row is evaluated as the sum of its nonzero
/// products in index order, which is the dense sum's value exactly (the skipped products are
/// zeros).
#[derive(Debug, Clone, Copy)]
pub struct SparseRows {
    /// Per row: the column indices and coefficients of its nonzeros (unused slots 0).
    entries: [[(usize, f64); 6]; CONSTRAINTS_PER_CONTACT],
    /// Per row: the number of nonzeros.
    counts: [usize; CONSTRAINTS_PER_CONTACT],
    /// Per row: the bound b.
    bounds: [f64; CONSTRAINTS_PER_CONTACT],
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
        }
        SparseRows {
            entries,
            counts,
            bounds: b,
        }
    }

    /// Whether `w` meets every row to [`CERTIFICATE_ROW_TOLERANCE`].
    pub fn hold(&self, w: &Vector6<f64>) -> bool {
        (0..CONSTRAINTS_PER_CONTACT).all(|r| {
            let lhs: f64 = self.entries[r][..self.counts[r]]
                .iter()
                .map(|&(i, v)| v * w[i])
                .sum();
            lhs <= self.bounds[r] + CERTIFICATE_ROW_TOLERANCE
        })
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

/// A second certificate: the divergence `d` of the known wrenches `w` is shared among the
/// contacts in proportion to their normal forces, force first, then the torque that remains
/// about the CoM, so that G w' = w_d up to rounding. If every w'_k still satisfies its rows,
/// w' is a feasible distribution with (almost) no divergence, and the optimum can only do as
/// well: returns the divergence G w' − w_d, to be bounded by the caller. `None` when w'
/// leaves a row.
pub fn corrected_certificate(
    contacts: &[WrenchContact],
    rows: &[SparseRows],
    com: &Vector3<f64>,
    w: &[Vector6<f64>; MAX_CONTACTS],
    w_d: &Vector6<f64>,
    d: &Vector6<f64>,
) -> Option<Vector6<f64>> {
    let fz_sum: f64 = w.iter().take(contacts.len()).map(|wk| wk[2]).sum();
    if fz_sum <= 0.0 {
        return None;
    }
    let shares: [f64; MAX_CONTACTS] = std::array::from_fn(|k| w[k][2] / fz_sum);
    let mut w2 = *w;
    let df = -d.fixed_rows::<3>(0);
    for ((c, wk), share) in contacts.iter().zip(w2.iter_mut()).zip(shares) {
        let f_local = c.rotation.transpose() * (share * df);
        wk[0] += f_local.x;
        wk[1] += f_local.y;
        wk[2] += f_local.z;
    }
    let d2 = certificate_divergence(contacts, com, &w2, w_d);
    let dtau = -d2.fixed_rows::<3>(3);
    for ((c, wk), share) in contacts.iter().zip(w2.iter_mut()).zip(shares) {
        let t_local = c.rotation.transpose() * (share * dtau);
        wk[3] += t_local.x;
        wk[4] += t_local.y;
        wk[5] += t_local.z;
    }
    if !rows.iter().zip(&w2).all(|(r, wk)| r.hold(wk)) {
        return None;
    }
    Some(certificate_divergence(contacts, com, &w2, w_d))
}
