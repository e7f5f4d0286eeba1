//! Input checks shared by the plots: every series non-empty, finite, one value per sample.

use crate::error::PlotError;

/// Fails with [`PlotError::EmptyData`] when `len == 0`.
pub(crate) fn non_empty(series: &str, len: usize) -> Result<(), PlotError> {
    if len == 0 {
        Err(PlotError::EmptyData {
            series: series.into(),
        })
    } else {
        Ok(())
    }
}

/// Fails with [`PlotError::LengthMismatch`] when `found != expected`.
pub(crate) fn same_len(series: &str, found: usize, expected: usize) -> Result<(), PlotError> {
    if found == expected {
        Ok(())
    } else {
        Err(PlotError::LengthMismatch {
            series: series.into(),
            found,
            expected,
        })
    }
}

/// Fails with [`PlotError::NonFinite`] at the first item holding a NaN or an infinity.
/// A scalar series passes its items as `std::slice::from_ref`.
pub(crate) fn finite<'a>(
    series: &str,
    items: impl IntoIterator<Item = &'a [f64]>,
) -> Result<(), PlotError> {
    match items
        .into_iter()
        .position(|v| v.iter().any(|x| !x.is_finite()))
    {
        Some(index) => Err(PlotError::NonFinite {
            series: series.into(),
            index,
        }),
        None => Ok(()),
    }
}
