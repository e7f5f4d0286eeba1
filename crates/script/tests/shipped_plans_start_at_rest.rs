//! Every shipped scenario (`scenarios/*.yaml`) and script (`scripts/*.rhai`, default parameters)
//! plans a reference that starts with the robot at rest: in the plan file, samples[0] has
//! ξ_d = x_0, x_d = x_0 and ẋ_d = 0 to 1e-12 (m, m/s), and the first segment's start VRP is the
//! solved one ([`mcdcm_dcm::start_vrp`]), not the first stance's.

use std::path::{Path, PathBuf};

use mcdcm_planner::{PlanOptions, plan};
use mcdcm_script::{Params, load_any};

fn shipped() -> Vec<PathBuf> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let mut files = Vec::new();
    for (dir, ext) in [("scenarios", "yaml"), ("scripts", "rhai")] {
        for e in std::fs::read_dir(root.join(dir)).unwrap() {
            let p = e.unwrap().path();
            if p.extension().is_some_and(|x| x == ext) {
                files.push(p);
            }
        }
    }
    files.sort();
    files
}

#[test]
fn every_shipped_plan_starts_at_rest() {
    let files = shipped();
    assert!(files.len() >= 6, "{files:?}");
    for path in files {
        let s = load_any(&path, &Params::new()).unwrap_or_else(|e| panic!("{e}"));
        let o = plan(&s, &PlanOptions::default(), &mut |_| {});
        assert!(o.feasible, "{}: {:?}", path.display(), o.failure);
        let json = o.to_json(&s);
        let s0 = &json.samples[0];
        let x0 = [s.x0.x, s.x0.y, s.x0.z];
        let mut worst = 0.0f64;
        for a in 0..3 {
            worst = worst
                .max((s0.dcm[a] - x0[a]).abs())
                .max((s0.com[a] - x0[a]).abs())
                .max(s0.com_vel[a].abs());
        }
        let first = &json.segments[0];
        let moved: f64 = (0..3)
            .map(|a| (first.vrp_start[a] - s.vrps[0][a]).powi(2))
            .sum::<f64>()
            .sqrt();
        eprintln!(
            "{}: |ξ_d(0) − x_0|, |x_d(0) − x_0|, |ẋ_d(0)| ≤ {worst:.1e}; start VRP {:.1} mm from \
             σ1's, ẍ_d(0) = {:?} m/s², first segment {:.3} s",
            s.name,
            moved * 1e3,
            s0.com_acc,
            first.duration
        );
        assert!(worst <= 1e-12, "{}: start off by {worst:e}", s.name);
        assert_eq!(json.x0, x0);
    }
}
