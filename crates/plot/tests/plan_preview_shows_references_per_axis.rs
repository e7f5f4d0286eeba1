//! The plan preview of step_over: three panels x, y, z over the whole plan, each holding the
//! VRP, DCM and CoM references of every sample; the axes fit the data (≤ 10 % padding).

mod common;

use common::{assert_data_fill_axes, assert_rich_png, cleanup, keep_sample, step_over, temp_png};

#[test]
fn preview_has_three_panels_that_fit_the_references() {
    let plan = step_over();
    let png = temp_png("step_over_preview.png");
    let info = mcdcm_plot::plan_preview(plan, &png).expect("preview drawn");
    keep_sample(&png);
    assert_rich_png(&png, &info);
    assert_eq!(
        info.panels
            .iter()
            .map(|p| p.name.as_str())
            .collect::<Vec<_>>(),
        ["x", "y", "z"]
    );
    for (axis, p) in info.panels.iter().enumerate() {
        assert_data_fill_axes(p);
        assert_eq!(p.x_axis.min, 0.0);
        assert!(
            (p.x_axis.max - plan.total).abs() < plan.planner.dt,
            "time axis ends at T"
        );
        // The plotted extent is exactly that of the three references on this axis.
        let vals = plan
            .samples
            .iter()
            .flat_map(|s| [s.vrp[axis], s.dcm[axis], s.com[axis]]);
        let (lo, hi) = vals.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
        assert_eq!((p.y_data.min, p.y_data.max), (lo, hi), "panel {}", p.name);
        assert!(
            p.y_label.contains("(m)") && p.x_label.contains("(s)"),
            "units on the axes"
        );
    }
    cleanup(&png);
}
