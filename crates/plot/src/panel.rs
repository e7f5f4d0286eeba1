//! One time-series panel: stance bands in the background, transition lines, traces and filled
//! bands over a shared time axis. Used by [`crate::plan_preview`] and [`crate::tracking`].

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::error::{PlotError, drawing};
use crate::extent::{Extent, PAD};
use crate::info::{PanelInfo, Span};
use crate::style::{self, GRID_BOLD, INK, LABEL_SIZE, NOTE_SIZE, STANCE_BG, TICK_SIZE};

/// A line over time.
pub(crate) struct Trace {
    /// (t (s), value) pairs.
    pub(crate) points: Vec<(f64, f64)>,
    pub(crate) color: RGBColor,
    /// Stroke width (pixels).
    pub(crate) width: u32,
    pub(crate) dashed: bool,
}

/// A filled band between two curves over the same times.
pub(crate) struct Band {
    /// Times (s).
    pub(crate) t: Vec<f64>,
    pub(crate) lo: Vec<f64>,
    pub(crate) hi: Vec<f64>,
    pub(crate) color: RGBColor,
}

/// A vertical line across a panel at an instant (a fall, a failure).
pub(crate) struct Marker {
    /// Time (s).
    pub(crate) t: f64,
    pub(crate) color: RGBColor,
}

/// The stance intervals `[start, end)` (s) and the transition times between them (s).
pub(crate) struct Stances {
    pub(crate) intervals: Vec<(f64, f64)>,
    pub(crate) transitions: Vec<f64>,
}

impl Stances {
    /// Stances starting at `starts` (s), the last one ending at `end` (s).
    pub(crate) fn from_starts(starts: &[f64], end: f64) -> Self {
        let intervals = starts
            .iter()
            .enumerate()
            .map(|(i, &a)| (a, starts.get(i + 1).copied().unwrap_or(end)))
            .collect();
        Self {
            intervals,
            transitions: starts.iter().skip(1).copied().collect(),
        }
    }
}

/// What a panel shows.
pub(crate) struct Panel {
    pub(crate) name: String,
    pub(crate) y_label: String,
    /// Whether to write the time axis description under this panel.
    pub(crate) time_label: bool,
    /// Whether to write σ1, σ2, … in the stance bands.
    pub(crate) stance_labels: bool,
    /// Smallest vertical range (y unit).
    pub(crate) min_span: f64,
    pub(crate) traces: Vec<Trace>,
    pub(crate) bands: Vec<Band>,
    /// Vertical lines drawn over everything else.
    pub(crate) markers: Vec<Marker>,
}

pub(crate) const TIME_LABEL: &str = "time t (s)";
const X_LABELS: usize = 14;
const Y_LABELS: usize = 6;
/// Width of a marker line (pixels).
pub(crate) const MARKER_WIDTH: u32 = 3;

/// Draws `panel` into `area` over the time axis `t_axis` (s).
pub(crate) fn draw<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    panel: &Panel,
    stances: &Stances,
    t_axis: Span,
) -> Result<PanelInfo, PlotError> {
    let (mut xs, mut ys) = (Extent::new(), Extent::new());
    for tr in &panel.traces {
        xs.add_all(tr.points.iter().map(|p| p.0));
        ys.add_all(tr.points.iter().map(|p| p.1));
    }
    for b in &panel.bands {
        xs.add_all(b.t.iter().copied());
        ys.add_all(b.lo.iter().chain(&b.hi).copied());
    }
    let y_axis = ys.axis(PAD, panel.min_span);

    let mut chart = ChartBuilder::on(area)
        .margin_top(if panel.stance_labels { 30 } else { 8 })
        .margin_bottom(4)
        .margin_left(6)
        .margin_right(24)
        .x_label_area_size(if panel.time_label { 58 } else { 32 })
        .y_label_area_size(96)
        .build_cartesian_2d(t_axis.min..t_axis.max, y_axis.min..y_axis.max)
        .map_err(drawing)?;

    chart
        .draw_series(stances.intervals.iter().enumerate().map(|(i, &(a, b))| {
            Rectangle::new(
                [(a, y_axis.min), (b, y_axis.max)],
                STANCE_BG[i % 2].filled(),
            )
        }))
        .map_err(drawing)?;

    let x_fmt = style::tick_formatter(t_axis, X_LABELS);
    let y_fmt = style::tick_formatter(y_axis, Y_LABELS);
    let mut mesh = chart.configure_mesh();
    mesh.y_desc(panel.y_label.as_str())
        .label_style(style::text_colored(TICK_SIZE, INK))
        .axis_desc_style(style::text_colored(LABEL_SIZE, INK))
        .bold_line_style(GRID_BOLD.stroke_width(1))
        .light_line_style(TRANSPARENT)
        .axis_style(INK.stroke_width(1))
        .x_labels(X_LABELS)
        .y_labels(Y_LABELS)
        .x_label_formatter(&x_fmt)
        .y_label_formatter(&y_fmt);
    if panel.time_label {
        mesh.x_desc(TIME_LABEL);
    }
    mesh.draw().map_err(drawing)?;

    chart
        .draw_series(stances.transitions.iter().map(|&t| {
            PathElement::new(
                vec![(t, y_axis.min), (t, y_axis.max)],
                style::TRANSITION.stroke_width(1),
            )
        }))
        .map_err(drawing)?;

    for b in &panel.bands {
        let outline: Vec<(f64, f64)> =
            b.t.iter()
                .zip(&b.lo)
                .map(|(&t, &v)| (t, v))
                .chain(b.t.iter().zip(&b.hi).rev().map(|(&t, &v)| (t, v)))
                .collect();
        chart
            .draw_series(std::iter::once(Polygon::new(
                outline,
                b.color.mix(0.30).filled(),
            )))
            .map_err(drawing)?;
        for edge in [&b.lo, &b.hi] {
            let pts = b.t.iter().copied().zip(edge.iter().copied());
            chart
                .draw_series(LineSeries::new(pts, b.color.stroke_width(1)))
                .map_err(drawing)?;
        }
    }
    for tr in &panel.traces {
        let st = tr.color.stroke_width(tr.width);
        if tr.dashed {
            chart
                .draw_series(DashedLineSeries::new(tr.points.iter().copied(), 10, 6, st))
                .map_err(drawing)?;
        } else {
            chart
                .draw_series(LineSeries::new(tr.points.iter().copied(), st))
                .map_err(drawing)?;
        }
    }

    for m in &panel.markers {
        chart
            .draw_series(std::iter::once(PathElement::new(
                vec![(m.t, y_axis.min), (m.t, y_axis.max)],
                m.color.stroke_width(MARKER_WIDTH),
            )))
            .map_err(drawing)?;
    }

    // Stance names above their bands, where a band is wide enough to hold one.
    let plot = chart.plotting_area();
    if panel.stance_labels {
        let note = style::text_colored(NOTE_SIZE, INK).pos(Pos::new(HPos::Center, VPos::Bottom));
        let base = area.get_base_pixel();
        for (i, &(a, b)) in stances.intervals.iter().enumerate() {
            let (pa, pb) = (
                plot.map_coordinate(&(a, y_axis.max)),
                plot.map_coordinate(&(b, y_axis.max)),
            );
            if pb.0 - pa.0 >= 24 {
                let at = ((pa.0 + pb.0) / 2 - base.0, pa.1 - base.1 - 5);
                area.draw_text(&style::stance_label(i), &note, at)
                    .map_err(drawing)?;
            }
        }
    }
    Ok(PanelInfo {
        name: panel.name.clone(),
        x_label: TIME_LABEL.into(),
        y_label: panel.y_label.clone(),
        x_axis: t_axis,
        y_axis,
        x_data: xs.span(),
        y_data: ys.span(),
        min_span: panel.min_span,
        plot_size: plot.dim_in_pixel(),
        plot_origin: plot.get_base_pixel(),
    })
}
