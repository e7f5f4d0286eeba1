//! The warm start of `ActiveSetSolver` only saves time: started from a wrong active set (the
//! previous instance of the same stance taken out of order, or a stance with the same limits but
//! other contact positions and frames) it returns the same divergent wrench as a cold solve,
//! within 1e-9 relative (plus 1e-6 N), hence the same feasibility decision |w_div| ≤ 1 of
//! Sec. V-C. Well under 1 s in a release build.

mod common_active_set;

use common_active_set::{W_DIV_MAX, random_set};
use mcdcm_wrench::{ActiveSetSolver, WrenchProblem, WrenchSolver};

fn same_answer(
    cold: &mut ActiveSetSolver,
    warm: &mut ActiveSetSolver,
    problem: &WrenchProblem<'_>,
    label: &str,
) {
    let c = cold.solve(problem);
    let w = warm.solve(problem);
    let (a, b) = (c.w_div_norm(), w.w_div_norm());
    assert!(
        (a - b).abs() <= 1e-6 + 1e-9 * a,
        "{label}: cold {a} warm {b}"
    );
    if (a - W_DIV_MAX).abs() > 1e-6 {
        assert_eq!(a <= W_DIV_MAX, b <= W_DIV_MAX, "{label}: decisions differ");
    }
}

#[test]
fn samples_taken_out_of_order_give_the_cold_answer() {
    let mut cold = ActiveSetSolver::new();
    cold.set_warm_start(false);
    let mut warm = ActiveSetSolver::new();
    let mut warm_started = 0;
    let mut total = 0;
    for (s, scenario) in random_set(0xBAD_5EED, 300, 20).iter().enumerate() {
        // Visit the 20 samples with stride 7: every guess comes from a distant sample.
        for j in 0..scenario.len() {
            let i = (7 * j) % scenario.len();
            same_answer(
                &mut cold,
                &mut warm,
                &scenario.problem(i),
                &format!("stance {s} sample {i}"),
            );
            warm_started += warm.last_warm_started() as usize;
            total += 1;
        }
    }
    assert!(
        warm_started * 10 >= total * 9,
        "the warm start was used in {warm_started} of {total} solves"
    );
}

#[test]
fn a_stance_with_the_same_limits_elsewhere_gives_the_cold_answer() {
    let set = random_set(0x0DD_BA11, 400, 4);
    let mut cold = ActiveSetSolver::new();
    cold.set_warm_start(false);
    let mut warm = ActiveSetSolver::new();
    for pair in set.windows(2) {
        let (first, second) = (&pair[0], &pair[1]);
        if first.contacts.len() != second.contacts.len() {
            continue;
        }
        // The second stance's positions and frames with the first stance's limits.
        let mut moved = second.contacts.clone();
        for (m, f) in moved.iter_mut().zip(&first.contacts) {
            m.limits = f.limits;
        }
        for i in 0..first.len() {
            warm.solve(&first.problem(i));
            let problem = WrenchProblem {
                contacts: &moved,
                ..second.problem(i)
            };
            same_answer(&mut cold, &mut warm, &problem, "moved stance");
            assert!(warm.last_warm_started());
        }
    }
}
