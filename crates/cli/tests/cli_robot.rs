//! `mcdcm robot` end to end on a URDF written here (a trunk and four two-joint limbs): the table
//! names the tree, the mass and each limb; the dynamics JSON has the asked number of samples;
//! a bad description or URDF is exit 1 with the file and the field or line, and nothing is
//! written. (G1, Talos, TORO and iCub against Pinocchio: tests/fmu/test_urdf_robots.py.)

mod common;

use common::{mcdcm, scratch};

/// `mcdcm plan ARGS --json DIR/plan.json -q`: the plan file, after checking the command succeeded.
/// Each call has its own folder: the tests run in parallel.
fn plan_file(what: &str, args: &[&str]) -> serde_json::Value {
    static CALLS: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let n = CALLS.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let dir = scratch(&format!("robot-plan-{n}"));
    let json = dir.join("plan.json");
    let mut all = vec!["plan"];
    all.extend_from_slice(args);
    all.extend_from_slice(&["--json", json.to_str().unwrap(), "-q"]);
    let out = mcdcm(&all);
    assert!(
        out.status.success(),
        "{what}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap()
}

/// The test robot: second joints about x, no tip links.
fn four_limbs() -> String {
    mcdcm_testkit::four_limb_urdf("1 0 0", false)
}

fn description(urdf: &str) -> String {
    let mut s = format!(
        "name: Four\nurdf: {urdf}\nbase_link: trunk\nnominal_posture_deg: {{foot_r_1: 20, foot_l_1: 20, hand_r_1: 20, hand_l_1: 20}}\nend_effectors:\n"
    );
    for limb in ["foot_r", "foot_l", "hand_r", "hand_l"] {
        s += &format!(
            "  {limb}: {{link: {limb}_2, contact_frame: {{xyz: [0, 0, -0.3]}}, mu: 0.5, fz_min: 5, fz_max: 300, tau_z_max: 2, cop_min: [-0.05, -0.03], cop_max: [0.1, 0.03]}}\n"
        );
    }
    s
}

#[test]
fn a_description_prints_its_tree_and_writes_the_dynamics() {
    let dir = scratch("robot-ok");
    std::fs::create_dir_all(dir.join("pkg")).unwrap();
    std::fs::write(dir.join("pkg/four.urdf"), four_limbs()).unwrap();
    let yaml = dir.join("four.yaml");
    std::fs::write(&yaml, description("package://pkg/four.urdf")).unwrap();
    let json = dir.join("d.json");
    let out = mcdcm(&[
        "robot",
        yaml.to_str().unwrap(),
        "--robot-path",
        dir.to_str().unwrap(),
        "--dynamics-json",
        json.to_str().unwrap(),
        "--dynamics-samples",
        "7",
    ]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        stdout.contains("9 bodies below the base \"trunk\": 8 movable joints (8 revolute"),
        "{stdout}"
    );
    assert!(stdout.contains("mass      18.000 kg"), "{stdout}");
    for limb in ["foot_r", "foot_l", "hand_r", "hand_l"] {
        let row = stdout.lines().find(|l| l.starts_with(limb)).expect(limb);
        assert!(
            row.contains(&format!("{limb}_2")) && row.split_whitespace().nth(2) == Some("2"),
            "{row}"
        );
    }
    assert!(
        stdout.contains("posture-controlled joints (in no limb's chain): 0"),
        "{stdout}"
    );
    let d: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert_eq!(d["format"], "mcdcm robot dynamics 1");
    assert_eq!(d["samples"].as_array().unwrap().len(), 7);
    assert_eq!(
        d["samples"][0]["mass_matrix_full"]
            .as_array()
            .unwrap()
            .len(),
        14
    );
}

#[test]
fn bad_input_is_exit_1_with_its_place_and_writes_nothing() {
    let dir = scratch("robot-bad");
    std::fs::write(dir.join("four.urdf"), four_limbs()).unwrap();
    std::fs::write(
        dir.join("broken.urdf"),
        four_limbs().replacen(r#"<mass value="1"/>"#, r#"<mass value="1 2"/>"#, 1),
    )
    .unwrap();
    let json = dir.join("d.json");
    let cases = [
        (
            description("four.urdf").replace("link: hand_l_2", "link: hand_l_9"),
            "end_effectors.hand_l.link: \"hand_l_9\" is not a link",
        ),
        (
            description("four.urdf").replacen("mu: 0.5", "mu: .nan", 1),
            "end_effectors.foot_r.mu: must be finite",
        ),
        (description("gone.urdf"), "urdf: \"gone.urdf\" not found"),
        (description("broken.urdf"), "broken.urdf:1:"),
    ];
    for (text, expected) in cases {
        let yaml = dir.join("r.yaml");
        std::fs::write(&yaml, &text).unwrap();
        let out = mcdcm(&[
            "robot",
            yaml.to_str().unwrap(),
            "--dynamics-json",
            json.to_str().unwrap(),
        ]);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{expected}: {stderr}");
        assert!(stderr.contains(expected), "{expected}: {stderr}");
        assert!(
            !json.exists() && !dir.join("d.json.partial").exists(),
            "{expected}: a file was written"
        );
    }
    let out = mcdcm(&[
        "robot",
        dir.join("four.urdf").to_str().unwrap(),
        "--base-link",
        "foot_r_1",
    ]);
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("which is not `floating`"));
    // An input is not overwritten.
    let out = mcdcm(&[
        "robot",
        dir.join("four.urdf").to_str().unwrap(),
        "--dynamics-json",
        dir.join("four.urdf").to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("is an input of this command"));
}

#[test]
fn the_shipped_toro_urdf_is_the_generators() {
    let dir = scratch("robot-toro-urdf");
    let urdf = dir.join("toro.urdf");
    let out = mcdcm(&[
        "export",
        "scenarios/step_over.yaml",
        "--mjcf",
        dir.join("toro.xml").to_str().unwrap(),
        "--urdf",
        urdf.to_str().unwrap(),
        "-q",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let shipped = std::fs::read(common::root().join("scenarios/robots/toro.urdf")).unwrap();
    assert!(
        std::fs::read(&urdf).unwrap() == shipped,
        "scenarios/robots/toro.urdf is not what `mcdcm export --urdf` writes: copy it again"
    );
}

/// TORO's exported URDF is an RRP chain with a spherical wrist at the contact point, so the
/// planning model derived from it must be Table I (robots/toro.yaml): the same joint ranges
/// (the hands' d_min on the 2 cm grid from d = 0.5 m: 0.26 for 0.25), roots within the 3.1 mm
/// the whole-body CoM sits off the torso origin, Δz_vrp, mass and the capped speeds.
#[test]
fn toro_derived_from_its_urdf_is_table_one() {
    let dir = scratch("robot-toro-model");
    let model_path = dir.join("toro_model.yaml");
    let out = mcdcm(&[
        "robot",
        "scenarios/robots/toro_urdf.yaml",
        "--derive",
        model_path.to_str().unwrap(),
    ]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        stdout.contains("planning model (Sec. V, Table I's form)"),
        "{stdout}"
    );
    let derived = mcdcm_robot::load_robot(&model_path).unwrap();
    let table =
        mcdcm_robot::load_robot(&common::root().join("scenarios/robots/toro.yaml")).unwrap();
    assert!((derived.mass - table.mass).abs() < 1e-9);
    assert!(
        (derived.dz_vrp - table.dz_vrp).abs() < 1e-3,
        "{}",
        derived.dz_vrp
    );
    for limb in mcdcm_robot::Limb::ALL {
        let (d, t) = (derived.limb(limb), table.limb(limb));
        for k in 0..3 {
            let hand_d_min = !limb.is_foot() && k == 2;
            if hand_d_min {
                assert!(
                    d.q_min[2] >= t.q_min[2] && d.q_min[2] <= t.q_min[2] + 0.02 + 1e-9,
                    "{limb}: {:?}",
                    d.q_min
                );
            } else {
                assert!(
                    (d.q_min[k] - t.q_min[k]).abs() < 1e-9,
                    "{limb} q_min: {:?} vs {:?}",
                    d.q_min,
                    t.q_min
                );
            }
            assert!(
                (d.q_max[k] - t.q_max[k]).abs() < 1e-9,
                "{limb} q_max: {:?} vs {:?}",
                d.q_max,
                t.q_max
            );
        }
        assert!(
            (d.joint_offset - t.joint_offset).norm() < 0.004,
            "{limb}: {} vs {}",
            d.joint_offset,
            t.joint_offset
        );
        assert_eq!(d.v_max, t.v_max, "{limb}");
        assert_eq!(
            (d.mu, d.fz_min, d.fz_max, d.tau_z_max),
            (t.mu, t.fz_min, t.fz_max, t.tau_z_max)
        );
    }
    // Every random point of every box was reached, and the boxes hold every reached grid point.
    let text = std::fs::read_to_string(&model_path).unwrap();
    assert_eq!(
        text.matches("200 of 200 random points inside reached")
            .count(),
        4,
        "{text}"
    );
}

/// The paper's two scenarios adapted to PAL Talos and to Unitree G1 plan on the planning model
/// derived from each URDF (scenarios/robots/{talos,g1}_model.yaml; their freshness against
/// `mcdcm robot --derive` is checked in tests/fmu/test_urdf_robots.py, which has the URDFs).
#[test]
fn talos_and_g1_plan_the_paper_scenarios() {
    for (robot, scenario, mass, stances) in [
        ("Talos", "scenarios/talos/step_over.yaml", 90.272, 7),
        ("G1", "scenarios/g1/step_over.yaml", 33.341, 7),
        ("Talos", "scenarios/talos/wall_lean.yaml", 90.272, 3),
        ("G1", "scenarios/g1/wall_lean.yaml", 33.341, 3),
    ] {
        let plan = plan_file(scenario, &[scenario]);
        assert_eq!(plan["feasible"], true, "{robot}: {}", plan["failure"]);
        assert_eq!(plan["robot"]["name"], robot);
        assert!(
            (plan["robot"]["mass"].as_f64().unwrap() - mass).abs() < 1e-3,
            "{robot}"
        );
        let total = plan["total"].as_f64().unwrap();
        assert!(total > 2.0 && total < 20.0, "{robot}: {total}");
        assert_eq!(
            plan["stances"].as_array().unwrap().len(),
            stances,
            "{scenario}"
        );
    }
}

/// scripts/wall_lean_fit.rhai fits the paper's wall_lean to whatever robot file it is given
/// (`robot_model(path)`): it plans for TORO (its default), G1 and Talos with nothing else.
#[test]
fn the_fitted_wall_lean_plans_for_every_robot() {
    for robot in [
        "../scenarios/robots/toro.yaml",
        "../scenarios/robots/g1_model.yaml",
        "../scenarios/robots/talos_model.yaml",
    ] {
        let param = format!("robot={robot}");
        let plan = plan_file(robot, &["scripts/wall_lean_fit.rhai", "--param", &param]);
        assert_eq!(plan["feasible"], true, "{robot}: {}", plan["failure"]);
        assert_eq!(plan["stances"].as_array().unwrap().len(), 3, "{robot}");
    }
    // A robot file that is not one is an error naming it.
    let out = mcdcm(&[
        "plan",
        "scripts/wall_lean_fit.rhai",
        "--param",
        "robot=../scenarios/robots/g1.yaml",
        "-q",
    ]);
    assert_eq!(out.status.code(), Some(1));
    assert!(
        String::from_utf8_lossy(&out.stderr).contains("g1.yaml"),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// scripts/step_over_fit.rhai fits the paper's step_over to whatever robot file it is given: it
/// plans for TORO (its default), G1 and Talos with nothing else, and a robot whose legs leave no
/// room for the sphere is an error saying so.
#[test]
fn the_fitted_step_over_plans_for_every_robot() {
    for robot in [
        "../scenarios/robots/toro.yaml",
        "../scenarios/robots/g1_model.yaml",
        "../scenarios/robots/talos_model.yaml",
    ] {
        let param = format!("robot={robot}");
        let plan = plan_file(robot, &["scripts/step_over_fit.rhai", "--param", &param]);
        assert_eq!(plan["feasible"], true, "{robot}: {}", plan["failure"]);
        assert_eq!(plan["stances"].as_array().unwrap().len(), 7, "{robot}");
    }
    // A bound on the radius that leaves no sphere is refused, naming the robot.
    let out = mcdcm(&[
        "plan",
        "scripts/step_over_fit.rhai",
        "--param",
        "radius_max=0.001",
        "-q",
    ]);
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("TORO") && err.contains("no room"), "{err}");
}

/// The share root of example-robot-data 6.0.0 (its `cmeel.prefix/share`), or why there is none:
/// first the folders of `MCDCM_ROBOT_PATH`, then what `importlib.metadata` of a Python says
/// (tests/run's venv: `$MCDCM_CACHE/venv` or `~/.cache/mcdcm/venv`, then the clone's `.venv`,
/// then `python3`). The root must hold iCub's URDF.
fn example_robot_data() -> Result<std::path::PathBuf, String> {
    const ICUB: &str = "example-robot-data/robots/icub_description/robots/icub_reduced.urdf";
    let holds = |r: &std::path::Path| r.join(ICUB).is_file();
    let roots: Vec<std::path::PathBuf> = std::env::var_os("MCDCM_ROBOT_PATH")
        .map(|v| std::env::split_paths(&v).collect())
        .unwrap_or_default();
    if let Some(root) = roots.into_iter().find(|r| holds(r)) {
        return Ok(root);
    }
    let cache = std::env::var_os("MCDCM_CACHE")
        .map(std::path::PathBuf::from)
        .or_else(|| {
            std::env::var_os("HOME").map(|h| std::path::Path::new(&h).join(".cache/mcdcm"))
        });
    let mut pythons: Vec<std::path::PathBuf> = cache
        .into_iter()
        .map(|c| c.join("venv/bin/python"))
        .collect();
    pythons.push(common::root().join(".venv/bin/python"));
    pythons.push("python3".into());
    let locate = "import importlib.metadata as m; print(m.distribution('example-robot-data').locate_file('cmeel.prefix/share'))";
    for python in &pythons {
        let out = std::process::Command::new(python)
            .args(["-c", locate])
            .output();
        if let Some(out) = out.ok().filter(|o| o.status.success()) {
            let root = std::path::PathBuf::from(String::from_utf8_lossy(&out.stdout).trim());
            if holds(&root) {
                return Ok(root);
            }
        }
    }
    Err(format!(
        "no search root holds {ICUB} (MCDCM_ROBOT_PATH, or example-robot-data==6.0.0 installed for one of {pythons:?})"
    ))
}

/// `to` relative to the folder `from` (both made absolute and canonical).
fn relative(from: &std::path::Path, to: &std::path::Path) -> std::path::PathBuf {
    let (from, to) = (from.canonicalize().unwrap(), to.canonicalize().unwrap());
    let common = from
        .components()
        .zip(to.components())
        .take_while(|(a, b)| a == b)
        .count();
    let mut path = std::path::PathBuf::new();
    for _ in from.components().skip(common) {
        path.push("..");
    }
    for c in to.components().skip(common) {
        path.push(c);
    }
    path
}

/// iCub is a robot description and nothing else: scenarios/robots/icub.yaml, with iCub's URDF
/// from example-robot-data, derives a planning model whose four limbs each have a box of at
/// least one grid step along every axis (the hands' once collapsed to their nominal point), and
/// scripts/wall_lean_fit.rhai plans the paper's wall_lean on that model. Skipped, saying why,
/// where example-robot-data is not installed.
#[test]
fn icub_from_its_description_alone_plans_the_fitted_wall_lean() {
    let share = match example_robot_data() {
        Ok(share) => share,
        Err(why) => {
            eprintln!("skipped: {why}");
            return;
        }
    };
    let dir = scratch("robot-icub");
    let model_path = dir.join("icub_model.yaml");
    let out = mcdcm(&[
        "robot",
        "scenarios/robots/icub.yaml",
        "--robot-path",
        share.to_str().unwrap(),
        "--derive",
        model_path.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let model = mcdcm_robot::load_robot(&model_path).unwrap();
    assert_eq!(model.name, "iCub");
    assert!((model.mass - 28.347).abs() < 1e-3, "{}", model.mass);
    for limb in mcdcm_robot::Limb::ALL {
        let l = model.limb(limb);
        let step = [5f64.to_radians(), 5f64.to_radians(), 0.02];
        for k in 0..3 {
            assert!(
                l.q_max[k] - l.q_min[k] > step[k] - 1e-9,
                "{limb}: axis {k} spans {:?} to {:?}",
                l.q_min,
                l.q_max
            );
        }
    }
    // Between the grid points, nearly every random point of every box is reached.
    let text = std::fs::read_to_string(&model_path).unwrap();
    for line in text
        .lines()
        .filter(|l| l.contains("random points inside reached"))
    {
        let n: Vec<usize> = line
            .split_whitespace()
            .filter_map(|w| w.parse().ok())
            .collect();
        assert!(n[0] as f64 >= 0.99 * n[1] as f64, "{line}");
    }
    let param = format!(
        "robot={}",
        relative(&common::root().join("scripts"), &model_path).display()
    );
    let plan = plan_file("iCub", &["scripts/wall_lean_fit.rhai", "--param", &param]);
    assert_eq!(plan["feasible"], true, "iCub: {}", plan["failure"]);
    assert_eq!(plan["robot"]["name"], "iCub");
    assert_eq!(plan["stances"].as_array().unwrap().len(), 3);
}
