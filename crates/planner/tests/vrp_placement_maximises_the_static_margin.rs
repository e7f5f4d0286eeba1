//! Automatic VRP placement (`planner::vrp_placement`): a stance without `vrp` gets the point of
//! largest static margin at its CoM height. Physics expected: for two flat feet side by side the
//! CoP moves by exactly δ when the VRP is off by δ (z = Δz_vrp = g b²), so the optimum is the
//! middle of the soles, (0.03, 0, 0.9) m, with margin 0.08 m (half the 0.16 m sole length); the
//! reported margin is tight (passes at h*, fails at 1.05 h* for every CoM position of a dense
//! grid, checked with the clarabel wrench QP, independent of the placement's LP); random
//! offsets inside the square are realisable with zero divergence (|w_div| ≤ 1e-6).

mod common;

use std::time::Instant;

use mcdcm_planner::vrp_placement::{
    nearest_point_with_margin, place_vrp, stance_contacts, static_margin_at, support_centre,
};
use mcdcm_planner::{SolverKind, parse_scenario, plan, reference_wrench};
use mcdcm_robot::{Contact, Limb, LimitCheck, RobotModel, Stance, load_robot};
use mcdcm_wrench::{ClarabelSolver, WrenchContact, WrenchProblem, WrenchSolver};
use nalgebra::{Matrix3, Vector3};

/// Divergence below which a wrench counts as realisable (N, N·m): far below w_div,max = 1.
const REALISABLE: f64 = 1e-6;

fn toro() -> RobotModel {
    load_robot(&common::root().join("scenarios/robots/toro.yaml")).unwrap()
}

fn contact(name: &str, limb: Limb, p: [f64; 3]) -> Contact {
    Contact {
        name: name.into(),
        limb,
        position: Vector3::from(p),
        rotation: Matrix3::identity(),
    }
}

fn two_feet() -> Stance {
    Stance {
        contacts: vec![
            contact("r", Limb::FootR, [0.0, -0.113, 0.0]),
            contact("l", Limb::FootL, [0.0, 0.113, 0.0]),
        ],
    }
}

/// step_over's σ3: left foot and left hand on the table.
fn foot_and_hand() -> Stance {
    Stance {
        contacts: vec![
            contact("foot_l", Limb::FootL, [0.0, 0.113, 0.0]),
            contact("hand_l", Limb::HandL, [0.25, 0.45, 0.85]),
        ],
    }
}

/// Largest |w_div| of the clarabel wrench QP over the VRP offsets `offsets` at CoM `p`: the
/// CoM acceleration is −δ/b² (eq. 12), the desired wrench that of the planner's QP.
fn worst_divergence(
    solver: &mut ClarabelSolver,
    robot: &RobotModel,
    contacts: &[WrenchContact],
    p: &Vector3<f64>,
    offsets: &[(f64, f64)],
) -> f64 {
    let b2 = robot.time_constant().powi(2);
    offsets
        .iter()
        .map(|&(dx, dy)| {
            let acc = Vector3::new(-dx / b2, -dy / b2, 0.0);
            let problem = WrenchProblem {
                contacts,
                com: *p,
                w_d: reference_wrench(robot.mass, robot.gravity, &acc),
                q_diag: [1e2, 1e2, 1e2, 1e3, 1e3, 1e3],
            };
            let s = solver.solve(&problem);
            if s.status == mcdcm_wrench::SolveStatus::Solved {
                s.w_div_norm()
            } else {
                f64::INFINITY
            }
        })
        .fold(0.0, f64::max)
}

fn corners(h: f64) -> [(f64, f64); 4] {
    [(h, h), (h, -h), (-h, h), (-h, -h)]
}

/// A SplitMix64 stream of numbers in [−1, 1).
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        2.0 * ((z >> 11) as f64 / (1u64 << 53) as f64) - 1.0
    }
}

#[test]
fn two_feet_optimum_is_the_middle_of_the_soles_with_margin_eight_centimetres() {
    let robot = toro();
    let z = robot.dz_vrp;
    let p = place_vrp(&robot, &two_feet(), z).unwrap();
    // Symmetric between the feet, in the middle of the soles' length (x ∈ [−0.05, 0.11] m).
    assert!((p.vrp.x - 0.03).abs() < 1e-6, "{:?}", p.vrp);
    assert!(p.vrp.y.abs() < 1e-6, "{:?}", p.vrp);
    assert_eq!(p.vrp.z, z);
    // The CoP runs over the square of half-width h around p: h* = 0.16 m / 2.
    assert!((p.static_margin - 0.08).abs() < 2e-6, "{}", p.static_margin);
    assert!((p.best_margin - 0.08).abs() < 2e-6, "{}", p.best_margin);
    // The mirrored stance (feet swapped in the list) gives the same point bit for bit.
    let mut swapped = two_feet();
    swapped.contacts.reverse();
    assert_eq!(place_vrp(&robot, &swapped, z).unwrap(), p);
}

fn check_tight(robot: &RobotModel, stance: &Stance, z: f64) {
    let placed = place_vrp(robot, stance, z).unwrap();
    let contacts = stance_contacts(robot, stance);
    let (p, h) = (placed.vrp, placed.static_margin);
    assert!(h > 0.01, "margin {h}");
    let mut solver = ClarabelSolver::new();

    // At p* the square of half-width h (a hair inside, for the LP's own tolerance) is realisable.
    let inside = h * (1.0 - 1e-5);
    let w = worst_divergence(&mut solver, robot, &contacts, &p, &corners(inside));
    assert!(w <= REALISABLE, "corners at h* fail: |w_div| = {w:e}");
    let mut rng = Rng(7);
    let offsets: Vec<(f64, f64)> = (0..100)
        .map(|_| (inside * rng.next(), inside * rng.next()))
        .collect();
    let w = worst_divergence(&mut solver, robot, &contacts, &p, &offsets);
    assert!(w <= REALISABLE, "random offsets fail: |w_div| = {w:e}");

    // At 1.05 h* no CoM position holds the whole square: the LP finds none ...
    let beyond = 1.05 * placed.best_margin;
    assert!(nearest_point_with_margin(robot, &contacts, z, beyond).is_none());
    // ... and neither does the QP on a dense grid covering the support (11 mm spacing), while
    // at half the margin the same grid has points that pass (the grid is not vacuous).
    let o = support_centre(&contacts, z);
    let (mut passing_half, mut points) = (0, 0);
    for i in 0..=40 {
        for j in 0..=40 {
            let q = Vector3::new(
                o.x - 0.22 + 0.011 * i as f64,
                o.y - 0.22 + 0.011 * j as f64,
                z,
            );
            points += 1;
            let w = worst_divergence(&mut solver, robot, &contacts, &q, &corners(beyond));
            assert!(w > REALISABLE, "({q:?}) holds 1.05 h* = {beyond}: {w:e}");
            let w = worst_divergence(&mut solver, robot, &contacts, &q, &corners(0.5 * h));
            passing_half += usize::from(w <= REALISABLE);
        }
    }
    assert!(passing_half > 0, "no grid point of {points} holds h*/2");
}

#[test]
fn reported_margin_is_tight_for_two_feet() {
    let robot = toro();
    check_tight(&robot, &two_feet(), robot.dz_vrp);
}

#[test]
fn reported_margin_is_tight_for_a_foot_and_a_hand() {
    let robot = toro();
    check_tight(&robot, &foot_and_hand(), robot.dz_vrp);
}

#[test]
fn margin_of_a_given_point_is_tight() {
    // step_over's hand-placed σ3 VRP: the LP's margin passes, 5 % more fails, with the QP.
    let robot = toro();
    let contacts = stance_contacts(&robot, &foot_and_hand());
    let p = Vector3::new(0.04, 0.10, 0.90);
    let h = static_margin_at(&robot, &contacts, &p).unwrap();
    let mut solver = ClarabelSolver::new();
    let w = worst_divergence(
        &mut solver,
        &robot,
        &contacts,
        &p,
        &corners(h * (1.0 - 1e-5)),
    );
    assert!(w <= REALISABLE, "{w:e}");
    let w = worst_divergence(&mut solver, &robot, &contacts, &p, &corners(1.05 * h));
    assert!(w > REALISABLE, "{w:e}");
    // A point the stance cannot hold at rest at all has no margin.
    assert_eq!(
        static_margin_at(&robot, &contacts, &Vector3::new(0.6, 0.1, 0.9)),
        None
    );
}

#[test]
fn the_reach_restricts_the_placement_towards_the_support_centre() {
    // A left arm that reaches only 0.53 m: the statically best point of foot + hand (about
    // 0.54 m from the hand's shoulder) is out of reach, points nearer the support centre are not.
    let mut robot = toro();
    let full = place_vrp(&robot, &foot_and_hand(), 0.9).unwrap();
    robot.limbs[Limb::HandL.index()].q_max[2] = 0.53;
    let stance = foot_and_hand();
    let hand = &stance.contacts[1].position;
    let check = LimitCheck::new(robot.limb(Limb::HandL));
    assert!(
        !check.reaches(&full.vrp, hand),
        "test premise: p* out of reach"
    );
    let r = place_vrp(&robot, &stance, 0.9).unwrap();
    assert!(check.reaches(&r.vrp, hand), "{:?}", r.vrp);
    // It moved (towards the hand), and its margin is at most the unrestricted one; here the
    // margin is flat along that direction (0.057 m either way).
    assert!((r.vrp - full.vrp).norm() > 5e-3);
    assert!(r.static_margin <= full.static_margin + 1e-9);
    assert!(r.static_margin > 0.0);
    assert_eq!(r.best_margin, full.best_margin);
}

#[test]
fn paper_scenarios_without_vrps_plan_feasibly_with_larger_margins() {
    for name in ["step_over.yaml", "wall_lean.yaml"] {
        let path = common::root().join("scenarios").join(name);
        let text = std::fs::read_to_string(&path).unwrap();
        let stripped = mcdcm_testkit::strip_vrps(&text);
        assert!(!stripped.contains("vrp:"), "{stripped}");
        let given = parse_scenario(&text, &path).unwrap();
        let start = Instant::now();
        let auto = parse_scenario(&stripped, &path).unwrap();
        let load_s = start.elapsed().as_secs_f64();
        let again = parse_scenario(&stripped, &path).unwrap();
        assert_eq!(
            auto.vrps, again.vrps,
            "{name}: placement is not deterministic"
        );
        assert!(auto.vrp_auto.iter().all(|&a| a));
        assert!(given.vrp_auto.iter().all(|&a| !a));

        let distinct = {
            let mut sets: Vec<Vec<&str>> = auto
                .stances
                .iter()
                .map(|s| {
                    let mut n: Vec<&str> = s.contacts.iter().map(|c| c.name.as_str()).collect();
                    n.sort();
                    n
                })
                .collect();
            sets.sort();
            sets.dedup();
            sets.len()
        };
        eprintln!(
            "{name}: loading with placement {:.3} s for {distinct} distinct stances \
             ({:.1} ms per stance)",
            load_s,
            1e3 * load_s / distinct as f64
        );
        for i in 0..auto.stances.len() {
            let (a, g) = (auto.vrps[i], given.vrps[i]);
            let (ha, hg) = (auto.static_margins[i].unwrap(), given.static_margins[i]);
            eprintln!(
                "  σ{}: auto ({:.4}, {:.4}, {:.3}) m, margin {:.1} mm | given ({:.3}, {:.3}, \
                 {:.3}) m, margin {} | moved {:.1} mm",
                i + 1,
                a.x,
                a.y,
                a.z,
                1e3 * ha,
                g.x,
                g.y,
                g.z,
                hg.map_or("none".into(), |h| format!("{:.1} mm", 1e3 * h)),
                1e3 * (a - g).norm()
            );
            // At the same height the placed point is at least as good as the hand-placed one.
            assert_eq!(a.z, g.z);
            assert!(ha >= hg.unwrap_or(0.0) - 1e-6, "σ{}: {ha} < {hg:?}", i + 1);
        }
        // Time and LP count of each distinct stance's placement alone.
        let mut seen: Vec<Vec<&str>> = Vec::new();
        for st in &auto.stances {
            let mut n: Vec<&str> = st.contacts.iter().map(|c| c.name.as_str()).collect();
            n.sort();
            if seen.contains(&n) {
                continue;
            }
            let t = Instant::now();
            let p = place_vrp(&auto.robot, st, auto.x0.z).unwrap();
            eprintln!(
                "  placing [{}]: {:.1} ms, {} LPs/QPs",
                n.join(", "),
                1e3 * t.elapsed().as_secs_f64(),
                p.solves
            );
            seen.push(n);
        }
        let options = common::options(SolverKind::ActiveSet);
        let o_auto = plan(&auto, &options, &mut |_| {});
        let o_given = plan(&given, &options, &mut |_| {});
        eprintln!(
            "  plan: auto {:.3} s (feasible {}), given {:.3} s (feasible {})",
            o_auto.total, o_auto.feasible, o_given.total, o_given.feasible
        );
        assert!(o_auto.feasible, "{name}: {:?}", o_auto.failure);
        // The plan file reports each stance's VRP, that it was placed, and its margin.
        let json = o_auto.to_json(&auto);
        for (i, s) in json.stances.iter().enumerate() {
            let v = auto.vrps[i];
            assert_eq!(s.vrp, [v.x, v.y, v.z]);
            assert!(s.vrp_auto);
            assert_eq!(s.static_margin, auto.static_margins[i]);
        }
        let json = o_given.to_json(&given);
        assert!(json.stances.iter().all(|s| !s.vrp_auto));
    }
}

#[test]
fn stances_that_cannot_stand_still_are_errors_naming_the_stance() {
    // A single hand carries at most f_z,max = 50 N of the 749.5 N weight.
    let text = "name: t\nrobot: robots/toro.yaml\ncontacts:\n  \
                r: {limb: foot_r, position: [0, -0.113, 0]}\n  \
                l: {limb: foot_l, position: [0, 0.113, 0]}\n  \
                h: {limb: hand_l, position: [0.3, 0.3, 1.0]}\n\
                stances:\n  - {contacts: [r, l]}\n  - {contacts: [h]}\n";
    let e = common::scenario_from(text).unwrap_err().to_string();
    assert!(e.contains("stances[1]"), "{e}");
    assert!(e.contains("σ2 (h)"), "{e}");
    assert!(e.contains("cannot stand still"), "{e}");
    assert!(e.contains("give it a vrp"), "{e}");
    // The same stance with a VRP is accepted (the planner may pass through it dynamically); its
    // static margin is reported as none.
    let with_vrp = text.replace("[h]}", "[h], vrp: [0.3, 0.3, 0.9]}");
    let s = common::scenario_from(&with_vrp).unwrap();
    assert_eq!(s.static_margins[1], None);
    assert_eq!(s.vrp_auto, vec![true, false]);

    // The CoM 1.3 m above the soles: no leg (d ≤ 1.1 m) reaches the ground.
    let high = "name: t\nrobot: robots/toro.yaml\ncontacts:\n  \
                r: {limb: foot_r, position: [0, -0.113, 0]}\n  \
                l: {limb: foot_l, position: [0, 0.113, 0]}\n\
                stances:\n  - {contacts: [r, l]}\nx0: [0.03, 0, 1.3]\n";
    let e = common::scenario_from(high).unwrap_err().to_string();
    assert!(e.contains("stances[0]"), "{e}");
    assert!(e.contains("does not reach the contact of foot_"), "{e}");
    assert!(e.contains("joint d"), "{e}");
}
