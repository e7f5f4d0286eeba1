//! The closed-form reference (15), (16), (20) of a 65 s, 15-segment plan equals an RK4
//! integration of the reference dynamics (10) (backward from ξ_d,T,N) and (9) (forward from x_0)
//! within 1e-8 m for ξ_d and x_d at every grid point, 2e-8/b m/s for ξ̇_d and ẋ_d and
//! 2e-8/b² m/s² for ẍ_d.
//!
//! The reference is independent of the crate: the VRP comes from the literal transcription of
//! (15) in `common`, the DCM is integrated backward in time (the direction in which (10) is
//! stable) with step h = 1e-4 s, and the CoM forward with step 2h using the stored DCM at the
//! half-steps. Reference rates follow from the reference states by (9), (10), (12), so a position
//! error δ bounds the rate errors by 2δ/b and 2δ/b² — the tolerances above.

mod common;

use common::{b_paper, plan_60s, vrp_literal};
use mcdcm_dcm::{Trajectory, Vector3};

/// Fine integration step (s).
const H: f64 = 1e-4;

#[test]
fn closed_form_matches_rk4_on_a_65_s_plan() {
    let plan = plan_60s();
    let b = b_paper();
    assert!(
        plan.duration() >= 60.0,
        "plan too short: {}",
        plan.duration()
    );
    assert!(plan.specs.len() >= 13);
    assert!((plan.x0 - plan.specs[0].vrp_start).norm() > 0.01);
    let traj = Trajectory::new(b, plan.x0, plan.xi_end, &plan.specs).expect("valid plan");

    // Integer grid: segment i covers steps [first[i], first[i] + steps[i]].
    let steps: Vec<usize> = plan
        .specs
        .iter()
        .map(|s| {
            let n = (s.duration / H).round() as usize;
            assert!((n as f64 * H - s.duration).abs() < 1e-12 && n % 2 == 0);
            n
        })
        .collect();
    let mut first = vec![0usize; steps.len()];
    for i in 1..steps.len() {
        first[i] = first[i - 1] + steps[i - 1];
    }
    let n_total: usize = steps.iter().sum();
    // Segment of the step interval [k, k + 1].
    let mut seg_of_step = Vec::with_capacity(n_total);
    for (i, &n) in steps.iter().enumerate() {
        seg_of_step.extend(std::iter::repeat_n(i, n));
    }
    // VRP at grid time (k + frac) h, taken in segment i.
    let nu_at = |i: usize, k: usize, frac: f64| -> Vector3<f64> {
        let t_local = ((k - first[i]) as f64 + frac) * H;
        vrp_literal(&plan.specs[i], t_local)[0]
    };

    // (10) backward: ξ_k from ξ_{k+1} with RK4 and step −h.
    let f = |xi: Vector3<f64>, nu: Vector3<f64>| (xi - nu) / b;
    let mut xi_ref = vec![Vector3::zeros(); n_total + 1];
    xi_ref[n_total] = plan.xi_end;
    for k in (0..n_total).rev() {
        let i = seg_of_step[k];
        let (nu_hi, nu_mid, nu_lo) = (nu_at(i, k, 1.0), nu_at(i, k, 0.5), nu_at(i, k, 0.0));
        let y = xi_ref[k + 1];
        let k1 = f(y, nu_hi);
        let k2 = f(y - k1 * (0.5 * H), nu_mid);
        let k3 = f(y - k2 * (0.5 * H), nu_mid);
        let k4 = f(y - k3 * H, nu_lo);
        xi_ref[k] = y - (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (H / 6.0);
    }

    // (9) forward with step 2h, the stored ξ supplying the mid-point.
    let g = |x: Vector3<f64>, xi: Vector3<f64>| (xi - x) / b;
    let mut x_ref = vec![Vector3::zeros(); n_total / 2 + 1];
    x_ref[0] = plan.x0;
    for j in 0..n_total / 2 {
        let k = 2 * j;
        let h2 = 2.0 * H;
        let y = x_ref[j];
        let k1 = g(y, xi_ref[k]);
        let k2 = g(y + k1 * (0.5 * h2), xi_ref[k + 1]);
        let k3 = g(y + k2 * (0.5 * h2), xi_ref[k + 1]);
        let k4 = g(y + k3 * h2, xi_ref[k + 2]);
        x_ref[j + 1] = y + (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h2 / 6.0);
    }

    let tol_pos = 1e-8;
    let tol_vel = 2.0 * tol_pos / b;
    let tol_acc = 2.0 * tol_pos / (b * b);
    // Per segment: max errors of ξ, x, ξ̇, ẋ, ẍ, and of ν, ν̇, ν̈ (relative to max(1, |·|)).
    let mut table = vec![[0.0f64; 8]; steps.len()];
    for k in 0..=n_total {
        // The grid point belongs to the segment of the interval that starts at it (the last
        // point to the last segment), matching `Trajectory::segment_at`.
        let i = if k == n_total {
            steps.len() - 1
        } else {
            seg_of_step[k]
        };
        let t = k as f64 * H;
        let s = traj.eval(t);
        let [nu, nu_dot, nu_ddot] = vrp_literal(&plan.specs[i], (k - first[i]) as f64 * H);
        let row = &mut table[i];
        let rel = |a: &Vector3<f64>, r: &Vector3<f64>| (a - r).amax() / r.amax().max(1.0);
        row[5] = row[5].max(rel(&s.vrp, &nu));
        row[6] = row[6].max(rel(&s.vrp_vel, &nu_dot));
        row[7] = row[7].max(rel(&s.vrp_acc, &nu_ddot));

        let xi = xi_ref[k];
        row[0] = row[0].max((s.dcm - xi).amax());
        row[2] = row[2].max((s.dcm_vel - (xi - nu) / b).amax()); // (10)
        if k % 2 == 0 {
            let x = x_ref[k / 2];
            row[1] = row[1].max((s.com - x).amax());
            row[3] = row[3].max((s.com_vel - (xi - x) / b).amax()); // (9)
            row[4] = row[4].max((s.com_acc - (x - nu) / (b * b)).amax()); // (12)
        }
    }

    eprintln!(
        "seg  T[s]    |ξ err| m  |x err| m  |ξ̇ err|   |ẋ err|   |ẍ err|   ν rel     ν̇ rel     ν̈ rel"
    );
    let mut worst = [0.0f64; 8];
    for (i, row) in table.iter().enumerate() {
        eprintln!(
            "{i:3} {:6.2}  {:.2e}  {:.2e}  {:.2e}  {:.2e}  {:.2e}  {:.2e}  {:.2e}  {:.2e}",
            plan.specs[i].duration, row[0], row[1], row[2], row[3], row[4], row[5], row[6], row[7]
        );
        for c in 0..8 {
            worst[c] = worst[c].max(row[c]);
        }
    }
    eprintln!(
        "max: ξ {:.2e} m, x {:.2e} m, ξ̇ {:.2e} m/s, ẋ {:.2e} m/s, ẍ {:.2e} m/s²",
        worst[0], worst[1], worst[2], worst[3], worst[4]
    );
    assert!(worst[0] <= tol_pos, "DCM error {:e} m", worst[0]);
    assert!(worst[1] <= tol_pos, "CoM error {:e} m", worst[1]);
    assert!(worst[2] <= tol_vel, "DCM rate error {:e} m/s", worst[2]);
    assert!(worst[3] <= tol_vel, "CoM velocity error {:e} m/s", worst[3]);
    assert!(
        worst[4] <= tol_acc,
        "CoM acceleration error {:e} m/s²",
        worst[4]
    );
    // The VRP is compared with the literal (15) at local time (k − first) h, while the crate
    // subtracts a floating-point sum of durations from k h: the ≈ 1e-14 s difference times ν⃛
    // (up to ≈ 4e3 m/s³ in the 0.2 s transitions) allows ≈ 1e-10 relative on ν̈.
    assert!(
        worst[5] <= 1e-10 && worst[6] <= 1e-10 && worst[7] <= 1e-10,
        "VRP {worst:?}"
    );
}
