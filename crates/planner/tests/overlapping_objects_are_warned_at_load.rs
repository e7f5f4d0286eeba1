//! An environment object over a contact (the planner ignores the environment, so the plan is
//! feasible but the robot would start inside the object) gives a warning at load naming the
//! contact and the object; the shipped scenarios give none.

mod common;

const HEAD: &str = "name: t
robot: robots/toro.yaml
contacts:
  r: {limb: foot_r, position: [0, -0.113, 0]}
  l: {limb: foot_l, position: [0, 0.113, 0]}
stances:
  - {contacts: [r, l], vrp: [0.03, 0, 0.9]}
";

fn warnings(environment: &str) -> Vec<String> {
    let s = common::scenario_from(&format!("{HEAD}environment:\n{environment}"))
        .expect("valid scenario");
    s.warnings.iter().map(|w| w.to_string()).collect()
}

#[test]
fn shipped_scenarios_have_no_warnings() {
    for name in ["step_over.yaml", "wall_lean.yaml"] {
        let s = common::shipped(name);
        assert!(s.warnings.is_empty(), "{name}: {:?}", s.warnings);
    }
}

#[test]
fn objects_beside_or_under_the_feet_give_no_warning() {
    let w = warnings(
        "  - {type: ground, height: 0.0}\n  - {type: box, name: step, center: [0.5, 0, 0.1], size: [0.3, 1, 0.2]}\n  - {type: box, name: floor_slab, center: [0, 0, -0.05], size: [2, 2, 0.1]}\n  - {type: sphere, name: ball, center: [0.4, -0.113, 0], radius: 0.15}\n",
    );
    assert!(w.is_empty(), "{w:?}");
}

#[test]
fn a_box_over_a_foot_is_warned() {
    let w = warnings(
        "  - {type: box, name: crate, center: [0.05, 0.113, 0.05], size: [0.3, 0.2, 0.2]}\n",
    );
    assert_eq!(w.len(), 1, "{w:?}");
    assert!(
        w[0].starts_with("contacts.l:") && w[0].contains("'crate' (environment[0])"),
        "{w:?}"
    );
    assert!(w[0].contains("inside"), "{w:?}");
}

#[test]
fn a_box_clipping_only_the_toes_is_warned() {
    // The contact point is clear, the sole (x up to 0.11 m ahead of the ankle) is not.
    let w = warnings(
        "  - {type: box, name: wall, center: [0.2, -0.113, 0.5], size: [0.2, 0.2, 1.0]}\n",
    );
    assert_eq!(w.len(), 1, "{w:?}");
    assert!(
        w[0].starts_with("contacts.r:") && w[0].contains("intersects"),
        "{w:?}"
    );
}

#[test]
fn a_sphere_over_a_foot_and_ground_above_the_feet_are_warned() {
    let w = warnings("  - {type: sphere, name: ball, center: [0.05, -0.113, 0.05], radius: 0.1}\n");
    assert_eq!(w.len(), 1, "{w:?}");
    assert!(
        w[0].starts_with("contacts.r:") && w[0].contains("'ball'"),
        "{w:?}"
    );
    let w = warnings("  - {type: ground, height: 0.02}\n");
    assert_eq!(w.len(), 2, "{w:?}");
    assert!(
        w.iter().all(|m| m.contains("the ground (environment[0])")),
        "{w:?}"
    );
}
