//! With an external plant the reference starts from the measured state the importer sets
//! before fmi2ExitInitializationMode, as a plan starts from x_0 at rest: x_d(0) = x,
//! ξ_d(0) = x + b ẋ, ẋ_d(0) = ẋ, so the DCM error at the start is zero; later in the plan the
//! reference is the plan's. Without a measured input set before the start the reference is the
//! plan's own (ξ_d(0) = x_0, ẋ_d(0) = 0). The start state survives a serialized FMU state in a
//! fresh instance, and fmi2Reset forgets it.

mod common;

use common::{instance, vr};

use MultiContactDcm::fmi2_types::Status;
use MultiContactDcm::instance::Instance;
use MultiContactDcm::snapshot::Snapshot;

fn vec3(inst: &mut Instance, name: &str) -> [f64; 3] {
    let vrs = ["x", "y", "z"].map(|a| vr(&format!("{name}.{a}")));
    let mut v = [f64::NAN; 3];
    assert_eq!(inst.get_real(&vrs, &mut v), Status::Ok, "{name}");
    v
}

fn set3(inst: &mut Instance, name: &str, v: [f64; 3]) {
    let vrs = ["x", "y", "z"].map(|a| vr(&format!("{name}.{a}")));
    assert_eq!(inst.set_real(&vrs, &v), Status::Ok, "{name}");
}

fn dist(a: [f64; 3], b: [f64; 3]) -> f64 {
    (0..3).map(|i| (a[i] - b[i]).abs()).fold(0.0, f64::max)
}

/// An external-plant instance; `start` = the measured (x, ẋ) set in initialization mode.
fn external(start: Option<([f64; 3], [f64; 3])>) -> Instance {
    let mut inst = instance();
    assert_eq!(inst.setup_experiment(0.0, None), Status::Ok);
    assert_eq!(inst.enter_initialization_mode(), Status::Ok);
    assert_eq!(inst.set_integer(&[vr("plant")], &[2]), Status::Ok);
    if let Some((x, v)) = start {
        set3(&mut inst, "x", x);
        set3(&mut inst, "xdot", v);
    }
    assert_eq!(inst.exit_initialization_mode(), Status::Ok);
    inst
}

/// b of the default scenario's robot: b = √(Δz/g) with the CoM height 0.9 m (Table I).
fn b() -> f64 {
    (0.9f64 / 9.81).sqrt()
}

#[test]
fn the_reference_starts_at_the_measured_state() {
    let x = [0.045, -0.012, 0.905];
    let v = [0.04, 0.03, 0.0];
    let mut inst = external(Some((x, v)));
    let xi_meas: [f64; 3] = std::array::from_fn(|i| x[i] + b() * v[i]);
    let (x_d, xdot_d, xi_d) = (
        vec3(&mut inst, "x_d"),
        vec3(&mut inst, "xdot_d"),
        vec3(&mut inst, "xi_d"),
    );
    let e_xi = vec3(&mut inst, "e_xi");
    eprintln!("x_d(0) = {x_d:?}, ẋ_d(0) = {xdot_d:?}, ξ_d(0) = {xi_d:?}, e_ξ = {e_xi:?}");
    assert!(dist(x_d, x) < 1e-12, "{x_d:?}");
    assert!(dist(xdot_d, v) < 1e-9, "{xdot_d:?}");
    assert!(dist(xi_d, xi_meas) < 1e-9, "{xi_d:?} vs {xi_meas:?}");
    assert!(dist(e_xi, [0.0; 3]) < 1e-9, "{e_xi:?}");

    // Past the first segment the reference is the plan's again.
    let mut plain = external(None);
    for inst in [&mut inst, &mut plain] {
        assert_eq!(inst.do_step(0.0, 2.0), Status::Ok);
    }
    let (a, p) = (vec3(&mut inst, "xi_d"), vec3(&mut plain, "xi_d"));
    assert!(dist(a, p) < 1e-12, "{a:?} vs {p:?}");
}

#[test]
fn without_a_measured_start_the_plan_starts_at_rest() {
    let mut inst = external(None);
    let x0 = [0.03, 0.0, 0.9]; // step_over's x_0, the default scenario
    assert!(dist(vec3(&mut inst, "x_d"), x0) < 1e-12);
    assert!(dist(vec3(&mut inst, "xi_d"), x0) < 1e-12);
    assert!(dist(vec3(&mut inst, "xdot_d"), [0.0; 3]) < 1e-12);
}

#[test]
fn the_start_survives_a_serialized_state_and_reset_forgets_it() {
    let x = [0.05, 0.01, 0.9];
    let v = [0.0, -0.05, 0.0];
    let mut inst = external(Some((x, v)));
    assert_eq!(inst.do_step(0.0, 0.1), Status::Ok);
    let before = vec3(&mut inst, "xi_d");
    let snap = inst.get_fmu_state(None).unwrap().unwrap();
    let bytes = snap.serialize();

    let mut fresh = instance();
    let mut restored = Snapshot::deserialize(&bytes).expect("deserializes");
    assert_eq!(fresh.set_fmu_state(&mut restored), Status::Ok);
    let after = vec3(&mut fresh, "xi_d");
    assert_eq!(before, after, "same reference after the restore");
    let plain_at = {
        let mut p = external(None);
        assert_eq!(p.do_step(0.0, 0.1), Status::Ok);
        vec3(&mut p, "xi_d")
    };
    assert!(
        dist(after, plain_at) > 1e-4,
        "the start state made a difference"
    );

    assert_eq!(inst.reset(), Status::Ok);
    assert_eq!(inst.setup_experiment(0.0, None), Status::Ok);
    assert_eq!(inst.enter_initialization_mode(), Status::Ok);
    assert_eq!(inst.set_integer(&[vr("plant")], &[2]), Status::Ok);
    assert_eq!(inst.exit_initialization_mode(), Status::Ok);
    assert!(dist(vec3(&mut inst, "xi_d"), [0.03, 0.0, 0.9]) < 1e-12);
}
