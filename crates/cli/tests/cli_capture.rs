//! `mcdcm capture` end to end: on step_over it prints one table row and writes one JSON record
//! per (t, direction), with J_max = (m / b) s_max, the controller's margins and the stance of
//! each time; the table's numbers are the file's. Bad input (a time outside the plan, no or
//! too many directions, a non-finite time, an unreadable scenario, an output that is a folder)
//! is exit 1 with a message naming it and nothing written; an infeasible plan is exit 2, the
//! file written with the failure and no records.

mod common;

use common::{mcdcm, root, scratch};

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

#[test]
fn table_and_json_agree_on_step_over() {
    let dir = scratch("capture-ok");
    let json = dir.join("c.json");
    let out = mcdcm(&[
        "capture",
        "scenarios/step_over.yaml",
        "--t",
        "0.15,2.0",
        "--t",
        "3.7",
        "--directions",
        "4",
        "--json",
        json.to_str().unwrap(),
        "-q",
    ]);
    let stdout = text(&out.stdout);
    assert!(out.status.success(), "{stdout}\n{}", text(&out.stderr));
    assert!(out.stderr.is_empty(), "-q: {}", text(&out.stderr));
    let c: serde_json::Value = serde_json::from_slice(&std::fs::read(&json).unwrap()).unwrap();
    assert_eq!(c["format"], "mcdcm-capture");
    assert_eq!(c["version"], 1);
    assert_eq!(c["scenario"], "step_over");
    assert_eq!(c["seed"], 1);
    assert_eq!(c["feasible"], true);
    assert_eq!(c["margins"]["cop_margin"], 0.01);
    assert_eq!(c["margins"]["friction_scale"], 0.7);
    assert_eq!(c["margins"]["hand_friction_scale"], 0.6);
    let (m, b) = (c["mass"].as_f64().unwrap(), c["b"].as_f64().unwrap());
    assert_eq!(m, 76.4);
    assert!((b - (0.9f64 / 9.81).sqrt()).abs() < 1e-12);
    let transitions: Vec<f64> = c["transitions"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    let records = c["records"].as_array().unwrap();
    assert_eq!(records.len(), 12);
    let rows: Vec<&str> = stdout
        .lines()
        .filter(|l| l.trim_start().starts_with(|c: char| c.is_ascii_digit()))
        .collect();
    assert_eq!(rows.len(), 12, "{stdout}");
    for (k, (r, row)) in records.iter().zip(&rows).enumerate() {
        let t = [0.15, 2.0, 3.7][k / 4];
        let theta = std::f64::consts::FRAC_PI_2 * (k % 4) as f64;
        assert_eq!(r["t"].as_f64().unwrap(), t);
        assert!((r["direction"].as_f64().unwrap() - theta).abs() < 1e-12);
        let stance = transitions.iter().filter(|&&tr| t >= tr).count();
        assert_eq!(r["stance"].as_u64().unwrap() as usize, stance);
        let s_max = r["s_max"].as_f64().unwrap();
        let j_max = r["j_max"].as_f64().unwrap();
        assert!((0.0..=0.5).contains(&s_max));
        assert!((j_max - m * s_max / b).abs() < 1e-9);
        // t, σk, direction (deg), s_max (m), J_max (N·s), as the file has them.
        let cells: Vec<&str> = row.split_whitespace().collect();
        assert_eq!(cells[0], format!("{t:.3}"), "{row}");
        assert_eq!(cells[1], format!("σ{}", stance + 1), "{row}");
        assert_eq!(cells[2], format!("{:.1}", theta.to_degrees()), "{row}");
        assert_eq!(cells[3], format!("{s_max:.4}"), "{row}");
        assert_eq!(cells[4], format!("{j_max:.2}"), "{row}");
    }
    // Both feet at 0.15 s hold a real push sideways: well above the 5 N·s recovered today.
    let right = &records[3];
    assert!(right["j_max"].as_f64().unwrap() > 20.0, "{right}");
    assert!(stdout.contains("J_max (N·s)") && stdout.contains("direction (deg)"));
}

#[test]
fn default_times_are_one_per_stance() {
    let dir = scratch("capture-default");
    let json = dir.join("c.json");
    let out = mcdcm(&[
        "capture",
        "scenarios/step_over.yaml",
        "--json",
        json.to_str().unwrap(),
        "-q",
    ]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let c: serde_json::Value = serde_json::from_slice(&std::fs::read(&json).unwrap()).unwrap();
    let records = c["records"].as_array().unwrap();
    // 7 stances × 8 directions; the k-th time lies in σ(k+1).
    assert_eq!(records.len(), 56);
    for (k, r) in records.iter().enumerate() {
        assert_eq!(r["stance"].as_u64().unwrap() as usize, k / 8);
        assert!(
            (r["direction"].as_f64().unwrap() - std::f64::consts::FRAC_PI_4 * (k % 8) as f64).abs()
                < 1e-12
        );
    }
}

/// Runs a bad command and checks exit 1, the message and that `dir` stays empty.
fn refused(args: &[&str], dir: &std::path::Path, needle: &str) {
    let out = mcdcm(args);
    let stderr = text(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{args:?}: {stderr}");
    assert!(
        stderr.contains(needle),
        "{args:?}: '{needle}' not in {stderr}"
    );
    assert!(
        std::fs::read_dir(dir).unwrap().next().is_none(),
        "{args:?} wrote something"
    );
}

#[test]
fn bad_input_is_exit_1_and_writes_nothing() {
    let dir = scratch("capture-bad");
    let json = dir.join("c.json");
    let j = json.to_str().unwrap();
    let scn = "scenarios/step_over.yaml";
    refused(
        &["capture", scn, "--t", "100", "--json", j, "-q"],
        &dir,
        "--t 100: outside the plan",
    );
    refused(
        &["capture", scn, "--t", "-0.5", "--json", j, "-q"],
        &dir,
        "--t -0.5: outside the plan",
    );
    refused(
        &["capture", scn, "--t", "nan", "--json", j, "-q"],
        &dir,
        "expected a finite time",
    );
    refused(
        &["capture", scn, "--directions", "0", "--json", j, "-q"],
        &dir,
        "--directions 0: expected 1 … 360",
    );
    refused(
        &["capture", scn, "--directions", "100000", "--json", j, "-q"],
        &dir,
        "--directions 100000",
    );
    refused(
        &["capture", scn, "--directions", "-3", "--json", j, "-q"],
        &dir,
        "--directions -3: expected 1 … 360",
    );
    refused(
        &["capture", scn, "--directions", "many", "--json", j, "-q"],
        &dir,
        "'many'",
    );
    refused(
        &["capture", "scenarios/no_such.yaml", "--json", j, "-q"],
        &dir,
        "no_such.yaml",
    );
    let folder = dir.join("sub");
    std::fs::create_dir(&folder).unwrap();
    let out = mcdcm(&["capture", scn, "--json", folder.to_str().unwrap(), "-q"]);
    assert_eq!(out.status.code(), Some(1));
    assert!(text(&out.stderr).contains("is a folder"));
    assert!(std::fs::read_dir(&folder).unwrap().next().is_none());
}

#[test]
fn infeasible_plan_is_exit_2_with_the_failure() {
    let dir = scratch("capture-infeasible");
    let scn = dir.join("s.yaml");
    let robot = root().join("scenarios/robots/toro.yaml");
    std::fs::write(
        &scn,
        format!(
            "name: far\nrobot: {}\ncontacts:\n  r: {{limb: foot_r, position: [0, -0.113, 0]}}\n  l: {{limb: foot_l, position: [0, 0.113, 0]}}\nstances:\n  - {{contacts: [r, l], vrp: [0.4, 0, 0.9]}}\nx0: [0.4, 0, 0.9]\ndurations: [1.0]\n",
            robot.display()
        ),
    )
    .unwrap();
    let json = dir.join("c.json");
    let out = mcdcm(&[
        "capture",
        scn.to_str().unwrap(),
        "--json",
        json.to_str().unwrap(),
        "-q",
    ]);
    assert_eq!(out.status.code(), Some(2), "{}", text(&out.stderr));
    assert!(text(&out.stdout).contains("INFEASIBLE"));
    let c: serde_json::Value = serde_json::from_slice(&std::fs::read(&json).unwrap()).unwrap();
    assert_eq!(c["feasible"], false);
    assert!(c["failure"].as_str().unwrap().contains("σ1"), "{c}");
    assert!(c["records"].as_array().unwrap().is_empty());
}

/// The records' J_max of a capture of G1's step_over at 0.15 s and 1.35 s, 8 directions, and
/// its CoP margin; `extra` more arguments.
fn g1_capture(dir: &std::path::Path, name: &str, extra: &[&str]) -> (Vec<f64>, f64) {
    let json = dir.join(name);
    let mut args = vec![
        "capture",
        "scenarios/g1/step_over.yaml",
        "--t",
        "0.15,1.35",
        "--directions",
        "8",
        "--json",
        json.to_str().unwrap(),
        "-q",
    ];
    args.extend_from_slice(extra);
    let out = mcdcm(&args);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let c: serde_json::Value = serde_json::from_slice(&std::fs::read(&json).unwrap()).unwrap();
    let j = c["records"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r["j_max"].as_f64().unwrap())
        .collect();
    (j, c["margins"]["cop_margin"].as_f64().unwrap())
}

#[test]
fn a_urdf_robot_takes_its_tree_controllers_margins() {
    if std::env::var_os("MCDCM_ROBOT_PATH").is_none() {
        eprintln!("skipped: MCDCM_ROBOT_PATH is not set (tests/run sets it to example-robot-data)");
        return;
    }
    let dir = scratch("capture-urdf-robot");
    let (toro_margins, m10) = g1_capture(&dir, "default.json", &[]);
    let tree = ["--urdf-robot", "scenarios/robots/g1.yaml"];
    let (g1_margins, m5) = g1_capture(&dir, "tree.json", &tree);
    // G1's soles are 5 cm wide: its controller keeps a tenth of that (mcdcm_sim::tree_gains).
    assert_eq!(m10, 0.01);
    assert!((m5 - 0.005).abs() < 1e-15, "{m5}");
    assert_eq!(toro_margins.len(), 16);
    // A smaller margin is a larger CoP box, so every s_max is at least as large (to the
    // bisection's 0.1 mm: (m / b) 1e-4 = 0.0125 N·s for G1), and some are larger.
    for (k, (a, b)) in toro_margins.iter().zip(&g1_margins).enumerate() {
        assert!(
            b + 0.0125 >= *a,
            "record {k}: {b} N·s with 5 mm < {a} N·s with 10 mm"
        );
    }
    assert!(
        toro_margins
            .iter()
            .zip(&g1_margins)
            .any(|(a, b)| b > &(a + 0.1)),
        "{toro_margins:?} {g1_margins:?}"
    );
    let _ = std::fs::remove_dir_all(&dir);
    // Another robot's description: exit 1 naming both masses, nothing written.
    let dir = scratch("capture-urdf-refused");
    let json = dir.join("c.json");
    let json = json.to_str().unwrap();
    let g1 = "scenarios/g1/step_over.yaml";
    let talos = "scenarios/robots/talos.yaml";
    refused(
        &["capture", g1, "--urdf-robot", talos, "--json", json],
        &dir,
        "weighs",
    );
    refused(
        &["capture", g1, "--robot-path", "x", "--json", json],
        &dir,
        "--robot-path needs --urdf-robot",
    );
    let _ = std::fs::remove_dir_all(&dir);
}
