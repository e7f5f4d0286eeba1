//! At every segment boundary of the 65 s and 120 s plans the VRP is C² continuous, the DCM C³ and
//! the CoM C⁴ (Sec. IV-B), to 1e-9 relative (|a − b| ≤ 1e-9 max(1, |a|)); inside the segments the
//! rates returned by `eval` equal 5-point central differences of its positions within
//! 1e-6 relative (first derivatives) and 1e-5 relative (second derivatives).
//!
//! Higher derivatives come from the dynamics: ξ̈ = (ξ̇ − ν̇)/b, ξ⃛ = (ξ̈ − ν̈)/b (from (10)) and
//! x⃛ = (ẋ − ν̇)/b², x⁗ = (ẍ − ν̈)/b² (from (12)).

mod common;

use common::{Plan, b_paper, plan_60s, plan_120s};
use mcdcm_dcm::{DcmState, Trajectory, Vector3};

/// The derivatives whose continuity the paper states, by name.
fn derivatives(s: &DcmState, b: f64) -> Vec<(&'static str, Vector3<f64>)> {
    let xi_dd = (s.dcm_vel - s.vrp_vel) / b;
    let xi_ddd = (xi_dd - s.vrp_acc) / b;
    let x_ddd = (s.com_vel - s.vrp_vel) / (b * b);
    let x_dddd = (s.com_acc - s.vrp_acc) / (b * b);
    vec![
        ("ν", s.vrp),
        ("ν̇", s.vrp_vel),
        ("ν̈", s.vrp_acc),
        ("ξ", s.dcm),
        ("ξ̇", s.dcm_vel),
        ("ξ̈", xi_dd),
        ("ξ⃛", xi_ddd),
        ("x", s.com),
        ("ẋ", s.com_vel),
        ("ẍ", s.com_acc),
        ("x⃛", x_ddd),
        ("x⁗", x_dddd),
    ]
}

fn boundary_continuity(name: &str, plan: &Plan) {
    let b = b_paper();
    let traj = Trajectory::new(b, plan.x0, plan.xi_end, &plan.specs).expect("valid plan");
    let mut worst: Vec<(&str, f64)> = Vec::new();
    for i in 0..traj.segment_count() - 1 {
        let a = traj.segment(i);
        let end = derivatives(&a.eval(a.duration()), b);
        let start = derivatives(&traj.segment(i + 1).eval(0.0), b);
        for (j, ((label, va), (_, vb))) in end.iter().zip(start.iter()).enumerate() {
            let rel = (va - vb).amax() / va.amax().max(1.0);
            if worst.len() <= j {
                worst.push((label, 0.0));
            }
            worst[j].1 = worst[j].1.max(rel);
            assert!(
                rel <= 1e-9,
                "{name}, boundary {i}: {label} jumps by {rel:e} (relative)"
            );
        }
    }
    let report: Vec<String> = worst.iter().map(|(l, v)| format!("{l} {v:.1e}")).collect();
    eprintln!(
        "{name}: worst relative jump at a boundary: {}",
        report.join(", ")
    );
}

#[test]
fn vrp_c2_dcm_c3_com_c4_at_boundaries() {
    boundary_continuity("65 s plan", &plan_60s());
    boundary_continuity("120 s plan", &plan_120s());
}

/// 5-point first derivative of `f` at `t` with step `h`.
fn d1(f: &dyn Fn(f64) -> Vector3<f64>, t: f64, h: f64) -> Vector3<f64> {
    (f(t - 2.0 * h) - f(t - h) * 8.0 + f(t + h) * 8.0 - f(t + 2.0 * h)) / (12.0 * h)
}

/// 5-point second derivative of `f` at `t` with step `h`.
fn d2(f: &dyn Fn(f64) -> Vector3<f64>, t: f64, h: f64) -> Vector3<f64> {
    (-f(t - 2.0 * h) + f(t - h) * 16.0 - f(t) * 30.0 + f(t + h) * 16.0 - f(t + 2.0 * h))
        / (12.0 * h * h)
}

#[test]
fn rates_match_finite_differences_inside_segments() {
    let plan = plan_60s();
    let b = b_paper();
    let traj = Trajectory::new(b, plan.x0, plan.xi_end, &plan.specs).expect("valid plan");
    let h = 1e-3;
    let rel = |a: Vector3<f64>, r: Vector3<f64>| (a - r).amax() / r.amax().max(1.0);
    let mut worst = [0.0f64; 6];
    for (i, seg) in traj.segments().iter().enumerate() {
        let big_t = seg.duration();
        let com = |t: f64| seg.eval(t).com;
        let dcm = |t: f64| seg.eval(t).dcm;
        let vrp = |t: f64| seg.eval(t).vrp;
        for k in 1..20 {
            let t = big_t * k as f64 / 20.0;
            assert!(t - 2.0 * h > 0.0 && t + 2.0 * h < big_t);
            let s = seg.eval(t);
            let errs = [
                rel(s.com_vel, d1(&com, t, h)),
                rel(s.com_acc, d2(&com, t, h)),
                rel(s.dcm_vel, d1(&dcm, t, h)),
                rel(s.vrp_vel, d1(&vrp, t, h)),
                rel(s.vrp_acc, d2(&vrp, t, h)),
                // ẍ also as the derivative of the returned ẋ.
                rel(s.com_acc, d1(&|t| seg.eval(t).com_vel, t, h)),
            ];
            for (w, e) in worst.iter_mut().zip(errs) {
                *w = w.max(e);
            }
            let tol = [1e-6, 1e-5, 1e-6, 1e-6, 1e-5, 1e-6];
            for c in 0..6 {
                assert!(
                    errs[c] <= tol[c],
                    "segment {i}, t = {t}: check {c} off by {:e}",
                    errs[c]
                );
            }
        }
    }
    eprintln!(
        "finite differences, worst relative error: ẋ {:.1e}, ẍ {:.1e}, ξ̇ {:.1e}, ν̇ {:.1e}, ν̈ {:.1e}, ẍ vs d(ẋ)/dt {:.1e}",
        worst[0], worst[1], worst[2], worst[3], worst[4], worst[5]
    );
}
