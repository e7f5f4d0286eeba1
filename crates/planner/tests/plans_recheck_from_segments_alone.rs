//! Both shipped paper scenarios plan feasibly, and their plan files stand on their own: every
//! sample is recomputed from `segments`, `x0`, `xi_end` and `b` alone (to 1e-12 m), the stance
//! and end-effector references from `stances`, `transitions` and `swings` (to 1e-12 m), and
//! then re-checked with code written here: IK of eq. (23) within the joint limits, swing speeds
//! within v_max, and the wrench QP solved by clarabel (the reference solver, whereas the
//! planner used the active-set solver) with |w_div| ≤ w_div,max + 1e-6 at every sample and
//! at each transition for both stances.

mod common;

use mcdcm_dcm::{SegmentSpec, Trajectory};
use mcdcm_planner::{PlanJson, PlanOptions, plan};
use mcdcm_wrench::{ClarabelSolver, ContactLimits, WrenchContact, WrenchProblem, WrenchSolver};
use nalgebra::{Matrix3, Vector3, Vector6};

/// End-effector references of one sample, by limb name.
type EeMap = std::collections::BTreeMap<String, Option<[f64; 3]>>;

fn v(a: [f64; 3]) -> Vector3<f64> {
    Vector3::from(a)
}

fn quintic(tau: f64) -> f64 {
    let t = tau.clamp(0.0, 1.0);
    t * t * t * (10.0 - 15.0 * t + 6.0 * t * t)
}

/// Stance index at t from the transition times alone.
fn stance_at(p: &PlanJson, t: f64) -> usize {
    p.transitions.iter().filter(|&&tr| t >= tr).count()
}

/// End-effector reference of `limb` at t, from stances, transitions and swing points only.
fn ee_reference(p: &PlanJson, limb: &str, t: f64) -> Option<Vector3<f64>> {
    let stance = &p.stances[stance_at(p, t)];
    if let Some(c) = stance.contacts.iter().find(|c| c.limb == limb) {
        return Some(v(c.position));
    }
    let vmax = v(p.robot.limbs[limb].v_max);
    for s in p.swings.iter().filter(|s| s.limb == limb) {
        if t < s.t_start || t >= s.t_end {
            continue;
        }
        // Piece durations in proportion to 15/8 · max_axis |Δp|/v_max (Sec. V-B).
        let mins: Vec<f64> = s
            .points
            .windows(2)
            .map(|w| {
                let d = (v(w[1]) - v(w[0])).abs();
                15.0 / 8.0 * (d.x / vmax.x).max(d.y / vmax.y).max(d.z / vmax.z)
            })
            .collect();
        let sum: f64 = mins.iter().sum();
        let mut t0 = s.t_start;
        for (k, m) in mins.iter().enumerate() {
            let tk = (s.t_end - s.t_start) * m / sum;
            if t < t0 + tk || k + 1 == mins.len() {
                let (a, b) = (v(s.points[k]), v(s.points[k + 1]));
                return Some(a + quintic((t - t0) / tk) * (b - a));
            }
            t0 += tk;
        }
    }
    None
}

/// Joint limit check by eq. (23) inverted here: d = |r|, β = asin(r_y/d), α = atan2(−r_x, −r_z).
fn within_limits(p: &PlanJson, limb: &str, com: &Vector3<f64>, target: &Vector3<f64>) -> bool {
    let l = &p.robot.limbs[limb];
    let r = target - com - v(l.joint_offset);
    let d = r.norm();
    let beta = (r.y / d).asin();
    let alpha = (-r.x).atan2(-r.z);
    // FK of the inverted configuration reproduces the target.
    let fk = com
        + v(l.joint_offset)
        + Vector3::new(
            -d * alpha.sin() * beta.cos(),
            d * beta.sin(),
            -d * alpha.cos() * beta.cos(),
        );
    assert!((fk - target).norm() < 1e-12);
    let alpha_ok = beta.cos() < 1e-9 || (l.q_min[0] <= alpha && alpha <= l.q_max[0]);
    alpha_ok && l.q_min[1] <= beta && beta <= l.q_max[1] && l.q_min[2] <= d && d <= l.q_max[2]
}

fn stance_contacts(p: &PlanJson, i: usize) -> Vec<WrenchContact> {
    p.stances[i]
        .contacts
        .iter()
        .map(|c| {
            let l = &p.robot.limbs[&c.limb];
            WrenchContact {
                position: v(c.position),
                rotation: Matrix3::from_row_slice(&c.rotation),
                limits: ContactLimits {
                    mu: l.mu,
                    fz_min: l.fz_min,
                    fz_max: l.fz_max,
                    tau_z_max: l.tau_z_max,
                    cop_min: l.cop_min,
                    cop_max: l.cop_max,
                },
            }
        })
        .collect()
}

fn w_div(
    p: &PlanJson,
    solver: &mut ClarabelSolver,
    stance: usize,
    com: [f64; 3],
    acc: [f64; 3],
) -> f64 {
    let (m, g) = (p.robot.mass, p.robot.gravity);
    let contacts = stance_contacts(p, stance);
    let problem = WrenchProblem {
        contacts: &contacts,
        com: v(com),
        w_d: Vector6::new(m * acc[0], m * acc[1], m * (acc[2] + g), 0.0, 0.0, 0.0),
        q_diag: p.planner.q_diag,
    };
    solver.solve(&problem).w_div_norm()
}

fn recheck(file: &str) {
    let scenario = common::shipped(file);
    let outcome = plan(&scenario, &PlanOptions::default(), &mut |_| {});
    assert!(outcome.feasible, "{file}: {:?}", outcome.failure);
    // Through text, as a user of the file would read it.
    let text = serde_json::to_string(&outcome.to_json(&scenario)).unwrap();
    let p: PlanJson = serde_json::from_str(&text).unwrap();
    assert!(p.feasible);

    // The VRP plan alternates fixed and transition segments over the stances' VRPs.
    assert_eq!(p.segments.len(), 2 * p.stances.len() - 1);
    let mut start = 0.0;
    for (j, s) in p.segments.iter().enumerate() {
        let (a, b) = if j % 2 == 0 {
            (j / 2, j / 2)
        } else {
            (j / 2, j / 2 + 1)
        };
        // Except the very first VRP: solved so that the plan starts at rest (ξ_d(0) = x_0).
        if j > 0 {
            assert_eq!(s.vrp_start, p.stances[a].vrp);
        }
        assert_eq!(s.vrp_end, p.stances[b].vrp);
        assert!((s.start_time - start).abs() < 1e-12);
        assert!(s.duration >= p.planner.t_min - 1e-12);
        start += s.duration;
    }
    assert!((start - p.total).abs() < 1e-9);
    // Each transition lies in its transition segment.
    for (i, &t) in p.transitions.iter().enumerate() {
        let s = &p.segments[2 * i + 1];
        assert!(t >= s.start_time && t <= s.start_time + s.duration);
    }

    let specs: Vec<SegmentSpec> = p
        .segments
        .iter()
        .map(|s| SegmentSpec {
            duration: s.duration,
            vrp_start: v(s.vrp_start),
            vrp_end: v(s.vrp_end),
        })
        .collect();
    let traj = Trajectory::new(p.b, v(p.x0), v(p.xi_end), &specs).unwrap();
    let n = (p.total / p.planner.dt + 1e-9).floor() as usize + 1;
    assert_eq!(p.samples.len(), n);

    let mut solver = ClarabelSolver::new();
    let mut worst_w_div: f64 = 0.0;
    let mut prev: Option<(f64, EeMap)> = None;
    for (k, s) in p.samples.iter().enumerate() {
        assert!((s.t - k as f64 * p.planner.dt).abs() < 1e-12);
        let r = traj.eval(s.t);
        for (got, want) in [
            (s.com, r.com),
            (s.com_vel, r.com_vel),
            (s.com_acc, r.com_acc),
            (s.dcm, r.dcm),
            (s.vrp, r.vrp),
        ] {
            assert!((v(got) - want).norm() < 1e-12, "{file}: sample {k}");
        }
        assert_eq!(s.stance, stance_at(&p, s.t), "{file}: stance at sample {k}");
        for (limb, ee) in &s.ee {
            let want = ee_reference(&p, limb, s.t);
            match (ee, want) {
                (None, None) => {}
                (Some(e), Some(w)) => {
                    assert!((v(*e) - w).norm() < 1e-12, "{file}: {limb} at t = {}", s.t);
                    assert!(
                        within_limits(&p, limb, &v(s.com), &w),
                        "{file}: {limb} IK at t = {}",
                        s.t
                    );
                }
                _ => panic!("{file}: {limb} reference presence differs at t = {}", s.t),
            }
        }
        // Swing speeds from finite differences of the references stay within v_max.
        if let Some((t0, ee0)) = &prev {
            for (limb, ee) in &s.ee {
                if let (Some(a), Some(b)) = (ee0[limb], ee) {
                    let vel = (v(*b) - v(a)) / (s.t - t0);
                    let vmax = v(p.robot.limbs[limb].v_max);
                    for i in 0..3 {
                        assert!(
                            vel[i].abs() <= vmax[i] * (1.0 + 1e-9),
                            "{file}: {limb} speed"
                        );
                    }
                }
            }
        }
        prev = Some((s.t, s.ee.clone()));
        let wd = w_div(&p, &mut solver, s.stance, s.com, s.com_acc);
        worst_w_div = worst_w_div.max(wd);
        assert!(
            wd <= p.planner.w_div_max + 1e-6,
            "{file}: |w_div| = {wd} at t = {}",
            s.t
        );
    }
    for (i, &t) in p.transitions.iter().enumerate() {
        let r = traj.eval(t);
        let (com, acc) = (
            [r.com.x, r.com.y, r.com.z],
            [r.com_acc.x, r.com_acc.y, r.com_acc.z],
        );
        for stance in [i, i + 1] {
            let wd = w_div(&p, &mut solver, stance, com, acc);
            assert!(
                wd <= p.planner.w_div_max + 1e-6,
                "{file}: transition {i}, stance {stance}"
            );
        }
    }
    eprintln!(
        "{file}: {} samples re-checked, total {:.3} s, largest |w_div| {worst_w_div:.3e}",
        p.samples.len(),
        p.total
    );
}

#[test]
fn step_over_plan_rechecks() {
    recheck("step_over.yaml");
}

#[test]
fn wall_lean_plan_rechecks() {
    recheck("wall_lean.yaml");
}
