//! Every script in `scripts/` builds a scenario the planner finds feasible (active-set QP,
//! the scripts' seeds), with the stance structure its header promises.

use std::path::{Path, PathBuf};

use mcdcm_planner::{PlanOptions, PlanOutcome, Scenario, plan};
use mcdcm_robot::Limb;
use mcdcm_script::{Params, load_any};

fn script(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../scripts")
        .join(name)
}

fn load(name: &str, params: &[(&str, &str)]) -> Scenario {
    let p: Params = params
        .iter()
        .map(|(k, v)| (k.to_string(), v.to_string()))
        .collect();
    load_any(&script(name), &p).unwrap_or_else(|e| panic!("{e}"))
}

fn plan_feasible(s: &Scenario) -> PlanOutcome {
    let o = plan(s, &PlanOptions::default(), &mut |_| {});
    assert!(
        o.feasible,
        "{}: {}",
        s.name,
        o.failure.map(|f| f.to_string()).unwrap_or_default()
    );
    assert_eq!(o.durations.len(), s.segment_count());
    assert_eq!(o.transitions.len(), s.stance_count() - 1);
    o
}

#[test]
fn walk_takes_six_alternating_steps() {
    let s = load("walk.rhai", &[("steps", "6")]);
    // Double support, then per step a single support and a double support.
    assert_eq!(s.stance_count(), 1 + 2 * 6);
    for (i, st) in s.stances.iter().enumerate() {
        let feet = st.contacts.len();
        assert_eq!(feet, if i % 2 == 0 { 2 } else { 1 }, "stance {i}");
        assert!(st.contacts.iter().all(|c| c.limb.is_foot()), "hands free");
    }
    // The swing foot alternates, right first, and every step moves forward.
    for k in 0..6 {
        let single = &s.stances[1 + 2 * k];
        let stance_foot = single.contacts[0].limb;
        let expect = if k % 2 == 0 { Limb::FootL } else { Limb::FootR };
        assert_eq!(stance_foot, expect, "step {}", k + 1);
    }
    let last = s.stances.last().unwrap();
    let max_x = last
        .contacts
        .iter()
        .map(|c| c.position.x)
        .fold(f64::MIN, f64::max);
    assert!((max_x - 6.0 * 0.2).abs() < 1e-12, "front foot at {max_x} m");
    let o = plan_feasible(&s);
    assert!(o.total > 0.0 && o.total < 60.0, "total {} s", o.total);
}

#[test]
fn walk_step_count_follows_the_parameter() {
    for n in [1usize, 3] {
        let s = load("walk.rhai", &[("steps", &n.to_string())]);
        assert_eq!(s.stance_count(), 1 + 2 * n);
    }
    plan_feasible(&load("walk.rhai", &[("steps", "3"), ("length", "0.25")]));
}

#[test]
fn step_over_plans_feasibly() {
    let s = load("step_over.rhai", &[]);
    assert_eq!(s.stance_count(), 7);
    let o = plan_feasible(&s);
    assert!(o.total < 20.0, "total {} s", o.total);
}

#[test]
fn wall_lean_plans_feasibly_with_its_fixed_durations() {
    let s = load("wall_lean.rhai", &[]);
    assert_eq!(s.stance_count(), 3);
    assert_eq!(s.stances[1].contacts.len(), 4);
    let o = plan_feasible(&s);
    assert!((o.total - 7.0).abs() < 1e-9, "total {} s", o.total);
    let o = plan_feasible(&load("wall_lean.rhai", &[("hold", "3.0")]));
    assert!((o.total - 8.0).abs() < 1e-9, "total {} s", o.total);
}

#[test]
fn stairs_climb_with_the_hand_on_the_rail() {
    let s = load("stairs_handrail.rhai", &[]);
    let (stairs, rise) = (3.0, 0.10);
    // The feet end on the top stair.
    let last = s.stances.last().unwrap();
    for c in &last.contacts {
        assert!(c.limb.is_foot());
        assert!((c.position.z - stairs * rise).abs() < 1e-12, "{}", c.name);
    }
    // Every foot swing happens with the left hand on the rail.
    for (i, st) in s.stances.iter().enumerate() {
        if st.contacts.iter().filter(|c| c.limb.is_foot()).count() == 1 {
            let hand = st.contact_of(Limb::HandL);
            assert!(hand.is_some(), "stance {i}: a foot swings without the rail");
            let n = hand.unwrap().rotation.column(2).into_owned();
            assert!(n.z > 0.9 && n.x < 0.0, "rail normal {n}");
        }
    }
    // Each foot swing rises vertically to 5 cm above the next tread, crosses level, and
    // descends: the toe (ankle + 0.11 m) stays behind the stair's edge while rising.
    let foot_swings: Vec<_> = s.swings.iter().filter(|w| w.limb.is_foot()).collect();
    assert_eq!(foot_swings.len(), 2 * stairs as usize);
    for (i, w) in foot_swings.iter().enumerate() {
        let k = (i / 2 + 1) as f64;
        let (tread_z, edge_x) = (k * rise, k * 0.30 + 0.03 - 0.15);
        assert_eq!(w.via.len(), 2);
        for v in &w.via {
            assert!((v.z - (tread_z + 0.05)).abs() < 1e-12, "swing {i}: via {v}");
        }
        assert!(
            w.via[0].x + 0.11 < edge_x,
            "swing {i}: toe {} past the edge {edge_x}",
            w.via[0].x + 0.11
        );
    }
    let o = plan_feasible(&s);
    assert!(o.total < 60.0, "total {} s", o.total);
}
