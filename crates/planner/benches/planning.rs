//! Criterion benchmarks of the planner: whole paper scenarios (the step-over scenario with the
//! active-set solver, the wall lean with both solvers) and single wrench QPs with 1-4 contacts
//! with both solvers. `mcdcm bench` adds the clarabel step-over plan, too slow for repetition.

use std::hint::black_box;
use std::path::Path;

use criterion::{Criterion, criterion_group, criterion_main};
use mcdcm_planner::{PlanOptions, SolverKind, load_scenario, plan};
use mcdcm_wrench::{
    ActiveSetSolver, ClarabelSolver, ContactLimits, WrenchContact, WrenchProblem, WrenchSolver,
};
use nalgebra::{Matrix3, Rotation3, Vector3, Vector6};

fn scenario(name: &str) -> mcdcm_planner::Scenario {
    load_scenario(
        &Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../scenarios")
            .join(name),
    )
    .expect("shipped scenario")
}

fn plans(c: &mut Criterion) {
    let mut g = c.benchmark_group("plan");
    g.sample_size(10);
    for (file, solvers) in [
        ("step_over.yaml", &[SolverKind::ActiveSet][..]),
        (
            "wall_lean.yaml",
            &[SolverKind::ActiveSet, SolverKind::Clarabel][..],
        ),
    ] {
        let s = scenario(file);
        for &solver in solvers {
            let options = PlanOptions {
                seed: None,
                solver,
                ..PlanOptions::default()
            };
            g.bench_function(format!("{}/{solver:?}", s.name), |b| {
                b.iter(|| black_box(plan(&s, &options, &mut |_| {})))
            });
        }
    }
    g.finish();
}

fn contacts(k: usize) -> Vec<WrenchContact> {
    let foot = ContactLimits {
        mu: 0.4,
        fz_min: 50.0,
        fz_max: 900.0,
        tau_z_max: 9.0,
        cop_min: [-0.05, -0.035],
        cop_max: [0.11, 0.035],
    };
    let hand = ContactLimits {
        mu: 0.4,
        fz_min: 20.0,
        fz_max: 50.0,
        tau_z_max: 5.0,
        cop_min: [-0.025, -0.025],
        cop_max: [0.025, 0.025],
    };
    let wall: Matrix3<f64> =
        Rotation3::from_euler_angles(0.0, -std::f64::consts::FRAC_PI_2, 0.0).into();
    let all = [
        WrenchContact {
            position: Vector3::new(0.0, -0.113, 0.0),
            rotation: Matrix3::identity(),
            limits: foot,
        },
        WrenchContact {
            position: Vector3::new(0.0, 0.113, 0.0),
            rotation: Matrix3::identity(),
            limits: foot,
        },
        WrenchContact {
            position: Vector3::new(0.62, -0.3, 1.2),
            rotation: wall,
            limits: hand,
        },
        WrenchContact {
            position: Vector3::new(0.62, 0.3, 1.2),
            rotation: wall,
            limits: hand,
        },
    ];
    all[..k].to_vec()
}

fn wrench_qp(c: &mut Criterion) {
    let mut g = c.benchmark_group("wrench_qp");
    let m = 76.4;
    for k in 1..=4 {
        let cs = contacts(k);
        // A slowly moving CoM, as along a trajectory: the warm start sees similar problems.
        let problems: Vec<WrenchProblem> = (0..64)
            .map(|i| {
                let s = i as f64 / 64.0;
                WrenchProblem {
                    contacts: &cs,
                    com: Vector3::new(0.03 + 0.1 * s, 0.02 * s, 0.9),
                    w_d: Vector6::new(m * 0.3 * s, 0.0, m * 9.81, 0.0, 0.0, 0.0),
                    q_diag: [1e2, 1e2, 1e2, 1e3, 1e3, 1e3],
                }
            })
            .collect();
        let mut fast = ActiveSetSolver::new();
        g.bench_function(format!("active_set/K{k}"), |b| {
            let mut i = 0;
            b.iter(|| {
                i = (i + 1) % problems.len();
                black_box(fast.solve(&problems[i]))
            })
        });
        let mut slow = ClarabelSolver::new();
        g.bench_function(format!("clarabel/K{k}"), |b| {
            let mut i = 0;
            b.iter(|| {
                i = (i + 1) % problems.len();
                black_box(slow.solve(&problems[i]))
            })
        });
    }
    g.finish();
}

criterion_group!(benches, plans, wrench_qp);
criterion_main!(benches);
