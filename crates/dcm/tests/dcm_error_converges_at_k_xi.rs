//! The VRP law (7) driving the DCM dynamics (4) makes the DCM error decay as
//! e_ξ(t) = e^{−K_ξ t} e_ξ(0) (8), within 1e-6 relative over 3 s (RK4, h = 1e-3 s); the force law
//! (13) equals m/b² (x − ν) with ν from (7) (eq. (5)) on random states within 1e-12 relative;
//! the gains (14) are K_c = (m/b) K_ξ and D_c = (m/b)(I + b K_ξ).

mod common;

use common::b_paper;
use mcdcm_dcm::{DcmController, Vector3};
use nalgebra::Matrix3;

/// A DCM reference independent of the crate: ξ_d(t) = c + A sin(ω t), per axis.
fn xi_d(t: f64) -> (Vector3<f64>, Vector3<f64>) {
    let c = Vector3::new(0.1, -0.05, 0.9);
    let a = Vector3::new(0.2, 0.1, 0.03);
    let w = Vector3::new(2.0, 3.0, 1.5);
    let pos = c + Vector3::from_fn(|i, _| a[i] * (w[i] * t).sin());
    let vel = Vector3::from_fn(|i, _| a[i] * w[i] * (w[i] * t).cos());
    (pos, vel)
}

#[test]
fn dcm_error_decays_exponentially_at_k_xi() {
    let b = b_paper();
    let k = Vector3::new(0.3, 1.0, 2.5);
    let ctrl = DcmController::new(76.4, b, k);
    let e0 = Vector3::new(0.05, -0.03, 0.02);
    let mut xi = xi_d(0.0).0 + e0;
    // Plant (4): ξ̇ = (ξ − ν)/b with ν = vrp_command(ξ, ξ_d(t), ξ̇_d(t)) inside every stage.
    let rhs = |t: f64, xi: Vector3<f64>| {
        let (pos, vel) = xi_d(t);
        (xi - ctrl.vrp_command(&xi, &pos, &vel)) / b
    };
    let h = 1e-3;
    let mut worst = 0.0f64;
    for n in 0..3000 {
        let t = n as f64 * h;
        let k1 = rhs(t, xi);
        let k2 = rhs(t + 0.5 * h, xi + k1 * (0.5 * h));
        let k3 = rhs(t + 0.5 * h, xi + k2 * (0.5 * h));
        let k4 = rhs(t + h, xi + k3 * h);
        xi += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0);
        let t1 = t + h;
        let e = xi - xi_d(t1).0;
        for i in 0..3 {
            let expected = e0[i] * (-k[i] * t1).exp();
            let rel = (e[i] - expected).abs() / expected.abs();
            worst = worst.max(rel);
            assert!(
                rel <= 1e-6,
                "axis {i}, t = {t1}: e = {}, expected {expected}",
                e[i]
            );
        }
    }
    eprintln!("DCM error vs e^(−k t): worst relative deviation {worst:.2e} over 3 s");
}

/// Deterministic pseudo-random numbers in [−1, 1) (64-bit LCG, no dev-dependency needed).
struct Lcg(u64);
impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (self.0 >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    }
    fn vec(&mut self, scale: f64) -> Vector3<f64> {
        Vector3::new(self.next(), self.next(), self.next()) * scale
    }
}

#[test]
fn force_law_13_equals_vrp_law_7_through_eq_5() {
    let b = b_paper();
    let mut rng = Lcg(42);
    let mut worst = 0.0f64;
    let mut worst_nu = 0.0f64;
    for _ in 0..1000 {
        let m = 40.0 + 40.0 * rng.next();
        let k = rng.vec(1.0).map(|v| 0.2 + 5.0 * v.abs());
        let ctrl = DcmController::new(m, b, k);
        let (x, x_dot) = (rng.vec(1.0), rng.vec(0.5));
        let (x_d, x_d_dot, x_d_ddot) = (rng.vec(1.0), rng.vec(0.5), rng.vec(3.0));
        // Reference relations: (1) for both DCMs, (12) for ν_d, (10) for ξ̇_d.
        let xi = x + b * x_dot;
        let xi_d = x_d + b * x_d_dot;
        let nu_d = x_d - b * b * x_d_ddot;
        let xi_d_dot = (xi_d - nu_d) / b;
        // (7) written out with the matrix I + b K_ξ.
        let gain = Matrix3::identity() + b * Matrix3::from_diagonal(&k);
        let nu = xi_d - b * xi_d_dot + gain * (xi - xi_d);
        let nu_ctrl = ctrl.vrp_command(&xi, &xi_d, &xi_d_dot);
        worst_nu = worst_nu.max((nu_ctrl - nu).amax() / nu.amax().max(1.0));
        // (5) with that VRP.
        let f_expected = m / (b * b) * (x - nu);
        let f = ctrl.force(&x, &x_dot, &x_d, &x_d_dot, &x_d_ddot);
        // Scale of the cancelling terms m/b² |x|.
        let scale = m / (b * b) * (x.amax() + nu.amax()).max(1.0);
        worst = worst.max((f - f_expected).amax() / scale);
    }
    eprintln!("(13) vs (5)+(7): worst relative {worst:.2e}; vrp_command vs (7): {worst_nu:.2e}");
    assert!(worst <= 1e-12, "force law differs by {worst:e} relative");
    assert!(
        worst_nu <= 1e-14,
        "VRP law differs by {worst_nu:e} relative"
    );
}

#[test]
fn gains_14_are_diagonal_spring_damper() {
    let (m, b) = (76.4, b_paper());
    let k = Vector3::new(0.3, 0.5, 2.0);
    let ctrl = DcmController::new(m, b, k);
    let (kc, dc) = (ctrl.stiffness(), ctrl.damping());
    for i in 0..3 {
        for j in 0..3 {
            if i == j {
                assert!((kc[(i, i)] - m * k[i] / b).abs() <= 1e-12 * kc[(i, i)]);
                assert!((dc[(i, i)] - m * (1.0 + b * k[i]) / b).abs() <= 1e-12 * dc[(i, i)]);
            } else {
                assert_eq!(kc[(i, j)], 0.0);
                assert_eq!(dc[(i, j)], 0.0);
            }
        }
    }
    // (13) with these matrices, on one state.
    let (x, xd) = (Vector3::new(0.1, 0.2, 0.9), Vector3::new(0.0, 0.25, 0.92));
    let (v, vd, ad) = (
        Vector3::new(0.1, 0.0, -0.1),
        Vector3::new(0.3, -0.1, 0.0),
        Vector3::new(1.0, 0.5, -0.2),
    );
    let f = kc * (xd - x) + dc * (vd - v) + m * ad;
    assert!((ctrl.force(&x, &v, &xd, &vd, &ad) - f).amax() <= 1e-12 * f.amax());
}
