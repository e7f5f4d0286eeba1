//! Figure legends drawn beside the panels (never over the data). Every entry is laid out to fit
//! its area: rows wrap to the next row, and in a column a label too wide for the area wraps at
//! its commas; [`column_height`] says how tall a column is, so a figure can make room for it.

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::error::{PlotError, drawing};
use crate::info::LegendItem;
use crate::style::{self, INK, LEGEND_SIZE};

/// How an entry is drawn.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Swatch {
    /// A solid line of this colour and width (pixels).
    Line(RGBColor, u32),
    /// A dashed line.
    Dashed(RGBColor, u32),
    /// A dashed line whose four dashes take these colours in turn (a style drawn in several
    /// colours, one per limb or stance).
    DashedMulti([RGBColor; 4], u32),
    /// A solid line split into four pieces of these colours.
    LineMulti([RGBColor; 4], u32),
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
/// Height of one text line in a legend (pixels).
const LINE_H: i32 = 24;
/// Extra space between two entries of a column (pixels).
const ENTRY_GAP: i32 = 6;
/// Space above the first entry of a column (pixels).
const COLUMN_TOP: i32 = 8;

fn draw_swatch<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    swatch: Swatch,
    (x, y): (i32, i32),
) -> Result<(), PlotError> {
    let (x1, xm) = (x + SWATCH_W, x + SWATCH_W / 2);
    let segment = |c: RGBColor, w: u32, a: i32, b: i32| {
        area.draw(&PathElement::new(vec![(a, y), (b, y)], c.stroke_width(w)))
            .map_err(drawing)
    };
    match swatch {
        Swatch::Line(c, w) => segment(c, w, x, x1),
        Swatch::Dashed(c, w) => {
            for k in 0..3 {
                let a = x + k * 14;
                segment(c, w, a, a + 8)?;
            }
            Ok(())
        }
        Swatch::DashedMulti(cs, w) => {
            for (k, c) in cs.iter().enumerate() {
                let a = x + k as i32 * 10;
                segment(*c, w, a, a + 6)?;
            }
            Ok(())
        }
        Swatch::LineMulti(cs, w) => {
            for (k, c) in cs.iter().enumerate() {
                let a = x + k as i32 * 9;
                segment(*c, w, a, a + 9)?;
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

fn label_width(label: &str) -> Result<i32, PlotError> {
    let (w, _) = style::text(LEGEND_SIZE)
        .font
        .box_size(label)
        .map_err(|e| PlotError::Drawing(e.to_string()))?;
    Ok(w as i32)
}

fn item(
    area_base: (i32, i32),
    label: String,
    (x, y): (i32, i32),
    text_w: i32,
    lines: i32,
) -> LegendItem {
    let (bx, by) = (area_base.0 + x, area_base.1 + y);
    LegendItem {
        label,
        bounds: (
            bx,
            by - LINE_H / 2,
            bx + SWATCH_W + GAP + text_w,
            by - LINE_H / 2 + lines * LINE_H - 1,
        ),
        swatch: (bx - 2, by - 10, bx + SWATCH_W + 2, by + 10),
    }
}

/// Draws `entries` in rows centred in `area` (wrapping when a row is full).
pub(crate) fn draw_rows<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    entries: &[Entry],
) -> Result<Vec<LegendItem>, PlotError> {
    let (w, h) = area.dim_in_pixel();
    let base = area.get_base_pixel();
    let text_w = entries
        .iter()
        .map(|e| label_width(&e.label))
        .collect::<Result<Vec<_>, PlotError>>()?;
    let widths: Vec<i32> = text_w
        .iter()
        .map(|tw| SWATCH_W + GAP + tw + SPACING)
        .collect();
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
    let mut items = Vec::with_capacity(entries.len());
    for (r, row) in rows.iter().enumerate() {
        let total: i32 = row.iter().map(|&i| widths[i]).sum::<i32>() - SPACING;
        let mut x = (w as i32 - total) / 2;
        let y = top + r as i32 * row_h;
        for &i in row {
            draw_swatch(area, entries[i].swatch, (x, y))?;
            area.draw_text(&entries[i].label, &style, (x + SWATCH_W + GAP, y))
                .map_err(drawing)?;
            items.push(item(base, entries[i].label.clone(), (x, y), text_w[i], 1));
            x += widths[i];
        }
    }
    Ok(items)
}

/// `label` broken into lines no wider than `max_w` pixels, at ", " where it can (a single part
/// wider than that stays whole).
fn wrap(label: &str, max_w: i32) -> Result<Vec<String>, PlotError> {
    let mut lines: Vec<String> = Vec::new();
    let mut current = String::new();
    let parts: Vec<&str> = label.split(", ").collect();
    for (k, part) in parts.iter().enumerate() {
        let piece = if k + 1 < parts.len() {
            format!("{part},")
        } else {
            (*part).to_string()
        };
        let candidate = if current.is_empty() {
            piece.clone()
        } else {
            format!("{current} {piece}")
        };
        if current.is_empty() || label_width(&candidate)? <= max_w {
            current = candidate;
        } else {
            lines.push(std::mem::replace(&mut current, piece));
        }
    }
    lines.push(current);
    Ok(lines)
}

/// Height (pixels) a column of `lines` text lines in `entries` entries takes.
fn height_of(lines: usize, entries: usize) -> i32 {
    COLUMN_TOP + lines as i32 * LINE_H + entries.saturating_sub(1) as i32 * ENTRY_GAP
}

/// Height (pixels) [`draw_column`] needs for `entries` in an area `width` pixels wide.
pub(crate) fn column_height(width: u32, entries: &[Entry]) -> Result<i32, PlotError> {
    let max_w = width as i32 - 10 - SWATCH_W - GAP - 4;
    let mut lines = 0;
    for e in entries {
        lines += wrap(&e.label, max_w)?.len();
    }
    Ok(height_of(lines, entries.len()))
}

/// Draws `entries` one below the other from the top left of `area`, wrapping labels too wide
/// for it at their commas.
pub(crate) fn draw_column<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    entries: &[Entry],
) -> Result<Vec<LegendItem>, PlotError> {
    let (w, _) = area.dim_in_pixel();
    let base = area.get_base_pixel();
    let max_w = w as i32 - 10 - SWATCH_W - GAP - 4;
    let style = style::text_colored(LEGEND_SIZE, INK).pos(text_anchor());
    let mut y = COLUMN_TOP + LINE_H / 2;
    let mut items = Vec::with_capacity(entries.len());
    for e in entries {
        let lines = wrap(&e.label, max_w)?;
        draw_swatch(area, e.swatch, (10, y))?;
        let mut text_w = 0;
        for (k, line) in lines.iter().enumerate() {
            area.draw_text(line, &style, (10 + SWATCH_W + GAP, y + k as i32 * LINE_H))
                .map_err(drawing)?;
            text_w = text_w.max(label_width(line)?);
        }
        items.push(item(
            base,
            lines.join(" "),
            (10, y),
            text_w,
            lines.len() as i32,
        ));
        y += lines.len() as i32 * LINE_H + ENTRY_GAP;
    }
    Ok(items)
}

fn text_anchor() -> plotters::style::text_anchor::Pos {
    use plotters::style::text_anchor::{HPos, Pos, VPos};
    Pos::new(HPos::Left, VPos::Center)
}
