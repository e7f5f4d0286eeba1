//! `start_vrp` solves the first segment's start VRP so that the plan starts with a given DCM:
//! at rest (ξ_s = x_0) the reference starts with ξ_d(0) = x_0 and ẋ_d(0) = 0 to 1e-12. Checked
//! through the closed forms and independently by an RK4 integration of (10) backwards from
//! ξ_d,T,N through the literal VRP quintic (15) with the solved start VRP (1e-8 m), on the 65 s
//! and 120 s plans and on plans whose first segment is only 0.2 s (the planner's T_min) long.
//! Shorter first segments are as accurate as the closed forms there (module docs of the crate:
//! ≈ 8e-10 m at 0.05 s).

mod common;

use common::{Plan, b_paper, plan_60s, plan_120s, vrp_literal};
use mcdcm_dcm::{DcmError, SegmentSpec, Trajectory, Vector3, solve_start_vrp, start_vrp};

/// Integration step (s).
const H: f64 = 1e-4;

/// ξ(0) by RK4 on (10) backwards from `xi_end` over `specs` (each a multiple of `H` long).
fn xi_start_by_rk4(b: f64, xi_end: Vector3<f64>, specs: &[SegmentSpec]) -> Vector3<f64> {
    let f = |xi: Vector3<f64>, nu: Vector3<f64>| (xi - nu) / b;
    let mut xi = xi_end;
    for spec in specs.iter().rev() {
        let n = (spec.duration / H).round() as usize;
        assert!((n as f64 * H - spec.duration).abs() < 1e-12);
        for k in (0..n).rev() {
            let t = |frac: f64| (k as f64 + frac) * H;
            let (hi, mid, lo) = (
                vrp_literal(spec, t(1.0))[0],
                vrp_literal(spec, t(0.5))[0],
                vrp_literal(spec, t(0.0))[0],
            );
            let k1 = f(xi, hi);
            let k2 = f(xi - k1 * (0.5 * H), mid);
            let k3 = f(xi - k2 * (0.5 * H), mid);
            let k4 = f(xi - k3 * H, lo);
            xi -= (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (H / 6.0);
        }
    }
    xi
}

fn check(name: &str, plan: &Plan, com_vel: Vector3<f64>) {
    let b = b_paper();
    let xi_s = plan.x0 + com_vel * b; // (1)
    let before = Trajectory::new(b, plan.x0, plan.xi_end, &plan.specs).unwrap();
    let mut specs = plan.specs.clone();
    solve_start_vrp(b, xi_s, plan.xi_end, &mut specs).unwrap();
    assert_eq!(specs[1..], plan.specs[1..], "{name}: only ν_d,0,1 changes");
    let traj = Trajectory::new(b, plan.x0, plan.xi_end, &specs).unwrap();
    let s0 = traj.eval(0.0);
    let e_xi = (s0.dcm - xi_s).amax();
    let e_v = (s0.com_vel - com_vel).amax();
    let start_gap = (before.dcm_start() - xi_s).norm();
    eprintln!(
        "{name}: without the solve |ξ_d(0) − ξ_s| = {start_gap:.3e} m; with it {e_xi:.1e} m, \
         |ẋ_d(0) − v| = {e_v:.1e} m/s; ν_d,0,1 − ν_d,T,1 = {:?}, ẍ_d(0) = {:?}",
        specs[0].vrp_start - specs[0].vrp_end,
        s0.com_acc
    );
    assert!(
        start_gap > 1e-4,
        "{name}: the fixture must start off the DCM"
    );
    assert!(e_xi <= 1e-12, "{name}: ξ_d(0) off by {e_xi:e} m");
    assert!(e_v <= 1e-12, "{name}: ẋ_d(0) off by {e_v:e} m/s");
    assert!((s0.com - plan.x0).amax() <= 1e-12);
    // ẍ_d(0) = (x_0 − ν_d,0,1)/b² (12): the one value the solve does not pin.
    let acc = (plan.x0 - specs[0].vrp_start) / (b * b);
    assert!((s0.com_acc - acc).amax() <= 1e-9);
    // The rest of the plan is the same: the DCM from the end of the first segment on.
    let t1 = specs[0].duration;
    for k in 0..=50 {
        let t = t1 + (traj.duration() - t1) * k as f64 / 50.0;
        assert!(
            (traj.eval(t).dcm - before.eval(t).dcm).amax() <= 1e-12,
            "{name} t = {t}"
        );
    }
    // Independent: RK4 of (10) through the literal quintic from ξ_d,T,N.
    let rk4 = xi_start_by_rk4(b, plan.xi_end, &specs);
    let e_rk4 = (rk4 - xi_s).amax();
    eprintln!("{name}: RK4 ξ(0) − ξ_s = {e_rk4:.1e} m");
    assert!(e_rk4 <= 1e-8, "{name}: RK4 gives ξ(0) off by {e_rk4:e} m");
}

#[test]
fn long_plans_start_at_rest() {
    check("65 s", &plan_60s(), Vector3::zeros());
    check("120 s", &plan_120s(), Vector3::zeros());
}

#[test]
fn short_first_segments_start_at_rest() {
    for t1 in [0.2, 0.3] {
        let mut p = plan_60s();
        p.specs[0].duration = t1;
        check(&format!("first segment {t1} s"), &p, Vector3::zeros());
    }
}

#[test]
fn a_moving_start_gets_its_velocity() {
    let v = Vector3::new(0.08, -0.05, 0.01);
    check("65 s, moving", &plan_60s(), v);
    let mut p = plan_60s();
    p.specs[0].duration = 0.2;
    check("first segment 0.2 s, moving", &p, v);
}

#[test]
fn the_slope_matches_finite_differences() {
    // dξ_d,0,1/dν_d,0,1 = −c (module docs): the solve's Newton step is exact for an affine map.
    let b = b_paper();
    let p = plan_60s();
    for t1 in [0.05, 0.2, 1.0, 10.0] {
        let mut specs = p.specs.clone();
        specs[0].duration = t1;
        let xi0 = |nu0: Vector3<f64>| {
            let mut s = specs.clone();
            s[0].vrp_start = nu0;
            Trajectory::new(b, p.x0, p.xi_end, &s).unwrap().dcm_start()
        };
        let nu = specs[0].vrp_start;
        let h = 1e-4;
        let d =
            (xi0(nu + Vector3::new(h, 0.0, 0.0)) - xi0(nu - Vector3::new(h, 0.0, 0.0))) / (2.0 * h);
        let solved = start_vrp(b, p.x0, p.xi_end, &specs).unwrap();
        let mut s = specs.clone();
        s[0].vrp_start = solved;
        let back = Trajectory::new(b, p.x0, p.xi_end, &s)
            .unwrap()
            .eval(0.0)
            .dcm;
        eprintln!("T_1 = {t1} s: dξ_0/dν_0 = {:.6}", d.x);
        assert!(d.x > 0.0 && d.x < 1.0, "slope {} at T_1 = {t1}", d.x);
        assert!(d.y.abs() < 1e-9 && d.z.abs() < 1e-9);
        let tol = if t1 >= 0.2 { 1e-12 } else { 1e-8 };
        assert!((back - p.x0).amax() < tol, "T_1 = {t1}");
    }
}

#[test]
fn bad_input_is_an_error_and_changes_nothing() {
    let b = b_paper();
    let p = plan_60s();
    assert_eq!(start_vrp(b, p.x0, p.xi_end, &[]), Err(DcmError::NoSegments));
    let mut specs = p.specs.clone();
    let nan = Vector3::new(f64::NAN, 0.0, 0.0);
    assert!(solve_start_vrp(b, nan, p.xi_end, &mut specs).is_err());
    assert!(solve_start_vrp(-1.0, p.x0, p.xi_end, &mut specs).is_err());
    specs[3].duration = 0.0;
    assert!(solve_start_vrp(b, p.x0, p.xi_end, &mut specs).is_err());
    specs[3].duration = p.specs[3].duration;
    assert_eq!(specs, p.specs);
}
