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

/// Draws the plan preview of `plan` into the PNG file `path`.
///
/// Three stacked panels, x, y and z (m) over time t (s), each with the VRP ν_d, DCM ξ_d and
/// CoM x_d references of `plan.samples`; the stances σ1…σN as alternating background bands
/// (stance i is active on `[t_{i−1}, t_i)` of `plan.transitions`), a vertical line at each
/// transition, and one legend for the figure. An infeasible plan's first failure
/// (`plan.failure`) is a red vertical line at its time in every panel, named in the legend.
/// The panels are named `x`, `y` and `z` in the
/// returned [`PlotInfo`].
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
    let legend = legend::draw_rows(&legend_area, &entries)?;

    let areas = panels_area.split_evenly((3, 1));
    let mut panels = Vec::with_capacity(3);
    for (axis, area) in areas.iter().enumerate() {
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
            time_label: axis == 2,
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
    output::finish(root)?;
    Ok(PlotInfo {
        width: PREVIEW_SIZE.0,
        height: PREVIEW_SIZE.1,
        panels,
        legend,
    })
}
