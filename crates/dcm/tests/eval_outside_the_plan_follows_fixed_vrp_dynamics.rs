//! Before t = 0 the trajectory returns its initial state; after the end it continues as a
//! fixed-VRP segment at the last VRP: ξ(t) = ν + (ξ_T − ν) e^{(t−T)/b} and
//! x(t) = ν + γ3 e^{(t−T)/b} + γ4 e^{−(t−T)/b} with γ3 = (ξ_T − ν)/2, γ4 = x_T − ν − γ3
//! ((16), (20) with ν constant), within 1e-12 m relative; a time on a boundary belongs to the
//! later segment.

mod common;

use common::b_paper;
use mcdcm_dcm::{DcmState, SegmentSpec, Trajectory, Vector3};

fn plan() -> Vec<SegmentSpec> {
    let a = Vector3::new(0.0, 0.0, 0.9);
    let c = Vector3::new(0.3, -0.2, 1.0);
    vec![
        SegmentSpec::fixed(0.5, a),
        SegmentSpec::transition(0.75, a, c),
        SegmentSpec::fixed(1.25, c),
    ]
}

#[test]
fn before_zero_is_the_initial_state() {
    let x0 = Vector3::new(0.05, 0.02, 0.88);
    let traj = Trajectory::new(b_paper(), x0, plan()[2].vrp_end, &plan()).unwrap();
    let s0 = traj.eval(0.0);
    assert_eq!(s0.com, x0);
    assert_eq!(s0.dcm, traj.dcm_start());
    for t in [-1e-9, -0.5, -100.0, f64::NEG_INFINITY] {
        assert_eq!(traj.eval(t), s0, "t = {t}");
    }
    let nan = traj.eval(f64::NAN);
    assert!(nan.dcm.iter().all(|v| v.is_nan()) && nan.com.iter().all(|v| v.is_nan()));
}

#[test]
fn after_the_end_the_vrp_stays_and_the_dcm_follows_eq_4() {
    let b = b_paper();
    let x0 = Vector3::new(0.05, 0.02, 0.88);
    let nu = plan()[2].vrp_end;
    // Target off the last VRP so the continuation is not trivial.
    let xi_end = nu + Vector3::new(0.01, -0.02, 0.005);
    let traj = Trajectory::new(b, x0, xi_end, &plan()).unwrap();
    let big_t = traj.duration();
    let end = traj.eval(big_t);
    let (xi_t, x_t) = (end.dcm, end.com);
    assert_eq!(xi_t, xi_end);
    let mut worst = 0.0f64;
    for k in 1..=40 {
        let tau = 0.05 * k as f64;
        let s = traj.eval(big_t + tau);
        let g3 = (xi_t - nu) / 2.0;
        let g4 = x_t - nu - g3;
        let (ep, em) = ((tau / b).exp(), (-tau / b).exp());
        let xi = nu + (xi_t - nu) * ep;
        let x = nu + g3 * ep + g4 * em;
        let x_dot = (g3 * ep - g4 * em) / b;
        let x_ddot = (g3 * ep + g4 * em) / (b * b);
        let expect = DcmState {
            vrp: nu,
            vrp_vel: Vector3::zeros(),
            vrp_acc: Vector3::zeros(),
            dcm: xi,
            dcm_vel: (xi_t - nu) * ep / b,
            com: x,
            com_vel: x_dot,
            com_acc: x_ddot,
        };
        let pairs = [
            (s.vrp, expect.vrp),
            (s.vrp_vel, expect.vrp_vel),
            (s.vrp_acc, expect.vrp_acc),
            (s.dcm, expect.dcm),
            (s.dcm_vel, expect.dcm_vel),
            (s.com, expect.com),
            (s.com_vel, expect.com_vel),
            (s.com_acc, expect.com_acc),
        ];
        for (got, want) in pairs {
            let rel = (got - want).amax() / want.amax().max(1.0);
            worst = worst.max(rel);
            assert!(rel <= 1e-12, "τ = {tau}: {got:?} vs {want:?}");
        }
    }
    eprintln!("continuation after the end: worst relative difference {worst:.1e}");
    // Continuity into the continuation.
    let just_after = traj.eval(big_t + 1e-9);
    assert!((just_after.dcm - xi_t).amax() < 1e-9);
    assert!((just_after.com_acc - end.com_acc).amax() < 1e-6);
}

#[test]
fn at_rest_on_the_last_vrp_the_continuation_stays_put() {
    let b = b_paper();
    let nu = plan()[2].vrp_end;
    let traj = Trajectory::new(b, nu, nu, &[SegmentSpec::fixed(1.0, nu)]).unwrap();
    for tau in [0.1, 1.0, 10.0, 100.0] {
        let s = traj.eval(1.0 + tau);
        assert_eq!(
            (s.dcm, s.com, s.com_vel, s.com_acc),
            (nu, nu, Vector3::zeros(), Vector3::zeros())
        );
    }
}

#[test]
fn boundaries_belong_to_the_later_segment() {
    let traj = Trajectory::new(b_paper(), Vector3::zeros(), plan()[2].vrp_end, &plan()).unwrap();
    assert_eq!(traj.segment_count(), 3);
    assert_eq!(traj.segment_start_time(0), 0.0);
    assert_eq!(traj.segment_start_time(1), 0.5);
    assert_eq!(traj.segment_start_time(2), 1.25);
    assert_eq!(traj.duration(), 2.5);
    let cases = [
        (-1.0, 0),
        (0.0, 0),
        (0.25, 0),
        (0.5, 1),
        (0.5 - 1e-12, 0),
        (1.0, 1),
        (1.25, 2),
        (2.0, 2),
        (2.5, 2),
        (7.0, 2),
    ];
    for (t, i) in cases {
        assert_eq!(traj.segment_at(t), i, "t = {t}");
    }
    // eval on a boundary is the later segment at local time 0.
    assert_eq!(traj.eval(0.5), traj.segment(1).eval(0.0));
    assert_eq!(traj.eval(1.25), traj.segment(2).eval(0.0));
    assert_eq!(traj.eval(2.5), traj.segment(2).eval(1.25));
}
