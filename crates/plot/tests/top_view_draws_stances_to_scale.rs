//! The top view of step_over: one x–y panel at equal scale (a metre is as many pixels in x
//! as in y, to one pixel) holding every contact rectangle, support polygon and path; the
//! axes fit the data (≤ 10 % padding).

mod common;

use common::{assert_data_fill_axes, assert_rich_png, cleanup, keep_sample, step_over, temp_png};

#[test]
fn top_view_is_equal_aspect_and_fits_the_scene() {
    let plan = step_over();
    let png = temp_png("step_over_top_view.png");
    let info = mcdcm_plot::top_view(plan, &png).expect("top view drawn");
    keep_sample(&png);
    assert_rich_png(&png, &info);
    let p = info.panel("top_view").expect("one panel");
    assert_data_fill_axes(p);
    let (w, h) = p.plot_size;
    let (mx, my) = (w as f64 / p.x_axis.len(), h as f64 / p.y_axis.len());
    assert!(
        (mx - my).abs() * p.x_axis.len().max(p.y_axis.len()) < 1.5,
        "{mx} px/m in x, {my} px/m in y"
    );

    // Every contact corner is inside the data extent: the front foot's toe (x = 0.55 + 0.11 m)
    // bounds the scene in x; in y the table, shown up to 0.15 m beyond the hand's outer edge
    // (y = 0.45 + 0.025 m), and the sphere (y down to −0.113 − 0.15 m) bound it.
    assert!((p.x_data.max - 0.66).abs() < 1e-9, "x_data {:?}", p.x_data);
    assert!((p.y_data.max - 0.625).abs() < 1e-9, "y_data {:?}", p.y_data);
    assert!((p.y_data.min + 0.263).abs() < 1e-3, "y_data {:?}", p.y_data);
    for st in &plan.stances {
        for c in &st.contacts {
            let limb = &plan.robot.limbs[&c.limb];
            for q in mcdcm_plot::contact_corners(c, limb) {
                assert!(
                    p.x_data.min <= q[0]
                        && q[0] <= p.x_data.max
                        && p.y_data.min <= q[1]
                        && q[1] <= p.y_data.max
                );
            }
        }
    }
    cleanup(&png);
}

#[test]
fn wall_contacts_are_drawn_as_their_projected_footprint() {
    // wall_lean puts a hand on a vertical wall: its CoP box projects to a segment, which must
    // still be inside the drawn scene.
    let file =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/wall_lean.yaml");
    let scenario = mcdcm_planner::load_scenario(&file).expect("wall_lean.yaml loads");
    let outcome = mcdcm_planner::plan(
        &scenario,
        &mcdcm_planner::PlanOptions::default(),
        &mut |_| {},
    );
    let plan = outcome.to_json(&scenario);
    let png = temp_png("wall_lean_top_view.png");
    let info = mcdcm_plot::top_view(&plan, &png).expect("top view drawn");
    keep_sample(&png);
    assert_rich_png(&png, &info);
    let p = &info.panels[0];
    assert_data_fill_axes(p);
    let walls: Vec<_> = plan
        .stances
        .iter()
        .flat_map(|s| &s.contacts)
        .filter(|c| c.rotation[8].abs() < 0.9)
        .collect();
    assert!(
        !walls.is_empty(),
        "wall_lean has a contact with a non-vertical normal"
    );
    for c in walls {
        for q in mcdcm_plot::contact_corners(c, &plan.robot.limbs[&c.limb]) {
            assert!(
                p.x_data.min <= q[0]
                    && q[0] <= p.x_data.max
                    && p.y_data.min <= q[1]
                    && q[1] <= p.y_data.max
            );
        }
    }
    cleanup(&png);
}
