//! `mcdcm plan` prints one line per stance with its VRP, whether the planner placed it
//! (`auto`) or the scenario gave it (`given`), and its static margin in mm; the plan file
//! carries the same as `vrp`, `vrp_auto` and `static_margin` (m). A stance that cannot hold the
//! robot at rest and has no VRP is bad input (exit 1, nothing written).

mod common;

use common::{mcdcm, root, scratch};

#[test]
fn plan_prints_auto_or_given_and_the_static_margin() {
    let dir = scratch("vrp-lines");
    let scn = dir.join("s.yaml");
    let robot = root().join("scenarios/robots/toro.yaml");
    let head = format!(
        "name: two\nrobot: {}\ncontacts:\n  r: {{limb: foot_r, position: [0, -0.113, 0]}}\n  l: {{limb: foot_l, position: [0, 0.113, 0]}}\n",
        robot.display()
    );
    std::fs::write(
        &scn,
        format!("{head}stances:\n  - {{contacts: [r, l]}}\n  - {{contacts: [l], vrp: [0.03, 0.113, 0.9]}}\n"),
    )
    .unwrap();
    let json = dir.join("p.json");
    let out = mcdcm(&[
        "plan",
        scn.to_str().unwrap(),
        "--json",
        json.to_str().unwrap(),
        "-q",
    ]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{stdout}\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    // Two feet: the middle of the soles, margin 80 mm; the left sole alone: 35 mm (half its width).
    assert!(
        stdout.contains("σ1  vrp ( 0.030  0.000  0.900) m auto   static margin  80.0 mm"),
        "{stdout}"
    );
    assert!(
        stdout.contains("σ2  vrp ( 0.030  0.113  0.900) m given  static margin  35.0 mm"),
        "{stdout}"
    );
    let plan: serde_json::Value = serde_json::from_slice(&std::fs::read(&json).unwrap()).unwrap();
    let st = plan["stances"].as_array().unwrap();
    assert_eq!(st[0]["vrp_auto"], true);
    assert_eq!(st[1]["vrp_auto"], false);
    let h0 = st[0]["static_margin"].as_f64().unwrap();
    assert!((h0 - 0.08).abs() < 1e-5, "{h0}");
    assert!((st[0]["vrp"][0].as_f64().unwrap() - 0.03).abs() < 1e-6);

    // A single hand cannot hold the robot: bad input, nothing written.
    let bad = dir.join("bad.yaml");
    std::fs::write(
        &bad,
        format!("{head}  h: {{limb: hand_l, position: [0.3, 0.3, 1.0]}}\nstances:\n  - {{contacts: [r, l]}}\n  - {{contacts: [h]}}\n"),
    )
    .unwrap();
    let json = dir.join("bad.json");
    let out = mcdcm(&[
        "plan",
        bad.to_str().unwrap(),
        "--json",
        json.to_str().unwrap(),
        "-q",
    ]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("stances[1]") && stderr.contains("cannot stand still"),
        "{stderr}"
    );
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert!(!json.exists());
}
