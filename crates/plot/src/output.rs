//! Opening the output image.

use std::fs::File;
use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::error::{PlotError, drawing};
use crate::style;

/// Creates (truncates) `path` so an unwritable location is a [`PlotError::Io`] naming it before
/// any rendering, registers the font, and returns the white root area of a `width` × `height`
/// (pixels) PNG that plotters writes on `present`.
pub(crate) fn png_root(
    path: &Path,
    (width, height): (u32, u32),
) -> Result<DrawingArea<BitMapBackend<'_>, Shift>, PlotError> {
    File::create(path).map_err(|source| PlotError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    style::ensure_font()?;
    let root = BitMapBackend::new(path, (width, height)).into_drawing_area();
    root.fill(&WHITE).map_err(drawing)?;
    Ok(root)
}

/// Writes the image.
pub(crate) fn finish(root: DrawingArea<BitMapBackend<'_>, Shift>) -> Result<(), PlotError> {
    root.present().map_err(drawing)
}
