//! The `margin` parameter: −1 (the default) plans with the scenario's `planner.margin`; an
//! explicit value replans with that margin (a different plan key), and setting it back to −1
//! replans again; NaN, negative values other than −1 and values above 0.2 m are fmi2Error and
//! change nothing; an FMU state keeps the margin through serialization.

mod common;

use common::{instance, vr};

use MultiContactDcm::fmi2_types::Status;
use MultiContactDcm::instance::Instance;
use MultiContactDcm::variables::{DEFAULT_MARGIN, by_name};

fn real(inst: &mut Instance, name: &str) -> f64 {
    let mut v = [f64::NAN];
    assert_eq!(inst.get_real(&[vr(name)], &mut v), Status::Ok, "{name}");
    v[0]
}

#[test]
fn margin_parameter_replans_and_bad_values_are_errors() {
    let by_default = by_name("margin").expect("a margin parameter");
    assert_eq!(by_default.causality, "parameter");
    assert_eq!(by_default.unit, Some("m"));
    assert_eq!(DEFAULT_MARGIN, -1.0);

    let mut inst = instance();
    assert_eq!(inst.enter_initialization_mode(), Status::Ok);
    assert_eq!(real(&mut inst, "margin"), -1.0);
    let scenario_total = real(&mut inst, "total");
    // No margin: the plain check plans a shorter motion than the scenario's default margin.
    assert_eq!(inst.set_real(&[vr("margin")], &[0.0]), Status::Ok);
    let plain_total = real(&mut inst, "total");
    assert!(
        plain_total < scenario_total,
        "margin 0: {plain_total} s, the default margin: {scenario_total} s"
    );
    assert_eq!(inst.set_real(&[vr("margin")], &[-1.0]), Status::Ok);
    assert_eq!(
        real(&mut inst, "total").to_bits(),
        scenario_total.to_bits(),
        "-1 plans with the scenario's margin again"
    );

    for bad in [f64::NAN, -0.5, -1e-3, 0.2001, 1.0, f64::INFINITY] {
        let mut inst = instance();
        assert_eq!(inst.enter_initialization_mode(), Status::Ok);
        assert_eq!(inst.set_real(&[vr("margin")], &[0.01]), Status::Ok);
        assert_eq!(
            inst.set_real(&[vr("margin")], &[bad]),
            Status::Error,
            "margin = {bad}"
        );
        assert_eq!(
            real(&mut inst, "margin"),
            0.01,
            "a rejected value changes nothing"
        );
    }
}

#[test]
fn a_serialized_state_keeps_the_margin() {
    let mut inst = instance();
    assert_eq!(inst.enter_initialization_mode(), Status::Ok);
    assert_eq!(inst.set_real(&[vr("margin")], &[0.0]), Status::Ok);
    assert_eq!(inst.exit_initialization_mode(), Status::Ok);
    let total = real(&mut inst, "total");
    let bytes = inst
        .get_fmu_state(None)
        .unwrap()
        .expect("a new state")
        .serialize();
    let mut fresh = instance();
    let mut state = MultiContactDcm::snapshot::Snapshot::deserialize(&bytes).expect("parses");
    assert_eq!(fresh.set_fmu_state(&mut state), Status::Ok);
    assert_eq!(real(&mut fresh, "margin"), 0.0);
    assert_eq!(real(&mut fresh, "total").to_bits(), total.to_bits());
}
