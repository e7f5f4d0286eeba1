//! Scripts may build stances without VRPs (`s.stance(contacts)`, `s.attach(c)`,
//! `s.release(c)`, `s.step(from, to)`); the planner places them where the static margin is
//! largest. `scripts/walk.rhai` gives none and plans; `s.vrp(i)` of such a stance is an error
//! before `plan()`, the placed VRP after it, and an error again once the scenario changed.

use std::path::{Path, PathBuf};

use mcdcm_planner::{PlanOptions, plan};
use mcdcm_script::{Params, ScriptOptions, load_any, run_script_text};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

#[test]
fn walk_gives_no_vrps_and_plans() {
    let text = std::fs::read_to_string(root().join("scripts/walk.rhai")).unwrap();
    // Only the forms without VRPs: no vec3 at CoM height is passed to a stance.
    assert!(!text.contains("s.stance([name.foot_r, name.foot_l],"));
    let s = load_any(&root().join("scripts/walk.rhai"), &Params::new()).unwrap();
    assert!(s.vrp_auto.iter().all(|&a| a), "{:?}", s.vrp_auto);
    // Single supports over the middle of the stance sole, double supports between the soles.
    let v = &s.vrps;
    assert!(
        (v[1].x - 0.03).abs() < 1e-6 && (v[1].y - 0.113).abs() < 1e-6,
        "{:?}",
        v[1]
    );
    assert!(
        (v[0].x - 0.03).abs() < 1e-6 && v[0].y.abs() < 1e-6,
        "{:?}",
        v[0]
    );
    assert!(s.static_margins.iter().all(|h| h.unwrap() > 0.03));
    let o = plan(&s, &PlanOptions::default(), &mut |_| {});
    assert!(o.feasible, "{:?}", o.failure);
}

fn run(body: &str) -> Result<mcdcm_planner::Scenario, String> {
    let text = format!(
        "let s = scenario(\"t\");\ns.robot(\"../scenarios/robots/toro.yaml\");\n\
         let r = s.contact(\"r\", \"foot_r\", vec3(0, -0.113, 0));\n\
         let l = s.contact(\"l\", \"foot_l\", vec3(0, 0.113, 0));\n\
         let h = s.contact(\"h\", \"hand_l\", vec3(0.25, 0.45, 0.85));\n\
         s.stance([r, l]);\n{body}\ns\n"
    );
    run_script_text(
        &text,
        &root().join("scripts/t.rhai"),
        &Params::new(),
        &ScriptOptions::default(),
    )
    .map_err(|e| e.to_string())
}

#[test]
fn vrp_of_a_placed_stance_needs_a_plan_first() {
    let e = run("let v = s.vrp(0);").unwrap_err();
    assert!(e.contains("stance 0 has no vrp yet"), "{e}");
    assert!(e.contains("s.plan()"), "{e}");

    let s = run(
        "s.attach(h);\ns.durations([1.0, 1.0, 1.0]);\nlet p = s.plan();\n\
         if !p.vrp_auto[1] { throw \"not auto\"; }\n\
         let v = s.vrp(1);\nif v != p.vrps[1] { throw `${v} vs ${p.vrps[1]}`; }\n\
         if p.static_margins[1] < 0.05 { throw `margin ${p.static_margins[1]}`; }\n\
         s.set_vrp(0, v);",
    )
    .unwrap();
    // set_vrp gave stance 0 the VRP placed for stance 1.
    assert!(!s.vrp_auto[0] && s.vrp_auto[1]);
    assert_eq!(s.vrps[0], s.vrps[1]);

    let e =
        run("s.durations([1.0]);\nlet p = s.plan();\ns.attach(h);\nlet v = s.vrp(0);").unwrap_err();
    assert!(e.contains("changed since the last plan()"), "{e}");
}

#[test]
fn step_and_release_forms_without_vrps_build_placed_stances() {
    let s = run(
        "let r1 = s.contact(\"r1\", \"foot_r\", vec3(0.2, -0.113, 0));\n\
         s.step(r, r1);\ns.attach(h);\ns.release(h);",
    )
    .unwrap();
    assert_eq!(s.stance_count(), 5);
    assert!(s.vrp_auto.iter().all(|&a| a));
    // The swing stance stands on the left sole.
    assert!((s.vrps[1].y - 0.113).abs() < 1e-6, "{:?}", s.vrps[1]);
}

#[test]
fn a_stance_that_cannot_stand_still_is_a_script_error_at_its_line() {
    let e = run("s.release(r);\ns.release(l);").unwrap_err();
    // Releasing both feet leaves no contact: the builder refuses that already.
    assert!(e.contains("without contacts"), "{e}");
    let e = run("s.attach(h);\ns.release(r);\ns.release(l);").unwrap_err();
    assert!(e.contains("cannot stand still"), "{e}");
    assert!(e.contains("stances[3]"), "{e}");
    assert!(e.contains("t.rhai:9:"), "{e}");
}
