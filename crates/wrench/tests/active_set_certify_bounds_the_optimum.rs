//! `ActiveSetSolver::certify` (a Newton step from the last optimum on its active set, no solve):
//! on random trajectories of the Sec. V-C QP (K = 1..4 contacts, tilted frames, swaying CoM),
//! whenever it returns a distribution, that distribution meets every contact row to the
//! solver's tolerance and its divergence is never below the optimum's (a fresh cold solve's),
//! so it is a sound certificate; at the problem of the last solve it is that optimum itself.
//! It succeeds on most samples 20 ms on, and it changes nothing the next solve returns.

mod common_active_set;

use common_active_set::{max_violation, random_set};
use mcdcm_wrench::{ActiveSetSolver, SolveStatus, WrenchSolver};

fn q_norm_sq(q: &[f64; 6], v: &nalgebra::Vector6<f64>) -> f64 {
    (0..6).map(|i| q[i] * v[i] * v[i]).sum()
}

#[test]
fn certified_distributions_are_feasible_and_never_beat_the_optimum() {
    let set = random_set(0xCE27_1F1E, 300, 20);
    let (mut offered, mut tried, mut same_point, mut solved) = (0usize, 0usize, 0usize, 0usize);
    for sc in &set {
        let mut warm = ActiveSetSolver::new();
        let mut shadow = ActiveSetSolver::new();
        for i in 0..sc.len() {
            let p = sc.problem(i);
            if i > 0 {
                tried += 1;
                if let Some(c) = warm.certify(&p) {
                    offered += 1;
                    assert_eq!(c.status, SolveStatus::Solved);
                    assert!(max_violation(&sc.contacts, &c) <= 1e-7, "rows held");
                    let opt = ActiveSetSolver::new().solve(&p);
                    if opt.status == SolveStatus::Solved {
                        let (a, b) = (
                            q_norm_sq(&p.q_diag, &c.w_div),
                            q_norm_sq(&p.q_diag, &opt.w_div),
                        );
                        // The optimum of the regularised QP (ε ≈ 1e-10) may exceed the exact
                        // minimum by O(ε |w|²) ≈ 1e-4; nothing feasible is further below it.
                        assert!(
                            a >= b - 1e-3 - 1e-6 * b,
                            "certificate {a} below the optimum {b}"
                        );
                    }
                }
            }
            // The solver that certified solves next exactly as one that never certified.
            let s = warm.solve(&p);
            let t = shadow.solve(&p);
            assert_eq!(s, t, "certify changed a solve");
            if s.status == SolveStatus::Solved {
                solved += 1;
                // (None only when the final polish was not kept, see the solver's docs.)
                if let Some(c) = warm.certify(&p) {
                    let gap = (c.w_div - s.w_div).norm();
                    assert!(gap <= 1e-6 * (1.0 + s.w_div.norm()), "{gap}");
                    same_point += 1;
                }
            }
        }
    }
    assert!(offered * 2 > tried, "certify offered {offered} of {tried}");
    assert!(same_point * 20 > solved * 19, "{same_point} of {solved}");
}

/// The precomputed step (x = x_S + K d, built once per solve for the solve's contact frames)
/// is the step formed from the factor: the same problem with every contact position moved by
/// one ulp (so the frames differ and certify forms the step directly) gives the same
/// divergence to rounding, and the same verdict (offered or not) but where a row lies within
/// rounding of its bound (at most 1 % of the samples). The distributions themselves may differ
/// along internal forces (directions the regularised reduced Hessian barely sees); the fast
/// path's divergence is that of its own distribution, by an independent grasp product.
#[test]
fn the_precomputed_step_is_the_direct_step() {
    let set = random_set(0x5EED_0F57, 120, 20);
    let (mut compared, mut offered, mut split) = (0usize, 0usize, 0usize);
    for sc in &set {
        let mut solver = ActiveSetSolver::new();
        let nudged: Vec<_> = sc
            .contacts
            .iter()
            .map(|c| {
                let mut c = *c;
                c.position.x = f64::from_bits(c.position.x.to_bits() + 1);
                c
            })
            .collect();
        for i in 0..sc.len() {
            let p = sc.problem(i);
            if i > 0 {
                let fast = solver.certify(&p);
                let direct = solver.certify(&mcdcm_wrench::WrenchProblem {
                    contacts: &nudged,
                    ..p
                });
                compared += 1;
                match (fast, direct) {
                    (Some(a), Some(b)) => {
                        offered += 1;
                        let gap = (a.w_div - b.w_div).amax();
                        assert!(gap <= 1e-6, "w_div differs by {gap}");
                        let mut own = -p.w_d;
                        for (c, w) in sc.contacts.iter().zip(&a.wrenches) {
                            own += mcdcm_wrench::grasp_block(c, &p.com) * w;
                        }
                        let g = (own - a.w_div).amax();
                        assert!(g <= 1e-9 * (1.0 + p.w_d.amax()), "own divergence {g}");
                    }
                    (None, None) => {}
                    _ => split += 1,
                }
            }
            solver.solve(&p);
        }
    }
    eprintln!("{compared} compared, {offered} offered by both, {split} split");
    assert!(offered * 2 > compared, "{offered} of {compared} offered");
    assert!(
        split * 100 <= compared,
        "{split} of {compared} verdicts differ"
    );
}
