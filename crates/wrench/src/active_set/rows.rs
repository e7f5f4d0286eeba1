//! The constraint rows `a_iᵀ w ≤ b_i` of a stance, stored by their nonzeros.
//!
//! [`contact_constraints`] gives each contact 12 dense rows over its own 6-vector; every row
//! touches at most two entries (f_z and one other). Storing the nonzeros turns a row product
//! into one or two multiply-adds and `J̃ᵀ a_i` into two strided loads per column.

use crate::problem::{
    CONSTRAINTS_PER_CONTACT, ContactLimits, MAX_CONTACTS, WrenchContact, contact_constraints,
};

/// Most QP variables: 6 per contact.
pub(super) const N_MAX: usize = 6 * MAX_CONTACTS;
/// Most inequality rows: 12 per contact.
pub(super) const M_MAX: usize = CONSTRAINTS_PER_CONTACT * MAX_CONTACTS;

/// Most nonzeros a row can have: all 6 entries of one contact (today's rows use ≤ 2).
const NNZ_MAX: usize = 6;

/// One inequality `a_iᵀ w ≤ b_i` of the stacked wrench `w` (N, N·m).
#[derive(Debug, Clone, Copy)]
pub(super) struct SparseRow {
    /// Indices into the stacked wrench of the nonzeros of `a_i`.
    idx: [u8; NNZ_MAX],
    /// The nonzero coefficients (−, or m for the CoP rows).
    val: [f64; NNZ_MAX],
    /// Number of nonzeros.
    nnz: u8,
    /// Right-hand side `b_i` (N or N·m).
    pub b: f64,
    /// `1 / |a_i|`, to rank violations by distance rather than by residual (1 for a zero row).
    pub inv_norm: f64,
}

impl SparseRow {
    const ZERO: Self = Self {
        idx: [0; NNZ_MAX],
        val: [0.0; NNZ_MAX],
        nnz: 0,
        b: 0.0,
        inv_norm: 1.0,
    };

    /// The nonzeros `(index, coefficient)` of `a_i`.
    #[inline]
    pub fn entries(&self) -> impl Iterator<Item = (usize, f64)> + '_ {
        self.idx[..self.nnz as usize]
            .iter()
            .zip(&self.val[..self.nnz as usize])
            .map(|(&i, &v)| (i as usize, v))
    }

    /// `a_iᵀ x`.
    #[inline]
    pub fn dot(&self, x: &[f64; N_MAX]) -> f64 {
        self.entries().map(|(i, v)| v * x[i]).sum()
    }

    /// The residual `a_iᵀ x − b_i` (> 0 when violated).
    #[inline]
    pub fn residual(&self, x: &[f64; N_MAX]) -> f64 {
        self.dot(x) - self.b
    }
}

/// The model half of the solver: the rows of the current stance, rebuilt only when the number
/// of contacts or their limits change (positions and frames enter the Hessian, not the rows).
#[derive(Debug, Clone)]
pub(super) struct ConstraintRows {
    rows: [SparseRow; M_MAX],
    /// Number of contacts K the rows were built for (0: none yet).
    count: usize,
    /// The limits the rows were built from.
    limits: [Option<ContactLimits>; MAX_CONTACTS],
}

impl ConstraintRows {
    pub fn new() -> Self {
        Self {
            rows: [SparseRow::ZERO; M_MAX],
            count: 0,
            limits: [None; MAX_CONTACTS],
        }
    }

    /// Number of rows, 12 K.
    #[inline]
    pub fn len(&self) -> usize {
        self.count * CONSTRAINTS_PER_CONTACT
    }

    #[inline]
    pub fn row(&self, i: usize) -> &SparseRow {
        &self.rows[i]
    }

    /// Makes the rows describe `contacts` (at most [`MAX_CONTACTS`]). Returns `true` when they
    /// already did, i.e. the contact count and every contact's limits are unchanged.
    pub fn update(&mut self, contacts: &[WrenchContact]) -> bool {
        let unchanged = contacts.len() == self.count
            && contacts
                .iter()
                .zip(&self.limits)
                .all(|(c, l)| l.as_ref() == Some(&c.limits));
        if unchanged {
            return true;
        }
        self.limits = [None; MAX_CONTACTS];
        for (k, c) in contacts.iter().enumerate() {
            self.limits[k] = Some(c.limits);
            let (a, b) = contact_constraints(&c.limits);
            for (r, (a_r, b_r)) in a.iter().zip(b).enumerate() {
                let row = &mut self.rows[k * CONSTRAINTS_PER_CONTACT + r];
                *row = SparseRow::ZERO;
                let mut norm2 = 0.0;
                for (j, &v) in a_r.iter().enumerate() {
                    if v != 0.0 {
                        let slot = row.nnz as usize;
                        row.idx[slot] = (6 * k + j) as u8;
                        row.val[slot] = v;
                        row.nnz += 1;
                        norm2 += v * v;
                    }
                }
                row.b = b_r;
                if norm2 > 0.0 {
                    row.inv_norm = 1.0 / norm2.sqrt();
                }
            }
        }
        self.count = contacts.len();
        false
    }

    /// Forgets the stance, so the next [`update`](Self::update) rebuilds.
    pub fn invalidate(&mut self) {
        self.count = 0;
        self.limits = [None; MAX_CONTACTS];
    }
}
