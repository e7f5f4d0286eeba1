//! `mcdcm cosim` on the packaged closed_loop.ssp (MultiContactDcm with `plant = joints` and
//! ToroPlant): Gauss–Seidel reproduces `mcdcm run`'s trajectory.csv within 1e-9 on every
//! shared column, for step_over (the SSP's own scenario) and wall_lean (through `--param` on
//! both components and `--stop`); Jacobi (the controller's torques one step late) still
//! executes step_over without a fall, with its CoM RMS printed.
//!
//! The column mapping (trajectory.csv → results.csv): `t` → `time`; `base_{x,y,z}` →
//! `plant.sensor.base.p.*`; `torso_{qw,qx,qy,qz}` → `plant.sensor.base.q.{w,x,y,z}`;
//! `q_<limb>_<joint>` → `plant.sensor.q.<limb>.<joint>`; `tau_<limb>_<joint>` →
//! `controller.tau.<limb>.<joint>` (all connected); and, recorded with `--record`:
//! `com_*` → `plant.com.*`, `com_ref_*` → `controller.x_d.*`, `torso_tilt` →
//! `plant.torso.tilt`, `<limb>_{fx,fy,fz,tx,ty,tz,fn}` → `plant.<limb>.measured.*`, `stance`
//! → `controller.stance`.
//!
//! The SSP comes from the packager beside `mcdcm` (`mcdcm-fmu-package --ssp-out`, built with
//! the workspace), or from `MCDCM_SSP`.

mod common;

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::process::Command;

use common::{mcdcm, root, scratch};

const LIMBS: [&str; 4] = ["foot_r", "foot_l", "hand_r", "hand_l"];
const JOINTS: [&str; 6] = ["alpha", "beta", "d", "gamma1", "gamma2", "gamma3"];
const RECORD: [&str; 7] = [
    "plant.com.*",
    "controller.x_d.*",
    "plant.torso.tilt",
    "plant.foot_*",
    "plant.hand_*",
    "plant.fallen",
    "controller.stance",
];

/// The closed-loop SSP, packaged into `dir`.
fn ssp(dir: &Path) -> PathBuf {
    if let Some(p) = std::env::var_os("MCDCM_SSP") {
        return PathBuf::from(p);
    }
    let packager = Path::new(env!("CARGO_BIN_EXE_mcdcm")).with_file_name("mcdcm-fmu-package");
    assert!(
        packager.exists(),
        "{} is missing: build the workspace (cargo build --release) or set MCDCM_SSP",
        packager.display()
    );
    let out = dir.join("closed_loop.ssp");
    let status = Command::new(&packager)
        .arg("--ssp-out")
        .arg(&out)
        .current_dir(root())
        .status()
        .expect("run the packager");
    assert!(status.success(), "packaging the SSP");
    out
}

/// A CSV as its header and columns by name.
struct Table {
    rows: usize,
    cols: HashMap<String, Vec<f64>>,
}

fn read(path: &Path) -> Table {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut lines = text.lines();
    let header: Vec<String> = lines
        .next()
        .unwrap()
        .split(',')
        .map(str::to_string)
        .collect();
    let mut cols: Vec<Vec<f64>> = vec![Vec::new(); header.len()];
    let mut rows = 0;
    for l in lines {
        for (i, v) in l.split(',').enumerate() {
            cols[i].push(v.parse().unwrap());
        }
        rows += 1;
    }
    Table {
        rows,
        cols: header.into_iter().zip(cols).collect(),
    }
}

/// trajectory.csv column → results.csv column.
fn mapping() -> Vec<(String, String)> {
    let mut m = vec![("t".to_string(), "time".to_string())];
    for (a, b) in ["x", "y", "z"].iter().zip(["x", "y", "z"]) {
        m.push((format!("base_{a}"), format!("plant.sensor.base.p.{b}")));
        m.push((format!("com_{a}"), format!("plant.com.{b}")));
        m.push((format!("com_ref_{a}"), format!("controller.x_d.{b}")));
    }
    for (a, b) in ["qw", "qx", "qy", "qz"].iter().zip(["w", "x", "y", "z"]) {
        m.push((format!("torso_{a}"), format!("plant.sensor.base.q.{b}")));
    }
    m.push(("torso_tilt".into(), "plant.torso.tilt".into()));
    m.push(("stance".into(), "controller.stance".into()));
    for l in LIMBS {
        for j in JOINTS {
            m.push((format!("q_{l}_{j}"), format!("plant.sensor.q.{l}.{j}")));
            m.push((format!("tau_{l}_{j}"), format!("controller.tau.{l}.{j}")));
        }
        for c in ["fx", "fy", "fz", "tx", "ty", "tz", "fn"] {
            m.push((format!("{l}_{c}"), format!("plant.{l}.measured.{c}")));
        }
    }
    m
}

/// Runs `mcdcm cosim` with `args` after the SSP; returns results.csv and stderr.
fn cosim(ssp: &Path, out: &Path, args: &[&str]) -> (Table, String) {
    let mut all = vec![
        "cosim".to_string(),
        ssp.display().to_string(),
        "--out".into(),
        out.display().to_string(),
    ];
    for r in RECORD {
        all.push("--record".into());
        all.push(r.into());
    }
    all.extend(args.iter().map(|s| s.to_string()));
    let refs: Vec<&str> = all.iter().map(String::as_str).collect();
    let o = mcdcm(&refs);
    let err = String::from_utf8_lossy(&o.stderr).to_string();
    assert_eq!(o.status.code(), Some(0), "mcdcm cosim: {err}");
    (read(&out.join("results.csv")), err)
}

/// `mcdcm run` of `scenario` into `out`; its trajectory.
fn run(scenario: &str, out: &Path) -> Table {
    let o = mcdcm(&[
        "run",
        scenario,
        "--out",
        out.to_str().unwrap(),
        "--no-mcap",
        "-q",
    ]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    read(&out.join("trajectory.csv"))
}

/// Checks every shared column within 1e-9 over the shared rows; returns the largest
/// difference.
fn compare(run: &Table, cosim: &Table) -> f64 {
    assert!(run.rows > 1000, "a whole run: {} rows", run.rows);
    // The co-simulation also writes the final communication point t_N.
    assert_eq!(cosim.rows, run.rows + 1, "rows t_0 .. t_N");
    let mut worst: (f64, String, usize) = (0.0, String::new(), 0);
    for (a, b) in mapping() {
        let x = run
            .cols
            .get(&a)
            .unwrap_or_else(|| panic!("trajectory.csv has no {a}"));
        let y = cosim
            .cols
            .get(&b)
            .unwrap_or_else(|| panic!("results.csv has no {b}"));
        for k in 0..run.rows {
            let d = (x[k] - y[k]).abs();
            assert!(!d.is_nan(), "{a} vs {b} at row {k}: {} vs {}", x[k], y[k]);
            if d > worst.0 {
                worst = (d, a.clone(), k);
            }
        }
    }
    assert!(
        worst.0 <= 1e-9,
        "largest difference {} in {} at row {}",
        worst.0,
        worst.1,
        worst.2
    );
    worst.0
}

#[test]
fn gauss_seidel_reproduces_mcdcm_run_on_step_over_and_wall_lean() {
    let dir = scratch("cosim-closed-loop");
    let ssp = ssp(&dir);
    let r = run("scenarios/step_over.yaml", &dir.join("run_step_over"));
    let (c, err) = cosim(&ssp, &dir.join("cosim_step_over"), &[]);
    assert!(err.contains("order controller -> plant"), "{err}");
    let d = compare(&r, &c);
    eprintln!(
        "step_over: {} rows, largest difference {d:e} over {} columns",
        r.rows,
        mapping().len()
    );

    let r = run("scenarios/wall_lean.yaml", &dir.join("run_wall_lean"));
    // N = rows steps: t_N = rows · 1 ms (half a step more, against rounding).
    let stop = format!("{}", (r.rows as f64 + 0.5) * 1e-3);
    let (c, _) = cosim(
        &ssp,
        &dir.join("cosim_wall_lean"),
        &[
            "--param",
            "controller.scenario=scenarios/wall_lean.yaml",
            "--param",
            "plant.scenario=scenarios/wall_lean.yaml",
            "--stop",
            &stop,
        ],
    );
    let d = compare(&r, &c);
    eprintln!("wall_lean: {} rows, largest difference {d:e}", r.rows);
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn jacobi_still_executes_step_over() {
    let dir = scratch("cosim-jacobi");
    let ssp = ssp(&dir);
    let (c, _) = cosim(&ssp, &dir.join("jacobi"), &["--order", "jacobi", "-q"]);
    assert!(c.rows > 8000, "the whole plan: {} rows", c.rows);
    let fallen = &c.cols["plant.fallen"];
    assert!(
        fallen.iter().all(|&f| f == 0.0),
        "the torso never tilts past the limit"
    );
    let mut sum = 0.0;
    let mut max: f64 = 0.0;
    for k in 0..c.rows {
        let e2: f64 = ["x", "y", "z"]
            .iter()
            .map(|a| {
                (c.cols[&format!("plant.com.{a}")][k] - c.cols[&format!("controller.x_d.{a}")][k])
                    .powi(2)
            })
            .sum();
        sum += e2;
        max = max.max(e2.sqrt());
    }
    let rms = (sum / c.rows as f64).sqrt();
    eprintln!(
        "Jacobi step_over: CoM RMS {:.2} mm, max {:.2} mm, not fallen",
        rms * 1e3,
        max * 1e3
    );
    // mcdcm run's fall criterion: CoM farther than 0.3 m from x_d.
    assert!(max < 0.3, "CoM error {max} m");
    assert!(rms < 0.01, "CoM RMS {rms} m");
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn a_stop_on_signal_ends_the_run_as_an_outcome_and_an_fmu_error_carries_its_log() {
    let dir = scratch("cosim-outcomes");
    let ssp = ssp(&dir);
    // The first stance change ends the run: exit 3, the rows up to it written.
    let out = dir.join("stop_on");
    let o = mcdcm(&[
        "cosim",
        ssp.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--record",
        "controller.stance",
        "--stop-on",
        "controller.stance",
        "-q",
    ]);
    let err = String::from_utf8_lossy(&o.stderr).to_string();
    assert_eq!(o.status.code(), Some(3), "{err}");
    assert!(
        err.contains("`controller.stance` became true at t = "),
        "{err}"
    );
    let t = read(&out.join("results.csv"));
    let stance = &t.cols["controller.stance"];
    assert_eq!(*stance.last().unwrap(), 1.0, "the last row is the change");
    assert!(stance[..t.rows - 1].iter().all(|&s| s == 0.0));
    assert!(t.rows > 10 && t.rows < 8000, "{} rows", t.rows);

    // An FMU's fmi2Error: the message names the component and quotes the FMU's log;
    // nothing is written.
    let out = dir.join("error");
    let o = mcdcm(&[
        "cosim",
        ssp.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--param",
        "controller.K_xi=-1",
        "-q",
    ]);
    let err = String::from_utf8_lossy(&o.stderr).to_string();
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(
        err.contains("component `controller`: fmi2SetReal of parameter `K_xi`")
            && err.contains("fmi2Error"),
        "{err}"
    );
    assert!(
        err.contains("the FMU logged:") && err.contains("K_xi"),
        "{err}"
    );
    assert!(!out.exists(), "nothing written");
    let _ = std::fs::remove_dir_all(dir);
}
