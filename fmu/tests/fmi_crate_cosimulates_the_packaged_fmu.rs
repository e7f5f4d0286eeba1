//! The packaged FMU co-simulated from Rust with the `fmi` crate (an independent importer):
//! a point mass m ẍ = Σ f_k + m g (the external plant, K_ξ = 0.3 1/s) driven by the FMU's desired contact forces every 1 ms through
//! the wall-lean plan tracks x_d within 1 mm, and an FMU state saved mid-run (in memory and
//! serialized) continues bit-identically.

use std::path::PathBuf;
use std::process::Command;

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS};
use fmi::traits::{FmiImport, FmiStatus};

const H: f64 = 0.001;
const LIMBS: [&str; 4] = ["foot_r", "foot_l", "hand_r", "hand_l"];
const AXES: [&str; 3] = ["x", "y", "z"];

fn package() -> PathBuf {
    let dir = std::env::temp_dir().join(format!("mcdcm-fmu-rust-{}", std::process::id()));
    let out = dir.join("MultiContactDcm.fmu");
    let status = Command::new(env!("CARGO_BIN_EXE_mcdcm-fmu-package"))
        .arg("--out")
        .arg(&out)
        .status()
        .expect("run the packager");
    assert!(status.success());
    out
}

struct Vrs {
    forces: Vec<u32>,
    x_d: Vec<u32>,
    inputs: Vec<u32>,
    stance: u32,
    total: u32,
    scenario: u32,
    plant: u32,
    k_xi: u32,
}

fn vrs(import: &Fmi2Import) -> Vrs {
    let md = import.model_description();
    let vr = |n: &str| {
        md.get_model_variables()
            .find(|v| v.name == n)
            .unwrap_or_else(|| panic!("variable {n}"))
            .value_reference
    };
    Vrs {
        forces: LIMBS
            .iter()
            .flat_map(|l| AXES.map(|a| format!("{l}.wrench.f{a}")))
            .map(|n| vr(&n))
            .collect(),
        x_d: AXES.iter().map(|a| vr(&format!("x_d.{a}"))).collect(),
        inputs: ["x", "xdot"]
            .iter()
            .flat_map(|s| AXES.map(|a| format!("{s}.{a}")))
            .map(|n| vr(&n))
            .collect(),
        stance: vr("stance"),
        total: vr("total"),
        scenario: vr("scenario"),
        plant: vr("plant"),
        k_xi: vr("K_xi"),
    }
}

/// Plant state and the outputs read at one tick.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Plant {
    x: [f64; 3],
    v: [f64; 3],
}

/// Steps from `t0` for `n` steps; returns the worst |x − x_d| (m), the stances seen and the
/// final plant.
fn run(
    inst: &mut InstanceCS,
    v: &Vrs,
    mass: f64,
    g: f64,
    t0: f64,
    n: usize,
    mut p: Plant,
) -> (f64, Vec<i32>, Plant) {
    let mut worst: f64 = 0.0;
    let mut stances = vec![];
    let mut forces = [0.0; 12];
    let mut x_d = [0.0; 3];
    for k in 0..n {
        let t = t0 + k as f64 * H;
        let u = [p.x[0], p.x[1], p.x[2], p.v[0], p.v[1], p.v[2]];
        inst.set_real(&v.inputs, &u).expect("set inputs");
        inst.get_real(&v.forces, &mut forces).expect("get forces");
        inst.get_real(&v.x_d, &mut x_d).expect("get x_d");
        let mut s = [0];
        inst.get_integer(&[v.stance], &mut s).expect("stance");
        if stances.last() != Some(&s[0]) {
            stances.push(s[0]);
        }
        let e: f64 = (0..3)
            .map(|i| (p.x[i] - x_d[i]).powi(2))
            .sum::<f64>()
            .sqrt();
        worst = worst.max(e);
        for i in 0..3 {
            let f: f64 = (0..4).map(|l| forces[3 * l + i]).sum();
            let a = f / mass - if i == 2 { g } else { 0.0 };
            p.x[i] += p.v[i] * H + 0.5 * a * H * H;
            p.v[i] += a * H;
        }
        inst.do_step(t, H, true).expect("do_step");
    }
    (worst, stances, p)
}

#[test]
fn fmi_crate_closes_the_loop_and_restores_states() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..");
    let scenario = mcdcm_planner::load_scenario(&root.join("scenarios/wall_lean.yaml")).unwrap();
    let (mass, g) = (scenario.robot.mass, scenario.robot.gravity);
    let total_by_hand: f64 = scenario.fixed_durations.as_ref().unwrap().iter().sum();

    let path = package();
    let import: Fmi2Import = fmi::import::from_path(&path).expect("import the FMU");
    let v = vrs(&import);
    let mut inst = import
        .instantiate_cs("rust", false, true)
        .expect("instantiate");
    inst.setup_experiment(None, 0.0, None).unwrap();
    inst.enter_initialization_mode().unwrap();
    let name = std::ffi::CString::new("scenarios/wall_lean.yaml").unwrap();
    inst.set_string(&[v.scenario], &[name]).unwrap();
    // The external plant, with the paper's gain.
    inst.set_integer(&[v.plant], &[2]).unwrap(); // com
    inst.set_real(&[v.k_xi], &[0.3]).unwrap();
    inst.exit_initialization_mode().unwrap();
    let mut total = [0.0];
    inst.get_real(&[v.total], &mut total).unwrap();
    assert!((total[0] - total_by_hand).abs() < 1e-12, "{total:?}");

    // Start on the reference.
    let mut start = [0.0; 3];
    inst.get_real(&v.x_d, &mut start).unwrap();
    let md = import.model_description();
    let vdot: Vec<u32> = AXES
        .iter()
        .map(|a| {
            md.get_model_variables()
                .find(|x| x.name == format!("xdot_d.{a}"))
                .unwrap()
                .value_reference
        })
        .collect();
    let mut v0 = [0.0; 3];
    inst.get_real(&vdot, &mut v0).unwrap();
    let p0 = Plant { x: start, v: v0 };

    let n1 = 2000;
    let (w1, s1, p1) = run(&mut inst, &v, mass, g, 0.0, n1, p0);
    let saved = inst.get_fmu_state().expect("get state");
    let bytes = inst.serialize_fmu_state(&saved).expect("serialize");
    let n2 = (total[0] / H).floor() as usize - n1;
    let clock = std::time::Instant::now();
    let (w2, s2, p2) = run(&mut inst, &v, mass, g, n1 as f64 * H, n2, p1);
    let per_step = clock.elapsed().as_secs_f64() / n2 as f64;
    let worst = w1.max(w2);
    eprintln!(
        "fmi crate closed loop, wall_lean: max |x - x_d| = {:.4} mm; {:.1} us per 1 ms step \
         (set inputs, get outputs, doStep)",
        worst * 1e3,
        per_step * 1e6
    );
    assert!(worst < 1e-3, "tracking error {worst} m");
    let mut seen = s1.clone();
    seen.extend(s2.iter().filter(|s| Some(*s) != s1.last()));
    assert_eq!(seen, vec![0, 1, 2], "the three stances in order");

    // In-memory state: the rest of the run again, bit-identically.
    assert!(inst.set_fmu_state(&saved).ok().is_ok());
    let (w2b, s2b, p2b) = run(&mut inst, &v, mass, g, n1 as f64 * H, n2, p1);
    assert_eq!((w2b, &s2b, p2b), (w2, &s2, p2));
    // Serialized state, deserialized: the same.
    let restored = inst.deserialize_fmu_state(&bytes).expect("deserialize");
    assert!(inst.set_fmu_state(&restored).ok().is_ok());
    let (w2c, s2c, p2c) = run(&mut inst, &v, mass, g, n1 as f64 * H, n2, p1);
    assert_eq!((w2c, &s2c, p2c), (w2, &s2, p2));
    let _ = std::fs::remove_dir_all(path.parent().unwrap());
}
