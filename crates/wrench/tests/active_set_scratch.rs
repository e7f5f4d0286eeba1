//! Scratch: measurements by hand (to be deleted).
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
    eprintln!("reused {reused} of warm {warmed}, missed with 0 iterations {missed}");
    eprintln!(
        "n {n} fails {fails} maxviol {maxv:e} max|cold-warm| {maxcw:e} max|eps12-eps14| {maxe:e} mean iters cold {} warm {} max {max_it}",
        iters_c as f64 / n as f64,
        iters_w as f64 / n as f64
    );
}

#[test]
fn cold_only() {
    let set = random_set(0x5EC5_0C00_2019, 2000, 20);
    let mut s = ActiveSetSolver::new();
    s.set_warm_start(false);
    let mut acc = 0.0;
    for _ in 0..10 {
        for sc in set.iter().filter(|s| s.contacts.len() == 4) {
            for i in 0..sc.len() {
                acc += s.solve(&sc.problem(i)).objective;
            }
        }
    }
    eprintln!("{acc}");
}

#[test]
fn timing() {
    let set = random_set(0x5EC5_0C00_2019, 2000, 20);
    for k in 1..=4 {
        let scen: Vec<_> = set.iter().filter(|s| s.contacts.len() == k).collect();
        for warm_on in [false, true] {
            let mut s = ActiveSetSolver::new();
            s.set_warm_start(warm_on);
            let mut total = 0.0;
            let mut count = 0;
            let mut acc = 0.0;
            for chunk in scen.chunks(5) {
                let mut best = f64::INFINITY;
                let mut c = 0;
                for _rep in 0..7 {
                    let t0 = Instant::now();
                    c = 0;
                    for sc in chunk {
                        for i in 0..sc.len() {
                            acc += s.solve(&sc.problem(i)).objective;
                            c += 1;
                        }
                    }
                    best = best.min(t0.elapsed().as_secs_f64());
                }
                total += best;
                count += c;
            }
            eprintln!(
                "K {k} warm {warm_on}: {:.2} us/solve over {count} ({acc:e})",
                total / count as f64 * 1e6
            );
        }
    }
}

#[test]
fn scaling() {
    let set = random_set(0x5EC5_0C00_2019, 200, 20);
    for scale in [1e-3, 1.0, 1e3, 1e6] {
        let mut s = ActiveSetSolver::new();
        s.set_warm_start(false);
        let mut base = ActiveSetSolver::new();
        base.set_warm_start(false);
        let mut fails = 0;
        let mut maxrel = 0.0f64;
        let mut it = 0;
        for sc in &set {
            let mut contacts = sc.contacts.clone();
            for c in contacts.iter_mut() {
                c.limits.fz_min *= scale;
                c.limits.fz_max *= scale;
                c.limits.tau_z_max *= scale;
            }
            for i in 0..sc.len() {
                let p0 = sc.problem(i);
                let p = mcdcm_wrench::WrenchProblem {
                    contacts: &contacts,
                    w_d: p0.w_d * scale,
                    ..p0
                };
                let a = s.solve(&p);
                it += s.last_iterations();
                let b = base.solve(&p0);
                if a.status != SolveStatus::Solved {
                    fails += 1;
                    continue;
                }
                maxrel = maxrel
                    .max((a.w_div_norm() / scale - b.w_div_norm()).abs() / (1.0 + b.w_div_norm()));
            }
        }
        eprintln!("scale {scale:e}: fails {fails} maxrel {maxrel:e} iters {it}");
    }
}

#[test]
fn debug_case() {
    use nalgebra::{Matrix3, Vector3, Vector6};
    let p = mcdcm_wrench::WrenchProblem {
        contacts: &[
            mcdcm_wrench::WrenchContact {
                position: Vector3::new(
                    -0.17835936933365137,
                    0.16234810293475554,
                    -0.018615254309685983,
                ),
                rotation: Matrix3::new(
                    -0.8233314889426618,
                    -0.24401356260900336,
                    0.5124281808978906,
                    0.5454505400875089,
                    -0.5897367081527565,
                    0.5955621910223945,
                    0.156872456580829,
                    0.7698493335192362,
                    0.6186461315213112,
                )
                .transpose(),
                limits: mcdcm_wrench::ContactLimits {
                    mu: 0.4,
                    fz_min: 50.0,
                    fz_max: 900.0,
                    tau_z_max: 9.0,
                    cop_min: [-0.05, -0.035],
                    cop_max: [-0.05, 0.035],
                },
            },
            mcdcm_wrench::WrenchContact {
                position: Vector3::new(
                    -0.17835936933365137,
                    0.16234810293475554,
                    -0.018615254309685983,
                ),
                rotation: Matrix3::new(1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0).transpose(),
                limits: mcdcm_wrench::ContactLimits {
                    mu: 0.4,
                    fz_min: 20.0,
                    fz_max: 50.0,
                    tau_z_max: 5.0,
                    cop_min: [-0.025, 0.0],
                    cop_max: [0.025, 0.0],
                },
            },
            mcdcm_wrench::WrenchContact {
                position: Vector3::new(
                    -0.17835936933365137,
                    0.16234810293475554,
                    -0.018615254309685983,
                ),
                rotation: Matrix3::new(
                    0.8318699082175712,
                    -0.5546720098210803,
                    -0.01820487086284058,
                    0.5549705495774612,
                    0.8314445228552979,
                    0.026602528368871475,
                    0.0003806622915125558,
                    -0.0322330100203058,
                    0.999480309041279,
                )
                .transpose(),
                limits: mcdcm_wrench::ContactLimits {
                    mu: 0.4,
                    fz_min: 20.0,
                    fz_max: 50.0,
                    tau_z_max: 5.0,
                    cop_min: [-0.025, -0.025],
                    cop_max: [0.025, 0.025],
                },
            },
        ],
        com: Vector3::new(0.644121805645554, 0.49460084965335605, 0.040440991023583506),
        w_d: Vector6::new(
            808.3236382001077,
            -218.8587094648961,
            169.80626557011925,
            0.0,
            0.0,
            0.0,
        ),
        q_diag: [100.0, 100.0, 100.0, 1000.0, 1000.0, 1000.0],
    };
    let mut s = ActiveSetSolver::new();
    s.set_warm_start(false);
    s.set_max_iterations(60);
    let sol = s.solve(&p);
    eprintln!("{:?} {}", sol.status, sol.w_div_norm());
    let mut c = mcdcm_wrench::ClarabelSolver::new();
    let r = c.solve(&p);
    eprintln!("clarabel {:?} {}", r.status, r.w_div_norm());
}
