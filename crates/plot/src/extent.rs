//! Data extents and the axis ranges fitted to them.

use crate::info::Span;

/// Fraction of the data span added at each end of a value axis.
pub(crate) const PAD: f64 = 0.05;

/// The running min/max of the values added so far.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Extent {
    min: f64,
    max: f64,
}

impl Extent {
    pub(crate) fn new() -> Self {
        Self {
            min: f64::INFINITY,
            max: f64::NEG_INFINITY,
        }
    }

    pub(crate) fn add(&mut self, v: f64) {
        self.min = self.min.min(v);
        self.max = self.max.max(v);
    }

    pub(crate) fn add_all(&mut self, vs: impl IntoIterator<Item = f64>) {
        vs.into_iter().for_each(|v| self.add(v));
    }

    pub(crate) fn is_empty(&self) -> bool {
        self.min > self.max
    }

    /// The extent itself (`[0, 0]` if nothing was added).
    pub(crate) fn span(&self) -> Span {
        if self.is_empty() {
            Span { min: 0.0, max: 0.0 }
        } else {
            Span {
                min: self.min,
                max: self.max,
            }
        }
    }

    /// The extent widened by `pad` × its length at each end, or `min_span` wide about its
    /// midpoint when it is shorter than `min_span`.
    pub(crate) fn axis(&self, pad: f64, min_span: f64) -> Span {
        let s = self.span();
        let len = s.len();
        if len < min_span {
            let mid = 0.5 * (s.min + s.max);
            Span {
                min: mid - 0.5 * min_span,
                max: mid + 0.5 * min_span,
            }
        } else {
            Span {
                min: s.min - pad * len,
                max: s.max + pad * len,
            }
        }
    }
}
