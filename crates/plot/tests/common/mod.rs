//! Shared helpers of the plot tests: the planned step_over scenario, temporary files, PNG
//! decoding and the "data fill the axes" check.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::sync::OnceLock;
use std::sync::atomic::{AtomicUsize, Ordering};

use mcdcm_planner::{PlanJson, PlanOptions};
use mcdcm_plot::{PanelInfo, PlotInfo};

/// The plan of `scenarios/step_over.yaml` (planned once per test binary).
pub fn step_over() -> &'static PlanJson {
    static PLAN: OnceLock<PlanJson> = OnceLock::new();
    PLAN.get_or_init(|| {
        let file = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/step_over.yaml");
        let scenario = mcdcm_planner::load_scenario(&file).expect("step_over.yaml loads");
        let outcome = mcdcm_planner::plan(&scenario, &PlanOptions::default(), &mut |_| {});
        assert!(outcome.feasible, "step_over is feasible");
        outcome.to_json(&scenario)
    })
}

/// A fresh path `<tmp>/mcdcm-plot-<pid>-<n>/<name>` (the directory exists).
pub fn temp_png(name: &str) -> PathBuf {
    static N: AtomicUsize = AtomicUsize::new(0);
    let dir = std::env::temp_dir().join(format!(
        "mcdcm-plot-{}-{}",
        std::process::id(),
        N.fetch_add(1, Ordering::Relaxed)
    ));
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir.join(name)
}

/// Removes the temporary directory of `file` (made by [`temp_png`]).
pub fn cleanup(file: &Path) {
    if let Some(dir) = file.parent() {
        let _ = std::fs::remove_dir_all(dir);
    }
}

/// Copies `png` to `/tmp/plot-samples/` for people to look at (best effort).
pub fn keep_sample(png: &Path) {
    let dir = Path::new("/tmp/plot-samples");
    if std::fs::create_dir_all(dir).is_ok() {
        let _ = std::fs::copy(png, dir.join(png.file_name().expect("file name")));
    }
}

/// Checks that `png` is a real plot of `info`'s size: larger than 10 kB, decodes, has many
/// colours and a good share of non-white pixels.
pub fn assert_rich_png(png: &Path, info: &PlotInfo) {
    let bytes = std::fs::metadata(png).expect("png written").len();
    assert!(bytes > 10_000, "{}: only {bytes} bytes", png.display());
    let img = image::open(png).expect("png decodes").to_rgb8();
    assert_eq!(
        (img.width(), img.height()),
        (info.width, info.height),
        "image size"
    );
    let mut colours = std::collections::HashSet::new();
    let mut inked = 0usize;
    for p in img.pixels() {
        colours.insert(p.0);
        if p.0 != [255, 255, 255] {
            inked += 1;
        }
    }
    let share = inked as f64 / (img.width() * img.height()) as f64;
    assert!(
        colours.len() > 200,
        "{}: {} colours",
        png.display(),
        colours.len()
    );
    assert!(
        share > 0.10,
        "{}: {:.1} % non-white pixels",
        png.display(),
        100.0 * share
    );
}

/// The axis contains the data, and the data cover at least 80 % of it (at most 10 % padding
/// each side); a data span below the panel's `min_span` must instead sit centred on an axis
/// `min_span` wide.
pub fn assert_data_fill_axes(p: &PanelInfo) {
    for (which, axis, data, min_span) in [
        ("x", p.x_axis, p.x_data, 0.0),
        ("y", p.y_axis, p.y_data, p.min_span),
    ] {
        let tol = 1e-9 * axis.len().abs().max(1.0);
        assert!(
            axis.contains(&data, tol),
            "{} {which}: axis {axis:?} does not contain data {data:?}",
            p.name
        );
        if data.len() < min_span {
            assert!(
                (axis.len() - min_span).abs() <= tol,
                "{} {which}: axis {axis:?} not {min_span} wide",
                p.name
            );
            let (mid_a, mid_d) = ((axis.min + axis.max) / 2.0, (data.min + data.max) / 2.0);
            assert!(
                (mid_a - mid_d).abs() <= tol,
                "{} {which}: constant data not centred",
                p.name
            );
        } else {
            let cover = data.len() / axis.len();
            assert!(
                cover >= 0.8,
                "{} {which}: data {data:?} cover {:.0} % of axis {axis:?}",
                p.name,
                100.0 * cover
            );
            assert!(
                data.min - axis.min <= 0.1 * axis.len() + tol,
                "{} {which}: low padding",
                p.name
            );
            assert!(
                axis.max - data.max <= 0.1 * axis.len() + tol,
                "{} {which}: high padding",
                p.name
            );
        }
    }
}
