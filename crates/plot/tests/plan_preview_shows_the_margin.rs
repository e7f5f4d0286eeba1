//! A plan file with per-sample margins (as `mcdcm plan` writes it) gets a fourth preview panel,
//! `margin`, holding h_k over the whole plan and the planner's margin as a line; a plan file
//! without them keeps the three position panels.

mod common;

use common::{assert_rich_png, cleanup, temp_png};
use mcdcm_planner::PlanOptions;

#[test]
fn preview_shows_the_per_sample_margin_and_the_planned_one() {
    let file =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/wall_lean.yaml");
    let scenario = mcdcm_planner::load_scenario(&file).expect("wall_lean.yaml loads");
    let outcome = mcdcm_planner::plan_with_margins(&scenario, &PlanOptions::default(), &mut |_| {});
    let plan = outcome.to_json(&scenario);
    assert!(plan.samples.iter().all(|s| s.margin.is_some()));
    let png = temp_png("wall_lean_margin_preview.png");
    let info = mcdcm_plot::plan_preview(&plan, &png).expect("preview drawn");
    assert_rich_png(&png, &info);
    let names: Vec<&str> = info.panels.iter().map(|p| p.name.as_str()).collect();
    assert_eq!(names, ["x", "y", "z", "margin"]);
    let p = &info.panels[3];
    let margins = plan.samples.iter().map(|s| s.margin.unwrap());
    let lo = margins.clone().fold(f64::INFINITY, f64::min);
    let hi = margins.fold(f64::NEG_INFINITY, f64::max);
    let m = plan.planner.margin;
    assert!(m > 0.0);
    assert_eq!((p.y_data.min, p.y_data.max), (lo.min(m), hi.max(m)));
    assert!(p.y_label.contains("(m)") && p.x_label.contains("(s)"));
    assert_eq!(plan.min_margin, Some(lo));
    cleanup(&png);

    // Without margins: the three position panels.
    let mut bare = plan.clone();
    for s in &mut bare.samples {
        s.margin = None;
    }
    let png = temp_png("wall_lean_bare_preview.png");
    let info = mcdcm_plot::plan_preview(&bare, &png).expect("preview drawn");
    assert_eq!(info.panels.len(), 3);
    cleanup(&png);
}
