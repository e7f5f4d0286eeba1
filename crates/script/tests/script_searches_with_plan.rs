//! A script can plan and inspect the outcome: starting from a VRP 40 cm ahead of the ankles
//! (the wrench is infeasible for a standing stance), it moves the VRP back in 5 cm steps until
//! the plan is feasible, and returns that scenario. Standing on both feet the CoM rest
//! position must lie over the soles (x ≤ 0.11 m) with the default robustness margin of 2 cm to
//! spare (x ≤ 0.09 m), so the search stops at x = 0.05 m.

use std::cell::RefCell;
use std::path::Path;
use std::rc::Rc;

use mcdcm_script::{Params, ScriptOptions, run_script_text};

#[test]
fn moving_the_vrp_back_until_feasible() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scripts/search.rhai");
    let text = r#"
let s = scenario("search");
s.robot("../scenarios/robots/toro.yaml");
let r = s.contact("r", "foot_r", vec3(0, -0.113, 0));
let l = s.contact("l", "foot_l", vec3(0, 0.113, 0));
s.stance([r, l], vec3(0.40, 0, 0.9));
s.durations([1.0]);
let x = 0.40;
let p = s.plan();
while !p.feasible {
    print(`x = ${x}: ${p.constraint} at stance ${p.failure_stance}`);
    x -= 0.05;
    s.set_vrp(0, vec3(x, 0, 0.9));
    s.x0(vec3(x, 0, 0.9));
    p = s.plan();
}
print(`x = ${x}: feasible, total ${p.total} s, ${p.durations.len()} segments`);
s
"#;
    let lines = Rc::new(RefCell::new(Vec::<String>::new()));
    let sink = lines.clone();
    let options = ScriptOptions {
        on_print: Some(Rc::new(move |l: &str| {
            sink.borrow_mut().push(l.to_string())
        })),
        ..ScriptOptions::default()
    };
    let s =
        run_script_text(text, &path, &Params::new(), &options).unwrap_or_else(|e| panic!("{e}"));
    let x = s.vrps[0].x;
    assert!((x - 0.05).abs() < 1e-9, "stopped at x = {x}");
    let lines = lines.borrow();
    assert_eq!(lines.len(), 8, "{lines:?}");
    assert!(
        lines[0].starts_with("x = 0.4: wrench at stance 0"),
        "{}",
        lines[0]
    );
    assert!(
        lines[6].starts_with("x = 0.1") && lines[6].contains("wrench"),
        "{}",
        lines[6]
    );
    assert!(lines[7].contains("feasible, total 1"), "{}", lines[7]);
    assert!(lines[7].contains("1 segments"), "{}", lines[7]);
}
