//! Finite but extreme numbers are rejected with the field, its range and the value (every
//! number has a documented physical range, `docs/scenario-format.md`), values at the edges of
//! the ranges plan to an outcome, and a non-finite trajectory met by the checker (which the
//! ranges rule out) is an infeasible outcome, not a panic.

mod common;

use std::path::Path;

use mcdcm_planner::checker::{Checker, Mode};
use mcdcm_planner::{Constraint, PlanOptions, ScenarioSpec, SolverKind, build_scenario, plan};
use mcdcm_robot::ConfigErrorKind;

const HEAD: &str = "name: t
robot: robots/toro.yaml
contacts:
  r: {limb: foot_r, position: [0, -0.113, 0]}
  l: {limb: foot_l, position: [0, 0.113, 0]}
";

fn two_stances(vrp_z: &str) -> String {
    format!(
        "{HEAD}stances:\n  - {{contacts: [r, l], vrp: [0.03, 0, 0.9]}}\n  - {{contacts: [r, l], vrp: [0.03, 0, {vrp_z}]}}\n"
    )
}

/// The field and message of a value error.
fn invalid(text: &str) -> (String, String) {
    let e = common::scenario_from(text).expect_err("must be rejected");
    match e.kind {
        ConfigErrorKind::Invalid { field, message } => (field, message),
        k => panic!("expected an invalid value, got {k:?}"),
    }
}

#[test]
fn extreme_vrp_heights_are_out_of_range() {
    for z in ["1e306", "-1e308"] {
        let (field, msg) = invalid(&two_stances(z));
        assert_eq!(field, "stances[1].vrp");
        assert!(msg.contains("[-1000, 1000] m"), "{msg}");
        assert!(msg.contains(z), "{msg}");
    }
}

#[test]
fn extreme_durations_are_out_of_range() {
    let base = two_stances("0.9");
    let (field, msg) = invalid(&format!("{base}durations: [1, 1e-80, 1]\n"));
    assert_eq!(field, "durations[1]");
    assert!(
        msg.contains("[0.001, 1000] s") && msg.contains("1e-80"),
        "{msg}"
    );
    let (field, _) = invalid(&format!("{base}durations: [1e308, 1e308, 1e308]\n"));
    assert_eq!(field, "durations[0]");
    let (field, msg) = invalid(&format!("{base}durations: [1, 1e9, 1]\n"));
    assert_eq!(field, "durations[1]");
    assert!(msg.contains("1e9"), "{msg}");
}

#[test]
fn extreme_planner_parameters_are_out_of_range() {
    let stances = "stances:\n  - {contacts: [r, l], vrp: [0.03, 0, 0.9]}\n";
    for (planner, field) in [
        ("t_max: 1e308", "planner.t_max"),
        ("t_min: 1e-300", "planner.t_min"),
        ("dt: 1e-9", "planner.dt"),
        ("w_div_max: 1e300", "planner.w_div_max"),
        ("mutation: 1e300", "planner.mutation"),
        ("q_diag: [1, 1, 1, 1, 1, 1e300]", "planner.q_diag"),
        ("candidates: 100000000000", "planner.candidates"),
        ("i_max: 100000000000", "planner.i_max"),
    ] {
        let (f, msg) = invalid(&format!("{HEAD}planner: {{{planner}}}\n{stances}"));
        assert_eq!(f, field, "{planner}: {msg}");
        assert!(
            msg.contains("within") || msg.contains("..="),
            "{planner}: {msg}"
        );
    }
}

#[test]
fn extreme_environment_and_contact_values_are_out_of_range() {
    let stances = "stances:\n  - {contacts: [r, l], vrp: [0.03, 0, 0.9]}\n";
    for (env, field) in [
        ("{type: ground, height: -1e300}", "environment[0].height"),
        (
            "{type: sphere, center: [0, 0, 1e300], radius: 0.1}",
            "environment[0].center",
        ),
        (
            "{type: sphere, center: [3, 0, 0], radius: 1e-300}",
            "environment[0].radius",
        ),
        (
            "{type: box, center: [3, 0, 0], size: [1, 1e300, 1]}",
            "environment[0].size",
        ),
        (
            "{type: box, center: [3, 0, 0], size: [1, 1, 1], rpy_deg: [0, 0, 1e20]}",
            "environment[0].rpy_deg",
        ),
    ] {
        let (f, msg) = invalid(&format!("{HEAD}environment:\n  - {env}\n{stances}"));
        assert_eq!(f, field, "{env}: {msg}");
    }
    let text = format!("{HEAD}{stances}").replace("[0, 0.113, 0]", "[0, 0.113, 1e200]");
    let (f, _) = invalid(&text);
    assert_eq!(f, "contacts.l.position");
    let (f, _) = invalid(&format!("{HEAD}{stances}x0: [0, 0, 1e300]\n"));
    assert_eq!(f, "x0");
    let (f, _) = invalid(&format!("{HEAD}{stances}xi_end: [-1e300, 0, 0.9]\n"));
    assert_eq!(f, "xi_end");
}

#[test]
fn a_script_built_duration_of_1e_320_s_is_rejected_by_build_scenario() {
    // Scripts build a ScenarioSpec and validate it with build_scenario, like files.
    let text = format!("{}durations: [1, 1, 1]\n", two_stances("0.9"));
    let mut spec: ScenarioSpec = serde_yaml::from_str(&text).unwrap();
    spec.durations = Some(vec![1.0, 1e-320, 1.0]);
    let path = common::root().join("scenarios/script.rhai");
    let e = build_scenario(spec, &path).expect_err("must be rejected");
    assert!(
        matches!(&e.kind, ConfigErrorKind::Invalid { field, message }
            if field == "durations[1]" && message.contains("1e-320")),
        "{e}"
    );
}

#[test]
fn values_at_the_edges_of_the_ranges_plan_to_an_outcome() {
    // Shortest and longest durations, the highest VRP, a tiny Δt on a short plan, the
    // extremes of the search's duration bounds: each ends in an outcome (feasible or not).
    let cases = [
        format!("{}durations: [0.001, 0.001, 0.001]\n", two_stances("1000")),
        format!("{}durations: [1000, 1000, 1000]\n", two_stances("-1000")),
        format!(
            "{}planner: {{dt: 0.0001}}\ndurations: [0.01, 0.01, 0.01]\n",
            two_stances("0.9")
        ),
        format!(
            "{}planner: {{t_min: 0.001, t_max: 1000, i_max: 2, candidates: 2, elites: 1, dt: 1}}\n",
            two_stances("0.9")
        ),
    ];
    for text in &cases {
        let s = common::scenario_from(text).unwrap_or_else(|e| panic!("{e}\n{text}"));
        let o = plan(&s, &PlanOptions::default(), &mut |_| {});
        let json = o.to_json(&s);
        assert_eq!(json.feasible, o.feasible);
        if let Some(f) = &o.failure {
            assert!(!f.to_string().is_empty());
        }
        for sample in &json.samples {
            assert!(sample.com.iter().all(|c| c.is_finite()), "{text}");
        }
    }
}

#[test]
fn extreme_robot_constants_are_out_of_range() {
    let robot = std::fs::read_to_string(common::root().join("scenarios/robots/toro.yaml")).unwrap();
    for (from, to, field) in [
        ("gravity: 9.81", "gravity: 1e-300", "gravity"),
        ("dz_vrp: 0.9", "dz_vrp: 1e300", "dz_vrp"),
        ("mass: 76.4", "mass: 1e300", "mass"),
    ] {
        let text = robot.replace(from, to);
        let e = mcdcm_robot::parse_robot(&text, Path::new("r.yaml")).expect_err(to);
        assert!(
            matches!(&e.kind, ConfigErrorKind::Invalid { field: f, message } if f == field && message.contains("within")),
            "{e}"
        );
    }
}

#[test]
fn a_non_finite_trajectory_in_the_checker_is_an_infeasible_outcome() {
    // The scenario's ranges keep durations ≥ 1e-3 s; called directly with 1e-80 s, the checker
    // meets overflowing coefficients (γ1 ∝ (b/T)⁴) and reports them instead of panicking.
    let s = common::scenario_from(&two_stances("0.95")).unwrap();
    for solver in [SolverKind::ActiveSet, SolverKind::Clarabel] {
        let mut c = Checker::new(&s, solver);
        let e = c.evaluate(&[1.0, 1e-80, 1.0], Mode::Count);
        assert!(!e.feasible);
        let f = e.failure.expect("a failure");
        assert!(matches!(f.constraint, Constraint::NonFinite { .. }), "{f}");
        assert!(f.to_string().contains("not finite"), "{f}");
        assert_eq!(e.transitions.len(), 1);
        // A valid candidate afterwards is checked normally.
        let e = c.evaluate(&[1.0, 1.0, 1.0], Mode::Count);
        assert!(
            e.failure
                .is_none_or(|f| !matches!(f.constraint, Constraint::NonFinite { .. }))
        );
    }
}
