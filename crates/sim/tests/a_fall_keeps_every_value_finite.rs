//! After a fall the closed loop goes on with finite commands and finite samples to the end of
//! the run (the controller's fallback: joint spring-dampers about the posture at the fall),
//! and a fallen run writes only finite numbers. Before the fallback, step_over with
//! K_ξ = 0.3 1/s fell at 2.22 s and the balance law kept driving the fallen robot until the
//! rapier state overflowed and a torque became NaN at 2.793 s ("plant: joint 0 input NaN is not
//! finite"); with K_ξ = 0.5 1/s the state reached 1e104 m and w_div turned infinite. Since
//! step_over executes with those gains, the fall is made by a push: 1000 N along −y (towards
//! the swing side) for 0.2 s from 1.5 s, in σ3 (left foot and hand).

mod common;

use mcdcm_control::BalanceGains;
use mcdcm_sim::{ClosedLoop, Push, RunOutput, Sample, SimOptions, run};

/// Every number of a sample.
fn numbers(s: &Sample) -> Vec<f64> {
    let mut v = vec![s.t, s.torso_tilt, s.w_div];
    for x in [
        &s.com_ref,
        &s.com_vel_ref,
        &s.com_acc_ref,
        &s.com,
        &s.com_vel,
        &s.dcm_ref,
        &s.dcm,
        &s.vrp_ref,
        &s.vrp,
        &s.base_position,
    ] {
        v.extend(x.iter());
    }
    v.extend(s.torso.coords.iter());
    v.extend(s.q);
    v.extend(s.tau);
    for l in 0..4 {
        v.extend(s.wrench[l].iter());
        v.extend(s.wrench_cmd[l].iter());
        v.extend(s.ee_position[l].iter());
        v.push(s.normal_force[l]);
    }
    v
}

fn options(k_xi: f64) -> SimOptions {
    SimOptions {
        gains: BalanceGains::with_k_xi(k_xi),
        push: Some(Push {
            start: 1.5,
            force: [0.0, -1000.0, 0.0],
            duration: 0.2,
        }),
        ..SimOptions::default()
    }
}

#[test]
fn step_over_runs_to_its_end_after_a_fall_with_finite_samples() {
    let plan = common::planned("step_over");
    for k_xi in [0.05, 0.3, 0.5] {
        let mut sim = ClosedLoop::new(plan.clone(), options(k_xi)).expect("loop");
        let mut fell_at = None;
        for k in 0..sim.total_ticks() {
            let s = *sim
                .step()
                .unwrap_or_else(|e| panic!("K_xi {k_xi}: tick {k}: {e}"));
            if let Some(x) = numbers(&s).into_iter().find(|x| !x.is_finite()) {
                panic!("K_xi {k_xi}: tick {k} (t = {} s) has {x}", s.t);
            }
            if fell_at.is_none() && sim.fallen() {
                fell_at = Some(s.t);
            }
            // The fallen robot is held, not driven: its torques stay those of the joint PD.
            if fell_at.is_some_and(|t| s.t > t + 0.5) {
                let max = s.tau.iter().fold(0.0f64, |a, x| a.max(x.abs()));
                assert!(max < 1e5, "K_xi {k_xi}: t = {} s: |tau| = {max}", s.t);
            }
        }
        let t = fell_at.unwrap_or_else(|| panic!("K_xi {k_xi}: the robot should fall"));
        assert!(t > 1.0 && t < 4.0, "K_xi {k_xi}: fell at {t} s");
        assert!(sim.ticks() == sim.total_ticks());
    }
}

#[test]
fn a_fallen_run_writes_only_finite_numbers() {
    let dir = common::temp_dir("fallen-finite");
    let result = run(
        common::planned("step_over"),
        options(0.3),
        RunOutput {
            dir: Some(&dir),
            keep_samples: false,
        },
        &mut |_, _| {},
    )
    .expect("run");
    assert!(
        result.summary.fallen,
        "pushed with 200 N·s, step_over falls"
    );
    let csv = std::fs::read_to_string(dir.join("trajectory.csv")).expect("csv");
    let mut rows = 0;
    for (i, line) in csv.lines().enumerate().skip(1) {
        for field in line.split(',') {
            if let Ok(x) = field.parse::<f64>() {
                assert!(x.is_finite(), "trajectory.csv line {}: {field}", i + 1);
            } else {
                assert!(
                    !field.to_ascii_lowercase().contains("nan")
                        && !field.to_ascii_lowercase().contains("inf"),
                    "trajectory.csv line {}: {field}",
                    i + 1
                );
            }
        }
        rows += 1;
    }
    assert!(
        rows > 1500,
        "{rows} rows: the run goes on to the fall after the push at 1.5 s"
    );
    let summary = std::fs::read_to_string(dir.join("summary.json")).expect("summary");
    let value: serde_json::Value = serde_json::from_str(&summary).expect("summary is JSON");
    fn check(v: &serde_json::Value, path: &str) {
        match v {
            serde_json::Value::Number(n) => {
                assert!(n.as_f64().is_some_and(f64::is_finite), "{path} = {n}")
            }
            serde_json::Value::Array(a) => {
                for (i, x) in a.iter().enumerate() {
                    check(x, &format!("{path}[{i}]"));
                }
            }
            serde_json::Value::Object(o) => {
                for (k, x) in o {
                    check(x, &format!("{path}.{k}"));
                }
            }
            _ => {}
        }
    }
    check(&value, "summary");
    assert!(!summary.contains("NaN") && !summary.contains("inf"));
}

#[test]
fn a_clone_of_the_loop_continues_bit_identically() {
    let mut a = ClosedLoop::new(common::planned("step_over"), SimOptions::default()).expect("loop");
    for _ in 0..1500 {
        a.step().expect("tick");
    }
    let mut b = a.clone();
    for k in 0..1500 {
        let sa = *a.step().expect("tick a");
        let sb = *b.step().expect("tick b");
        assert_eq!(sa, sb, "tick {} after the clone differs", k);
    }
}
