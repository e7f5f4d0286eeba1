//! The top view: the stance sequence in the x–y plane (paper Fig. 6, seen from above).

use std::path::Path;

use mcdcm_planner::PlanJson;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::error::{PlotError, drawing};
use crate::extent::PAD;
use crate::info::{PanelInfo, PlotInfo, Span};
use crate::legend::{self, Entry, Swatch};
use crate::output;
use crate::scene::Scene;
use crate::style::{
    self, COM, DCM, ENV, GRID_BOLD, INK, LABEL_SIZE, NOTE_SIZE, STANCE, TICK_SIZE, TITLE_SIZE, VRP,
};

/// Width of the plotting area (pixels); its height follows from the data's aspect ratio.
pub const TOP_VIEW_PLOT_WIDTH: u32 = 1000;
/// Bounds of the plotting area's height (pixels): a very flat or very tall scene is padded in
/// the shorter direction instead.
const PLOT_HEIGHT: (f64, f64) = (360.0, 1300.0);
/// Smallest axis range (m).
const MIN_SPAN: f64 = 0.2;
const TITLE_H: u32 = 56;
const X_LABEL_H: u32 = 64;
const Y_LABEL_W: u32 = 96;
const MARGIN: u32 = 16;
const LEGEND_W: u32 = 360;
/// With more support polygons than this the legend names them in one entry.
const SUPPORT_ENTRIES_MAX: usize = 6;

fn limb_order(limb: &str) -> usize {
    style::LIMB_NAMES
        .iter()
        .position(|n| *n == limb)
        .unwrap_or(usize::MAX)
}

fn stance_list(ids: &[usize]) -> String {
    ids.iter()
        .map(|&i| style::stance_label(i))
        .collect::<Vec<_>>()
        .join(", ")
}

/// Draws the top view of `plan` into the PNG file `path`.
///
/// In the x–y plane (m, equal scale on both axes): each contact's CoP rectangle
/// ([`contact_corners`](crate::contact_corners) of the limb's `cop_min`/`cop_max`, projected along z, so a hand on a
/// wall shows as a sliver), filled in its limb's colour and named; the support polygon of each
/// stance (the [`convex_hull`](crate::convex_hull) of its contacts' projected corners), a thin outline in one colour
/// per stance; each stance's VRP; the CoM, DCM and VRP reference paths of `plan.samples`; the
/// swing paths of the end effectors (dashed, from the samples' `ee` during each swing); under
/// them the environment's boxes and spheres of `plan.environment` (outlines seen from above,
/// filled slate grey at 35 %, named; shown up to 0.15 m beyond the rest). The legend lists each
/// support polygon, or all in one entry when there are more than six, and wraps long labels;
/// the image is made tall enough for it. The one panel is named `top_view`.
///
/// # Errors
/// [`PlotError::EmptyData`] without stances or samples, [`PlotError::NonFinite`] naming the
/// series (`stances.contacts`, `stances.vrp`, `samples.com`, …), [`PlotError::Io`] when
/// `path` cannot be created, [`PlotError::UnknownLimb`] when a contact's limb is missing from
/// `plan.robot.limbs`, [`PlotError::Drawing`] from plotters.
pub fn top_view(plan: &PlanJson, path: &Path) -> Result<PlotInfo, PlotError> {
    let scene = Scene::new(plan)?;
    let (xs, ys) = scene.extent();
    let Scene {
        contacts,
        supports,
        vrps,
        com,
        dcm,
        vrp,
        swings,
        objects,
    } = scene;
    let (xa, ya) = (xs.axis(PAD, MIN_SPAN), ys.axis(PAD, MIN_SPAN));

    // Equal aspect: the plotting area takes the data's shape within PLOT_HEIGHT.
    let plot_w = TOP_VIEW_PLOT_WIDTH;
    let plot_h = (plot_w as f64 * ya.len() / xa.len())
        .clamp(PLOT_HEIGHT.0, PLOT_HEIGHT.1)
        .round() as u32;
    let mut entries = vec![
        Entry::new(Swatch::Line(COM, 1), "CoM x_d"),
        Entry::new(Swatch::Line(DCM, 3), "DCM ξ_d"),
        Entry::new(Swatch::Line(VRP, 6), "VRP ν_d"),
        Entry::new(Swatch::Dot(VRP), "stance VRP"),
    ];
    let mut limbs: Vec<&str> = contacts.iter().map(|c| c.1).collect();
    limbs.sort_by_key(|l| limb_order(l));
    limbs.dedup();
    for l in &limbs {
        entries.push(Entry::new(
            Swatch::Fill(style::limb_color(l), 0.3),
            format!("CoP box {l}"),
        ));
    }
    let mut swung: Vec<&str> = swings.iter().map(|s| s.0).collect();
    swung.sort_by_key(|l| limb_order(l));
    swung.dedup();
    for l in swung {
        entries.push(Entry::new(
            Swatch::Dashed(style::limb_color(l), 2),
            format!("swing {l}"),
        ));
    }
    if !objects.is_empty() {
        entries.push(Entry::new(
            Swatch::Fill(ENV, 0.35),
            "environment object (named)",
        ));
    }
    if supports.len() > SUPPORT_ENTRIES_MAX {
        entries.push(Entry::new(
            Swatch::LineMulti([STANCE[0], STANCE[1], STANCE[2], STANCE[3]], 2),
            format!(
                "support polygons of σ1 … σ{}, one colour each",
                plan.stances.len()
            ),
        ));
    } else {
        for (k, s) in supports.iter().enumerate() {
            let c = STANCE[k % STANCE.len()];
            entries.push(Entry::new(
                Swatch::Line(c, 2),
                format!("support {}", stance_list(&s.stances)),
            ));
        }
    }
    style::ensure_font()?;
    let legend_h = legend::column_height(LEGEND_W, &entries)?;
    let size = (
        MARGIN + Y_LABEL_W + plot_w + MARGIN + LEGEND_W,
        (TITLE_H + MARGIN + plot_h + X_LABEL_H + MARGIN)
            .max(TITLE_H + MARGIN + legend_h.max(0) as u32 + MARGIN),
    );
    let root = output::png_root(path, size)?;
    let title = format!(
        "{}: stances from above ({} stances, T = {:.2} s)",
        plan.scenario,
        plan.stances.len(),
        plan.total
    );
    let body = root
        .titled(&title, style::text_colored(TITLE_SIZE, INK))
        .map_err(drawing)?;
    let (chart_area, legend_area) = body.split_horizontally(size.0 - LEGEND_W);
    let builder = |x: Span, y: Span| {
        ChartBuilder::on(&chart_area)
            .margin(MARGIN)
            .margin_right(MARGIN)
            .x_label_area_size(X_LABEL_H)
            .y_label_area_size(Y_LABEL_W)
            .build_cartesian_2d(x.min..x.max, y.min..y.max)
    };
    // Build once to learn the plotting area's exact size, then widen the axis with fewer
    // pixels per metre so both scales agree.
    let (pw, ph) = builder(xa, ya)
        .map_err(drawing)?
        .plotting_area()
        .dim_in_pixel();
    let scale = (pw as f64 / xa.len()).min(ph as f64 / ya.len());
    let widen = |a: Span, px: u32| {
        let (mid, half) = (0.5 * (a.min + a.max), 0.5 * px as f64 / scale);
        Span {
            min: mid - half,
            max: mid + half,
        }
    };
    let (x_axis, y_axis) = (widen(xa, pw), widen(ya, ph));
    let mut chart = builder(x_axis, y_axis).map_err(drawing)?;
    let plot_size = chart.plotting_area().dim_in_pixel();
    let plot_origin = chart.plotting_area().get_base_pixel();
    let (x_fmt, y_fmt) = (
        style::tick_formatter(x_axis, 12),
        style::tick_formatter(y_axis, 12),
    );
    chart
        .configure_mesh()
        .x_desc("x (m)")
        .y_desc("y (m)")
        .label_style(style::text_colored(TICK_SIZE, INK))
        .axis_desc_style(style::text_colored(LABEL_SIZE, INK))
        .bold_line_style(GRID_BOLD.stroke_width(1))
        .light_line_style(TRANSPARENT)
        .axis_style(INK.stroke_width(1))
        .x_labels(12)
        .y_labels(12)
        .x_label_formatter(&x_fmt)
        .y_label_formatter(&y_fmt)
        .draw()
        .map_err(drawing)?;

    let note = style::text_colored(NOTE_SIZE, INK);
    for (name, poly) in &objects {
        let mut ring = poly.clone();
        ring.push(poly[0]);
        chart
            .draw_series(std::iter::once(Polygon::new(
                poly.clone(),
                ENV.mix(0.35).filled(),
            )))
            .map_err(drawing)?;
        chart
            .draw_series(std::iter::once(PathElement::new(ring, ENV.stroke_width(2))))
            .map_err(drawing)?;
        // Name at the outline's top-left corner, inside it.
        let (xmin, ymax) = (
            poly.iter().map(|p| p.0).fold(f64::INFINITY, f64::min),
            poly.iter().map(|p| p.1).fold(f64::NEG_INFINITY, f64::max),
        );
        chart
            .plotting_area()
            .draw(
                &(EmptyElement::at((xmin, ymax))
                    + Text::new(
                        name.to_string(),
                        (4, 4),
                        note.clone().pos(Pos::new(HPos::Left, VPos::Top)),
                    )),
            )
            .map_err(drawing)?;
    }
    for (k, s) in supports.iter().enumerate() {
        let c = STANCE[k % STANCE.len()];
        let mut ring = s.hull.clone();
        ring.extend(s.hull.first().copied());
        chart
            .draw_series(std::iter::once(Polygon::new(
                s.hull.clone(),
                c.mix(0.06).filled(),
            )))
            .map_err(drawing)?;
        chart
            .draw_series(std::iter::once(PathElement::new(ring, c.stroke_width(2))))
            .map_err(drawing)?;
    }
    for (name, limb, rect) in &contacts {
        let c = style::limb_color(limb);
        let mut ring = rect.clone();
        ring.push(rect[0]);
        chart
            .draw_series(std::iter::once(Polygon::new(
                rect.clone(),
                c.mix(0.30).filled(),
            )))
            .map_err(drawing)?;
        chart
            .draw_series(std::iter::once(PathElement::new(ring, c.stroke_width(2))))
            .map_err(drawing)?;
        // Name below the rectangle (above it in the upper half of the view).
        let (xmid, ymin, ymax) = (
            rect.iter().map(|p| p.0).sum::<f64>() / 4.0,
            rect.iter().map(|p| p.1).fold(f64::INFINITY, f64::min),
            rect.iter().map(|p| p.1).fold(f64::NEG_INFINITY, f64::max),
        );
        let above = ymax > 0.5 * (y_axis.min + y_axis.max);
        let (at, pos, dy) = if above {
            ((xmid, ymax), Pos::new(HPos::Center, VPos::Bottom), -6)
        } else {
            ((xmid, ymin), Pos::new(HPos::Center, VPos::Top), 6)
        };
        chart
            .plotting_area()
            .draw(
                &(EmptyElement::at(at)
                    + Text::new(name.to_string(), (0, dy), note.clone().pos(pos))),
            )
            .map_err(drawing)?;
    }
    for (limb, pts) in &swings {
        let st = style::limb_color(limb).stroke_width(2);
        chart
            .draw_series(DashedLineSeries::new(pts.iter().copied(), 9, 6, st))
            .map_err(drawing)?;
    }
    // Nested widths keep all three visible where they run together.
    for (pts, c, w) in [(&vrp, VRP, 6), (&dcm, DCM, 3), (&com, COM, 1)] {
        chart
            .draw_series(LineSeries::new(pts.iter().copied(), c.stroke_width(w)))
            .map_err(drawing)?;
    }
    for (p, ids) in &vrps {
        let label = stance_list(ids);
        let lab = note.clone().pos(Pos::new(HPos::Left, VPos::Center));
        chart
            .plotting_area()
            .draw(
                &(EmptyElement::at(*p)
                    + Circle::new((0, 0), 6, VRP.filled())
                    + Text::new(label, (10, -12), lab)),
            )
            .map_err(drawing)?;
    }

    let legend = legend::draw_column(&legend_area.margin(MARGIN, 0, 0, 0), &entries)?;
    output::finish(root)?;

    Ok(PlotInfo {
        width: size.0,
        height: size.1,
        panels: vec![PanelInfo {
            name: "top_view".into(),
            x_label: "x (m)".into(),
            y_label: "y (m)".into(),
            x_axis,
            y_axis,
            x_data: xs.span(),
            y_data: ys.span(),
            min_span: MIN_SPAN,
            plot_size,
            plot_origin,
        }],
        legend,
    })
}
