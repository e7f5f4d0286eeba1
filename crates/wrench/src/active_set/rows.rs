//! The constraint rows `a_iᵀ w ≤ b_i` of a stance, stored by their nonzeros.
//!
//! [`contact_constraints`] gives each contact 12 dense rows over its own 6-vector; every row
//! touches at most two entries (f_z and one other). Storing the two turns a row product into two
//! multiply-adds without branches and `J̃ᵀ a_i` into two loads per column. Should a future row
//! have more nonzeros, [`ConstraintRows::update`] reports the stance as unsupported and the
//! solver fails loudly rather than computing with a wrong row.

use crate::problem::{
    CONSTRAINTS_PER_CONTACT, ContactLimits, MAX_CONTACTS, WrenchContact, contact_constraints,
};

/// Most QP variables: 6 per contact.
pub(super) const N_MAX: usize = 6 * MAX_CONTACTS;
/// Most inequality rows: 12 per contact.
pub(super) const M_MAX: usize = CONSTRAINTS_PER_CONTACT * MAX_CONTACTS;

/// One inequality `a_iᵀ w ≤ b_i` of the stacked wrench `w` (N, N·m), stored as its two
/// nonzeros `a_i = c₀ e_{i₀} + c₁ e_{i₁}` (a row with a single nonzero has `c₁ = 0`).
#[derive(Debug, Clone, Copy)]
pub(super) struct SparseRow {
    /// Indices into the stacked wrench of the two entries.
    idx: [usize; 2],
    /// The coefficients (−, or m for the CoP rows).
    val: [f64; 2],
    /// Right-hand side `b_i` (N or N·m).
    pub b: f64,
    /// `1 / |a_i|`, to rank violations by distance rather than by residual (1 for a zero row).
    pub inv_norm: f64,
}

impl SparseRow {
    const ZERO: Self = Self {
        idx: [0; 2],
        val: [0.0; 2],
        b: 0.0,
        inv_norm: 1.0,
    };

    /// The entries `(index, coefficient)` of `a_i` (the second may have coefficient 0).
    #[inline]
    pub fn entries(&self) -> [(usize, f64); 2] {
        [(self.idx[0], self.val[0]), (self.idx[1], self.val[1])]
    }

    /// `aᵀ v` for any column-like slice indexed by the stacked wrench.
    #[inline]
    pub fn dot_slice(&self, v: &[f64]) -> f64 {
        self.val[0] * v[self.idx[0]] + self.val[1] * v[self.idx[1]]
    }

    /// `a_iᵀ x`.
    #[inline]
    pub fn dot(&self, x: &[f64; N_MAX]) -> f64 {
        self.dot_slice(x)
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
    /// Whether every row has at most two nonzeros.
    supported: bool,
    /// The largest |b_i| of the rows.
    max_abs_b: f64,
}

impl ConstraintRows {
    pub fn new() -> Self {
        Self {
            rows: [SparseRow::ZERO; M_MAX],
            count: 0,
            limits: [None; MAX_CONTACTS],
            supported: true,
            max_abs_b: 0.0,
        }
    }

    /// The largest |b_i| of the rows (N or N·m).
    #[inline]
    pub fn max_abs_b(&self) -> f64 {
        self.max_abs_b
    }

    /// Whether the rows fit the two-nonzero storage (always, for today's
    /// [`contact_constraints`]).
    #[inline]
    pub fn supported(&self) -> bool {
        self.supported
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

    /// Whether the rows describe `contacts`: the same contact count and limits.
    pub fn matches(&self, contacts: &[WrenchContact]) -> bool {
        contacts.len() == self.count
            && contacts
                .iter()
                .zip(&self.limits)
                .all(|(c, l)| l.as_ref() == Some(&c.limits))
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
        self.supported = true;
        for (k, c) in contacts.iter().enumerate() {
            self.limits[k] = Some(c.limits);
            let (a, b) = contact_constraints(&c.limits);
            for (r, (a_r, b_r)) in a.iter().zip(b).enumerate() {
                let row = &mut self.rows[k * CONSTRAINTS_PER_CONTACT + r];
                *row = SparseRow::ZERO;
                let mut nnz = 0;
                let mut norm2 = 0.0;
                for (j, &v) in a_r.iter().enumerate() {
                    if v != 0.0 {
                        if nnz == 2 {
                            self.supported = false;
                            break;
                        }
                        row.idx[nnz] = 6 * k + j;
                        row.val[nnz] = v;
                        nnz += 1;
                        norm2 += v * v;
                    }
                }
                if nnz == 1 {
                    row.idx[1] = row.idx[0];
                }
                row.b = b_r;
                if norm2 > 0.0 {
                    row.inv_norm = 1.0 / norm2.sqrt();
                }
            }
        }
        self.count = contacts.len();
        self.max_abs_b = (0..self.len())
            .map(|i| self.rows[i].b.abs())
            .fold(0.0, f64::max);
        false
    }

    /// Forgets the stance, so the next [`update`](Self::update) rebuilds.
    pub fn invalidate(&mut self) {
        self.count = 0;
        self.limits = [None; MAX_CONTACTS];
    }
}
