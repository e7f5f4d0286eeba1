//! What the plots must show besides the signals: step_over's sphere and table in its top view
//! (their outline colour inside their own pixel region and nowhere else), a legend that fits
//! the image however many stances there are (entries grouped or wrapped), a red line at the
//! fall of a run and at the failure of an infeasible plan (and no red without them), and
//! legend swatches that look like what the panels draw (f_z,max in the limb colours, the
//! reference black).

mod common;

use common::{cleanup, keep_sample, step_over, temp_png};
use mcdcm_planner::plan_json::{EnvObjectJson, FailureJson};
use mcdcm_plot::{ENVIRONMENT_RGB, FAILURE_RGB, LIMBS, PlotInfo, TrackingData};

type Image = image::RgbImage;

fn load(png: &std::path::Path) -> Image {
    image::open(png).expect("png decodes").to_rgb8()
}

/// Pixels of colour `c` in the inclusive box (x0, y0, x1, y1), clipped to the image.
fn count(img: &Image, c: [u8; 3], (x0, y0, x1, y1): (i32, i32, i32, i32)) -> usize {
    let (w, h) = (img.width() as i32, img.height() as i32);
    let mut n = 0;
    for y in y0.max(0)..=y1.min(h - 1) {
        for x in x0.max(0)..=x1.min(w - 1) {
            if img.get_pixel(x as u32, y as u32).0 == c {
                n += 1;
            }
        }
    }
    n
}

fn inside(b: (i32, i32, i32, i32), p: (i32, i32)) -> bool {
    p.0 >= b.0 && p.0 <= b.2 && p.1 >= b.1 && p.1 <= b.3
}

fn assert_legend_fits(info: &PlotInfo) {
    assert!(!info.legend.is_empty(), "a legend is drawn");
    for item in &info.legend {
        let (x0, y0, x1, y1) = item.bounds;
        assert!(
            x0 >= 0 && y0 >= 0 && x1 < info.width as i32 && y1 < info.height as i32,
            "legend entry {:?} at {:?} outside the {}×{} image",
            item.label,
            item.bounds,
            info.width,
            info.height
        );
    }
    for (i, a) in info.legend.iter().enumerate() {
        for b in &info.legend[i + 1..] {
            let overlap = a.bounds.0 <= b.bounds.2
                && b.bounds.0 <= a.bounds.2
                && a.bounds.1 <= b.bounds.3
                && b.bounds.1 <= a.bounds.3;
            assert!(
                !overlap,
                "legend entries {:?} and {:?} overlap",
                a.label, b.label
            );
        }
    }
}

#[test]
fn top_view_draws_the_sphere_and_the_table_of_step_over() {
    let plan = step_over();
    let objects: Vec<&EnvObjectJson> = plan
        .environment
        .iter()
        .filter(|o| !matches!(o, EnvObjectJson::Ground { .. }))
        .collect();
    assert!(
        objects
            .iter()
            .any(|o| matches!(o, EnvObjectJson::Sphere { .. }))
            && objects
                .iter()
                .any(|o| matches!(o, EnvObjectJson::Box { .. })),
        "the plan file carries step_over's sphere and table: {:?}",
        plan.environment
    );
    let png = temp_png("step_over_env_top_view.png");
    let info = mcdcm_plot::top_view(plan, &png).expect("top view drawn");
    keep_sample(&png);
    let img = load(&png);
    let panel = info.panel("top_view").expect("top_view");
    // Each object's pixel box (x-y extent seen from above, 3 px of slack).
    let boxes: Vec<(i32, i32, i32, i32)> = objects
        .iter()
        .map(|o| {
            let (lo, hi) = match o {
                EnvObjectJson::Sphere { center, radius, .. } => (
                    [center[0] - radius, center[1] - radius],
                    [center[0] + radius, center[1] + radius],
                ),
                EnvObjectJson::Box { center, size, .. } => {
                    // step_over's table is axis-aligned.
                    (
                        [center[0] - size[0] / 2.0, center[1] - size[1] / 2.0],
                        [center[0] + size[0] / 2.0, center[1] + size[1] / 2.0],
                    )
                }
                EnvObjectJson::Ground { .. } => unreachable!(),
            };
            let a = panel.pixel(lo[0].max(panel.x_axis.min), hi[1].min(panel.y_axis.max));
            let b = panel.pixel(hi[0].min(panel.x_axis.max), lo[1].max(panel.y_axis.min));
            (a.0 - 3, a.1 - 3, b.0 + 3, b.1 + 3)
        })
        .collect();
    for (o, b) in objects.iter().zip(&boxes) {
        let n = count(&img, ENVIRONMENT_RGB, *b);
        assert!(n > 40, "{o:?}: only {n} outline pixels in {b:?}");
    }
    let swatch = info
        .legend_item("environment")
        .expect("legend names the environment")
        .swatch;
    let (w, h) = (img.width() as i32, img.height() as i32);
    let mut stray = 0;
    for y in 0..h {
        for x in 0..w {
            let p = (x, y);
            if img.get_pixel(x as u32, y as u32).0 == ENVIRONMENT_RGB
                && !boxes.iter().any(|b| inside(*b, p))
                && !inside(swatch, p)
            {
                stray += 1;
            }
        }
    }
    assert_eq!(stray, 0, "outline colour outside the objects");
    cleanup(&png);
}

#[test]
fn top_view_legend_fits_with_many_stances() {
    // step_over's stances repeated 4 times along x: 20 stances, many support polygons, and
    // one polygon shared by several stances (a long label).
    let mut plan = step_over().clone();
    let n = plan.stances.len();
    for k in 1..4 {
        for i in 0..n {
            let mut s = plan.stances[i].clone();
            for c in &mut s.contacts {
                c.position[0] += 0.8 * k as f64;
            }
            s.vrp[0] += 0.8 * k as f64;
            plan.stances.push(s);
        }
    }
    let png = temp_png("many_stances_top_view.png");
    let info = mcdcm_plot::top_view(&plan, &png).expect("top view drawn");
    keep_sample(&png);
    assert_legend_fits(&info);
    assert!(
        info.legend.len() <= 16,
        "{} legend entries: support polygons are grouped",
        info.legend.len()
    );
    let last = info.legend.last().expect("entries");
    let img = load(&png);
    let (x0, y0, x1, y1) = last.bounds;
    let inked = (y0..=y1)
        .flat_map(|y| (x0..=x1).map(move |x| (x, y)))
        .filter(|&(x, y)| img.get_pixel(x as u32, y as u32).0 != [255, 255, 255])
        .count();
    assert!(
        inked > 50,
        "the last legend entry {:?} is drawn",
        last.label
    );
    cleanup(&png);

    // One polygon shared by many stances: its label wraps within the legend.
    let mut plan = step_over().clone();
    let first = plan.stances[0].clone();
    for _ in 0..20 {
        plan.stances.push(first.clone());
    }
    let png = temp_png("long_label_top_view.png");
    let info = mcdcm_plot::top_view(&plan, &png).expect("top view drawn");
    keep_sample(&png);
    assert_legend_fits(&info);
    let long = info
        .legend
        .iter()
        .find(|l| l.label.contains("σ25"))
        .expect("the shared polygon's entry lists σ25");
    assert!(
        long.bounds.3 - long.bounds.1 > 30,
        "wrapped onto several lines"
    );
    cleanup(&png);
}

fn tracking_data(fall_time: Option<f64>) -> TrackingData {
    let plan = step_over();
    let t: Vec<f64> = plan.samples.iter().map(|s| s.t).collect();
    TrackingData {
        name: "fall".into(),
        com_ref: plan.samples.iter().map(|s| s.com).collect(),
        com_meas: plan.samples.iter().map(|s| s.com).collect(),
        dcm_ref: plan.samples.iter().map(|s| s.dcm).collect(),
        dcm_meas: plan.samples.iter().map(|s| s.dcm).collect(),
        normal_force: std::array::from_fn(|l| vec![100.0 * l as f64; t.len()]),
        normal_force_limit: LIMBS.map(|l| plan.robot.limbs[l].fz_max),
        tau: t
            .iter()
            .map(|&t| std::array::from_fn(|j| j as f64 * t))
            .collect(),
        stance_start_times: std::iter::once(0.0)
            .chain(plan.transitions.iter().copied())
            .collect(),
        fall_time,
        com_offset_estimate: vec![[0.001, -0.002, 0.0]; t.len()],
        com_shift: vec![[0.0005, -0.001, 0.0]; t.len()],
        force_estimate: vec![[1.0, 2.0, 3.0]; t.len()],
        t,
    }
}

/// Every panel has a red column at `t`: at least 80 % of its plotting height.
fn assert_marker_at(img: &Image, info: &PlotInfo, t: f64) {
    for p in &info.panels {
        let (x, _) = p.pixel(t, p.y_axis.min);
        let (top, bottom) = (p.plot_origin.1, p.plot_origin.1 + p.plot_size.1 as i32 - 1);
        let rows = (top..=bottom)
            .filter(|&y| count(img, FAILURE_RGB, (x - 2, y, x + 2, y)) > 0)
            .count();
        assert!(
            rows as f64 >= 0.8 * p.plot_size.1 as f64,
            "{}: marker at t = {t} s in {rows} of {} rows",
            p.name,
            p.plot_size.1
        );
    }
}

fn red_pixels(img: &Image) -> usize {
    count(
        img,
        FAILURE_RGB,
        (0, 0, img.width() as i32, img.height() as i32),
    )
}

#[test]
fn a_fall_is_marked_in_every_tracking_panel() {
    let png = temp_png("fall_tracking.png");
    let info = mcdcm_plot::tracking(&tracking_data(Some(2.219)), &png).expect("drawn");
    keep_sample(&png);
    let img = load(&png);
    assert_marker_at(&img, &info, 2.219);
    assert!(info.legend_item("fall at t = 2.219 s").is_some());
    assert_legend_fits(&info);
    cleanup(&png);

    let png = temp_png("no_fall_tracking.png");
    let info = mcdcm_plot::tracking(&tracking_data(None), &png).expect("drawn");
    assert_eq!(red_pixels(&load(&png)), 0, "no marker without a fall");
    assert!(info.legend_item("fall").is_none());
    cleanup(&png);
}

#[test]
fn an_infeasible_plan_marks_its_failure_in_the_preview() {
    let mut plan = step_over().clone();
    plan.feasible = false;
    plan.failure = Some(FailureJson {
        time: 3.0,
        stance: 2,
        limb: Some("foot_r".into()),
        constraint: "joint_limit".into(),
        joint: Some("d".into()),
        value: Some(0.71),
        limit: Some(0.70),
        message: "joint d above its limit".into(),
    });
    let png = temp_png("failure_preview.png");
    let info = mcdcm_plot::plan_preview(&plan, &png).expect("drawn");
    keep_sample(&png);
    let img = load(&png);
    assert_marker_at(&img, &info, 3.0);
    let item = info
        .legend_item("failure at t = 3.000 s in σ3")
        .expect("the legend names the failure");
    assert!(item.label.contains("joint_limit"), "{}", item.label);
    assert_legend_fits(&info);
    cleanup(&png);

    let png = temp_png("feasible_preview.png");
    mcdcm_plot::plan_preview(step_over(), &png).expect("drawn");
    assert_eq!(red_pixels(&load(&png)), 0, "no marker on a feasible plan");
    cleanup(&png);
}

#[test]
fn legend_swatches_match_the_panels() {
    let png = temp_png("swatch_tracking.png");
    let info = mcdcm_plot::tracking(&tracking_data(None), &png).expect("drawn");
    let img = load(&png);
    assert_legend_fits(&info);
    let limb_rgb = |name: &str| {
        // The limb's colour is the solid swatch edge of its legend entry.
        let s = info.legend_item(name).expect("limb entry").swatch;
        img.get_pixel(s.0 as u32 + 1, ((s.1 + s.3) / 2) as u32).0
    };
    let fz = info.legend_item("f_z,max").expect("f_z,max entry").swatch;
    for l in LIMBS {
        let c = limb_rgb(l);
        assert!(
            count(&img, c, fz) > 0,
            "f_z,max swatch lacks {l}'s colour {c:?} (the panels draw it per limb)"
        );
    }
    let reference = info.legend_item("reference").expect("reference").swatch;
    for l in LIMBS {
        assert_eq!(count(&img, limb_rgb(l), reference), 0, "reference is black");
    }
    cleanup(&png);
}
