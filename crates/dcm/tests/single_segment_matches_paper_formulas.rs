//! A single segment equals the paper's formulas written out literally — γ1, γ2, γ3 from (17)
//! going forward from ξ_d,0, ξ_d(t) from (16), ξ_d,T from (18), γ4 and x_d(t) from (20), x_d,T
//! from (21) — within 1e-10 m for segments of 0.2–2 s (where e^{T/b} ≤ 750 makes the forward form
//! harmless); a fixed-VRP segment with ξ_d,0 = ν_d,0 keeps the DCM on the VRP (1e-15 m) while the
//! CoM relaxes as x_d(t) = ν + (x_0 − ν) e^{−t/b}.

mod common;

use common::b_paper;
use mcdcm_dcm::{Segment, SegmentSpec, Trajectory, Vector3};

/// The literal (forward) transcription of (15)-(21) for one segment.
struct Literal {
    b: f64,
    big_t: f64,
    nu0: Vector3<f64>,
    nut: Vector3<f64>,
    g1: Vector3<f64>,
    g2: Vector3<f64>,
    g3: Vector3<f64>,
    g4: Vector3<f64>,
}

impl Literal {
    fn new(b: f64, spec: &SegmentSpec, xi0: Vector3<f64>, x0: Vector3<f64>) -> Self {
        let big_t = spec.duration;
        let b_t = b / big_t;
        let (nu0, nut) = (spec.vrp_start, spec.vrp_end);
        let g1 = 360.0 * b_t.powi(4) * (nut - nu0);
        let g2 = g1 * (2.0 * b_t - 1.0) + 60.0 * b_t.powi(3) * (nut - nu0);
        let g3 = 0.5 * (xi0 - nu0 - g2);
        let g4 = g1 - g3 + (x0 - nu0);
        Self {
            b,
            big_t,
            nu0,
            nut,
            g1,
            g2,
            g3,
            g4,
        }
    }

    /// (ν, ν̇, ν̈) by (15).
    fn vrp(&self, t: f64) -> [Vector3<f64>; 3] {
        let tt = t / self.big_t;
        let d = self.nut - self.nu0;
        [
            self.nu0 + (10.0 * tt.powi(3) - 15.0 * tt.powi(4) + 6.0 * tt.powi(5)) * d,
            (30.0 * tt.powi(2) - 60.0 * tt.powi(3) + 30.0 * tt.powi(4)) / self.big_t * d,
            (60.0 * tt - 180.0 * tt.powi(2) + 120.0 * tt.powi(3)) / self.big_t.powi(2) * d,
        ]
    }

    /// (16).
    fn xi(&self, t: f64) -> Vector3<f64> {
        let b = self.b;
        let (tt, b_t) = (t / self.big_t, b / self.big_t);
        let [nu, nu_d, nu_dd] = self.vrp(t);
        nu + b * nu_d
            + b * b * nu_dd
            + self.g1 * (t / b) * (tt + 2.0 * b_t - 1.0)
            + self.g2
            + 2.0 * self.g3 * (t / b).exp()
    }

    /// (20).
    fn x(&self, t: f64) -> Vector3<f64> {
        let b = self.b;
        let tt = t / self.big_t;
        let [nu, _, nu_dd] = self.vrp(t);
        nu + b * b * nu_dd
            + self.g1 * (2.0 * tt - 1.0)
            + self.g3 * (t / b).exp()
            + self.g4 * (-t / b).exp()
    }

    /// (18).
    fn xi_end(&self) -> Vector3<f64> {
        self.nut + 2.0 * self.g1 + self.g2 + 2.0 * self.g3 * (self.big_t / self.b).exp()
    }

    /// (21).
    fn x_end(&self) -> Vector3<f64> {
        let e = (self.big_t / self.b).exp();
        self.nut + self.g1 + self.g3 * e + self.g4 / e
    }
}

#[test]
fn transition_segments_match_literal_formulas() {
    let b = b_paper();
    let nu0 = Vector3::new(0.1, -0.2, 0.9);
    let moves = [
        Vector3::new(0.3, 0.1, 0.05),
        Vector3::new(-0.1, 0.5, -0.3),
        Vector3::new(0.05, 0.08, -0.06),
    ];
    let mut worst = 0.0f64;
    for &big_t in &[0.2, 0.35, 0.7, 1.0, 2.0] {
        for d in &moves {
            let spec = SegmentSpec::transition(big_t, nu0, nu0 + d);
            let xi_end = nu0 + d + Vector3::new(0.03, -0.02, 0.01);
            let x0 = nu0 + Vector3::new(-0.04, 0.02, 0.05);
            let seg = Segment::new(b, &spec, xi_end, x0).expect("valid segment");
            // Forward from the ξ_d,0 given by the crate's (19): (18) must return ξ_d,T.
            let lit = Literal::new(b, &spec, seg.dcm_start(), x0);
            let mut errs = vec![
                (lit.xi_end() - xi_end).amax(),
                (lit.xi_end() - seg.dcm_end()).amax(),
                (lit.x_end() - seg.com_end()).amax(),
                (lit.g1 - seg.gamma1()).amax(),
                (lit.g2 - seg.gamma2()).amax(),
                (lit.g3 - seg.gamma3()).amax(),
                (lit.g4 - seg.gamma4()).amax(),
            ];
            for k in 0..=200 {
                let t = big_t * k as f64 / 200.0;
                let s = seg.eval(t);
                let [nu, nu_d, nu_dd] = lit.vrp(t);
                errs.push((s.vrp - nu).amax());
                errs.push((s.vrp_vel - nu_d).amax() * b);
                errs.push((s.vrp_acc - nu_dd).amax() * b * b);
                errs.push((s.dcm - lit.xi(t)).amax());
                errs.push((s.com - lit.x(t)).amax());
            }
            let e = errs.iter().cloned().fold(0.0, f64::max);
            assert!(
                e <= 1e-10,
                "T = {big_t}, Δν = {d:?}: literal formulas differ by {e:e} m"
            );
            worst = worst.max(e);
        }
    }
    eprintln!("single transition segments vs literal (16)-(21): max difference {worst:.2e} m");
}

#[test]
fn one_segment_trajectory_equals_segment() {
    let b = b_paper();
    let spec = SegmentSpec::transition(0.6, Vector3::zeros(), Vector3::new(0.2, 0.1, 0.0));
    let (x0, xi_end) = (Vector3::new(0.01, 0.0, 0.0), Vector3::new(0.2, 0.1, 0.0));
    let seg = Segment::new(b, &spec, xi_end, x0).unwrap();
    let traj = Trajectory::new(b, x0, xi_end, &[spec]).unwrap();
    assert_eq!(traj.segment(0), &seg);
    for k in 0..=60 {
        let t = 0.01 * k as f64;
        assert_eq!(traj.eval(t), seg.eval(t), "t = {t}");
    }
}

#[test]
fn fixed_vrp_with_dcm_on_vrp_keeps_dcm_constant() {
    let b = b_paper();
    let nu = Vector3::new(0.3, -0.1, 0.95);
    let x0 = nu + Vector3::new(0.04, -0.02, 0.03);
    for &big_t in &[0.2, 1.0, 10.0] {
        let spec = SegmentSpec::fixed(big_t, nu);
        let seg = Segment::new(b, &spec, nu, x0).expect("valid segment");
        assert_eq!(seg.gamma1(), Vector3::zeros());
        assert_eq!(seg.gamma2(), Vector3::zeros());
        assert!((seg.dcm_start() - nu).amax() <= 1e-15);
        let mut worst_xi = 0.0f64;
        let mut worst_x = 0.0f64;
        for k in 0..=100 {
            let t = big_t * k as f64 / 100.0;
            let s = seg.eval(t);
            worst_xi = worst_xi.max((s.dcm - nu).amax()).max(s.dcm_vel.amax());
            // γ1 = γ2 = γ3 = 0, γ4 = x_0 − ν in (20).
            let x = nu + (x0 - nu) * (-t / b).exp();
            let xd = -(x0 - nu) * (-t / b).exp() / b;
            worst_x = worst_x
                .max((s.com - x).amax())
                .max((s.com_vel - xd).amax() * b)
                .max((s.com_acc + xd / b).amax() * b * b);
        }
        eprintln!(
            "fixed VRP, T = {big_t} s: |ξ − ν| ≤ {worst_xi:.1e} m, CoM vs exponential {worst_x:.1e} m"
        );
        assert!(worst_xi <= 1e-15, "DCM moved by {worst_xi:e} m");
        assert!(worst_x <= 1e-14, "CoM off the exponential by {worst_x:e} m");
    }
}
