//! The plan preview: VRP, DCM and CoM references per axis over time (paper Figs. 4 and 6).

use std::path::Path;

use mcdcm_planner::PlanJson;

use crate::error::PlotError;
use crate::info::{PlotInfo, Span};
use crate::legend::{self, Entry, Swatch};
use crate::output;
use crate::panel::{self, MARKER_WIDTH, Marker, Panel, Stances, Trace};
use crate::style::{self, COM, DCM, FAILURE, INK, STANCE_BG, TITLE_SIZE, TRANSITION, VRP};
use crate::validate;

/// Image size (pixels).
pub const PREVIEW_SIZE: (u32, u32) = (1500, 1150);

/// Smallest vertical axis range of a position panel (m).
pub const POSITION_MIN_SPAN: f64 = 0.02;

/// Smallest vertical axis range of the margin panel (m).
pub const MARGIN_MIN_SPAN: f64 = 0.01;

/// Colour of the per-sample margin (bluish green, Okabe-Ito).
const MARGIN: plotters::style::RGBColor = plotters::style::RGBColor(0x00, 0x9E, 0x73);

/// Draws the plan preview of `plan` into the PNG file `path`.
///
/// Three stacked panels, x, y and z (m) over time t (s), each with the VRP ν_d, DCM ξ_d and
/// CoM x_d references of `plan.samples`; the stances σ1…σN as alternating background bands
/// (stance i is active on `[t_{i−1}, t_i)` of `plan.transitions`), a vertical line at each
/// transition, and one legend for the figure. An infeasible plan's first failure
/// (`plan.failure`) is a red vertical line at its time in every panel, named in the legend.
/// When every sample carries its margin h_k (a plan file written by `mcdcm plan`), a fourth
/// panel `margin` shows h_k (m) over time with the planner's `margin` as a dashed line
/// (`crates/planner/src/margin.rs`).
/// The panels are named `x`, `y`, `z` (and `margin`) in the returned [`PlotInfo`].
///
/// # Errors
/// [`PlotError::EmptyData`] without samples, [`PlotError::NonFinite`] naming the series
/// (`samples.t`, `samples.vrp`, `samples.dcm`, `samples.com`, `transitions`) and the index,
/// [`PlotError::Io`] when `path` cannot be created, [`PlotError::Drawing`] from plotters.
pub fn plan_preview(plan: &PlanJson, path: &Path) -> Result<PlotInfo, PlotError> {
    let s = &plan.samples;
    validate::non_empty("samples", s.len())?;
    validate::finite("samples.t", s.iter().map(|x| std::slice::from_ref(&x.t)))?;
    validate::finite("samples.vrp", s.iter().map(|x| &x.vrp[..]))?;
    validate::finite("samples.dcm", s.iter().map(|x| &x.dcm[..]))?;
    validate::finite("samples.com", s.iter().map(|x| &x.com[..]))?;
    validate::finite(
        "transitions",
        plan.transitions.iter().map(std::slice::from_ref),
    )?;

    let t_axis = Span {
        min: s[0].t,
        max: s[s.len() - 1].t,
    };
    let starts: Vec<f64> = std::iter::once(t_axis.min)
        .chain(plan.transitions.iter().copied())
        .collect();
    let stances = Stances::from_starts(&starts, t_axis.max);

    let root = output::png_root(path, PREVIEW_SIZE)?;
    let title = format!(
        "{}: VRP, DCM and CoM references ({} stances, T = {:.2} s{})",
        plan.scenario,
        plan.stances.len(),
        plan.total,
        if plan.feasible { "" } else { ", infeasible" }
    );
    let body = root
        .titled(&title, style::text_colored(TITLE_SIZE, INK))
        .map_err(crate::error::drawing)?;
    let failure = plan.failure.as_ref().filter(|f| f.time.is_finite());
    let (legend_area, panels_area) = body.split_vertically(if failure.is_some() { 74 } else { 44 });
    let mut entries = vec![
        Entry::new(Swatch::Line(VRP, 2), "VRP ν_d"),
        Entry::new(Swatch::Line(DCM, 2), "DCM ξ_d"),
        Entry::new(Swatch::Line(COM, 2), "CoM x_d"),
        Entry::new(Swatch::Line(TRANSITION, 1), "transition"),
        Entry::new(Swatch::Fill(STANCE_BG[1], 1.0), "stances σ1, σ2, …"),
    ];
    if let Some(f) = failure {
        entries.push(Entry::new(
            Swatch::Line(FAILURE, MARKER_WIDTH),
            format!(
                "failure at t = {:.3} s in {}: {}",
                f.time,
                style::stance_label(f.stance),
                f.constraint
            ),
        ));
    }
    let margins: Option<Vec<(f64, f64)>> = s.iter().map(|x| x.margin.map(|h| (x.t, h))).collect();
    let margins = margins.filter(|m| m.iter().all(|p| p.1.is_finite()));
    if margins.is_some() {
        entries.push(Entry::new(
            Swatch::Line(MARGIN, 2),
            "per-sample margin h_k (corner criterion)",
        ));
        entries.push(Entry::new(
            Swatch::Line(INK, 1),
            format!(
                "planned margin {:.1} mm (dashed)",
                1e3 * plan.planner.margin
            ),
        ));
    }
    let legend = legend::draw_rows(&legend_area, &entries)?;

    let n_panels = if margins.is_some() { 4 } else { 3 };
    let areas = panels_area.split_evenly((n_panels, 1));
    let mut panels = Vec::with_capacity(n_panels);
    for (axis, area) in areas.iter().enumerate().take(3) {
        let name = ["x", "y", "z"][axis];
        let trace = |get: fn(&mcdcm_planner::plan_json::SampleJson) -> [f64; 3], color| Trace {
            points: s.iter().map(|x| (x.t, get(x)[axis])).collect(),
            color,
            width: 2,
            dashed: false,
        };
        let panel = Panel {
            name: name.into(),
            y_label: format!("{name} (m)"),
            time_label: axis == n_panels - 1,
            stance_labels: axis == 0,
            min_span: POSITION_MIN_SPAN,
            traces: vec![
                trace(|x| x.vrp, VRP),
                trace(|x| x.dcm, DCM),
                trace(|x| x.com, COM),
            ],
            bands: vec![],
            markers: failure
                .map(|f| Marker {
                    t: f.time.clamp(t_axis.min, t_axis.max),
                    color: FAILURE,
                })
                .into_iter()
                .collect(),
        };
        panels.push(panel::draw(area, &panel, &stances, t_axis)?);
    }
    if let (Some(points), Some(area)) = (margins, areas.get(3)) {
        let planned = plan.planner.margin;
        let panel = Panel {
            name: "margin".into(),
            y_label: "margin h_k (m)".into(),
            time_label: true,
            stance_labels: false,
            min_span: MARGIN_MIN_SPAN,
            traces: vec![
                Trace {
                    points,
                    color: MARGIN,
                    width: 2,
                    dashed: false,
                },
                Trace {
                    points: vec![(t_axis.min, planned), (t_axis.max, planned)],
                    color: INK,
                    width: 1,
                    dashed: true,
                },
            ],
            bands: vec![],
            markers: failure
                .map(|f| Marker {
                    t: f.time.clamp(t_axis.min, t_axis.max),
                    color: FAILURE,
                })
                .into_iter()
                .collect(),
        };
        panels.push(panel::draw(area, &panel, &stances, t_axis)?);
    }
    output::finish(root)?;
    Ok(PlotInfo {
        width: PREVIEW_SIZE.0,
        height: PREVIEW_SIZE.1,
        panels,
        legend,
    })
}
