//! G1's Monte-Carlo on its own tree: step_over (`scenarios/g1/step_over.yaml`) executed by
//! `mcdcm run --urdf-robot scenarios/robots/g1.yaml` with the simulated G1 off its model by
//! seeded draws of the shipped TORO Monte-Carlo's errors scaled to G1's size
//! (`sweep/sweeps/step_over_montecarlo.yaml`): friction μ ~ U(0.3, 0.8), every body's mass and
//! inertia × U(0.9, 1.1), the whole-body CoM moved by U(±7.3 mm) on each axis (±1 cm times
//! G1's CoM height over TORO's, 0.66 / 0.90). The fall rate must be at most 5 %. Prints the
//! falls and the CoM RMS distribution. `MCDCM_MC_DRAWS` sets the number of draws (default 40,
//! two runs at a time); needs example-robot-data through `MCDCM_ROBOT_PATH` (tests/run sets
//! it) and says it skipped otherwise.

mod common;

use std::sync::Mutex;

use common::{mcdcm, scratch};
use mcdcm_robot::rng::SplitMix64;

/// CoM offset bound per axis (m): 1 cm scaled by G1's CoM height over TORO's.
const COM_OFFSET: f64 = 0.01 * 0.66 / 0.90;

#[derive(Debug, Clone)]
struct Draw {
    friction: f64,
    mass_scale: f64,
    com_offset: [f64; 3],
}

fn draws(n: usize) -> Vec<Draw> {
    let mut rng = SplitMix64::new(24);
    (0..n)
        .map(|_| Draw {
            friction: rng.range(0.3, 0.8),
            mass_scale: rng.range(0.9, 1.1),
            com_offset: [
                rng.range(-COM_OFFSET, COM_OFFSET),
                rng.range(-COM_OFFSET, COM_OFFSET),
                rng.range(-COM_OFFSET, COM_OFFSET),
            ],
        })
        .collect()
}

/// (fallen, CoM RMS in m) of one draw.
fn run(k: usize, d: &Draw, roots: &str) -> (bool, f64) {
    let out = scratch(&format!("g1-mc-{k}"));
    let friction = format!("{}", d.friction);
    let mass = format!("{}", d.mass_scale);
    let com = format!(
        "--com-offset={},{},{}",
        d.com_offset[0], d.com_offset[1], d.com_offset[2]
    );
    let output = mcdcm(&[
        "run",
        "scenarios/g1/step_over.yaml",
        "--urdf-robot",
        "scenarios/robots/g1.yaml",
        "--robot-path",
        roots,
        "--friction",
        &friction,
        "--mass-scale",
        &mass,
        &com,
        "--out",
        out.to_str().unwrap(),
        "--no-mcap",
        "-q",
    ]);
    let code = output.status.code();
    assert!(
        code == Some(0) || code == Some(3),
        "draw {k} {d:?}: {}{}",
        String::from_utf8_lossy(&output.stdout),
        String::from_utf8_lossy(&output.stderr)
    );
    let s: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("summary.json")).unwrap()).unwrap();
    let _ = std::fs::remove_dir_all(&out);
    (s["fallen"] == true, s["com_rms_m"].as_f64().unwrap())
}

#[test]
fn g1_falls_in_at_most_5_percent_of_its_monte_carlo() {
    let Some(roots) = std::env::var_os("MCDCM_ROBOT_PATH") else {
        eprintln!("skipped: MCDCM_ROBOT_PATH is not set (tests/run sets it to example-robot-data)");
        return;
    };
    let roots = roots.to_string_lossy().into_owned();
    let n: usize = std::env::var("MCDCM_MC_DRAWS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(40);
    let all = draws(n);
    let results = Mutex::new(vec![None; n]);
    let next = Mutex::new(0usize);
    std::thread::scope(|scope| {
        for _ in 0..2 {
            scope.spawn(|| {
                loop {
                    let k = {
                        let mut next = next.lock().unwrap();
                        let k = *next;
                        *next += 1;
                        k
                    };
                    if k >= n {
                        break;
                    }
                    let r = run(k, &all[k], &roots);
                    results.lock().unwrap()[k] = Some(r);
                }
            });
        }
    });
    let results: Vec<(bool, f64)> = results
        .into_inner()
        .unwrap()
        .into_iter()
        .flatten()
        .collect();
    assert_eq!(results.len(), n);
    let falls: Vec<usize> = (0..n).filter(|&k| results[k].0).collect();
    let mut rms: Vec<f64> = results.iter().filter(|r| !r.0).map(|r| r.1).collect();
    rms.sort_by(f64::total_cmp);
    let pct = |p: f64| rms[((p * (rms.len() - 1) as f64).round() as usize).min(rms.len() - 1)];
    eprintln!(
        "G1 step_over Monte-Carlo: {} of {n} fell ({:.1} %); CoM RMS of the others p50 {:.1} mm, p95 {:.1} mm, max {:.1} mm",
        falls.len(),
        100.0 * falls.len() as f64 / n as f64,
        1e3 * pct(0.5),
        1e3 * pct(0.95),
        1e3 * rms.last().copied().unwrap_or(f64::NAN)
    );
    for &k in &falls {
        eprintln!("  fell: draw {k} {:?}", all[k]);
    }
    assert!(
        falls.len() as f64 <= 0.05 * n as f64,
        "{} of {n} draws fell",
        falls.len()
    );
}
