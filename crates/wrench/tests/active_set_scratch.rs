mod common_active_set;
use common_active_set::*;
use mcdcm_wrench::{ActiveSetSolver, SolveStatus, WrenchSolver};
use std::time::Instant;

#[test]
fn scratch() {
    let mut fails = 0;
    let mut maxv = 0.0f64;
    let mut maxcw = 0.0f64;
    let mut maxe = 0.0f64;
    let mut n = 0;
    let mut iters_c = 0usize;
    let mut iters_w = 0usize;
    let mut max_it = 0;
    let mut reused = 0;
    let mut missed = 0;
    let mut warmed = 0;
    for seed in 1..=20u64 {
        let set = random_set(seed * 7919, 500, 20);
        let mut cold = ActiveSetSolver::new();
        cold.set_warm_start(false);
        let mut warm = ActiveSetSolver::new();
        let mut tiny = ActiveSetSolver::new();
        tiny.set_regularisation(1e-14);
        tiny.set_warm_start(false);
        for sc in &set {
            for i in 0..sc.len() {
                let p = sc.problem(i);
                let c = cold.solve(&p);
                iters_c += cold.last_iterations();
                max_it = max_it.max(cold.last_iterations());
                let w = warm.solve(&p);
                iters_w += warm.last_iterations();
                if warm.last_reused_active_set() {
                    reused += 1;
                } else if warm.last_warm_started() && warm.last_iterations() == 0 {
                    missed += 1;
                }
                if warm.last_warm_started() {
                    warmed += 1;
                }
                let t = tiny.solve(&p);
                n += 1;
                if c.status != SolveStatus::Solved
                    || w.status != SolveStatus::Solved
                    || t.status != SolveStatus::Solved
                {
                    fails += 1;
                    continue;
                }
                maxv = maxv
                    .max(max_violation(&sc.contacts, &c))
                    .max(max_violation(&sc.contacts, &w));
                maxcw = maxcw.max((c.w_div_norm() - w.w_div_norm()).abs());
                maxe = maxe.max((c.w_div_norm() - t.w_div_norm()).abs());
            }
        }
    }
    eprintln!("{:?}", mcdcm_wrench::ActiveSetSolver::debug_counts());
    eprintln!("reused {reused} of warm {warmed}, missed with 0 iterations {missed}");
    eprintln!(
        "n {n} fails {fails} maxviol {maxv:e} max|cold-warm| {maxcw:e} max|eps12-eps14| {maxe:e} mean iters cold {} warm {} max {max_it}",
        iters_c as f64 / n as f64,
        iters_w as f64 / n as f64
    );
}

#[test]
fn timing() {
    let set = random_set(0x5EC5_0C00_2019, 2000, 20);
    for k in 1..=4 {
        for warm_on in [false, true] {
            let mut s = ActiveSetSolver::new();
            s.set_warm_start(warm_on);
            let mut best = f64::INFINITY;
            let mut count = 0;
            let mut acc = 0.0;
            for _rep in 0..5 {
                let t0 = Instant::now();
                count = 0;
                for sc in set.iter().filter(|s| s.contacts.len() == k) {
                    for i in 0..sc.len() {
                        let sol = s.solve(&sc.problem(i));
                        acc += sol.objective;
                        count += 1;
                    }
                }
                best = best.min(t0.elapsed().as_secs_f64());
            }
            eprintln!(
                "K {k} warm {warm_on}: {:.2} us/solve over {count} ({acc:e})",
                best / count as f64 * 1e6
            );
        }
    }
}
