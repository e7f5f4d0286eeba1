//! Parameters, start time and errors (issue items 2-5 and the FMU's `scriptParams`):
//! a plan is reused only when made from the same effective inputs (`seed` set back to −1
//! replans); both plants start the plan at startTime; after an error the getters return the
//! computed outputs of the last successful communication point (fmi2Error when there was none);
//! measured-CoM inputs beyond ±1e6 are rejected and the outputs stay finite up to it;
//! `scriptParams` reach the script and a malformed one is fmi2Error.

mod common;

use common::{instance, vr};

use MultiContactDcm::fmi2_types::Status;
use MultiContactDcm::instance::{Instance, State};
use MultiContactDcm::variables::{VarType, variables};

fn real(inst: &mut Instance, name: &str) -> f64 {
    let mut v = [f64::NAN];
    assert_eq!(inst.get_real(&[vr(name)], &mut v), Status::Ok, "{name}");
    v[0]
}

fn all_reals(inst: &mut Instance) -> Vec<f64> {
    let vrs: Vec<u32> = variables()
        .iter()
        .filter(|v| v.causality == "output" && v.ty == VarType::Real)
        .map(|v| v.vr)
        .collect();
    let mut v = vec![0.0; vrs.len()];
    assert_eq!(inst.get_real(&vrs, &mut v), Status::Ok);
    v
}

/// An initialized instance: startTime `t0`, internal or external plant.
fn initialized(t0: f64, internal: bool) -> Instance {
    let mut inst = instance();
    assert_eq!(inst.setup_experiment(t0, None), Status::Ok);
    assert_eq!(inst.enter_initialization_mode(), Status::Ok);
    assert_eq!(
        inst.set_integer(&[vr("plant")], &[if internal { 1 } else { 2 }]),
        Status::Ok
    );
    assert_eq!(inst.exit_initialization_mode(), Status::Ok);
    inst
}

fn str_param(inst: &mut Instance, name: &str, value: &str) -> Status {
    inst.set_string(&[vr(name)], &[Some(value.as_bytes())])
}

#[test]
fn seed_set_back_to_minus_one_plans_again() {
    let mut fresh = instance();
    assert_eq!(fresh.enter_initialization_mode(), Status::Ok);
    let default_total = real(&mut fresh, "total");

    let mut inst = instance();
    assert_eq!(inst.enter_initialization_mode(), Status::Ok);
    assert_eq!(inst.set_integer(&[vr("seed")], &[5]), Status::Ok);
    let seed5_total = real(&mut inst, "total"); // plans with seed 5
    assert_ne!(seed5_total.to_bits(), default_total.to_bits());
    assert_eq!(inst.set_integer(&[vr("seed")], &[-1]), Status::Ok);
    assert_eq!(inst.exit_initialization_mode(), Status::Ok);
    let mut seed = [0];
    assert_eq!(inst.get_integer(&[vr("seed")], &mut seed), Status::Ok);
    assert_eq!(seed[0], -1);
    assert_eq!(real(&mut inst, "total").to_bits(), default_total.to_bits());
}

#[test]
fn the_external_plant_starts_the_plan_at_start_time() {
    let mut at0 = initialized(0.0, false);
    let mut at10 = initialized(10.0, false);
    let names = [
        "x_d.x",
        "x_d.y",
        "x_d.z",
        "xi_d.x",
        "nu_d.x",
        "f.x",
        "foot_l.wrench.fz",
    ];
    let h = 0.01;
    let mut stances = std::collections::BTreeSet::new();
    for k in 0..300 {
        for n in names {
            let (a, b) = (real(&mut at0, n), real(&mut at10, n));
            assert_eq!(a.to_bits(), b.to_bits(), "step {k}: {n} {a} vs {b}");
        }
        let (mut s0, mut s10) = ([0; 2], [0; 2]);
        assert_eq!(
            at0.get_integer(&[vr("stance"), vr("status")], &mut s0),
            Status::Ok
        );
        assert_eq!(
            at10.get_integer(&[vr("stance"), vr("status")], &mut s10),
            Status::Ok
        );
        assert_eq!(s0, s10, "step {k}: stance and status");
        if k == 0 {
            assert_eq!(s10[1] & 1, 0, "status bit 1 (past the plan) at startTime");
        }
        stances.insert(s10[0]);
        let t = k as f64 * h;
        assert_eq!(at0.do_step(t, h), Status::Ok);
        assert_eq!(at10.do_step(10.0 + t, h), Status::Ok);
    }
    assert!(stances.len() > 2, "the stance changes: {stances:?}");
}

#[test]
fn getters_after_an_error_return_the_last_communication_point() {
    for internal in [true, false] {
        let mut twin = initialized(0.0, internal);
        let mut inst = initialized(0.0, internal);
        assert_eq!(twin.do_step(0.0, 1e-3), Status::Ok);
        assert_eq!(inst.do_step(0.0, 1e-3), Status::Ok);
        let want = all_reals(&mut twin);
        assert_eq!(inst.set_real(&[vr("x.x")], &[f64::NAN]), Status::Error);
        assert_eq!(inst.state(), State::Error);
        let got = all_reals(&mut inst);
        assert!(
            got.iter()
                .zip(&want)
                .all(|(a, b)| a.to_bits() == b.to_bits()),
            "internal {internal}: the outputs at 1 ms"
        );
        assert!((real(&mut inst, "x_d.x") - 0.030003).abs() < 1e-5);
        // The left foot carries its share of the weight: 284 N (internal) and 318 N (external)
        // at 1 ms, the start acceleration ẍ_d(0) shifting load to the right foot.
        assert!(real(&mut inst, "foot_l.wrench.fz") > 200.0);

        // Steps to 0.5 s and 1 s, then an error: the 1 s values.
        let mut inst = initialized(0.0, internal);
        let mut twin = initialized(0.0, internal);
        for (a, b) in [(0.0, 0.5), (0.5, 0.5)] {
            assert_eq!(inst.do_step(a, b), Status::Ok);
            assert_eq!(twin.do_step(a, b), Status::Ok);
            let _ = all_reals(&mut inst);
        }
        assert_eq!(inst.do_step(1.0, 1.0), Status::Ok);
        assert_eq!(twin.do_step(1.0, 1.0), Status::Ok);
        let want = all_reals(&mut twin);
        // A step from the wrong time fails; the getters give the values at 2 s.
        assert_eq!(inst.do_step(1.5, 0.1), Status::Error);
        assert_eq!(all_reals(&mut inst), want, "internal {internal}: at 2 s");
    }
    // An error before any communication point: no values to give.
    let mut inst = instance();
    assert_eq!(inst.enter_initialization_mode(), Status::Ok);
    assert_eq!(
        str_param(&mut inst, "scenario", "no/such/file.yaml"),
        Status::Ok
    );
    assert_eq!(inst.exit_initialization_mode(), Status::Error);
    let mut v = [0.0];
    assert_eq!(inst.get_real(&[vr("x_d.x")], &mut v), Status::Error);
}

#[test]
fn huge_measured_inputs_are_rejected_and_outputs_stay_finite() {
    for x in [1e154, -1e308, 1e6 * (1.0 + 1e-12)] {
        let mut inst = initialized(0.0, false);
        let before = all_reals(&mut inst);
        assert_eq!(
            inst.set_real(&[vr("x.x")], &[x]),
            Status::Error,
            "x.x = {x}"
        );
        assert_eq!(all_reals(&mut inst), before, "x.x = {x} changed nothing");
    }
    for (name, x) in [("x.x", 1e6), ("x.x", -1e6), ("xdot.z", 1e6), ("x.y", 1e3)] {
        let mut inst = initialized(0.0, false);
        assert_eq!(inst.set_real(&[vr(name)], &[x]), Status::Ok);
        for (v, value) in all_reals(&mut inst).iter().enumerate() {
            assert!(value.is_finite(), "{name} = {x}: output {v} = {value}");
        }
        assert_eq!(inst.do_step(0.0, 1e-3), Status::Ok);
        assert!(all_reals(&mut inst).iter().all(|v| v.is_finite()));
    }
}

#[test]
fn script_params_reach_the_script_and_bad_ones_are_errors() {
    let total = |params: &str| {
        let mut inst = instance();
        assert_eq!(inst.enter_initialization_mode(), Status::Ok);
        assert_eq!(
            str_param(&mut inst, "scenario", "scripts/walk.rhai"),
            Status::Ok
        );
        assert_eq!(str_param(&mut inst, "scriptParams", params), Status::Ok);
        real(&mut inst, "total")
    };
    let four = total("");
    let six = total("steps=6; length=0.2;");
    assert!(six > four + 0.5, "6 steps {six} s, 4 steps {four} s");

    let mut inst = instance();
    assert_eq!(inst.enter_initialization_mode(), Status::Ok);
    for bad in ["steps", "steps=6;steps=7", "bad name=1"] {
        assert_eq!(
            str_param(&mut inst, "scriptParams", bad),
            Status::Error,
            "{bad}"
        );
        assert_eq!(inst.reset(), Status::Ok);
        assert_eq!(inst.enter_initialization_mode(), Status::Ok);
    }
    // A parameter the script does not read is the script loader's error, at planning.
    assert_eq!(
        str_param(&mut inst, "scenario", "scripts/walk.rhai"),
        Status::Ok
    );
    assert_eq!(str_param(&mut inst, "scriptParams", "nosuch=1"), Status::Ok);
    assert_eq!(inst.exit_initialization_mode(), Status::Error);

    // The plan follows the parameters: changing scriptParams in initialization mode replans.
    let mut inst = instance();
    assert_eq!(inst.enter_initialization_mode(), Status::Ok);
    assert_eq!(
        str_param(&mut inst, "scenario", "scripts/walk.rhai"),
        Status::Ok
    );
    let a = real(&mut inst, "total");
    assert_eq!(str_param(&mut inst, "scriptParams", "steps=6"), Status::Ok);
    let b = real(&mut inst, "total");
    assert_eq!(a.to_bits(), four.to_bits());
    assert_eq!(b.to_bits(), six.to_bits());
}
