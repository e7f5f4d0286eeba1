//! A fall is no error: step_over without its table, σ3's VRP moved to y = 0.16 m so that the plan
//! needs the left hand on the missing support (the robot falls in σ3), stepped by 1 ms from 0 to
//! the DefaultExperiment's stop time returns fmi2OK at every doStep, and every Real output is
//! finite at every communication point. (step_over itself executes with every K_ξ from 0.001 to
//! 2 1/s since the controller's force observer, so the fall needs a plan the plant cannot do.) Before the
//! controller's fallback the loop failed about 0.57 s after the fall with "plant: joint 0 input
//! NaN is not finite" (and with K_ξ = 0.5 w_div was infinite).

mod common;

use std::path::PathBuf;

use MultiContactDcm::fmi2_types::Status;
use MultiContactDcm::variables::{VarType, variables};
use common::{instance, vr};

/// step_over without the table its left hand leans on, σ3's VRP where only that hand can
/// hold it: an absolute path to the written file.
fn tableless_step_over() -> PathBuf {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..");
    let text = std::fs::read_to_string(root.join("scenarios/step_over.yaml")).expect("step_over");
    let robot = root.join("scenarios/robots/toro.yaml");
    let text: String = text
        .lines()
        .filter(|l| !l.contains("name: support"))
        .map(|l| {
            l.replace(
                "robot: robots/toro.yaml",
                &format!("robot: {}", robot.display()),
            )
            .replace(
                "vrp: [0.04, 0.10, 0.90]}  # σ3",
                "vrp: [0.04, 0.16, 0.90]}  # σ3",
            )
        })
        .collect::<Vec<_>>()
        .join("\n");
    let path = std::env::temp_dir().join(format!("mcdcm-fall-{}.yaml", std::process::id()));
    std::fs::write(&path, text).expect("scenario written");
    path
}

#[test]
fn step_over_without_its_table_falls_and_steps_on_to_the_stop_time() {
    let mut inst = instance();
    assert_eq!(inst.setup_experiment(0.0, None), Status::Ok);
    assert_eq!(inst.enter_initialization_mode(), Status::Ok);
    let scenario = tableless_step_over();
    let name = scenario.display().to_string();
    assert_eq!(
        inst.set_string(&[vr("scenario")], &[Some(name.as_bytes())]),
        Status::Ok
    );
    assert_eq!(inst.exit_initialization_mode(), Status::Ok);
    let mut total = [0.0];
    assert_eq!(inst.get_real(&[vr("total")], &mut total), Status::Ok);
    // The DefaultExperiment's stop time: the plan + mcdcm run's 1 s of settling.
    let stop = total[0] + 1.0;
    let reals: Vec<u32> = variables()
        .iter()
        .filter(|v| v.causality == "output" && v.ty == VarType::Real)
        .map(|v| v.vr)
        .collect();
    let mut values = vec![0.0; reals.len()];
    let h = 1e-3;
    let steps = (stop / h).round() as usize;
    let mut fell_at = None;
    for k in 0..steps {
        let t = k as f64 * h;
        assert_eq!(inst.do_step(t, h), Status::Ok, "doStep({t}, {h})");
        assert_eq!(inst.get_real(&reals, &mut values), Status::Ok);
        for (v, x) in reals.iter().zip(&values) {
            assert!(
                x.is_finite(),
                "t = {} s: {} = {x}",
                t + h,
                variables()[*v as usize].name
            );
        }
        let mut fallen = [false];
        assert_eq!(inst.get_boolean(&[vr("fallen")], &mut fallen), Status::Ok);
        if fallen[0] && fell_at.is_none() {
            fell_at = Some(t + h);
        }
    }
    let _ = std::fs::remove_file(&scenario);
    let t = fell_at.expect("the robot falls without the table");
    assert!(t > 1.0 && t < 3.5, "fell at {t} s");
    assert_eq!(inst.terminate(), Status::Ok);
}
