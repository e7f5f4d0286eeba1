//! Figure legends drawn beside the panels (never over the data).

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::error::{PlotError, drawing};
use crate::style::{self, INK, LEGEND_SIZE};

/// How an entry is drawn.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Swatch {
    /// A solid line of this colour and width (pixels).
    Line(RGBColor, u32),
    /// A dashed line.
    Dashed(RGBColor, u32),
    /// A filled box with this opacity and a solid edge.
    Fill(RGBColor, f64),
    /// A filled circle.
    Dot(RGBColor),
}

/// One legend entry.
#[derive(Debug, Clone)]
pub(crate) struct Entry {
    pub(crate) swatch: Swatch,
    pub(crate) label: String,
}

impl Entry {
    pub(crate) fn new(swatch: Swatch, label: impl Into<String>) -> Self {
        Self {
            swatch,
            label: label.into(),
        }
    }
}

const SWATCH_W: i32 = 36;
const GAP: i32 = 10;
const SPACING: i32 = 34;

fn draw_swatch<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    swatch: Swatch,
    (x, y): (i32, i32),
) -> Result<(), PlotError> {
    let (x1, xm) = (x + SWATCH_W, x + SWATCH_W / 2);
    match swatch {
        Swatch::Line(c, w) => area
            .draw(&PathElement::new(vec![(x, y), (x1, y)], c.stroke_width(w)))
            .map_err(drawing),
        Swatch::Dashed(c, w) => {
            for k in 0..3 {
                let a = x + k * 14;
                area.draw(&PathElement::new(
                    vec![(a, y), (a + 8, y)],
                    c.stroke_width(w),
                ))
                .map_err(drawing)?;
            }
            Ok(())
        }
        Swatch::Fill(c, alpha) => {
            area.draw(&Rectangle::new(
                [(x, y - 8), (x1, y + 8)],
                c.mix(alpha).filled(),
            ))
            .map_err(drawing)?;
            area.draw(&Rectangle::new(
                [(x, y - 8), (x1, y + 8)],
                c.stroke_width(2),
            ))
            .map_err(drawing)
        }
        Swatch::Dot(c) => area
            .draw(&Circle::new((xm, y), 6, c.filled()))
            .map_err(drawing),
    }
}

fn label_width<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    label: &str,
) -> Result<i32, PlotError> {
    let (w, _) = area
        .estimate_text_size(label, &style::text(LEGEND_SIZE))
        .map_err(drawing)?;
    Ok(w as i32)
}

/// Draws `entries` in rows centred in `area` (wrapping when a row is full).
pub(crate) fn draw_rows<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    entries: &[Entry],
) -> Result<(), PlotError> {
    let (w, h) = area.dim_in_pixel();
    let widths = entries
        .iter()
        .map(|e| Ok(SWATCH_W + GAP + label_width(area, &e.label)? + SPACING))
        .collect::<Result<Vec<_>, PlotError>>()?;
    let mut rows: Vec<Vec<usize>> = vec![vec![]];
    let mut used = 0;
    for (i, &ew) in widths.iter().enumerate() {
        if used + ew > w as i32 && !rows.last().is_some_and(Vec::is_empty) {
            rows.push(vec![]);
            used = 0;
        }
        rows.last_mut().expect("one row").push(i);
        used += ew;
    }
    let row_h = 30;
    let top = (h as i32 - row_h * rows.len() as i32) / 2 + row_h / 2;
    let style = style::text_colored(LEGEND_SIZE, INK).pos(text_anchor());
    for (r, row) in rows.iter().enumerate() {
        let total: i32 = row.iter().map(|&i| widths[i]).sum::<i32>() - SPACING;
        let mut x = (w as i32 - total) / 2;
        let y = top + r as i32 * row_h;
        for &i in row {
            draw_swatch(area, entries[i].swatch, (x, y))?;
            area.draw_text(&entries[i].label, &style, (x + SWATCH_W + GAP, y))
                .map_err(drawing)?;
            x += widths[i];
        }
    }
    Ok(())
}

/// Draws `entries` one per line from the top left of `area`.
pub(crate) fn draw_column<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    entries: &[Entry],
) -> Result<(), PlotError> {
    let style = style::text_colored(LEGEND_SIZE, INK).pos(text_anchor());
    let mut y = 20;
    for e in entries {
        draw_swatch(area, e.swatch, (10, y))?;
        area.draw_text(&e.label, &style, (10 + SWATCH_W + GAP, y))
            .map_err(drawing)?;
        y += 30;
    }
    Ok(())
}

fn text_anchor() -> plotters::style::text_anchor::Pos {
    use plotters::style::text_anchor::{HPos, Pos, VPos};
    Pos::new(HPos::Left, VPos::Center)
}
